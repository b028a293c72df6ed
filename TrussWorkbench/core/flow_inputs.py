"""The spec's [flow] and [redistribution] tables, declared once (core/inputs.py): the spec reader
(spec/parse.py), the FormFinding's and the Remesh's solver properties, make_form_finding's and
make_remesh's keywords and the run's mapping come from INPUTS and REDISTRIBUTION_INPUTS.

    model = mean-curvature | static; method = coupled | two-phase; refine [4] (two-phase
    only); time_step [6.25e-3] (dimensionless); steps [800]; tolerance [0]; minimal_surface
    = newton | flow [newton]
    [redistribution] mode [none]; omega (required by a mode along curves); length (in mm
    here, the spec's units there; required by mode length); families: spec/parse.py (a list
    of the pattern's names)

The time step has a message of its own (catalog.check_time_step: it is dimensionless, the
paper's value), checked before its row by the spec and the objects alike; its property takes
values up to catalog.TIME_STEP_PROPERTY_MAX so that a typo meets that message instead of being
clamped.  A document (and make_*) may set Steps = 0, the start unsolved (the tests and the
Remesh's start compare with it); a spec solves at least one step.  How the keys relate (refine
only for two-phase, no two-phase of a static model, the problem size; omega and length
required or refused by the mode) stays in spec/parse.py and core/pipeline.py.  A document's
0 is the "not given" of Omega (mode none) and Length (a mode without a length).
"""

from dataclasses import replace


from .catalog import (MAX_TIME_STEP, METHODS, MIN_TIME_STEP, MINIMAL_SURFACES, MODELS, MODES,
                      STEPS, TIME_STEP, TIME_STEP_PROPERTY_MAX, QT_TRANSLATE_NOOP)
from .inputs import Input, by_key, settings_class


def _t(text):
    return QT_TRANSLATE_NOOP("App::Property", text)


MAX_STEPS = 1_000_000
INPUTS = (
    Input("model", "Model", "choice", MODELS.default,
          MODELS.tooltip() + " (on a FormFinding: onto the refined flow's surface)",
          group="Solver", choices=MODELS.names),
    Input("method", "Method", "choice", METHODS.default, METHODS.tooltip(), group="Solver",
          choices=METHODS.names),
    Input("refine", "Refine", "integer", 4,
          _t("Refinement of the flow phase (two-phase, static)"), group="Solver", low=2,
          high=16),
    Input("time_step", "TimeStep", "number", TIME_STEP,
          _t("Time step tau (dimensionless: geometry scaled to unit size)"), group="Solver",
          low=MIN_TIME_STEP, high=MAX_TIME_STEP, step=1e-3, decimals=9,
          extra={"property_high": TIME_STEP_PROPERTY_MAX}),
    Input("steps", "Steps", "integer", STEPS,
          _t("Time steps at most (Newton iterations for mode none); 0 in a document: the "
             "start as it is"), group="Solver", low=1, high=MAX_STEPS, step=10, unset=0,
          unset_label="the start, unsolved"),
    Input("tolerance", "Tolerance", "number", 0.0,
          _t("Stop when the relative change of area and of lengths per step is below it (0: "
             "run all steps); mode none with MinimalSurface newton: when the area the next "
             "Newton step would gain, relative, is below it (0: 1e-12)"), group="Solver",
          low=0.0, high=0.5, step=1e-6, decimals=10),
    Input("minimal_surface", "MinimalSurface", "choice", MINIMAL_SURFACES.default,
          MINIMAL_SURFACES.tooltip("Mode none and the two-phase method's first phase: "),
          group="Solver", choices=MINIMAL_SURFACES.names),
)
KEYS = tuple(inp.key for inp in INPUTS)
# A Remesh is static and coupled: it has the time stepping only.
REMESH_INPUTS = tuple(by_key(INPUTS)[key] for key in ("time_step", "steps", "tolerance"))


class FlowSpec(settings_class("FlowSpecFields", INPUTS)):
    """[flow] (one field per row of INPUTS)."""


# omega * time_step tangential sub-steps per step are limited elsewhere (at most 1000); an
# omega beyond 1e9 is a typo whatever the time step.  A member below a micron or above a
# kilometre too (the truss's sizes have the same range).
MAX_OMEGA, MIN_LENGTH_MM, MAX_LENGTH_MM = 1e9, 1e-3, 1e6
REDISTRIBUTION_INPUTS = (
    Input("mode", "Mode", "choice", MODES.default, MODES.tooltip("Tangential redistribution: "),
          group="Solver", choices=MODES.names),
    Input("omega", "Omega", "number", None, _t("Redistribution speed omega (dimensionless)"),
          group="Solver", low=0.0, open_low=True, high=MAX_OMEGA, unset=0.0,
          unset_label="no redistribution", step=10.0,
          extra={"property_type": "App::PropertyFloatConstraint"}),
    Input("length", "Length", "length", None, _t("Target member length (mode length)"),
          group="Solver", low=MIN_LENGTH_MM, high=MAX_LENGTH_MM, unit="mm", unset=0.0),
)
REDISTRIBUTION_KEYS = tuple(inp.key for inp in REDISTRIBUTION_INPUTS)


def redistribution_inputs(mode, omega):
    """REDISTRIBUTION_INPUTS with an object's own defaults (a FormFinding's mode length and
    omega 800, a Remesh's uniform and 100)."""
    rows = by_key(REDISTRIBUTION_INPUTS)
    return (replace(rows["mode"], default=mode), replace(rows["omega"], default=omega),
            rows["length"])

"""`solve SPEC [--out DIR]`: the spec's chain without FreeCAD, step for step the document's
(document.run._run_in builds and recomputes the same steps as objects):

    step            headless (this module)                document (document/run.py)
    form finding    core.pipeline.solve_spec              FormFinding / Remesh
    economy         economy.step.economise_solution       Economy
    structural      analysis.outputs.check_spec_truss     StructuralCheck
    truss, files    fabrication.members.fabricate_truss,  Truss, fabrication.outputs
                    fabrication.outputs.write_outputs,    and .ifc_export
                    fabrication.ifc_export
    report          the solution's report, the sections   the same sections from the objects
                    added by the steps

Both reports have the same keys (tests/freecad/test_report_keys.py).
"""

import os

from ..analysis import outputs as analysis_outputs
from ..core import pipeline
from ..economy.step import economise_solution
from ..fabrication.ifc_export import write_set_ifc
from ..fabrication.members import fabricate_truss, truss_section


def run_spec(spec, outputs=None, report_path=None, progress=None, check_progress=None,
             cancel=None):
    """The chain of ``spec``: (Solution with its report, CheckResult or None).

    Args:
        outputs: an entered output.OutputSet to stage the files in (None: the report only).
        report_path: where --report puts the report (None: in the set), for its ``files``.
        progress, check_progress: callable(fraction, message) of the solve (with the
            economy) and of the structural check.
    """
    solution = form_finding(spec, progress, cancel)
    analysis = structural_check(solution, check_progress, cancel) \
        if spec.analysis is not None else None
    if outputs is not None:
        fab = truss_files(solution, outputs.paths())
        if analysis is not None:
            analysis_outputs.write_analysis_files(analysis, solution.V, outputs.paths(),
                                                  spec.name, spec.mm_per_unit)
        write_set_ifc(fab, outputs.paths(), spec.name, spec.mm_per_unit, analysis,
                      solution.report["warnings"])
        solution.report["truss"] = truss_section(fab)
        solution.report["files"] = dict(outputs.staged(), report=os.path.abspath(report_path)
                                        if report_path else outputs.final("report"))
    return solution, analysis


def form_finding(spec, progress=None, cancel=None):
    """core.pipeline.solve_spec, then the economy step when the spec has [economy] (each half
    of the progress bar) -> Solution."""
    if spec.economy is None:
        return pipeline.solve_spec(spec, progress=progress, cancel=cancel)
    halves = [None, None] if progress is None else \
        [lambda f, m: progress(0.5 * f, m), lambda f, m: progress(0.5 + 0.5 * f, m)]
    solution = pipeline.solve_spec(spec, progress=halves[0], cancel=cancel)
    return economise_solution(solution, halves[1], cancel)[0]


def structural_check(solution, progress=None, cancel=None):
    """The [analysis] check of the solved truss; its section goes into the report."""
    spec = solution.spec
    result = analysis_outputs.check_spec_truss(spec, solution.V, solution.edges, solution.F,
                                               cancel=cancel, progress=progress)
    analysis_outputs.add_analysis(solution.report, result, spec.mm_per_unit)
    if spec.analysis.fem:        # a FEM Analysis needs a FreeCAD document: `run` builds it
        solution.report["warnings"].append(
            f"{spec.name}: analysis.fem: the FEM Analysis is built by `run` only (in its "
            "FreeCAD document); solve has none")
    return result


def truss_files(solution, paths):
    """Cut list, node schedule, structure picture and convergence plot of the solved truss, in
    the spec's units (the FreeCAD-free part of what `run` writes), at ``paths`` (an output
    set's) -> the Fabrication."""
    from ..fabrication.outputs import write_outputs    # matplotlib: only when files are written
    truss = solution.spec.truss
    fab = fabricate_truss(solution.V, solution.edges, truss.profile, truss.diameter,
                          truss.wall, truss.node_diameter, truss.group_tolerance)
    write_outputs(fab, paths, solution.spec.name, history=solution.result.history, step=False)
    return fab

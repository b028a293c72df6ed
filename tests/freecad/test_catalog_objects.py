"""The document objects read their choices and defaults from the catalog (core/catalog.py):
every enumeration offers the catalog's names, make_* defaults are the catalog's, and a name
the catalog does not know is refused whether it comes through make_* or a script."""

import os

import pytest

import TrussWorkbench as tw
from TrussWorkbench.core import catalog
from TrussWorkbench.core.errors import TrussError

SQUARE = [(0, 0, 0), (100, 0, 0), (100, 100, 0), (0, 100, 0)]


def chain(doc):
    sides = [[list(a), list(b)] for a, b in zip(SQUARE, SQUARE[1:] + SQUARE[:1])]
    boundary = tw.make_boundary(doc, sides)
    patch = tw.make_patch(boundary, divisions=(2, 2))
    network = tw.make_network(patch)
    surface = tw.make_form_finding(patch, network, mode="uniform", steps=2)
    return boundary, patch, network, surface, tw.make_truss(surface)


def test_enumerations_are_the_catalog(doc):
    boundary, patch, network, surface, truss = chain(doc)
    expected = {(boundary, "Topology"): catalog.TOPOLOGIES, (patch, "Pattern"): catalog.PATTERNS,
                (patch, "Lattice"): catalog.LATTICES, (patch, "Initial"): catalog.INITIALS,
                (surface, "Model"): catalog.MODELS, (surface, "Method"): catalog.METHODS,
                (surface, "Mode"): catalog.MODES,
                (surface, "MinimalSurface"): catalog.MINIMAL_SURFACES,
                (truss, "Profile"): catalog.PROFILES}
    for (obj, name), table in expected.items():
        assert tuple(obj.getEnumerationsOfProperty(name)) == table.names, name
        for row in table:      # the property's documentation tells every choice
            assert f"{row.name}: {row.tooltip}" in obj.getDocumentationOfProperty(name), name


def test_defaults_are_the_catalog(doc):
    _, patch, network, surface, truss = chain(doc)
    assert list(network.Families) == list(catalog.PATTERNS["grid"].default_families)
    defaults = catalog.TRUSS_DEFAULTS
    assert (truss.Diameter.Value, truss.Wall.Value, truss.NodeDiameter.Value,
            truss.GroupTolerance.Value) == (defaults.diameter, defaults.wall,
                                            defaults.node_diameter, defaults.group_tolerance)
    assert (surface.TimeStep, surface.Steps) == (catalog.TIME_STEP, 2)
    assert truss.Profile == catalog.PROFILES.default


def test_remesh_steps_default_is_the_catalog_one(doc):
    # make_remesh once defaulted to 200 steps while the Remesh property said 800
    _, _, _, surface, _ = chain(doc)
    doc.recompute()
    remesh = tw.make_remesh(surface)          # no recompute: only its inputs are read
    bare = doc.addObject("Mesh::FeaturePython", "BareRemesh")
    type(remesh.Proxy)(bare)
    assert remesh.Steps == bare.Steps == catalog.STEPS == 800
    assert remesh.TimeStep == bare.TimeStep == catalog.TIME_STEP


def test_unknown_names_are_one_line_errors(doc):
    _, patch, _, surface, _ = chain(doc)
    names = sorted(o.Name for o in doc.Objects)
    with pytest.raises(TrussError) as raised:
        tw.make_remesh(patch, pattern="annulus")
    assert str(raised.value) == "make_remesh: pattern = 'annulus' must be one of " + \
        ", ".join(catalog.PATTERNS.where(static=True))
    assert sorted(o.Name for o in doc.Objects) == names       # nothing half-made is left
    with pytest.raises(ValueError, match="'hexagon' is not part of the enumeration"):
        patch.Pattern = "hexagon"          # a script: FreeCAD's enumeration refuses it
    assert patch.Pattern == "grid"


def test_grid_alternating_pattern_in_a_document_and_a_run(doc, tmp_path):
    """The pattern added through the catalog alone works in the document and in `run`: 3 x 2
    cells by hand are 12 vertices, 12 triangles, 23 members; the run of a flat square at 4 x 4
    reports 25 / 32 / 56, 40 members of 0.25 m and 16 of sqrt(2) / 4 m."""
    from TrussWorkbench.document.run import run_spec
    from TrussWorkbench.spec import parse_spec
    boundary = chain(doc)[0]
    patch = tw.make_patch(boundary, divisions=(3, 2), pattern="grid-alternating")
    doc.recompute()
    assert patch.isValid(), patch.Status
    assert (patch.VertexCount, patch.FaceCount, patch.EdgeCount) == (12, 12, 23)
    assert sorted(patch.Families) == sorted(catalog.PATTERNS["grid-alternating"].families)
    sides = [{"x": x, "y": y, "z": "0", "range": [0, 1]}
             for x, y in (("0", "t"), ("t", "1"), ("1", "1-t"), ("1-t", "0"))]
    spec = parse_spec({"name": "alternating", "units": "m", "boundary": {"sides": sides},
                       "mesh": {"divisions": [4, 4], "pattern": "grid-alternating"},
                       "flow": {"steps": 5}, "redistribution": {"mode": "uniform",
                                                                "omega": 100}}, "t.toml")
    files, report = run_spec(spec, str(tmp_path))
    assert report["mesh"] == {"vertices": 25, "faces": 32, "edges": 56}
    groups = [(g["count"], g["length"]) for g in report["members"]["groups"]]
    assert groups == [(40, pytest.approx(0.25, abs=1e-9)),
                      (16, pytest.approx(2 ** 0.5 / 4, abs=1e-9))]
    assert os.path.getsize(files["step"]) > 0

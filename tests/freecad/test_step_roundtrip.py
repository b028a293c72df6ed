"""STEP round trip: write the truss assembly, read it back with FreeCAD, compare to the cut list."""

import math
import os
from collections import Counter

import numpy as np
import pytest

from TrussWorkbench.document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()

from TrussWorkbench.core.errors import TrussError  # noqa: E402
from TrussWorkbench.fabrication import Profile, fabricate  # noqa: E402
from TrussWorkbench.fabrication.step_export import export_step, read_step_summary  # noqa: E402
from domes import dome  # noqa: E402  (tests/freecad/domes.py)

NODE_DIAMETER = 100.0


@pytest.fixture(scope="module", params=[Profile("tube", 40.0, 3.0), Profile("rod", 24.0)],
                ids=["tube", "rod"])
def written(request, tmp_path_factory):
    mesh = dome(6, 4)
    fab = fabricate(mesh.V, mesh.edges, request.param, NODE_DIAMETER, tolerance=2.0)
    path = tmp_path_factory.mktemp("step") / f"dome-{request.param.kind}.step"
    documents = set(FreeCAD.listDocuments())
    info = export_step(fab, path, name="dome")
    assert set(FreeCAD.listDocuments()) == documents      # the temporary document is closed
    return fab, info, read_step_summary(path)


def profile_volume(profile, length):
    """Independent of Profile.area: tube pi (R^2 - r_in^2) L, rod pi R^2 L."""
    R = profile.diameter / 2
    r_in = R - profile.wall if profile.kind == "tube" else 0.0
    return math.pi * (R * R - r_in * r_in) * length


def test_file_written_with_one_part_per_group_and_named_instances(written):
    fab, info, summary = written
    assert info["bytes"] == os.path.getsize(info["path"]) > 0
    assert sorted(summary["products"]) == sorted(["dome", "NODE"] + [g.id for g in fab.groups])
    members, nodes = len(fab.members.ids), len(fab.nodes.ids)
    assert summary["instances"] == [f"M{k:04d}" for k in range(members)] + \
        [f"N{n:04d}" for n in range(nodes)]
    assert info["instances"] == members + nodes


def test_every_solid_read_back_is_valid_and_in_place(written):
    fab, info, summary = written
    members, nodes = len(fab.members.ids), len(fab.nodes.ids)
    read = summary["solids"]
    assert len(read) == members + nodes
    assert all(s.isValid() for s in read)
    centres = np.array([[s.CenterOfMass.x, s.CenterOfMass.y, s.CenterOfMass.z] for s in read])
    middle = 0.5 * (fab.members.start + fab.members.end)
    # every member midpoint and node centre has exactly one solid there
    targets = np.vstack([middle, fab.nodes.V])
    distance = np.linalg.norm(centres[:, None, :] - targets[None, :, :], axis=2)
    nearest = distance.argmin(axis=1)
    assert sorted(nearest.tolist()) == list(range(members + nodes))
    assert distance.min(axis=1).max() < 1e-6


def test_member_volumes_match_profile_and_cut_length(written):
    fab, info, summary = written
    members = len(fab.members.ids)
    middle = 0.5 * (fab.members.start + fab.members.end)
    lengths = np.array([g.length for g in fab.groups])
    counts = Counter()
    for solid in summary["solids"][:members + len(fab.nodes.ids)]:
        centre = np.array([solid.CenterOfMass.x, solid.CenterOfMass.y, solid.CenterOfMass.z])
        k = int(np.linalg.norm(middle - centre, axis=1).argmin())
        if np.linalg.norm(middle[k] - centre) > 1e-6:
            assert solid.Volume == pytest.approx(4 / 3 * math.pi * (NODE_DIAMETER / 2) ** 3,
                                                 rel=1e-6)
            continue
        g = fab.group_of_member[k]
        assert solid.Volume == pytest.approx(profile_volume(fab.profile, lengths[g]), rel=1e-6)
        # the group length is within tolerance / 2 of the member's own cut length
        assert abs(lengths[g] - fab.members.cut_length[k]) < fab.tolerance / 2
        # the length read back from the volume identifies the group
        length = solid.Volume / profile_volume(fab.profile, 1.0)
        counts[int(np.abs(lengths - length).argmin())] += 1
    assert [counts[g] for g in range(len(fab.groups))] == [g.count for g in fab.groups]
    assert sum(counts.values()) == members


def test_member_count_of_the_cut_list(written):
    fab, info, summary = written
    assert sum(g.count for g in fab.groups) == len(fab.members.ids) == len(dome(6, 4).edges)


def test_export_into_a_missing_folder_is_an_error(tmp_path):
    mesh = dome(2, 2)
    fab = fabricate(mesh.V, mesh.edges, Profile("rod", 24.0), NODE_DIAMETER, 1.0)
    with pytest.raises(TrussError, match="does not exist"):
        export_step(fab, tmp_path / "no" / "such.step")


def test_all_outputs_of_a_truss_in_metres_with_the_step_in_mm(tmp_path):
    from TrussWorkbench.fabrication.outputs import write_outputs
    from TrussWorkbench.output import set_names
    mesh = dome(3, 2, h=1.0, rise=0.6)                     # m
    fab = fabricate(mesh.V, mesh.edges, Profile("rod", 0.024), 0.1, 0.002)
    history = {"length_error": np.geomspace(1, 1e-5, 20), "area_change": np.geomspace(1, 1e-8, 20)}
    paths = {label: str(tmp_path / filename) for label, filename in set_names("dome").items()}
    written = write_outputs(fab, paths, "dome", history=history, scale=1000.0)
    for key in ("cutlist", "nodes", "picture", "convergence"):
        assert os.path.getsize(written[key]) > 0
    assert os.path.basename(written["cutlist"]) == "dome-cutlist.csv"
    assert os.path.basename(written["nodes"]) == "dome-nodes.csv"
    summary = read_step_summary(written["step"]["path"])
    members = len(fab.members.ids)
    rods = [s for s in summary["solids"]
            if all(f.Surface.__class__.__name__ != "Sphere" for f in s.Faces)]
    assert len(rods) == members and len(summary["solids"]) == members + len(fab.nodes.ids)
    volumes = sorted(s.Volume for s in rods)
    expected = sorted(profile_volume(Profile("rod", 24.0), 1000.0 * fab.groups[g].length)
                      for g in fab.group_of_member)
    np.testing.assert_allclose(volumes, expected, rtol=1e-6)

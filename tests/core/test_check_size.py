"""The structural check's size (issue 22 item 6): estimated from the node count before anything
is assembled, refused beyond the limit with the sizes and the fix, shown at its first progress
line, and cancellable between its stages."""

import numpy as np
import pytest

from TrussWorkbench.analysis import check, size
from TrussWorkbench.analysis.check import AnalysisSettings, structural_check
from TrussWorkbench.analysis.sections import Section
from TrussWorkbench.core.errors import SolveCancelled, TrussError

TUBE = Section(60.0, 4.0)


def vault(n, span=30000.0):
    """An n x n grid over a span x span square (mm), arched a tenth of the span: V, E, F."""
    x, y = np.meshgrid(np.linspace(0, span, n + 1), np.linspace(0, span, n + 1))
    z = 0.1 * span * np.sin(np.pi * x / span) * np.sin(np.pi * y / span)
    V = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    i = np.arange(n)
    a = (i[:, None] * (n + 1) + i[None, :]).ravel()
    F = np.vstack([np.column_stack([a, a + 1, a + n + 2]),
                   np.column_stack([a, a + n + 2, a + n + 1])])
    E = np.unique(np.sort(np.vstack([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1), axis=0)
    return V, E, F


def test_the_estimate_follows_the_measured_model():
    """At the measured sizes the model gives the measurements back (plus the base), and it
    grows by the measured exponents: twice the nodes, 2^1.10 the frame's memory."""
    memory, seconds = size.estimate(40401, "rigid")
    assert memory == pytest.approx(size.BASE_BYTES + 1.53e9) and seconds == pytest.approx(23.5)
    doubled, _ = size.estimate(80802, "rigid")
    assert (doubled - size.BASE_BYTES) / (memory - size.BASE_BYTES) == pytest.approx(2 ** 1.10)
    assert size.estimate(19881, "pinned")[1] == pytest.approx(209.0)


@pytest.mark.parametrize("joints", ["rigid", "pinned"])
def test_the_largest_size_is_the_edge_of_the_limit(joints):
    largest = size.largest_nodes(joints)
    size.check_size(largest, joints)                          # within: no error
    with pytest.raises(TrussError):
        size.check_size(int(largest * 1.02) + 1000, joints)


def test_a_check_beyond_the_limit_is_refused_before_any_assembly(monkeypatch):
    """A 500 x 500 vault: 251,001 nodes and 751,000 members; its buckling model (every member
    cut in two) has 1,002,001 nodes: 0.05 + 1.53 x (1,002,001 / 40,401)^1.10 = 52 GB, refused
    before the frame is built; without buckling 11 GB, refused too."""
    def no_frame(*args, **kwargs):
        raise AssertionError("the frame was built")
    monkeypatch.setattr(check, "FrameSolver", no_frame)
    V, E, F = vault(500)
    for buckling in (True, False):       # the static check alone is beyond: refused either way
        with pytest.raises(TrussError) as error:
            structural_check(V, E, F, TUBE, AnalysisSettings(area_load=1.0, buckling=buckling),
                             name="vault")
        assert str(error.value) == (
            "vault: the structural check of 251,001 nodes, 1,506,006 unknowns, about 11 GB and "
            "4.2 min is more than the limit of 8 GB; check a truss of at most about 180,000 "
            "nodes (a longer spacing or fewer divisions), or a part of it")


def test_buckling_beyond_the_limit_is_left_out_with_a_warning(monkeypatch):
    """The static check fits, its buckling model does not: the check runs without it and says
    so (a 30 x 30 vault: 0.075 GB static, 0.16 GB buckling, against a limit of 0.12 GB)."""
    monkeypatch.setattr(size, "MAX_BYTES", 0.12e9)
    assert size.check_size(961, "rigid", "v", 2760, True) is False
    assert size.check_size(961, "rigid", "v", 2760, False) is False
    V, E, F = vault(30)
    result = structural_check(V, E, F, TUBE, AnalysisSettings(area_load=1.0), name="vault")
    assert result.summary["critical_load_factor"] is None
    assert any(w.startswith("vault: linear buckling not analysed: its model (3,721 nodes")
               for w in result.warnings)
    monkeypatch.setattr(size, "MAX_BYTES", 8e9)
    assert size.check_size(961, "rigid", "v", 2760, True) is True


def test_a_pinned_check_beyond_the_time_limit_says_rigid_joints_are_quicker():
    # by hand: 100,000 / 19,881 = 5.030; 0.05 + 0.38 x 5.030^1.19 = 2.65 GB;
    # 209 s x 5.030^2.34 = 9,160 s = 2.5 hours
    with pytest.raises(TrussError, match=r"vault: the structural check of 100,000 nodes, "
                                         r"300,000 unknowns, about 2\.6 GB and 2\.5 hours is "
                                         r"longer than the limit of 2 hours; use joints = rigid"):
        size.check_size(100_000, "pinned", "vault")


def test_the_topology_check_before_the_solve_refuses_it_too():
    V, E, F = vault(500)
    with pytest.raises(TrussError, match="vault: the structural check of 251,001 nodes"):
        check.check_topology(len(V), F, AnalysisSettings(area_load=1.0), name="vault")


def test_progress_names_the_size_first_and_a_cancel_stops_between_stages():
    V, E, F = vault(20)
    seen = []
    result = structural_check(V, E, F, TUBE, AnalysisSettings(area_load=1.0), name="vault",
                              progress=lambda fraction, message: seen.append((fraction, message)))
    assert result.summary["members_over_1"] >= 0
    fractions = [f for f, _ in seen]
    assert fractions == sorted(fractions) and fractions[-1] == 1.0 and len(seen) == 6
    assert [m for _, m in seen][3] == "frame: linear buckling"
    assert seen[0][1].startswith("frame: 441 nodes, 2,646 unknowns, about ")
    asked = []

    def cancel():
        asked.append(len(asked))
        return len(asked) == 3                         # at the third stage: the solve
    with pytest.raises(SolveCancelled):
        structural_check(V, E, F, TUBE, AnalysisSettings(area_load=1.0), name="vault",
                         cancel=cancel)
    assert len(asked) == 3


def test_the_edge_count_is_the_distinct_edges():
    """edge_count against the distinct rows of the sorted edge pairs (np.unique axis=0, the
    slow way: the refusal before the form finding waited 5 to 10 s for it) on a grid with
    both diagonals' orientations and a lone triangle, and against the count by hand on the
    huge check's 500 x 500 grid (1.5 million edge pairs)."""
    from TrussWorkbench.analysis.check import edge_count
    n = 7
    idx = np.arange(n * n).reshape(n, n)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), \
        idx[1:, :-1].ravel()
    F = np.vstack([np.column_stack([a, b, c]), np.column_stack([c, d, a]), [[0, 48, 20]]])
    pairs = np.sort(np.vstack([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    assert edge_count(F) == len(np.unique(pairs, axis=0)) == 3 * 36 + 2 * 6 + 3
    assert edge_count(np.zeros((0, 3))) == 0
    n = 501
    idx = np.arange(n * n).reshape(n, n)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), \
        idx[1:, :-1].ravel()
    F = np.vstack([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    assert edge_count(F) == 3 * 500 * 500 + 2 * 500

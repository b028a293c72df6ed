"""The canonical numbering (core/mesh/numbering.py): members are the sorted unique edges,
whatever the order and orientation of the triangles, and a tie among equal values names the
lowest-numbered member in any units."""

import numpy as np
import pytest

from TrussWorkbench.core.errors import TrussError
from TrussWorkbench.core.mesh.numbering import canonical_edges, first_extreme
from TrussWorkbench.core.mesh.surface_mesh import SurfaceMesh
from TrussWorkbench.fabrication.members import Profile, member_table

SQUARE_F = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])   # a fan around node 4


def test_members_of_a_fan_by_hand():
    # the eight edges written out, smaller node first, sorted
    expected = [[0, 1], [0, 3], [0, 4], [1, 2], [1, 4], [2, 3], [2, 4], [3, 4]]
    assert canonical_edges(SQUARE_F, 5).tolist() == expected


def test_members_do_not_depend_on_triangle_order_or_orientation():
    rng = np.random.default_rng(3)
    F = rng.permutation(SQUARE_F, axis=0)
    F = np.array([np.roll(f[::-1] if i % 2 else f, i) for i, f in enumerate(F)])
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 0.1]], float)
    assert canonical_edges(F, 5).tolist() == canonical_edges(SQUARE_F, 5).tolist()
    assert canonical_edges(F, 5).tolist() == SurfaceMesh(V, F).edges.tolist()


def test_first_extreme_takes_the_lowest_index_among_ties():
    one_ulp_less = np.nextafter(0.5, 0.0)
    values = [0.7, 0.5, one_ulp_less, 0.5 * (1 + 1e-6)]
    assert first_extreme(values) == 1                    # 1 and 2 tie: the lower index
    assert first_extreme(values, margin=0.0) == 2        # without the margin: the last digit
    assert first_extreme(values, largest=True) == 0
    assert first_extreme([2.0, 3.0, 3.0 * (1 - 1e-12)], largest=True) == 1
    assert first_extreme(values, among=[3, 0]) == 3
    assert first_extreme([0.0, 0.0, 1.0]) == 0


def test_a_setback_error_names_the_same_member_in_m_and_mm():
    # a row of equal members whose lengths differ in the last digit only, the smallest last
    x = np.array([0.0, 0.1, 0.2, 0.3000000000000001, 0.4])
    V = np.stack([x, np.zeros(5), np.zeros(5)], axis=1)
    E = np.array([[0, 1], [1, 2], [2, 3], [3, 4]])
    names = []
    for scale in (1.0, 1000.0):
        with pytest.raises(TrussError) as error:
            member_table(V * scale, E, Profile("rod", 0.01 * scale), 0.3 * scale)
        names.append(str(error.value).split()[2])
    assert names == ["M0000", "M0000"]

"""Curves over mesh vertices and the validated curve network the solver redistributes along.

The paper (section 3) requires every node to be on at most two curves of the network, with
independent tangents where two curves cross.  A vertex on a boundary curve of the network is
governed by that boundary curve alone (it moves along its side), so inner curves that reach it
do not count there; a corner lies on two boundary curves.

Flat arrays (N nodes over c curves, S segments): ``nodes`` (N,) vertex ids of all curves
concatenated, ``curve_of_node`` (N,), ``offsets`` (c+1,), ``closed`` (c,), ``side`` (c,),
``position_in_curve`` (N,), ``next_node``/``prev_node`` (N,) flat index of the neighbour in the
same curve (wrapping on closed curves, -1 at the ends of open ones), ``segments`` (S, 2) flat
node indices, ``segment_curve`` (S,), ``inner_segment`` (S,) (an open inner curve's segments
but its first and last: the members eq. 31 prescribes), ``drives`` (N,) whether the node's
velocity is the vertex's (False for inner-curve nodes on a boundary-curve vertex),
``vertex_nodes`` (n, 2) the driving flat nodes of each vertex, -1 padded.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import NetworkError

PARALLEL_COSINE = 0.999


@dataclass(frozen=True)
class Curve:
    """A mesh curve: consecutive vertices joined by mesh edges.

    Attributes:
        vertices: (k,) int64 vertex ids in order along the curve.
        closed: the last vertex connects back to the first.
        family: the family it came from ("rows", "diagonals", "boundary", ...).
        side: index of the boundary side it lies on, -1 for an inner curve.
        end_ratio: first segment / last segment at rest of a prescribed curve (eq. 31 holds
            them equal: 1); a clipped lattice's curve keeps the ratio of its layout so that
            its ends do not shear the lattice (core/layouts/outline_patch.py).
    """

    vertices: np.ndarray
    closed: bool = False
    family: str = ""
    side: int = -1
    end_ratio: float = 1.0


class CurveNetwork:
    """A validated set of curves on a mesh, flattened for vectorized sweeps.

    Args:
        curves: list[Curve].
        mesh: the SurfaceMesh they lie on (its positions are the initial ones for the tangent
            test).
        name: what to call the network in messages.
        positions: (n, 3) positions for the tangent test instead of ``mesh.V`` (the parameter
            domain, when the initial mesh is degenerate such as the paper's S = 0).

    Raises:
        NetworkError: no curves, a curve with fewer than two vertices (three if closed), a vertex
            id out of range, a vertex repeated within one curve, consecutive vertices that are
            not a mesh edge, a vertex on three or more curves, or two curves crossing with
            parallel tangents (|cos| > 0.999).
    """

    def __init__(self, curves, mesh, name="network", positions=None):
        curves = list(curves)
        if not curves:
            raise NetworkError(f"{name}: no curves; choose at least one family")
        self.name, self.mesh, self.curves = name, mesh, curves
        self.names = _curve_names(curves)
        n = mesh.vertex_count
        for label, curve in zip(self.names, curves):
            _check_curve(label, curve, n, name)
        counts = np.array([len(c.vertices) for c in curves], dtype=np.int64)
        self.offsets = np.concatenate([[0], np.cumsum(counts)])
        self.nodes = np.concatenate([np.asarray(c.vertices, dtype=np.int64) for c in curves])
        self.closed = np.array([bool(c.closed) for c in curves])
        self.side = np.array([int(c.side) for c in curves], dtype=np.int64)
        self.end_ratio = np.array([float(getattr(c, "end_ratio", 1.0)) for c in curves])
        self.curve_of_node = np.repeat(np.arange(len(curves)), counts)
        self.position_in_curve = np.arange(len(self.nodes)) - self.offsets[self.curve_of_node]
        self._link_nodes(counts)
        self._check_edges()
        self._assign_vertices(n)
        self._check_tangents(mesh.V if positions is None else np.asarray(positions, float))

    @property
    def curve_count(self):
        return len(self.curves)

    @property
    def node_count(self):
        return len(self.nodes)

    def _link_nodes(self, counts):
        first = self.offsets[self.curve_of_node]
        size = counts[self.curve_of_node]
        closed = self.closed[self.curve_of_node]
        position = self.position_in_curve
        self.next_node = np.where(position + 1 < size, first + position + 1,
                                  np.where(closed, first, -1))
        self.prev_node = np.where(position > 0, first + position - 1,
                                  np.where(closed, first + size - 1, -1))
        has_next = self.next_node >= 0
        self.segments = np.stack([np.flatnonzero(has_next), self.next_node[has_next]], axis=1)
        self.segment_curve = self.curve_of_node[self.segments[:, 0]]
        last_position = counts[self.segment_curve] - 2
        open_inner = ~self.closed[self.segment_curve] & (self.side[self.segment_curve] < 0)
        position = self.position_in_curve[self.segments[:, 0]]
        self.inner_segment = open_inner & (position > 0) & (position < last_position)

    def _check_edges(self):
        n = self.mesh.vertex_count
        E = self.mesh.edges
        known = np.sort(E[:, 0] * n + E[:, 1])
        a, b = self.nodes[self.segments[:, 0]], self.nodes[self.segments[:, 1]]
        keys = np.minimum(a, b) * n + np.maximum(a, b)
        where = np.searchsorted(known, keys).clip(0, len(known) - 1)
        missing = np.flatnonzero(known[where] != keys)
        if missing.size:
            s = missing[0]
            raise NetworkError(f"{self.name}: curve {self.names[self.segment_curve[s]]} joins "
                               f"vertices {a[s]} and {b[s]}, which are not a mesh edge; a curve "
                               "must follow mesh edges")

    def _assign_vertices(self, n):
        on_boundary_curve = np.zeros(n, dtype=bool)
        boundary_node = self.side[self.curve_of_node] >= 0
        on_boundary_curve[self.nodes[boundary_node]] = True
        self.drives = boundary_node | ~on_boundary_curve[self.nodes]
        driving = np.flatnonzero(self.drives)
        per_vertex = np.bincount(self.nodes[driving], minlength=n)
        crowded = np.flatnonzero(per_vertex > 2)
        if crowded.size:
            vertex = int(crowded[0])
            at = driving[self.nodes[driving] == vertex]
            labels = [self.names[self.curve_of_node[k]] for k in at]
            families = sorted({self.curves[self.curve_of_node[k]].family for k in at})
            raise NetworkError(
                f"{self.name}: vertex {vertex} lies on {len(at)} curves ({', '.join(labels)}); "
                "a node may be on at most two curves, drop one of the families "
                f"{', '.join(families)}")
        order = driving[np.argsort(self.nodes[driving], kind="stable")]
        vertex = self.nodes[order]
        slot = np.arange(len(order)) - np.searchsorted(vertex, vertex)
        self.vertex_nodes = np.full((n, 2), -1, dtype=np.int64)
        self.vertex_nodes[vertex, slot] = order

    def node_tangents(self, V):
        """(N, 3) unit tangents at the nodes for positions V (n, 3): the normalised mean of the
        unit segments ahead and behind (eq. 18), one-sided at the ends of open curves."""
        P = V[self.nodes]
        ahead = np.zeros_like(P)
        behind = np.zeros_like(P)
        has_next, has_prev = self.next_node >= 0, self.prev_node >= 0
        ahead[has_next] = P[self.next_node[has_next]] - P[has_next]
        behind[has_prev] = P[has_prev] - P[self.prev_node[has_prev]]
        T = _unit(ahead) + _unit(behind)
        return _unit(T)

    def _check_tangents(self, V):
        both = np.flatnonzero((self.vertex_nodes >= 0).all(axis=1))
        if not both.size:
            return
        a, b = self.vertex_nodes[both, 0], self.vertex_nodes[both, 1]
        # two curve ends meeting (a corner) are not a crossing
        through = (self.next_node[a] >= 0) & (self.prev_node[a] >= 0) \
            | (self.next_node[b] >= 0) & (self.prev_node[b] >= 0)
        T = self.node_tangents(V)
        cosine = np.abs(np.einsum("ij,ij->i", T[a], T[b]))
        bad = np.flatnonzero(through & (cosine > PARALLEL_COSINE))
        if bad.size:
            k = bad[np.argmax(cosine[bad])]
            raise NetworkError(
                f"{self.name}: curves {self.names[self.curve_of_node[a[k]]]} and "
                f"{self.names[self.curve_of_node[b[k]]]} cross at vertex {both[k]} with parallel "
                f"tangents (|cos| = {cosine[k]:.4f}); crossing curves must have independent "
                "directions, drop one of them")


def network_from_patch(patch, families, name="network"):
    """The CurveNetwork of the named families of a patch.

    Args:
        patch: a Patch.
        families: family names, e.g. ["diagonals", "antidiagonals", "boundary"].

    Raises:
        NetworkError: an unknown family (listing the allowed ones for the patch's pattern), no
            family, or a network that breaks the rules (see CurveNetwork).
    """
    if isinstance(families, str):
        families = [families]
    families = list(dict.fromkeys(families))
    allowed = list(patch.families)
    if not families:
        raise NetworkError(f"{name}: no families chosen; choose from {', '.join(allowed)}")
    unknown = [f for f in families if f not in patch.families]
    if unknown:
        raise NetworkError(f"{name}: unknown family {unknown[0]!r} for the {patch.pattern} "
                           f"pattern; choose from {', '.join(allowed)}")
    curves = [curve for family in families for curve in patch.families[family]]
    if not curves:
        raise NetworkError(f"{name}: the families {', '.join(families)} hold no curves; "
                           "increase mesh.divisions (or shorten mesh.spacing) or choose "
                           "other families")
    positions = None
    V = patch.mesh.V
    E = patch.mesh.edges
    if patch.topology == "disk" and (np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1) == 0).any():
        # the paper's S = 0 start has no tangents: test crossings in the parameter domain
        positions = np.column_stack([patch.uv, np.zeros(len(patch.uv))])
    return CurveNetwork(curves, patch.mesh, name, positions)


def _curve_names(curves):
    seen, names = {}, []
    for curve in curves:
        family = curve.family or "curve"
        names.append(f"{family}[{seen.get(family, 0)}]")
        seen[family] = seen.get(family, 0) + 1
    return names


def _check_curve(label, curve, n, name):
    vertices = np.asarray(curve.vertices)
    where = f"{name}: curve {label}"
    if vertices.ndim != 1 or not np.issubdtype(vertices.dtype, np.integer):
        raise NetworkError(f"{where}: vertices must be a 1-d integer array")
    minimum = 3 if curve.closed else 2
    if len(vertices) < minimum:
        kind = "a closed" if curve.closed else "an open"
        raise NetworkError(f"{where}: {len(vertices)} vertices, {kind} curve needs at least "
                           f"{minimum}; remove it or refine the mesh")
    if (vertices < 0).any() or (vertices >= n).any():
        raise NetworkError(f"{where}: a vertex id is outside 0..{n - 1}")
    unique, counts = np.unique(vertices, return_counts=True)
    if (counts > 1).any():
        raise NetworkError(f"{where}: vertex {unique[counts > 1][0]} appears twice; a curve must "
                           "not revisit a vertex (make it closed or split it)")


def _unit(X):
    length = np.linalg.norm(X, axis=1, keepdims=True)
    return np.divide(X, length, out=np.zeros_like(X), where=length > 0)


def mean_member_length(V, network):
    """The mean length of the members on the network's curves at V (n, 3): each mesh edge
    between consecutive nodes of a curve (a closed curve's closing one too) counted once, even
    when two families share it.  The target of mode ``length-start-mean`` (core/catalog.py),
    taken on the Coons start."""
    V = np.asarray(V, dtype=np.float64)
    nodes = np.asarray(network.nodes, dtype=np.int64)
    offsets = np.asarray(network.offsets, dtype=np.int64)
    closed = np.asarray(network.closed, dtype=bool)
    starts, ends = [], []
    for k in range(len(offsets) - 1):
        curve = nodes[offsets[k]:offsets[k + 1]]
        starts.append(curve[:-1])
        ends.append(curve[1:])
        if closed[k]:
            starts.append(curve[-1:])
            ends.append(curve[:1])
    a, b = np.concatenate(starts), np.concatenate(ends)
    members = np.unique(np.stack([np.minimum(a, b), np.maximum(a, b)], axis=1), axis=0)
    return float(np.linalg.norm(V[members[:, 1]] - V[members[:, 0]], axis=1).mean())

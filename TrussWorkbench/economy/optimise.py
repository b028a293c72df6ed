"""The economy step: move the nodes a little so that the members fall into fewer cut lengths.

For a number of groups k the unknowns are the node displacements (in the symmetric basis of
symmetry.py: inner nodes in 3-D, boundary nodes along their side curves, corners fixed) and
the k group lengths; members are assigned to groups a whole symmetry orbit at a time.  Two
formulations, both solved by least_squares.solve_least_squares with the analytic sparse
Jacobian of geometry.py:

1. least squares: (L_e - c_g(e)) / tol for every member and w (n_i . (X_i - q_i)) / tol for
   every inner node (its offset from the closest surface point q_i, normal n_i), started from
   the optimal 1-D k-means of the current lengths and alternated with the reassignment of
   every orbit to its nearest group: this finds groups the shape can reach;
2. tolerance: max(0, |L_e - c| - tol) / tol and max(0, |offset| - D) / D as stiff penalties
   plus a pull offset / D towards the surface: the shape nearest the surface with every member
   within the tolerance, started from the least-squares solution.

"auto" searches down from the count the start lengths need (the fewest +-tol windows) while
both limits hold; the next k starts from the last least-squares solution.  A number is
reached by the same descent; when it cannot be, the result at that number is reported as not
met, with the deviation it reached.

Members of prescribed length (the families the form finding made equal) stay together in one
group whose length is pinned to theirs, or, with ``exact_prescribed``, keep their own lengths.

Shapes: V (n, 3), F (m, 3), edges (e, 2).  Lengths in the caller's units; inside, in units
of the tolerance on a fixed grid (``EconomySolver.__init__``), so that m and mm agree.
"""

import dataclasses
import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from ..core.errors import SolveCancelled, TrussError
from ..core.mesh.operators import edge_lengths
from ..core.mesh.projection import ReferenceSurface
from . import geometry, grouping, symmetry as sym
from .least_squares import solve_least_squares

SAFETY = 0.98           # aim at 98 % of each limit: the cut list's window is half-open
SQUARES_WEIGHT = 1.0    # offset against length error in the least squares (both per tol)
PULL_WEIGHT = 0.3       # pull towards the surface in the tolerance formulation (per D)
PENALTY = 30.0          # stiffness of the tolerance formulation's limits
FIXED_WEIGHT = 100.0    # stiffness of prescribed lengths (exact_prescribed)
PIN_WEIGHT = 1000.0     # stiffness of the prescribed group's length
REGULARISATION = 1e-3   # Tikhonov on the displacements, per max_shape_change
SQUARES_ROUNDS = 4      # least-squares solves alternated with the reassignment
TOLERANCE_ROUNDS = 3    # tolerance solves, each from a new closest-point linearisation
ITERATIONS = 30         # residual evaluations per least-squares solve


@dataclass
class EconomySettings:
    """What the economy step aims for.

    Attributes:
        max_groups: "auto" (the fewest the limits allow) or a number of groups >= 1.
        tolerance: every member within +-tolerance of its group's length (> 0).
        max_shape_change: every inner node within this distance of the surface (>= 0).
        symmetry: detect and keep mirror/rotation symmetries.
        exact_prescribed: prescribed members keep their exact lengths; otherwise (the
            default) they stay in one group cut to the prescribed length, within the
            tolerance like every group.
    """
    max_groups: object = "auto"
    tolerance: float = 0.0025
    max_shape_change: float = 0.005
    symmetry: bool = True
    exact_prescribed: bool = False


@dataclass
class EconomyResult:
    """The optimised geometry and what it reached (lengths in the caller's units).

    Attributes:
        V: (n, 3) optimised nodes.
        groups_before: the fewest +-tolerance groups of the start lengths.
        groups_after: groups of the result.
        max_member_deviation: largest |L_e - (min + max) / 2 of its group| of the result.
        max_node_distance: largest distance of an inner node from the surface.
        met: both limits hold at groups_after (and it is max_groups for a number).
        labels: (e,) group of every member; centres: (g,) the groups' (min + max) / 2.
        groups_met: the fewest groups at which both limits held.
        attempts: one dict per k tried (k, met, deviation, distance, seconds).
    """
    V: np.ndarray
    groups_before: int
    groups_after: int
    max_member_deviation: float
    max_node_distance: float
    met: bool
    labels: np.ndarray
    centres: np.ndarray
    groups_met: int = 0
    seconds: float = 0.0
    symmetry_order: int = 1
    target: object = "auto"
    smallest_angle: float = 0.0
    flipped: int = 0
    attempts: list = field(default_factory=list)

    def report(self):
        """The report's ``economy`` section (plain numbers)."""
        return {"groups_before": int(self.groups_before), "groups_after": int(self.groups_after),
                "max_member_deviation": float(self.max_member_deviation),
                "max_node_distance": float(self.max_node_distance), "met": bool(self.met),
                "max_groups": self.target if self.target == "auto" else int(self.target),
                "groups_met": int(self.groups_met), "symmetry_order": int(self.symmetry_order),
                "smallest_angle": float(self.smallest_angle), "flipped": int(self.flipped),
                "seconds": float(self.seconds)}


class EconomySolver:
    """Precomputes the motion, the symmetry and the reference once; ``run`` searches k.

    Args:
        V: (n, 3) form-found nodes; F: (m, 3) triangles; edges: (e, 2) members.
        settings: EconomySettings.
        vertex_side: (n,) side of each boundary node, -1 inside, -2 on a corner (None: free).
        sides: the core Side curves the boundary nodes slide on.
        reference: ReferenceSurface to stay near (default the triangulation V, F itself).
        prescribed: (e,) bool, members of prescribed length (or None).
    """

    def __init__(self, V, F, edges, settings, vertex_side=None, sides=(), reference=None,
                 prescribed=None):
        checked = _checked(settings)
        # The canonical frame: everything below runs in units of the tolerance, the inputs
        # rounded to geometry.POSITION_GRID there, so that the same truss in m or in mm (whose
        # numbers differ in the last digits) gives the same numbers to the search, which
        # amplifies last digits into other groups; results go back in the caller's units.
        self.unit = float(checked.tolerance)
        self.settings = dataclasses.replace(
            checked, tolerance=1.0,
            max_shape_change=float(geometry.snapped(checked.max_shape_change / self.unit)))
        self.caller_V = np.asarray(V, dtype=np.float64).copy()
        self.caller_sides = list(sides)
        self._caller_reference = reference
        V = geometry.snapped(self.caller_V / self.unit)
        self.F = np.asarray(F, dtype=np.int64)
        self.edges = np.asarray(edges, dtype=np.int64)
        self.motion = geometry.NodeMotion(V, vertex_side,
                                          [side.scaled(1.0 / self.unit) for side in sides],
                                          canonical=True)
        self.reference = ReferenceSurface(V, F, name="form-found surface") \
            if reference is None else \
            ReferenceSurface(geometry.snapped(np.asarray(reference.V) / self.unit),
                             reference.F, name="reference surface")
        self.symmetry = sym.identity(len(V))
        if self.settings.symmetry:
            self.symmetry = sym.detect_symmetry(self.motion.V0, self.edges, self.motion.kind,
                                                self.motion.tangent)
        self.B = sym.symmetric_basis(self.symmetry, self.motion.projectors()).tocsr()
        self.columns, self.blocks = geometry.node_blocks(self.B, len(V))
        orbit = sym.member_orbits(self.symmetry, self.edges)
        _, self.orbit_of = np.unique(orbit, return_inverse=True)
        self.orbit_size = np.bincount(self.orbit_of).astype(np.float64)
        self.prescribed = np.zeros(len(self.edges), bool) if prescribed is None else \
            np.asarray(prescribed, dtype=bool).copy()
        self.prescribed_lengths = edge_lengths(self.motion.V0, self.edges)[
            self.prescribed]
        self.prescribed_length = float(self.prescribed_lengths.mean()) \
            if self.prescribed.any() else None
        self.normals0 = geometry.face_normals(self.motion.V0, self.F)
        # sliders stay on their side curves, the surface's own edge, exactly: only inner nodes
        # are measured against the reference (whose boundary is a chord polygon of the curves)
        self.measured = self.motion.kind == geometry.INNER
        self._pinned = None

    def caller_distance(self, V):
        """The largest distance of an inner node of V (caller's units) from the caller's
        surface (0 without inner nodes)."""
        if not self.measured.any():
            return 0.0
        if self._caller_reference is None:
            self._caller_reference = ReferenceSurface(self.caller_V, self.F,
                                                      name="form-found surface")
        return float(self._caller_reference.project(V[self.measured])[2].max())

    def caller_positions(self, z):
        """(n, 3) the nodes of symmetric coordinates z in the caller's units: inner nodes
        scaled back, sliders on the caller's own side curves (exactly), corners where they
        were."""
        X = self.positions(z, exact=True, derivatives=False)[0] * self.unit
        fixed = self.motion.kind == geometry.FIXED
        X[fixed] = self.caller_V[fixed]
        mine, t = self.motion.slider_parameters((self.B @ z).reshape(-1, 3))
        for index, side in enumerate(self.caller_sides):
            on = np.flatnonzero(self.motion.side_of[mine] == index)
            if on.size:
                X[mine[on]] = side.evaluate(t[on])
        return X

    # ------------------------------------------------------------------ the search over k

    def run(self, progress=None, cancel=None):
        """Search the number of groups -> EconomyResult.

        Args:
            progress: optional callable(fraction, message).
            cancel: optional callable() -> bool; SolveCancelled when it returns True.
        """
        start = time.perf_counter()
        L0 = edge_lengths(self.motion.V0, self.edges)
        labels0, _ = grouping.fewest_windows(L0, self.settings.tolerance)
        before = int(labels0.max()) + 1 if len(L0) else 0
        target = self.settings.max_groups
        floor = 1 if target == "auto" else int(target)
        z = np.zeros(self.B.shape[1])
        best = self._state(z, z, labels0, before, met=True)
        attempts, failed = [], None
        k = before - 1
        while k >= floor:
            if cancel is not None and cancel():
                raise SolveCancelled("economy cancelled")
            if progress is not None:
                progress((before - k) / max(before - floor, 1), f"economy: {k} groups")
            t = time.perf_counter()
            state = self._attempt(best["z_squares"], k)
            if not state["met"] and best["z"] is not best["z_squares"]:
                # the least-squares path lost its way: go on from the last result instead
                state = self._attempt(best["z"], k)
            attempts.append({"k": k, "met": state["met"], "deviation": state["deviation"],
                             "distance": state["distance"],
                             "seconds": time.perf_counter() - t})
            if not state["met"]:
                failed = state
                break
            best = state
            k = min(k, state["k"]) - 1
        groups_met, met = best["k"], True
        if target != "auto" and best["k"] > floor:
            # the number asked for is not reached: report the attempt at that number
            if failed["k"] != floor:
                failed = self._attempt(best["z_squares"], floor)
            best, met = failed, failed["met"]
        X = best["X"]
        flipped = int(np.sum(np.einsum("ij,ij->i", geometry.face_normals(X, self.F),
                                       self.normals0) <= 0))
        if progress is not None:
            progress(1.0, f"economy: {best['k']} groups")
        unit = self.unit
        for attempt in attempts:
            attempt["deviation"] *= unit
            attempt["distance"] *= unit
        # what the result reaches, measured on the nodes handed back (in the caller's units,
        # against the caller's surface: within nanometres of the canonical numbers)
        V = self.caller_positions(best["z"])
        centres, deviation = grouping.window_deviation(
            edge_lengths(V, self.edges), best["labels"], best["k"])
        return EconomyResult(
            V=V, groups_before=before, groups_after=best["k"],
            max_member_deviation=deviation, max_node_distance=self.caller_distance(V),
            met=bool(met), labels=best["labels"], centres=centres,
            groups_met=groups_met, seconds=time.perf_counter() - start,
            symmetry_order=self.symmetry.order, target=target,
            smallest_angle=geometry.smallest_angle(X, self.F), flipped=flipped,
            attempts=attempts)

    def _state(self, z_squares, z, labels, k, met):
        """The result of an attempt; a group that lost all its members is dropped (k counts
        the groups that are cut)."""
        X = self.positions(z, exact=True, derivatives=False)[0]
        L = edge_lengths(X, self.edges)
        used, labels = np.unique(labels, return_inverse=True)
        k = len(used)
        centres, deviation = grouping.window_deviation(L, labels, k)
        return {"z_squares": z_squares, "z": z, "X": X, "labels": labels, "k": int(k),
                "centres": centres, "deviation": float(deviation),
                "distance": self.distance(X), "met": bool(met)}

    def distance(self, X):
        """The largest distance of an inner node from the reference (0 without inner nodes)."""
        if not self.measured.any():
            return 0.0
        return float(self.reference.project(X[self.measured])[2].max())

    def positions(self, z, exact=False, derivatives=True):
        """(X (n, 3), dX/du (n, 3, 3) or None) for the symmetric coordinates z (p,)."""
        return self.motion.positions((self.B @ z).reshape(-1, 3), exact, derivatives)

    # ------------------------------------------------------------------ one k

    def _attempt(self, z, k):
        """Optimise for k groups from displacements z -> the state (see ``_state``)."""
        X = self.positions(z, derivatives=False)[0]
        L = edge_lengths(X, self.edges)
        labels, centres = self._initial_groups(L, k)
        for _ in range(SQUARES_ROUNDS):
            z, centres = self._solve(z, labels, centres, self._planes(X), "squares")
            X = self.positions(z, derivatives=False)[0]
            L = edge_lengths(X, self.edges)
            new = self._assign(L, centres)
            if (new == labels).all():
                break
            labels = new
        z_squares, met = z, False
        for _ in range(TOLERANCE_ROUNDS):
            z, centres = self._solve(z, labels, centres, self._planes(X), "tolerance")
            X = self.positions(z, derivatives=False)[0]
            L = edge_lengths(X, self.edges)
            labels = self._assign(L, centres)
            met = self._meets(X, L, labels, k)
            if met:
                break
        return self._state(z_squares, z, labels, k, met)

    def _meets(self, X, L, labels, k):
        s = self.settings
        _, deviation = grouping.window_deviation(L, labels, k)
        if s.exact_prescribed and self.prescribed.any() and \
                np.abs(L[self.prescribed] - self.prescribed_lengths).max() > 1e-3 * s.tolerance:
            return False
        return deviation <= s.tolerance and self.distance(X) <= s.max_shape_change

    def _initial_groups(self, L, k):
        """Optimal k-means of the orbit lengths; the prescribed members in one group whose
        length is pinned to theirs."""
        orbit_length = np.bincount(self.orbit_of, weights=L) / self.orbit_size
        orbit_labels, centres, _ = grouping.kmeans_1d(orbit_length, k, self.orbit_size)
        labels = orbit_labels[self.orbit_of]
        self._pinned = None
        if self.prescribed.any():
            self._pinned = int(np.bincount(labels[self.prescribed]).argmax())
            labels[self.prescribed] = self._pinned
            centres[self._pinned] = self.prescribed_length
        return labels, centres

    def _assign(self, L, centres):
        """Every orbit to the group whose length is nearest its own."""
        orbit_length = np.bincount(self.orbit_of, weights=L) / self.orbit_size
        nearest = np.argmin(np.abs(orbit_length[:, None] - centres[None, :]), axis=1)
        labels = nearest[self.orbit_of]
        if self._pinned is not None:
            labels[self.prescribed] = self._pinned
        return labels

    def _planes(self, X):
        """Closest points q (n, 3) on the reference and their face normals (n, 3) (zero
        normals off the measured nodes)."""
        Q, normals = X.copy(), np.zeros_like(X)
        inner = self.measured
        if inner.any():
            Q[inner], faces, _ = self.reference.project(X[inner])
            normals[inner] = geometry.face_normals(self.reference.V, self.reference.F[faces])
        return Q, normals

    def _solve(self, z, labels, centres, plane, mode):
        """One formulation's minimum in (z, group lengths) -> (z, centres).

        The unknowns go to the solver in units of the tolerance (and the Jacobian with them):
        every residual is dimensionless already, so the solve, its stopping tests included,
        is the same in mm and in m."""
        p, unit = len(z), self.settings.tolerance

        def evaluate(y, jacobian):
            r, J = self._residuals(unit * y[:p], unit * y[p:], labels, plane, mode, jacobian)
            return r, (J * unit if J is not None else None)
        y = solve_least_squares(evaluate, np.concatenate([z, centres]) / unit, ITERATIONS)
        return unit * y[:p], unit * y[p:]

    def _residuals(self, z, centres, labels, plane, mode, jacobian):
        """Residuals (lengths, prescribed, pin, offsets[, pull], regularisation) and their
        sparse Jacobian in (z, centres); mode "squares" or "tolerance" (module docstring)."""
        s = self.settings
        tol = s.tolerance * SAFETY
        D = max(s.max_shape_change, 1e-9 * s.tolerance) * SAFETY
        X, W = self.positions(z, derivatives=jacobian)
        L = edge_lengths(X, self.edges)
        excess = L - centres[labels]
        Q, normals = plane
        offset = np.einsum("ij,ij->i", X - Q, normals)
        if mode == "squares":
            slope = np.ones(len(L))
            r_len = excess / tol
            beta = np.full(len(X), SQUARES_WEIGHT * D / tol)
            r_offset = beta * offset / D
        else:
            over = np.abs(excess) - tol
            slope = np.where(over > 0, PENALTY, 0.0)
            r_len = slope * np.sign(excess) * np.maximum(over, 0.0) / tol
            over = np.abs(offset) - D
            beta = np.where(over > 0, PENALTY, 0.0)
            r_offset = beta * np.sign(offset) * np.maximum(over, 0.0) / D
        fixed = self.prescribed if s.exact_prescribed else np.zeros(len(L), bool)
        r_fixed = FIXED_WEIGHT * (L[fixed] - self.prescribed_lengths[fixed[self.prescribed]]) \
            / tol
        pinned = [] if self._pinned is None else [self._pinned]
        r_pin = PIN_WEIGHT * (centres[pinned] - self.prescribed_length) / tol if pinned \
            else np.zeros(0)
        parts = [r_len, r_fixed, r_pin, r_offset]
        if mode != "squares":
            parts.append(PULL_WEIGHT * offset / D)
        parts.append(REGULARISATION * z / D)
        r = np.concatenate(parts)
        if not jacobian:
            return r, None
        return r, self._jacobian(X, W, labels, len(centres), slope, fixed, pinned, beta,
                                 normals, mode, tol, D, len(r))

    def _jacobian(self, X, W, labels, k, slope, fixed, pinned, beta, normals, mode, tol, D,
                  count):
        """The residuals' sparse Jacobian, assembled once from (row, column, value) triplets
        of per-node blocks (geometry.node_blocks): no sparse products per evaluation."""
        p = self.B.shape[1]
        M = np.einsum("nij,njk->nik", W, self.blocks)
        e = len(labels)
        rows, cols, values = [], [], []

        def add(r, c, v, offset):
            rows.append(r + offset)
            cols.append(c)
            values.append(v)
        r_len, c_len, v_len = geometry.reduced_length_rows(X, M, self.columns, self.edges, tol)
        add(r_len, c_len, v_len * slope[r_len], 0)
        add(np.arange(e), p + labels, -slope / tol, 0)
        offset = e
        if fixed.any():
            rank = np.cumsum(fixed) - 1
            keep = fixed[r_len]
            add(rank[r_len[keep]], c_len[keep], FIXED_WEIGHT * v_len[keep], offset)
            offset += int(fixed.sum())
        if pinned:
            add(np.zeros(1, np.int64), p + np.asarray(pinned, np.int64),
                np.full(1, PIN_WEIGHT / tol), offset)
            offset += 1
        r_n, c_n, v_n = geometry.reduced_normal_rows(normals, M, self.columns, D)
        add(r_n, c_n, v_n * beta[r_n], offset)
        offset += len(X)
        if mode != "squares":
            add(r_n, c_n, PULL_WEIGHT * v_n, offset)
            offset += len(X)
        add(np.arange(p), np.arange(p), np.full(p, REGULARISATION / D), offset)
        return sp.csr_matrix((np.concatenate(values), (np.concatenate(rows),
                                                        np.concatenate(cols))),
                             shape=(count, p + k))


def _checked(settings):
    s = settings
    if s.max_groups != "auto" and (isinstance(s.max_groups, bool) or
                                   not isinstance(s.max_groups, (int, np.integer)) or
                                   s.max_groups < 1):
        raise TrussError(f'economy.max_groups must be "auto" or a whole number >= 1, got '
                         f"{s.max_groups!r}")
    if not (np.isfinite(s.tolerance) and s.tolerance > 0):
        raise TrussError(f"economy.tolerance must be a positive length, got {s.tolerance!r}")
    if not (np.isfinite(s.max_shape_change) and s.max_shape_change >= 0):
        raise TrussError("economy.max_shape_change must be a length >= 0, got "
                         f"{s.max_shape_change!r}")
    return s


def economise(V, F, edges, settings, vertex_side=None, sides=(), reference=None,
              prescribed=None, progress=None, cancel=None):
    """One-shot: ``EconomySolver(...).run(progress, cancel)`` -> EconomyResult."""
    return EconomySolver(V, F, edges, settings, vertex_side=vertex_side, sides=sides,
                         reference=reference, prescribed=prescribed).run(progress, cancel)

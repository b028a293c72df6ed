"""The solver: semi-implicit mean curvature flow with tangential redistribution (paper eq. 13-30),
or the static remeshing of section 5 (beta = 0, projection after every step).

Per step n (geometry scaled to unit size, see ``normalisation``):
1. cotangent weights W and lumped areas M from S^(n-1); v = Delta S = -L S / M on free vertices;
2. the explicit tangential update is stable only up to omega tau of about 1.2 (static) to 1.6
   (flow) and the paper's settings have 5 (omega 800, tau 6.25e-3) and 4.7 (1500, 3.125e-3), so
   a step is done in k = ceil(omega tau / SUBSTEP_LIMIT) sub-steps of dt = tau / k:
   (mean-curvature) k sub-steps of the paper's eq. 13-15, 30 itself,
   (M/dt + L) S_(j+1) = M/dt S_j + M v_T(S_j) on the free vertices, the boundary vertices at
   S_j + dt v_T, with L and M of S^(n-1) factorised once (``_coupled_substeps``).  Its steady
   state L S = M v_T(S) does not depend on dt, so omega keeps its meaning; k = 1 is eq. 13
   exactly (it oscillates at the printed settings, tests/core/test_flow.py), k = 3 diverges
   on Example 2, k = 4 and 5 reach the same state; SUBSTEP_LIMIT 1.0 keeps a margin.
   (static) the sub-steps iterate on the segment lengths with the step's tangents frozen
   (``CurveSweep.rate_model``: dh/dt = R alpha, exact to first order), the points move once
   by the sum of their velocities and are projected onto the reference.
   A vertex moves by at most MAX_MOVE of its smallest triangle altitude per (sub-)step, so a
   far-off start is worked off over several steps instead of folding.  Boundary vertices
   glide in their side's arc length.
A step that flips (normal turned by more than 90 degrees) or collapses a triangle is redone
with twice the sub-steps (twice more at most), then SolverError.  The paper's S = 0 start (all
interior vertices at one point, cotangent weights 0/0) takes its first FLAT_STEPS steps with the
parameter-domain Laplacian and no redistribution.  A prescribed length whose inner members
alone exceed their curve is refused before the first redistribution step.
"""

import math
import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from ..catalog import MODELS, MODES, STEPS, TIME_STEP, check_time_step, curve_modes
from ..errors import NetworkError, SolveCancelled, SolverError
from .linsolve import FreeBlockSystem, spmm
from ..mesh.surface_mesh import SurfaceMesh
from ..mesh.operators import cotangent_weights_from, face_geometry
from .redistribution import CurveSweep, SideGlide, segment_lengths

SUBSTEP_LIMIT = 1.0     # omega * tau per explicit tangential sub-step (measured stable: 1.2)
# ... when boundary nodes of a clipped lattice glide (its "boundary" family prescribed): at
# omega dt = 1.0 the large pentagon example stalls at 1.04 % (800 or 4000 steps alike), at
# 0.94 and below it is exact (docs/numerics.md)
GLIDE_SUBSTEP_LIMIT = 0.8
MAX_SUBSTEPS = 1000     # more per step means omega * tau is a typo, not a setting
RECOVERY_STEPS = 20     # steps that keep the sub-steps of a recovery
FLAT_STEPS = 10         # steps with the parameter-domain Laplacian after an S = 0 start
MAX_MOVE = 0.25         # a step moves a vertex by at most this fraction of its altitudes
COLLAPSE = 1e-10        # a face smaller than this fraction of its initial area has collapsed


@dataclass
class FlowSettings:
    model: str = "mean-curvature"   # "mean-curvature" | "static"
    time_step: float = TIME_STEP    # dimensionless (geometry scaled to unit size)
    steps: int = STEPS
    tolerance: float = 0.0
    mode: str = "none"              # a catalog.MODES name ("none" | "uniform" | "length")
    omega: float = 0.0
    length: float = None            # target member length in the caller's units
    reference_length: float = None  # caller length that becomes 1; None: largest extent
    #                                 of the boundary's bounding box (all vertices if closed)
    # mode "none": "newton" (core/solvers/minimal_surface.py: Newton on the area, stops by
    # itself) | "flow" (this flow in time)
    minimal_surface: str = "newton"


@dataclass
class FlowResult:
    V: np.ndarray
    F: np.ndarray
    steps: int
    seconds: float
    history: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)
    converged: bool = False


def _check_settings(s, network):
    MODELS.check(s.model, "flow.model", SolverError)
    mode = MODES.get(s.mode, "redistribution.mode", SolverError)
    check_time_step(s.time_step, "flow.time_step", SolverError)
    if int(s.steps) < 0:
        raise SolverError(f"flow.steps {s.steps} must be zero or more")
    if mode.curves:
        if network is None:
            raise SolverError(f"redistribution.mode '{s.mode}' needs a curve network; "
                              "choose families or set mode = 'none'")
        if not (s.omega >= 0 and math.isfinite(s.omega)):
            raise SolverError(f"redistribution.omega {s.omega} must be zero or positive")
        substeps = math.ceil(s.omega * s.time_step / SUBSTEP_LIMIT)
        if substeps > MAX_SUBSTEPS:
            raise SolverError(
                f"redistribution.omega * flow.time_step = {s.omega * s.time_step:.4g} needs "
                f"{substeps:.3g} tangential sub-steps per step (at most {MAX_SUBSTEPS}); lower "
                "redistribution.omega or flow.time_step (the paper: omega 800, tau 6.25e-3)")
    if mode.length and not (s.length is not None and s.length > 0):
        raise SolverError(f"redistribution.length must be a positive length in mode "
                          f"'{s.mode}'")
    if s.model == "static" and not mode.curves:
        raise SolverError(f"flow.model 'static' with redistribution.mode '{s.mode}' does "
                          f"nothing; choose mode {curve_modes(chr(39))}")


def normalisation(V, boundary, reference_length):
    """(center (3,), scale) mapping the caller's geometry to unit size: X = (V - center) / scale."""
    anchor = V[boundary] if boundary.any() else V
    low, high = anchor.min(axis=0), anchor.max(axis=0)
    center = 0.5 * (low + high)
    scale = float(reference_length) if reference_length else float((high - low).max())
    if not scale > 0:
        raise SolverError("mesh: the boundary has zero extent; give a real boundary curve")
    return center, scale


class FlowSolver:
    """Precomputes once; ``step()`` advances one time step; ``run()`` does all of them.

    Args:
        patch_or_mesh: a Patch (boundary vertices may glide on its sides) or a SurfaceMesh
            (boundary vertices fixed).
        network: CurveNetwork / flat arrays / list of Curve, or None for mode "none".
        settings: FlowSettings.
        reference: ReferenceSurface for model "static" (``project(P) -> (Q, faces, dist)``).
    """

    def __init__(self, patch_or_mesh, network=None, settings=None, reference=None):
        self.settings = s = settings or FlowSettings()
        _check_settings(s, network)
        patch = None if isinstance(patch_or_mesh, SurfaceMesh) else patch_or_mesh
        mesh = patch_or_mesh if patch is None else patch.mesh
        if s.model == "static" and reference is None:
            raise SolverError("flow.model 'static' needs the reference surface to project on")
        self.patch, self.mesh, self.reference = patch, mesh, reference
        self.F = mesh.F
        n = mesh.vertex_count
        boundary = mesh.boundary_mask
        self.center, self.scale = normalisation(mesh.V, boundary, s.reference_length)
        self.X = (mesh.V - self.center) / self.scale
        self.tau = float(s.time_step)
        self.sweep = None
        if MODES[s.mode].curves:
            target = None if s.length is None else s.length / self.scale
            self.sweep = CurveSweep(network, n, s.mode, s.omega, target)
        sides = list(getattr(patch, "sides", None) or [])
        self.glide = None
        if self.sweep is not None and sides and patch.side_parameter is not None:
            self.glide = SideGlide(self.sweep, sides, patch, self.center, self.scale)
            if self.glide.count == 0:
                self.glide = None
        self.substep_limit = GLIDE_SUBSTEP_LIMIT if self.glide is not None and \
            getattr(patch, "clipped", False) else SUBSTEP_LIMIT
        self.free = ~boundary
        self.pinned = boundary.copy()
        if self.glide is not None:
            self.pinned[self.glide.vertices] = False
        self.moving = ~self.pinned
        self.free_ids = np.flatnonzero(self.free)
        self.fixed_ids = np.flatnonzero(boundary)
        self._build_assembly(n)
        self._state = None
        self._recovery = (1, 0)           # (sub-step factor, until step)
        self._recovered = []              # (step, sub-steps) of the redone steps
        self._reachable_checked = False
        double_area = self._face_state(self.X)[1]
        self.flat_weights = None
        if s.model == "mean-curvature" and not (double_area > COLLAPSE * max(
                double_area.mean(), 1e-300)).all():
            uv = getattr(patch, "uv", None)
            if uv is None:
                raise SolverError(f"mesh '{mesh.name}': degenerate triangles at the start and "
                                  "no parameter domain; start from a Coons patch")
            uv3 = np.column_stack([np.asarray(uv, dtype=float), np.zeros(n)])
            edges, uv_area = self._face_state(uv3)[:2]
            self.flat_weights = self._weights(edges, uv_area)
            # collapse threshold: the parameter-domain areas at the boundary's size
            double_area = uv_area / uv_area.sum() * 2 * self._boundary_area_estimate()
        self.initial_face_area = double_area
        self.step_index = 0
        self.history = {k: [] for k in ("area", "area_change", "length_error",
                                        "length_change", "substeps")}
        self.warnings = []
        self._area = 0.5 * float(self._face_state(self.X)[1].sum())
        self._h = self.sweep.segment_lengths(self.X) if self.sweep is not None else None
        if self.sweep is not None:
            self.free_map = self.sweep.velocity_map(self.free_ids)
            rank = self.system.rank
            self._segment_rows = (rank[self.sweep.seg_va], rank[self.sweep.seg_vb])
            if self.glide is not None:
                self._glide_rows = rank[self.glide.vertices]

    # -- setup ---------------------------------------------------------------------------
    def _build_assembly(self, n):
        F, m = self.F, len(self.F)
        self.system = FreeBlockSystem(F, n, self.free_ids)
        self.solver = self.system.solver
        # corners grouped by vertex (corner k of face f is entry k m + f): per-vertex minima
        self._corner_order = np.argsort(F.T.ravel(), kind="stable")
        self._corner_starts = np.searchsorted(F.T.ravel()[self._corner_order], np.arange(n))
        # vertex-face incidence (n, m): lumped areas and eq. 21 normals are sums over it
        self._vf = sp.csr_matrix((np.ones(3 * m), (F.T.ravel(), np.tile(np.arange(m), 3))),
                                 shape=(n, m))

    def _boundary_area_estimate(self):
        b = self.X[self.mesh.boundary_mask]
        if len(b) < 3:
            return 1.0
        extent = np.sort(b.max(axis=0) - b.min(axis=0))
        return float(extent[-1] * extent[-2])

    # -- one step ------------------------------------------------------------------------
    def _face_state(self, X):
        return face_geometry(X, self.F)

    @staticmethod
    def _weights(edges, A2):
        return cotangent_weights_from(edges, A2)

    def step(self):
        """One time step (the module docstring lists what it does)."""
        s, X = self.settings, self.X
        if self._state is None:
            self._state = self._face_state(X)
        edges, A2, N = self._state
        flat = self.flat_weights is not None and self.step_index < FLAT_STEPS
        w = self.flat_weights if flat else self._weights(edges, A2)
        M = spmm(self._vf, A2 / 6.0)
        flowing = s.model == "mean-curvature"
        stiffness = self.system.stiffness(w) if flowing and self.free_ids.size else None
        if self.sweep is None or flat:
            X_new = self._implicit(X, w, M, stiffness) if flowing else X.copy()
            state = self._face_state(X_new)
            if not flat and self._bad_faces(state, N).any():
                face = int(np.flatnonzero(self._bad_faces(state, N))[0])
                raise SolverError(f"step {self.step_index + 1}: triangle {face} flipped or "
                                  "collapsed; lower flow.time_step")
            self._after_step(X_new, 0, state)
            return
        DS = Xp = None
        if flowing:
            DS = np.zeros_like(X)
            Xp = X.take(self.system.order, axis=0)    # free vertices first (FreeBlockSystem)
            if stiffness is not None:
                LX = self.system.free_laplacian_times(w, stiffness, Xp)
                Mf = M[self.free_ids]
                ok = Mf > 0
                DS[self.free_ids[ok]] = -LX[ok] / Mf[ok, None]
        if not self._reachable_checked:
            self._check_reachable(X)
        base = max(1, math.ceil(s.omega * self.tau / self.substep_limit - 1e-12))
        # after a recovery the doubled sub-steps are kept for RECOVERY_STEPS steps
        factor = self._recovery[0] if self._recovery[1] > self.step_index else 1
        k = base * factor
        for attempt in range(3):
            # a step whose motion flips or collapses a triangle is redone with more sub-steps
            try:
                if DS is not None:
                    X_new, arclength = self._coupled_substeps(
                        X, Xp, N, DS, k, w, M, stiffness)
                else:
                    X_new, arclength = self._substeps(X, N, DS, k)
            except NetworkError:          # the sub-steps closed a segment
                k *= 2
                continue
            state = self._face_state(X_new)
            bad = self._bad_faces(state, N)
            if not bad.any():
                if self.glide is not None:
                    self.glide.commit(arclength)
                if k > base * factor:
                    self._recovery = (k // base, self.step_index + 1 + RECOVERY_STEPS)
                    self._recovered.append((self.step_index + 1, k))
                self._after_step(X_new, k, state)
                return
            k *= 2
        raise SolverError(f"step {self.step_index + 1}: the redistribution flips or collapses "
                          f"triangles; {self._fold_advice(X)}")

    def _bad_faces(self, state, previous_normals):
        """(m,) faces whose normal turned by more than 90 degrees or whose area collapsed."""
        return (np.einsum("ij,ij->i", state[2], previous_normals) <= 0) | \
            (state[1] <= COLLAPSE * self.initial_face_area)

    def _fold_advice(self, X):
        sw = self.sweep
        if sw.target is not None and sw.seg_inner_prescribed.any():
            natural = sw.segment_lengths(X)[sw.seg_inner_prescribed].mean() * self.scale
            return (f"the prescribed length {self.settings.length:g} is too far from the "
                    f"members' current mean {natural:.4g}; choose a length nearer to it")
        return "lower redistribution.omega or flow.time_step"

    def _implicit(self, Xt, w, M, stiffness=None):
        return self.system.solve(w, M, self.tau, Xt, stiffness)

    def _check_reachable(self, X):
        """A prescribed curve whose inner members alone are longer than the whole curve
        cannot be reached: its end segments would have to vanish (report, do not fold)."""
        self._reachable_checked = True
        sw = self.sweep
        if sw.target is None or not sw.prescribed.any():
            return
        total = np.add.reduceat(sw.segment_lengths(X), sw.first_seg_of_curve)
        need = (sw.seg_count - 2) * sw.target
        short = sw.prescribed & (sw.seg_count > 2) & (need >= total)
        if short.any():
            c = int(np.flatnonzero(short)[0])
            raise SolverError(
                f"curve {sw.curve_name(c)}: the prescribed length {self.settings.length:g} "
                f"cannot be reached: its {sw.seg_count[c] - 2} inner members would need "
                f"{need[c] * self.scale:.4g} but the curve is {total[c] * self.scale:.4g} "
                "long; choose a shorter length")

    def _coupled_substeps(self, X, Xp, N, DS, k, w, M, stiffness):
        """(mean-curvature) eq. 13 in k sub-steps of dt = tau / k, the operator frozen at
        S^(n-1) (one factorisation):  (M/dt + L) S_(j+1) = M/dt S_j + M v_T(S_j)  (eq. 14-16,
        30).  alpha_w (eq. 29, 31) is evaluated from the current sub-step's segment lengths; the
        tangents (eq. 18) and beta~ (eq. 20-26) are those of S^(n-1), like the operator: at a
        steady state they are the same, so the steady state is still L S = M v_T(S).

        Why whole sub-steps of eq. 13 and not sub-steps of the tangential motion alone: the
        steady state of eq. 13 is L S = M v_T(S) whatever the time step, i.e. omega (target - h)
        balances the tangential part of the discrete Laplacian with the paper's omega.  Letting
        the segment lengths relax over the sub-steps first (omega dt = 1: they reach the target
        inside the step) and applying the Laplacian once afterwards caps the relaxation rate
        near 1/tau (160) instead of omega (800) and leaves a wider spread.  Example 2, max
        relative deviation of the 200 members for 0.105 / 0.1 / 0.088 (the paper's units,
        extra nodes on gamma_2/gamma_4): 1.5e-3 / 2.1e-3 / 6.6e-3 that way, 6.9e-4 / 9.2e-4 /
        2.4e-3 here (Table 4: 7.5e-4 / 1.2e-3 / 3.0e-3; tests/core/test_example2.py).
        dt omega <= SUBSTEP_LIMIT (1); 1.67 diverges.
        """
        dt = self.tau / k
        glide, sweep, system = self.glide, self.sweep, self.system
        nf = len(self.free_ids)
        solve = system.factorize(w, M, dt, stiffness)
        normals = self._vertex_normals(N)
        P, h, t_ext, T = sweep.geometry(X)
        beta = sweep.beta_tilde(P, t_ext, T, h, normals[sweep.nodes], DS[sweep.nodes])
        # beta~ describes the surface's motion, not the sliding: kept over the sub-steps
        beta_inc = sweep.beta_increments(h, 0.5 * (beta[sweep.seg_a] + beta[sweep.seg_b]))
        cap = MAX_MOVE / dt * self._altitudes()[sweep.nodes]
        low = -cap
        arclength = glide.start() if glide is not None else None
        velocity = self.free_map.set(T, dt)
        va, vb = self._segment_rows
        Xj = Xp.copy()
        for j in range(k):
            if j:
                h = segment_lengths(Xj, va, vb)
                if not h.min() > 0:
                    raise NetworkError("the sub-steps close a segment")
            alpha = sweep.alpha_from(h, beta_inc=beta_inc)
            # a sub-step moves a vertex by at most MAX_MOVE of its smallest altitude
            np.minimum(np.maximum(alpha, low, out=alpha), cap, out=alpha)
            Xj[:nf] += velocity(alpha)
            if glide is not None:
                arclength = glide.advance(arclength, alpha, dt)
                Xj[self._glide_rows] = glide.points(arclength)
            Xj = solve(Xj)
        return Xj.take(system.rank, axis=0), arclength

    def _substeps(self, X, N, DS, k):
        """S~ = S + tau v_T in k explicit sub-steps of the segment lengths (frozen tangents,
        ``CurveSweep.rate_model``): each sub-step costs one alpha recursion and one sparse
        product; the points move once, by the sum of the sub-steps' velocities."""
        dt = self.tau / k
        glide, sweep, free = self.glide, self.sweep, self.free_ids
        normals = self._vertex_normals(N) if DS is not None else None
        h, T, rate, beta_mid = sweep.rate_model(X, self.moving, normals, DS)
        # beta~ describes the surface's motion, not the sliding: kept over the sub-steps
        beta_inc = sweep.beta_increments(h, beta_mid)
        total = np.zeros(len(T))
        for _ in range(k):
            alpha = sweep.alpha_from(h, beta_inc=beta_inc)
            total += alpha
            h = h + dt * spmm(rate, alpha)
            if not h.min() > 0:
                raise NetworkError("the sub-steps close a segment")
        # a vertex moves by at most MAX_MOVE of its smallest triangle altitude per step: three
        # corners moving so cannot turn a (flat) triangle over
        cap = MAX_MOVE / dt * self._altitudes()[sweep.nodes]
        total = np.minimum(np.maximum(total, -cap), cap)
        Xt = X.copy()
        Xt[free] += self.free_map.set(T, dt)(total)
        if self.reference is not None:
            Q = self.reference.project(Xt[free] * self.scale + self.center)[0]
            Xt[free] = (np.asarray(Q) - self.center) / self.scale
        arclength = None
        if glide is not None:
            arclength = glide.advance(glide.start(), total, dt)
            Xt[glide.vertices] = glide.points(arclength)
        return Xt, arclength

    def _altitudes(self):
        """(n,) the smallest altitude of the triangles at each vertex (current state)."""
        edges, A2, _ = self._state
        length = np.sqrt(np.concatenate([np.einsum("ij,ij->i", e, e) for e in edges]))
        altitude = np.tile(A2, 3) / np.maximum(length, 1e-300)      # corner k: A2 / |e_k|
        return np.minimum.reduceat(altitude[self._corner_order], self._corner_starts)

    def _vertex_normals(self, N):
        """(n, 3) eq. 21 from unit face normals N (m, 3)."""
        summed = spmm(self._vf, N)
        norm = np.sqrt(np.einsum("ij,ij->i", summed, summed))[:, None]
        return np.divide(summed, norm, out=np.zeros_like(summed), where=norm > 0)

    def _after_step(self, X_new, substeps, state):
        if not np.isfinite(X_new).all():
            raise SolverError(f"step {self.step_index + 1}: the solution became NaN; "
                              "lower flow.time_step")
        self._state = state
        self.X = X_new
        self.step_index += 1
        area = 0.5 * float(state[1].sum())
        change = abs(area - self._area) / max(area, 1e-300)
        self._area = area
        h_change, error = 0.0, 0.0
        if self.sweep is not None:
            h = self.sweep.segment_lengths(X_new)
            h_change = float(np.max(np.abs(h - self._h)) / h.mean())
            self._h = h
            error = self._length_error(h)
        hist = self.history
        hist["area"].append(area * self.scale ** 2)
        hist["area_change"].append(change)
        hist["length_change"].append(h_change)
        hist["length_error"].append(error)
        hist["substeps"].append(substeps)

    def _length_error(self, h):
        """Max relative length deviation (CurveSweep.length_error); raises when the end
        segments of a prescribed curve shrink towards zero (an unreachable length)."""
        error, short = self.sweep.length_error(h)
        if short is not None and self.step_index > FLAT_STEPS:
            raise SolverError(
                f"curve {self.sweep.curve_name(short)}: the prescribed length "
                f"{self.settings.length:g} cannot be reached (its end segments shrink to "
                "zero); choose a shorter length")
        return error

    # -- the whole run ---------------------------------------------------------------------
    def run(self, progress=None, cancel=None):
        """All steps (or until the tolerance is met) -> FlowResult."""
        s = self.settings
        steps = int(s.steps)
        every = max(1, steps // 100)
        converged = False
        start = time.perf_counter()
        while self.step_index < steps:
            if cancel is not None and cancel():
                raise SolveCancelled(f"solve cancelled at step {self.step_index}")
            self.step()
            n = self.step_index
            if progress is not None and (n % every == 0 or n == steps):
                progress(n, steps, {"area": self.history["area"][-1],
                                    "length_error": self.history["length_error"][-1]})
            if s.tolerance > 0 and n > FLAT_STEPS + 1 and \
                    self.history["area_change"][-1] < s.tolerance and \
                    self.history["length_change"][-1] < s.tolerance:
                converged = True
                break
        self.snap_to_sides()
        seconds = time.perf_counter() - start
        if self._recovered:
            first, most = self._recovered[0][0], max(k for _, k in self._recovered)
            self.warnings.append(
                f"the tangential motion flipped triangles in {len(self._recovered)} step(s) "
                f"(first at step {first}); they were redone with up to {most} sub-steps")
        mode = MODES[s.mode]
        if not mode.curves and s.tolerance > 0 and not converged:
            change = self.history["area_change"][-1] if self.history["area_change"] else 0.0
            self.warnings.append(
                f"the flow did not settle to flow.tolerance {s.tolerance:g} in {steps} steps "
                f"(the area still changed by {change:.3g} per step); raise flow.steps, or use "
                "flow.minimal_surface = 'newton', which stops by itself")
        error = self.history["length_error"][-1] if self.history["length_error"] else 0.0
        if mode.curves and error > 0.01:
            what = mode.goal.format(length=s.length)
            self.warnings.append(f"{what} reached only within {100 * error:.2f} %")
        return FlowResult(V=self.V, F=self.F.copy(), steps=self.step_index, seconds=seconds,
                          history={k: np.asarray(v) for k, v in self.history.items()},
                          warnings=list(self.warnings), converged=converged)

    def snap_to_sides(self):
        """Put the gliding boundary vertices exactly on their sides (inside the steps they
        follow a fine arc-length table of each side, within ~1e-8 of the size)."""
        if self.glide is not None:
            self.X[self.glide.vertices] = self.glide.points(self.glide.s, exact=True)

    @property
    def V(self):
        """(n, 3) the current positions in the caller's units (fixed vertices bit-exact,
        gliding ones evaluated on their sides)."""
        V = self.X * self.scale + self.center
        V[self.pinned] = self.mesh.V[self.pinned]
        if self.glide is not None and self.step_index:
            V[self.glide.vertices] = self.glide.points(self.glide.s, exact=True, caller=True)
        return V


def solve_flow(patch_or_mesh, network=None, settings=None, reference=None, progress=None,
               cancel=None):
    """One-shot: FlowSolver(...).run(progress, cancel) -> FlowResult."""
    return FlowSolver(patch_or_mesh, network, settings, reference).run(progress, cancel)

"""Minimal surfaces by Newton's method on the discrete area, each vertex moving on a fixed line.

The discrete area A(X) of a triangle mesh with fixed boundary has a whole family of nearly
stationary points: triangles sliding tangentially change it at the order of the discretisation
error, so a flow (or a gradient method in all 3n coordinates) drifts and folds triangles
without ever stopping (issue 13: Example 2 lost half its discretisation error to the drift,
the skew quadrilateral's smallest angle fell to 1.2 degrees).  Here the tangential freedom is
removed: every free vertex moves only along the unit normal d_i of the start surface,
X_i(t) = X0_i + t_i d_i, and the area is minimised in the n scalars t, a problem with an
isolated minimum (the discrete Jacobi operator is positive definite on a stable minimal
surface), so the iteration stops by itself.  Surface Evolver's ``hessian`` step makes the same
restriction (``hessian_normal``, on by default).

Per face, with n = x_a x x_b + x_b x x_c + x_c x x_a (twice the area vector), n_k = dn/dt_k
= d_k x (x_(k+1) - x_(k+2)) and d2n/dt_j dt_(j+1) = d_j x d_(j+1):

    dA/dt_k      = (n^ . n_k) / 2
    d2A/dt_j dt_k = [n_j . n_k - (n^ . n_j)(n^ . n_k) + n . d2n/dt_j dt_k] / (2 |n|)

The first two terms form a positive semidefinite Gram matrix G: for d along the face normal
it is the face's cotangent stiffness (Pinkall-Polthier: the Dirichlet energy's Hessian), the
last term couples the surface's curvature.  Each iteration solves H p = -g with the exact H;
where that is no descent direction (far from the minimum) it uses G instead.  A line search
halves the step until the area falls by at least ARMIJO of the predicted decrease.

The lines can meet.  Where the start has a crease (a Coons patch between kinked sides: the
tent vault of issue 22 item 13, its ridge row's normals vertical, its neighbours' tilted
towards it as the ridge sags) or a neck that pinches (rings too far apart), the normals of a
triangle's corners converge, and the minimum along them lies where the triangle has collapsed
or turned over: the old guard (no triangle below 1e-10 of its start area) let the iterations
creep there, two vertices met (2.8e-11 m apart) and the area stalled above the flow's.  So a
trial step is *sound* only while every triangle keeps its orientation (its normal within 90
degrees of its start normal) and at least SHRINK of its start area.  An unsound trial whose
area would pass the Armijo test (the area falls by degenerating the mesh) refuses the step:
Newton stops, on these lines it cannot proceed; an unsound trial that fails the Armijo test
too is an ordinary overshoot and is halved.  After a refusal the mean curvature flow runs
from the start (the same settings, ``flow.minimal_surface = "flow"``: its vertices move
along the current mean curvature, so a crease smooths out), and Newton starts again from the
flow's surface on that surface's normals; it can only lower the flow's area.  The result
carries a warning that says so; if Newton is refused again, the result is the flow's; if the
flow fails too, SolverError (no minimal surface near the start).  No run of the test suite
meets the guard (its trials keep at least 0.59 of their start areas).

Stopping: the Newton decrement g . H^-1 g / 2, the area Newton predicts the next step still
gains, divided by the area, below ``tolerance`` (0: STATIONARITY).  Newton converges
quadratically here (Example 2, 4225 vertices: 1.0e-1, 1.3e-3, 1.6e-6, 1e-11, 3e-21), so the
stationarity test is met far below the discretisation error (about 4e-6 at that size).

The paper's S = 0 start (all interior vertices at one point) has no normals; it is replaced by
the discrete harmonic map of the boundary with the parameter domain's cotangent weights.

Shapes: V (n, 3) float64, F (m, 3) int64; geometry is scaled to unit size internally (the
flow's ``normalisation``), so the tolerance and the result do not depend on units.
"""

import math
import time
from dataclasses import replace

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from ..catalog import MINIMAL_SURFACES, MODES
from ..errors import SolveCancelled, SolverError
from ..mesh.surface_mesh import SurfaceMesh
from ..mesh.operators import cotangent_weights, cross, laplacian_from_weights, vertex_normals
from .flow import FlowResult, FlowSettings, FlowSolver, normalisation

STATIONARITY = 1e-12    # relative Newton decrement that ends a run with tolerance 0
ARMIJO = 1e-4           # a step must gain this fraction of the area its model predicts
HALVINGS = 40           # line-search halvings before the step is given up as rounding
COLLAPSE = 1e-10        # a start face smaller than this fraction of the mean is degenerate
SHRINK = 0.25           # a trial keeping less than this fraction of a face's start area
#                         (on its lines) collapses it: its corners' lines converge
REUSE_BELOW = 1e-5     # relative decrement below which the last factorisation is reused
FAR_FROM_STATIONARY = 1e-4   # a decrement this large after all steps: no minimum near
ROUNDING = 64 * np.finfo(float).eps   # relative area change indistinguishable from rounding


def _face_terms(X, D, F):
    """Area, per-face gradient (m, 3) and Hessian parts G, S (m, 3, 3) in the line
    parameters t of the face's corners (``D`` (n, 3) the lines' unit directions, zero on
    fixed vertices); G is the PSD Gram part, S the curvature coupling."""
    x = [X[F[:, k]] for k in range(3)]
    d = [D[F[:, k]] for k in range(3)]
    n = cross(x[0], x[1]) + cross(x[1], x[2]) + cross(x[2], x[0])
    size = np.sqrt(np.einsum("ij,ij->i", n, n))
    unit = n / np.where(size > 0, size, 1.0)[:, None]
    nk = [cross(d[k], x[(k + 1) % 3] - x[(k + 2) % 3]) for k in range(3)]
    along = np.column_stack([np.einsum("ij,ij->i", unit, nk[k]) for k in range(3)])
    half_inverse = 0.5 / np.where(size > 0, size, np.inf)
    G = np.empty((len(F), 3, 3))
    S = np.zeros((len(F), 3, 3))
    for j in range(3):
        for k in range(j, 3):
            G[:, j, k] = G[:, k, j] = (np.einsum("ij,ij->i", nk[j], nk[k])
                                       - along[:, j] * along[:, k]) * half_inverse
        k = (j + 1) % 3
        S[:, j, k] = S[:, k, j] = np.einsum("ij,ij->i", n, cross(d[j], d[k])) * half_inverse
    return 0.5 * float(size.sum()), 0.5 * along, G, S


def _face_normals_and_areas(X, F):
    a, b, c = (X[F[:, k]] for k in range(3))
    n = cross(b - a, c - a)
    size = np.sqrt(np.einsum("ij,ij->i", n, n))
    return n / np.where(size > 0, size, 1.0)[:, None], size


def harmonic_start(uv, F, V, free):
    """(n, 3) the discrete harmonic map of the fixed vertices' positions: L_uv X = 0 on the
    free vertices, L_uv the cotangent stiffness of the parameter domain uv (n, 2)."""
    uv3 = np.column_stack([np.asarray(uv, dtype=np.float64), np.zeros(len(uv))])
    L = laplacian_from_weights(cotangent_weights(uv3, F), F, len(uv)).tocsr()
    fixed = ~free
    X = np.array(V, dtype=np.float64)
    rhs = -(L[free][:, fixed] @ X[fixed])
    X[free] = splu(L[free][:, free].tocsc()).solve(rhs)
    return X


class MinimalSurfaceSolver:
    """Precomputes once; ``step()`` is one Newton iteration; ``solve()`` runs to stationarity.

    Args:
        patch_or_mesh: a Patch or a SurfaceMesh with a boundary (boundary vertices fixed).
        settings: FlowSettings; ``steps`` is the most iterations, ``tolerance`` the relative
            Newton decrement that ends the run (0: STATIONARITY); the time step is the
            fallback flow's; omega and model are not used.
        fallback: when a step is refused (the lines meet), run the flow and start again from
            its surface (True), or stop there with ``refused`` set (False: the restart).

    Raises:
        SolverError: a closed mesh (no boundary: its area shrinks to nothing), or a start
            without normals and without a parameter domain.
    """

    def __init__(self, patch_or_mesh, settings=None, fallback=True):
        self.settings = s = settings or FlowSettings()
        self.source, self.fallback = patch_or_mesh, fallback
        self.refused = None     # the refused step: {"iteration", "face", "turned"}
        if int(s.steps) < 0:
            raise SolverError(f"flow.steps {s.steps} must be zero or more")
        if not (s.tolerance >= 0 and math.isfinite(s.tolerance)):
            raise SolverError(f"flow.tolerance {s.tolerance} must be zero or positive")
        patch = None if isinstance(patch_or_mesh, SurfaceMesh) else patch_or_mesh
        mesh = patch_or_mesh if patch is None else patch.mesh
        self.mesh, self.F = mesh, mesh.F
        boundary = mesh.boundary_mask
        if not boundary.any():
            raise SolverError(f"mesh '{mesh.name}' is closed: its area has no minimum but a "
                              "point; use the mean curvature flow (flow.minimal_surface = "
                              "'flow') for its time evolution")
        self.center, self.scale = normalisation(mesh.V, boundary, s.reference_length)
        self.free = ~boundary
        self.free_ids = np.flatnonzero(self.free)
        X = (mesh.V - self.center) / self.scale
        normals, size = _face_normals_and_areas(X, self.F)
        if not (size > COLLAPSE * max(size.mean(), 1e-300)).all():
            uv = getattr(patch, "uv", None)
            if uv is None:
                raise SolverError(f"mesh '{mesh.name}': degenerate triangles at the start and "
                                  "no parameter domain; start from a Coons patch")
            X = harmonic_start(uv, self.F, X, self.free)
            normals, size = _face_normals_and_areas(X, self.F)
        self.X0 = X
        self.start_normals, self.start_size = normals, size
        D = vertex_normals(X, self.F)
        D[boundary] = 0.0
        if self.free_ids.size and not (np.einsum("ij,ij->i", D, D)[self.free] > 0.5).all():
            raise SolverError(f"mesh '{mesh.name}': a vertex has no normal (its triangles "
                              "cancel); start from a Coons patch")
        self.D = D
        self.t = np.zeros(len(X))
        self._build_assembly()
        self.step_index = 0
        self.decrement = math.inf
        self._factor = None
        self.area = 0.5 * float(size.sum())
        self.history = {k: [] for k in ("area", "area_change", "decrement", "length_error",
                                        "length_change", "substeps")}

    def _build_assembly(self):
        """The csr pattern of the free block of the (9 m) face entries, and the sparse map from
        those entries (j, k of face f at 9 f + 3 j + k) to its data."""
        F, n = self.F, len(self.X0)
        local = -np.ones(n, dtype=np.int64)
        local[self.free_ids] = np.arange(len(self.free_ids))
        rows = np.repeat(F, 3, axis=1).ravel()
        cols = np.tile(F, (1, 3)).ravel()
        keep = np.flatnonzero((local[rows] >= 0) & (local[cols] >= 0))
        r, c = local[rows[keep]], local[cols[keep]]
        nf = len(self.free_ids)
        key = r * nf + c
        unique, position = np.unique(key, return_inverse=True)
        self._assembly = sp.csr_matrix((np.ones(len(keep)), (position, keep)),
                                       shape=(len(unique), 9 * len(F)))
        self._indices = (unique % nf).astype(np.int32)
        self._indptr = np.searchsorted(unique // nf, np.arange(nf + 1)).astype(np.int32)
        corner_row = local[F.ravel()]
        on = np.flatnonzero(corner_row >= 0)
        # (f, 3 m): sums the per-corner gradient (corner k of face f at 3 f + k) per vertex
        self._gradient = sp.csr_matrix((np.ones(len(on)), (corner_row[on], on)),
                                       shape=(nf, 3 * len(F)))

    def _matrix(self, blocks):
        nf = len(self.free_ids)
        data = self._assembly @ blocks.reshape(-1)
        return sp.csc_matrix((data, self._indices, self._indptr), shape=(nf, nf))

    @property
    def X(self):
        return self.X0 + self.t[:, None] * self.D

    def _area_at(self, t):
        """(area, fault) at line parameters t: fault None when every face keeps its start
        orientation and SHRINK of its start area, else (face, turned) of the worst face."""
        X = self.X0 + t[:, None] * self.D
        normals, size = _face_normals_and_areas(X, self.F)
        turned = np.einsum("ij,ij->i", normals, self.start_normals) <= 0
        kept = size / self.start_size
        fault = None
        if turned.any() or not (kept >= SHRINK).all():
            face = int(np.argmin(np.where(turned, -1.0, kept)))
            fault = (face, bool(turned[face]))
        return 0.5 * float(size.sum()), fault

    def step(self):
        """One Newton iteration: the step, its line search; returns the relative decrement
        of the step (the area it was predicted to gain, over the area)."""
        if not self.free_ids.size:
            self.decrement = 0.0
            self._record(self.area)
            return 0.0
        area, g_face, G, S = _face_terms(self.X, self.D, self.F)
        gradient = self._gradient @ g_face.reshape(-1)
        if not np.abs(gradient).max() > 0:        # a plane, or a minimum to the last bit
            self.decrement = 0.0
            self._record(area)
            return 0.0
        direction = decrease = None
        if self._factor is not None and self.decrement < REUSE_BELOW:
            # near the minimum H changes by the order of the step: the last factor still
            # gives a descent direction that converges about as fast, at a tenth of the cost
            direction = self._factor.solve(-gradient)
            decrease = -float(gradient @ direction)
            if not (decrease > 0 and np.isfinite(direction).all()):
                direction = None
        factored = False
        if direction is None:
            self._factor = None
            for blocks in (G + S, G):
                try:
                    factor = splu(self._matrix(blocks), permc_spec="MMD_AT_PLUS_A")
                except RuntimeError:        # a singular matrix: try the Gram part
                    continue
                factored = True
                p = factor.solve(-gradient)
                predicted = -float(gradient @ p)
                if predicted > 0 and np.isfinite(p).all():
                    direction, decrease, self._factor = p, predicted, factor
                    break
            if direction is None and not factored:
                raise SolverError(f"iteration {self.step_index + 1}: the area's Hessian is "
                                  "singular (the start surface folds); start from a Coons "
                                  "patch")
        if direction is None:
            # G is positive definite: g . G^-1 g <= 0 only when g is rounding noise
            self.decrement = 0.0
            self._record(area)
            return 0.0
        self.decrement = 0.5 * decrease / area
        fraction, t = 1.0, self.t.copy()
        slack = ROUNDING * area          # a step at rounding level is not refused for noise
        for _ in range(HALVINGS):
            t[self.free_ids] = self.t[self.free_ids] + fraction * direction
            new_area, fault = self._area_at(t)
            gains = new_area <= area - ARMIJO * fraction * decrease + slack
            if gains and fault is not None:
                # the area falls by collapsing or turning a triangle over: the minimum on
                # these lines lies past a degenerate mesh (their lines meet)
                self.refused = {"iteration": self.step_index + 1, "face": fault[0],
                                "turned": fault[1]}
                return self.decrement
            if gains:
                self.t = t
                break
            fraction *= 0.5
        else:
            new_area = area             # nothing gained within rounding: stay
        self._record(new_area)
        return self.decrement

    def _record(self, new_area):
        change = abs(new_area - self.area) / max(new_area, 1e-300)
        self.area = new_area
        self.step_index += 1
        h = self.history
        h["area"].append(new_area * self.scale ** 2)
        h["area_change"].append(change)
        h["decrement"].append(self.decrement)
        for key in ("length_error", "length_change", "substeps"):
            h[key].append(0.0)

    def solve(self, progress=None, cancel=None):
        """Iterate until the relative Newton decrement is below the tolerance or ``steps``
        iterations are done -> FlowResult (``warnings`` says when the tolerance was missed).

        progress(iteration, steps, {"area", "decrement"}) after each iteration; cancel()
        polled before each (SolveCancelled when true)."""
        s = self.settings
        steps = int(s.steps)
        tolerance = s.tolerance if s.tolerance > 0 else STATIONARITY
        converged = False
        started = time.perf_counter()
        while self.step_index < steps:
            if cancel is not None and cancel():
                raise SolveCancelled(f"solve cancelled at iteration {self.step_index}")
            decrement = self.step()
            if self.refused is not None:
                break
            if progress is not None:
                progress(self.step_index, steps, {"area": self.history["area"][-1],
                                                  "decrement": decrement})
            if decrement < tolerance:
                converged = True
                break
        if self.refused is not None and self.fallback:
            return self._flow_then_newton(progress, cancel, started)
        warnings = []
        if self.refused is not None:
            warnings.append(f"{self.refusal()}; the result is the last iterate before it")
        elif not converged:
            reached = f"{self.decrement:.3g}" if self.step_index else "not computed"
            far = self.step_index and self.decrement > FAR_FROM_STATIONARY
            warnings.append(
                f"the minimal surface did not reach the stationarity tolerance {tolerance:g} in "
                f"{self.step_index} iterations (relative Newton decrement {reached}); raise "
                f"flow.steps above {self.step_index}" + (
                    "; the area is still falling fast: this boundary may span no minimal "
                    "surface near the start (rings too far apart?)" if far else ""))
        return FlowResult(V=self.V, F=self.F.copy(), steps=self.step_index,
                          seconds=time.perf_counter() - started,
                          history={k: np.asarray(v) for k, v in self.history.items()},
                          warnings=warnings, converged=converged)

    run = solve         # the FlowSolver interface

    def refusal(self):
        """The refused step in words (None when none was): its iteration, the triangle and
        where it is, in the caller's units."""
        if self.refused is None:
            return None
        r = self.refused
        where = ", ".join(f"{c:.4g}" for c in self.V[self.F[r["face"]]].mean(axis=0))
        return (f"Newton's method stopped at iteration {r['iteration']}: its step would "
                f"{'turn over' if r['turned'] else 'collapse'} the triangle at ({where}), "
                "where the lines its vertices move on (the start surface's normals) meet "
                "before the minimum (a crease of the start, or a neck that pinches)")

    def _flow_then_newton(self, progress, cancel, started):
        """After a refused step: the flow from the start, then Newton from the flow's surface
        (on its normals, the iterations left) -> FlowResult with the warning."""
        stopped = self.refusal()
        # all flow.steps (the tolerance is Newton's decrement, not the flow's area change)
        settings = replace(self.settings, minimal_surface="flow", tolerance=0.0)
        flow_progress = None
        if progress is not None:          # "decrement" keeps a two-phase run's first phase
            def flow_progress(step, steps, info=None):
                progress(step, steps, {"area": (info or {}).get("area", math.nan),
                                       "decrement": self.decrement})
        try:
            flowed = FlowSolver(self.source, None, settings).run(flow_progress, cancel)
        except SolverError as error:
            raise SolverError(
                f"the minimal surface: {stopped}; this boundary may span no minimal surface "
                "near the start (rings too far apart?): the mean curvature flow from the "
                f"start failed too ({error})") from None
        left = max(int(self.settings.steps) - self.step_index, 0)
        restart = None
        try:
            restart = MinimalSurfaceSolver(self.mesh.with_vertices(flowed.V),
                                           replace(self.settings, steps=left), fallback=False)
            final = restart.solve(progress, cancel)
        except SolverError as error:       # the flow's surface has no normals to move on
            final, again = flowed, f"Newton could not start from it ({error})"
        else:
            again = None
            if restart.refused is not None:
                final, again = flowed, f"Newton was refused again ({restart.refusal()})"
        what = (f"{stopped}; the mean curvature flow found the surface instead "
                f"({flowed.steps} steps from the start), and ")
        what += (f"{again}: the result is the flow's" if again else
                 f"Newton finished from the flow's surface in {final.steps} iterations")
        what += "; flow.minimal_surface = 'flow' runs the flow alone"
        parts = [self.history, flowed.history] + ([final.history] if final is not flowed
                                                  else [])
        history = {k: np.concatenate([np.asarray(h.get(k, np.full(len(h["area"]), np.nan)),
                                                 dtype=np.float64) for h in parts])
                   for k in self.history}
        steps = self.step_index + flowed.steps + (final.steps if final is not flowed else 0)
        warnings = [what] + list(flowed.warnings) + (list(final.warnings)
                                                     if final is not flowed else [])
        return FlowResult(V=final.V, F=self.F.copy(), steps=steps,
                          seconds=time.perf_counter() - started, history=history,
                          warnings=warnings, converged=final.converged if again is None
                          else flowed.converged)

    @property
    def V(self):
        """(n, 3) the current positions in the caller's units (fixed vertices bit-exact)."""
        V = self.X * self.scale + self.center
        V[~self.free] = self.mesh.V[~self.free]
        return V


def solve_minimal_surface(patch_or_mesh, settings=None, progress=None, cancel=None):
    """One-shot: MinimalSurfaceSolver(patch_or_mesh, settings).solve(progress, cancel)."""
    return MinimalSurfaceSolver(patch_or_mesh, settings).solve(progress, cancel)


def form_finding_solver(patch_or_mesh, network=None, settings=None, reference=None):
    """The solver a form-finding run uses: MinimalSurfaceSolver for a pure minimal surface
    (mode "none", model "mean-curvature", ``settings.minimal_surface`` "newton"), else the
    paper's FlowSolver.  Both have ``run(progress, cancel) -> FlowResult``."""
    s = settings or FlowSettings()
    choice = MINIMAL_SURFACES.check(getattr(s, "minimal_surface", MINIMAL_SURFACES.default),
                                    "flow.minimal_surface", SolverError)
    if not MODES[s.mode].curves and s.model == "mean-curvature" and choice == "newton":
        return MinimalSurfaceSolver(patch_or_mesh, s)
    return FlowSolver(patch_or_mesh, network, s, reference=reference)

"""The built-in solver: a linear 3-D frame (rigid joints, 6 dof per node) or a pin-jointed
truss (3 dof per node, axial members only), assembled vectorized into scipy.sparse.

    solver = FrameSolver(V, E, section, material, fixed, joints="rigid")   # factorised once
    result = solver.solve(P)                                            # any number of loads

Units: N, mm, MPa.  Shapes: V (n, 3), E (m, 2), fixed (n, 6) bool (translations x y z, then
rotations; a pinned truss uses the first three), P (n, 3) nodal forces or (n, 6) with moments.

Local axes of a member: x from node a to node b; y and z any orthonormal pair (the sections
are round, so bending is the same about every axis).  Tension is positive.
"""

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components
from scipy.sparse.linalg import eigsh, splu

from ..core import catalog
from ..core.errors import TrussError

JOINTS = catalog.JOINTS.names          # declared in core/catalog.py
# Softest/stiffest eigenvalue of a pinned truss's free stiffness: below MECHANISM it is one
# (round-off of a singular matrix), below NEAR_MECHANISM nearly one.  Measured: the demo 1.6e-6
# (pinned deflection 40x the rigid one), a 24 x 24 paraboloid grid of rise/span 0.2 7e-5
# (1.4x); the ratio falls with mesh size, so a very fine good shell may warn too.
MECHANISM = 1e-11
NEAR_MECHANISM = 1e-5
# backward error |K u - f| / (|K| |u| + |f|) (infinity norms) of an acceptable solve
BACKWARD_ERROR_LIMIT = 1e-10


def member_frames(V, E):
    """Lengths (m,) and rotations R (m, 3, 3) whose rows are the local x, y, z axes.

    y is perpendicular to x and to the global axis least aligned with x (never parallel)."""
    axis = V[E[:, 1]] - V[E[:, 0]]
    length = np.linalg.norm(axis, axis=1)
    x = axis / length[:, None]
    helper = np.eye(3)[np.argmin(np.abs(x), axis=1)]
    y = np.cross(x, helper)
    y /= np.linalg.norm(y, axis=1)[:, None]
    z = np.cross(x, y)
    return length, np.stack([x, y, z], axis=1)


def local_frame_stiffness(length, EA, EI, GJ):
    """(m, 12, 12) Euler-Bernoulli beam stiffness in local axes, dofs (u v w rx ry rz) x 2."""
    m = len(length)
    L = length
    k = np.zeros((m, 12, 12))
    a, t = EA / L, GJ / L
    b12, b6, b4, b2 = 12 * EI / L ** 3, 6 * EI / L ** 2, 4 * EI / L, 2 * EI / L
    for i, j, s in ((0, 0, a), (6, 6, a), (0, 6, -a), (3, 3, t), (9, 9, t), (3, 9, -t)):
        k[:, i, j] = s
    # bending in the local x-y plane: v (1, 7) and rz (5, 11)
    for i, j, s in ((1, 1, b12), (7, 7, b12), (1, 7, -b12), (1, 5, b6), (1, 11, b6),
                    (5, 7, -b6), (7, 11, -b6), (5, 5, b4), (11, 11, b4), (5, 11, b2),
                    # bending in the local x-z plane: w (2, 8) and ry (4, 10)
                    (2, 2, b12), (8, 8, b12), (2, 8, -b12), (2, 4, -b6), (2, 10, -b6),
                    (4, 8, b6), (8, 10, b6), (4, 4, b4), (10, 10, b4), (4, 10, b2)):
        k[:, i, j] = s
    return k + np.transpose(np.triu(k, 1), (0, 2, 1))    # the entries above give the rest


def local_truss_stiffness(length, EA):
    """(m, 6, 6) axial bar stiffness in local axes (u v w) x 2: only u carries stiffness."""
    k = np.zeros((len(length), 6, 6))
    a = EA / length
    k[:, 0, 0] = k[:, 3, 3] = a
    k[:, 0, 3] = k[:, 3, 0] = -a
    return k


def to_global(k_local, R):
    """T^T k T for T = blockdiag(R, ..., R): (m, 3b, 3b) with b blocks of 3 dofs."""
    m, size = k_local.shape[0], k_local.shape[1]
    blocks = size // 3
    k = k_local.reshape(m, blocks, 3, blocks, 3)
    return np.einsum("mpi,mapbq,mqj->maibj", R, k, R, optimize=True).reshape(m, size, size)


def axial_and_moment(end_forces):
    """(axial (m,) N, tension positive; moment (m,) Nmm, the larger end's resultant) of member
    end forces (m, 2 dof) in local axes (dof 6: a frame; 3: a truss, no moments).  The moment
    is no linear function of the loads: combinations add end forces, then call this."""
    half = end_forces.shape[1] // 2
    axial = end_forces[:, half]
    if half == 6:
        moment = np.maximum(np.hypot(end_forces[:, 4], end_forces[:, 5]),
                            np.hypot(end_forces[:, 10], end_forces[:, 11]))
    else:
        moment = np.zeros(len(end_forces))
    return axial, moment


@dataclass
class FrameResult:
    """Results of one load case.

    Attributes:
        displacement: (n, dof) node translations (mm) and, for a frame, rotations (rad).
        reaction: (n, dof) support reactions (N, Nmm), zero on free dofs.
        axial: (m,) axial force, tension positive (N).
        moment: (m,) the larger of the two end bending moments (resultant, Nmm).
        end_forces: (m, 2*dof) member end forces in local axes.
        warnings: list of strings.
    """
    displacement: np.ndarray
    reaction: np.ndarray
    axial: np.ndarray
    moment: np.ndarray
    end_forces: np.ndarray
    warnings: list = field(default_factory=list)

    @property
    def deflection(self):
        """(n,) length of each node's translation (mm)."""
        return np.linalg.norm(self.displacement[:, :3], axis=1)


class FrameSolver:
    """Assembles and factorises the stiffness once; ``solve(P)`` per load case.

    Args:
        V: (n, 3) node positions (mm).  E: (m, 2) members.
        section: sections.Section.  material: materials.Material.
        fixed: (n, 6) bool, the supported dofs (a node without any is free).
        joints: "rigid" (3-D frame) or "pinned" (axial-only truss).
        name: what to call the structure in messages.
        factorise: False: the stiffness K assembled only, without the supports' and the
            mechanism's checks (buckling's subdivided model: the caller's solver checked them).

    Raises:
        TrussError: no supports, a part of the structure without a support, a mechanism.
    """

    def __init__(self, V, E, section, material, fixed, joints="rigid", name="structure",
                 factorise=True):
        if joints not in JOINTS:
            raise TrussError(f"{name}: joints {joints!r} must be one of {', '.join(JOINTS)}")
        self.V = np.asarray(V, dtype=np.float64)
        self.E = np.asarray(E, dtype=np.int64).reshape(-1, 2)
        self.section, self.material, self.joints, self.name = section, material, joints, name
        self.dof = 6 if joints == "rigid" else 3
        n = len(self.V)
        self.fixed = np.zeros((n, self.dof), dtype=bool)
        fixed = np.asarray(fixed, dtype=bool).reshape(n, -1)
        self.fixed[:, :min(self.dof, fixed.shape[1])] = fixed[:, :self.dof]
        self.warnings = []
        if factorise:
            self._check_supports()
        self.length, self.R = member_frames(self.V, self.E)
        A, I, J = section.area, section.second_moment, section.polar_moment
        if self.dof == 6:
            self.k_local = local_frame_stiffness(self.length, material.E * A, material.E * I,
                                                 material.G * J)
        else:
            self.k_local = local_truss_stiffness(self.length, material.E * A)
        self.K = self._assemble()
        self.free = np.flatnonzero(~self.fixed.ravel())
        if not factorise:
            return
        K_ff = self.K[self.free][:, self.free].tocsc()
        if joints == "pinned":
            self._check_mechanism(K_ff)
        try:
            # K_ff is symmetric positive definite: a symmetric ordering and no pivoting.  The
            # default (COLAMD) fills 2x more and takes 2-4x longer; MMD_AT_PLUS_A with pivoting
            # 300x (6501 members: 0.5, 1.1-1.6 and 154 s measured).
            self._lu = splu(K_ff, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                            options={"SymmetricMode": True})
        except RuntimeError:
            raise TrussError(self._mechanism_message()) from None

    def _check_supports(self):
        n = len(self.V)
        held = self.fixed.any(axis=1)
        if not held.any():
            raise TrussError(f"{self.name}: no supports; fix some nodes (supports on the "
                             "boundary nodes or a node selection)")
        graph = sp.coo_matrix((np.ones(len(self.E)), (self.E[:, 0], self.E[:, 1])), shape=(n, n))
        count, label = connected_components(graph, directed=False)
        unsupported = np.setdiff1d(np.arange(count), np.unique(label[held]))
        if unsupported.size:
            nodes = np.flatnonzero(label == unsupported[0])
            raise TrussError(f"{self.name}: {len(nodes)} nodes (node {nodes[0]} among them) "
                             "form a part without any support; support it or connect it")
        if self.dof == 6:
            for part in range(count):
                self._check_rigid_body(np.flatnonzero(label == part))

    def _check_rigid_body(self, nodes):
        """A connected frame with rigid joints deforms in every mode but the six rigid-body
        motions (t + w x r, w); it is a mechanism exactly when its supports leave one of them
        free: the supported rows of the rigid-body modes must have rank 6."""
        r = self.V[nodes] - self.V[nodes].mean(axis=0)
        size = max(float(np.abs(r).max()), 1e-300)
        r = r / size
        modes = np.zeros((len(nodes), 6, 6))
        modes[:, :3, :3] = np.eye(3)
        x, y, z = r[:, 0], r[:, 1], r[:, 2]
        # w x r: columns for wx, wy, wz
        modes[:, 0, 4], modes[:, 0, 5] = z, -y
        modes[:, 1, 3], modes[:, 1, 5] = -z, x
        modes[:, 2, 3], modes[:, 2, 4] = y, -x
        modes[:, 3:, 3:] = np.eye(3)
        held = modes[self.fixed[nodes]]
        if len(held) < 6 or np.linalg.matrix_rank(held, tol=1e-9) < 6:
            raise TrussError(f"{self.name} is a mechanism: it can move as a rigid body on its "
                             "supports (all in a line or at one point, held in translation "
                             "only); support more nodes or use supports = fixed")

    def _assemble(self):
        return self.assemble(self.k_local)

    def assemble(self, k_local):
        """The global (n dof, n dof) csr matrix of element matrices ``k_local`` (m, 2 dof,
        2 dof) in the members' local axes (the stiffness; buckling's geometric stiffness)."""
        k = to_global(k_local, self.R)
        size = 2 * self.dof
        dofs = (self.E[:, :, None] * self.dof + np.arange(self.dof)).reshape(-1, size)
        rows = np.repeat(dofs, size, axis=1).ravel()
        cols = np.tile(dofs, (1, size)).ravel()
        total = len(self.V) * self.dof
        return sp.csr_matrix((k.ravel(), (rows, cols)), shape=(total, total))

    def _mechanism_message(self):
        return (f"{self.name} is a mechanism with {self.joints} joints: some nodes can move "
                "without resistance; use joints = rigid or support more nodes")

    def _check_mechanism(self, K_ff):
        """Refuse a mechanism; warn about a near-mechanism.  Every dof of a pinned truss is a
        translation, so the eigenvalues of the free stiffness share a unit (N/mm): the softest
        against the stiffest measures how close the structure is to moving freely."""
        if not np.all(K_ff.diagonal() > 0):      # a free dof without any member along it
            raise TrussError(self._mechanism_message())
        largest = eigsh(K_ff, k=1, which="LA", return_eigenvectors=False)[0]
        smallest, mode = eigsh(K_ff, k=1, sigma=-1e-6 * largest, which="LM")
        ratio = float(smallest[0] / largest)
        self.softest_ratio = ratio
        if ratio < MECHANISM:
            raise TrussError(self._mechanism_message())
        if ratio < NEAR_MECHANISM:
            motion = np.zeros(self.fixed.size)
            motion[self.free] = mode[:, 0]
            amplitude = np.linalg.norm(motion.reshape(-1, self.dof)[:, :3], axis=1)
            free_nodes = ~self.fixed.all(axis=1)
            moving = int(np.count_nonzero(amplitude[free_nodes] > 0.1 * amplitude.max()))
            self.warnings.append(
                f"{self.name} is nearly a mechanism with pinned joints (stiffness ratio "
                f"{1 / ratio:.2g}; {moving} of {int(free_nodes.sum())} free nodes move in the "
                "softest mode): its forces and deflections are unreliable; use joints = rigid")

    def solve_free(self, rhs):
        """K_ff^-1 rhs: the factorised free stiffness applied to ``rhs`` (free dofs,)."""
        return self._lu.solve(np.asarray(rhs, dtype=np.float64))

    def solve(self, P):
        """Displacements, reactions and member forces for nodal loads ``P`` (n, 3) or (n, 6)."""
        n = len(self.V)
        P = np.asarray(P, dtype=np.float64).reshape(n, -1)
        loads = np.zeros((n, self.dof))
        loads[:, :min(self.dof, P.shape[1])] = P[:, :self.dof]
        f = loads.ravel()
        u = np.zeros(f.size)
        u[self.free] = self._lu.solve(f[self.free])
        internal = self.K @ u
        residual = np.abs(internal[self.free] - f[self.free]).max(initial=0.0)
        scale = abs(self.K).sum(axis=1).max() * np.abs(u).max() + np.abs(f).max()
        if not (np.all(np.isfinite(u)) and residual <= BACKWARD_ERROR_LIMIT * scale):
            raise TrussError(self._mechanism_message())
        reaction = np.where(self.fixed.ravel(), internal - f, 0.0).reshape(n, self.dof)
        displacement = u.reshape(n, self.dof)
        ue = displacement[self.E].reshape(len(self.E), 2 * self.dof // 3, 3)
        local = np.einsum("mij,mbj->mbi", self.R, ue).reshape(len(self.E), -1)
        end_forces = np.einsum("mij,mj->mi", self.k_local, local)
        axial, moment = axial_and_moment(end_forces)
        return FrameResult(displacement, reaction, axial, moment, end_forces,
                           list(self.warnings))

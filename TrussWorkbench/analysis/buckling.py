"""Linear buckling: the critical load factor alpha_cr of the design loads (EN 1993-1-1 5.2.1),
the smallest lambda > 0 with (K + lambda K_G(N)) phi = 0, K the frame's stiffness and K_G the
geometric stiffness of its members' axial forces N under the loads.

Every rigid-jointed member is cut into DIVISIONS elements for it (one cubic element per member
finds a strut's own buckling between its nodes 21 % too high, two within 0.8 %: 12 and 9.944
against pi^2 EI/L^2 = 9.870 EI/L^2); a pin-jointed truss's bars stay whole (a bar cut in two is
a mechanism at its middle node), its members' own buckling is the member check's chi.  The
eigenproblem is solved for mu = 1 / lambda, -K_G phi = mu K phi with K positive definite
(ARPACK's regular mode with K's factors); the largest mu gives the smallest positive lambda.

    factor, mode = critical_load_factor(V, E, section, material, fixed, axial, joints)

V (n, 3) mm, E (m, 2), fixed (n, 6) bool, axial (m,) N (tension positive): factor is None when
no member is in compression (nothing can buckle); mode (n, 3) the first mode's translations at
the nodes, scaled so that its largest anywhere (inside a member too) is 1.
"""

import numpy as np
from scipy.linalg import eigh
from scipy.sparse.linalg import ArpackError, ArpackNoConvergence, LinearOperator, eigsh

from ..core.errors import TrussError
from .frame import FrameSolver

DIVISIONS = 2
DENSE = 300           # free dofs up to which the eigenproblem is solved dense (LAPACK)
# EN 1993-1-1 5.2.1(3): below 10 second-order effects must be taken into account; below 3 the
# structure is close to buckling under the design load (the "louder" warning)
SECOND_ORDER_LIMIT = 10.0
NEAR_BUCKLING = 3.0


def local_geometric_stiffness(length, axial, dof=6):
    """(m, 2 dof, 2 dof) consistent geometric stiffness of members under ``axial`` (m,) N in
    local axes: the cubic beam's (6/5, L/10, 2L^2/15, -L^2/30) x N / L in both bending
    planes for a frame (dof 6, the sign pattern of local_frame_stiffness), the bar's N / L
    on its transverse translations for a truss (dof 3)."""
    L, N = np.asarray(length, float), np.asarray(axial, float)
    k = np.zeros((len(L), 2 * dof, 2 * dof))
    if dof == 3:
        for i, j, s in ((1, 1, 1), (2, 2, 1), (4, 4, 1), (5, 5, 1), (1, 4, -1), (2, 5, -1)):
            k[:, i, j] = s * N / L
    else:
        a, b, c, d = 6 / 5 * N / L, N / 10, 2 * L * N / 15, -L * N / 30
        # v (1, 7) with rz (5, 11); w (2, 8) with ry (4, 10), its coupling signs flipped
        for i, j, s in ((1, 1, a), (7, 7, a), (1, 7, -a), (1, 5, b), (1, 11, b), (5, 7, -b),
                        (7, 11, -b), (5, 5, c), (11, 11, c), (5, 11, d),
                        (2, 2, a), (8, 8, a), (2, 8, -a), (2, 4, -b), (2, 10, -b), (4, 8, b),
                        (8, 10, b), (4, 4, c), (10, 10, c), (4, 10, d)):
            k[:, i, j] = s
    return k + np.transpose(np.triu(k, 1), (0, 2, 1))


def subdivided(V, E, fixed, axial, divisions):
    """The model with every member cut into ``divisions`` equal elements: (V, E, fixed,
    axial) with the new nodes after the old ones, free."""
    V, E = np.asarray(V, float), np.asarray(E, np.int64)
    if divisions == 1:
        return V, E, fixed, np.asarray(axial, float)
    n, m = len(V), len(E)
    t = np.arange(1, divisions) / divisions
    inner = V[E[:, 0], None] + t[None, :, None] * (V[E[:, 1]] - V[E[:, 0]])[:, None]
    ids = n + np.arange(m * (divisions - 1)).reshape(m, divisions - 1)
    chain = np.column_stack([E[:, 0], ids, E[:, 1]])
    pieces = np.stack([chain[:, :-1], chain[:, 1:]], axis=2).reshape(-1, 2)
    fixed = np.asarray(fixed, bool).reshape(n, -1)
    more = np.zeros((m * (divisions - 1), fixed.shape[1]), dtype=bool)
    return (np.vstack([V, inner.reshape(-1, 3)]), pieces, np.vstack([fixed, more]),
            np.repeat(np.asarray(axial, float), divisions))


class BucklingModel:
    """The subdivided model's stiffness K, assembled once, and K^-1 without factorising it:
    each member's middle node couples to its own two ends only, so its 6 x 6 blocks are
    eliminated exactly, and the condensed stiffness of the member ends is the unsubdivided
    frame's (two cubic elements condense to one, exactly), whose factors ``solver`` has.
    ``factor(axial)`` then costs one eigen-solve per load combination (6501 members: a
    solve with the frame's factors takes a third of the subdivided model's).

    Args:
        solver: the factorised frame.FrameSolver of V, E (its supports checked).
    """

    def __init__(self, V, E, section, material, fixed, joints="rigid", name="structure",
                 solver=None):
        self.V, self.E, self.fixed = V, E, fixed
        self.section, self.material, self.joints, self.name = section, material, joints, name
        self.divisions = DIVISIONS if joints == "rigid" else 1
        self._frame = solver
        self._model = self._start = None

    def _prepared(self):
        if self._model is not None:
            return self._model
        if self._frame is None:
            self._frame = FrameSolver(self.V, self.E, self.section, self.material, self.fixed,
                                      self.joints, name=self.name)
        if self.divisions == 1:
            self._model = self._frame
            self._K = self._frame.K[self._frame.free][:, self._frame.free].tocsc()
            self._inverse = self._frame.solve_free
            return self._model
        if self.divisions != 2:
            raise ValueError("BucklingModel condenses one middle node per member")
        V2, E2, fixed2, _ = subdivided(self.V, self.E, self.fixed, np.zeros(len(self.E)),
                                       self.divisions)
        model = FrameSolver(V2, E2, self.section, self.material, fixed2, self.joints,
                            name=self.name, factorise=False)
        free = model.free
        K = model.K[free][:, free].tocsc()
        ends = len(self._frame.free)             # the middle nodes' dofs come after the ends'
        middle = K[ends:, ends:].tobsr(blocksize=(model.dof, model.dof))
        middle.sort_indices()
        if not np.array_equal(middle.indices, np.arange(len(middle.indices))):
            raise ValueError("the middle nodes' stiffness is not block diagonal")
        block_inverse = np.linalg.inv(middle.data)          # (m, 6, 6)
        coupling = K[:ends, ends:].tocsr()                  # (ends, 6 m)
        coupling_t = coupling.T.tocsr()
        dof = model.dof

        def inverse(rhs):
            """K^-1 rhs by the block elimination of the middle nodes (rhs (free,))."""
            rhs = np.asarray(rhs, dtype=np.float64)
            rhs_end, rhs_mid = rhs[:ends], rhs[ends:].reshape(-1, dof)
            mid = np.einsum("bij,bj->bi", block_inverse, rhs_mid).ravel()
            end = self._frame.solve_free(rhs_end - coupling @ mid)
            rest = rhs_mid - (coupling_t @ end).reshape(-1, dof)
            return np.concatenate([end, np.einsum("bij,bj->bi", block_inverse, rest).ravel()])
        self._model, self._K, self._inverse = model, K, inverse
        return model

    def factor(self, axial):
        """(alpha_cr or None, first mode (n, 3)) of the loads that gave ``axial`` (m,) N."""
        n = len(self.V)
        if not np.any(np.asarray(axial) < 0):
            return None, np.zeros((n, 3))
        solver = self._prepared()
        axial2 = np.repeat(np.asarray(axial, float), self.divisions)
        geometric = solver.assemble(local_geometric_stiffness(solver.length, axial2,
                                                              solver.dof))
        free = solver.free
        A = -geometric[free][:, free].tocsc()
        K = self._K
        inverse = LinearOperator(K.shape, matvec=self._inverse, dtype=np.float64)
        try:
            if len(free) <= DENSE:              # ARPACK needs more vectors than a strut has
                mu, modes = eigh(A.toarray(), K.toarray(), subset_by_index=[len(free) - 1] * 2)
            else:
                # the previous combination's mode starts the next (6501 members, eight
                # combinations: 12 % less time measured)
                mu, modes = eigsh(A, k=1, M=K, Minv=inverse, which="LA", tol=1e-10,
                                  maxiter=5000, v0=self._start)
                self._start = modes[:, 0]
        except (ArpackNoConvergence, ArpackError):
            raise TrussError(f"{self.name}: the buckling analysis did not converge; check the "
                             "supports (a structure near a mechanism has no reliable factor)") \
                from None
        if not mu[0] > 0:
            return None, np.zeros((n, 3))
        motion = np.zeros(solver.fixed.size)
        motion[free] = modes[:, 0]
        translations = motion.reshape(-1, solver.dof)[:, :3]
        largest = np.abs(translations).max()          # over the members' inner nodes too
        mode = translations[:n] / largest if largest > 0 else translations[:n]
        return float(1.0 / mu[0]), mode


def critical_load_factor(V, E, section, material, fixed, axial, joints="rigid", name="structure"):
    """(alpha_cr or None, first mode (n, 3)) of the loads that gave ``axial`` (see module)."""
    return BucklingModel(V, E, section, material, fixed, joints, name).factor(axial)


def buckling_warning(factor, name):
    """The report's warning of an alpha_cr below SECOND_ORDER_LIMIT, or None."""
    if factor is None or factor >= SECOND_ORDER_LIMIT:
        return None
    if factor < NEAR_BUCKLING:
        return (f"{name}: critical load factor {factor:.3g} < {NEAR_BUCKLING:g}: the structure "
                "is close to buckling under the design load and this first-order check is not "
                "valid; stiffen it (more rise, larger tubes, more supports) before any sign-off")
    return (f"{name}: critical load factor {factor:.3g} < {SECOND_ORDER_LIMIT:g} (EN 1993-1-1 "
            "5.2.1): second-order effects are not negligible and this first-order check does "
            "not include them; its utilisations are unconservative")

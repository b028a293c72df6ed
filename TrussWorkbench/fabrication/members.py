"""Members and nodes of a truss from a triangle mesh (numpy only, no FreeCAD).

One member per mesh edge: member id = index of the edge in ``SurfaceMesh.edges`` (sorted
unique, smaller vertex first), so ids are stable for the same patch (the canonical numbering
of ``core/mesh/numbering.py``, the same in `solve` and `run`).  A member runs from node
``E[k, 0]`` to node ``E[k, 1]``.  One node per vertex: node id = vertex index.

Setback rule: a node is a sphere of radius R = node_diameter / 2, a member a cylinder of outer
radius r = diameter / 2 on the line through the two node centres.  The member is cut where its
outer cylinder surface leaves the node sphere, at ``setback = sqrt(R^2 - r^2)`` from the node
centre: the rim of the cut end lies on the sphere and the end face inside it, so member and
node touch without a gap and the member never pokes out of the far side of the node.
``cut_length = node_length - 2 * setback``.
"""

from dataclasses import dataclass, replace

import numpy as np

from ..core.results.cutlist import group_index, group_lengths
from ..core.errors import TrussError
from ..core.mesh.operators import edge_lengths
from ..core.mesh.numbering import first_extreme

PROFILE_KINDS = ("tube", "rod")
# Member and node sizes: FreeCAD's solids fail below about a micrometre ("Wires are not
# coplanar" at 1e-300) and setbacks overflow far above any structure (1e300: "cut length nan").
MIN_SIZE_MM, MAX_SIZE_MM = 1e-3, 1e6
SPEC_KEYS = {"diameter": "truss.diameter", "wall": "truss.wall",
             "node_diameter": "truss.node_diameter"}


def check_sizes(profile, diameter, wall, node_diameter, mm_per_unit=1.0, units="mm",
                keys=SPEC_KEYS, fix="give it in the spec's units"):
    """The one fabrication check of `solve`, `run` and the Truss object, before any solve.

    Args:
        profile: "tube" or "rod" (a rod's wall is not checked).
        diameter, wall, node_diameter: in ``units``; ``mm_per_unit`` converts to mm.
        keys: how to name the three values (spec keys, or the object's properties).

    Raises:
        TrussError: a size outside 0.001 mm .. 1 km, a wall not below half the diameter, or
            nodes not larger than the members (the struts must end inside the nodes).
    """
    values = {"diameter": diameter, "node_diameter": node_diameter}
    if profile == "tube":
        values["wall"] = wall
    for key, value in values.items():
        size_mm = float(value) * mm_per_unit
        if not (np.isfinite(size_mm) and MIN_SIZE_MM <= size_mm <= MAX_SIZE_MM):
            raise TrussError(f"{keys[key]} = {float(value):.6g} {units} is outside "
                             f"{MIN_SIZE_MM:g} mm .. {MAX_SIZE_MM:g} mm (1 km); {fix}")
    if profile == "tube" and not wall < diameter / 2:
        raise TrussError(f"{keys['wall']} must be less than half of {keys['diameter']} "
                         f"({diameter / 2:.6g}), got {wall:.6g}; use profile rod for a solid bar")
    if not node_diameter > diameter:
        raise TrussError(f"{keys['node_diameter']} ({node_diameter:.6g}) must be larger than "
                         f"{keys['diameter']} ({diameter:.6g}) so that the members end inside "
                         "the nodes; enlarge the nodes or thin the members")


def member_label(member_id):
    """The name of a member in the STEP file and the schedules: "M0000", "M0001", ..."""
    return f"M{int(member_id):04d}"


def node_label(node_id):
    """The name of a node: "N0000", ..."""
    return f"N{int(node_id):04d}"


@dataclass(frozen=True)
class Profile:
    """A member cross-section: a round tube (diameter, wall) or a solid round rod (diameter)."""
    kind: str = "tube"
    diameter: float = 1.0
    wall: float = 0.0

    def __post_init__(self):
        if self.kind not in PROFILE_KINDS:
            raise TrussError(f"truss profile '{self.kind}' is unknown; use one of "
                             f"{', '.join(PROFILE_KINDS)}")
        if not (np.isfinite(self.diameter) and self.diameter > 0):
            raise TrussError(f"truss diameter {self.diameter} must be positive")
        if self.kind == "tube" and not (0 < self.wall < self.diameter / 2):
            raise TrussError(f"truss tube wall {self.wall} must be between 0 and half the "
                             f"diameter ({self.diameter / 2}); use profile 'rod' for a solid bar")

    @property
    def outer_radius(self):
        return 0.5 * self.diameter

    @property
    def inner_radius(self):
        """0 for a rod."""
        return self.outer_radius - self.wall if self.kind == "tube" else 0.0

    @property
    def area(self):
        """Cross-section area: pi (R^2 - r_in^2) for a tube, pi R^2 for a rod."""
        return np.pi * (self.outer_radius ** 2 - self.inner_radius ** 2)


def setback(profile, node_diameter):
    """Distance from a node centre to a member's cut end, sqrt(R^2 - r^2) (see module doc).

    Raises:
        TrussError: the member is not thinner than the node (r >= R).
    """
    R, r = 0.5 * float(node_diameter), profile.outer_radius
    if not (np.isfinite(R) and r < R):
        raise TrussError(f"truss node_diameter {node_diameter} must be larger than the member "
                         f"diameter {profile.diameter}; enlarge the nodes or thin the members")
    return float(np.sqrt(R * R - r * r))


@dataclass
class MemberTable:
    """Per-member geometry; all arrays indexed by member id (k members)."""
    ids: np.ndarray          # (k,) int64, 0..k-1
    E: np.ndarray            # (k, 2) int64 node ids
    start: np.ndarray        # (k, 3) centre of node E[:, 0]
    end: np.ndarray          # (k, 3) centre of node E[:, 1]
    direction: np.ndarray    # (k, 3) unit, start -> end
    node_length: np.ndarray  # (k,) node-to-node length
    setback: float           # into each node
    cut_length: np.ndarray   # (k,) node_length - 2 setback

    @property
    def labels(self):
        return [member_label(i) for i in self.ids]


def member_table(V, E, profile, node_diameter):
    """Members of the truss on edges ``E`` of vertices ``V``.

    Args:
        V: (n, 3) node positions.
        E: (k, 2) node ids per member (SurfaceMesh.edges).
        profile: Profile.
        node_diameter: diameter of the node spheres.

    Raises:
        TrussError: a zero-length member or a cut length <= 0, naming the member.
    """
    V = np.asarray(V, dtype=np.float64)
    E = np.asarray(E, dtype=np.int64).reshape(-1, 2)
    back = setback(profile, node_diameter)
    start, end = V[E[:, 0]], V[E[:, 1]]
    node_length = edge_lengths(V, E)
    zero = np.flatnonzero(~(node_length > 0))
    if zero.size:
        k = zero[0]
        raise TrussError(f"truss member {member_label(k)} joins nodes {E[k, 0]} and {E[k, 1]} "
                         "at the same point; the mesh has a collapsed edge")
    cut_length = node_length - 2.0 * back
    short = np.flatnonzero(cut_length <= 0)
    if short.size:
        k = first_extreme(cut_length, among=short)    # a tie: the same member in m and mm
        raise TrussError(f"truss member {member_label(k)} (nodes {E[k, 0]}-{E[k, 1]}) is "
                         f"{node_length[k]:.6g} long between node centres, less than its two "
                         f"setbacks into the nodes ({back:.6g} each, {2 * back:.6g} together); "
                         "use a smaller node_diameter or longer members")
    return MemberTable(ids=np.arange(len(E), dtype=np.int64), E=E, start=start, end=end,
                       direction=(end - start) / node_length[:, None], node_length=node_length,
                       setback=back, cut_length=cut_length)


def perpendicular(direction):
    """(k, 3) unit vectors at right angles to the unit ``direction`` (k, 3): the world axis
    least aligned with each, less its component along it (an IFC placement's RefDirection)."""
    d = np.asarray(direction, dtype=np.float64).reshape(-1, 3)
    axis = np.eye(3)[np.argmin(np.abs(d), axis=1)]
    ref = axis - np.einsum("ij,ij->i", axis, d)[:, None] * d
    return ref / np.linalg.norm(ref, axis=1)[:, None]


@dataclass
class NodeTable:
    """Per-node data for the node schedule (n nodes)."""
    ids: np.ndarray        # (n,) int64
    V: np.ndarray          # (n, 3) positions
    valence: np.ndarray    # (n,) number of members at the node
    members: list          # n arrays (d,) of member ids, ascending
    angles: list           # n arrays (d(d-1)/2,) angles in degrees between members i < j
    min_angle: np.ndarray  # (n,) smallest angle in degrees, nan below valence 2

    @property
    def labels(self):
        return [node_label(i) for i in self.ids]


def node_table(V, E):
    """Valence and the angles between the members at every node (vectorized by padding).

    The angle between two members at a node is the angle between their directions pointing
    away from that node, in degrees in [0, 180].
    """
    V = np.asarray(V, dtype=np.float64)
    E = np.asarray(E, dtype=np.int64).reshape(-1, 2)
    n, k = len(V), len(E)
    node = np.concatenate([E[:, 0], E[:, 1]])
    other = np.concatenate([E[:, 1], E[:, 0]])
    member = np.concatenate([np.arange(k), np.arange(k)])
    order = np.lexsort((member, node))
    node, other, member = node[order], other[order], member[order]
    valence = np.bincount(node, minlength=n).astype(np.int64)
    offsets = np.concatenate([[0], np.cumsum(valence)])
    slot = np.arange(len(node)) - offsets[node]
    width = int(valence.max()) if n and k else 0
    direction = np.zeros((n, max(width, 1), 3))
    vector = V[other] - V[node]
    length = np.linalg.norm(vector, axis=1)
    direction[node, slot] = vector / np.where(length > 0, length, 1.0)[:, None]
    cosine = np.clip(np.einsum("nid,njd->nij", direction, direction), -1.0, 1.0)
    rows, cols = np.triu_indices(max(width, 1), 1)
    pair_angles = np.degrees(np.arccos(cosine[:, rows, cols]))        # (n, pairs)
    valid = cols[None, :] < valence[:, None]                          # j < d implies i < d
    min_angle = np.where(valid, pair_angles, np.inf).min(axis=1, initial=np.inf)
    min_angle[valence < 2] = np.nan
    members = np.split(member, offsets[1:-1]) if n else []
    pair_count = valence * (valence - 1) // 2
    angles = np.split(pair_angles[valid], np.cumsum(pair_count)[:-1]) if n else []
    return NodeTable(ids=np.arange(n, dtype=np.int64), V=V, valence=valence,
                     members=members, angles=angles, min_angle=min_angle)


@dataclass
class Fabrication:
    """Everything a fabricator needs: members, nodes, cut-list groups."""
    profile: Profile
    node_diameter: float
    tolerance: float
    members: MemberTable
    nodes: NodeTable
    groups: list               # list[Group], by increasing length
    group_of_member: np.ndarray  # (k,) int64 index into groups

    def placements(self):
        """Where each member's group prototype (along +Z from 0 to group length) goes.

        Returns:
            origin (k, 3), direction (k, 3): the prototype's z = 0 end and its axis.  The
            prototype is centred on the member, so each end is off its own cut by
            (cut_length - group length) / 2, below tolerance / 2.
        """
        table = self.members
        lengths = np.array([g.length for g in self.groups])[self.group_of_member]
        middle = 0.5 * (table.start + table.end)
        return middle - 0.5 * lengths[:, None] * table.direction, table.direction

    @property
    def group_length_of_member(self):
        """(k,) the nominal length each member is cut to."""
        return np.array([g.length for g in self.groups])[self.group_of_member]

    def scaled(self, factor):
        """The same truss with every length times ``factor`` (e.g. 1000: m -> mm).

        The groups keep their members (no regrouping, so round-off cannot move a member).
        """
        f = float(factor)
        if not (np.isfinite(f) and f > 0):
            raise TrussError(f"truss scale {factor} must be a positive number")
        m, n = self.members, self.nodes
        profile = Profile(self.profile.kind, self.profile.diameter * f, self.profile.wall * f)
        members = replace(m, start=m.start * f, end=m.end * f, node_length=m.node_length * f,
                          setback=m.setback * f, cut_length=m.cut_length * f)
        groups = [replace(g, length=g.length * f, min=g.min * f, max=g.max * f,
                          total=g.total * f) for g in self.groups]
        return replace(self, profile=profile, node_diameter=self.node_diameter * f,
                       tolerance=self.tolerance * f, members=members,
                       nodes=replace(n, V=n.V * f), groups=groups)


def fabricate(V, E, profile, node_diameter, tolerance):
    """Member table, node table and cut-list groups of the truss on mesh edges ``E``."""
    members = member_table(V, E, profile, node_diameter)
    groups = group_lengths(members.cut_length, tolerance, members.ids)
    return Fabrication(profile=profile, node_diameter=float(node_diameter),
                       tolerance=float(tolerance), members=members, nodes=node_table(V, E),
                       groups=groups, group_of_member=group_index(groups, len(members.ids)))


def profile_of(kind, diameter, wall):
    """The Profile of a truss's inputs (a spec's [truss] or a Truss object's properties): a
    rod has no wall.  TrussError for a size it cannot take."""
    return Profile(kind=kind, diameter=float(diameter),
                   wall=float(wall or 0.0) if kind == "tube" else 0.0)


def fabricate_truss(V, E, profile, diameter, wall, node_diameter, group_tolerance):
    """``fabricate`` of a truss given as its inputs (lengths in one unit).  The one fabrication
    of both paths (`solve --out`; the Truss object, whose tables `run` writes, builds the same
    ``profile_of`` first, to refuse a bad size before it reads its surface)."""
    return fabricate(V, E, profile_of(profile, diameter, wall), float(node_diameter),
                     float(group_tolerance))


def truss_section(fab):
    """The report's ``truss`` section of a Fabrication, lengths in its units: members, nodes,
    cut-list groups, the profile and the setback.  The one section of both paths (`solve
    --out`, and `run`, which adds the STEP file's ``step_bytes``; docs/spec.md, "The
    report")."""
    return {"members": int(len(fab.members.ids)), "nodes": int(len(fab.nodes.ids)),
            "groups": int(len(fab.groups)), "profile": str(fab.profile.kind),
            "setback": float(fab.members.setback)}

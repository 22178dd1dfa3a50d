"""Meshing a :class:`~flexarm.model.Frame`: nodes, element connectivity, DOF numbering and the
Boolean matrix B of Eq. 4.

Node k carries the global DOF ``3k, 3k + 1, 3k + 2`` = (u, v, theta) in X-Y. Nodes are numbered
in the order the members are walked, so a chain of arms is numbered from the base to the tip
(the paper's "9 nodes" model is nodes 0..8).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import ClassVar

import numpy as np
import scipy.sparse as sp

from . import spec
from .model import Frame, Manipulator
from .structure import NODE_DOFS


@dataclass(frozen=True, eq=False)
class Mesh:
    """A meshed frame. Arrays of per-element properties have one entry per element."""

    coords: np.ndarray  # (n_nodes, 2) node positions (m)
    connectivity: np.ndarray  # (n_elements, 2) start and end node of each element
    E: np.ndarray
    rho: np.ndarray
    area: np.ndarray
    inertia: np.ndarray
    poisson: np.ndarray
    kappa: np.ndarray
    member: np.ndarray  # (n_elements,) index of the frame member each element belongs to
    frame_nodes: np.ndarray  # (n_frame_nodes,) mesh node of each frame node
    fixed: np.ndarray  # (n_dof,) bool, True where a support fixes the DOF
    point_masses: np.ndarray  # (n_nodes, 2) lumped mass (kg) and rotary inertia (kg m^2)
    point_springs: np.ndarray  # (n_nodes, 3) grounded spring on u, v (N/m), theta (N m/rad)
    point_loads: np.ndarray  # (n_nodes, 3) static nodal load fx, fy (N), moment (N m)
    #: Out-of-plane second moment and torsion constant J (m^4) per element, NaN where the
    #: member has none (:mod:`flexarm.out_of_plane`).
    inertia_out: np.ndarray | None = None
    torsion_constant: np.ndarray | None = None

    #: Which motion the DOF describe; the names of a node's three DOF.
    plane: ClassVar[str] = "in"
    dof_names: ClassVar[tuple[str, ...]] = NODE_DOFS

    def nodal_masses(self) -> np.ndarray:
        """(n_nodes, 3) lumped mass on each DOF of each node: m, m and the rotary inertia."""
        m, j = self.point_masses.T
        return np.column_stack([m, m, j])

    def rigid_fields(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """(n, 3 DOF, 3 motions) the rigid motions of nodes at (x, y) (about their centroid):
        two translations and the spin, on (u, v, theta)."""
        fields = np.zeros((len(x), 3, 3))
        fields[:, 0, 0] = fields[:, 1, 1] = fields[:, 2, 2] = 1.0
        fields[:, 0, 2], fields[:, 1, 2] = -(y - y.mean()), x - x.mean()
        return fields

    def near_node_transfer(self) -> np.ndarray:
        """(n_elements, 3, 3) A: the rigid motion ``A q1`` of each element's near node at its
        far node, in local axes: ``(u1, v1 + L theta1, theta1)``."""
        A = np.zeros((self.n_elements, 3, 3))
        A[:, [0, 1, 2], [0, 1, 2]] = 1.0
        A[:, 1, 2] = self.length
        return A

    @property
    def loaded(self) -> bool:
        """True if the frame carries static nodal loads (:meth:`Frame.add_load`): its modal
        analysis is then prestressed by them."""
        return bool(self.point_loads.any())

    @property
    def n_nodes(self) -> int:
        return len(self.coords)

    @property
    def n_elements(self) -> int:
        return len(self.connectivity)

    @property
    def n_dof(self) -> int:
        return 3 * self.n_nodes

    @property
    def restrained(self) -> np.ndarray:
        """(n_dof,) bool, True where a support fixes the DOF or a grounded spring holds it:
        the DOF on which no rigid-body motion can take place."""
        return self.fixed | (self.point_springs.ravel() > 0.0)

    @cached_property
    def free_dofs(self) -> np.ndarray:
        """Indices of the DOF left free by the supports (computed once, read-only)."""
        return _read_only(np.flatnonzero(~self.fixed))

    @cached_property
    def element_dofs(self) -> np.ndarray:
        """(n_elements, 6) global DOF of each element, in local order (u1 v1 t1 u2 v2 t2)."""
        return _read_only((3 * self.connectivity[:, :, None] + np.arange(3)).reshape(-1, 6))

    @cached_property
    def length(self) -> np.ndarray:
        """Length of each element (m): its member's length over its number of elements."""
        d, count = self._chords
        return _read_only(np.hypot(d[:, 0], d[:, 1]) / count)

    @cached_property
    def beta(self) -> np.ndarray:
        """Angle of each element with the X axis (rad): that of its (straight) member."""
        d, _ = self._chords
        return _read_only(np.arctan2(d[:, 1], d[:, 0]))

    @cached_property
    def _chords(self):
        return self._member_chords()

    def _member_chords(self):
        """Per element, the vector from its member's first node to its last, and the member's
        number of elements.

        The elements of a member are collinear and equal by construction; taking their
        geometry from the member's end nodes rather than from the interior node coordinates
        keeps each member exactly straight, free of the 1e-16 rad kinks that rounding of the
        interior coordinates would add (they cost the lowest frequency up to ~1e-10, relative).
        """
        k = self.member
        first = np.ones(len(k), dtype=bool)
        first[1:] = k[1:] != k[:-1]
        starts = np.flatnonzero(first)  # first element of each run
        ends = np.append(starts[1:], len(k)) - 1
        chord = self.coords[self.connectivity[ends, 1]] - self.coords[self.connectivity[starts, 0]]
        run = np.repeat(np.arange(len(starts)), ends - starts + 1)
        return chord[run], (ends - starts + 1)[run].astype(float)


def _read_only(a: np.ndarray) -> np.ndarray:
    """``a``, made read-only: a Mesh computes these once and shares them."""
    a.flags.writeable = False
    return a


#: The Mesh field of each section property and the Arm (Member) attribute it comes from.
_SECTION_FIELDS = {
    "E": "E",
    "rho": "rho",
    "area": "area",
    "inertia": "inertia",
    "poisson": "poisson",
    "kappa": "shear_coefficient",
    "inertia_out": "inertia_out",
    "torsion_constant": "torsion_constant",
}


def mesh_frame(frame: Frame) -> Mesh:
    """Divide every member of ``frame`` into its equal elements and number nodes and DOF."""
    if not frame.members:
        raise ValueError("the frame has no members: add at least one with Frame.add_member")
    xy = np.asarray(frame.nodes, dtype=float)
    mesh_id = np.full(len(xy), -1)
    blocks: list[np.ndarray] = []  # node coordinates, in mesh order, a member's interior at once
    chains: list[np.ndarray] = []
    count = 0

    def node(frame_node):
        nonlocal count
        if mesh_id[frame_node] < 0:
            mesh_id[frame_node] = count
            blocks.append(xy[frame_node][None])
            count += 1
        return mesh_id[frame_node]

    elements = np.array([m.elements for m in frame.members])
    for m in frame.members:
        first = node(m.start)
        t = np.arange(1, m.elements)[:, None] / m.elements
        interior = np.arange(count, count + m.elements - 1)
        blocks.append((1 - t) * xy[m.start] + t * xy[m.end])
        count += m.elements - 1
        chains.append(np.concatenate([[first], interior, [node(m.end)]]))

    for lonely in np.flatnonzero(mesh_id < 0):  # nodes no member touches still get DOF
        node(lonely)

    member_of = np.repeat(np.arange(len(frame.members)), elements)
    coords = np.concatenate(blocks)
    conn = np.concatenate([np.column_stack([c[:-1], c[1:]]) for c in chains])

    def prop(name):  # per member, then per element: the same floats, one array operation
        return np.array([getattr(m, name) for m in frame.members], dtype=float)[member_of]

    sections = {field: prop(name) for field, name in _SECTION_FIELDS.items()}

    n_nodes = len(coords)
    fixed = np.zeros(3 * n_nodes, dtype=bool)
    for fnode, dofs in frame.supports.items():
        fixed[3 * mesh_id[fnode] : 3 * mesh_id[fnode] + 3] = dofs
    masses = np.zeros((n_nodes, 2))
    for fnode, (mass, j) in frame.masses.items():
        masses[mesh_id[fnode]] += (mass, j)
    springs = np.zeros((n_nodes, 3))
    for fnode, ks in frame.springs.items():
        springs[mesh_id[fnode]] += ks
    loads = np.zeros((n_nodes, 3))
    for fnode, load in frame.loads.items():
        loads[mesh_id[fnode]] += load

    return Mesh(
        coords=coords,
        connectivity=conn.astype(int),
        **sections,
        member=member_of,
        frame_nodes=mesh_id.copy(),
        fixed=fixed,
        point_masses=masses,
        point_springs=springs,
        point_loads=loads,
    )


def mesh_manipulator(robot: Manipulator, elements_per_arm: int) -> Mesh:
    """The mesh of ``robot.to_frame(elements_per_arm)`` by array operations on the chain: the
    same nodes, numbering and floats as :func:`mesh_frame` of that frame (base node 0, each
    arm's interior, then its far joint), without building the frame."""
    n, joints = int(spec.check("elements_per_arm", elements_per_arm)), robot.joints
    n_arms, n_nodes = robot.n_arms, robot.n_arms * n + 1
    t = (np.arange(1, n)[:, None] / n)[None]
    interior = (1 - t) * joints[:-1, None] + t * joints[1:, None]  # mesh_frame's, per arm
    coords = np.concatenate([joints[:-1, None], interior], axis=1).reshape(-1, 2)
    member = np.repeat(np.arange(n_arms), n)
    frame_nodes = np.arange(n_arms + 1) * n
    fixed = np.zeros((n_nodes, 3), dtype=bool)
    fixed[0] = {"clamped": (True, True, True), "free": (False, False, False)}.get(
        robot.base, (True, True, False)
    )
    masses, springs, loads = np.zeros((n_nodes, 2)), np.zeros((n_nodes, 3)), np.zeros((n_nodes, 3))
    masses[0, 1] = robot.hub_inertia
    if robot.joint_masses:
        masses[frame_nodes[1:-1]] = robot.joint_masses
    masses[-1] += (robot.tip_mass, robot.tip_inertia)
    if robot.base == "spring":
        springs[0, 2] = robot.base_stiffness
    loads[-1] = robot.tip_load

    def prop(name):  # per arm, then per element, as mesh_frame's
        return np.array([getattr(a, name) for a in robot.arms], dtype=float)[member]

    return Mesh(
        coords=np.concatenate([coords, joints[-1:]]),
        connectivity=np.column_stack([np.arange(n_nodes - 1), np.arange(1, n_nodes)]),
        **{field: prop(name) for field, name in _SECTION_FIELDS.items()},
        member=member,
        frame_nodes=frame_nodes,
        fixed=fixed.ravel(),
        point_masses=masses,
        point_springs=springs,
        point_loads=loads,
    )


def mesh_model(model, elements_per_arm=None, nodes=None) -> Mesh:
    """Mesh a :class:`Manipulator` (with ``elements_per_arm`` or ``nodes``) or a :class:`Frame`;
    a :class:`Mesh` is returned as it is."""
    if isinstance(model, Manipulator):
        return mesh_manipulator(model, model.elements_per_arm(elements_per_arm, nodes))
    if isinstance(model, Frame | Mesh):
        if elements_per_arm is not None or nodes is not None:
            raise ValueError(
                "nodes and elements_per_arm apply to a Manipulator; a Frame's members set "
                "their own number of elements (Frame.add_member(..., elements=n))"
            )
        return model if isinstance(model, Mesh) else mesh_frame(model)
    raise TypeError(f"model must be a flexarm Manipulator or Frame, got {type(model).__name__}")


def boolean_matrix(mesh: Mesh) -> sp.csr_matrix:
    """The Boolean (localization) matrix B of Eq. 4, shape (6 n_elements, n_dof).

    Row ``6e + a`` has a single 1 in the column of the global DOF that local DOF ``a`` of
    element ``e`` is attached to, so that ``q_unassembled = B q``.
    """
    rows = np.arange(6 * mesh.n_elements)
    cols = mesh.element_dofs.ravel()
    data = np.ones(rows.size)
    return sp.csr_matrix((data, (rows, cols)), shape=(rows.size, mesh.n_dof))


def rigid_body_modes(mesh: Mesh) -> np.ndarray:
    """A basis of the rigid-body motions the supports leave free, shape (n_dof, n_rigid).

    Every connected piece of the frame has three rigid motions in the plane (two translations
    and a spin about the piece's centroid); the supports and grounded springs of that piece
    keep the combinations that vanish on every supported or sprung DOF (the null space of
    those rows: a spring of any stiffness k > 0 stores energy, so its DOF moves no rigid
    body). Joints are rigid, so nothing else moves without strain. The basis comes from the
    geometry alone, so solvers' eigenvalues can be checked against it, never the other way
    round.
    """
    n = mesh.n_nodes
    n_pieces, piece = pieces(mesh)
    fixed = mesh.restrained.reshape(n, 3)
    basis = []
    held = np.all(fixed, axis=1)  # a node with all three DOF held stops its piece exactly
    for p in range(n_pieces):
        nodes = np.flatnonzero(piece == p) if n_pieces > 1 else np.arange(n)
        if held[nodes].any():  # its rows (1 0 -y; 0 1 x; 0 0 1) have rank 3: no motion left
            continue
        x, y = mesh.coords[nodes].T
        fields = mesh.rigid_fields(x, y)  # node, DOF (u, v, theta), motion (tx, ty, spin)
        rows = fields[fixed[nodes]]  # (n_supported_dof, 3)
        free = _null_space(rows) if len(rows) else np.eye(3)
        if free.shape[1]:
            full = np.zeros((mesh.n_dof, free.shape[1]))
            full[(3 * nodes[:, None] + np.arange(3)).ravel()] = (fields @ free).reshape(
                -1, free.shape[1]
            )
            full[mesh.fixed] = 0.0  # they vanish there; drop the null space's rounding
            basis.append(full)
    return np.hstack(basis) if basis else np.zeros((mesh.n_dof, 0))


def pieces(mesh: Mesh) -> tuple[int, np.ndarray]:
    """The connected pieces of the frame: their number and each node's piece (scipy's
    connected components; a chain numbered from one end, as a Manipulator's mesh, is one
    piece without the graph search)."""
    n = mesh.n_nodes
    conn = mesh.connectivity
    if len(conn) == n - 1 and np.array_equal(conn, np.arange(n - 1)[:, None] + [0, 1]):
        return 1, np.zeros(n, dtype=np.int32)
    from scipy.sparse.csgraph import connected_components

    edges = sp.coo_matrix((np.ones(len(conn)), (conn[:, 0], conn[:, 1])), shape=(n, n))
    return connected_components(edges, directed=False)


def rigid_body_count(mesh: Mesh) -> int:
    """Number of rigid-body modes the supports leave free (:func:`rigid_body_modes`): the
    dimension of the null space of the supported K, counted from the geometry alone.

    >>> from flexarm import paper_manipulator
    >>> [rigid_body_count(mesh_model(paper_manipulator(base=b), nodes=9))
    ...  for b in ("clamped", "pinned", "free")]
    [0, 1, 3]
    >>> rigid_body_count(mesh_model(paper_manipulator(base="spring", base_stiffness=1e3), nodes=9))
    0
    """
    return rigid_body_modes(mesh).shape[1]


def _null_space(rows: np.ndarray) -> np.ndarray:
    """Basis (3, k) of the vectors c with ``rows @ c = 0``.

    The rows hold 0, 1 and lever arms (m): each motion's column is taken per unit of its
    largest entry (the spin's: its largest lever arm) and every row scaled to unit length, so
    the rank test is free of the units.
    """
    arm = np.abs(rows).max(axis=0)
    scale = np.where(arm > 0, 1.0 / np.where(arm > 0, arm, 1.0), 1.0)
    a = rows * scale
    a = a / np.linalg.norm(a, axis=1, keepdims=True).clip(1e-300)
    _, s, vt = np.linalg.svd(a)
    rank = int((s > 1e-9).sum())
    return scale[:, None] * vt[rank:].T


def element_count(model, elements_per_arm=None, nodes=None) -> int:
    """Number of elements :func:`mesh_model` would make, computed without meshing."""
    if isinstance(model, Manipulator):
        return model.n_arms * model.elements_per_arm(elements_per_arm, nodes)
    if isinstance(model, Frame):
        return sum(m.elements for m in model.members)
    if isinstance(model, Mesh):
        return model.n_elements
    raise TypeError(f"model must be a flexarm Manipulator or Frame, got {type(model).__name__}")


def massless_free_dofs(mesh: Mesh) -> str:
    """The free DOF with neither stiffness nor mass, in words ("" if none): DOF of nodes that
    no element touches and whose point mass (u, v) or rotary inertia (theta) is zero. They have
    no equation of motion, and every solver would fail on them in its own way.

    >>> from flexarm import Frame
    >>> f = Frame(); a, b, c = f.add_node(0, 0), f.add_node(1, 0), f.add_node(3, 0)
    >>> f.add_member(a, b, E=71e9, rho=2710, area=0.0012, inertia=9e-8)
    0
    >>> f.support(a)
    >>> massless_free_dofs(mesh_frame(f))
    'node 2 u, node 2 v, node 2 theta'
    """
    names = mesh.dof_names
    touched = np.zeros(mesh.n_nodes, dtype=bool)
    touched[mesh.connectivity.ravel()] = True
    has_mass = mesh.nodal_masses() > 0
    bad = np.flatnonzero(~mesh.fixed & ~np.repeat(touched, 3) & ~has_mass.ravel())
    if not len(bad):
        return ""
    frame_id = {int(m): k for k, m in enumerate(mesh.frame_nodes)}  # lone nodes are frame nodes
    shown = ", ".join(f"node {frame_id.get(d // 3, d // 3)} {names[d % 3]}" for d in bad[:6])
    return shown + (f" and {len(bad) - 6} more" if len(bad) > 6 else "")


__all__ = [
    "Mesh",
    "boolean_matrix",
    "element_count",
    "massless_free_dofs",
    "mesh_manipulator",
    "mesh_frame",
    "mesh_model",
    "pieces",
    "rigid_body_count",
    "rigid_body_modes",
]

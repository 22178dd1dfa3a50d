"""CalculiX on the arms as solid bodies: 20-node bricks (C3D20R) filling the rectangle.

:mod:`~flexarm.references.calculix` gives CalculiX flexarm's mesh as B32R beams, which ccx
expands into one 20-node brick across the section: its warping is the bilinear ``c x y``
only, and its torsion constant ``4 I I_out / I_p`` stands 18 % above Saint-Venant's for the
Table I rectangle. Here every frame member of a chain (a manipulator's arms) is meshed as a
solid box of ``along`` x ``across[0]`` x ``across[1]`` C3D20R bricks (along the member, across
it in the plane, along Z), so the section warps freely and its torsion tends to
Saint-Venant's as the bricks get smaller. Consecutive members meet in a mitre joint: the end
faces lie on the plane bisecting their angle, each point at its own distance from both axes,
so every member keeps its axis length and its volume. The first node of the chain is clamped
(every node of its end face fixed); other supports, point masses and springs are not modelled.

The section of each member is the rectangle of its area and in-plane inertia
(:func:`~flexarm.references.calculix.rectangle`): in-plane height h, width b along Z.
"""

from __future__ import annotations

import numpy as np

from flexarm import _validate as check
from flexarm.mesh import Mesh
from flexarm.references.calculix import rectangle

#: Corner and mid-edge positions of the C3D20 node order (Abaqus), in lattice steps (0, 1, 2)
#: along (the member, across it in the plane, Z).
C3D20_NODES = np.array(
    [
        (0, 0, 0), (2, 0, 0), (2, 2, 0), (0, 2, 0), (0, 0, 2), (2, 0, 2), (2, 2, 2), (0, 2, 2),
        (1, 0, 0), (2, 1, 0), (1, 2, 0), (0, 1, 0), (1, 0, 2), (2, 1, 2), (1, 2, 2), (0, 1, 2),
        (0, 0, 1), (2, 0, 1), (2, 2, 1), (0, 2, 1),
    ]
)  # fmt: skip


def chain_members(mesh: Mesh) -> tuple[np.ndarray, np.ndarray]:
    """The frame nodes (n_members + 1, 2) of a mesh whose members form one chain from its
    first node, and each member's element (one per member, for its section and material)."""
    firsts, lasts, ends = [], [], []
    for k in np.unique(mesh.member):
        idx = np.flatnonzero(mesh.member == k)
        firsts.append(idx[0])
        lasts.append(idx[-1])
        ends.append((mesh.connectivity[idx[0], 0], mesh.connectivity[idx[-1], 1]))
    ends_arr = np.array(ends)
    if len(ends_arr) > 1 and not np.array_equal(ends_arr[1:, 0], ends_arr[:-1, 1]):
        raise ValueError("the solid CalculiX model needs members that form one chain")
    nodes = np.concatenate([ends_arr[:, 0], ends_arr[-1:, 1]])
    return mesh.coords[nodes], np.array(firsts)


def solid_lattice(points: np.ndarray, heights, widths, along: int, across: tuple[int, int]):
    """Positions (n_i, n_j, n_k, 3) of the quadratic lattice of the chain through ``points``:
    index i runs along the chain (2 ``along`` steps per member), j across it in the plane
    (2 ``across[0]``), k along Z (2 ``across[1]``); mitred at the joints."""
    ny, nz = across
    d = np.diff(points, axis=0)
    length = np.hypot(d[:, 0], d[:, 1])
    d = d / length[:, None]
    n = np.column_stack([-d[:, 1], d[:, 0]])  # in-plane normals: (d, n, Z) right-handed
    m = len(length)
    i = np.arange(2 * along * m + 1)
    member = np.minimum(i // (2 * along), m - 1)
    s = (i - 2 * along * member) / (2 * along) * length[member]
    eta = np.linspace(-0.5, 0.5, 2 * ny + 1)
    zeta = np.linspace(-0.5, 0.5, 2 * nz + 1)
    y = eta[None, :] * np.asarray(heights)[member][:, None]  # (n_i, n_j)
    z = zeta[None, :] * np.asarray(widths)[member][:, None]  # (n_i, n_k)
    axis = points[member] + s[:, None] * d[member]  # (n_i, 2)
    offset = n[member][:, None, :] * y[:, :, None]  # (n_i, n_j, 2)
    for j in range(1, m):  # the mitre: distance y from both axes, on the bisector
        at = 2 * along * j
        bisector = (n[j - 1] + n[j]) / (1.0 + d[j - 1] @ d[j])
        offset[at] = bisector[None, :] * y[at][:, None]
    xy = axis[:, None, :] + offset
    out = np.empty((len(i), 2 * ny + 1, 2 * nz + 1, 3))
    out[..., :2] = xy[:, :, None, :]
    out[..., 2] = z[:, None, :]
    out[1::2] = 0.5 * (out[:-1:2] + out[2::2])  # straight edges along the chain
    return out


def write_solid_deck(
    mesh: Mesh,
    n_modes: int,
    *,
    along: int = 40,
    across: tuple[int, int] = (3, 4),
    title: str = "flexarm solid",
) -> str:
    """The CalculiX deck of ``mesh``'s members as C3D20R solids, for a ``*FREQUENCY`` step of
    ``n_modes``: ``along`` bricks along each member, ``across`` = (in-plane, Z) bricks across
    its section; clamped at the chain's first node.

    >>> import flexarm as fa
    >>> deck = write_solid_deck(fa.mesh_model(fa.paper_manipulator(), nodes=3), 4, along=2)
    >>> sum(line.startswith("*ELEMENT") for line in deck.splitlines()), "C3D20R" in deck
    (1, True)
    """
    n_modes = check.positive_int("n_modes", n_modes)
    along = check.positive_int("along", along)
    ny, nz = (check.positive_int("across", a) for a in across)
    if mesh.point_masses.any() or mesh.point_springs.any():
        raise ValueError("the solid CalculiX model has no point masses or springs")
    f = mesh.fixed.reshape(-1, 3)
    base = int(mesh.connectivity[np.flatnonzero(mesh.member == mesh.member.min())[0], 0])
    if not f[base].all() or f.sum() != 3:
        raise ValueError("the solid CalculiX model is clamped at the chain's first node only")
    points, elements = chain_members(mesh)
    if len({(mesh.E[e], mesh.poisson[e], mesh.rho[e]) for e in elements}) != 1:
        raise ValueError("the solid CalculiX model needs one material for every member")
    h, b = np.array([rectangle(mesh.area[e], mesh.inertia[e]) for e in elements]).T
    lattice = solid_lattice(points, h, b, along, (ny, nz))
    shape = lattice.shape[:3]
    odd = (np.indices(shape) % 2).sum(axis=0)
    used = odd <= 1  # the serendipity nodes: corners and mid-edges
    number = np.full(shape, -1)
    number[used] = np.arange(1, int(used.sum()) + 1)
    lines = ["*HEADING", f"{title}: {len(elements)} members, C3D20R {along} x {ny} x {nz}"]
    lines.append("*NODE, NSET=NALL")
    lines += [f"{k}, {x:.15g}, {y:.15g}, {z:.15g}" for k, (x, y, z) in
              zip(number[used], lattice[used], strict=True)]  # fmt: skip
    lines.append("*ELEMENT, TYPE=C3D20R, ELSET=EALL")
    a, c, e = np.meshgrid(*(np.arange(0, s - 1, 2) for s in shape), indexing="ij")
    corner = np.stack([a.ravel(), c.ravel(), e.ravel()], axis=1)
    conn = number[tuple((corner[:, None, :] + C3D20_NODES[None, :, :]).transpose(2, 0, 1))]
    for k, row in enumerate(conn):
        # 16 numbers per line at most (Abaqus): the 20 nodes on two lines
        lines.append(f"{k + 1}, " + ", ".join(map(str, row[:15])) + ",")
        lines.append(", ".join(map(str, row[15:])))
    e0 = elements[0]
    lines += [
        "*SOLID SECTION, ELSET=EALL, MATERIAL=M1",
        "*MATERIAL, NAME=M1",
        "*ELASTIC",
        f"{mesh.E[e0]:.15g}, {mesh.poisson[e0]:.15g}",
        "*DENSITY",
        f"{mesh.rho[e0]:.15g}",
        "*NSET, NSET=BASE",
    ]
    base_nodes = number[0][used[0]]
    lines += [", ".join(map(str, base_nodes[k : k + 16])) for k in range(0, len(base_nodes), 16)]
    lines += ["*BOUNDARY", "BASE, 1, 3"]
    lines += ["*STEP", "*FREQUENCY", f"{n_modes}", "*NODE FILE", "U", "*END STEP"]
    return "\n".join(lines) + "\n"


__all__ = ["C3D20_NODES", "chain_members", "solid_lattice", "write_solid_deck"]

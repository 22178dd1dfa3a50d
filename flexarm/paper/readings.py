"""Readings of the paper: plausible ways its Table II could have been computed, each computed.

The paper's Table II (15.49/15.48/15.47 rad/s for 9 nodes, 15.15/7.49/7.07 for 21 nodes,
14.03/7.74/7.10 for Abaqus) does not follow from the model it describes (flexarm: 39.26,
236.5, 683.6 rad/s). Each :class:`Reading` here is one hypothesis about what was done instead
-- a unit slip, a misprinted matrix used literally, another support, a reporting slip -- built
from flexarm's own pieces (element matrices, the mesh, assembly, boundary conditions) and
solved by one general eigen solver, so every hypothesis is judged by the same computation.
Nothing here is fitted: a reading has no free parameter, and its numbers are what they are.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd
import scipy.linalg as la

from .. import elements as el
from ..assembly import apply_boundary_conditions, assemble, local_element_matrices
from ..mesh import mesh_model
from ..model import paper_manipulator
from ..verification import symbolic
from .table2 import read_paper_table2

#: Mesh sizes of Table II: total nodes of the two-arm robot.
TABLE2_NODES = (9, 21)
#: A mode whose omega^2 has an imaginary part above this fraction of its modulus is complex.
COMPLEX_RTOL = 1e-8
#: An eigenvalue below this fraction of the largest one is a rigid-body mode (omega = 0).
RIGID_RTOL = 1e-13


# --- element matrices of the readings -----------------------------------------------------


def printed_stiffness(E, area, inertia, length):
    """Eq. 2 as printed (Ke[5, 1] = 6L, not 6aL): ``symbolic.printed_stiffness`` evaluated.

    The matrix is not symmetric. (n_elements, 6, 6) like :func:`flexarm.elements.stiffness`.
    """
    f = _lambdify(symbolic.printed_stiffness(), (symbolic.a, symbolic.b, symbolic.L))
    E, area, inertia, length = np.broadcast_arrays(*map(np.asarray, (E, area, inertia, length)))
    a, b = E * inertia / length**3, E * area / length
    return np.stack([f(*v) for v in zip(a.ravel(), b.ravel(), length.ravel(), strict=True)])


def printed_mass(rho, area, length):
    """Eq. 3 as printed, row 6 read literally in order: ``(0, -13L - 3L^2, 0, -22L, 4L^2, 0)``
    (``symbolic.printed_mass`` evaluated, times ``rho S L / 420``). Not symmetric, and its last
    diagonal entry is 0."""
    f = _lambdify(symbolic.printed_mass(), (symbolic.L,))
    rho, area, length = np.broadcast_arrays(*map(np.asarray, (rho, area, length)))
    c = (rho * area * length / 420.0).ravel()
    return np.stack([ci * f(L) for ci, L in zip(c, length.ravel(), strict=True)])


def lumped_mass(rho, area, length):
    """Lumped mass: ``rho S L / 2`` on the two translations of each node, no rotary mass."""
    rho, area, length = np.broadcast_arrays(*map(np.asarray, (rho, area, length)))
    m = np.zeros((*rho.shape, 6, 6))
    for d in (0, 1, 3, 4):
        m[..., d, d] = 0.5 * rho * area * length
    return m


# --- the general solve -----------------------------------------------------------------------


@dataclass(frozen=True)
class Spectrum:
    """The lowest real positive frequencies of a (possibly non-symmetric) (K, M) pencil."""

    omega: np.ndarray  # rad/s, ascending
    n_discarded: int  # eigenvalues that are complex, negative, zero or infinite
    note: str = ""


def frequencies(K, M, n_modes: int = 3) -> Spectrum:
    """Lowest ``n_modes`` real non-negative ``omega`` of ``K q = omega^2 M q`` by QZ (LAPACK
    ``ggev``), which needs neither symmetry nor a positive definite M.

    Rigid-body modes (``|omega^2|`` below RIGID_RTOL times the largest finite one: round-off)
    are returned as omega = 0, as a program would print them. Eigenvalues that are complex
    (relative imaginary part above COMPLEX_RTOL), negative or infinite are counted in
    ``n_discarded``.

    >>> frequencies(np.diag([4.0, 0.0, 9.0]), np.eye(3)).omega.tolist()
    [0.0, 2.0, 3.0]
    """
    K, M = _dense(K), _dense(M)
    w2 = la.eig(K, M, right=False)
    finite = np.isfinite(w2)
    scale = np.abs(w2[finite]).max() if finite.any() else 1.0
    rigid = finite & (np.abs(w2) <= RIGID_RTOL * scale)
    real = finite & (np.abs(w2.imag) <= COMPLEX_RTOL * np.abs(w2))
    good = rigid | (real & (w2.real > 0))
    values = np.where(rigid, 0.0, w2.real)[good]
    omega = np.sqrt(np.sort(values))[:n_modes]
    return Spectrum(omega, int(np.sum(~good)))


def solve(mesh, stiffness="correct", mass="consistent", element_length=None, n_modes=3):
    """Assemble ``mesh`` with the chosen element matrices and return its :class:`Spectrum`.

    Parameters
    ----------
    stiffness : {"correct", "printed"}
    mass : {"consistent", "printed", "lumped", "identity"}
        "identity" replaces M by the identity matrix (Eq. 11 as printed, without M).
    element_length : {None, "arm", "k", "m"}
        None: each element's own length. "arm": every element's matrices built with the
        length of its whole arm (both K and M); "k" or "m": only in K or only in M.
    """
    length = mesh.length
    arm = _arm_lengths(mesh)
    lk = arm if element_length in ("arm", "k") else length
    lm = arm if element_length in ("arm", "m") else length
    if stiffness == "correct":
        k = el.stiffness(mesh.E, mesh.area, mesh.inertia, lk)
    elif stiffness == "printed":
        k = printed_stiffness(mesh.E, mesh.area, mesh.inertia, lk)
    else:
        raise ValueError(f"stiffness must be 'correct' or 'printed', got {stiffness!r}")
    builders = {"consistent": el.consistent_mass, "printed": printed_mass, "lumped": lumped_mass}
    if mass in builders:
        m = builders[mass](mesh.rho, mesh.area, lm)
    elif mass == "identity":
        m = None
    else:
        raise ValueError(f"mass must be one of {', '.join(builders)} or 'identity', got {mass!r}")
    K = assemble(mesh, el.to_global(k, mesh.beta))
    M = assemble(mesh, el.to_global(m, mesh.beta)) if m is not None else K * 0
    K, M = apply_boundary_conditions(K, M, mesh)
    if m is None:
        M = np.eye(K.shape[0])
    return frequencies(K, M, n_modes)


def solve_model(robot, nodes, n_modes=3, element="euler-bernoulli"):
    """The correct model (flexarm's elements) of ``robot`` solved by :func:`frequencies`."""
    mesh = mesh_model(robot, nodes=nodes)
    k, m = local_element_matrices(mesh, element)
    K = assemble(mesh, el.to_global(k, mesh.beta))
    M = assemble(mesh, el.to_global(m, mesh.beta))
    return frequencies(*apply_boundary_conditions(K, M, mesh), n_modes)


# --- the readings ------------------------------------------------------------------------


@dataclass(frozen=True)
class Reading:
    """One hypothesis: ``compute(nodes, n_modes)`` returns the frequencies the paper would
    have printed under it, in rad/s as its Table II says."""

    name: str
    group: str
    description: str
    compute: Callable[[int, int], Spectrum]


def _model(**changes):
    """Table I with changed properties: arm fields (E, rho, area, inertia, length) or
    Manipulator fields (base, joint_angles_deg)."""
    robot = paper_manipulator()
    arm_fields = {k: v for k, v in changes.items() if k in {"E", "rho", "area", "inertia"}}
    robot_fields = {k: v for k, v in changes.items() if k not in arm_fields}
    arms = tuple(dataclasses.replace(a, **arm_fields) for a in robot.arms)
    return dataclasses.replace(robot, arms=arms, **robot_fields)


def _model_reading(scale=1.0, element="euler-bernoulli", **changes):
    def compute(nodes, n_modes):
        s = solve_model(_model(**changes), nodes, n_modes, element)
        return Spectrum(s.omega * scale, s.n_discarded)

    return compute


def _mesh_reading(**options):
    def compute(nodes, n_modes):
        return solve(mesh_model(paper_manipulator(), nodes=nodes), n_modes=n_modes, **options)

    return compute


def _flexible_only(base):
    """The flexible modes only of a base with rigid-body modes (those at omega = 0 dropped)."""

    def compute(nodes, n_modes):
        s = solve_model(_model(base=base), nodes, n_modes + 3)
        return Spectrum(s.omega[s.omega > 0][:n_modes], s.n_discarded, "rigid modes dropped")

    return compute


def _calculix(kind, scale=1.0):
    def compute(nodes, n_modes):
        from .calculix_cache import paper_results

        df = paper_results(recompute=False)
        run = df[(df.run == f"{nodes}nodes") & (df.kind == kind)]
        return Spectrum(run.omega_rad_s.to_numpy()[:n_modes] * scale, 0, "CalculiX (cache)")

    return compute


def _out_of_plane(nodes, n_modes):
    """flexarm's planar model with the out-of-plane inertia h b^3 / 12 (torsion ignored)."""
    from ..references.calculix import rectangle

    arm = paper_manipulator().arms[0]
    h, b = rectangle(arm.area, arm.inertia)
    return solve_model(_model(inertia=h * b**3 / 12), nodes, n_modes)


TWO_PI = 2.0 * np.pi
I_TABLE1 = 9e-8


def readings() -> list[Reading]:
    """Every reading tried, in the order of the notebook's table."""
    r = Reading
    return [
        r("as described", "model", "Table I, Eq. 1-3 corrected, clamped base", _model_reading()),
        r(
            "Timoshenko",
            "model",
            "Section II says Timoshenko beams",
            _model_reading(element="timoshenko"),
        ),
        r(
            "pinned base",
            "model",
            "base free to turn (revolute joint)",
            _model_reading(base="pinned"),
        ),
        r(
            "pinned base, flexible modes",
            "model",
            "the rigid rotation left out",
            _flexible_only("pinned"),
        ),
        r(
            "free base",
            "model",
            "floating robot: 3 rigid modes first",
            _model_reading(base="free"),
        ),
        r(
            "free base, flexible modes",
            "model",
            "the 3 rigid modes left out",
            _flexible_only("free"),
        ),
        r(
            "absolute angles",
            "model",
            "Eq. 10 misread: beta_i = theta_i (45, -15 deg)",
            _model_reading(joint_angles_deg=(45.0, -60.0)),
        ),
        r(
            "angles in radians",
            "model",
            "45 and -15 taken as radians",
            _model_reading(joint_angles_deg=(float(np.degrees(45.0)), float(np.degrees(-15.0)))),
        ),
        r(
            "reported in Hz",
            "output",
            "f = omega / 2 pi printed as rad/s",
            _model_reading(1 / TWO_PI),
        ),
        r(
            "Hz taken as rad/s",
            "output",
            "omega = 2 pi f: the opposite slip",
            _model_reading(TWO_PI),
        ),
        r("reported omega^2", "output", "eigenvalue omega^2 printed", _omega_squared),
        r(
            "out-of-plane (CalculiX)",
            "3-D",
            "3-D model, modes out of the plane",
            _calculix("out-of-plane"),
        ),
        r(
            "out-of-plane (CalculiX) in Hz",
            "3-D",
            "the same, in Hz",
            _calculix("out-of-plane", 1 / TWO_PI),
        ),
        r(
            "in-plane (CalculiX) in Hz",
            "3-D",
            "3-D model in-plane modes, in Hz",
            _calculix("in-plane", 1 / TWO_PI),
        ),
        r(
            "out-of-plane (flexarm, I = 1.6e-7)",
            "3-D",
            "planar model, other inertia, no torsion",
            _out_of_plane,
        ),
        r(
            "element length = arm length",
            "matrices",
            "Ke, Me built with L = 1 m for every element",
            _mesh_reading(element_length="arm"),
        ),
        r(
            "arm length in Ke only",
            "matrices",
            "L = 1 m in Ke, element length in Me",
            _mesh_reading(element_length="k"),
        ),
        r(
            "arm length in Me only",
            "matrices",
            "L = 1 m in Me, element length in Ke",
            _mesh_reading(element_length="m"),
        ),
        r(
            "Ke as printed",
            "matrices",
            "Eq. 2 with Ke[5,1] = 6L (non-symmetric)",
            _mesh_reading(stiffness="printed"),
        ),
        r(
            "Me as printed",
            "matrices",
            "Eq. 3 with row 6 read literally",
            _mesh_reading(mass="printed"),
        ),
        r(
            "Ke and Me as printed",
            "matrices",
            "both misprints used",
            _mesh_reading(stiffness="printed", mass="printed"),
        ),
        r(
            "lumped mass",
            "matrices",
            "rho S L / 2 on the translations",
            _mesh_reading(mass="lumped"),
        ),
        r(
            "Eq. 11 without M",
            "matrices",
            "q'' + K q = 0: eigenvalues of K",
            _mesh_reading(mass="identity"),
        ),
        r("I = 9e-10", "units", "'9 x 10-8' read as 9e-10 m^4", _model_reading(inertia=9e-10)),
        r(
            "I in cm^4",
            "units",
            "9e-8 entered where cm^4 expected: 9e-16 m^4",
            _model_reading(inertia=9e-16),
        ),
        r(
            "I = 9 x 10 - 8 = 82",
            "units",
            "the printed '9 x 10-8' as arithmetic",
            _model_reading(inertia=82.0),
        ),
        r(
            "E in MPa",
            "units",
            "E = 71e3 (71 GPa typed in MPa) with SI elsewhere",
            _model_reading(E=71e3),
        ),
        r("E in GPa", "units", "E = 71 with SI elsewhere", _model_reading(E=71.0)),
        r("density in g/cm^3", "units", "rho = 2.71", _model_reading(rho=2.71)),
        r(
            "density per length",
            "units",
            "rho = 2710 used as mass per length (no S)",
            _model_reading(rho=2710.0 / 0.0012),
        ),
        r("S in cm^2", "units", "S = 12 (cm^2) with SI elsewhere", _model_reading(area=12.0)),
    ]


def _omega_squared(nodes, n_modes):
    s = solve_model(paper_manipulator(), nodes, n_modes)
    return Spectrum(s.omega**2, s.n_discarded)


def table2_readings(n_modes: int = 3, nodes=TABLE2_NODES) -> pd.DataFrame:
    """Every reading at every Table II mesh: its lowest ``n_modes`` values, the paper column
    it comes closest to and the relative differences to that column (in the paper's order).

    Closeness is the mean of ``|log(value / paper)|`` over the modes: symmetric in over- and
    underestimates, so a factor 2 too high and a factor 2 too low count the same.
    """
    paper = read_paper_table2()
    rows = []
    for reading in readings():
        for n in nodes:
            spec = reading.compute(n, n_modes)
            values = np.full(n_modes, np.nan)
            values[: len(spec.omega)] = spec.omega
            row = {"reading": reading.name, "group": reading.group, "nodes": n}
            row |= {f"omega{k + 1}": v for k, v in enumerate(values)}
            row |= closest_column(values, paper)
            row["n_discarded"] = spec.n_discarded
            rows.append(row)
    return pd.DataFrame(rows)


def closest_column(values, paper: pd.DataFrame) -> dict:
    """The paper column closest to ``values`` (mean |log ratio|) and the relative differences
    ``values / paper - 1`` to it, mode by mode."""
    values = np.asarray(values, dtype=float)
    best, best_score = None, np.inf
    for column in paper.columns:
        ref = paper[column].to_numpy()[: len(values)]
        with np.errstate(divide="ignore", invalid="ignore"):
            score = np.mean(np.abs(np.log(values / ref)))
        if np.isfinite(score) and score < best_score:
            best, best_score = column, score
    out = {"closest": best, "mean_abs_log": best_score}
    ref = paper[best].to_numpy()[: len(values)] if best else np.full(len(values), np.nan)
    out |= {f"rel{k + 1}": values[k] / ref[k] - 1 for k in range(len(values))}
    return out


def _arm_lengths(mesh):
    """Length of the whole member (arm) each element belongs to."""
    per_member = np.bincount(mesh.member, weights=mesh.length)
    return per_member[mesh.member]


def _lambdify(matrix, symbols):
    import sympy as sp

    f = sp.lambdify(symbols, matrix, "numpy")
    return lambda *v: np.array(f(*v), dtype=float)


def _dense(A):
    return A.toarray() if hasattr(A, "toarray") else np.asarray(A, dtype=float)


# --- the errata --------------------------------------------------------------------------


@dataclass(frozen=True)
class Erratum:
    """One misprint: where, as printed, corrected, and a check that flexarm uses the
    correction (``check()`` returns named measured values and ``holds``)."""

    key: str
    location: str
    printed: str
    corrected: str
    check: Callable[[], dict]


def _table1_element(nodes=9):
    mesh = mesh_model(paper_manipulator(), nodes=nodes)
    return mesh, mesh.E[0], mesh.area[0], mesh.inertia[0], mesh.length[0], mesh.rho[0]


def _check_eq2():
    _, E, S, I, L, _ = _table1_element()
    k = el.stiffness(E, S, I, L)
    asym = np.abs(k - k.T).max() / np.abs(k).max()
    entry = k[5, 1] / (6 * E * I / L**2)
    return {"Ke[5,1] / (6 a L)": entry, "max |Ke - Ke^T| / max |Ke|": asym,
            "holds": bool(entry == 1.0 and asym == 0.0)}  # fmt: skip


def _check_eq3():
    _, _, S, _, L, rho = _table1_element()
    m = el.consistent_mass(rho, S, L) / (rho * S * L / 420)
    row6 = np.array([0, -13 * L, -3 * L**2, 0, -22 * L, 4 * L**2])
    err = np.abs(m[5] - row6).max()
    lam = la.eigvalsh(m).min()
    return {"max |Me row 6 - corrected|": err, "min eigenvalue of Me (x 420 / rho S L)": lam,
            "holds": bool(err < 1e-12 and lam > 0 and np.array_equal(m, m.T))}  # fmt: skip


def _check_eq9():
    beta = np.radians(45.0)
    t = el.rotation(beta)[:3, :3]
    row2 = np.array([-np.sin(beta), np.cos(beta), 0.0])
    orth = np.abs(t @ t.T - np.eye(3)).max()
    return {"max |T row 2 - corrected|": np.abs(t[1] - row2).max(), "max |T T^T - I|": orth,
            "holds": bool(np.allclose(t[1], row2, atol=1e-15) and orth < 1e-15)}  # fmt: skip


def _check_eq7():
    """Nodes of arm 1 at local x lie at r_1 + T^T (x, 0): T of Eq. 9 maps global to local,
    so Eq. 7 needs its transpose (and the 2 x 2 block, as R_i has two components)."""
    robot = paper_manipulator()
    mesh = mesh_model(robot, nodes=9)
    beta = robot.beta[0]
    t2 = el.rotation(beta)[:2, :2]
    x = np.linspace(0.0, 1.0, 5)
    mapped = np.column_stack([x, 0 * x]) @ t2  # rows: (T^T (x, 0))^T
    err = np.abs(mesh.coords[:5] - mapped).max()
    wrong = np.abs(mesh.coords[:5] - np.column_stack([x, 0 * x]) @ t2.T).max()
    return {"max |node - (r_1 + T^T R)| (m)": err, "max |node - (r_1 + T R)| (m)": wrong,
            "holds": bool(err < 1e-15 < wrong)}  # fmt: skip


def _check_eq10():
    robot = paper_manipulator()
    beta = robot.beta_deg
    return {"beta_1 (deg)": beta[0], "beta_2 (deg)": beta[1],
            "holds": bool(np.allclose(beta, np.cumsum(robot.joint_angles_deg)))}  # fmt: skip


def _check_eq11():
    from ..analysis import modal

    r = modal(paper_manipulator(), nodes=21, n_modes=3)
    res = r.residuals().max()
    without = solve(r.mesh, mass="identity").omega[0]
    return {"max backward error of K q = w^2 M q": res, "omega_1 (rad/s)": r.omega[0],
            "omega_1 of q'' + K q = 0 (rad/s)": without,
            "holds": bool(res < 1e-12)}  # fmt: skip


def _check_eq18():
    from ..assembly import apply_boundary_conditions as bc
    from ..assembly import global_matrices
    from ..eigen import cholesky_factor

    mesh = mesh_model(paper_manipulator(), nodes=9)
    K, _ = bc(*global_matrices(mesh), mesh)
    K = K.toarray()
    upper = cholesky_factor(K).T  # the paper's [L] with K = L^T L
    err = np.abs(upper.T @ upper - K).max() / np.abs(K).max()
    is_upper = bool(np.allclose(upper, np.triu(upper)))
    return {"max |L^T L - K| / max |K|": err, "L upper triangular": is_upper,
            "holds": bool(err < 1e-14 and is_upper)}  # fmt: skip


def _check_inertia():
    from ..references.calculix import rectangle

    robot = paper_manipulator()
    h, b = rectangle(robot.arms[0].area, robot.arms[0].inertia)
    return {"I (m^4)": robot.arms[0].inertia, "section h (m)": h, "section b (m)": b,
            "holds": bool(robot.arms[0].inertia == 9e-8 and np.isclose(h, 0.03))}  # fmt: skip


def _check_table2_order():
    from ..analysis import modal

    paper = read_paper_table2()
    ours = modal(paper_manipulator(), nodes=21, n_modes=3).omega
    ascending = {c: bool(np.all(np.diff(paper[c].to_numpy()) >= 0)) for c in paper.columns}
    return {**{f"{c} ascending": v for c, v in ascending.items()},
            "flexarm ascending": bool(np.all(np.diff(ours) > 0)),
            "holds": bool(np.all(np.diff(ours) > 0))}  # fmt: skip


def _check_timoshenko():
    from ..analysis import modal

    eb = modal(paper_manipulator(), nodes=21, n_modes=3).omega
    ti = modal(paper_manipulator(), nodes=21, n_modes=3, element="timoshenko").omega
    rel = ti / eb - 1
    return {"Timoshenko / Euler-Bernoulli - 1, mode 1": rel[0],
            "mode 3": rel[2], "holds": bool(np.all(rel < 0))}  # fmt: skip


def _check_twenty():
    mesh = mesh_model(paper_manipulator(), nodes=21)
    return {"nodes": mesh.n_nodes, "elements": mesh.n_elements,
            "holds": bool(mesh.n_nodes == 21 and mesh.n_elements == 20)}  # fmt: skip


def _check_numbering():
    """Nothing to compute: a numbering slip changes no formula (``holds`` is None)."""
    return {"holds": None}


ERRATA = (
    Erratum("eq2", "Eq. 2, row 6, column 2", "6L", "6aL (= 6 E I / L^2)", _check_eq2),
    Erratum("eq3", "Eq. 3, row 6", "0, -13L-3L^2, 0, -22L, 4L^2 (five entries)",
            "0, -13L, -3L^2, 0, -22L, 4L^2", _check_eq3),
    Erratum("eq9", "Eq. 9, row 2", "-sin(b) cos(b) & 0 (two entries)",
            "-sin(b), cos(b), 0", _check_eq9),
    Erratum("eq7", "Eq. 7-9", "r_oi = r_i + T_i R_i with 3 x 3 T_i and 2-vector R_i",
            "r_oi = r_i + T_i^T R_i with the 2 x 2 block of T_i", _check_eq7),
    Erratum("eq10", "Eq. 10", "sum_{j=1}^{i-l} (psi_j)_{lj}",
            "sum_{j=1}^{i-1} psi_j(L_j); psi = 0 undeformed, so beta_i = theta_1 + ... + theta_i",
            _check_eq10),
    Erratum("eq11", "Eq. 11", "q'' + k q = 0", "M q'' + K q = 0", _check_eq11),
    Erratum("eq18", "Eq. 18", "K = L^T L, L lower triangular",
            "K = L^T L with L upper triangular (MATLAB's chol), i.e. K = C C^T, C = L^T lower",
            _check_eq18),
    Erratum("numbering", "Eq. numbers", "no (5), (6), (14) printed unnumbered, no (23)",
            "K_des display is Eq. 5-6; K q0 = w^2 M q0 is Eq. 14", _check_numbering),
    Erratum("table1", "Table I", "I = 9 x 10-8 m^4",
            "I = 9 x 10^-8 m^4 (b h^3/12, b = 0.04, h = 0.03)", _check_inertia),
    Erratum("table2", "Table II", "no column lists modes 1-3 in ascending order",
            "eigenfrequencies listed in ascending order", _check_table2_order),
    Erratum("timoshenko", "Section II", "arms modelled with Timoshenko beam theory",
            "Eq. 2-3 are Euler-Bernoulli (no shear); flexarm offers both", _check_timoshenko),
    Erratum("twenty", "Section V.B", "'Twenty nodes' (title, Figs. 6-8)",
            "twenty-one nodes (20 elements)", _check_twenty),
)  # fmt: skip


def errata_table() -> pd.DataFrame:
    """Every erratum with the result of its check (``holds``: flexarm uses the correction)."""
    rows = []
    for e in ERRATA:
        holds = e.check()["holds"]
        rows.append({"location": e.location, "printed": e.printed, "corrected": e.corrected,
                     "flexarm corrected": "n/a" if holds is None else holds})  # fmt: skip
    return pd.DataFrame(rows, index=pd.Index([e.key for e in ERRATA], name="erratum"))


def check_erratum(key: str) -> pd.Series:
    """The measured values behind the check of erratum ``key`` (see :data:`ERRATA`), as
    strings stable across BLAS builds: 6 significant digits, round-off shown as "< 1e-12".

    >>> check_erratum("eq2").tolist()
    ['1', '0', 'True']
    """
    found = {e.key: e for e in ERRATA}
    if key not in found:
        raise ValueError(f"key must be one of {', '.join(found)}, got {key!r}")
    return pd.Series({k: _stable(v) for k, v in found[key].check().items()}, name=key)


def _stable(value):
    if isinstance(value, bool | np.bool_ | None | str):
        return str(value)
    value = float(value)
    if value != 0.0 and abs(value) < 1e-12:
        return "< 1e-12"
    return f"{value:.6g}"


def nearest_values(table: pd.DataFrame) -> pd.DataFrame:
    """For every number of the paper's Table II, the nearest single value any reading gave
    (any mode, any mesh) in ``table`` (from :func:`table2_readings`), and how near it is."""
    paper = read_paper_table2()
    long = table.melt(id_vars=["reading", "nodes"], value_vars=["omega1", "omega2", "omega3"])
    long = long[np.isfinite(long.value) & (long.value > 0)]
    rows = []
    for column in paper.columns:
        for mode, target in paper[column].items():
            gap = np.abs(np.log(long.value.to_numpy() / target))
            k = int(np.argmin(gap))
            hit = long.iloc[k]
            row = {"paper column": column, "mode": mode, "paper": target}
            row |= {"nearest value": hit.value, "reading": hit.reading, "nodes": hit.nodes}
            row |= {"its mode": int(hit.variable[-1]), "rel": hit.value / target - 1}
            rows.append(row)
    return pd.DataFrame(rows)


def coincidence_rate(table: pd.DataFrame, gap: float, low: float = 5.0, high: float = 20.0):
    """Share of targets log-evenly spread over [low, high] rad/s (2001 of them, the range of
    the paper's numbers) that have some value of ``table`` within ``|log ratio| <= gap``:
    how often a near hit happens by chance alone, given how densely the readings cover
    that range."""
    values = table[["omega1", "omega2", "omega3"]].to_numpy().ravel()
    values = values[np.isfinite(values) & (values > 0)]
    targets = np.geomspace(low, high, 2001)
    gaps = np.abs(np.log(values[None, :] / targets[:, None])).min(axis=1)
    return float(np.mean(gaps <= gap))

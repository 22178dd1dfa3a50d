"""Readings of the paper: plausible ways its Table II could have been computed, each computed.

The paper's Table II (15.49/15.48/15.47 rad/s for 9 nodes, 15.15/7.49/7.07 for 21 nodes,
14.03/7.74/7.10 for Abaqus) does not follow from the model it describes (flexarm: 39.26,
236.5, 683.6 rad/s). Each :class:`Reading` here is one hypothesis about what was done instead
-- a unit slip, a misprinted matrix used literally, another support, a reporting slip -- built
from flexarm's own K and M (:func:`flexarm.assembly.global_matrices`, point masses included)
with only the element matrices the reading changes swapped, and solved by one general eigen
solver (:func:`frequencies`), so every hypothesis is judged by the same computation.
Nothing here is fitted: a reading has no free parameter, and its numbers are what they are.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd
import scipy.linalg as la

from flexarm import _validate as check
from flexarm import elements as el
from flexarm._numerics import dense
from flexarm.assembly import (
    apply_boundary_conditions,
    assemble,
    global_matrices,
    point_mass_matrix,
    point_spring_matrix,
)
from flexarm.mesh import Mesh, mesh_model, rigid_body_count
from flexarm.model import Manipulator, paper_manipulator, read_table1
from flexarm.references.calculix import rectangle
from flexarm.results import ZERO_RTOL, SolverCheckError
from flexarm.study.paper.calculix_cache import paper_results
from flexarm.study.paper.printed_matrices import lumped_mass, printed_mass, printed_stiffness
from flexarm.study.paper.table2 import read_paper_table2

#: Mesh sizes of Table II: total nodes of the two-arm robot.
TABLE2_NODES = (9, 21)
#: A mode whose omega^2 has an imaginary part above this fraction of its modulus is complex.
COMPLEX_RTOL = 1e-8
#: Zero eigenvalues of a pencil that is *not* the mesh's own K: a misprinted or non-symmetric
#: Ke, or Ke built with other lengths than the mesh's, as some readings use on purpose. Its
#: null space is not the rigid motions of the supports, so :func:`flexarm.mesh.rigid_body_count`
#: says nothing about it; an eigenvalue below this fraction of the largest finite one is then
#: round-off of a zero and printed as omega = 0, as a program would print it. It is a
#: tolerance for reporting zeros, not a count of rigid-body modes.
ROUNDOFF_ZERO_RTOL = 1e-13
STIFFNESS_CHOICES = ("correct", "printed")
MASS_CHOICES = ("consistent", "printed", "lumped", "identity")
ELEMENT_LENGTH_CHOICES = (None, "arm", "k", "m")
_MASS_BUILDERS = {"consistent": el.consistent_mass, "printed": printed_mass, "lumped": lumped_mass}


# --- the general solve -----------------------------------------------------------------------


@dataclass(frozen=True)
class Spectrum:
    """The lowest real positive frequencies of a (possibly non-symmetric) (K, M) pencil."""

    omega: np.ndarray  # rad/s, ascending
    n_discarded: int  # eigenvalues that are complex, negative or infinite
    note: str = ""
    #: Eigenvalues reported as omega = 0: the rigid-body modes of the supports, or round-off
    #: zeros of a pencil without a rigid-body count (:data:`ROUNDOFF_ZERO_RTOL`).
    n_zero: int = 0


def frequencies(K, M, n_modes: int = 3, n_rigid: int | None = None) -> Spectrum:
    """Lowest ``n_modes`` real non-negative ``omega`` of ``K q = omega^2 M q`` (Eq. 14) by QZ
    (LAPACK ``ggev``), which needs neither symmetry nor a positive definite M.

    ``n_rigid`` is the number of rigid-body modes the supports leave
    (:func:`flexarm.mesh.rigid_body_count`) when K is the mesh's own stiffness: that many
    eigenvalues of least modulus are reported as omega = 0, after checking that they are zero
    on the scale of the next one (:data:`flexarm.results.ZERO_RTOL`; else
    :class:`~flexarm.results.SolverCheckError`). ``None``, for a pencil the supports say
    nothing about: eigenvalues below :data:`ROUNDOFF_ZERO_RTOL` times the largest are 0.
    Eigenvalues that are complex (relative imaginary part above COMPLEX_RTOL), negative or
    infinite are counted in ``n_discarded``.

    >>> frequencies(np.diag([4.0, 0.0, 9.0]), np.eye(3), n_rigid=1).omega.tolist()
    [0.0, 2.0, 3.0]
    """
    K, M = dense(K), dense(M)
    w2 = la.eig(K, M, right=False)
    finite = np.isfinite(w2)
    if n_rigid is None:
        scale = np.abs(w2[finite]).max() if finite.any() else 1.0
        zero = finite & (np.abs(w2) <= ROUNDOFF_ZERO_RTOL * scale)
    else:
        zero = _rigid_eigenvalues(w2, finite, n_rigid)
    real = finite & (np.abs(w2.imag) <= COMPLEX_RTOL * np.abs(w2))
    good = zero | (real & (w2.real > 0))
    values = np.where(zero, 0.0, w2.real)[good]
    omega = np.sqrt(np.sort(values))[:n_modes]
    return Spectrum(omega, int(np.sum(~good)), n_zero=int(zero.sum()))


def _rigid_eigenvalues(w2: np.ndarray, finite: np.ndarray, n_rigid: int) -> np.ndarray:
    """Mask of the ``n_rigid`` finite eigenvalues of least modulus, checked to be zero."""
    modulus = np.where(finite, np.abs(w2), np.inf)
    order = np.argsort(modulus, kind="stable")
    rigid = order[:n_rigid]
    first_elastic = modulus[order[n_rigid]] if len(w2) > n_rigid else np.inf
    if finite.sum() < n_rigid or not np.all(modulus[rigid] <= ZERO_RTOL * first_elastic):
        raise SolverCheckError(
            f"the supports leave {n_rigid} rigid-body mode(s) but the least eigenvalues are "
            f"{', '.join(f'{v:.4g}' for v in w2[order[: n_rigid + 1]])}: not {n_rigid} zeros"
        )
    zero = np.zeros(len(w2), dtype=bool)
    zero[rigid] = True
    return zero


def pencil(mesh: Mesh, stiffness="correct", mass="consistent", element_length=None):
    """K and M of ``mesh`` (supports applied) with the element matrices a reading changes
    swapped in; everything else, point masses and springs included, is :func:`global_matrices`'.

    Parameters
    ----------
    stiffness : {"correct", "printed"}
    mass : {"consistent", "printed", "lumped", "identity"}
        "identity" replaces M, point masses included, by the identity matrix (Eq. 11 as
        printed, without M).
    element_length : {None, "arm", "k", "m"}
        None: each element's own length. "arm": every element's matrices built with the
        length of its whole arm (both K and M); "k" or "m": only in K or only in M.
    """
    check.choice("stiffness", stiffness, STIFFNESS_CHOICES)
    check.choice("mass", mass, MASS_CHOICES)
    check.choice("element_length", element_length, ELEMENT_LENGTH_CHOICES)
    K, M = global_matrices(mesh)
    arm = _arm_lengths(mesh)
    if stiffness != "correct" or element_length in ("arm", "k"):
        lk = arm if element_length in ("arm", "k") else mesh.length
        build_k = el.stiffness if stiffness == "correct" else printed_stiffness
        K = assemble(mesh, el.to_global(build_k(mesh.E, mesh.area, mesh.inertia, lk), mesh.beta))
        K = (K + point_spring_matrix(mesh)).tocsr()  # the grounded springs, as global_matrices
    if mass != "identity" and (mass != "consistent" or element_length in ("arm", "m")):
        lm = arm if element_length in ("arm", "m") else mesh.length
        me = _MASS_BUILDERS[mass](mesh.rho, mesh.area, lm)
        M = (assemble(mesh, el.to_global(me, mesh.beta)) + point_mass_matrix(mesh)).tocsr()
    K, M = apply_boundary_conditions(K, M, mesh)
    if mass == "identity":
        M = np.eye(K.shape[0])
    return K, M


def solve(mesh: Mesh, stiffness="correct", mass="consistent", element_length=None, n_modes=3):
    """The :class:`Spectrum` of :func:`pencil` (same options). Where K is the mesh's own
    (stiffness "correct", element lengths in K), its zero eigenvalues are the rigid-body
    modes of the supports, counted by :func:`flexarm.mesh.rigid_body_count`."""
    K, M = pencil(mesh, stiffness, mass, element_length)
    own_k = stiffness == "correct" and element_length not in ("arm", "k")
    return frequencies(K, M, n_modes, rigid_body_count(mesh) if own_k else None)


def solve_model(robot, nodes, n_modes=3, element="euler-bernoulli") -> Spectrum:
    """The correct model (flexarm's K and M) of ``robot`` solved by :func:`flexarm.sweep`,
    which keeps round-off near 1e-12 where a reading makes K ill-conditioned (I in cm^4 gives
    EI / (EA h^2) ~ 1e-6; QZ then loses three digits, differently on every BLAS); its
    rigid-body modes, counted from the supports, are 0. A spring base, which the sweep does
    not model, is solved by :func:`frequencies` (QZ)."""
    from flexarm.sweeping import sweep

    mesh = mesh_model(robot, nodes=nodes)
    n_rigid = rigid_body_count(mesh)
    if robot.base == "spring":
        K, M = global_matrices(mesh, element)
        K, M = apply_boundary_conditions(K, M, mesh)
        return frequencies(K, M, n_modes, n_rigid)
    omega = sweep(robot, [robot.joint_angles_deg], nodes=nodes, n_modes=n_modes, element=element)
    return Spectrum(omega[0], 0, n_zero=min(n_rigid, n_modes))


# --- the readings ------------------------------------------------------------------------


@dataclass(frozen=True)
class Reading:
    """One hypothesis: ``compute(nodes, n_modes)`` returns the frequencies the paper would
    have printed under it, in rad/s as its Table II says."""

    name: str
    group: str
    description: str
    compute: Callable[[int, int], Spectrum]


TWO_PI = 2.0 * np.pi
#: Table I (SI units): the values a unit slip is applied to.
TABLE1 = read_table1()


def _model(**changes) -> Manipulator:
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
        return Spectrum(s.omega * scale, s.n_discarded, n_zero=s.n_zero)

    return compute


def _mesh_reading(**options):
    def compute(nodes, n_modes):
        return solve(mesh_model(paper_manipulator(), nodes=nodes), n_modes=n_modes, **options)

    return compute


def _flexible_only(base):
    """The flexible modes only of a base with rigid-body modes (the rigid ones dropped)."""

    def compute(nodes, n_modes):
        s = solve_model(_model(base=base), nodes, n_modes + 3)
        return Spectrum(s.omega[s.n_zero :][:n_modes], s.n_discarded, "rigid modes dropped")

    return compute


def _calculix(kind, scale=1.0):
    def compute(nodes, n_modes):
        df = paper_results(recompute=False)
        run = df[(df.run == f"{nodes}nodes") & (df.kind == kind)]
        return Spectrum(run.omega_rad_s.to_numpy()[:n_modes] * scale, 0, "CalculiX (cache)")

    return compute


def _out_of_plane(nodes, n_modes):
    """flexarm's planar model with the out-of-plane inertia h b^3 / 12 (torsion ignored)."""
    arm = paper_manipulator().arms[0]
    h, b = rectangle(arm.area, arm.inertia)
    return solve_model(_model(inertia=h * b**3 / 12), nodes, n_modes)


def _omega_squared(nodes, n_modes):
    s = solve_model(paper_manipulator(), nodes, n_modes)
    return Spectrum(s.omega**2, s.n_discarded, n_zero=s.n_zero)


def readings() -> list[Reading]:
    """Every reading tried, in the order of the notebook's table."""
    r, m = Reading, _model_reading
    radians = (float(np.degrees(TABLE1["theta1"])), float(np.degrees(TABLE1["theta2"])))
    absolute = (TABLE1["theta1"], TABLE1["theta2"] - TABLE1["theta1"])  # beta_i = theta_i
    return [
        r("as described", "model", "Table I, Eq. 1-3 corrected, clamped base", m()),
        r("Timoshenko", "model", "Section II says Timoshenko beams", m(element="timoshenko")),
        r("pinned base", "model", "base free to turn (revolute joint)", m(base="pinned")),
        r("pinned base, flexible modes", "model", "the rigid rotation left out",
          _flexible_only("pinned")),
        r("free base", "model", "floating robot: 3 rigid modes first", m(base="free")),
        r("free base, flexible modes", "model", "the 3 rigid modes left out",
          _flexible_only("free")),
        r("absolute angles", "model", "Eq. 10 misread: beta_i = theta_i (45, -15 deg)",
          m(joint_angles_deg=absolute)),
        r("angles in radians", "model", "45 and -15 taken as radians",
          m(joint_angles_deg=radians)),
        r("reported in Hz", "output", "f = omega / 2 pi printed as rad/s", m(1 / TWO_PI)),
        r("Hz taken as rad/s", "output", "omega = 2 pi f: the opposite slip", m(TWO_PI)),
        r("reported omega^2", "output", "eigenvalue omega^2 printed", _omega_squared),
        r("out-of-plane (CalculiX)", "3-D", "3-D model, modes out of the plane",
          _calculix("out-of-plane")),
        r("out-of-plane (CalculiX) in Hz", "3-D", "the same, in Hz",
          _calculix("out-of-plane", 1 / TWO_PI)),
        r("in-plane (CalculiX) in Hz", "3-D", "3-D model in-plane modes, in Hz",
          _calculix("in-plane", 1 / TWO_PI)),
        r("out-of-plane (flexarm, I = 1.6e-7)", "3-D", "planar model, other inertia, no torsion",
          _out_of_plane),
        r("element length = arm length", "matrices",
          "Ke, Me built with L = 1 m for every element", _mesh_reading(element_length="arm")),
        r("arm length in Ke only", "matrices", "L = 1 m in Ke, element length in Me",
          _mesh_reading(element_length="k")),
        r("arm length in Me only", "matrices", "L = 1 m in Me, element length in Ke",
          _mesh_reading(element_length="m")),
        r("Ke as printed", "matrices", "Eq. 2 with Ke[5,1] = 6L (non-symmetric)",
          _mesh_reading(stiffness="printed")),
        r("Me as printed", "matrices", "Eq. 3 with row 6 read literally",
          _mesh_reading(mass="printed")),
        r("Ke and Me as printed", "matrices", "both misprints used",
          _mesh_reading(stiffness="printed", mass="printed")),
        r("lumped mass", "matrices", "rho S L / 2 on the translations",
          _mesh_reading(mass="lumped")),
        r("Eq. 11 without M", "matrices", "q'' + K q = 0: eigenvalues of K",
          _mesh_reading(mass="identity")),
        r("I = 9e-10", "units", "'9 x 10-8' read as 9e-10 m^4", m(inertia=9e-10)),
        r("I in cm^4", "units", "9e-8 entered where cm^4 expected: 9e-16 m^4", m(inertia=9e-16)),
        r("I = 9 x 10 - 8 = 82", "units", "the printed '9 x 10-8' as arithmetic",
          m(inertia=82.0)),
        r("E in MPa", "units", "E = 71e3 (71 GPa typed in MPa) with SI elsewhere", m(E=71e3)),
        r("E in GPa", "units", "E = 71 with SI elsewhere", m(E=71.0)),
        r("density in g/cm^3", "units", "rho = 2.71", m(rho=2.71)),
        r("density per length", "units", "rho = 2710 used as mass per length (no S)",
          m(rho=TABLE1["rho"] / TABLE1["S"])),
        r("S in cm^2", "units", "S = 12 (cm^2) with SI elsewhere", m(area=12.0)),
    ]  # fmt: skip


# --- the readings against Table II --------------------------------------------------------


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


def _arm_lengths(mesh: Mesh) -> np.ndarray:
    """Length of the whole member (arm) each element belongs to."""
    per_member = np.bincount(mesh.member, weights=mesh.length)
    return per_member[mesh.member]


__all__ = [
    "COMPLEX_RTOL",
    "ELEMENT_LENGTH_CHOICES",
    "MASS_CHOICES",
    "ROUNDOFF_ZERO_RTOL",
    "Reading",
    "STIFFNESS_CHOICES",
    "Spectrum",
    "TABLE1",
    "TABLE2_NODES",
    "TWO_PI",
    "closest_column",
    "coincidence_rate",
    "frequencies",
    "nearest_values",
    "pencil",
    "readings",
    "solve",
    "solve_model",
    "table2_readings",
]

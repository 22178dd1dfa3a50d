"""The paper's errata: each misprint, where it is, as printed and corrected, and a check --
computed by flexarm, and able to fail -- that flexarm implements the correction.

:func:`errata_table` lists them all with the verdict of their checks; :func:`check_erratum`
shows what one check measures.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd
import scipy.linalg as la

from flexarm import elements as el
from flexarm.analysis import modal
from flexarm.assembly import apply_boundary_conditions, global_matrices
from flexarm.eigen import cholesky_factor
from flexarm.mesh import Mesh, mesh_model
from flexarm.model import paper_manipulator, read_table1
from flexarm.references.calculix import rectangle
from flexarm.study.paper.readings import solve
from flexarm.study.paper.table2 import read_paper_table2
from flexarm.study.verification.mode_counts import crossings


@dataclass(frozen=True)
class Erratum:
    """One misprint: where, as printed, corrected, and a check that flexarm uses the
    correction (``check()`` returns named measured values and ``holds``)."""

    key: str
    location: str
    printed: str
    corrected: str
    check: Callable[[], dict]


def bending_sign_changes(mesh: Mesh, q: np.ndarray) -> int:
    """Sign changes of the bending deflection of mode ``q`` (full global DOF vector) along
    the chain: the local transverse displacement v (Eq. 9's T) inside every element, base to
    tip (:func:`flexarm.study.verification.mode_counts.crossings`).

    >>> r = modal(paper_manipulator(), nodes=9, n_modes=2)
    >>> [bending_sign_changes(r.mesh, r.modes[:, k]) for k in range(2)]
    [0, 1]
    """
    return int(crossings(mesh, q).size)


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
    """beta_i = theta_1 + ... + theta_i (Eq. 10 with psi = 0), measured on the mesh: the angles
    of its elements (from the node coordinates) against Table I's theta_1 and theta_1 +
    theta_2, and the end of arm 2 against r_2 + L (cos beta_2, sin beta_2), r_2 the joint
    node. With Eq. 10 misread as beta_2 = theta_2 the tip would be elsewhere."""
    t = read_table1()
    theta1, theta2 = np.radians(t["theta1"]), np.radians(t["theta2"])
    mesh = mesh_model(paper_manipulator(), nodes=9)
    beta = np.array([mesh.beta[mesh.member == k][0] for k in (0, 1)])
    err = np.abs(beta - [theta1, theta1 + theta2]).max()
    joint, tip = mesh.coords[mesh.frame_nodes[1]], mesh.coords[mesh.frame_nodes[2]]
    beta2 = theta1 + theta2
    tip_err = np.hypot(*(tip - joint - t["L"] * np.array([np.cos(beta2), np.sin(beta2)])))
    misread = np.hypot(*(tip - joint - t["L"] * np.array([np.cos(theta2), np.sin(theta2)])))
    return {"beta_1 (deg)": np.degrees(beta[0]), "beta_2 (deg)": np.degrees(beta[1]),
            "max |beta - (theta_1, theta_1 + theta_2)| (rad)": err,
            "|tip - (r_2 + L (cos b_2, sin b_2))| (m)": tip_err,
            "|tip - (r_2 + L (cos th_2, sin th_2))| (m)": misread,
            "holds": bool(err < 1e-12 and tip_err < 1e-12 < misread)}  # fmt: skip


def _check_eq11():
    r = modal(paper_manipulator(), nodes=21, n_modes=3)
    res = r.residuals().max()
    without = solve(r.mesh, mass="identity").omega[0]
    return {"max backward error of K q = w^2 M q": res, "omega_1 (rad/s)": r.omega[0],
            "omega_1 of q'' + K q = 0 (rad/s)": without,
            "holds": bool(res < 1e-12)}  # fmt: skip


def _check_eq18():
    """Eq. 18, K = L^T L with L lower triangular, is Cholesky in reverse order: with J the
    exchange matrix (ones on the anti-diagonal), J K J = C C^T with C lower triangular, so
    K = L^T L with L = J C^T J, lower triangular. MATLAB's ``chol`` gives the upper R of
    K = R^T R instead; both are valid, the paper's is a convention, not a misprint."""
    mesh = mesh_model(paper_manipulator(), nodes=9)
    K_full, M_full = global_matrices(mesh)
    K = apply_boundary_conditions(K_full, M_full, mesh)[0].toarray()
    J = np.eye(len(K))[::-1]
    lower = J @ cholesky_factor(J @ K @ J).T @ J  # the paper's [L]
    err = np.abs(lower.T @ lower - K).max() / np.abs(K).max()
    upper = cholesky_factor(K).T  # MATLAB's chol: K = R^T R
    err_upper = np.abs(upper.T @ upper - K).max() / np.abs(K).max()
    is_lower = bool(np.array_equal(lower, np.tril(lower)))
    return {"max |L^T L - K| / max |K|, L lower (reverse order)": err,
            "L lower triangular": is_lower,
            "max |R^T R - K| / max |K|, R upper (MATLAB chol)": err_upper,
            "holds": bool(err < 1e-14 and is_lower and err_upper < 1e-14)}  # fmt: skip


def _check_inertia():
    robot = paper_manipulator()
    h, b = rectangle(robot.arms[0].area, robot.arms[0].inertia)
    return {"I (m^4)": robot.arms[0].inertia, "section h (m)": h, "section b (m)": b,
            "holds": bool(robot.arms[0].inertia == 9e-8 and np.isclose(h, 0.03))}  # fmt: skip


def _check_table2_order():
    """Modes are numbered by increasing frequency, and so numbered they are the fundamental
    and its overtones: the bending deflection of flexarm's modes 1, 2, 3 changes sign 0, 1, 2
    times (:func:`bending_sign_changes`), more often with every mode. The order of the
    paper's columns is stated as printed."""
    paper = read_paper_table2()
    r = modal(paper_manipulator(), nodes=21, n_modes=3)
    changes = [bending_sign_changes(r.mesh, r.modes[:, k]) for k in range(3)]
    printed = {f"{c} ascending": bool(np.all(np.diff(paper[c].to_numpy()) >= 0))
               for c in paper.columns}  # fmt: skip
    return {**printed, "sign changes of v, flexarm modes 1-3": ", ".join(map(str, changes)),
            "holds": bool(np.all(np.diff(changes) > 0))}  # fmt: skip


def _check_timoshenko():
    eb = modal(paper_manipulator(), nodes=21, n_modes=3).omega
    ti = modal(paper_manipulator(), nodes=21, n_modes=3, element="timoshenko").omega
    rel = ti / eb - 1
    return {"Timoshenko / Euler-Bernoulli - 1, mode 1": rel[0],
            "mode 3": rel[2], "holds": bool(np.all(rel < 0))}  # fmt: skip


def _check_twenty():
    """Two equal arms have 2 n + 1 nodes: a 20-node mesh does not exist (flexarm refuses it).
    The 21-node mesh of Table II has 20 elements, and 20 nodes the clamp leaves free."""
    robot = paper_manipulator()
    try:
        mesh_model(robot, nodes=20)
        refused = ""
    except ValueError as exc:
        refused = str(exc)
    mesh = mesh_model(robot, nodes=21)
    free_nodes = int((~mesh.fixed.reshape(-1, 3)).any(axis=1).sum())
    return {"mesh_model(nodes=20) refused": refused or "no: a 20-node mesh was built",
            "elements of the 21-node mesh": mesh.n_elements,
            "nodes the clamp leaves free": free_nodes,
            "holds": bool(refused and mesh.n_elements == 20)}  # fmt: skip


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


#: Statements that read like misprints but are valid conventions (checked the same way).
CONVENTIONS = (
    Erratum("eq18", "Eq. 18", "K = L^T L, L lower triangular",
            "valid as printed: Cholesky in reverse order (L = J C^T J, J the exchange matrix); "
            "MATLAB's chol gives the upper R of K = R^T R instead", _check_eq18),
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
    """The measured values behind the check of erratum ``key`` (:data:`ERRATA`, or a
    convention of :data:`CONVENTIONS`), as
    strings stable across BLAS builds: 6 significant digits, round-off shown as "< 1e-12".

    >>> check_erratum("eq2").tolist()
    ['1', '0', 'True']
    """
    found = {e.key: e for e in ERRATA + CONVENTIONS}
    if key not in found:
        raise ValueError(f"key must be one of {', '.join(found)}, got {key!r}")
    return pd.Series({k: _stable(v) for k, v in found[key].check().items()}, name=key)


def _stable(value) -> str:
    if isinstance(value, bool | np.bool_ | None | str):
        return str(value)
    value = float(value)
    if value != 0.0 and abs(value) < 1e-12:
        return "< 1e-12"
    return f"{value:.6g}"


__all__ = [
    "CONVENTIONS",
    "ERRATA",
    "Erratum",
    "bending_sign_changes",
    "check_erratum",
    "errata_table",
]

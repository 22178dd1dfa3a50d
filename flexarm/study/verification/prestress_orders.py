"""Notebooks 07 and 08a on the prestress (issue 20): the order at which the prestressed omega_1
converges to the exact prestressed solution (``method="exact"`` with gravity), and Figure 9's
omega_1(theta_1) with a motor mass at the elbow."""

from __future__ import annotations

import numpy as np
import pandas as pd

import flexarm as fa

#: q L^3 / (E I) of the standing column (issue 20's case).
COLUMN_GAMMA = 4.0


def prestress_cases(g: float = 9.81) -> dict:
    """name: (model, gravity) — the standing column (one Table I arm, clamped, upright, at
    q L^3 / EI = :data:`COLUMN_GAMMA`) and the Table I robot arm up (theta1 = 90 deg) under g."""
    t = fa.read_table1()
    arm = fa.Arm(t["L"], t["E"], t["rho"], t["S"], t["I"])
    column_g = COLUMN_GAMMA * arm.E * arm.inertia / (arm.rho * arm.area * arm.length**3)
    return {
        "standing column": (fa.Manipulator((arm,), (90.0,)), column_g),
        "Table I robot, arm up": (fa.paper_manipulator(joint_angles_deg=(90.0, 0.0)), g),
    }


def prestressed_convergence(cases: dict, meshes=(10, 20, 40)) -> pd.DataFrame:
    """Per case and mesh: omega_1 with the weight's prestress, its relative error against the
    exact prestressed solution, and the FEM's own error estimate."""
    rows = []
    for name, (model, g) in cases.items():
        exact = fa.modal(model, elements_per_arm=10, n_modes=1, method="exact", gravity=g)
        for n in meshes:
            fem = fa.modal(model, elements_per_arm=n, n_modes=1, gravity=g)
            est = 0.0 if fem.error_estimate is None else float(fem.error_estimate[0])
            rows.append(
                {
                    "case": name,
                    "elements_per_arm": n,
                    "omega1_rad_s": fem.omega[0],
                    "exact_rad_s": exact.omega[0],
                    "rel_error": fem.omega[0] / exact.omega[0] - 1,
                    "error_estimate": est,
                }
            )
    return pd.DataFrame(rows)


def observed_orders(table: pd.DataFrame) -> pd.DataFrame:
    """Order ``log2(e_h / e_h/2)`` between consecutive meshes (doubling), with its uncertainty
    from the error estimates, ``(est_h / |e_h| + est_h/2 / |e_h/2|) / ln 2``; a pair whose error
    is not above 10 times its estimate is unresolved (NaN)."""
    rows = []
    for name, g in table.groupby("case", sort=False):
        e, est, n = (g[c].to_numpy() for c in ("rel_error", "error_estimate", "elements_per_arm"))
        for i in range(len(e) - 1):
            resolved = np.all(np.abs(e[i : i + 2]) > 10 * est[i : i + 2])
            order = np.log(abs(e[i] / e[i + 1])) / np.log(n[i + 1] / n[i]) if resolved else np.nan
            spread = (est[i] / abs(e[i]) + est[i + 1] / abs(e[i + 1])) / np.log(2)
            spread = spread if resolved else np.nan  # an unresolved pair has no order to spread
            rows.append(
                {"case": name, "meshes": f"{n[i]}-{n[i + 1]}", "order": order, "spread": spread}
            )
    return pd.DataFrame(rows)


def resolved_errors(table: pd.DataFrame, digits: int = 3) -> pd.DataFrame:
    """The convergence table as committed: each relative error at ``digits`` significant
    digits where it stands 10 times above its estimate, NaN where round-off decides it, and no
    estimate column (round-off, which differs between BLAS kernels)."""
    e, est = table.rel_error.to_numpy(), table.error_estimate.to_numpy()
    shown = np.array([float(f"{x:.{digits}g}") for x in e])
    return table.drop(columns="error_estimate").assign(
        rel_error=np.where(np.abs(e) > 10 * est, shown, np.nan)
    )


def omega1_with_motor(robot, theta1, joint_mass: tuple[float, float], nodes: int, g: float):
    """omega_1 (rad/s) against theta_1 (deg) of ``robot`` under g, without and with a motor of
    ``joint_mass = (m kg, J kg m^2)`` at the elbow; and the arm-up buckling factors."""
    import dataclasses

    motor = dataclasses.replace(robot, joint_masses=(tuple(joint_mass),))
    out: dict[str, object] = {}
    for label, model in (("paper", robot), ("motor", motor)):
        out[label] = np.array(
            [
                fa.modal(model.with_angles((t, robot.joint_angles_deg[1])), nodes=nodes,
                         n_modes=1, gravity=g).omega[0]
                for t in theta1
            ]
        )  # fmt: skip
        up = fa.modal(model.with_angles((90.0, robot.joint_angles_deg[1])), nodes=nodes,
                      n_modes=1, gravity=g)  # fmt: skip
        out[f"{label}_buckling"] = up.buckling_factor
    return out


__all__ = [
    "resolved_errors",
    "COLUMN_GAMMA",
    "observed_orders",
    "omega1_with_motor",
    "prestress_cases",
    "prestressed_convergence",
]

"""Committed digits are those that round-off cannot change (issue 18).

Round-off differs between BLAS kernels (SkylakeX, Haswell, Sandybridge, ...). The tables of
data/results must print the same on all of them, so each is written at the precision its
result supports (:func:`flexarm.study.stable_digits`). A machine-independent proxy for "another
kernel": scale E and rho by 1 +- 1e-13, a perturbation of round-off size, recompute the key
tables as their notebooks do, and require the committed bytes back.
"""

import dataclasses
import io

import numpy as np
import pandas as pd
import pytest

import flexarm as fa
from flexarm.study import RESULTS, stable_digits, stable_number
from flexarm.study.paper import table2 as paper
from flexarm.study.verification import convergence

#: Relative size of the perturbation: a few hundred eps, like the spread between kernels.
PERTURBATION = 1e-13


def perturbed(robot, sign: float):
    """``robot`` with E and rho of every arm scaled by ``1 + sign * PERTURBATION``."""
    f = 1.0 + sign * PERTURBATION
    arms = tuple(dataclasses.replace(a, E=a.E * f, rho=a.rho * f) for a in robot.arms)
    return dataclasses.replace(robot, arms=arms)


def as_csv(df: pd.DataFrame, index: bool = True, **precision) -> str:
    """The bytes :func:`flexarm.study.write_table` writes for ``df``."""
    buffer = io.StringIO()
    stable_digits(df, **precision).to_csv(buffer, index=index, lineterminator="\n")
    return buffer.getvalue()


def committed(name: str) -> str:
    return (RESULTS / f"{name}.csv").read_text()


@pytest.mark.parametrize("sign", [-1.0, 1.0])
def test_table2_prints_the_same_under_a_round_off_perturbation(sign):
    robot = perturbed(fa.paper_manipulator(), sign)
    ours = paper.flexarm_table2(robot, 3, 200).join(paper.calculix_columns(3))
    assert as_csv(ours.join(paper.read_paper_table2())) == committed("table2")


@pytest.mark.parametrize("sign", [-1.0, 1.0])
def test_exact_table_prints_the_same_under_a_round_off_perturbation(sign):
    robots = {
        b: perturbed(fa.paper_manipulator(base=b), sign) for b in ("clamped", "pinned", "free")
    }
    assert as_csv(convergence.exact_table(robots, 6)) == committed("verification_exact")


@pytest.mark.parametrize("sign", [-1.0, 1.0])
def test_convergence_table_prints_the_same_under_a_round_off_perturbation(sign):
    robot = perturbed(fa.paper_manipulator(), sign)
    meshes = [4, 8, 16, 32, 64, 128, 256, 512, 640]  # notebook 08a's parameters
    table = convergence.rounded_table(convergence.convergence_table(robot, meshes, 6))
    assert as_csv(table, index=False) == committed("verification_convergence")


def test_the_perturbation_is_seen_by_the_solver():
    """The check above can fail: the perturbation moves omega by ~5e-14, which unrounded
    output shows."""
    plain = fa.modal(fa.paper_manipulator(), nodes=9)
    moved = fa.modal(perturbed(fa.paper_manipulator(), 1.0), nodes=9).omega
    assert np.any(plain.omega != moved)
    assert np.all(np.abs(moved / plain.omega - 1) < 10 * plain.error_estimate + 1e-12)


def test_stable_digits_rounds_by_column_and_zeroes_round_off():
    df = pd.DataFrame(
        {
            "omega": [39.257821834, 236.52761],
            "residual_m": [0.0028186345, 3e-19],
            "vs_exudyn_percent": [-12.492331, -12.49282],
            "name": ["a", "b"],
        }
    )
    out = stable_digits(df, digits={"residual_m": 5})
    assert out.omega.tolist() == ["39.25782", "236.5276"]  # CSV_DIGITS = 7
    assert out.residual_m.tolist() == ["0.0028186", "0"]  # 3e-19 of 2.8e-3: round-off
    assert out.vs_exudyn_percent.tolist() == ["-12.492", "-12.493"]  # 3 decimals of a point
    assert out.name.tolist() == ["a", "b"]


def test_stable_number_never_prints_minus_zero():
    assert stable_number(-1e-30, digits=5) == "-1e-30"
    assert stable_number(-1e-30, decimals=4) == "0"
    assert stable_number(-0.0, digits=3) == "0"


@pytest.mark.parametrize("kind", ["line", "log", "fill", "scatter"])
def test_a_figure_has_the_same_bytes_under_a_round_off_perturbation(tmp_path, kind):
    """save_figure rounds limits and data (rounding.stabilize): a 1e-9 change of every value,
    which would move thousands of antialiased pixels, leaves the PNG byte-identical."""
    import matplotlib.pyplot as plt

    from flexarm.study.plotting import save_figure

    x = np.linspace(0.0, 10.0, 2000)
    images = []
    for k, scale in enumerate((1.0, 1.0 + 1e-9, 1.0 - 3e-9)):
        fig, ax = plt.subplots()
        if kind == "line":
            ax.plot(x, scale * np.sin(x))
        elif kind == "log":
            ax.loglog(x + 1.0, scale * (x + 1.0) ** -4)
        elif kind == "fill":
            ax.fill_between(x, 0.0, scale * np.cos(x))
        else:
            ax.scatter(x[::50], scale * np.sin(x[::50]))
        save_figure(fig, tmp_path / f"{k}.png")
        plt.close(fig)
        images.append((tmp_path / f"{k}.png").read_bytes())
    assert images[1] == images[0] and images[2] == images[0]

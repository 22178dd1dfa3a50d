"""One number per study helper that had none (scikit-fem's way of testing its examples): the
symbolic derivation's shape functions and rotation, the bench's table formatting, plain eigh
and timing, and the README's paragraph, each against a hand computation or a library call."""

import numpy as np
import pytest
import sympy as sp
from shared import within_estimates

import flexarm as fa
from flexarm.study import readme
from flexarm.study.bench import peers, table, timing
from flexarm.study.verification import symbolic


def test_hermite_shape_functions_at_mid_element_are_the_hand_values():
    """At x = L / 2: N_u = (1/2, 1/2), N_v = (1/2, L/8, 1/2, -L/8) (Przemieniecki, Eq. 5.108)."""
    Nu, Nv = symbolic.shape_functions()
    mid = Nu.col_join(Nv).subs(symbolic.x, symbolic.L / 2)
    L = symbolic.L
    want = sp.Matrix([[sp.Rational(1, 2), 0, 0, sp.Rational(1, 2), 0, 0],
                      [0, sp.Rational(1, 2), L / 8, 0, sp.Rational(1, 2), -L / 8]])  # fmt: skip
    assert sp.simplify(mid - want) == sp.zeros(2, 6)


def test_derived_rotation_is_orthogonal_and_the_printed_one_is_not():
    beta = symbolic.beta
    T = symbolic.derived_rotation().subs(beta, sp.pi / 3)
    assert sp.simplify(T * T.T) == sp.eye(3)
    printed = symbolic.printed_rotation().subs(beta, sp.pi / 3)
    # the printed second row (-sin cos, 0, 0): det = sin^2 cos = 3/8 at 60 deg, not 1
    assert sp.simplify(printed.det()) == sp.Rational(3, 8)


def test_max_relative_difference_of_one_perturbed_entry():
    T = symbolic.derived_rotation()
    numeric = np.array(T.subs(symbolic.beta, 0.0), dtype=float)
    numeric[0, 1] = 0.01  # the identity with one entry off by 1 % of its largest entry
    assert symbolic.max_relative_difference(numeric, T, {symbolic.beta: 0.0}) == pytest.approx(
        0.01, rel=1e-12
    )


def test_bench_formatting_of_slopes_and_formulation_round_off():
    assert table.format_slope(None) == "-" and table.format_slope(-3.98765) == "-3.99"
    result = {"formulations": {"rows": [
        {"elements_per_arm": 8, "sweep": 100.0, "cholesky": 100.0 * (1 + 3e-9),
         "eigh": 100.0 * (1 + 1e-13)},
    ]}}  # fmt: skip
    row = table.formulation_roundoff(result).loc[8]
    assert row[table.FORMULATIONS["cholesky"]] == "< 1e-8"  # 3e-9 rounds up to its decade
    assert row[table.FORMULATIONS["eigh"]] == "< 1e-11"
    assert row[table.FORMULATIONS["sparse"]] == "-"


def test_plain_eigh_gives_the_library_frequencies_on_the_same_mesh():
    robot = fa.paper_manipulator()
    got = peers.eigh_omega(robot, (30.0, 60.0), n_modes=3)
    # plain eigh(K, M) loses digits the inverse formulation keeps: allow both estimates
    r, plain = (
        fa.modal(robot.with_angles((30.0, 60.0)), elements_per_arm=10, n_modes=3, method=m)
        for m in ("cholesky", "eigh")
    )
    assert within_estimates(got, r.omega, r.error_estimate, plain.error_estimate) <= 1


def test_median_time_calls_once_to_warm_up_then_repeats():
    calls = []
    t = timing.median_time(lambda: calls.append(1), 5)
    assert len(calls) == 6 and 0 <= t < 1.0


def test_readme_paragraph_wraps_to_its_width_and_keeps_every_word():
    text = "word " * 60
    out = readme.paragraph(text, width=30, indent="  ")
    lines = out.split("\n")
    assert max(map(len, lines)) <= 30 and out.split() == text.split()
    assert all(line.startswith("  ") for line in lines[1:])
    # "word" x 6 fill the first 30 columns (29), 5 the indented ones (2 + 24): 1 + ceil(54 / 5)
    assert len(lines) == 12

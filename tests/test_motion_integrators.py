"""flexarm.motion.integrators.second_order_filter: the numpy loop is scipy.signal.lfilter's
transposed direct form operation by operation (the same numbers), and a short linear simulation
no longer imports scipy.signal (1.7 s)."""

import subprocess
import sys

import numpy as np
import pytest

from flexarm.motion import integrators


@pytest.mark.parametrize("seed", [0, 1])
def test_the_loop_gives_lfilters_numbers(seed, monkeypatch):
    from scipy.signal import lfilter  # here, not at collection (a second of import per worker)

    rng = np.random.default_rng(seed)
    k, n = 7, 500
    x = rng.standard_normal((n, k))
    radius, angle = rng.uniform(0.9, 1.0, k), rng.uniform(0.01, 3.0, k)  # stable poles
    a1, a2 = -2 * radius * np.cos(angle), radius**2
    b1, b2 = rng.standard_normal(k), rng.standard_normal(k)
    want = np.column_stack(
        [lfilter([0.0, b1[j], b2[j]], [1.0, a1[j], a2[j]], x[:, j]) for j in range(k)]
    )
    monkeypatch.setattr(integrators, "_looped", [0])
    np.testing.assert_array_equal(integrators.second_order_filter(b1, b2, a1, a2, x), want)
    monkeypatch.setattr(integrators, "_looped", [integrators.LOOP_BUDGET + 1])  # lfilter's path
    np.testing.assert_array_equal(integrators.second_order_filter(b1, b2, a1, a2, x), want)


def test_a_linear_simulation_does_not_import_scipy_signal():
    code = (
        "import sys, flexarm as fa\n"
        "r = fa.simulate(fa.paper_manipulator(), move_time=1.0, physics='linear')\n"
        "assert r.residual_amplitude > 0\n"
        "print('scipy.signal' in sys.modules)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "False"

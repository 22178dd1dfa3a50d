"""Every in-process method on random robots: they agree within a stated bound, or say why not.

Robots of 1-4 arms at random angles, clamped, pinned or free, with a payload and a hub from 0 to
1e3 times the arm mass, meshed with 2-400 elements per arm. For each method the outcome is one
of: the answer within the bound below, an AccuracyWarning, or a one-line refusal
(SolverCheckError, SingularStiffnessError, MemoryError, ValueError). Never a silent difference.

Bounds (relative, on the elastic frequencies):
* FEM methods of the same mesh (cholesky, eigh, sparse, fa.sweep) against each other: 1e-6,
  the accuracy check's own tolerance (each estimate is at most ACCURACY_RTOL unless it warned);
* exact against the FEM: below it (consistent mass gives upper bounds, Rayleigh-Ritz) to 1e-7,
  and, from 5 elements per arm, above 1 / 1.5 of it on the two lowest elastic modes (a gross
  check that no mode is missing).
"""

import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from shared import ARM

import flexarm as fa
from flexarm.results import SolverCheckError

REFUSALS = (SolverCheckError, np.linalg.LinAlgError, MemoryError, ValueError)
N_MODES = 4
#: Dense methods run up to this many free DOF (time of the test).
DENSE_DOF = 900
FEM_RTOL = 1e-6


def outcome(fn):
    """(omega or None, warned): the answer, or None if refused; whether it warned."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", fa.AccuracyWarning)
        try:
            omega = fn()
        except REFUSALS:
            return None, True
    return np.asarray(omega), any(issubclass(w.category, fa.AccuracyWarning) for w in caught)


def elastic_rel(a, b, n_rigid):
    return np.abs(a[n_rigid:] / b[n_rigid:] - 1.0)


robots = st.builds(
    lambda angles, base, tip, hub: fa.Manipulator(
        (ARM,) * len(angles),
        tuple(angles),
        base=base,
        tip_mass=tip * ARM.mass,
        hub_inertia=hub * ARM.mass * ARM.length**2 if base != "clamped" else 0.0,
    ),
    st.lists(st.floats(-170, 170), min_size=1, max_size=4),
    st.sampled_from(["clamped", "pinned", "free"]),
    st.sampled_from([0.0, 1e-3, 0.1, 1.0, 10.0, 1e3]),
    st.sampled_from([0.0, 1e-2, 1.0, 1e3]),
)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(robot=robots, elements_per_arm=st.sampled_from([2, 3, 5, 12, 40, 400]))
def test_methods_agree_or_warn(robot, elements_per_arm):
    n_free = 3 * robot.n_arms * elements_per_arm + 3
    angles = [robot.joint_angles_deg]
    sweep, sweep_warned = outcome(
        lambda: fa.sweep(robot, angles, elements_per_arm=elements_per_arm, n_modes=N_MODES)[0]
    )
    runs = {"sweep": (sweep, sweep_warned)}
    methods = ["sparse"] + (["cholesky", "eigh"] if n_free <= DENSE_DOF else [])
    results = {}
    for method in methods:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", fa.AccuracyWarning)
            try:
                r = fa.modal(robot, elements_per_arm, n_modes=N_MODES, method=method)
            except REFUSALS:
                runs[method] = (None, True)
                continue
        results[method] = r
        runs[method] = (r.omega, any(w.category is fa.AccuracyWarning for w in caught))
    n_rigid = {"clamped": 0, "pinned": 1, "free": 3}[robot.base]
    for method, (omega, warned) in runs.items():
        event(f"{method}: {'refused' if omega is None else 'warned' if warned else 'answered'}")
    answered = {m: w for m, (w, warned) in runs.items() if w is not None and not warned}
    assert answered, f"every method refused or warned: {runs}"  # one always answers
    reference = next(iter(answered.values()))
    for method, omega in answered.items():
        assert np.all(omega[:n_rigid] == 0.0), method
        assert elastic_rel(omega, reference, n_rigid).max() < 2 * FEM_RTOL, method
    if elements_per_arm <= 40:
        exact, warned = outcome(
            lambda: fa.modal(robot, elements_per_arm, n_modes=N_MODES, method="exact").omega
        )
        if exact is not None and not warned:
            rel = exact[n_rigid:] / reference[n_rigid:]
            assert np.all(rel <= 1 + 1e-7), rel
            if elements_per_arm >= 5:  # the lowest two elastic modes are resolved
                assert np.all(rel[:2] > 1 / 1.5), rel


@pytest.mark.parametrize("base", ["clamped", "pinned", "free"])
def test_the_paper_robot_gets_an_answer_from_every_method(base):
    """Not a vacuous property: on the paper's robot no method refuses or warns."""
    robot = fa.paper_manipulator(base=base)
    for method in ("cholesky", "eigh", "sparse", "exact"):
        omega, warned = outcome(lambda m=method: fa.modal(robot, nodes=21, method=m).omega)
        assert omega is not None and not warned, method

"""The cached Exudyn tip histories (flexarm.study.verification.exudyn_cache, data/reference/):
every stored key equals the inputs that the current code gives its case, a changed input or an
uncached case fails loudly with the command that regenerates the cache, and one case is rerun
live and must reproduce the stored history."""

import dataclasses
from collections import Counter

import numpy as np
import pytest

from flexarm.study.verification import exudyn_cache as cache
from flexarm.study.verification import exudyn_runs as runs

#: The live case: the shortest run (the 0.37 s move, 1615 samples at T1/256).
LIVE = cache.coupled_name(0.0, "rest-to-rest", 0.37, "none", 4)
#: The tip error of one Exudyn step at Newton's absolute goal (m), as _settings states it.
TIP_ERROR = 1e-9


def test_the_cache_holds_every_case_and_nothing_else():
    assert set(cache.stored_keys()) == set(cache.CASES)
    with np.load(cache.HISTORIES) as data:
        assert set(data.files) == set(cache.CASES)


@pytest.mark.parametrize("name", sorted(cache.CASES))
def test_every_stored_key_is_the_current_inputs_of_its_case(name):
    stored = cache.stored_keys()[name]
    current = cache.key(cache.CASES[name]())
    assert cache.differences(stored, current) == [], f"stale: {cache.REGENERATE}"
    with np.load(cache.HISTORIES) as data:
        samples = data[name]
    columns = 5 if "kp" in stored else 3  # t, tip (x, y) and, on the PD motor, hub angle, rate
    assert samples.shape == (stored["steps"] + 1, columns)
    np.testing.assert_allclose(samples[:, 0], stored["dt"] * np.arange(stored["steps"] + 1))


def test_a_changed_input_or_an_unknown_case_fails_loudly():
    run = cache.CASES[LIVE]()
    cache.history(LIVE, run)  # the current inputs: accepted
    moved = dataclasses.replace(run, dt=run.dt * (1 + 10 * cache.KEY_RTOL))
    with pytest.raises(
        cache.StaleCacheError, match=r"stale \([^)]*\bdt\b[^)]*\): run make references"
    ):
        cache.history(LIVE, moved)
    heavier = dataclasses.replace(run, gravity=9.80)
    with pytest.raises(cache.StaleCacheError, match=r"gravity changed"):
        cache.history(LIVE, heavier)
    with pytest.raises(cache.StaleCacheError, match=r"not cached: run make references"):
        cache.history("no such case", run)
    stored = cache.stored_keys()[LIVE]
    assert cache.differences(stored, {**stored, "source": "0" * 16}) == ["source"]


def test_one_case_rerun_live_reproduces_the_cache():
    pytest.importorskip(
        "exudyn",
        reason="Exudyn is not installed (pip install exudyn==1.13.6, see environment.txt)",
    )
    run = cache.CASES[LIVE]()
    live, cached = run.live(), cache.history(LIVE, run)
    np.testing.assert_array_equal(live.t, cached.t)
    # identical bytes on the machine that wrote the cache; elsewhere Newton may stop at
    # another iterate within its absolute goal (fx.NEWTON_TOLERANCE = 1e-5 N, a tip error
    # ~1e-9 m: flexarm.references.exudyn._settings), so 10 times that is allowed
    err = np.abs(live.deflection("hub") - cached.deflection("hub")).max()
    assert err <= 10 * TIP_ERROR


#: One of notebook 10a's cached runs (Section VI's straight robot, the 1 s 90 deg move).
NOTEBOOK_CASE = "10a theta2=0 rest-to-rest 1s none dt=0.001"


def test_the_notebook_cases_are_the_runs_that_simulate_exudyn_hands_exudyn():
    """A notebook case is cached under the very inputs that simulate_exudyn (as
    model_comparison.exudyn_run calls it) gives Exudyn: its runner reads the case and counts it
    as stored. (Exudyn still computes the static tip and omega1, 25 ms.)"""
    pytest.importorskip("exudyn", reason="Exudyn is not installed (see environment.txt)")
    from flexarm.motion.multibody import simulate_exudyn
    from flexarm.study import model_comparison as cmp

    robot = cache.CASES[NOTEBOOK_CASE]().robot
    before = runs.SOURCES["stored"]
    move, time, angle = cmp.MOVES_COMPARED[0]
    response = simulate_exudyn(
        robot, move, time, angle, "none", gravity=9.81, runner=runs.stored_or_live
    )
    assert runs.SOURCES["stored"] == before + 1
    stored = cache.history(NOTEBOOK_CASE)
    np.testing.assert_array_equal(response.history.tip, stored.tip)
    np.testing.assert_array_equal(response.history.theta, stored.theta)


def test_a_run_the_cache_does_not_hold_is_not_matched_and_a_stale_one_fails_loudly(
    monkeypatch,
):
    run = cache.CASES[NOTEBOOK_CASE]()
    assert runs.matching(run) == NOTEBOOK_CASE
    other = cache.notebook_run(-30.0, "rest-to-rest", 1.0, 90.0, "none")  # not cached
    assert runs.matching(other) is None
    assert "10a theta2=-30" not in " ".join(cache.CASES)
    stored = cache.stored_keys()
    changed = {name: {**k, "source": "0" * 16} for name, k in stored.items()}
    monkeypatch.setattr(runs, "stored_keys", lambda: changed)
    with pytest.raises(cache.StaleCacheError, match=r"stale \(source changed\): run make"):
        runs.matching(run)
    assert runs.matching(other) is None  # another run: made live, not refused


def test_provenance_counts_the_runs_of_each_kind(monkeypatch):
    monkeypatch.setattr(runs, "SOURCES", Counter(stored=13, live=0))
    line = runs.provenance()
    assert line.startswith(f"Exudyn {cache.fx.EXUDYN_VERSION}: 13 runs read from ")
    assert line.endswith(", 0 run live")


def test_a_closed_loop_case_rerun_live_reproduces_the_cache():
    """The shortest run on the PD motor (the weight held arm down, 371 samples): its tip and
    hub angle as stored, the torque as the motor makes it."""
    pytest.importorskip("exudyn", reason="Exudyn is not installed (see environment.txt)")
    name = next(n for n in cache.CASES if n.startswith("servo") and n.endswith("settle 0s"))
    run = cache.CASES[name]()
    live, cached = run.live(), cache.history(name, run)
    np.testing.assert_array_equal(live.t, cached.t)
    assert np.abs(live.tip - cached.tip).max() <= 10 * TIP_ERROR
    # the hub angle to the tip's error over the robot's length, its rate to what the
    # trapezoidal rule makes of it (v' = 2 dq / dt - v), the torque to kp and kd times those
    angle = 10 * TIP_ERROR / sum(a.length for a in run.robot.arms)
    rate = 2 * angle / run.dt
    assert np.abs(live.theta - cached.theta).max() <= angle
    assert np.abs(live.rate - cached.rate).max() <= rate
    torque = run.gains.kp * angle + run.gains.kd * rate
    assert np.abs(live.torque - cached.torque).max() <= torque

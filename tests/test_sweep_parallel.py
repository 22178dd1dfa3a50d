"""fa.sweep(workers=, progress=): chunks on several processes give the frequencies of one
process bit for bit (same chunks, each computed by the same code under one BLAS thread on the
same machine, from fixed random starts: nothing depends on which process ran it); the bar;
bad values refused in one line."""

import numpy as np
import pytest

import flexarm as fa
import flexarm.sweeping.parallel as parallel


def grid(n2=4, n3=150):
    theta2, theta3 = np.meshgrid(
        np.linspace(-60.0, 60.0, n2), np.linspace(-180.0, 180.0, n3), indexing="ij"
    )
    return np.column_stack([np.full(theta2.size, 30.0), theta2.ravel(), theta3.ravel()])


ARM = fa.paper_manipulator().arms[0]


@pytest.mark.parametrize("method", [None, "spawn"])
def test_two_workers_give_one_workers_frequencies_bit_for_bit(monkeypatch, method):
    monkeypatch.setattr(parallel, "PARALLEL_MIN_NODES", 0)  # a pool even for this small sweep
    monkeypatch.setattr(parallel, "START_METHOD", method)
    robot = fa.Manipulator((ARM, ARM, ARM), (0.0, 0.0, 0.0), base="pinned", tip_mass=0.2)
    angles = grid()  # 600 configurations of 31 nodes: 3 chunks
    one = fa.sweep(robot, angles, n_modes=4, workers=1)
    two = fa.sweep(robot, angles, n_modes=4, workers=2)
    assert np.array_equal(one, two)


def test_all_cores(monkeypatch):
    monkeypatch.setattr(parallel, "cpu_cores", lambda: 3)
    assert parallel.worker_count(-1) == parallel.worker_count(None) == 3
    assert parallel.worker_count(2) == 2


@pytest.mark.parametrize("workers", [0, -2, 1.5, True, "2", [2]])
def test_bad_workers_are_refused_in_one_line(workers):
    with pytest.raises(ValueError, match=r"^workers must be an integer >= 1, or -1 or None") as e:
        fa.sweep(fa.paper_manipulator(), [[0.0, 0.0]], workers=workers)
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("progress", ["yes", 1, 0.0])
def test_bad_progress_is_refused_in_one_line(progress):
    with pytest.raises(ValueError, match=r"^progress must be True, False or None") as e:
        fa.sweep(fa.paper_manipulator(), [[0.0, 0.0]], progress=progress)
    assert "\n" not in str(e.value)


def test_the_bar_shows_when_asked_and_not_by_default_off_a_terminal(capsys):
    angles = np.column_stack([np.zeros(400), np.linspace(-180.0, 180.0, 400)])
    quiet = fa.sweep(fa.paper_manipulator(), angles)  # pytest's stderr is not a terminal
    assert capsys.readouterr().err == ""
    shown = fa.sweep(fa.paper_manipulator(), angles, progress=True)
    assert "fa.sweep" in capsys.readouterr().err
    assert np.array_equal(quiet, shown)


def test_auto_progress_needs_a_long_sweep_and_a_terminal(monkeypatch):
    class Terminal:
        def isatty(self):
            return True

    monkeypatch.setattr(parallel.sys, "stderr", Terminal())
    assert parallel.show_progress(None, parallel.PROGRESS_MIN_NODES)
    assert not parallel.show_progress(None, parallel.PROGRESS_MIN_NODES - 1)
    assert not parallel.show_progress(False, 10**9)

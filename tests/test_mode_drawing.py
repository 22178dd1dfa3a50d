"""The mode figures' physical scale and the shape comparisons of notebooks 05 and 06
(flexarm.study.plotting), and where a mode crosses the robot
(flexarm.study.verification.mode_counts), against the closed-form cantilever."""

from __future__ import annotations

import numpy as np
import pytest

import flexarm as fa
from flexarm.study import plotting
from flexarm.study.verification.mode_counts import crossings, transverse_along

#: Nodes of the clamped-free beam's modes 2 and 3, x / L (Blevins, Table 8-1).
CANTILEVER_NODES = {2: [0.7834], 3: [0.5036, 0.8677]}


def straight_robot(nodes=41):
    return fa.modal(fa.paper_manipulator(joint_angles_deg=(0.0, 0.0)), nodes=nodes, n_modes=4)


def test_straight_robot_mode_crossings_are_the_cantilever_nodes():
    """Two straight arms are one 2 m cantilever: mode k crosses k - 1 times, at its nodes."""
    r = straight_robot()
    bending = [k for k in range(4) if np.ptp(r.nodal(k)[:, 1]) > np.ptp(r.nodal(k)[:, 0])]
    assert len(bending) >= 3  # an axial mode may sit among them
    for k, mode in enumerate(bending[:3], start=1):
        found = crossings(r.mesh, r.modes[:, mode]) / 2.0
        assert found.size == k - 1
        if k > 1:
            assert found == pytest.approx(CANTILEVER_NODES[k], abs=2e-3)


def test_transverse_displacement_is_the_local_v_and_vanishes_at_the_clamp():
    r = straight_robot(21)
    s, v = transverse_along(r.mesh, r.modes[:, 0])
    assert s[0] == 0 and s[-1] == pytest.approx(2.0)
    assert v[0] == 0.0
    assert v[-1] == pytest.approx(r.nodal(0)[-1, 1])  # straight along X: local v = global v


def test_mode_scale_draws_the_largest_displacement_at_ten_percent_of_the_arm():
    r = fa.modal(fa.paper_manipulator(), nodes=21, n_modes=3)
    assert plotting.arm_length(r.mesh) == pytest.approx(1.0)
    for k in range(3):
        q = r.modes[:, k]
        drawn = plotting.mode_scale(r.mesh, q) * np.hypot(q[0::3], q[1::3]).max()
        assert drawn == pytest.approx(0.10)
    assert "10% of the arm length (0.1 m)" in plotting.scale_note(r.mesh)


def test_displacement_along_is_the_nodal_field_at_the_nodes():
    r = fa.modal(fa.paper_manipulator(), nodes=21, n_modes=2)
    s, d = plotting.displacement_along(r.mesh, r.modes[:, 1], 0.05)
    assert s[-1] == pytest.approx(2.0) and len(s) == 41
    assert d[::2] == pytest.approx(r.nodal(1)[:, :2], abs=1e-15)
    with pytest.raises(ValueError, match="step must divide"):
        plotting.displacement_along(r.mesh, r.modes[:, 1], 0.03)


def test_shape_difference_vanishes_for_the_same_mesh_and_shrinks_with_refinement():
    robot = fa.paper_manipulator()
    fine = fa.modal(robot, nodes=41, n_modes=3)
    _, same = plotting.shape_difference(fine, fine, 2, 0.025)
    assert same.max() < 1e-12
    coarse = [fa.modal(robot, nodes=n, n_modes=3) for n in (9, 21)]
    worst = [plotting.shape_difference(fine, c, 2, 0.025)[1].max() for c in coarse]
    assert worst[1] < worst[0] / 8  # h^2 or better in the shape


def test_the_animated_mode_is_the_gif_matplotlibs_own_writer_makes(tmp_path):
    """animate_mode draws only the moving line and what lies above it per frame: its GIF has
    the bytes that FuncAnimation + PillowWriter make by redrawing the whole figure per frame."""
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter

    plotting.use_style()
    result = fa.modal(fa.paper_manipulator(), nodes=9, n_modes=2)
    ours = plotting.animate_mode(result, 1, tmp_path / "ours.gif", frames=5, fps=5)
    fig, _, line, shapes = plotting.mode_animation(result, 1, frames=5)

    def draw(k):
        line.set_data(*shapes[k])
        return (line,)

    theirs = tmp_path / "theirs.gif"
    FuncAnimation(fig, draw, frames=5, blit=True).save(theirs, writer=PillowWriter(fps=5))
    plt.close(fig)
    assert ours.read_bytes() == theirs.read_bytes()

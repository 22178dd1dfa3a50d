"""fa.sweep: equal to fa.modal configuration by configuration, heavy payloads, the accuracy check
and its fallback, shapes, input errors."""

import warnings
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import flexarm as fa
import flexarm.sweeping as sweeping
from flexarm.mesh import mesh_model, rigid_body_count
from flexarm.results import ACCURACY_RTOL, AccuracyWarning
from flexarm.sweeping import subspace, sweep

RTOL = 1e-10  # both sides are accurate to a few 1e-11 on the 21-node model (see sweeping)


def modal_omega(robot, angles, **kw):
    return np.array([fa.modal(robot.with_angles(tuple(a)), **kw).omega for a in angles])


def assert_matches_modal(robot, angles, n_modes, **mesh):
    got = sweep(robot, angles, n_modes=n_modes, **mesh)
    want = modal_omega(robot, angles, n_modes=n_modes, **mesh)
    n_rigid = rigid_body_count(mesh_model(robot, elements_per_arm=1))
    assert got.shape == (len(angles), n_modes)
    assert np.all(got[:, :n_rigid] == 0.0)  # rigid-body modes are exactly 0 in the sweep...
    assert np.all(want[:, :n_rigid] < 1e-3 * want[:, n_rigid:].min())  # ... and ~0 in modal
    np.testing.assert_allclose(got[:, n_rigid:], want[:, n_rigid:], rtol=RTOL, atol=0)


def configurations(n, n_arms=2, seed=0):
    rng = np.random.default_rng(seed)
    special = np.array([[45.0, -15.0], [0.0, 0.0], [30.0, 180.0], [-90.0, -180.0], [10, 90]])
    angles = rng.uniform(-180.0, 180.0, size=(n, n_arms))
    return np.vstack([special[:, :n_arms], angles]) if n_arms == 2 else angles


def test_paper_configuration_gives_the_reference_frequencies():
    got = sweep(fa.paper_manipulator(), [[45.0, -15.0]], n_modes=6)[0]
    np.testing.assert_allclose(
        got, [39.2578, 236.528, 683.553, 1294.98, 2214.93, 3126.84], rtol=5e-6
    )


def test_clamped_sweep_equals_modal_per_configuration():
    assert_matches_modal(fa.paper_manipulator(), configurations(40), n_modes=3)


def test_theta2_sweep_over_the_full_circle_equals_modal():
    theta2 = np.linspace(-180.0, 180.0, 61)
    angles = np.column_stack([np.full_like(theta2, 45.0), theta2])
    assert_matches_modal(fa.paper_manipulator(), angles, n_modes=6)


@pytest.mark.parametrize(
    "base, payload",
    [
        ("pinned", {}),
        ("pinned", {"tip_mass": 0.5, "tip_inertia": 0.01, "hub_inertia": 0.02}),
        ("free", {}),
        ("free", {"tip_mass": 2.0, "tip_inertia": 0.05}),
        ("clamped", {"tip_mass": 1.0, "tip_inertia": 0.02, "hub_inertia": 0.1}),
    ],
)
def test_bases_and_payloads_equal_modal(base, payload):
    robot = fa.paper_manipulator(base=base, **payload)
    assert_matches_modal(robot, configurations(8, seed=1), n_modes=6)


@pytest.mark.parametrize("mesh", [{"nodes": 9}, {"elements_per_arm": 1}, {"nodes": 13}])
def test_mesh_sizes_equal_modal(mesh):
    assert_matches_modal(fa.paper_manipulator(), configurations(6, seed=2), n_modes=4, **mesh)


def test_finer_meshes_agree_with_modal_within_its_round_off():
    """fa.modal's dense Cholesky reduction loses digits as the mesh is refined (about 3e-10
    at 40 elements per arm, 1e-8 at 160, see the benchmark); the sweep does not."""
    robot, angles = fa.paper_manipulator(), configurations(4, seed=5)
    got = sweep(robot, angles, n_modes=3, elements_per_arm=40)
    want = modal_omega(robot, angles, n_modes=3, elements_per_arm=40)
    np.testing.assert_allclose(got, want, rtol=3e-9)


def test_sweep_keeps_fourth_order_convergence_down_to_1e_13():
    """Hermite beam elements converge as h^4 in omega (Strang & Fix, An Analysis of the Finite
    Element Method, Sec. 6.3): on the straight robot (theta2 = 0, pure bending in mode 1)
    omega(n) - omega(2n) shrinks 16-fold per halving. From 80 to 320 elements per arm these
    differences are ~1e-11 to ~8e-13 relative: the ratio stays 16 only if the solver is
    accurate to ~1e-14. (fa.modal's dense reduction gives 13, 1.9, -0.05 on the same meshes.)
    """
    robot = fa.paper_manipulator()
    ns = (20, 40, 80, 160, 320)
    w = np.array([sweep(robot, [[45.0, 0.0]], elements_per_arm=n)[0, 0] for n in ns])
    diff = -np.diff(w)
    assert np.all(diff > 0)  # conforming elements converge from above
    np.testing.assert_allclose(diff[:-1] / diff[1:], 16.0, rtol=0.02)


def test_timoshenko_element_equals_modal():
    robot = fa.paper_manipulator()
    angles = configurations(6, seed=3)
    got = sweep(robot, angles, n_modes=4, element="timoshenko")
    want = modal_omega(robot, angles, n_modes=4, element="timoshenko")
    np.testing.assert_allclose(got, want, rtol=RTOL)


def test_three_unequal_arms_equal_modal():
    arms = (
        fa.Arm(1.0, 71e9, 2710.0, 0.0012, 9e-8),
        fa.Arm(0.7, 200e9, 7850.0, 0.0008, 4e-8),
        fa.Arm(0.4, 71e9, 2710.0, 0.0005, 1e-8),
    )
    robot = fa.Manipulator(arms, (0.0, 0.0, 0.0), tip_mass=0.3)
    assert_matches_modal(robot, configurations(10, n_arms=3, seed=4), n_modes=5, nodes=25)


def test_one_arm_robot_has_the_frequencies_of_its_cantilever():
    robot = fa.Manipulator((fa.Arm(1.0, 71e9, 2710.0, 0.0012, 9e-8),), (0.0,))
    got = sweep(robot, [[0.0], [33.0], [-120.0]], n_modes=3)
    np.testing.assert_allclose(got, np.repeat(got[:1], 3, axis=0), rtol=1e-12)
    np.testing.assert_allclose(got[0], fa.modal(robot, n_modes=3).omega, rtol=RTOL)


def test_theta1_turns_the_whole_robot_and_changes_nothing():
    theta1 = np.linspace(-180.0, 180.0, 7)
    angles = np.column_stack([theta1, np.full_like(theta1, -15.0)])
    got = sweep(fa.paper_manipulator(), angles)
    assert np.all(got == got[0])
    np.testing.assert_allclose(got, modal_omega(fa.paper_manipulator(), angles, n_modes=3), 1e-10)


@settings(max_examples=15, deadline=None)
@given(
    st.lists(st.floats(-360.0, 360.0), min_size=2, max_size=2),
    st.sampled_from(["clamped", "pinned", "free"]),
    st.floats(0.0, 5.0),
)
def test_random_configuration_equals_modal(angles, base, tip_mass):
    robot = fa.paper_manipulator(base=base, tip_mass=tip_mass)
    assert_matches_modal(robot, np.array([angles]), n_modes=5)


def test_shapes_and_list_input():
    robot = fa.paper_manipulator()
    assert sweep(robot, [[45.0, -15.0], [45.0, 0.0]], n_modes=2).shape == (2, 2)
    assert sweep(robot, np.empty((0, 2))).shape == (0, 3)
    out = sweep(robot, [[45.0, -15.0]] * 3)
    assert out.dtype == float and np.all(np.diff(out, axis=1) > 0)


# --- input errors: one line naming the parameter, the (short) value and what is allowed ----

SHAPE = r"joint_angles_deg must be an array of numbers of shape \(n_configs, 2\)"
ENTRY = r"joint_angles_deg\[{}\] must be a finite angle within \+-3600 deg, got {}"


@pytest.mark.parametrize(
    "angles, match",
    [
        ([45.0, -15.0], SHAPE + r".*got \[45.0, -15.0\] \(shape \(2,\)\)"),
        ([[45.0, -15.0, 3.0]], SHAPE + r".*\(shape \(1, 3\)\)"),
        (np.zeros((2, 2, 1)), SHAPE + r".*\(shape \(2, 2, 1\)\)"),
        ([[1.0], [1.0, 2.0]], SHAPE + ".*got rows of unequal length"),
        ("45, -15", SHAPE + r".*got '45, -15' \(shape \(\)\)"),
        (None, SHAPE + r".*got None"),
        (np.zeros((4_000_000, 3)), SHAPE + r".*got an array of shape \(4000000, 3\)$"),
        ([[45.0, np.nan]], ENTRY.format("0, 1", "nan")),
        ([[45.0, np.inf]], ENTRY.format("0, 1", "inf")),
        ([["45", True]], ENTRY.format("0, 0", "'45'")),
        ([["a", 1.0]], ENTRY.format("0, 0", "'a'")),
        ([[45.0, True]], ENTRY.format("0, 1", "True")),  # numpy would make it 1.0
        ([[True, False]], ENTRY.format("0, 0", "True")),
        (np.array([[45.0, -15.0], [True, False]], dtype=object), ENTRY.format("1, 0", "True")),
        (np.array([[True, False]]), ENTRY.format("0, 0", "True")),
        (np.array([["45", "-15"]]), ENTRY.format("0, 0", "'45'")),
        ([[45.0, 1e17]], ENTRY.format("0, 1", r"1e\+17")),
        (np.array([[45.0, -1e17]]), ENTRY.format("0, 1", r"-1e\+17")),
        ([[3600.5, 0.0]], ENTRY.format("0, 0", "3600.5")),
        ([[10**400, 0.0]], ENTRY.format("0, 0", r"1000000000.*\(401 characters\)")),
        ([[1j, 0.0]], ENTRY.format("0, 0", "1j")),
        ([[None, 0.0]], ENTRY.format("0, 0", "None")),
        ([[45.0, [1.0, 2.0]]], ENTRY.format("0, 1", r"\[1.0, 2.0\]")),
    ],
)
def test_bad_angle_arrays_are_refused_in_one_short_line(angles, match):
    with pytest.raises(ValueError, match=match) as info:
        sweep(fa.paper_manipulator(), angles)
    assert "\n" not in str(info.value) and len(str(info.value)) < 200


def test_a_long_list_is_not_echoed():
    """The first bad entry of 200 000 is named by its row, and the list is not echoed (its
    text would be 1.5 MB; a million rows checked the same in 12 times the CPU)."""
    angles = [[45.0, -15.0]] * 100_000 + [[45.0, "-15"]]
    with pytest.raises(ValueError, match=ENTRY.format("100000, 1", "'-15'")) as info:
        sweep(fa.paper_manipulator(), angles)
    assert len(str(info.value)) < 100


def test_numbers_of_any_real_type_are_angles():
    robot, want = fa.paper_manipulator(), sweep(fa.paper_manipulator(), [[45.0, -15.0]])
    for angles in (
        [[45, -15]],
        ((45.0, -15.0),),
        np.array([[45, -15]], dtype=np.int8),
        np.array([[45, -15]], dtype=np.float32),
        [[np.float64(45.0), np.int64(-15)]],
        [[Fraction(90, 2), -15]],
        [np.array([45.0, -15.0])],
    ):
        assert np.array_equal(sweep(robot, angles), want), angles


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"n_modes": 0}, "n_modes must be an integer >= 1, got 0"),
        ({"n_modes": True}, "n_modes must be an integer >= 1, got True"),
        ({"n_modes": "3"}, "n_modes must be an integer >= 1, got '3'"),
        ({"n_modes": 3.0}, "n_modes must be an integer >= 1, got 3.0"),
        ({"n_modes": 61}, r"n_modes must be at most the number of free DOF \(60\)"),
        ({"element": "shell"}, "element must be one of 'euler-bernoulli', 'timoshenko', got"),
        ({"element": None}, "element must be one of .*, got None"),
        ({"nodes": 20}, "nodes must be of the form 2"),
        ({"nodes": "21"}, "nodes must be an integer >= 1, got '21'"),
        ({"nodes": True}, "nodes must be an integer >= 1, got True"),
        ({"elements_per_arm": 0}, "elements_per_arm must be an integer >= 1, got 0"),
        ({"elements_per_arm": 2.5}, "elements_per_arm must be an integer >= 1, got 2.5"),
        ({"elements_per_arm": False}, "elements_per_arm must be an integer >= 1, got False"),
        ({"nodes": 21, "elements_per_arm": 10}, "either nodes or elements_per_arm"),
    ],
)
def test_bad_arguments_are_refused(kwargs, match):
    with pytest.raises(ValueError, match=match) as info:
        sweep(fa.paper_manipulator(), [[45.0, -15.0]], **kwargs)
    assert "\n" not in str(info.value) and len(str(info.value)) < 200


def frame(length):
    f = fa.Frame()
    a, b, c = f.add_node(0, 0), f.add_node(length, 0), f.add_node(length, 0.5)
    f.add_member(a, b, E=71e9, rho=2710, area=0.0012, inertia=9e-8, elements=6)
    f.add_member(b, c, E=71e9, rho=2710, area=0.0012, inertia=9e-8, elements=3)
    f.support(a)
    f.add_mass(c, 0.2)
    return f


def test_a_sweep_over_frames_equals_modal_frame_by_frame():
    frames = [frame(x) for x in (0.6, 0.8, 1.0)]
    got = sweep(frames, n_modes=4)
    want = np.array([fa.modal(f, n_modes=4).omega for f in frames])
    np.testing.assert_allclose(got, want, rtol=1e-12)
    assert np.all(np.diff(got[:, 0]) < 0)  # a longer frame is softer
    np.testing.assert_allclose(sweep(frames[0], n_modes=4), want[:1], rtol=1e-12)


def test_a_frame_has_no_joint_angles():
    with pytest.raises(ValueError, match="a Frame has no joints"):
        sweep(frame(1.0), [[45.0, -15.0]])
    with pytest.raises(ValueError, match="nodes and elements_per_arm apply to a Manipulator"):
        sweep([frame(1.0)], nodes=21)
    with pytest.raises(TypeError, match="a Frame or a list of Frames, got str"):
        sweep("robot", [[45.0, -15.0]])
    with pytest.raises(ValueError, match=r"joint_angles_deg must be .*, got None"):
        sweep(fa.paper_manipulator())


def test_the_benchmark_sweep_equals_modal_to_1e_9():
    """The 3600 configurations of the bench (theta2 every 0.1 deg, warm-started from their
    neighbours): every 40th, and its neighbours, against fa.modal."""
    theta2 = np.linspace(-180.0, 180.0, 3600)
    angles = np.column_stack([np.full_like(theta2, 45.0), theta2])
    got = sweep(fa.paper_manipulator(), angles)
    rows = np.unique(np.r_[np.arange(0, 3600, 40), np.arange(1, 3600, 40), 3599])
    want = modal_omega(fa.paper_manipulator(), angles[rows], nodes=21, n_modes=3)
    np.testing.assert_allclose(got[rows], want, rtol=1e-9, atol=0)


@pytest.mark.parametrize("mesh", [{"nodes": 200_001}, {"elements_per_arm": 100_000}])
def test_a_mesh_beyond_memory_is_refused_before_allocating(monkeypatch, mesh):
    from flexarm import _memory

    monkeypatch.setattr(_memory, "available_bytes", lambda: float(2**30))  # a 1 GiB machine
    with pytest.raises(MemoryError, match=r"fa.sweep on this mesh \(.* elements, n_modes 3\)"):
        sweep(fa.paper_manipulator(), [[45.0, -15.0]], **mesh)


@pytest.mark.parametrize("mesh", [{"nodes": 2_000_000_001}, {"elements_per_arm": 10**400}])
def test_a_mesh_beyond_the_declared_size_is_refused_in_one_line(mesh):
    with pytest.raises(ValueError, match=r"(nodes|elements_per_arm) must be an integer"):
        sweep(fa.paper_manipulator(), [[45.0, -15.0]], **mesh)


def test_all_modes_of_a_tiny_mesh():
    robot = fa.paper_manipulator()
    angles = configurations(3)
    assert_matches_modal(robot, angles, n_modes=6, elements_per_arm=1)  # all 6 free DOF


# --- heavy payloads: the reproducer ------------------------------------------------

ARM_MASS = sum(a.mass for a in fa.paper_manipulator().arms)  # 6.5 kg
HEAVY = {"clamped": 2, "pinned": 1, "free": 0}  # slow modes of a heavy payload (after rigid)
RIGID = {"clamped": 0, "pinned": 1, "free": 3}
ANGLES = [[45.0, -15.0], [0.0, 90.0], [30.0, 150.0]]


def pinned_tip_limit(base, angles, n_modes):
    """The payload's limit as its mass grows without bound: the tip held in place (pinned),
    the rest of the robot as it is; solved by fa.modal on that frame, which has no heavy mass."""
    out = []
    for a in angles:
        frame = fa.paper_manipulator(base=base, joint_angles_deg=tuple(a)).to_frame(10)
        frame.support(2, True, True, False)  # node 2: the tip of the two-arm robot
        out.append(fa.modal(frame, n_modes=n_modes).omega)
    return np.array(out)


@pytest.mark.parametrize("base", ["clamped", "pinned", "free"])
def test_a_1e16_kg_payload_gives_the_pinned_tip_limit(base):
    """Issue 10: with tip_mass=1e16 fa.sweep's omega3 and omega4 (clamped) were 1 % and 20 %
    off; the pinned-tip limit (the payload does not move) is 496.76 and 766.73 rad/s. The
    payload's own slow modes (2 clamped, 1 pinned: the arms stretching under it) come first;
    on a free base the payload is the pivot of the rigid rotation, so there are none."""
    robot = fa.paper_manipulator(base=base, tip_mass=1e16)
    with warnings.catch_warnings():
        warnings.simplefilter("error", AccuracyWarning)
        got = sweep(robot, ANGLES, n_modes=7)
    first = RIGID[base] + HEAVY[base]
    limit = pinned_tip_limit(base, ANGLES, 7 - first + (base == "free"))
    assert np.all(got[:, : RIGID[base]] == 0.0)
    assert np.all((got[:, RIGID[base] : first] > 0) & (got[:, RIGID[base] : first] < 1e-4))
    np.testing.assert_allclose(got[:, first:], limit[:, base == "free" :], rtol=1e-9)
    if base == "clamped":
        np.testing.assert_allclose(got[0, 2:4], [496.7616, 766.7307], rtol=1e-6)


def methods_agree_or_refuse(robot, angles, n_modes, got, n_rigid):
    """Each of fa.modal's FEM methods agrees with ``got`` within 2 ACCURACY_RTOL (both checked
    to ACCURACY_RTOL), or warns (AccuracyWarning), or refuses (SolverCheckError and kin);
    returns the methods that agreed."""
    agreed = []
    for method in ("eigh", "cholesky", "sparse"):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                want = modal_omega(robot, angles, n_modes=n_modes, method=method)
            except np.linalg.LinAlgError:
                continue
        if any(w.category is AccuracyWarning for w in caught):
            continue
        np.testing.assert_allclose(
            got[:, n_rigid:], want[:, n_rigid:], rtol=2 * ACCURACY_RTOL, err_msg=method
        )
        agreed.append(method)
    return agreed


@pytest.mark.parametrize("base", ["clamped", "pinned", "free"])
@pytest.mark.parametrize("payload", [1e3 * ARM_MASS, 1e6 * ARM_MASS, 1e16])
def test_heavy_payloads_agree_with_modal_or_modal_warns(base, payload):
    """Payloads of 1e3 and 1e6 times the arms' mass, and 1e16 kg: fa.sweep never warns (it
    is accurate to ~1e-12, see above), and each of modal's eigh, cholesky and sparse agrees
    with it within 2e-6 or warns or refuses; at up to 1e6 times the arms' mass one agrees."""
    robot = fa.paper_manipulator(base=base, tip_mass=payload, tip_inertia=1e-3 * payload)
    with warnings.catch_warnings():
        warnings.simplefilter("error", AccuracyWarning)
        got = sweep(robot, ANGLES, n_modes=6)
    agreed = methods_agree_or_refuse(robot, ANGLES, 6, got, RIGID[base])
    assert agreed or payload > 1e6 * ARM_MASS


def test_omega3_falls_smoothly_to_the_pinned_tip_limit():
    """From 1e-3 to 1e15 times the arms' mass, omega3 of the clamped robot falls monotonically
    to its pinned-tip limit, with no step of garbage on the way."""
    masses = ARM_MASS * np.logspace(-3, 15, 37)
    w3 = np.array([sweep(fa.paper_manipulator(tip_mass=m), [[45.0, -15.0]])[0, 2] for m in masses])
    assert np.all(np.diff(w3) <= 1e-9 * w3[1:])
    np.testing.assert_allclose(w3[-1], pinned_tip_limit("clamped", [[45.0, -15.0]], 1)[0, 0])


# --- the accuracy check and its fallback ---------------------------------------------------


def test_every_configuration_gets_an_error_estimate():
    robot = fa.paper_manipulator(base="pinned", tip_mass=2.0)
    chain = sweeping.Chain(robot, 10, "euler-bernoulli")
    w2, error = sweeping.omega_squared(chain, np.array(configurations(20)), 6)
    assert error.shape == w2.shape == (25, 6)
    assert np.all(error[:, 0] == 0.0)  # the rigid mode: exact
    # at least the error the stopping rule accepts (RTOL / 2 plus 32 ulps of omega1^2 /
    # omega^2, here up to ~1e-11), and no more than a few times it
    assert np.all(error[:, 1:] >= (1 - 1e-9) * sweeping.accepted_error(1.0 / w2[:, 1:]))
    assert np.all(error[:, 1:] < 3e-11)


def at_theta1_zero(angles):
    """Configurations at theta1 = 0, where fa.sweep solves them (theta1 turns the whole robot):
    fa.modal's frequencies there are the very ones its fallback takes."""
    return np.column_stack([np.zeros(len(angles)), np.asarray(angles)[:, 1:]])


def test_a_configuration_failing_the_check_is_solved_by_modal(monkeypatch):
    robot = fa.paper_manipulator()
    angles = [[0.0, -15.0], [0.0, 30.0], [0.0, 60.0], [0.0, 120.0]]  # sorted as solved
    clean = sweep(robot, angles, n_modes=4)
    estimate = sweeping.rayleigh_error

    def fail_row_2(lam, X, kinetic):
        error = estimate(lam, X, kinetic)
        error[2] = 0.5
        return error

    monkeypatch.setattr(sweeping, "rayleigh_error", fail_row_2)
    calls = []
    monkeypatch.setattr(sweeping, "modal", lambda *a, **k: calls.append(k) or fa.modal(*a, **k))
    got = sweep(robot, angles, n_modes=4)
    assert [c["method"] for c in calls] == ["cholesky"]  # one configuration, first method
    want = modal_omega(robot, [angles[2]], n_modes=4)[0]
    np.testing.assert_allclose(got[2], want, rtol=1e-15)  # sqrt(omega^2) may differ by an ulp
    assert not np.allclose(got[2], clean[2], rtol=1e-15, atol=0)
    np.testing.assert_array_equal(np.delete(got, 2, axis=0), np.delete(clean, 2, axis=0))


def test_a_configuration_that_does_not_converge_is_solved_by_modal(monkeypatch):
    monkeypatch.setattr(subspace, "MAX_ITERATIONS", 2)
    robot = fa.paper_manipulator(base="free", tip_mass=1.0)
    angles = at_theta1_zero(configurations(3))
    got = sweep(robot, angles, n_modes=5)
    np.testing.assert_allclose(got, modal_omega(robot, angles, n_modes=5), rtol=1e-15)


def test_a_failure_modal_cannot_mend_is_named_in_an_accuracy_warning(monkeypatch):
    robot = fa.paper_manipulator()
    angles = [[45.0, -15.0], [0.0, 30.0], [10.0, 60.0], [20.0, 30.0]]  # rows 1, 3: one theta2
    clean = sweep(robot, angles)
    estimate = sweeping.rayleigh_error

    def fail_30_deg(lam, X, kinetic):
        error = estimate(lam, X, kinetic)
        error[1] = 0.5  # the unique configurations, sorted by theta2: -15, 30, 60
        return error

    monkeypatch.setattr(sweeping, "rayleigh_error", fail_30_deg)
    monkeypatch.setattr(sweeping, "FALLBACK_METHODS", ())  # fa.modal cannot mend it either
    with pytest.warns(AccuracyWarning, match=r"fa.sweep: 2 of 4 configuration\(s\)") as info:
        got = sweep(robot, angles)
    message = str(info[0].message)
    assert "rows 1, 3; worst: row 1, joint angles (0, 30) deg, estimated error 5.0e-01" in message
    assert "\n" not in message and "methods tried: none" in message and "'exact'" in message
    np.testing.assert_array_equal(got, clean)  # the sweep's own values, kept and named


def test_without_locking_the_heavy_payload_is_caught_by_the_check(monkeypatch):
    """The defect of issue 10 put back (no locking of the payload's slow modes): omega3..
    come out wrong by ~1e-2, and the Rayleigh-quotient check catches every one of them; the
    configurations are then solved again by fa.modal, or named in an AccuracyWarning."""
    monkeypatch.setattr(subspace, "LOCK_RATIO", np.inf)
    robot = fa.paper_manipulator(tip_mass=1e16)
    chain = sweeping.Chain(robot, 10, "euler-bernoulli")
    unique = np.array([[0.0, -15.0], [0.0, 90.0], [0.0, 150.0]])
    w2, error = sweeping.omega_squared(chain, unique, 5)
    limit = pinned_tip_limit("clamped", ANGLES, 3)
    wrong = np.abs(np.sqrt(w2[:, 2:]) / limit - 1.0) > ACCURACY_RTOL
    assert wrong.any() and np.all(error[:, 2:][wrong] > ACCURACY_RTOL)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", AccuracyWarning)
        got = sweep(robot, ANGLES, n_modes=5)
    fixed = np.abs(got[:, 2:] / limit - 1.0) <= 1e-6
    assert fixed.all() or any(w.category is AccuracyWarning for w in caught)


def test_one_angle_operator_is_a_degree_4_trigonometric_polynomial():
    """H(theta2) of a clamped two-arm chain (Eq. 20) is recovered exactly from 9 samples."""
    from flexarm.sweeping import one_angle
    from flexarm.sweeping.chain import Chain
    from flexarm.sweeping.one_angle import N_SAMPLES, weights

    chain = Chain(fa.paper_manipulator(), 4, "euler-bernoulli")
    n = chain.n_dof
    eye = np.broadcast_to(np.eye(n), (N_SAMPLES, n, n)).copy()
    samples = 2.0 * np.pi * np.arange(N_SAMPLES) / N_SAMPLES
    H = one_angle.apply_at(chain, None, eye, samples).reshape(N_SAMPLES, -1)
    theta = np.radians([-179.0, -33.3, 0.7, 91.0, 150.0])
    direct = one_angle.apply_at(chain, None, np.broadcast_to(np.eye(n), (5, n, n)).copy(), theta)
    interpolated = (weights(theta) @ H).reshape(5, n, n)
    np.testing.assert_allclose(interpolated, direct, rtol=0, atol=1e-12 * np.abs(direct).max())


def _count_paths(monkeypatch):
    """Record each subspace iteration (started or cold, number of H products) and how many
    configurations one_angle.settled accepts."""
    calls, accepted = [], []
    iterate, settle = subspace._iterate, sweeping.settled

    def counted(apply, idx, n, k, locked, start):
        n_applied = [0]

        def counting(Z, i):
            n_applied[0] += 1
            return apply(Z, i)

        out = iterate(counting, idx, n, k, locked, start)
        calls.append((start is not None, n_applied[0]))
        return out

    def counted_settle(*args):
        out = settle(*args)
        accepted.append((int(out[0].sum()), len(out[0])))
        return out

    monkeypatch.setattr(subspace, "_iterate", counted)
    monkeypatch.setattr(sweeping, "settled", counted_settle)
    return calls, accepted


@pytest.mark.parametrize("span, settled_share", [(60.0, 0.8), (360.0, 0.0)])
def test_dense_one_angle_sweep_equals_modal_mostly_without_iterating(
    monkeypatch, span, settled_share
):
    """A theta2 sweep of the clamped robot: the Rayleigh-Ritz pairs on the exactly
    interpolated H (one_angle.py) meet the residual bound for most configurations of a
    dense sweep (0.3 deg apart; 1.9 deg over the full circle, where the few cold-solved
    configurations span a coarser basis, fewer do), the others converge in at most 3
    iterations from them, and omega equals fa.modal's either way."""
    calls, accepted = _count_paths(monkeypatch)
    theta2 = np.linspace(-span / 2, span / 2, 3 * sweeping.RITZ_STRIDE)
    angles = np.column_stack([np.full_like(theta2, 20.0), theta2])
    assert_matches_modal(fa.paper_manipulator(), angles, n_modes=4)
    n_ok, n_tried = map(sum, zip(*accepted, strict=True))
    assert n_tried > 0.9 * len(angles) and n_ok >= settled_share * n_tried
    warm = [n for started, n in calls if started]
    assert not warm or max(warm) <= 3


def test_wide_spectrum_keeps_the_chain_operator_with_ritz_starts(monkeypatch):
    """10 modes span omega10^2 / omega1^2 > DENSE_SPREAD: no dense H and no residual
    acceptance, but Ritz starts on the exact chain operator; still equal to fa.modal."""
    calls, accepted = _count_paths(monkeypatch)
    theta2 = np.linspace(-90.0, 90.0, 2 * sweeping.RITZ_STRIDE)
    angles = np.column_stack([np.zeros_like(theta2), theta2])
    assert_matches_modal(fa.paper_manipulator(), angles, n_modes=10)
    assert not accepted
    warm = [n for started, n in calls if started]
    assert warm and max(warm) <= 3


def test_residual_bound_accepts_converged_pairs_only():
    """one_angle.settled on a symmetric matrix with known spectrum: its exact eigenvectors
    pass, vectors 1e-4 off (eigenvalue error ~1e-8, above the 1e-12 tolerance) do not."""
    from flexarm.sweeping.one_angle import N_SAMPLES, Ritz, settled

    rng = np.random.default_rng(3)
    n, p, k = 30, 6, 3
    lam = np.geomspace(1.0, 1e-3, n)
    Q = np.linalg.qr(rng.standard_normal((n, n)))[0]
    H = (Q * lam) @ Q.T  # the same at every angle: each sample is H itself
    HQ = np.broadcast_to(H.ravel(), (N_SAMPLES, n * n))
    for V, passes in ((Q[None, :, :p], True), (_off(Q[None, :, :p], rng), False)):
        ritz = Ritz(lam[None, :p], V, V, HQ)  # basis I: Z = V
        ok, rho, _ = settled(ritz, np.zeros(1), k, subspace.tolerance)
        assert ok.all() == passes and ok.any() == passes
        if passes:
            np.testing.assert_allclose(rho[0], lam[:k], rtol=1e-14)


def _off(V, rng):
    return np.linalg.qr(V + 1e-4 * rng.standard_normal(V.shape))[0]

"""fa.sweep's Rayleigh-Ritz fast path (flexarm/sweeping/basis.py) for pinned and free bases and
for chains of three arms: equal to fa.modal configuration by configuration within the two
results' own error estimates, with the residual bound accepting most configurations."""

import numpy as np
import pytest
from shared import within_estimates

import flexarm as fa
import flexarm.sweeping as sweeping
import flexarm.sweeping.basis as basis

ARM = fa.paper_manipulator().arms[0]


def spy(monkeypatch):
    """Count the configurations each fast path was offered and accepted."""
    seen = {"direct": [0, 0], "interpolated": [0, 0]}

    def counted(name, fn):
        def wrapper(*args, **kwargs):
            found = fn(*args, **kwargs)
            if found is not None:
                seen[name][0] += int(found[0].sum())
                seen[name][1] += len(found[0])
            return found

        return wrapper

    monkeypatch.setattr(basis, "settle", counted("direct", basis.settle))
    monkeypatch.setattr(basis, "_interpolated", counted("interpolated", basis._interpolated))
    return seen


def sweep_and_modal(robot, angles, n_modes, elements_per_arm=10):
    """The sweep's omega and error estimate per configuration (one chunk, theta1 = 0, as
    fa.sweep solves it), and fa.modal's omega and error estimate at the same angles."""
    chain = sweeping.Chain(robot, elements_per_arm, "euler-bernoulli")
    w2, error = sweeping.omega_squared(chain, angles, n_modes)
    results = [
        fa.modal(robot.with_angles(tuple(a)), elements_per_arm=elements_per_arm, n_modes=n_modes)
        for a in angles
    ]
    want = np.array([r.omega for r in results])
    want_error = np.array([r.error_estimate for r in results])
    return np.sqrt(w2), error, want, want_error


def assert_equal_within_estimates(robot, angles, n_modes):
    got, error, want, want_error = sweep_and_modal(robot, angles, n_modes)
    rigid = sweeping.Chain(robot, 1, "euler-bernoulli").n_rigid
    assert np.all(got[:, :rigid] == 0.0)
    assert (
        within_estimates(got[:, rigid:], want[:, rigid:], error[:, rigid:], want_error[:, rigid:])
        <= 1.0
    )


@pytest.mark.parametrize(
    "base, payload",
    [("pinned", {}), ("pinned", {"tip_mass": 2.0, "hub_inertia": 0.05}), ("free", {})],
)
def test_pinned_and_free_bases_equal_modal_with_most_configurations_not_iterated(
    monkeypatch, base, payload
):
    seen = spy(monkeypatch)
    theta2 = np.linspace(-20.0, 20.0, 3 * sweeping.RITZ_STRIDE)  # 0.2 deg apart
    angles = np.column_stack([np.zeros_like(theta2), theta2])
    assert_equal_within_estimates(fa.paper_manipulator(base=base, **payload), angles, 5)
    accepted, offered = seen["direct"]
    assert offered > 0.9 * len(angles) and accepted > 0.9 * offered  # measured: all


@pytest.mark.parametrize("stiffness", [1e2, 1e4, 1e6])
def test_spring_base_equals_modal(stiffness):
    """A rotational spring at the base (N m/rad; omega1 = 3.5, 26 and 40 rad/s: from near the
    pinned robot's rigid rotation to near the clamped robot's 39 rad/s) is one more
    coordinate, z0 = sqrt(k) theta, with K = I in the sweep's coordinates: no condensation,
    and over one joint angle H is interpolated exactly as for a clamped base."""
    robot = fa.paper_manipulator(base="spring", base_stiffness=stiffness, hub_inertia=0.05)
    theta2 = np.linspace(-30.0, 30.0, 3 * sweeping.RITZ_STRIDE)
    angles = np.column_stack([np.zeros_like(theta2), theta2])
    assert_equal_within_estimates(robot, angles, 4)


def test_spring_base_three_arms_with_a_payload_equal_modal():
    robot = fa.Manipulator(
        (ARM, ARM, ARM), (0.0, 0.0, 0.0), base="spring", base_stiffness=1e3, tip_mass=0.3
    )
    angles = np.array([[0.0, 10.0, 20.0], [0.0, -50.0, 90.0], [0.0, 180.0, 0.0]])
    assert_equal_within_estimates(robot, angles, 5)


def test_spring_stiffness_spans_the_pinned_and_clamped_bases():
    """Each omega_i of the spring base lies between the pinned base's (k -> 0) and the
    clamped base's (k -> infinity) and rises with k (more stiffness raises every eigenvalue:
    Courant-Fischer); at k = 1e12 N m/rad it is the clamped robot's."""
    angles = [[0.0, -15.0]]
    pinned = fa.sweep(fa.paper_manipulator(base="pinned"), angles, n_modes=3)[0]
    clamped = fa.sweep(fa.paper_manipulator(), angles, n_modes=3)[0]
    ks = np.logspace(0, 12, 7)
    w = np.array(
        [
            fa.sweep(fa.paper_manipulator(base="spring", base_stiffness=k), angles, n_modes=3)[0]
            for k in ks
        ]
    )
    assert np.all(np.diff(w, axis=0) >= 0.0)  # monotone in k
    assert np.all(w[:, 1:] >= pinned[1:]) and np.all(w[:, :] <= clamped)
    np.testing.assert_allclose(w[-1], clamped, rtol=1e-4)


@pytest.mark.parametrize("base, share", [("clamped", 0.9), ("pinned", 0.1)])
def test_three_arm_grid_equals_modal(monkeypatch, base, share):
    """theta2 x theta3 of a 3-arm chain: clamped, each theta2 row is interpolated exactly in
    theta3 (H is a trigonometric polynomial of degree 4 in the last joint angle; measured:
    203 of 205 configurations accepted by the residual bound); pinned, H is applied itself
    on a basis from three theta2 rows at once (44 of 205 accepted, the others iterated from
    their Ritz block)."""
    seen = spy(monkeypatch)
    theta2, theta3 = np.meshgrid([-40.0, 10.0, 95.0], np.linspace(-30.0, 30.0, 70), indexing="ij")
    angles = np.column_stack([np.zeros(theta2.size), theta2.ravel(), theta3.ravel()])
    robot = fa.Manipulator((ARM, ARM, ARM), (0.0, 0.0, 0.0), base=base)
    assert_equal_within_estimates(robot, angles, 4)
    path = "interpolated" if base == "clamped" else "direct"
    accepted, offered = seen[path]
    assert offered > 0.9 * len(angles) and accepted > share * offered


def test_the_last_joint_angle_interpolation_is_exact_for_three_arms():
    """H Q of a clamped 3-arm chain over theta3 at fixed theta2 equals the degree-4
    trigonometric interpolation of 9 samples to round-off (one_angle.sampled checks a tenth
    angle; here at 7 more), so the Ritz pairs it gives are H's own."""
    from flexarm.sweeping.chain import Configurations
    from flexarm.sweeping.one_angle import sampled, weights

    robot = fa.Manipulator((ARM, ARM, ARM), (0.0, 0.0, 0.0))
    chain = sweeping.Chain(robot, 4, "euler-bernoulli")
    Q = np.linalg.qr(np.random.default_rng(0).standard_normal((chain.n_dof, 5)))[0]

    def apply_at(Z, theta):
        rows = np.column_stack(
            [np.zeros(len(theta)), np.full(len(theta), 35.0), np.degrees(theta)]
        )
        return Configurations(chain, rows).apply(Z, np.arange(len(theta)))

    HQ, _ = sampled(apply_at, Q)
    theta = np.linspace(-3.0, 3.0, 7)
    exact = apply_at(np.broadcast_to(Q, (7, *Q.shape)).copy(), theta)
    interpolated = (weights(theta) @ HQ).reshape(exact.shape)
    scale = np.abs(exact).max()
    assert np.abs(interpolated - exact).max() <= 1e3 * np.finfo(float).eps * scale


def test_the_direct_residual_bound_accepts_converged_pairs_only():
    """basis.settle on a symmetric matrix of known spectrum: a basis of its exact
    eigenvectors gives its eigenvalues, accepted; one 1e-4 off (eigenvalue error ~1e-8, above
    the 1e-12 tolerance) is refused, and so is a spectrum that needs locking."""
    from flexarm.sweeping.subspace import tolerance

    rng = np.random.default_rng(4)
    n, p, k = 30, 6, 3
    Q = np.linalg.qr(rng.standard_normal((n, n)))[0]
    for lam, basis_off, passes in (
        (np.geomspace(1.0, 1e-3, n), 0.0, True),
        (np.geomspace(1.0, 1e-3, n), 1e-4, False),
        (np.r_[1.0, np.geomspace(1e-5, 1e-8, n - 1)], 0.0, False),  # needs locking
    ):
        H = (Q * lam) @ Q.T
        blocks = Q[None, :, :p] + basis_off * rng.standard_normal((1, n, p))
        ok, rho, X, Z = basis.settle(lambda W, idx, H=H: H @ W, 3, blocks, p, k, tolerance)
        assert ok.tolist() == [passes] * 3
        if passes:
            np.testing.assert_allclose(rho, np.broadcast_to(lam[:k], (3, k)), rtol=1e-13)


def test_the_denser_cold_stride_is_for_coarse_2d_grids_only():
    row = np.column_stack([np.zeros(300), np.full(300, 10.0), np.linspace(-180, 180, 300)])
    coarse = np.column_stack([np.zeros(300), np.repeat([1.0, 2.0, 3.0, 4.0, 5.0], 60),
                              np.tile(np.linspace(-180, 180, 60), 5)])  # fmt: skip
    assert basis.basis_stride(row) is None  # one row: a 1-D sweep
    assert basis.basis_stride(coarse) == basis.BASIS_STRIDE
    assert basis.basis_stride(np.zeros((300, 2))) is None  # two arms: one angle

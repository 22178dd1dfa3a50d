"""Exact mode shapes (flexarm.references.exact_modes) at the nodes of a mesh: the closed-form
cantilever modes, the fine FEM's modes of the paper's robot, and the two shapes of a double
root."""

import numpy as np
import pytest
from shared import RHO, E, I, S

import flexarm as fa
from flexarm.references import exact_modes as em
from flexarm.references import wittrick_williams as ww
from flexarm.study.verification.closed_forms import cantilever_roots


def test_exact_mode_shapes_of_the_cantilever_are_the_closed_form():
    """v(x) = cosh bx - cos bx - s (sinh bx - sin bx), s = (cosh bL + cos bL) / (sinh bL +
    sin bL) (Blevins Table 8-1), theta = v', at the 17 nodes of a 2 m arm at 30 deg, and unit
    modal mass rho S int v^2 dx = 1."""
    L, beta = 2.0, np.radians(30.0)
    robot = fa.Manipulator((fa.Arm(L, E, RHO, S, I),), (30.0,))
    result = fa.modal(robot, elements_per_arm=16, n_modes=3, method="exact")
    x = np.linspace(0.0, L, 17)
    for n, bl in enumerate(cantilever_roots(3)):
        b = bl / L
        s = (np.cosh(bl) + np.cos(bl)) / (np.sinh(bl) + np.sin(bl))
        v = np.cosh(b * x) - np.cos(b * x) - s * (np.sinh(b * x) - np.sin(b * x))
        theta = b * (np.sinh(b * x) + np.sin(b * x) - s * (np.cosh(b * x) - np.cos(b * x)))
        nodal = result.nodal(n)
        v_fem = -np.sin(beta) * nodal[:, 0] + np.cos(beta) * nodal[:, 1]
        u_fem = np.cos(beta) * nodal[:, 0] + np.sin(beta) * nodal[:, 1]
        xx = np.linspace(0.0, L, 200001)
        vv = np.cosh(b * xx) - np.cos(b * xx) - s * (np.sinh(b * xx) - np.sin(b * xx))
        scale = 1.0 / np.sqrt(RHO * S * np.trapezoid(vv**2, xx))  # unit modal mass
        scale *= np.sign(v_fem[np.argmax(np.abs(v_fem))] / v[np.argmax(np.abs(v))])
        np.testing.assert_allclose(v_fem, scale * v, rtol=0, atol=1e-7 * np.abs(v_fem).max())
        np.testing.assert_allclose(
            nodal[:, 2], scale * theta, rtol=0, atol=1e-7 * abs(scale) * b * 2
        )
        assert np.abs(u_fem).max() < 1e-12 * np.abs(v_fem).max()


@pytest.mark.parametrize("element", ["euler-bernoulli", "timoshenko"])
@pytest.mark.parametrize("base", ["clamped", "pinned", "free"])
def test_exact_mode_shapes_match_the_fine_fem_modes(base, element):
    """Paper's robot with a payload: the exact modes at the nodes of a 40-element-per-arm mesh
    against the FEM's (same signs), orthonormal in the FEM's mass to the FEM's accuracy; the
    rigid-body modes (pinned, free) are annihilated by K."""
    robot = fa.paper_manipulator(base=base, tip_mass=0.3, tip_inertia=0.01, hub_inertia=0.02)
    n_rigid = {"clamped": 0, "pinned": 1, "free": 3}[base]
    ex_res = fa.modal(
        robot, elements_per_arm=40, n_modes=n_rigid + 4, method="exact", element=element
    )
    fem = fa.modal(robot, elements_per_arm=40, n_modes=n_rigid + 4, element=element)
    q, M, K = ex_res.modes, fem.M, fem.K
    assert np.abs(q.T @ M @ q - np.eye(q.shape[1])).max() < 5e-4
    rigid, flexible = q[:, :n_rigid], q[:, n_rigid:]
    if n_rigid:
        assert np.abs(K @ rigid).max() <= 1e-9 * np.abs(K @ flexible).max()
    diff = np.abs(flexible - fem.modes[:, n_rigid:]).max(axis=0) / np.abs(flexible).max(axis=0)
    assert diff.max() < 5e-4


def test_double_roots_get_two_independent_exact_modes():
    """Two collinear members clamped at every node: each member's clamped-clamped modes, twice;
    the two shapes of a double root are mass-orthogonal and each lives on one member."""
    f2 = fa.Frame()
    ids = [f2.add_node(x, 0.0) for x in (0.0, 1.0, 2.0)]
    for a, b in zip(ids[:-1], ids[1:], strict=True):
        f2.add_member(a, b, E=E, rho=RHO, area=S, inertia=I, elements=20)
    for k in ids:
        f2.support(k)
    w = ww.exact_frequencies(f2, 2)  # the members, whatever their mesh
    assert w[0] == pytest.approx(w[1], rel=1e-12)
    mesh = fa.mesh_model(f2)
    q = em.mode_shapes(mesh, w)
    fem = fa.modal(f2, n_modes=2)
    gram = q.T @ fem.M @ q
    assert np.abs(gram - np.eye(2)).max() < 1e-4  # two independent, orthonormal shapes
    K, M = fa.apply_boundary_conditions(fem.K, fem.M, mesh)
    free = mesh.free_dofs
    residual = K @ q[free] - w**2 * (M @ q[free])
    assert (np.linalg.norm(residual, axis=0) < 1e-4 * np.linalg.norm(K @ q[free], axis=0)).all()

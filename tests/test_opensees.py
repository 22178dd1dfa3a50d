"""OpenSeesPy on flexarm's own mesh: the same element, so the same eigenproblem to round-off.

OpenSees's ``elasticBeamColumn -cMass`` builds Eq. 3's consistent mass (axial 140/70 included)
and ``ElasticTimoshenkoBeam -cMass`` the Friedman-Kosmatka mass with rotary inertia, exactly as
flexarm does (read in OpenSees's ElasticBeam2d.cpp and ElasticTimoshenkoBeam2d.cpp), so two
statements must hold to round-off: OpenSees's modes solve flexarm's (K, M) (backward error near
machine precision), and the frequencies agree within the eigenvalue error bound of that
residual. Lumped mass, a different element, must NOT pass the same checks.
"""

import numpy as np
import pytest
import scipy.linalg as la
from shared import within_estimates

import flexarm as fa
from flexarm.assembly import apply_boundary_conditions, global_matrices
from flexarm.element_types import ELEMENTS
from flexarm.mesh import mesh_model
from flexarm.references import opensees

pytestmark = pytest.mark.skipif(
    not opensees.available(),
    reason="no openseespy (pip install openseespy; apt-get install libblas3 liblapack3)",
)

ROBOTS = {
    "paper": {},
    "payload": dict(tip_mass=0.5, tip_inertia=0.01),
    "straight": dict(joint_angles_deg=(0.0, 0.0)),
    "folded": dict(joint_angles_deg=(90.0, 90.0)),
}


def reduced(mesh, element):
    K, M = apply_boundary_conditions(*global_matrices(mesh, element), mesh)
    return K.toarray(), M.toarray()


def eigenvalue_bound(K, M, w2, q):
    """Kato-Temple-free residual bound: an eigenvalue of (K, M) lies within
    ``||K q - w2 M q||_{M^-1} / ||q||_M`` of each Rayleigh quotient ``w2`` (Parlett, The
    Symmetric Eigenvalue Problem, Thm 4.5.1, in the M-inner product)."""
    r = K @ q - (M @ q) * w2
    rm = np.sqrt(np.einsum("ij,ij->j", r, la.solve(M, r, assume_a="pos")))
    return rm / np.sqrt(np.einsum("ij,ij->j", q, M @ q))


@pytest.mark.parametrize("element", ELEMENTS)
@pytest.mark.parametrize("robot", ROBOTS)
@pytest.mark.parametrize("nodes", [9, 21])
def test_opensees_solves_flexarms_eigenproblem_to_round_off(nodes, robot, element):
    model = fa.paper_manipulator(**ROBOTS[robot])
    mesh = mesh_model(model, nodes=nodes)
    w2, modes = opensees.modal_opensees(mesh, 6, element)
    K, M = reduced(mesh, element)
    q = modes[mesh.free_dofs]
    r = np.linalg.norm(K @ q - (M @ q) * w2, axis=0)
    backward = r / ((la.norm(K, 1) + w2 * la.norm(M, 1)) * np.linalg.norm(q, axis=0))
    assert backward.max() < 1e-13
    bound = eigenvalue_bound(K, M, w2, q)
    # flexarm's own solve, at its own error estimate plus OpenSees's residual bound (relative
    # on omega: half the bound's on omega^2); a raw rtol would test the slower side's round-off
    ours = fa.modal(model, nodes=nodes, n_modes=6, element=element)
    assert within_estimates(np.sqrt(w2), ours.omega, ours.error_estimate, bound / (2 * w2)) <= 1


def test_modal_method_opensees_gives_the_reference_frequencies():
    r = fa.modal(fa.paper_manipulator(), nodes=21, n_modes=6, method="opensees")
    np.testing.assert_allclose(
        r.omega, [39.2578, 236.528, 683.553, 1294.98, 2214.93, 3126.84], rtol=5e-6
    )
    ours = fa.modal(fa.paper_manipulator(), nodes=21, n_modes=6)
    assert np.abs(r.modes.T @ ours.M.toarray() @ ours.modes - np.eye(6)).max() < 1e-8


@pytest.mark.parametrize("solver", opensees.SOLVERS)
def test_both_opensees_solvers_agree(solver):
    mesh = mesh_model(fa.paper_manipulator(), nodes=9)
    w2, modes = opensees.modal_opensees(mesh, 5, solver=solver)
    ours = fa.modal(fa.paper_manipulator(), nodes=9, n_modes=5)
    K, M = reduced(mesh, "euler-bernoulli")
    bound = eigenvalue_bound(K, M, w2, modes[mesh.free_dofs]) / w2
    assert within_estimates(w2, ours.omega_squared, 2 * ours.error_estimate, bound) <= 1


@pytest.mark.parametrize(("base", "n_rigid"), [("pinned", 1), ("free", 3)])
@pytest.mark.parametrize("solver", opensees.SOLVERS)
def test_singular_stiffness_gives_round_off_rigid_body_eigenvalues(base, n_rigid, solver):
    """K is singular for a pinned (1 rigid rotation) or free (3 rigid motions) base. Neither
    OpenSees solver fails: both return the rigid modes as omega^2 at round-off level (either
    sign), followed by the flexible modes of flexarm's shifted solve (Eq. 24)."""
    robot = fa.paper_manipulator(base=base, hub_inertia=0.02)
    ours = fa.modal(robot, nodes=9, n_modes=n_rigid + 4)
    w2, modes = opensees.modal_opensees(ours.mesh, n_rigid + 4, solver=solver)
    assert np.all(np.abs(w2[:n_rigid]) < 1e-8 * w2[n_rigid])
    K, M = reduced(ours.mesh, "euler-bernoulli")
    q = modes[ours.mesh.free_dofs][:, n_rigid:]
    bound = eigenvalue_bound(K, M, w2[n_rigid:], q) / w2[n_rigid:]
    e = 2 * ours.error_estimate[n_rigid:]
    assert within_estimates(w2[n_rigid:], ours.omega_squared[n_rigid:], e, bound) <= 1


def test_lumped_mass_is_a_different_element_and_fails_the_round_off_check():
    """The checks above can fail: OpenSees's lumped mass (no -cMass) changes the frequencies
    far beyond round-off, and its modes do not solve flexarm's consistent-mass problem."""
    mesh = mesh_model(fa.paper_manipulator(), nodes=9)
    w2, modes = opensees.modal_opensees(mesh, 4, mass="lumped")
    ours = fa.modal(fa.paper_manipulator(), nodes=9, n_modes=4, method="eigh").omega_squared
    assert np.abs(w2 / ours - 1).max() > 1e-3
    K, M = reduced(mesh, "euler-bernoulli")
    assert np.all(eigenvalue_bound(K, M, w2, modes[mesh.free_dofs]) > 1e-6 * w2)


def test_model_is_wiped_after_each_solve():
    mesh = mesh_model(fa.paper_manipulator(), nodes=9)
    opensees.modal_opensees(mesh, 2)
    ops = opensees.import_opensees()
    assert ops.getNodeTags() == []


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(element="bernoulli"), "element must be one of"),
        (dict(solver="-symmBandLapack"), "solver must be one of"),
        (dict(mass="diagonal"), "mass must be"),
        (dict(n_modes=0), "n_modes must be"),
    ],
)
def test_bad_arguments_are_rejected_with_clear_messages(kwargs, match):
    mesh = mesh_model(fa.paper_manipulator(), nodes=9)
    args = dict(n_modes=2) | kwargs
    with pytest.raises(ValueError, match=match):
        opensees.modal_opensees(mesh, **args)


def test_missing_openseespy_names_the_install_commands(monkeypatch):
    import builtins

    real_import = builtins.__import__

    def fake_import(name, *args, **kwargs):
        if name.startswith("openseespy"):
            raise OSError("libblas.so.3: cannot open shared object file")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", fake_import)
    with pytest.raises(ImportError, match="pip install openseespy.*libblas3 liblapack3"):
        opensees.import_opensees()

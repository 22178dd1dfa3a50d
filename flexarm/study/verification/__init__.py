"""Checks of the FEM used by the tests and the notebooks: symbolic derivation of the element
matrices (``symbolic``), closed forms (``closed_forms``), convergence tables against the exact
solution (``convergence``), mode-shape comparison by the MAC (``modal_assurance``) and the
shear and rotary-inertia studies of notebook 08 (``timoshenko_effects``)."""

__all__: list[str] = []

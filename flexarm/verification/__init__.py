"""Checks of the FEM used by the tests and the notebooks: symbolic derivation of the element
matrices, closed forms, convergence tables and mode-shape comparison (MAC)."""

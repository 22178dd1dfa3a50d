"""flexarm: modal analysis of planar manipulators with flexible arms.

Reproduces and extends *Comparison of the Dynamic Behavior of a Manipulator with Two Flexible
Arms*: 2-D beam finite elements with 3 DOF per node, consistent mass, and the free-vibration
eigenproblem solved by the paper's Cholesky reduction (Eq. 16-24).

>>> import flexarm as fa
>>> result = fa.modal(fa.paper_manipulator(), nodes=21, n_modes=3)
>>> result.omega.round(1).tolist()
[39.3, 236.5, 683.6]
"""

from . import shapes, statics  # noqa: F401  (fa.shapes, fa.statics as before)
from .analysis import METHODS, modal
from .assembly import apply_boundary_conditions, assemble, assemble_boolean, global_matrices
from .control import ClosedLoopModes, closed_loop_modes
from .elements import consistent_mass, rotation, stiffness
from .mesh import Mesh, boolean_matrix, mesh_frame, mesh_model
from .model import Arm, Frame, Manipulator, paper_manipulator, read_table1
from .motion import RotatingArm, simulate, zv_shaper, zvd_shaper
from .prestress import BucklingWarning
from .results import AccuracyWarning, ModalResult, SolverCheckError
from .sweeping import sweep

__all__ = [
    "METHODS",
    "AccuracyWarning",
    "Arm",
    "BucklingWarning",
    "ClosedLoopModes",
    "Frame",
    "Manipulator",
    "Mesh",
    "ModalResult",
    "RotatingArm",
    "SolverCheckError",
    "apply_boundary_conditions",
    "assemble",
    "assemble_boolean",
    "boolean_matrix",
    "closed_loop_modes",
    "consistent_mass",
    "global_matrices",
    "mesh_frame",
    "mesh_model",
    "modal",
    "paper_manipulator",
    "read_table1",
    "rotation",
    "simulate",
    "stiffness",
    "sweep",
    "zv_shaper",
    "zvd_shaper",
]

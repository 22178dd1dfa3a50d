"""Independent reference solutions used to check flexarm: other codes, exact solutions.

``exact`` (``method="exact"``: ``dynamic_stiffness`` of one member, ``frame_stiffness`` of the
assembled frame, ``wittrick_williams`` for the frequencies and their count check,
``exact_modes`` for the shapes), ``opensees`` (OpenSeesPy on the same mesh, its console kept
quiet by ``console``) and ``calculix`` (a 3-D CalculiX model; ``calculix_output`` reads ccx's
files). A reference that cannot solve an input trustworthily raises
``errors.ReferenceSolverError`` with one line.
"""

__all__: list[str] = []

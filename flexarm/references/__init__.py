"""Independent reference solutions used to check flexarm: other codes, exact solutions.

``exact`` (``method="exact"``: ``dynamic_stiffness`` of one member, ``frame_stiffness`` of the
assembled frame, ``wittrick_williams`` for the frequencies, ``exact_modes`` for the shapes),
``opensees`` (OpenSeesPy on the same mesh) and ``calculix`` (a 3-D CalculiX model).
"""

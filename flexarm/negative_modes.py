"""The one classification of a negative omega^2 (issue 27): a rigid-body mode the supports
leave (counted and verified by :func:`flexarm.results.verify_rigid_modes`), buckling under a
prestress whose load factor lambda_cr says the load reaches it
(:func:`flexarm.prestress.buckling_factor`), or round-off that has made K indefinite.

Every method of :func:`flexarm.modal` goes through it (in
:func:`~flexarm.results.finalize`), and so does the time response
(:mod:`flexarm.motion.rotating`).
"""

from __future__ import annotations

#: A prestress with a load factor lambda_cr below this explains a negative omega^2 (buckling,
#: or within round-off of it); the solve warns below it (:data:`flexarm.prestress.NEAR_BUCKLING`).
BUCKLING_EXPLAINS = 1.1


def is_buckled(buckling_factor: float | None) -> bool:
    """True if a prestress's load factor explains a negative omega^2
    (:data:`BUCKLING_EXPLAINS`)."""
    return buckling_factor is not None and buckling_factor < BUCKLING_EXPLAINS


def negative_cause(buckling_factor: float | None = None) -> str:
    """The one classification of a negative omega^2 where the supports leave no rigid mode to
    explain it: buckling, when a prestress's lambda_cr says the load reaches (or is within
    round-off of) a buckling load; otherwise round-off, which has made K indefinite."""
    if is_buckled(buckling_factor):
        assert buckling_factor is not None
        return f"the prestress buckles the model (λ_cr = {buckling_factor:.4g})"
    return "round-off has made K indefinite"


__all__ = [
    "BUCKLING_EXPLAINS",
    "is_buckled",
    "negative_cause",
]

"""The paper itself: its printed Table II beside flexarm's, the readings that try to explain
it, the errata, and the cached CalculiX runs that stand in for its Abaqus column."""

__all__: list[str] = []

"""Data shipped with flexarm: Table I and the paper's printed Table II, read with
importlib.resources."""

__all__: list[str] = []

"""A notebook's prose as assertions: :func:`claim` raises when the output contradicts it."""

from __future__ import annotations

import json
import os

from flexarm import _validate as check


class ClaimError(AssertionError):
    """A sentence of a notebook or the README that its own output contradicts."""


def changed_parameters() -> dict[str, str]:
    """The parameters this run changes from the notebook's defaults (name: value as text), as
    tools/reproduce.py passes them in ``FLEXARM_CHANGED``; empty for the paper's run."""
    return dict(json.loads(os.environ.get("FLEXARM_CHANGED") or "{}"))


def claim(condition, statement: str, about: str | None = None) -> None:
    """Assert a notebook's prose: raise :class:`ClaimError` quoting ``statement`` when false.

    ``statement`` is the sentence as the reader sees it (with the numbers that decide it), so a
    failed ``make reproduce`` says which claim broke. ``about="paper"`` marks a sentence about
    the paper's configuration (Table I, Table II): a run with other parameters prints that it
    skipped it instead of checking it.

    >>> claim(1 < 2, "one is below two")
    >>> claim(2 < 1, "two is below one (2 vs 1)")
    Traceback (most recent call last):
    ...
    flexarm.study.claims.ClaimError: claim does not hold: two is below one (2 vs 1)
    """
    check.choice("about", about, (None, "paper"))
    changed = changed_parameters()
    if about == "paper" and changed:
        shown = ", ".join(f"{k}={v}" for k, v in changed.items())
        print(f"skipped, a claim about the paper's configuration (this run: {shown}): {statement}")
        return
    if not bool(condition):
        raise ClaimError(f"claim does not hold: {statement}")


__all__ = [
    "ClaimError",
    "changed_parameters",
    "claim",
]

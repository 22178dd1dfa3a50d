"""A notebook's prose as assertions: :func:`claim` raises when the output contradicts it."""

from __future__ import annotations

import json
import os
import re

from flexarm import _validate as check
from flexarm.study.outputs import stable_number


class ClaimError(AssertionError):
    """A sentence of a notebook or the README that its own output contradicts."""


def changed_parameters() -> dict[str, str]:
    """The parameters this run changes from the notebook's defaults (name: value as text), as
    tools/reproduce.py passes them in ``FLEXARM_CHANGED``; empty for the paper's run."""
    return dict(json.loads(os.environ.get("FLEXARM_CHANGED") or "{}"))


#: A measured value below this magnitude is a difference of nearly equal floats (round-off,
#: which differs between BLAS kernels): its line shows the bound it was held to, not the value.
ROUND_OFF = 1e-11
#: Significant digits of the measured value and the bound on a claim's line: the digits every
#: machine prints alike.
SHOWN_DIGITS = 2


def _shown(number: float, digits: int = SHOWN_DIGITS) -> str:
    """``number`` at ``digits`` significant digits, its exponent without padding (1e-6)."""
    return re.sub(
        r"e([+-])0*(\d)",
        lambda m: "e" + m[1].replace("+", "") + m[2],
        stable_number(number, digits=digits),
    )


def _distinct(value: float, shown: str, written: list[str]) -> str:
    """``shown`` with more digits (at most four) while it reads as one of the bounds."""
    digits = len(re.sub(r"e.*|[-.]|^0+\.?0*", "", shown)) if shown else 0
    while shown and digits < 4 and any(float(shown) == float(w) for w in written):
        digits += 1
        shown = _shown(value, digits)
    return shown


def measured(value: float | None, bound: float | tuple[float, float] | None) -> str:
    """The ``(value < bound)`` part of a claim's line: ``bound`` (a number or a ``(low, high)``
    interval, an input: shown as written) and ``value`` at :data:`SHOWN_DIGITS` digits, or
    more (at most four) where fewer would not tell it from the bound (or, in an interval,
    at the digits of its ends); only ``< bound`` when
    ``value`` is round-off (below :data:`ROUND_OFF`); empty without a bound.

    >>> measured(1.23e-9, 1e-6), measured(3e-16, 1e-14), measured(1.553, (1.545, 1.555))
    (' (1.2e-9 < 1e-6)', ' (< 1e-14)', ' (1.553 in [1.545, 1.555])')
    >>> measured(4.2, 2.5), measured(None, 0.01), measured(12.54, 13)
    (' (4.2 > 2.5)', ' (< 0.01)', ' (12.5 < 13)')
    """
    if bound is None:
        return ""
    limits = bound if isinstance(bound, tuple) else (bound,)
    written = [_shown(b, 6) for b in limits]
    number = 0.0 if value is None else float(value)
    shown = "" if value is None or abs(number) < ROUND_OFF else _shown(number)
    shown = _distinct(number, shown, written)
    if isinstance(bound, tuple):
        # an interval: the value at the digits of its most precise end (2 to 4)
        ends = max(len(re.sub(r"e.*|[-.]|^0+\.?0*", "", w)) for w in written)
        shown = _shown(number, min(4, max(SHOWN_DIGITS, ends))) if shown else ""
        shown = _distinct(number, shown, written)
        return f" ({shown + ' ' if shown else ''}in [{written[0]}, {written[1]}])"
    if not shown:
        return f" (< {written[0]})"
    relation = "<" if number < bound else ">" if number > bound else "="
    return f" ({shown} {relation} {written[0]})"


def claim(
    condition,
    statement: str,
    about: str | None = None,
    value: float | None = None,
    bound: float | tuple[float, float] | None = None,
) -> None:
    """Assert a notebook's prose: print ``✓ statement`` when it holds, raise
    :class:`ClaimError` quoting ``statement`` when it does not.

    ``statement`` is the sentence as the reader sees it, so a failed ``make reproduce`` says
    which claim broke. ``value`` and ``bound``: the key number as measured and the bound (or
    ``(low, high)`` interval) it was held to, shown on the line at stable digits
    (:func:`measured`). ``about="paper"`` marks a sentence about the paper's configuration
    (Table I, Table II): a run with other parameters prints that it skipped it instead.

    >>> claim(1 < 2, "one is below two")
    ✓ one is below two
    >>> err = 1.2e-9
    >>> claim(err < 1e-6, "omega1 agrees with the exact value", value=err, bound=1e-6)
    ✓ omega1 agrees with the exact value (1.2e-9 < 1e-6)
    >>> claim(2 < 1, "two is below one", value=2, bound=1)
    Traceback (most recent call last):
    ...
    flexarm.study.claims.ClaimError: claim does not hold: two is below one (2 > 1)
    """
    check.choice("about", about, (None, "paper"))
    changed = changed_parameters()
    if about == "paper" and changed:
        shown = ", ".join(f"{k}={v}" for k, v in changed.items())
        print(f"skipped, a claim about the paper's configuration (this run: {shown}): {statement}")
        return
    line = statement + measured(value, bound)
    if not bool(condition):
        raise ClaimError(f"claim does not hold: {line}")
    print(f"\u2713 {line}")


__all__ = [
    "ROUND_OFF",
    "SHOWN_DIGITS",
    "ClaimError",
    "changed_parameters",
    "claim",
    "measured",
]

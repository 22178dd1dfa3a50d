"""What the CLI writes: its own output on stdout, nothing else, and one line per error.

* :func:`quiet_stdout` runs a command with file descriptor 1 redirected to a temporary file,
  so that third-party chatter (LAPACK's ``** On entry to DLASCL``, OpenSees's console, ccx's
  output) never reaches stdout; the command writes its output to the buffer it yields, which
  :func:`flexarm.cli.main` copies to the real stdout once the command has succeeded.
* :func:`to_json` is strict JSON (``allow_nan=False``); :func:`check_finite` refuses a
  non-finite number in a result, naming it, before anything is printed.
* :func:`one_line` folds and bounds a message.
"""

from __future__ import annotations

import contextlib
import ctypes
import io
import json
import math
import os
import re
import sys
import tempfile
from collections.abc import Iterator
from typing import Any

#: Longest error message printed (characters, ``flexarm: error:`` excluded).
MAX_MESSAGE_CHARS = 300


class NonFiniteResult(ArithmeticError):
    """A result holds NaN or an infinity: the input is beyond what double precision resolves."""


def one_line(text: str, limit: int = MAX_MESSAGE_CHARS) -> str:
    """``text`` on one line (line breaks folded to ``" | "``), cut to ``limit`` characters.

    >>> one_line("ccx failed\\n  *ERROR in e_c3d\\n")
    'ccx failed | *ERROR in e_c3d'
    """
    text = re.sub(r"\s*[\r\n]+\s*", " | ", text.strip())
    if len(text) > limit:
        text = f"{text[: limit - 25]}... ({len(text)} characters)"
    return text


def check_finite(payload: Any, what: str = "result") -> Any:
    """Return ``payload`` (nested dicts, lists and numbers) if every number in it is finite,
    else raise :class:`NonFiniteResult` naming the first non-finite entry.

    >>> try:
    ...     check_finite({"omega": [1.0, float("inf")]})
    ... except NonFiniteResult as exc:
    ...     print(str(exc)[:40])
    the result is not finite (omega[1] = inf
    """
    stack: list[tuple[str, Any]] = [("", payload)]
    while stack:
        key, value = stack.pop()
        if isinstance(value, dict):
            stack.extend((f"{key}.{k}" if key else str(k), v) for k, v in value.items())
        elif isinstance(value, list | tuple):
            stack.extend((f"{key}[{i}]", v) for i, v in enumerate(value))
        elif isinstance(value, float) and not math.isfinite(value):
            raise NonFiniteResult(
                f"the {what} is not finite ({key} = {value}): the input is beyond what double "
                "precision resolves (see the validation limits in flexarm._validate)"
            )
    return payload


def to_json(payload: Any, **kwargs: Any) -> str:
    """Strict JSON of a result: :func:`check_finite`, then ``json.dumps(allow_nan=False)``."""
    return json.dumps(check_finite(payload), allow_nan=False, **kwargs)


def nan_to_null(payload: Any) -> Any:
    """``payload`` with every non-finite float replaced by None (a measurement that failed).

    >>> nan_to_null({"a": [1.0, float("nan")]})
    {'a': [1.0, None]}
    """
    if isinstance(payload, dict):
        return {k: nan_to_null(v) for k, v in payload.items()}
    if isinstance(payload, list | tuple):
        return [nan_to_null(v) for v in payload]
    if isinstance(payload, float) and not math.isfinite(payload):
        return None
    return payload


@contextlib.contextmanager
def quiet_stdout(forward: bool = False) -> Iterator[io.StringIO]:
    """Run the body with stdout silenced at the file-descriptor level; yield the buffer the
    command writes its own output to.

    Everything written to file descriptor 1 (C and Fortran libraries, subprocesses that inherit
    it) and to ``sys.stdout`` meanwhile goes to a temporary file, dropped on exit, or copied to
    stderr if ``forward`` (``--debug``). stderr is left alone.
    """
    buffer = io.StringIO()
    _flush()
    try:
        saved = os.dup(1)
    except OSError:  # no file descriptor 1 (stdout closed): nothing to protect
        saved = None
    sink = tempfile.TemporaryFile()  # noqa: SIM115 - closed in the finally below
    old_stdout = sys.stdout
    if saved is not None:
        os.dup2(sink.fileno(), 1)
    sys.stdout = io.TextIOWrapper(os.fdopen(os.dup(sink.fileno()), "wb"), write_through=True)
    try:
        yield buffer
    finally:
        _flush()
        with contextlib.suppress(Exception):
            sys.stdout.close()
        sys.stdout = old_stdout
        if saved is not None:
            os.dup2(saved, 1)
            os.close(saved)
        sink.seek(0)
        chatter = sink.read()
        sink.close()
        if forward and chatter:
            sys.stderr.write(chatter.decode("utf-8", errors="replace"))
            sys.stderr.flush()


def _flush() -> None:
    """Flush Python's stdout and the C library's stdio buffers (printf of LAPACK, OpenSees)."""
    with contextlib.suppress(Exception):
        sys.stdout.flush()
    with contextlib.suppress(Exception):
        ctypes.CDLL(None).fflush(None)


__all__ = [
    "MAX_MESSAGE_CHARS",
    "NonFiniteResult",
    "check_finite",
    "nan_to_null",
    "one_line",
    "quiet_stdout",
    "to_json",
]

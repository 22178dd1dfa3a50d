"""Keeping a third-party library's console output away from the caller.

OpenSees writes to the process's file descriptors 1 and 2 from C++ (advice such as "the
'fullGenLapack' eigen solver is VERY SLOW", its errors, and "Process 0 Terminating" when the
interpreter exits), where ``contextlib.redirect_stdout`` cannot reach. :func:`captured_output`
redirects both descriptors to a temporary file around the library's calls and gives the text
back, so that a failure can quote it; :func:`quiet_exit` drops what is written to descriptor 2
after Python's exit handlers, where the only writer left is the library's farewell.
"""

from __future__ import annotations

import atexit
import contextlib
import ctypes
import os
import sys
import tempfile
from collections.abc import Iterator

from .errors import one_line

#: :func:`quiet_exit` silences descriptor 2 at exit only while this is True.
QUIET_EXIT = True
_quiet_exit_registered = False


@contextlib.contextmanager
def captured_output() -> Iterator[list[str]]:
    """Redirect file descriptors 1 and 2 to a temporary file for the body, then restore them.

    Yields a list that holds, once the body is done (also when it raised), the captured text.

    >>> with captured_output() as text:
    ...     _ = os.write(1, b"chatter")
    >>> text
    ['chatter']
    """
    captured: list[str] = []
    _flush()
    saved = []
    with tempfile.TemporaryFile() as sink:
        for fd in (1, 2):
            with contextlib.suppress(OSError):  # a closed descriptor: nothing to protect
                saved.append((fd, os.dup(fd)))
        for fd, _ in saved:
            os.dup2(sink.fileno(), fd)
        try:
            yield captured
        finally:
            _flush()
            for fd, copy in saved:
                os.dup2(copy, fd)
                os.close(copy)
            sink.seek(0)
            captured.append(sink.read().decode("utf-8", errors="replace"))


def last_line(text: str, limit: int = 160) -> str:
    """The last non-blank line of ``text``, shortened (empty if there is none).

    >>> last_line("WARNING x\\nNCV must be greater than NEV\\n\\n")
    'NCV must be greater than NEV'
    """
    lines = [line for line in text.splitlines() if line.strip()]
    return one_line(lines[-1], limit) if lines else ""


def quiet_exit() -> None:
    """Register, once, an exit handler that points descriptor 2 at /dev/null after flushing.

    Python runs it after the handlers registered later and before the C-level exit hooks that
    print OpenSees's "Process 0 Terminating"; tracebacks and ``sys.exit`` messages are printed
    before any exit handler, so they still reach stderr. Set :data:`QUIET_EXIT` to False to
    keep descriptor 2 open to the end.
    """
    global _quiet_exit_registered
    if not _quiet_exit_registered:
        atexit.register(_silence_stderr)
        _quiet_exit_registered = True


def _silence_stderr() -> None:
    if not QUIET_EXIT:
        return
    _flush()
    with contextlib.suppress(OSError):
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 2)
        os.close(null)


def _flush() -> None:
    """Flush Python's streams and the C library's stdio buffers."""
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(Exception):
            stream.flush()
    with contextlib.suppress(Exception):
        ctypes.CDLL(None).fflush(None)


__all__ = [
    "QUIET_EXIT",
    "captured_output",
    "last_line",
    "quiet_exit",
]

"""BLAS threads for small dense work: one thread, whatever the environment says.

The matrices of a modal solve of a few hundred DOF, and the stacks of tiny ones a sweep
works on, are far too small for BLAS threads to pay off: on a loaded machine they only
contend for the cores (a 21-node solve took 36 ms with OpenBLAS's default threads against
2.3 ms with one). :func:`single_blas_thread` limits every loaded BLAS library to one thread
for the duration of a call, with ``threadpoolctl`` (pinned in environment.txt), and restores
the previous count afterwards, so speed no longer depends on ``OPENBLAS_NUM_THREADS``.
"""

from __future__ import annotations

import sys
from collections.abc import Iterator
from contextlib import contextmanager, nullcontext
from typing import Any

#: Dense problems up to this many DOF are solved with one BLAS thread (past it, threads pay).
SINGLE_THREAD_DOF = 1500
#: ... and up to this many OpenBLAS runs on one thread by itself (its level-3 kernels start a
#: second thread only past M N K = 64^3), so the thread count is not touched.
SERIAL_DOF = 64


_FOUND: dict[str, Any] = {"modules": -1, "libraries": ()}


def _blas_libraries() -> tuple[Any, ...]:
    """threadpoolctl's controllers of the BLAS libraries loaded now (numpy's, scipy's, and
    any an imported package brought along): scanned again only after new imports."""
    if _FOUND["modules"] == len(sys.modules):
        return _FOUND["libraries"]
    try:
        from threadpoolctl import ThreadpoolController
    except ImportError:  # pragma: no cover - threadpoolctl is a pinned requirement
        return ()
    import numpy  # noqa: F401  (load numpy's and scipy's BLAS before scanning)
    import scipy.linalg  # noqa: F401

    controller = ThreadpoolController()
    _FOUND["libraries"] = tuple(
        lib for lib in controller.lib_controllers if lib.user_api == "blas"
    )
    _FOUND["modules"] = len(sys.modules)
    return _FOUND["libraries"]


@contextmanager
def single_blas_thread(enabled: bool = True) -> Iterator[None]:
    """Run the block with every BLAS library limited to one thread (restored on exit).

    Costs a few microseconds: the libraries are found once, and only a count above 1 is
    changed. ``enabled=False`` leaves the threads as they are (large problems).
    """
    if not enabled:
        yield
        return
    saved = []
    for lib in _blas_libraries():
        n = lib.get_num_threads()
        if n is not None and n != 1:
            lib.set_num_threads(1)
            saved.append((lib, n))
    try:
        yield
    finally:
        for lib, n in saved:
            lib.set_num_threads(n)


def blas_context(n_dof: int):
    """The context a dense solve of ``n_dof`` DOF runs in: :func:`single_blas_thread` up to
    :data:`SINGLE_THREAD_DOF`, except where every loaded BLAS is OpenBLAS and ``n_dof`` at
    most :data:`SERIAL_DOF` (it runs serially anyway), and no change past it."""
    if n_dof > SINGLE_THREAD_DOF:
        return nullcontext()
    if n_dof <= SERIAL_DOF:
        libraries = _blas_libraries()
        if libraries and all(lib.internal_api == "openblas" for lib in libraries):
            return nullcontext()
    return single_blas_thread()


def blas_threads() -> list[dict]:
    """Each loaded BLAS library: its name, version, the CPU kernel it runs (OpenBLAS's
    ``architecture``, e.g. SkylakeX or Haswell: round-off differs between kernels) and its
    current thread count (for the bench and the notebooks' versions line)."""
    return [
        {
            "internal_api": lib.internal_api,
            "version": lib.version,
            "architecture": getattr(lib, "architecture", None),
            "num_threads": lib.get_num_threads(),
            "library": lib.filepath.rsplit("/", 1)[-1],
        }
        for lib in _blas_libraries()
    ]


__all__ = ["SERIAL_DOF", "SINGLE_THREAD_DOF", "blas_context", "blas_threads", "single_blas_thread"]

"""Figures that round-off cannot change: plotted data and axis limits rounded to steps far
below a pixel and far above the round-off that differs between BLAS kernels (issue 18), so
that a figure regenerated on another machine has the same bytes. :func:`stabilize` is applied
by :func:`flexarm.study.plotting.save_figure` to every figure of the repository.
"""

from __future__ import annotations

import numpy as np

__all__ = ["FIGURE_STEP", "PLOT_RESOLUTION", "quantized", "quantized_log", "stabilize"]


#: Plotted data is rounded to this fraction of its span (or of a decade, on a log axis): far
#: below a pixel, far above the round-off that differs between BLAS kernels, so a figure
#: regenerated on another machine has the same pixels.
PLOT_RESOLUTION = 1e-5


def quantized(values, span: float | None = None) -> np.ndarray:
    """``values`` rounded to :data:`PLOT_RESOLUTION` of ``span`` (default: their own range).

    >>> quantized([0.0, 1.0 + 1e-9, 2.0]).tolist()
    [0.0, 1.0, 2.0]
    """
    values = np.asarray(values, dtype=float)
    if span is None:
        span = float(np.ptp(values)) if values.size else 0.0
    step = PLOT_RESOLUTION * span
    return np.round(values / step) * step if step > 0 else values


def quantized_log(values, floor: float, step: float = 100 * PLOT_RESOLUTION) -> np.ndarray:
    """Positive ``values`` clipped at ``floor`` and rounded to ``step`` decades (default
    :data:`PLOT_RESOLUTION` x 100: a log axis spans several decades).

    >>> [f"{v:.3g}" for v in quantized_log([1e-12, 2.0000001e-3], floor=1e-7)]
    ['1e-07', '0.002']
    """
    logs = np.log10(np.maximum(np.asarray(values, dtype=float), floor))
    return 10.0 ** (np.round(logs / step) * step)


#: Figure data is rounded to this fraction of its axis' span (of its decades, on a log axis):
#: a tenth of a pixel, and 1e5 times the relative round-off that differs between BLAS kernels.
#: A pixel of a figure then changes only where a value straddles a rounding step.
FIGURE_STEP = 2.5e-4


def stabilize(fig) -> None:
    """Round every axis' limits (to 1e-3 of :data:`FIGURE_STEP`) and the points of its lines
    and collections (to :data:`FIGURE_STEP` of the span), in place: what is drawn no longer
    depends on round-off. The inline display of a notebook draws the same rounded data."""
    for ax in fig.axes:
        if not (ax.lines or ax.collections):
            continue
        spans = {}
        for name in ("x", "y"):
            log = getattr(ax, f"get_{name}scale")() == "log"
            lo, hi = _to_axis(np.array(getattr(ax, f"get_{name}lim")()), log)
            span = abs(hi - lo) or 1.0
            limits = _round(np.array([lo, hi]), _decade(1e-3 * FIGURE_STEP * span))
            getattr(ax, f"set_{name}lim")(*_from_axis(limits, log))
            spans[name] = (log, _decade(FIGURE_STEP * span))
        for line in ax.get_lines():
            x, y = _rounded(line.get_xdata(), spans["x"]), _rounded(line.get_ydata(), spans["y"])
            if x is not None and y is not None:
                line.set_data(x, y)
        for collection in ax.collections:
            _round_collection(collection, ax, spans)


def _round_collection(collection, ax, spans) -> None:
    """Offsets (scatter) and path vertices (fill_between) of a collection drawn in data
    coordinates, rounded like the lines."""
    if collection.get_transform() == ax.transData:
        for path in collection.get_paths():
            v = path.vertices
            if v.size and np.issubdtype(v.dtype, np.floating):
                path.vertices = np.column_stack(
                    [_rounded(v[:, 0], spans["x"]), _rounded(v[:, 1], spans["y"])]
                )
    offsets = np.asarray(collection.get_offsets())
    if offsets.size and collection.get_offset_transform() == ax.transData:
        collection.set_offsets(
            np.column_stack(
                [_rounded(offsets[:, 0], spans["x"]), _rounded(offsets[:, 1], spans["y"])]
            )
        )


def _rounded(values, span):
    """Numeric ``values`` rounded to ``step`` on their axis (linear or log), else None."""
    log, step = span
    try:
        v = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        return None
    with np.errstate(divide="ignore", invalid="ignore"):
        return _from_axis(_round(_to_axis(v, log), step), log)


def _to_axis(v: np.ndarray, log: bool) -> np.ndarray:
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.log10(v) if log else v


def _from_axis(v: np.ndarray, log: bool) -> np.ndarray:
    return 10.0**v if log else v


def _decade(step: float) -> float:
    """The power of ten at or below ``step``: a rounding step that round-off in the span it
    comes from does not change (unless the span sits on a power of ten)."""
    return 10.0 ** np.floor(np.log10(step)) if step > 0 and np.isfinite(step) else step


def _round(v: np.ndarray, step: float) -> np.ndarray:
    """``v`` to a multiple of ``step`` (non-finite values kept)."""
    if not step > 0 or not np.isfinite(step):
        return v
    with np.errstate(invalid="ignore"):
        out = np.round(v / step) * step
    return np.where(np.isfinite(v), out, v)

"""Input shapers for the first frequency (Singer & Seering 1990) and the closed-form residual
vibration of an oscillator after a shaped impulse sequence or a cycloidal move."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .. import _validate as check
from .integrators import damping_ratio


@dataclass(frozen=True, eq=False)
class Shaper:
    """An input shaper: impulses ``amplitudes`` at ``times`` (s), summing to 1.

    Designed for the frequency ``omega`` (rad/s) and damping ratio ``zeta`` it cancels.
    """

    name: str
    times: np.ndarray
    amplitudes: np.ndarray
    omega: float
    zeta: float

    @property
    def duration(self) -> float:
        """Time added to a move by the shaper (its last impulse), s."""
        return float(self.times[-1])


def _shaper_ratio(omega, zeta):
    omega = check.positive("shaper omega", omega, "rad/s")
    zeta = damping_ratio(zeta)
    K = np.exp(-zeta * np.pi / np.sqrt(1 - zeta**2))
    half_period = np.pi / (omega * np.sqrt(1 - zeta**2))
    return omega, zeta, K, half_period


def zv_shaper(omega: float, zeta: float = 0.0) -> Shaper:
    """Zero-vibration shaper (Singer & Seering 1990): two impulses half a damped period apart.

    ``A = (1, K) / (1 + K)`` at ``t = (0, pi / omega_d)``, with
    ``K = exp(-zeta pi / sqrt(1 - zeta^2))`` and ``omega_d = omega sqrt(1 - zeta^2)``.

    >>> s = zv_shaper(2 * np.pi)
    >>> s.amplitudes.tolist(), s.times.tolist()
    ([0.5, 0.5], [0.0, 0.5])
    """
    omega, zeta, K, half = _shaper_ratio(omega, zeta)
    amplitudes = np.array([1.0, K]) / (1.0 + K)
    return Shaper("zv", np.array([0.0, half]), amplitudes, omega, zeta)


def zvd_shaper(omega: float, zeta: float = 0.0) -> Shaper:
    """Zero-vibration-and-derivative shaper: ``A = (1, 2K, K^2) / (1 + K)^2`` at
    ``t = (0, pi / omega_d, 2 pi / omega_d)``; its residual also has zero slope in omega.

    >>> zvd_shaper(2 * np.pi).amplitudes.tolist()
    [0.25, 0.5, 0.25]
    """
    omega, zeta, K, half = _shaper_ratio(omega, zeta)
    amplitudes = np.array([1.0, 2 * K, K**2]) / (1.0 + K) ** 2
    return Shaper("zvd", np.array([0.0, half, 2 * half]), amplitudes, omega, zeta)


#: The design of each input shaper by name (Singer & Seering); ``SHAPERS`` adds "none".
DESIGNS = {"zv": zv_shaper, "zvd": zvd_shaper}
SHAPERS = ("none", *DESIGNS)


def check_design(shaper: str, design_omega: float | None) -> float | None:
    """Validate a shaper name and its optional design frequency (rad/s): one ValueError line,
    also when a design frequency comes without a shaper. Returns the frequency (or None)."""
    check.choice("shaper", shaper, SHAPERS)
    if design_omega is None:
        return None
    design_omega = check.positive("design_omega", design_omega, "rad/s")
    if shaper not in DESIGNS:
        raise ValueError(
            f"design_omega ({design_omega:g} rad/s) is the design frequency of an input "
            "shaper: give it with shaper 'zv' or 'zvd', not with shaper 'none'"
        )
    return design_omega


def make_shaper(name: str, omega: float, zeta: float = 0.0) -> Shaper | None:
    """The shaper ``name`` ("none", "zv", "zvd") for ``omega`` and ``zeta``; None for "none"."""
    check.choice("shaper", name, SHAPERS)
    return DESIGNS[name](omega, zeta) if name in DESIGNS else None


def shaper_residual(shaper: Shaper, omega: ArrayLike, zeta: float = 0.0) -> np.ndarray:
    """Residual vibration of a linear oscillator (omega, zeta) after the shaped impulse sequence,
    relative to one unit impulse (Singer & Seering's percentage vibration V, closed form):

    ``V = exp(-zeta w t_N) sqrt(C^2 + S^2)`` with
    ``(C, S) = sum_i A_i exp(zeta w t_i) (cos, sin)(w_d t_i)``.

    >>> bool(shaper_residual(zv_shaper(10.0, 0.05), 10.0, 0.05) < 1e-15)
    True
    >>> round(float(shaper_residual(zv_shaper(10.0), 12.0)), 4)  # |cos(pi / 2 * 12 / 10)|
    0.309
    """
    omega = np.asarray(omega, dtype=float)[..., None]
    zeta = damping_ratio(zeta)
    wd = omega * np.sqrt(1 - zeta**2)
    t, A = shaper.times, shaper.amplitudes
    weight = A * np.exp(zeta * omega * (t - t[-1]))
    C = (weight * np.cos(wd * t)).sum(axis=-1)
    S = (weight * np.sin(wd * t)).sum(axis=-1)
    return np.hypot(C, S)


def tolerance_band(ratios: ArrayLike, relative_residual: ArrayLike, level: float = 0.05):
    """The smallest and largest design ratio ``omega_design / omega_1`` among ``ratios`` whose
    relative residual (e.g. :func:`shaper_residual`) is at most ``level``.

    >>> q = np.linspace(0.5, 1.5, 101)
    >>> lo, hi = tolerance_band(q, shaper_residual(zv_shaper(1.0), q))
    >>> round(lo, 2), round(hi, 2)  # |cos(pi q / 2)| <= 0.05
    (0.97, 1.03)
    """
    ratios = np.asarray(ratios, dtype=float)
    inside = ratios[np.asarray(relative_residual) <= level]
    return float(inside.min()), float(inside.max())


def cycloidal_residual(omega: ArrayLike, move_time: ArrayLike, angle: float = 1.0) -> np.ndarray:
    """Residual amplitude of ``eta'' + omega^2 eta = theta''(t)`` after a cycloidal move.

    With ``Omega = 2 pi / T`` the acceleration is ``a sin(Omega t)`` (``a = 2 pi angle / T^2``),
    and the free vibration after the move has amplitude ``|int_0^T theta'' e^{-i w t} dt| / w``:

    ``a Omega 2 |sin(w T / 2)| / (w |w^2 - Omega^2|)``  (limit ``a T / (2 w)`` at ``w = Omega``),

    zero at ``T = n 2 pi / omega`` for n = 2, 3, ... (not n = 1, where ``w = Omega``).

    >>> bool(cycloidal_residual(10.0, 2 * (2 * np.pi / 10.0)) < 1e-15)
    True
    """
    w = np.asarray(omega, dtype=float)
    T = np.asarray(move_time, dtype=float)
    W = 2 * np.pi / T
    a = 2 * np.pi * angle / T**2
    near = np.isclose(w, W, rtol=1e-9, atol=0.0)
    denom = np.where(near, 1.0, np.abs(w**2 - W**2))
    general = a * W * 2 * np.abs(np.sin(w * T / 2)) / (w * denom)
    return np.where(near, a * T / (2 * w), general)


def shaper_residual_curve(name: str, ratios: ArrayLike, zeta: float = 0.0) -> np.ndarray:
    """Residual of one oscillator (omega = 1, ``zeta``) after a ``name`` shaper designed for
    ``ratio * omega``, relative to the unshaped impulse, for each design ratio
    (:func:`shaper_residual`; dimensionless, so it holds for any omega).

    >>> shaper_residual_curve("zv", [1.0, 1.2]).round(4).tolist()  # |cos(pi / 2 / 1.2)|
    [0.0, 0.2588]
    """
    design = DESIGNS[check.choice("shaper", name, tuple(DESIGNS))]
    q = np.asarray(ratios, dtype=float).ravel()
    return np.array([float(shaper_residual(design(float(r), zeta), 1.0, zeta)) for r in q])


__all__ = [
    "DESIGNS",
    "SHAPERS",
    "Shaper",
    "check_design",
    "cycloidal_residual",
    "make_shaper",
    "shaper_residual",
    "shaper_residual_curve",
    "tolerance_band",
    "zv_shaper",
    "zvd_shaper",
]

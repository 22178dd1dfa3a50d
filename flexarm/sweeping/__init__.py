"""Fast modal sweeps over joint configurations: :func:`sweep`.

Figure 9 of the paper sweeps theta1, a designer sweeps theta2, materials or payloads: the same
free-vibration problem (Eq. 14) solved for thousands of joint configurations. :func:`sweep`
solves all of them at once, to round-off (no frequency is interpolated, and a reduced basis
serves only as a start, or where a residual bound proves its Ritz values):

* each node's DOF are taken in the local axes of its arm (an orthogonal change of basis, node
  by node, that keeps the eigenvalues). There every element matrix is its local Ke, Me (Eq. 2-3),
  the same for all configurations, except the first element of each outer arm, turned by the
  relative joint angle (Eq. 9). theta1 turns the whole robot and changes no frequency: it is
  not used at all, and configurations with the same theta2.. are solved once.
* in relative (cantilever) coordinates ``K = L^T L`` with exact, configuration-independent
  factors (:class:`~flexarm.sweeping.chain.Chain`), so ``H = L^-T M L^-1`` (Eq. 18-20) is
  applied in O(n) per configuration, vectorized over configurations, with no ill-conditioned
  solve; a pinned or free base's rigid coordinates are condensed out of M exactly (the
  payload apart, so that a heavy one does not cancel in round-off).
* the lowest modes are the largest eigenvalues ``lambda = 1 / omega^2`` of H (Eq. 22), found
  by subspace iteration (:mod:`~flexarm.sweeping.subspace`); eigenvalues far above the
  others (a heavy payload's slow modes) are locked and the others iterated without them.
  Over one joint angle of a clamped chain H is a trigonometric polynomial of degree 4, exact
  from 9 samples (:mod:`~flexarm.sweeping.one_angle`): a few configurations' converged blocks
  give Rayleigh-Ritz pairs for all, accepted by a residual bound or iterated from there.
  Any other chain (a pinned or free base, three or more arms) takes the same pairs from H
  itself, or interpolated over its last joint angle (:mod:`~flexarm.sweeping.basis`).
* ``workers=`` solves the chunks of configurations on several processes, with the same
  result bit for bit (:mod:`~flexarm.sweeping.parallel`); ``progress=`` a tqdm bar.
* every returned frequency is checked: the element-energy Rayleigh quotient of its Ritz vector
  (strain energy ``|z|^2`` in these coordinates, kinetic energy from the full M, rigid motion
  and payload included, like :func:`flexarm.results.energy_omega_squared`) must agree with
  it within :data:`~flexarm.results.ACCURACY_RTOL`. A configuration that fails, or did not
  converge, is solved again by :func:`flexarm.modal`; if that is no better, an
  :class:`~flexarm.results.AccuracyWarning` names the configurations.

The result equals ``flexarm.modal(robot.with_angles(a), ...).omega`` configuration by
configuration to round-off (``tests/test_sweep.py``), except that rigid-body modes are reported
as exactly 0. Where the assembled solvers lose digits (fine meshes; payloads of 1e3 times the
arms' mass and more, where they warn or refuse) the sweep keeps ~1e-12: at a 1e16 kg payload
its frequencies are the pinned-tip limit, omega3 and omega4 = 496.76 and 766.73 rad/s for the
paper's robot (they were 1 % and 20 % off before the locking and the exact condensation).
"""

from __future__ import annotations

import warnings
from functools import partial

import numpy as np

from .. import _validate as check
from .._memory import guard_memory
from .._threads import single_blas_thread
from ..analysis import modal
from ..element_types import ELEMENTS
from ..model import Manipulator
from ..results import ACCURACY_RTOL, UNUSABLE_ERROR, AccuracyWarning, SolverCheckError
from .angles import BYTES_PER_ROW_ENTRY, joint_angles
from .assembled import both_planes, sweep_assembled, sweep_options
from .basis import basis_stride, settle_grouped
from .chain import Chain, Configurations
from .frames import is_frames, sweep_frames
from .one_angle import (
    DENSE_MAX_DOF,
    apply_at,
    dense_samples,
    operator,
    ritz_pairs,
    settled,
)
from .parallel import (
    PARALLEL_MIN_NODES,
    progress_bar,
    show_progress,
    solve_chunks,
    worker_count,
)
from .subspace import (
    FLOOR_ULPS,
    LOCK_RATIO,
    RTOL,
    block_size,
    largest_eigenvalues,
    tolerance,
)

#: Configurations times nodes solved together (bounds the memory: ~0.25 kB per node,
#: configuration and iteration vector).
CHUNK_NODES = 8_000
#: Memory planned per element of the mesh and chain, and per node, configuration and vector
#: of a chunk (measured: up to 0.53 kB and 0.27 kB), with a margin.
BYTES_PER_ELEMENT = 1_000
BYTES_PER_NODE_VECTOR = 400
#: Methods :func:`flexarm.modal` tries, in turn, on a configuration that fails the check.
FALLBACK_METHODS = ("cholesky", "sparse")


def sweep(
    manipulator,
    joint_angles_deg=None,
    nodes: int | None = None,
    elements_per_arm: int | None = None,
    n_modes: int = 3,
    element: str = "euler-bernoulli",
    gravity: float = 0.0,
    base_rate: float = 0.0,
    plane: str = "in",
    workers: int | None = 1,
    progress: bool | None = None,
) -> np.ndarray:
    """Lowest angular frequencies (rad/s) of ``manipulator`` at many joint configurations.

    Parameters
    ----------
    manipulator : Manipulator, or Frame(s)
        Arms, base and payload; its own joint angles are not used. A Frame, or a list of
        Frames (one per configuration, no ``joint_angles_deg``), is solved Frame by Frame by
        :func:`flexarm.modal` (:mod:`~flexarm.sweeping.frames`).
    joint_angles_deg : array_like, shape (n_configs, n_arms)
        Relative joint angles theta_i (deg) of each configuration, one row per configuration;
        real numbers (not bools or strings) within +-3600 deg.
    nodes, elements_per_arm : int, optional
        Mesh size, as in :func:`flexarm.modal` (default 10 elements per arm).
    n_modes : int
        Number of lowest modes.
    element : {"euler-bernoulli", "timoshenko"}
    gravity, base_rate, plane
        As in :func:`flexarm.modal`: the prestress of the weight (m/s^2, along -Y) and of a
        steady base rate (rad/s), on a clamped base; "out" the out-of-plane problem, "both"
        the two planes' lowest modes merged. These are solved by dense LAPACK per
        configuration (:mod:`~flexarm.sweeping.assembled`), what they share computed once.
    workers : int or None
        Processes that solve the configurations' chunks (:mod:`~flexarm.sweeping.parallel`):
        1 (default) this one; -1 or None every core this process may use. The result is bit
        for bit the same for any number; a pool (about 1 s to start) is used only for large
        sweeps (:data:`~flexarm.sweeping.parallel.PARALLEL_MIN_NODES`), and only on the
        chain path (not with a prestress, out of the plane, or over Frames).
    progress : bool or None
        A tqdm progress bar on stderr, one step per chunk: None (default) shows it for long
        sweeps on a terminal only (never in a notebook), True always, False never.

    Returns
    -------
    omega : ndarray, shape (n_configs, n_modes)
        Ascending frequencies in rad/s, equal to :func:`flexarm.modal`'s per configuration;
        rigid-body modes (1 for a pinned base, 3 for a free one) are exactly 0. Each passed
        the Rayleigh-quotient check, or was solved again by :func:`flexarm.modal`, or is
        named in an :class:`~flexarm.results.AccuracyWarning`.

    >>> theta2 = np.linspace(-180.0, 180.0, 5)
    >>> angles = np.column_stack([np.full(5, 45.0), theta2])
    >>> sweep(paper_manipulator(), angles).shape
    (5, 3)
    >>> sweep(paper_manipulator(), [[45.0, -15.0]]).round(1).tolist()
    [[39.3, 236.5, 683.6]]
    """
    n_workers = worker_count(workers)
    show_progress(progress, 0)  # checked before any work
    if is_frames(manipulator):
        args = (manipulator, joint_angles_deg, nodes, elements_per_arm, n_modes, element)
        return sweep_frames(*args, gravity=gravity, base_rate=base_rate, plane=plane)
    if not isinstance(manipulator, Manipulator):
        raise TypeError(
            "manipulator must be a flexarm Manipulator, a Frame or a list of Frames, got "
            f"{type(manipulator).__name__}"
        )
    check.positive_int("n_modes", n_modes)
    angles = joint_angles(joint_angles_deg, manipulator.n_arms, n_modes)
    check.choice("element", element, ELEMENTS)
    n = manipulator.elements_per_arm(elements_per_arm, nodes)
    gravity, base_rate = sweep_options(gravity, base_rate, plane, element)
    if plane == "both":  # each plane's lowest modes, merged
        return both_planes(partial(sweep, manipulator, angles, None, n), manipulator, n, n_modes)
    if gravity or base_rate or plane == "out":
        return sweep_assembled(manipulator, angles, n, n_modes, element, gravity, base_rate, plane)
    # theta1 turns the whole robot: only the relative angles theta2.. change the frequencies
    relative, inverse = np.unique(angles[:, 1:], axis=0, return_inverse=True)
    unique = np.column_stack([np.zeros(len(relative)), relative])
    n_nodes = manipulator.n_arms * n + 1
    n_elements, modes = manipulator.n_arms * n, min(n_modes, 3 * n_nodes)
    guard_memory(
        f"fa.sweep on this mesh ({check.shown(n_elements)} elements, n_modes "
        f"{check.shown(n_modes)})",
        _sweep_bytes(n_elements, n_nodes, len(unique), modes),
        "use a smaller elements_per_arm (or nodes), or n_modes",
    )
    chain = Chain(manipulator, n, element)
    n_modes = check.n_modes(n_modes, chain.n_free)
    size = len(unique) * chain.n_nodes
    n_chunks = max(-(-size // CHUNK_NODES), 1)
    chunks = [idx for idx in np.array_split(np.arange(len(unique)), n_chunks) if len(idx)]
    bar = progress_bar(show_progress(progress, size), len(chunks))
    try:
        w2, error = solve_chunks(
            Chain,
            (manipulator, n, element),
            omega_squared,
            chain,
            unique,
            n_modes,
            chunks,
            n_workers if size >= PARALLEL_MIN_NODES else 1,
            bar,
        )
    finally:
        if bar is not None:
            bar.close()
    with single_blas_thread():
        _resolve_failed(chain, unique, w2, error, angles, inverse.ravel())
    return np.sqrt(w2)[inverse.ravel()].reshape(len(angles), n_modes)


def _sweep_bytes(n_elements: int, n_nodes: int, n_configs: int, n_modes: int) -> float:
    """Bytes a sweep plans: the mesh and chain, the chunk's iteration vectors and the result
    (:data:`BYTES_PER_ELEMENT`, :data:`BYTES_PER_NODE_VECTOR`), and a dense H if it is one."""
    big = 10**18  # sizes beyond any memory: no float overflow on 400-digit ones
    el, nodes, modes = (float(min(x, big)) for x in (n_elements, n_nodes, n_modes))
    chunk = min(max(nodes, CHUNK_NODES), n_configs * nodes)
    need = (
        BYTES_PER_ELEMENT * el
        + BYTES_PER_NODE_VECTOR * chunk * (modes + 3)
        + 24.0 * n_configs * modes
    )
    if 3.0 * (nodes - 1) <= DENSE_MAX_DOF:  # dense H of a chunk, and a copy (one_angle)
        need += 2 * 8.0 * chunk / nodes * (3.0 * nodes) ** 2
    return need


def omega_squared(chain: Chain, angles_deg: np.ndarray, n_modes: int):
    """omega^2 of the ``n_modes`` lowest modes of each configuration (n_cfg, n_modes) and the
    estimated relative error of each omega: the larger of its Rayleigh check
    (:func:`rayleigh_error`) and the error its stopping rule accepts
    (:func:`accepted_error`); inf where the iteration did not converge."""
    n_cfg = len(angles_deg)
    w2 = np.zeros((n_cfg, n_modes))
    error = np.zeros((n_cfg, n_modes))
    n_elastic = n_modes - chain.n_rigid
    if n_elastic <= 0:
        return w2, error
    batch = Configurations(chain, angles_deg)
    lam, X, converged = _warm_started(batch, n_cfg, chain.n_dof, n_elastic)
    with np.errstate(divide="ignore", invalid="ignore"):
        w2[:, chain.n_rigid :] = 1.0 / lam
        accepted = accepted_error(lam)
        error[:, chain.n_rigid :] = np.maximum(rayleigh_error(lam, X, batch.kinetic(X)), accepted)
    error[~converged] = np.inf
    return w2, error


def _warm_started(batch: Configurations, n_cfg: int, n: int, k: int):
    """Subspace iteration on a few configurations from a fixed random start, then the others
    from a warm start (plus a small fixed random part, so that no direction is missing from
    it), each stopping by the same test; or, on one joint angle, by the residual bound.

    Over one joint angle of a clamped chain (:mod:`~flexarm.sweeping.one_angle`) every
    :data:`RITZ_STRIDE`-th configuration is solved cold, and the others start from the
    Rayleigh-Ritz pairs on the span of those ones' wanted Ritz vectors and first guard
    vector (12 or 13 vectors per chunk of the 3 600-configuration theta2 sweep at 21 nodes).
    On small meshes whose eigenvalues span at most
    :data:`~flexarm.sweeping.one_angle.DENSE_SPREAD`, H is then the dense matrix interpolated
    exactly from 9 samples, and a configuration whose Ritz pairs meet the residual bound of
    :func:`~flexarm.sweeping.one_angle.settled` (eigenvalue error below the iteration's own
    tolerance) is not iterated at all (3 528 of 3 530 there); the others converge in 2 or 3
    iterations. Otherwise every
    :data:`WARM_STRIDE`-th one is solved cold, and the others start from the converged block
    of the nearest (the configurations come sorted, np.unique: neighbours are a fraction of
    a degree apart and converge in about 5 iterations instead of 8).
    """
    one_angle = batch.cs.shape[1] == 1 and batch.chain.n_rigid == 0
    ritz = n_cfg >= 2 * RITZ_STRIDE
    stride = (basis_stride(batch.angles_deg) or RITZ_STRIDE) if ritz else WARM_STRIDE
    coarse = np.unique(np.linspace(0, n_cfg - 1, -(-n_cfg // stride) + 1).round().astype(int))
    rest = np.setdiff1d(np.arange(n_cfg), coarse)
    theta = np.arctan2(batch.cs[:, 0, 1], batch.cs[:, 0, 0]) if one_angle else None
    samples = dense_samples(batch.chain, k) if one_angle else None
    lam, X = np.zeros((n_cfg, k)), np.zeros((n_cfg, n, k))
    converged = np.ones(n_cfg, dtype=bool)
    lam[coarse], X[coarse], converged[coarse], blocks = largest_eigenvalues(
        operator(batch, coarse, theta, samples), len(coarse), n, k
    )
    if not len(rest):
        return lam, X, converged
    p = block_size(n, k)
    start = pairs = None
    if ritz and theta is None:  # any other chain: H applied itself (sweeping.basis)
        found = settle_grouped(batch, rest, blocks[:, :, : k + 1], p, k, tolerance)
        if found is not None:
            ok, rho, Xr, start = found
            lam[rest[ok]], X[rest[ok]] = rho[ok], Xr[ok]
            rest, start = rest[~ok], start[~ok]
            if not len(rest):
                return lam, X, converged
    if ritz and theta is not None:
        # the basis: the wanted vectors and the first guard (whose Ritz value bounds the gap
        # below the smallest wanted one), not the whole blocks: a smaller eigenproblem
        basis = blocks[:, :, : k + 1]
        pairs = ritz_pairs(partial(apply_at, batch.chain, samples), theta[rest], basis, p)
    if pairs is not None and samples is not None and theta is not None:  # one_angle.DENSE_SPREAD
        start = pairs.Z
        ok, rho, Xr = settled(pairs, theta[rest], k, tolerance)
        lam[rest[ok]], X[rest[ok]] = rho[ok], Xr[ok]
        rest, start = rest[~ok], start[~ok]
        if not len(rest):
            return lam, X, converged
    elif pairs is not None:
        start = pairs.Z
    noise = RITZ_NOISE
    if start is None:
        near = np.abs(rest[:, None] - coarse[None]).argmin(axis=1)
        start, noise = blocks[near], WARM_NOISE
    rng = np.random.default_rng(1)  # fixed: deterministic results
    start = start + noise * rng.standard_normal((1, n, p))
    lam[rest], X[rest], converged[rest], _ = largest_eigenvalues(
        operator(batch, rest, theta, samples), len(rest), n, k, start
    )
    return lam, X, converged


#: Over one joint angle, every RITZ_STRIDE-th configuration is solved from a random start.
RITZ_STRIDE = 64
#: Share of a fixed random block added to a Rayleigh-Ritz start (accurate to ~1e-9).
RITZ_NOISE = 1e-8
#: Every WARM_STRIDE-th configuration is solved from a random start, the others from it.
WARM_STRIDE = 8
#: Share of a fixed random block added to a warm start.
WARM_NOISE = 1e-4


def accepted_error(lam: np.ndarray) -> np.ndarray:
    """The relative error of each ``omega = lambda^-1/2`` that the stopping rules accept: an
    eigenvalue change (subspace iteration) or a residual bound (the Rayleigh-Ritz paths) of
    :func:`~flexarm.sweeping.subspace.tolerance`, i.e. RTOL relative plus FLOOR_ULPS ulps of
    the largest eigenvalue of the pass, which locking keeps within LOCK_RATIO of it."""
    spread = np.minimum(lam[:, :1] / lam, LOCK_RATIO)
    return 0.5 * (RTOL + FLOOR_ULPS * np.finfo(float).eps * spread)


def rayleigh_error(lam: np.ndarray, X: np.ndarray, kinetic: np.ndarray) -> np.ndarray:
    """Relative distance of each ``omega = lambda^-1/2`` to the Rayleigh quotient of its Ritz
    vector x, ``omega_RQ^2 = |x|^2 / (q^T M q)``: its strain energy is ``|x|^2`` exactly in
    the whitened coordinates, its kinetic energy is taken with the full M (not the operator
    the iteration used). A quotient that cannot be formed counts as the whole frequency (1)."""
    ratio = np.sqrt(kinetic / (lam * np.einsum("cnp,cnp->cp", X, X)))
    return np.where(np.isfinite(ratio), np.abs(ratio - 1.0), 1.0)


def _resolve_failed(chain: Chain, unique, w2, error, angles, inverse) -> None:
    """Solve the configurations whose check failed again by :func:`flexarm.modal` (each of
    :data:`FALLBACK_METHODS` until one passes its own check); keep the better estimate, and
    warn (AccuracyWarning) about those that still fail."""
    failed = np.flatnonzero(~(error.max(axis=1, initial=0.0) <= ACCURACY_RTOL))
    for i in failed:
        robot = chain.manipulator.with_angles(tuple(unique[i]))
        for method in FALLBACK_METHODS:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", AccuracyWarning)  # judged here instead
                warnings.simplefilter("ignore", RuntimeWarning)
                try:
                    r = modal(
                        robot, chain.n, n_modes=w2.shape[1], method=method, element=chain.element
                    )
                except (np.linalg.LinAlgError, MemoryError):
                    continue
            estimate = np.zeros(w2.shape[1]) if r.error_estimate is None else r.error_estimate
            if estimate.max() < error[i].max():
                w2[i], error[i] = r.omega**2, estimate
            if error[i].max() <= ACCURACY_RTOL:
                break
    still = failed[~(error[failed].max(axis=1) <= ACCURACY_RTOL)]
    if len(still):
        _warn(chain, error, angles, inverse, still)


def _warn(chain: Chain, error, angles, inverse, still) -> None:
    """The AccuracyWarning naming the rows of ``angles`` that still fail, and the worst; a
    SolverCheckError if the worst estimate exceeds :data:`~flexarm.results.UNUSABLE_ERROR`
    (no digit left) or did not converge."""
    worst = still[np.argmax(error[still].max(axis=1))]
    rows = np.flatnonzero(np.isin(inverse, still))
    row = int(np.flatnonzero(inverse == worst)[0])
    estimate = error[worst].max()
    what = "did not converge" if not np.isfinite(estimate) else f"estimated error {estimate:.1e}"
    robot = chain.manipulator
    payload = robot.tip_mass / sum(a.mass for a in robot.arms)
    tried = ", ".join(repr(m) for m in FALLBACK_METHODS) or "none"
    unusable = not estimate <= UNUSABLE_ERROR
    message = (
        f"fa.sweep: {len(rows)} of {len(angles)} configuration(s) fail the accuracy check "
        f"(Rayleigh quotient of each mode), and fa.modal (methods tried: {tried}) did no "
        f"better: rows {_rows(rows)}; worst: row {row}, joint angles "
        f"({', '.join(f'{a:g}' for a in angles[row])}) deg, {what}"
        + (f" (above {UNUSABLE_ERROR:g}: no digit left)" if unusable else "")
        + f" ({chain.n} elements per arm, payload {payload:.3g} x the arms' mass); check the "
        "model's scales, or solve these rows with fa.modal(..., method='exact')"
    )
    if unusable:
        raise SolverCheckError(message)
    warnings.warn(AccuracyWarning(message), stacklevel=4)


def _rows(rows: np.ndarray) -> str:
    head = ", ".join(str(r) for r in rows[:5])
    return head + (f", ... ({len(rows)} in all)" if len(rows) > 5 else "")


# fmt: off
__all__ = ["BYTES_PER_ELEMENT", "BYTES_PER_NODE_VECTOR", "BYTES_PER_ROW_ENTRY", "CHUNK_NODES",
    "FALLBACK_METHODS", "RITZ_NOISE", "RITZ_STRIDE", "WARM_NOISE", "WARM_STRIDE",
    "accepted_error", "joint_angles", "omega_squared", "rayleigh_error", "sweep"]

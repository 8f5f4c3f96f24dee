"""Compiled driver of the batched forward model: blocks of draws in parallel, and the two
passes (three refined modes, then all six from a finer start).

:func:`certified_pairs` is the compiled solver alone;
:func:`seislvl.ground.forward.horizontal_modes` adds the argument checks and solves the
uncertified draws with the 21-DOF solver.
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor

import numba
import numpy as np
from numpy.typing import NDArray

from seislvl.ground.certificate import identify_pair, pair_workspace
from seislvl.ground.compile import compiling, is_cached, kernel_elsewhere
from seislvl.ground.lanes import (
    JIT_OPTIONS,
    LANES,
    ROW,
    aligned_empty,
    azimuth_deg,
    closest_pairs,
    eigen_residual,
    fmin,
    guyan_start,
    participation,
)
from seislvl.ground.loss_lanes import mode_loss, mode_views, pair_loss
from seislvl.ground.pair_plane import CLOSE_PAIR, resolve_close_pair
from seislvl.ground.pair_result import PairColumns
from seislvl.ground.refine import BUFFER_SIZE, newton_refine, refine_modes

__all__ = [
    "KERNEL_SOURCES_SHA256",
    "PairColumns",
    "cache_folder",
    "certified_pairs",
    "is_compiled",
    "projectors",
    "split_alike",
]

#: SHA-256 of ``fused.py``, ``lanes.py``, ``certificate.py``, ``loss_lanes.py``,
#: ``pair_plane.py`` and ``refine.py`` (in that order), whose functions this module's
#: compiled driver holds.  Numba's disk cache is
#: invalidated only by a change to the file of the cached function itself, so a change to any
#: must change this line too (``tests/test_kernel.py`` checks it).
KERNEL_SOURCES_SHA256 = "f7116855b126e66447d665ff24e449807c149939007706051766082fb587f4b7"

_RESIDUAL = 1e-10  # eigen-residual of a returned mode, relative
_SWEEPS = 3  # Jacobi sweeps of the start (twice as many for the draws refined again)
_STEPS = 2  # Newton steps per mode (three for the draws refined again: round-off errors)
#: Newton steps of the modes refined for the loss's coupling only (the pair is certified
#: without them): one leaves them within 1e-6 of their converged eigenvalues
#: (``tests/test_refine.py``)
_LOSS_STEPS = 1


@numba.njit(nogil=True, **JIT_OPTIONS)
def _chunk(
    first, last, u, ph, pv, legs, sqrt_mp, kh_g, kv_g, c_g, loss, lossy, todo, nref,
    sweeps, single, min_steps, margins, out, code_out,
):  # fmt: skip
    """Blocks ``first`` to ``last - 1`` of LANES lanes of the draws ``todo``: start (``sweeps``
    Jacobi sweeps, in float32 where ``single``), refinement of ``nref`` modes (``min_steps``
    Newton steps or more), what a horizontal sensor sees of them, the rule, its certificate
    (with the margins where ``margins``, :func:`identify_pair`) and the returned modes'
    eigen-residuals. Writes row ``j`` of each array of ``out`` (the fields of
    :class:`PairColumns`; its azimuths, margins and flags where they have rows, its loss
    where it has rows, with the loss factors ``loss``: one row, or a row per draw; all NaN
    where not certified) and
    ``code_out[j]`` (0: certified, 7: eigen-residual, 11: a pair split by less than
    :data:`~seislvl.ground.pair_plane.CLOSE_PAIR` from a float32 start, else as
    :func:`identify_pair`). The
    modal loss is computed only where ``lossy``. It
    releases the GIL: :func:`certified_pairs` runs chunks of blocks in threads (a plain
    compiled function compiles in about half the time of Numba's ``parallel=True`` loop
    around it, which links and optimises every callee again)."""
    n = todo.shape[0]
    # every array starts on a cache line (lanes.aligned_empty)
    khg = aligned_empty((3, ROW), np.float64)
    kvg = aligned_empty((3, ROW), np.float64)
    cg = aligned_empty((3, ROW), np.float64)
    y = aligned_empty((6, 6, ROW), np.float64)
    lam0 = aligned_empty((6, ROW), np.float64)
    lam = aligned_empty((6, LANES), np.float64)
    s = aligned_empty((6, LANES), np.float64)
    hx = aligned_empty((6, LANES), np.float64)
    hy = aligned_empty((6, LANES), np.float64)
    ke = aligned_empty((6, LANES), np.float64)
    z = aligned_empty((6, 6, LANES), np.float64)
    step = aligned_empty((6, LANES), np.float64)
    dd = aligned_empty((6, 9, LANES), np.float64)
    dks = aligned_empty((6, 6, LANES), np.float64)
    gx = aligned_empty((6, LANES), np.float64)
    gy = aligned_empty((6, LANES), np.float64)
    gnd = aligned_empty((6, LANES), np.float64)
    pq = aligned_empty((2, LANES), np.int64)
    code = aligned_empty((LANES,), np.int64)
    margin = aligned_empty((4, LANES), np.float64)
    flags = aligned_empty((LANES,), np.int64)
    # the start's (lanes.guyan_start): C, its Cholesky factor, inverse diagonal, eigenvectors
    # and a scratch row
    wk_start = (
        aligned_empty((6, 6, ROW), np.float64),
        aligned_empty((6, 6, ROW), np.float64),
        aligned_empty((6, ROW), np.float64),
        aligned_empty((6, 6, ROW), np.float64),
        aligned_empty((LANES,), np.float64),
    )
    # the Jacobi's workspaces, float64 and float32 (lanes.guyan_start)
    jw = (
        aligned_empty((6, 6, LANES), np.float64),
        aligned_empty((6, 6, LANES), np.float64),
        aligned_empty((LANES,), np.float64),
        aligned_empty((LANES,), np.float64),
        aligned_empty((LANES,), np.float64),
    )
    jw32 = (
        aligned_empty((6, 6, LANES), np.float32),
        aligned_empty((6, 6, LANES), np.float32),
        aligned_empty((LANES,), np.float32),
        aligned_empty((LANES,), np.float32),
        aligned_empty((LANES,), np.float32),
    )
    buf = aligned_empty((BUFFER_SIZE,), np.float64)  # the Newton steps' (refine.newton_refine)
    wk_res = (aligned_empty((LANES,), np.float64), aligned_empty((6, ROW), np.float64))
    res0 = aligned_empty((LANES,), np.float64)
    res1 = aligned_empty((LANES,), np.float64)
    eta = aligned_empty((10, LANES), np.float64)
    lres = aligned_empty((5, LANES), np.float64)
    modes = (
        aligned_empty((6, LANES), np.float64),
        aligned_empty((2, LANES), np.float64),
        aligned_empty((2, LANES), np.float64),
        aligned_empty((2, 6, LANES), np.float64),
        aligned_empty((2, 3, 4, LANES), np.float64),
        aligned_empty((3, 3, 2, LANES), np.float64),
    )
    wk_loss = (
        aligned_empty((6, 3, 3, LANES), np.float64),
        aligned_empty((3, 4, LANES), np.float64),
        aligned_empty((2, 9, LANES), np.float64),
        aligned_empty((2, 3, 4, LANES), np.float64),
        aligned_empty((2, LANES), np.float64),
        aligned_empty((2, LANES), np.float64),
        aligned_empty((9, LANES), np.float64),
        aligned_empty((6, LANES), np.float64),
        aligned_empty((2, 11, LANES), np.float64),
    )
    wk_pair = (
        aligned_empty((LANES,), np.float64),
        aligned_empty((LANES,), np.float64),
        aligned_empty((5, LANES), np.float64),
        aligned_empty((3, LANES), np.float64),
    )
    pair = aligned_empty((6, LANES), np.float64)  # the pair's frequencies, azimuths and hy
    views = mode_views(dd, modes, wk_loss)  # mode_loss's flat views
    wk_pair_rule = pair_workspace()  # identify_pair's
    poles = wk_pair_rule[3]  # the legs' own modes, top held, as identify_pair computes them
    # the closest refined pair (lanes.closest_pairs)
    close = (
        aligned_empty((LANES,), np.int64),
        aligned_empty((LANES,), np.int64),
        aligned_empty((LANES,), np.float64),
        aligned_empty((LANES,), np.float64),
    )
    close_gap = close[2]
    close_top = close[3]
    nloss = loss.shape[0]
    freq, azim, marg, flag, lshare, leta, lchange = out
    wide = azim.shape[0] != 0
    lossy_out = lossy and lshare.shape[0] != 0
    for blk in range(first, last):
        base = blk * LANES
        for ln in range(LANES):  # a gather lane by lane: each draw's index found once
            j = todo[fmin(base + ln, n - 1)]
            for i in range(3):
                khg[i, ln] = kh_g[j, i]
                kvg[i, ln] = kv_g[j, i]
                cg[i, ln] = c_g[j, i]
        if nloss == 1:  # one row of loss factors for all draws: the same in every lane
            for k in range(10):
                e = loss[0, k]
                for ln in range(LANES):
                    eta[k, ln] = e
        else:
            for k in range(10):
                for ln in range(LANES):
                    eta[k, ln] = loss[fmin(todo[fmin(base + ln, n - 1)], nloss - 1), k]
        guyan_start(ph, pv, khg, kvg, cg, legs, sweeps, single, y, lam0, wk_start, jw, jw32)
        newton_refine(
            u,
            khg,
            kvg,
            cg,
            legs,
            y,
            lam0,
            nref,
            min_steps,
            lam,
            s,
            hx,
            hy,
            ke,
            z,
            dd,
            dks,
            step,
            buf,
        )
        if single:  # the feet differ (certified_pairs)
            # the closest pair of the refined modes (the loss's refinement below does not
            # move them)
            closest_pairs(lam, nref, close)
            resolve_close_pair(legs, khg, kvg, cg, lam, close, s, hx, hy, ke, z, dd, dks)
        participation(lam, hx, hy, dd, legs, khg, kvg, cg, sqrt_mp, nref, gx, gy, gnd)
        identify_pair(
            lam, lam0, nref, s, hx, hy, ke, z, dd, dks, step, gx, gy, gnd, legs, khg, kvg,
            cg, margins, pq, code, margin, flags, wk_pair_rule,
        )  # fmt: skip
        eigen_residual(u, legs, khg, kvg, cg, lam, z, pq, 0, res0, wk_res)
        eigen_residual(u, legs, khg, kvg, cg, lam, z, pq, 1, res1, wk_res)
        if lossy:
            # the loss's coupling bound needs every platform mode: the others (not in the
            # rule, which certified the pair without them) from _LOSS_STEPS Newton steps,
            # their eigenvalues, energies and attachment displacements only
            refine_modes(
                legs, lam0, nref, 6, _LOSS_STEPS, _LOSS_STEPS, lam, s, hx, hy, ke, z, dd, dks,
                step, buf, False,
            )  # fmt: skip
            mode_loss(lam, ke, dd, pq, 6, u, legs, khg, kvg, cg, eta, modes, wk_loss, views)
            pair_loss(lam, lam0, pq, 6, poles, eta, modes, lres, wk_pair)
        # the pair's frequencies and azimuths, across the lanes (its members gathered first)
        for slot in range(2):
            for ln in range(LANES):
                m = pq[slot, ln]
                pair[slot, ln] = lam[m, ln]
                pair[2 + slot, ln] = hx[m, ln]
                pair[4 + slot, ln] = hy[m, ln]
            for ln in range(LANES):  # one row per loop: two were not vectorised
                pair[slot, ln] = math.sqrt(pair[slot, ln]) / (2.0 * math.pi)
            for ln in range(LANES):
                pair[2 + slot, ln] = azimuth_deg(pair[2 + slot, ln], pair[4 + slot, ln])
        for ln in range(min(LANES, n - base)):
            j = todo[base + ln]
            c = code[ln]
            if c == 0 and not (res0[ln] < _RESIDUAL and res1[ln] < _RESIDUAL):
                c = 7
            if c == 0 and single:
                # a float32 start resolves a pair's plane to 1e-7 only, and resolve_close_pair
                # does not reach below CLOSE_PAIR: such a pair (feet nearly alike on a
                # symmetric tripod) goes to the float64 second pass
                if not close_gap[ln] > CLOSE_PAIR[0] * close_top[ln]:
                    c = 11
            code_out[j] = c
            if c != 0:
                for k in range(2):
                    freq[j, k] = np.nan
                for k in range(azim.shape[1] if wide else 0):
                    azim[j, k] = np.nan
                for k in range(marg.shape[1] if wide else 0):
                    marg[j, k] = np.nan
                if wide:
                    flag[j] = np.nan
                if lossy_out:
                    for k in range(2):
                        lshare[j, k] = np.nan
                        leta[j, k] = np.nan
                    lchange[j] = np.nan
                continue
            freq[j, 0] = pair[0, ln]
            freq[j, 1] = pair[1, ln]
            if lossy_out:
                for k in range(2):
                    lshare[j, k] = lres[k, ln]
                    leta[j, k] = lres[2 + k, ln]
                lchange[j] = lres[4, ln]
            if not wide:  # the frequencies only (certified_pairs)
                continue
            for slot in range(2):
                azim[j, slot] = np.nan if flags[ln] & 2 else pair[2 + slot, ln]
            for k in range(4):
                marg[j, k] = margin[k, ln]
            flag[j] = flags[ln]


@numba.njit(nogil=True, **JIT_OPTIONS)
def split_alike(kh, cg, kv):
    """Indices of the draws whose three feet differ, and of those whose feet are alike (the
    same ``kh_g``, ``C_g`` and ``kv_g`` at each), in one compiled call (in NumPy, six
    comparisons of strided columns and their temporaries took several times as long)."""
    n = kh.shape[0]
    alike = aligned_empty((n,), np.bool_)
    count = 0
    for j in range(n):
        same = kh[j, 0] == kh[j, 1] and kh[j, 1] == kh[j, 2]
        same = same and cg[j, 0] == cg[j, 1] and cg[j, 1] == cg[j, 2]
        same = same and kv[j, 0] == kv[j, 1] and kv[j, 1] == kv[j, 2]
        alike[j] = same
        count += same
    differ = aligned_empty((n - count,), np.int64)
    equal = aligned_empty((count,), np.int64)
    d = 0
    e = 0
    for j in range(n):
        if alike[j]:
            equal[e] = j
            e += 1
        else:
            differ[d] = j
            d += 1
    return differ, equal


def cache_folder() -> str:
    """The folder of the kernel's machine code in Numba's disk cache (one for its modules)."""
    return str(_chunk.stats.cache_path or "")


def is_compiled() -> bool:
    """Whether the compiled driver is ready without compiling: compiled in this process, or
    in Numba's disk cache (:func:`seislvl.ground.compile.is_cached`)."""
    return bool(_chunk.signatures) or is_cached(_chunk)


def projectors(u: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Per leg, ``u_x u_x^T + u_y u_y^T`` and ``u_z u_z^T`` (3, 6, 6)."""
    rows = u.reshape(3, 3, 6)
    ph = np.einsum("ia,ib->iab", rows[:, 0], rows[:, 0])
    ph += np.einsum("ia,ib->iab", rows[:, 1], rows[:, 1])
    pv = np.einsum("ia,ib->iab", rows[:, 2], rows[:, 2])
    return np.ascontiguousarray(ph), np.ascontiguousarray(pv)


def certified_pairs(
    u: NDArray[np.float64],
    legs: NDArray[np.float64],
    kh: NDArray[np.float64],
    cg: NDArray[np.float64],
    kv: NDArray[np.float64],
    *,
    platform_mass_kg: float,
    margins: bool = True,
    loss: NDArray[np.float64] | None = None,
    frequencies_only: bool = False,
) -> tuple[PairColumns, NDArray[np.int64]]:
    """The compiled solver alone, without the 21-DOF fallback.

    The first pass starts draws whose three feet differ from a float32 Jacobi (about twice as
    fast as float64's; the float64 Newton steps that follow work in any basis), and draws
    whose feet are alike from a float64 one: the symmetric tripod splits many of their pairs
    by 1e-10 to 1e-7, a plane float32 resolves only to 1e-7.  A draw from the float32 start
    whose closest pair is split by less than the lower end of
    :data:`~seislvl.ground.pair_plane.CLOSE_PAIR` (feet nearly alike on a symmetric tripod:
    its directions were off by up to 0.9 degrees, and certified) is left, code 11, with the
    uncertified ones, to the second pass, which refines all six platform modes from a finer
    float64 start.  Each draw's result depends on its own parameters and, at the round-off,
    on the other draws of its block of :data:`~seislvl.ground.lanes.LANES` (a block takes
    another Newton step where one of its lanes needs it).  On a cold cache the kernel
    compiles in a process of its own (:func:`seislvl.ground.compile.kernel_elsewhere`) and
    this one loads it from the cache, as every later process does: the same machine code
    everywhere.

    Parameters
    ----------
    u, legs
        :attr:`seislvl.ground.forward.ForwardGeometry.u` and ``.legs``.
    kh, cg, kv
        (N, 3) per-foot ``kh_g``, ``C_g``, ``kv_g``, C-contiguous float64.
    platform_mass_kg
        :attr:`seislvl.ground.forward.ForwardGeometry.platform_mass_kg` (the platform's
        weight against the legs' in the participation).
    margins
        Whether to compute and certify the margins (and the ambiguity they give).  False
        where only the pair is wanted (:func:`seislvl.ground.forward.horizontal_frequencies`):
        the pair is the same, and fewer draws need the second pass; the margins are then
        NaN and flag 1 says only that a pair member is degenerate with another mode.
    loss
        (1, 10) or (N, 10) C-contiguous loss factors of the links, in the order of
        :data:`seislvl.ground.loss_lanes.LOSS_COLUMNS`; None: no modal loss (its three
        fields have no rows), and the three modes outside the rule are not refined.
    frequencies_only
        Whether only the frequencies are written (the other fields have no rows, and no
        loss is computed): for :func:`seislvl.ground.forward.horizontal_frequencies`,
        which would drop the rest (with ``margins`` False; the pair is the same).

    Returns
    -------
    out : PairColumns
        The pair's frequencies and, unless ``frequencies_only``, azimuths, margins, flags
        and (with a ``loss``) modal loss; all NaN where not certified.
    code : ndarray, shape (N,)
        The certificate's code per draw: 0 certified, 7 eigen-residual, 11 a pair split by
        less than :data:`~seislvl.ground.pair_plane.CLOSE_PAIR` after a float32 start (the
        second pass takes it from float64; none is left after it), else the failed
        condition of :func:`seislvl.ground.certificate.identify_pair`.
    """
    n = kh.shape[0]
    code = np.zeros(n, dtype=np.int64)
    lossy = loss is not None and not frequencies_only
    eta = loss if lossy else np.zeros((1, 10))
    wide = 0 if frequencies_only else n
    rows = wide if lossy else 0
    cols = PairColumns(
        np.empty((n, 2)),
        np.empty((wide, 2)),
        np.empty((wide, 4)),
        np.empty(wide),
        np.empty((rows, 2)),
        np.empty((rows, 2)),
        np.empty(rows),
    )
    out = tuple(cols)
    ph, pv = projectors(u)
    # the three most horizontal start modes (with a loss the other three too, for the
    # loss's coupling only: _chunk), from a float32 start where the feet differ and a
    # float64 one where they are alike (their nearly degenerate pairs need its resolution);
    # then, where needed, all six from a finer float64 start
    first = 3
    # on a cold cache the first compilation of a process fixes the target machine's level
    # (seislvl.ground.compile.compiling): this one, not the kernel's, comes first
    elsewhere = kernel_elsewhere(cache_folder())  # a cold cache: compiled in a process of its own
    with compiling(split_alike, "the forward kernel's draw split", elsewhere=elsewhere):
        differ, alike = split_alike(kh, cg, kv)
    base = (u, ph, pv, legs, math.sqrt(platform_mass_kg), kh, kv, cg, eta, lossy)
    for todo, single in ((differ, True), (alike, False)):
        if todo.size:
            args = (*base, todo, first, _SWEEPS, single, _STEPS, margins, out, code)
            _run_chunks(args, todo.size)
    todo = np.flatnonzero(code)
    if todo.size:
        args = (*base, todo, 6, 2 * _SWEEPS, False, _STEPS + 1, margins, out, code)
        _run_chunks(args, todo.size)
    return cols, code


def _run_chunks(args: tuple, n_draws: int) -> None:
    """:func:`_chunk` over all blocks of the ``n_draws`` draws of ``args``: the first block
    in this thread (where the one-off compilation is said,
    :func:`seislvl.ground.compile.compiling`; one block, so that little runs on one thread
    alone), the others in chunks in ``numba.get_num_threads()`` threads as they free up.
    A draw's result depends on its own parameters and, at the round-off, on the other draws
    of its block (:func:`certified_pairs`), not on the chunks or threads."""
    threads = numba.get_num_threads()
    nblocks = -(-n_draws // LANES)
    rest = nblocks - 1
    nchunks = min(rest, 32 * threads)
    bounds = [(0, 1)] + [
        (1 + c * rest // nchunks, 1 + (c + 1) * rest // nchunks) for c in range(nchunks)
    ]
    with compiling(_chunk, elsewhere=kernel_elsewhere(cache_folder())):
        _chunk(*bounds[0], *args)
    if nchunks == 0:
        return
    if threads == 1:
        for first, last in bounds[1:]:
            _chunk(first, last, *args)
        return
    with ThreadPoolExecutor(threads) as pool:
        for done in [pool.submit(_chunk, first, last, *args) for first, last in bounds[1:]]:
            done.result()

"""Batched forward model: the two horizontal resonances for 1e6 ground parameter sets.

Run: ``python benchmarks/bench_forward.py``.  Times, in the same run and for shared-foot and
per-foot draws (Fig. 13 geometry; log-uniform kh_g 1e4-1e7 N/m, C_g 1e2-1e6 N m/rad,
kv_g 1e5-1e8 N/m):

* a naive loop of ``scipy.linalg.eigh`` on the assembled 21 x 21 matrices (a subsample,
  extrapolated to 1e6 draws);
* ``numpy.linalg.eigh`` batched over stacked 21 x 21 mass-normalised matrices (a subsample,
  extrapolated);
* :func:`seislvl.ground.forward.horizontal_modes` (compiled once and cached on disk; certified
  answers with their margins, uncertified draws re-solved by the 21-DOF solver; best of
  ``--repeat`` runs);
* :func:`seislvl.ground.forward.horizontal_frequencies` (the certified pair without the
  margins, which do not change it; best of ``--repeat`` runs);
* the same with each mode's Q (``horizontal_modes(..., loss=LinkLoss.ground(33),
  margins=False)``, the modal strain energy method; target: 0.5 s per 1e6 per-foot draws),
  and how many draws its estimate flags (its accuracy: ``bench_link_loss.py``);

and prints the ratios, the batched ``numpy.linalg.eigh`` against the frequencies (targets:
1e6 per-foot draws in 0.3 s, 150 times the batched eigh), and the load average before and
after (the machine may be shared: a loaded machine slows the kernel more than the
subsampled baselines, which run on fewer draws).  Then, once per geometry (fig13, fig14)
and kind of draw, what the batched model flagged over the 1e6 draws: the fallbacks to the
21-DOF solver, the ambiguous pairs (a third horizontal resonance within a factor of 2), the
degenerate ones, and the smallest relative split of the pair (in omega^2).  Baselines and
kernel use the same threads (``NUMBA_NUM_THREADS``, ``OMP_NUM_THREADS``).

``--alignment`` times only the generated Newton step on a buffer that starts on a cache line
(as the kernel allocates its arrays, ``seislvl.ground.lanes.aligned_empty``) against the same
buffer 32 bytes off, in turn, and prints the ratio.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
import scipy.linalg

from seislvl.ground import LinkLoss, forward_geometry, horizontal_frequencies, horizontal_modes
from seislvl.model import get_preset, ground_stiffness_basis, mass_matrix
from seislvl.model.matrices import (
    structural_stiffness,
)


def _draws(rng: np.random.Generator, n: int, per_foot: bool) -> tuple[np.ndarray, ...]:
    shape = (n, 3) if per_foot else (n,)
    return (
        10 ** rng.uniform(4, 7, shape),
        10 ** rng.uniform(2, 6, shape),
        10 ** rng.uniform(5, 8, shape),
    )


def _per_foot(x: np.ndarray) -> np.ndarray:
    return x if x.ndim == 2 else np.repeat(x[:, None], 3, axis=1)


#: The links' loss of the timed Q: the paper's, one ground Q (Fig. 13's 33, Sect. 4.1).
LOSS = LinkLoss.ground(33.0)


def _alignment(draws: int, repeat: int = 15) -> None:
    """The generated Newton step (``seislvl.ground.fused.step_0``) over ``draws`` lanes on a
    buffer that starts on a 64-byte boundary, as ``seislvl.ground.lanes.aligned_empty``
    allocates it, and on the same buffer 32 bytes off (where Numba's own 32-byte alignment
    may put it), in turn: the median ratio of the pairs."""
    import numba

    from seislvl.ground.fused import step_0
    from seislvl.ground.lanes import LANES
    from seislvl.ground.refine import BUFFER_SIZE

    @numba.njit
    def steps(buf, legs, blocks):
        for _ in range(blocks):
            step_0(buf, legs)

    raw = np.empty(BUFFER_SIZE + 16)
    first = (-raw.ctypes.data % 64) // 8
    legs = forward_geometry(get_preset("fig13").config).legs
    fill = np.random.default_rng(0).uniform(1.0, 2.0, BUFFER_SIZE)
    bufs = {"on a line": raw[first : first + BUFFER_SIZE], "32 bytes off": None}
    bufs["32 bytes off"] = raw[first + 4 : first + 4 + BUFFER_SIZE]
    blocks = max(1, draws // LANES)
    times = {k: [] for k in bufs}
    for rep in range(repeat):
        for name in list(bufs)[:: 1 if rep % 2 else -1]:
            bufs[name][:] = fill  # the same values: only the address differs
            steps(bufs[name], legs, 1)
            t0 = time.perf_counter()
            steps(bufs[name], legs, blocks)
            times[name].append((time.perf_counter() - t0) / (blocks * LANES) * 1e6)
    ratio = np.median(np.array(times["32 bytes off"]) / np.array(times["on a line"]))
    for name, t in times.items():
        print(f"Newton step, buffer {name}: {min(t):.4f} s per 1e6 lanes (best of {repeat})")
    print(f"32 bytes off / on a line: {ratio:.2f} (median of {repeat} pairs in turn)")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--draws", type=int, default=1_000_000)
    p.add_argument("--naive", type=int, default=2000, help="draws for the scipy loop")
    p.add_argument("--stacked", type=int, default=20000, help="draws for batched numpy eigh")
    p.add_argument("--repeat", type=int, default=3, help="kernel runs (the best is kept)")
    p.add_argument(
        "--alignment",
        action="store_true",
        help="only time the Newton step on a buffer on a cache line against one 32 bytes off",
    )
    args = p.parse_args()
    if args.alignment:
        _alignment(args.draws)
        return
    config = get_preset("fig13").config
    m = mass_matrix(config)
    ks = structural_stiffness(config)
    g = ground_stiffness_basis(config)  # (3 feet, [kv_g, kh_g, c_g], 21, 21)
    l_inv = np.linalg.inv(np.linalg.cholesky(m))

    t0 = time.perf_counter()
    geo = forward_geometry(config)
    horizontal_modes(geo, kh_g=[3e5], c_g=[3e4], kv_g=[1e6])  # compiles, or loads the cache
    t_first = time.perf_counter() - t0

    print(f"first call (compile or cache load): {t_first:.2f} s")
    print(f"load average before: {os.getloadavg()[0]:.2f} ({os.cpu_count()} cores)")
    print(
        f"{'draws':10s} {'naive eigh':>12s} {'stacked eigh':>13s} {'modes':>9s} {'freqs':>9s}"
        f" {'freqs+Q':>9s} {'naive/freqs':>12s} {'stacked/freqs':>14s} {'fallbacks':>10s}"
    )
    results = {}
    for label, per_foot in (("shared", False), ("per-foot", True)):
        rng = np.random.default_rng(0)
        kh, cg, kv = _draws(rng, args.draws, per_foot)
        kh3, cg3, kv3 = _per_foot(kh), _per_foot(cg), _per_foot(kv)

        # the kernel first: BLAS threads left spinning by the baselines would slow it
        time.sleep(0.5)
        t_modes = t_kernel = t_q = np.inf
        for _ in range(args.repeat):  # best of: the machine may be shared
            t0 = time.perf_counter()
            res = horizontal_modes(geo, kh_g=kh, c_g=cg, kv_g=kv)
            t_modes = min(t_modes, (time.perf_counter() - t0) / args.draws * 1e6)
            t0 = time.perf_counter()
            freqs = horizontal_frequencies(geo, kh_g=kh, c_g=cg, kv_g=kv)
            t_kernel = min(t_kernel, (time.perf_counter() - t0) / args.draws * 1e6)
            t0 = time.perf_counter()
            res_q = horizontal_modes(geo, kh_g=kh, c_g=cg, kv_g=kv, loss=LOSS, margins=False)
            t_q = min(t_q, (time.perf_counter() - t0) / args.draws * 1e6)
        assert np.allclose(res_q.horizontal_frequencies_hz, freqs, rtol=1e-12, atol=0)
        assert np.allclose(freqs, res.horizontal_frequencies_hz, rtol=1e-12, atol=0)
        t0 = time.perf_counter()
        for i in range(args.naive):
            k = ks + np.einsum("f,fab->ab", kv3[i], g[:, 0])
            k += np.einsum("f,fab->ab", kh3[i], g[:, 1]) + np.einsum("f,fab->ab", cg3[i], g[:, 2])
            scipy.linalg.eigh(k, m)
        t_naive = (time.perf_counter() - t0) / args.naive * 1e6

        ns = args.stacked
        t0 = time.perf_counter()
        k = ks + np.einsum("nf,fab->nab", kv3[:ns], g[:, 0])
        k += np.einsum("nf,fab->nab", kh3[:ns], g[:, 1])
        k += np.einsum("nf,fab->nab", cg3[:ns], g[:, 2])
        np.linalg.eigh(l_inv @ k @ l_inv.T)
        t_stacked = (time.perf_counter() - t0) / ns * 1e6

        results[label] = (t_kernel, t_stacked / t_kernel, t_q, res_q)
        print(
            f"{label:10s} {t_naive:10.1f} s {t_stacked:11.1f} s {t_modes:7.2f} s {t_kernel:7.2f} s"
            f" {t_q:7.2f} s {t_naive / t_kernel:12.0f} {t_stacked / t_kernel:14.1f}"
            f" {res.n_fallback:10d}"
        )
    print("(seconds per 1e6 draws; fallbacks of horizontal_modes)")
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    t_pf, ratio, t_q, res_q = results["per-foot"]
    met = {True: "met", False: "NOT met"}
    print(f"target 1e6 per-foot draws <= 0.3 s: {met[t_pf <= 0.3]} ({t_pf:.2f} s)")
    print(f"target 1e6 per-foot draws with Q <= 0.5 s: {met[t_q <= 0.5]} ({t_q:.2f} s)")
    print(f"target stacked eigh / frequencies >= 150: {met[ratio >= 150]} ({ratio:.0f})")
    print(
        f"Q flagged (q_coupled): {int(res_q.q_coupled.sum())} of {len(res_q)} per-foot draws "
        "(its accuracy: benchmarks/bench_link_loss.py)"
    )
    print(
        f"\n{'geometry':10s} {'draws':10s} {'fallbacks':>10s} {'ambiguous':>10s} "
        f"{'degenerate':>10s} {'smallest split':>15s}   (per {args.draws:.0e} draws)"
    )
    for name in ("fig13", "fig14"):
        geo_n = forward_geometry(get_preset(name).config)
        for label, per_foot in (("shared", False), ("per-foot", True)):
            kh, cg, kv = _draws(np.random.default_rng(0), args.draws, per_foot)
            res = horizontal_modes(geo_n, kh_g=kh, c_g=cg, kv_g=kv)
            split = (
                1.0
                - (res.horizontal_frequencies_hz[:, 0] / res.horizontal_frequencies_hz[:, 1]) ** 2
            )
            print(
                f"{name:10s} {label:10s} {res.n_fallback:10d} {int(res.ambiguous.sum()):10d} "
                f"{int(res.degenerate.sum()):10d} {float(np.min(split)):15.2e}"
            )


if __name__ == "__main__":
    main()

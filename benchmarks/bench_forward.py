"""Batched forward model: horizontal frequencies for 1e6 ground parameter sets.

Run: ``python benchmarks/bench_forward.py``.  Prints draws per second of
:func:`seislvl.forward.horizontal_frequencies` (Numba, compiled once and cached on disk)
next to a naive loop of ``scipy.linalg.eigh`` on the assembled 21 x 21 matrices measured in
the same run, and the time for 1e6 draws (Fig. 13 geometry, log-uniform kh_g and C_g).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import scipy.linalg

from seislvl.forward import forward_geometry, horizontal_frequencies
from seislvl.matrices import ground_stiffness_basis, mass_matrix, structural_stiffness
from seislvl.presets import get_preset


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--draws", type=int, default=1_000_000)
    p.add_argument("--naive", type=int, default=3000, help="draws for the naive loop")
    args = p.parse_args()
    config = get_preset("fig13").config
    rng = np.random.default_rng(0)
    kh = 10 ** rng.uniform(4, 7, args.draws)
    cg = 10 ** rng.uniform(2, 6, args.draws)

    # naive: assemble K = K_s + sum kh G_h + C G_c + kv G_v and eigh per draw
    m = mass_matrix(config)
    ks = structural_stiffness(config)
    g = ground_stiffness_basis(config).sum(axis=0)  # (3 parameters, 21, 21): all feet alike
    t0 = time.perf_counter()
    for i in range(args.naive):
        k = ks + 1e7 * g[0] + kh[i] * g[1] + cg[i] * g[2]
        scipy.linalg.eigh(k, m, eigvals_only=True)
    t_naive = (time.perf_counter() - t0) / args.naive

    t0 = time.perf_counter()
    geo = forward_geometry(config)
    horizontal_frequencies(geo, kh[:10], cg[:10], 1e7)  # compiles or loads the cache
    t_first = time.perf_counter() - t0
    t0 = time.perf_counter()
    horizontal_frequencies(geo, kh, cg, 1e7)
    t_batch = (time.perf_counter() - t0) / args.draws
    print(
        f"naive eigh loop (eigenvalues only): {1 / t_naive:12.0f} draws/s "
        f"-> {1e6 * t_naive:6.1f} s per 1e6"
    )
    print(
        f"batched exact forward model:        {1 / t_batch:12.0f} draws/s "
        f"-> {1e6 * t_batch:6.2f} s per 1e6"
    )
    print(f"ratio naive / batched:              {t_naive / t_batch:12.1f}")
    print(f"first call (compile or cache load): {t_first:12.2f} s")
    print(f"target 1e6 draws <= 2 s: {'met' if 1e6 * t_batch <= 2 else 'NOT met'}")


if __name__ == "__main__":
    main()

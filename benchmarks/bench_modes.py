"""Time to build and solve one LVL configuration, against a plain eigh on prebuilt matrices.

Run: ``python benchmarks/bench_modes.py``.  Each timing is the median of repeated runs in
this process; the ratio is (build + solve) / (scipy.linalg.eigh alone), so it reads as the
cost of validating the configuration, building the matrices, labelling the modes and the
eigen-solve, against the eigen-solve alone.
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np
import scipy.linalg
from timing import median_time

from seislvl.model import LVLConfig, eigenmodes, mass_matrix, stiffness_matrix


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=2000)
    args = p.parse_args()

    base = LVLConfig()
    rng = np.random.default_rng(0)
    khs = rng.uniform(1e5, 1e6, args.repeat)
    lengths = rng.uniform(0.0755, 0.1345, (args.repeat, 3))
    state = {"i": 0, "j": 0}

    def build_and_solve() -> None:
        # new ground parameters on a known geometry: bodies and link operators are reused
        i = state["i"] = (state["i"] + 1) % args.repeat
        eigenmodes(dataclasses.replace(base, kh_g=khs[i]))

    def build_and_solve_new_geometry() -> None:
        # new leg lengths every call: nothing is cached
        j = state["j"] = (state["j"] + 1) % args.repeat
        eigenmodes(dataclasses.replace(base, leg_lengths_m=tuple(lengths[j])))

    m, k = mass_matrix(base), stiffness_matrix(base)

    def eigh_only() -> None:
        scipy.linalg.eigh(k, m)

    def eigvalsh_only() -> None:
        scipy.linalg.eigh(k, m, eigvals_only=True)

    for fn in (build_and_solve, eigh_only, eigvalsh_only):
        fn()  # warm up
    t_new = median_time(build_and_solve_new_geometry, args.repeat)
    t_full = median_time(build_and_solve, args.repeat)
    t_eigh = median_time(eigh_only, args.repeat)
    t_vals = median_time(eigvalsh_only, args.repeat)
    print(f"build + solve, new geometry (nothing cached):      {1e6 * t_new:8.1f} us")
    print(f"build + solve, new ground on a known geometry:     {1e6 * t_full:8.1f} us")
    print(f"scipy.linalg.eigh(K, M) on prebuilt matrices:      {1e6 * t_eigh:8.1f} us")
    print(f"scipy.linalg.eigh(K, M, eigvals_only=True):        {1e6 * t_vals:8.1f} us")
    print(f"ratio build+solve (new geometry) / eigh:           {t_new / t_eigh:8.2f}")
    print(f"ratio build+solve (known geometry) / eigh:         {t_full / t_eigh:8.2f}")
    print(f"target well under 1 ms: {'met' if max(t_new, t_full) < 1e-3 else 'NOT met'}")


if __name__ == "__main__":
    main()

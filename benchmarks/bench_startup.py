"""Cold start of the command line, and the first run that compiles the forward kernel.

Run: ``python benchmarks/bench_startup.py [--repeat 5] [--first-run] [--opt-levels]``.

1. ``seislvl --version``, ``seislvl -h`` and ``seislvl modes``, each in a fresh interpreter
   (median of ``--repeat`` runs), against the interpreter alone (``python -c pass``) and
   ``import numpy``, measured in the same run.  Target on an idle 2-core machine: under 0.5 s
   for commands that need no compile.
2. With ``--first-run``: the first ``seislvl reproduce --quick`` with an empty kernel cache
   (``NUMBA_CACHE_DIR`` a new folder: the state after a fresh install), then the same with
   the cache it filled.  Target: the first run at most 60 s on an idle machine.
3. With ``--opt-levels``: the forward kernel compiled at LLVM level 1 (the package's
   :data:`seislvl.ground.compile.KERNEL_OPT_LEVEL`) and at Numba's default 3, each in its
   own process and cache: the compile time and the time of 1e6 per-foot draws (median of
   three, the same draws), so that the lower level is shown to cost no speed.

The machine may be shared: the load average is printed with each case.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

CASES = {
    "python -c pass": [sys.executable, "-c", "pass"],
    "import numpy": [sys.executable, "-c", "import numpy"],
    "seislvl --version": [sys.executable, "-m", "seislvl.cli", "--version"],
    "seislvl -h": [sys.executable, "-m", "seislvl.cli", "-h"],
    "seislvl modes": [sys.executable, "-m", "seislvl.cli", "modes"],
}


def _wall(cmd: list[str], env: dict[str, str] | None = None) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True, env=env)
    return time.perf_counter() - t0


_KERNEL = """
import json, os, time, numpy as np
from seislvl import preset_config
from seislvl.ground import forward_geometry, horizontal_frequencies
g = forward_geometry(preset_config("fig13"))
one = dict(kh_g=np.array([2.9e5]), c_g=np.array([1.7e4]), kv_g=np.array([1e6]))
t0 = time.perf_counter(); horizontal_frequencies(g, **one); first = time.perf_counter() - t0
rng = np.random.default_rng(0); n = 1_000_000
draws = dict(kh_g=10 ** rng.uniform(4, 7, (n, 3)), c_g=10 ** rng.uniform(2, 6, (n, 3)),
             kv_g=10 ** rng.uniform(5, 8, (n, 3)))
runs = []
for _ in range(3):
    t0 = time.perf_counter()
    f = horizontal_frequencies(g, **draws)
    runs.append(time.perf_counter() - t0)
print("RESULT", json.dumps({"first": first, "run": sorted(runs)[1], "mean": float(np.nanmean(f))}))
"""


def _opt_levels() -> None:
    import json

    for level in ("1", "3"):
        with tempfile.TemporaryDirectory() as cache:
            env = {**os.environ, "NUMBA_CACHE_DIR": cache, "NUMBA_OPT": level}
            out = subprocess.run(
                [sys.executable, "-c", _KERNEL], env=env, check=True, capture_output=True, text=True
            ).stdout
        r = json.loads(out.split("RESULT", 1)[1])
        print(
            f"kernel at NUMBA_OPT={level}: compile and first call {r['first']:6.1f} s, "
            f"1e6 per-foot draws {r['run']:.2f} s (mean pair {r['mean']:.6f} Hz; load "
            f"{os.getloadavg()[0]:.1f})"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--first-run", action="store_true")
    ap.add_argument("--opt-levels", action="store_true")
    args = ap.parse_args()
    if args.opt_levels:
        _opt_levels()
    base = None
    for name, cmd in CASES.items():
        _wall(cmd)  # warm the file cache
        t = statistics.median(_wall(cmd) for _ in range(args.repeat))
        base = base or t
        print(
            f"{name:18s} {t:6.3f} s  ({t / base:4.1f} x the interpreter; load "
            f"{os.getloadavg()[0]:.1f})"
        )
    if not args.first_run:
        return
    with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as out:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        cmd = [sys.executable, "-m", "seislvl.cli", "reproduce", "--quick", "-o", out]
        first = _wall(cmd, env)
        print(
            f"first reproduce --quick (empty kernel cache) {first:6.1f} s (load "
            f"{os.getloadavg()[0]:.1f})"
        )
        again = _wall(cmd, env)
        print(
            f"again, cache filled                          {again:6.1f} s "
            f"(ratio {first / again:.1f}; load {os.getloadavg()[0]:.1f})"
        )


if __name__ == "__main__":
    main()

"""The joint Monte Carlo (seislvl.frequency.joint.joint_inversion): time and peak memory
against the number of draws, and the batched damped pair against damped_modes.

Run: ``python benchmarks/bench_joint.py [--draws N ...]``.  Each size runs in a fresh
process (its peak resident memory is its own, ``resource.getrusage``); the draws stream
through in chunks of ``CHUNK_DRAWS``, so the peak should not grow with the draws once the
solved set is full (``max_exact``).  Then, in one process, the batched pair
(``predict_pair``) on 2000 prior draws against ``damped_modes`` on 50 of them, per draw, as a
ratio measured in the same run.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time

CHILD = """
import json, resource, time
from seislvl import preset_config
from seislvl.frequency.joint import JointData, joint_inversion
from seislvl.ground.ground_priors import PRIOR_PRESETS
lvl = preset_config("mars-nominal")
data = JointData((31.6, 31.7), (0.2, 0.2), (20.0, 20.0), (4.0, 4.0))
t = time.perf_counter()
r = joint_inversion(lvl, data, PRIOR_PRESETS["insight"], draws={draws}, seed=0,
                    max_exact={cap}, progress=False)
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps({{"s": time.perf_counter() - t, "solved": int(r.chi2.size), "ess": r.ess,
                  "peak_mb": peak}}))
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--draws", type=int, nargs="+", default=[100_000, 1_000_000, 4_000_000])
    parser.add_argument("--max-exact", type=int, default=20_000)
    args = parser.parse_args()
    print(f"joint Monte Carlo, InSight priors, f and Q data, max_exact {args.max_exact}")
    rows = []
    for n in args.draws:
        out = subprocess.run(
            [sys.executable, "-c", CHILD.format(draws=n, cap=args.max_exact)],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        r = json.loads(out.strip().splitlines()[-1])
        rows.append((n, r))
        print(
            f"  {n:>11,d} draws: {r['s']:7.2f} s ({1e6 * r['s'] / n:.2f} s per 1e6), "
            f"{r['solved']} solved, ESS {r['ess']:.0f}, peak {r['peak_mb']:.0f} MB"
        )
    if len(rows) > 1:
        print(
            f"  peak memory ratio, largest / smallest: "
            f"{rows[-1][1]['peak_mb'] / rows[0][1]['peak_mb']:.2f} for "
            f"{rows[-1][0] / rows[0][0]:.0f}x the draws"
        )
    import numpy as np

    from seislvl import preset_config
    from seislvl.frequency.damped_modes import damped_modes
    from seislvl.frequency.joint_forward import pair_forward, predict_pair
    from seislvl.ground.ground_priors import PRIOR_PRESETS
    from seislvl.ground.site import with_ground_fields

    lvl = preset_config("mars-nominal")
    priors = PRIOR_PRESETS["insight"]
    d = priors.draw(np.random.default_rng(0), 2000)
    names = ("vs_m_s", "poisson", "density_kg_m3", "xi", "structure_q")
    forward = pair_forward(lvl, priors.base)
    predict_pair(forward, **{k: d[k][:10] for k in names})
    t = time.perf_counter()
    predict_pair(forward, **{k: d[k] for k in names})
    batched = (time.perf_counter() - t) / 2000
    t = time.perf_counter()
    for k in range(50):
        damped_modes(
            lvl, with_ground_fields(priors.base, **{p: float(d[p][k]) for p in names}), check=False
        )
    each = (time.perf_counter() - t) / 50
    print(
        f"damped pair per draw: batched {1e3 * batched:.3f} ms, damped_modes "
        f"{1e3 * each:.2f} ms: ratio {each / batched:.0f}x"
    )


if __name__ == "__main__":
    main()

"""Transfer functions of the six sensors at 10,000 frequencies: modal expansion vs direct solve.

Run: ``python benchmarks/bench_transfer.py``.  Both paths compute the same array
(6 sensors x 3 ground inputs x 10,000 frequencies, Fig. 13 preset, hysteretic Q); the ratio is
direct / modal, measured in this process (median of repeats).
"""

from __future__ import annotations

import argparse

import numpy as np
from timing import median_time

from seislvl.frequency import default_layout, sensor_response
from seislvl.model import get_preset


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n-freq", type=int, default=10_000)
    p.add_argument("--repeat", type=int, default=15)
    args = p.parse_args()
    config, layout = get_preset("fig13").config, default_layout()
    f = np.linspace(0.1, 100.0, args.n_freq)
    modal = sensor_response(config, f, layout=layout)
    direct = sensor_response(config, f, layout=layout, method="direct")
    err = np.abs(modal.values - direct.values).max() / np.abs(direct.values).max()
    t_modal = median_time(lambda: sensor_response(config, f, layout=layout), args.repeat)
    t_direct = median_time(
        lambda: sensor_response(config, f, layout=layout, method="direct"), max(3, args.repeat // 3)
    )
    print(f"six sensors x 3 inputs x {args.n_freq} frequencies (max relative difference {err:.1e})")
    print(f"modal expansion:       {1e3 * t_modal:8.1f} ms")
    print(f"direct complex solve:  {1e3 * t_direct:8.1f} ms")
    print(f"ratio direct / modal:  {t_direct / t_modal:8.1f}")
    print(f"target modal <= 10 ms: {'met' if t_modal <= 0.010 else 'NOT met'}")


if __name__ == "__main__":
    main()

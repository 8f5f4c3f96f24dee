"""24 hours of 3-component 100 sps test and reference data into hourly resonance picks.

Run: ``python benchmarks/bench_resonance.py [--hours 24] [--no-dask]``.  The record is built
from consecutive synthetic hours (Fig. 14 preset); the picking is timed in process and on a
Dask LocalCluster of two worker processes, and the ratio printed.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import obspy

from seislvl.model import get_preset
from seislvl.records import synthetic_lab_record, track_resonances


def _long_record(hours: int, fs: float) -> tuple[obspy.Stream, obspy.Stream]:
    config = get_preset("fig14").config
    parts = [synthetic_lab_record(config, hours=1.0, fs_hz=fs, seed=h) for h in range(hours)]
    out = []
    for which in ("test", "reference"):
        st = getattr(parts[0], which).copy()
        for i, tr in enumerate(st):
            tr.data = np.concatenate([getattr(p, which)[i].data for p in parts])
        out.append(st)
    return out[0], out[1]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--hours", type=int, default=24)
    p.add_argument("--no-dask", action="store_true")
    args = p.parse_args()
    t0 = time.perf_counter()
    test, ref = _long_record(args.hours, 100.0)
    print(
        f"built {args.hours} h of test + reference at 100 sps in {time.perf_counter() - t0:.1f} s"
    )
    t0 = time.perf_counter()
    track = track_resonances(test, ref, window_s=3600, band_hz=(20, 49), progress=False)
    t_local = time.perf_counter() - t0
    print(
        f"in process: {t_local:6.2f} s for {len(track.start_times)} hourly windows; "
        f"scatter {track.scatter_hz[0]:.3f}/{track.scatter_hz[1]:.3f} Hz"
    )
    if not args.no_dask:
        t0 = time.perf_counter()
        track_d = track_resonances(
            test, ref, window_s=3600, band_hz=(20, 49), progress=False, dask="local:2"
        )
        t_dask = time.perf_counter() - t0
        same = np.array_equal(track.freq_hz, track_d.freq_hz, equal_nan=True)
        print(
            f"Dask LocalCluster (2 workers, start-up included): {t_dask:6.2f} s; "
            f"ratio in-process / Dask {t_local / t_dask:.2f}; identical picks: {same}"
        )


if __name__ == "__main__":
    main()

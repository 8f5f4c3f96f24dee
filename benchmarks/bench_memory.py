"""Peak memory of the long-record path: 24 h of test and reference at 200 sps.

Run: ``python benchmarks/bench_memory.py [--hours 24] [--fs 200]``.  Each step runs in its
own process (so its peak resident memory is its own), timed, with the ratio against the
in-memory estimate measured in the same run on the same files:

1. ``seislvl synth-noise`` writes the record hour by hour;
2. ``relative_transfer_from_files`` reads it window by window (1 h) from disk;
3. the in-memory ``relative_transfer`` on the whole record read at once (the baseline);
4. without a reference: ``psd_from_file`` (the test sensor's PSDs, window by window from
   disk) against ``pick_from_psd`` and ``record_psd`` on the whole test record read at once.

The budget is 2 GiB of peak memory for steps 2 and 4.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

_PEAK = "import resource; print('PEAK_KB', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)"
_WINDOWED = (
    "from seislvl.records import relative_transfer_from_files as f, pick_from_transfer as p;"
    "w = f('{d}/LVL.mseed', '{d}/REF.mseed', window_s=3600); print(p(w.transfer).statement());"
)
_WHOLE = (
    "import obspy; from seislvl.records import relative_transfer as f, pick_from_transfer as p;"
    "tf, a = f(obspy.read('{d}/LVL.mseed'), obspy.read('{d}/REF.mseed'));"
    "print(p(tf).statement());"
)

_PSD_WINDOWED = (
    "from seislvl.records.psd_files import psd_from_file as f;"
    "w = f('{d}/LVL.mseed', window_s=3600); print(w.picks.statement());"
)
_PSD_WHOLE = (
    "import obspy; from seislvl.records import pick_from_psd as p, record_psd as r;"
    "st = obspy.read('{d}/LVL.mseed'); r(st); print(p(st).statement());"
)


def _run(code: str) -> tuple[float, float, str]:
    t0 = time.perf_counter()
    out = subprocess.run(
        [sys.executable, "-c", code + _PEAK], capture_output=True, text=True, check=True
    ).stdout
    peak = float(next(x for x in out.splitlines() if x.startswith("PEAK_KB")).split()[1])
    first = out.splitlines()[0] if out else ""
    return time.perf_counter() - t0, peak / 2**20, first


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--hours", type=float, default=24.0)
    p.add_argument("--fs", type=float, default=200.0)
    args = p.parse_args()
    with tempfile.TemporaryDirectory() as d:
        synth = (
            "from seislvl.cli import main; main(['synth-noise', '--preset', 'fig13', "
            f"'--hours', '{args.hours}', '--fs', '{args.fs}', '-o', '{d}'])\n"
        )
        t, gib, _ = _run(synth)
        size = sum(f.stat().st_size for f in Path(d).glob("*.mseed")) / 2**30
        print(f"synth-noise {args.hours:g} h at {args.fs:g} sps: {t:.1f} s, peak {gib:.2f} GiB "
              f"({size:.2f} GiB of MiniSEED)")  # fmt: skip
        t_w, gib_w, line = _run(_WINDOWED.format(d=d))
        print(f"window by window from disk: {t_w:.1f} s, peak {gib_w:.2f} GiB: {line}")
        t_m, gib_m, line = _run(_WHOLE.format(d=d))
        print(f"whole record in memory (baseline): {t_m:.1f} s, peak {gib_m:.2f} GiB: {line}")
        print(
            f"ratios windowed / in-memory: time {t_w / t_m:.2f}, memory {gib_w / gib_m:.2f}; "
            f"budget 2 GiB: {'met' if gib_w <= 2.0 else 'NOT met'}"
        )
        t_w, gib_w, line = _run(_PSD_WINDOWED.format(d=d))
        print(f"no reference, windows from disk: {t_w:.1f} s, peak {gib_w:.2f} GiB: {line}")
        t_m, gib_m, line = _run(_PSD_WHOLE.format(d=d))
        print(f"no reference, whole record in memory: {t_m:.1f} s, peak {gib_m:.2f} GiB: {line}")
        print(
            f"ratios windowed / in-memory: time {t_w / t_m:.2f}, memory {gib_w / gib_m:.2f}; "
            f"budget 2 GiB: {'met' if gib_w <= 2.0 else 'NOT met'}"
        )


if __name__ == "__main__":
    main()

"""Wall time and peak memory of ``seislvl reproduce``, quick and full, against their budgets.

Run: ``python benchmarks/bench_report.py [--skip-full] [--repeat 1] [--baseline-src DIR]``.
Each case runs in its own process (so the peaks are its own), in this order:

1. ``import seislvl.report`` alone (the fixed start-up cost every run pays);
2. with ``--baseline-src DIR``: the quick report of the seislvl in ``DIR`` (the ``src``
   folder of another version, e.g. a worktree of an older commit), the baseline;
3. ``--quick`` with the figures drawn in the same process (``figure_workers=0``);
4. ``--quick`` as the command line runs it (a helper process draws the figures and runs the
   self-contained sections while the others compute);
5. the full report, likewise (after the baseline's full report with ``--baseline-src``).

For each: wall and CPU time (the helper's included, and per process) and the peak memory of
the process tree, sampled from ``/proc`` every 0.1 s: the sum of the resident sets (RSS, an
upper bound: pages two processes share, such as the libraries' code, count twice) and the
sum of the proportional sets (PSS, shared pages split between the processes: the memory the
run actually takes); without ``/proc`` the largest single RSS.  Ratios are against cases 1,
2 and 3, measured in the same run.  Budgets on the 2-core development machine: full <= 60 s
and <= 600 MB, quick <= 15 s.  The machine is shared, so the load average is printed with
each case; the sum of the two processes' CPU times against the larger of them shows what two
free cores would give.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

BUDGET_FULL_S = 60.0
BUDGET_FULL_MB = 600.0
BUDGET_QUICK_S = 15.0

_CASE = """
import json, resource, sys, time
t0 = time.perf_counter()
{body}
wall = time.perf_counter() - t0
me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
print("RESULT", json.dumps({{"wall": wall,
    "cpu": me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime,
    "main_cpu": me.ru_utime + me.ru_stime, "helper_cpu": kids.ru_utime + kids.ru_stime,
    "main_mb": me.ru_maxrss / 1024, "helper_mb": kids.ru_maxrss / 1024}}))
"""


def _tree(pid: int) -> list[int]:
    """``pid`` and its descendants (Linux ``/proc``)."""
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        out.append(p)
        for task in Path(f"/proc/{p}/task").glob("*/children"):
            try:
                todo += [int(c) for c in task.read_text().split()]
            except OSError:
                pass
    return out


def _memory_kb(pid: int) -> tuple[int, int]:
    """Summed RSS and PSS [kB] of the process tree of ``pid``."""
    rss = pss = 0
    for p in _tree(pid):
        try:
            text = Path(f"/proc/{p}/smaps_rollup").read_text()
        except OSError:
            continue
        for line in text.splitlines():
            key, _, value = line.partition(":")
            if key == "Rss":
                rss += int(value.split()[0])
            elif key == "Pss":
                pss += int(value.split()[0])
    return rss, pss


def _run(body: str, src: str | None = None) -> dict[str, float]:
    t0 = time.perf_counter()
    env = dict(os.environ)
    if src is not None:  # another version of the package (the baseline's source folder)
        env["PYTHONPATH"] = os.pathsep.join([src, env.get("PYTHONPATH", "")])
    proc = subprocess.Popen(
        [sys.executable, "-c", _CASE.format(body=body)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )
    peak = [0, 0]
    done = threading.Event()

    def sample() -> None:
        while not done.wait(0.1):
            rss, pss = _memory_kb(proc.pid)
            peak[0], peak[1] = max(peak[0], rss), max(peak[1], pss)

    if Path("/proc/self/smaps_rollup").exists():
        threading.Thread(target=sample, daemon=True).start()
    stdout, stderr = proc.communicate()
    done.set()
    if proc.returncode:
        raise RuntimeError(stderr)
    line = next(x for x in stdout.splitlines() if x.startswith("RESULT"))
    res = json.loads(line.split(" ", 1)[1])
    res["process_s"] = time.perf_counter() - t0  # with the interpreter's start
    res["rss_sum_mb"], res["pss_sum_mb"] = peak[0] / 1024, peak[1] / 1024
    if not peak[0]:  # no /proc: the largest single process
        res["rss_sum_mb"] = res["pss_sum_mb"] = max(res["main_mb"], res["helper_mb"])
    return res


def _report(out: str, *, quick: bool, workers: int) -> str:
    return (
        "from seislvl.report import reproduce\n"
        f"reproduce({out!r}, quick={quick}, figure_workers={workers})"
    )


def _line(name: str, r: dict[str, float], base: dict[str, float] | None) -> str:
    ratio = f", {r['process_s'] / base['process_s']:.2f} x the serial quick run" if base else ""
    return (
        f"{name}: {r['process_s']:.1f} s wall (load {os.getloadavg()[0]:.1f}), "
        f"{r['cpu']:.1f} s CPU ({r['main_cpu']:.1f} main, {r['helper_cpu']:.1f} helper); "
        f"peak memory {r['pss_sum_mb']:.0f} MB PSS, "
        f"{r['rss_sum_mb']:.0f} MB RSS summed over the processes (largest single process "
        f"{max(r['main_mb'], r['helper_mb']):.0f} MB){ratio}"
    )


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--skip-full", action="store_true", help="only the quick report")
    p.add_argument("--repeat", type=int, default=1, help="runs of each report case (median)")
    p.add_argument(
        "--baseline-src",
        metavar="DIR",
        help="also time the reports of the seislvl in DIR (a src/ folder of another version, "
        "e.g. a git worktree of an older commit), in the same run",
    )
    args = p.parse_args()

    def median(body: str, src: str | None = None) -> dict[str, float]:
        runs = sorted(
            (_run(body, src) for _ in range(max(1, args.repeat))), key=lambda r: r["process_s"]
        )
        return runs[len(runs) // 2]

    def older(out: str, quick: bool) -> dict[str, float]:
        body = f"from seislvl.report import reproduce\nreproduce({out!r}, quick={quick})"
        return median(body, args.baseline_src)

    with tempfile.TemporaryDirectory() as d:
        base = _run("import seislvl.report")
        print(
            f"baseline, import seislvl.report: {base['process_s']:.1f} s, {base['main_mb']:.0f} MB"
        )
        old_quick = old_full = None
        if args.baseline_src:
            old_quick = older(f"{d}/old_quick", True)
            print(_line(f"quick, seislvl in {args.baseline_src}", old_quick, None))
        serial = median(_report(f"{d}/serial", quick=True, workers=0))
        print(_line("quick, figures in the same process", serial, None))
        quick = median(_report(f"{d}/quick", quick=True, workers=1))
        print(_line("quick, with the helper process", quick, serial))
        if old_quick:
            print(
                f"  ratio to the baseline source: {quick['process_s'] / old_quick['process_s']:.2f}"
            )
        print(
            f"  ratio to the import baseline {quick['process_s'] / base['process_s']:.1f}; "
            f"budget {BUDGET_QUICK_S:g} s: "
            f"{'met' if quick['process_s'] <= BUDGET_QUICK_S else 'NOT met'}"
        )
        if not args.skip_full:
            if args.baseline_src:
                old_full = older(f"{d}/old_full", False)
                print(_line(f"full, seislvl in {args.baseline_src}", old_full, None))
            full = median(_report(f"{d}/full", quick=False, workers=1))
            print(_line("full, with the helper process", full, serial))
            if old_full:
                ratio = full["process_s"] / old_full["process_s"]
                print(f"  ratio to the baseline source: {ratio:.2f}")
            mb = full["pss_sum_mb"]
            print(
                f"  ratio to the import baseline {full['process_s'] / base['process_s']:.1f}; "
                f"budgets {BUDGET_FULL_S:g} s: "
                f"{'met' if full['process_s'] <= BUDGET_FULL_S else 'NOT met'}, "
                f"{BUDGET_FULL_MB:g} MB (PSS): {'met' if mb <= BUDGET_FULL_MB else 'NOT met'}"
            )


if __name__ == "__main__":
    main()

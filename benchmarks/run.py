"""Run every benchmark: ``python benchmarks/run.py``."""

import runpy
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

for name in (
    "bench_modes.py",
    "bench_transfer.py",
    "bench_ground.py",
    "bench_forward.py",
    "bench_link_loss.py",
    "check_exact.py",
    "bench_joint.py",
    "bench_resonance.py",
    "bench_memory.py",
    "bench_report.py",
    "bench_startup.py",
):
    print(f"== {name}")
    sys.argv = [name]
    runpy.run_path(str(HERE / name), run_name="__main__")
    print()

"""The examples in examples/ run as documented, on the real InSight files."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from seislvl.model import eigenmodes, get_preset

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_real_record_example(tmp_path, vbb_record_path):
    """examples/real_record.py: the S0173a record rotated and corrected with the inventory
    gives the out-of-band statement; the synthetic 100 sps record gives unflagged picks at
    the predicted resonances; both figures are written."""
    env = {**os.environ, "SEISLVL_DATA": str(vbb_record_path.parent), "MPLBACKEND": "Agg"}
    res = subprocess.run(
        [sys.executable, str(EXAMPLES / "real_record.py"), str(tmp_path)],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
        timeout=300,
    )
    assert res.returncode == 0, res.stderr
    out = res.stdout
    assert "U/V/W rotated to Z/N/E" in out and "remove_response" in out
    f1 = eigenmodes(get_preset("fig13").config).horizontal_frequencies_hz[0]
    assert f"S0173a: preset fig13 puts the LVL horizontal resonances at {f1:.2f}" in out
    assert "cannot be in this record" in out
    picks = [line for line in out.splitlines() if line.startswith("pick ")]
    assert len(picks) == 2 and all("not flagged" in p for p in picks)
    assert all(abs(float(p.split()[1]) - f1) < 0.3 for p in picks)
    for name in ("real_record_s0173a.png", "real_record_synthetic_100sps.png"):
        assert (tmp_path / name).stat().st_size > 5000


def test_example_configuration_lists_every_field_and_is_the_fig13_fit():
    """examples/fig13_all_fields.toml names every field of LVLConfig (two optional ones
    commented) and loads to exactly the fig13 preset."""
    from seislvl.model.config import FIELD_NAMES, load_config

    path = EXAMPLES / "fig13_all_fields.toml"
    text = path.read_text()
    assert all(name in text for name in FIELD_NAMES)
    assert load_config(path) == get_preset("fig13").config


def test_example_measured_gain_draws_with_tf(tmp_path):
    from seislvl.cli import main
    from seislvl.frequency import load_measured_gain

    f, g = load_measured_gain(str(EXAMPLES / "measured_gain.csv"))
    assert f.size == g.size >= 5 and np.all(g > 0)
    png = tmp_path / "tf.png"
    args = ["tf", "--preset", "fig13", "--plot", str(png), "--measured"]
    assert main([*args, str(EXAMPLES / "measured_gain.csv")]) == 0
    assert png.stat().st_size > 5000


def _run_example(name, tmp_path):
    env = {**os.environ, "MPLBACKEND": "Agg"}
    res = subprocess.run(
        [sys.executable, str(EXAMPLES / name), str(tmp_path)],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
        timeout=300,
    )
    assert res.returncode == 0, res.stderr
    return res.stdout


def test_fig13_from_scratch_example(tmp_path):
    """examples/fig13_from_scratch.py: the configuration written out from the paper's
    numbers is the fig13 preset; its horizontal pair and the peaks of the horizontal
    transfer functions (Fig. 13) agree within the 0.025 Hz grid step; the figure is written."""
    out = _run_example("fig13_from_scratch.py", tmp_path)
    assert "equals the fig13 preset: True" in out
    fx, fy = eigenmodes(get_preset("fig13").config).horizontal_frequencies_hz
    assert f"horizontal resonances: {fx:.2f} and {fy:.2f} Hz" in out
    peaks = next(line for line in out.splitlines() if line.startswith("transfer-function peaks"))
    px = float(peaks.split("x ")[1].split(" Hz")[0])
    assert abs(px - fx) < 0.05
    assert (tmp_path / "fig13_from_scratch.png").stat().st_size > 5000


def test_inversion_example_is_reproducible_and_fits(tmp_path):
    """examples/invert_two_frequencies.py: seed 0 gives the numbers of a direct call; the
    model fits both frequencies within the 95 % chi2 limit; the forward model at the best
    accepted point is within 3 sigma (0.9 Hz) of each measured frequency."""
    from seislvl.ground import monte_carlo

    out = _run_example("invert_two_frequencies.py", tmp_path)
    r = monte_carlo(get_preset("table1-3").config, (36.0, 35.2), draws=100_000, seed=0,
                    progress=False)  # fmt: skip
    assert f"draws accepted (95 % region): {r.accepted.sum()} of 100000" in out
    assert f"chi2_min {r.chi2_min:.2f}: the model fits" in out
    line = next(x for x in out.splitlines() if x.startswith("forward model"))
    got = sorted(float(v) for v in line.split(":")[1].replace("Hz", "").split("/"))
    assert abs(got[0] - 35.2) < 0.9 and abs(got[1] - 36.0) < 0.9
    assert (tmp_path / "invert_two_frequencies.png").stat().st_size > 5000

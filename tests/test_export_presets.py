"""The LVL stage exports for every preset on the three VBB channels and on SP1, or says why
not (seislvl.response: the viscous stand-in for Q matched mode by mode)."""

import numpy as np
import pytest
from conftest import insight_path

from seislvl.errors import SolverError
from seislvl.model import PRESETS, eigenmodes, get_preset
from seislvl.response import lvl_channel_export, read_channel_response, write_lvl_inventory
from seislvl.response.poles_zeros import lvl_state_space

#: The exports that the viscous stand-in cannot bring within 2 % / 2 deg (README): both have
#: three platform modes within two half-power widths of each other.
OVERLAPPING = {("fig14", "BHV"), ("table1-5", "BHW")}


@pytest.mark.parametrize("channel", ["BHU", "BHV", "BHW", "EHU"])
def test_every_preset_exports_or_says_why(channel, tmp_path):
    if channel == "EHU":
        cr = read_channel_response(insight_path("sp_resp"), None)
        sensor = "SP1"
    else:
        cr = read_channel_response(insight_path("vbb_inventory"), f"XB.ELYSE.03.{channel}")
        sensor = None
    failed = set()
    for name, preset in PRESETS.items():
        export = lvl_channel_export(preset.config, cr, sensor=sensor)
        try:
            check = write_lvl_inventory(export, tmp_path / f"{name}.xml")
        except SolverError as exc:
            failed.add((name, channel))
            text = str(exc)
            assert "Why:" in text and "What to do:" in text and "half-power widths" in text
            assert not (tmp_path / f"{name}.xml").exists()
            worst = float(text.split("read back: ")[1].split(" %")[0])
            assert worst < 6.0  # the stated error, to accept with --gain-tol
            continue
        assert check.ok and (tmp_path / f"{name}.xml").exists()
    assert failed == {f for f in OVERLAPPING if f[1] == channel}


def test_each_mode_is_damped_as_the_hysteretic_loss_at_its_own_frequency():
    """The poles of the modal stand-in: each platform mode's damping ratio is 1/(2Q) times
    the ground's share of its strain energy (the loss of (1 + i/Q) at the mode's frequency),
    for fig14's spread modes (28-45 Hz); the single-reference dashpots scale it by f / f_ref."""
    c = get_preset("fig14").config
    m = eigenmodes(c)
    row = np.zeros(21)
    row[0] = 1.0
    axis = np.array([1.0, 0.0, 0.0])
    w_ref = 2 * np.pi * m.horizontal_frequencies_hz[0]
    for damping, scale in (
        ("modal", lambda f: 1.0),
        ("reference", lambda f: f / (w_ref / 2 / np.pi)),
    ):
        a, _, _ = lvl_state_space(c, row, axis, w_ref, damping=damping)
        poles = np.linalg.eigvals(a)
        for f, g, p in zip(m.frequencies_hz, m.ground_share, m.platform_share, strict=True):
            if f > 60 or p < 0.5:
                continue
            pole = poles[np.argmin(np.abs(np.abs(poles) - 2 * np.pi * f))]
            zeta = -pole.real / abs(pole)
            assert zeta == pytest.approx(g / (2 * c.q) * scale(f), rel=0.03), (damping, f)

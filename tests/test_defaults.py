"""One source for every default (:mod:`seislvl.defaults`): the library's keyword defaults and
the command line's option defaults and help texts are the same constants."""

import argparse
import ast
import inspect
from pathlib import Path

import numpy as np
import pytest

import seislvl.defaults as D
from seislvl.cli.app import build_parser
from seislvl.cli.common import compact
from seislvl.ground import Priors, mcmc, monte_carlo, plate_stiffness
from seislvl.model import PRESETS
from seislvl.records import (
    analyse_records,
    invert_picks,
    pick_from_psd,
    pick_from_transfer,
    track_resonances,
)
from seislvl.rotation import (
    calibration_monte_carlo,
    fit_phase_velocity,
    hp3_wavefield,
    phase_velocities_from_hp3,
    phase_velocities_from_six_channels,
)


def _command(name: str) -> argparse.ArgumentParser:
    parser = build_parser()
    for word in name.split():
        sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        parser = sub.choices[word]
    return parser


def _default(function, name):
    return inspect.signature(function).parameters[name].default


def test_defaults_module_imports_nothing():
    """The command line reads it at start-up: no NumPy, no package of its own."""
    tree = ast.parse(Path(D.__file__).read_text())
    imports = [n for n in ast.walk(tree) if isinstance(n, ast.Import | ast.ImportFrom)]
    assert [n.module for n in imports] == ["__future__"]


@pytest.mark.parametrize(
    ("function", "name", "value"),
    [
        (pick_from_transfer, "band_hz", D.PICK_BAND_HZ),
        (pick_from_psd, "band_hz", D.PICK_BAND_HZ),
        (analyse_records, "band_hz", D.PICK_BAND_HZ),
        (track_resonances, "band_hz", D.PICK_BAND_HZ),
        (fit_phase_velocity, "band_hz", D.PHASE_BAND_HZ),
        (phase_velocities_from_hp3, "band_hz", D.PHASE_BAND_HZ),
        (phase_velocities_from_six_channels, "band_hz", D.PHASE_BAND_HZ),
        (calibration_monte_carlo, "phase_bands", D.CALIBRATION_BANDS_HZ),
        (calibration_monte_carlo, "draws", D.CALIBRATION_DRAWS),
        (hp3_wavefield, "azimuth_deg", D.FIG24_AZIMUTH_DEG),
        (hp3_wavefield, "phase_velocity", D.SURFACE_WAVE_SPEED_M_S),
        (monte_carlo, "sigma_hz", D.SIGMA_FREQ_HZ),
        (monte_carlo, "draws", D.MC_DRAWS),
        (monte_carlo, "sigma_direction_deg", D.SIGMA_DIRECTION_DEG),
        (mcmc, "sigma_hz", D.SIGMA_FREQ_HZ),
        (plate_stiffness, "radius_m", D.FOOT_DISK_RADIUS_M),
        (invert_picks, "draws", D.PICK_INVERSION_DRAWS),
    ],
)
def test_library_defaults_are_the_shared_constants(function, name, value):
    assert _default(function, name) == value


@pytest.mark.parametrize(
    ("command", "dest", "value", "shown"),
    [
        ("resonance", "band", list(D.PICK_BAND_HZ), D.format_band(D.PICK_BAND_HZ)),
        ("rotation", "band", list(D.PHASE_BAND_HZ), D.format_band(D.PHASE_BAND_HZ)),
        ("hp3", "source_azimuth", D.FIG24_AZIMUTH_DEG, f"{D.FIG24_AZIMUTH_DEG:g}"),
        ("hp3", "c", D.SURFACE_WAVE_SPEED_M_S, f"{D.SURFACE_WAVE_SPEED_M_S:g}"),
        ("calibration", "draws", D.CALIBRATION_DRAWS, f"{D.CALIBRATION_DRAWS}"),
        ("invert mc", "sigma", D.SIGMA_FREQ_HZ, f"{D.SIGMA_FREQ_HZ:g}"),
        ("invert mcmc", "sigma", D.SIGMA_FREQ_HZ, f"{D.SIGMA_FREQ_HZ:g}"),
        ("invert mc", "draws", None, compact(D.MC_DRAWS)),
        ("invert mc", "draws", None, compact(D.INSTRUMENT_DRAWS)),
        ("resonance", "draws", None, compact(D.PICK_INVERSION_DRAWS)),
        ("ground", "nu", None, f"{D.POISSON_RATIO:g}"),
        ("ground", "radius", None, f"{D.FOOT_DISK_RADIUS_M:g}"),
    ],
)
def test_command_line_defaults_and_help_come_from_the_same_constants(command, dest, value, shown):
    p = _command(command)
    assert p.get_default(dest) == value
    action = next(a for a in p._actions if a.dest == dest)
    assert f"default {shown}" in action.help


def test_options_given_only_sometimes_default_to_none_and_name_the_library_default():
    """Options refused unless another is given (``--sigma-dir`` without ``--directions``,
    ``--radius`` without ``--parameters E_nu``) and the prior ranges are None unless given;
    their help shows the library's value."""
    for command, dest, shown in [
        ("invert mcmc", "radius", f"{D.FOOT_DISK_RADIUS_M:g}"),
        ("invert mc", "sigma_dir", f"{D.SIGMA_DIRECTION_DEG:g}"),
        ("invert mc", "kh_range", "1e4 1e7"),
        ("invert mcmc", "c_range", "100 1e6"),
    ]:
        p = _command(command)
        assert p.get_default(dest) is None
        action = next(a for a in p._actions if a.dest == dest)
        assert f"default {shown}" in action.help, action.help
    assert Priors().kh_g == D.PRIOR_KH_G and Priors().c_g == D.PRIOR_C_G


def test_priors_hold_every_presets_ground_with_room_to_spare():
    """The claim in :data:`seislvl.defaults.PRIOR_KH_G`: every fitted ground of the presets
    (Figs. 13-15, Table 1 rows) and the Poulos & Davis ranges of Sect. 5.1.1 (8e5-2e6 N/m,
    5e2-1.4e3 N m/rad) lie inside the priors with a factor of 5 or more on either side."""
    kh = [np.min(p.config.kh_g) for p in PRESETS.values()] + [8e5]
    kh_hi = [np.max(p.config.kh_g) for p in PRESETS.values()] + [2e6]
    c = [np.min(p.config.c_g) for p in PRESETS.values()] + [5e2]
    c_hi = [np.max(p.config.c_g) for p in PRESETS.values()] + [1.4e3]
    finite = [x for x in kh_hi if np.isfinite(x)]
    assert min(kh) / D.PRIOR_KH_G[0] >= 5 and D.PRIOR_KH_G[1] / max(finite) >= 5
    finite = [x for x in c_hi if np.isfinite(x)]
    assert min(c) / D.PRIOR_C_G[0] >= 5 and D.PRIOR_C_G[1] / max(finite) >= 5


def test_library_defaults_that_are_paper_values_agree_with_the_report():
    """The report's stored paper value (:mod:`seislvl.report.published`) and the library's
    default are the same number: the 0.3 Hz of Sect. 3.4 and Eq. 18, the draws of Sect. 5.1.2
    and of the Fig. 24 caption."""
    from seislvl.report import published

    assert float(published.RESONANCE_SIGMA.value) == D.SIGMA_FREQ_HZ
    assert float(published.paper_value("inversion.draws").value) == D.MC_DRAWS
    assert float(published.paper_value("calibration.draws").value) == D.CALIBRATION_DRAWS

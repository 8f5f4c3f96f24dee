"""seislvl: a numerical model of the InSight SEIS leveling system (LVL).

Implements the 21-degree-of-freedom platform-and-three-legs model of Fayon et al. (2018),
"A Numerical Model of the SEIS Leveling System Transfer Matrix and Resonances", Space
Science Reviews 214:119: configurations and presets from the paper, mass and stiffness
matrices (Eqs. 1-13), eigenmodes, the validation ladder of Sect. 4.2 and the sensitivity
studies of Figs. 12 and 16.

Map of the public API
---------------------
One entry point per task (task -> entry point); each has a numpydoc docstring with its
units, errors, equations, references and an example that runs as a doctest.  The
subpackages (``seislvl.model``, ``frequency``, ``ground``, ``records``, ``rotation``,
``response``, ``report``, ``plotting``) hold the rest.

* build a configuration (Table 2) -> :class:`seislvl.LVLConfig`
* a configuration of the paper by name (Table 1, Figs. 12-15) -> :func:`seislvl.preset_config`
* load a TOML configuration (saved by :func:`seislvl.save_config`) -> :func:`seislvl.load_config`
* leg lengths for a ground slope (Table 1 tilts) -> :func:`seislvl.level_leg_lengths`
* eigenmodes (Sect. 4.2, Figs. 10-11) -> :func:`seislvl.eigenmodes`
* eigenfrequencies against one parameter (Figs. 12, 16) -> :func:`seislvl.model.sweep`
* transfer function ground -> platform (Eq. 14, Figs. 13-15)
  -> :func:`seislvl.frequency.frequency_response`
* responses of the six sensors (Eq. 22, Eq. 31) -> :func:`seislvl.frequency.sensor_response`
* ground stiffness from E and nu (Eq. 17) -> :func:`seislvl.ground.plate_stiffness`
* ground inversion by Monte Carlo (Eqs. 18-19, Fig. 21) -> :func:`seislvl.ground.monte_carlo`
* ground inversion by MCMC (emcee, Sect. 5.1.2) -> :func:`seislvl.ground.mcmc`
* a synthetic lab record (Sect. 3.3) -> :func:`seislvl.records.synthetic_lab_record`
* resonances picked in records (Sects. 3.3-3.4) -> :func:`seislvl.records.analyse_records`
* resonances from one sensor's PSDs (Sect. 3.4) -> :func:`seislvl.records.pick_from_psd`
* resonances from record files or an SDS archive (``seislvl resonance``)
  -> :func:`seislvl.records.analyse_sources`
* the HP3 hammering wavefield at the feet (Sect. 5.2, Fig. 24)
  -> :func:`seislvl.rotation.hp3_wavefield`
* rotation from the feet (Eq. 21) -> :func:`seislvl.rotation.rotation_from_feet`
* phase velocity from rotation and acceleration (Eq. 20, Fig. 23)
  -> :func:`seislvl.rotation.fit_phase_velocity`
* phase velocities from an HP3 folder or a six-channel record (``seislvl rotation``)
  -> :func:`seislvl.rotation.phase_velocities_from_records`
* the LVL response stage of a channel (poles and zeros)
  -> :func:`seislvl.response.lvl_channel_export`
* StationXML with the LVL stage, verified -> :func:`seislvl.response.write_lvl_inventory`
* the HTML report of the paper's results -> :func:`seislvl.report.reproduce`
"""

import importlib
from typing import Any

from seislvl.errors import ConfigError, SeislvlError

__version__ = "0.1.0"

__all__ = [
    "PRESETS",
    "TABLE1",
    "ConfigError",
    "LVLConfig",
    "Modes",
    "SeislvlError",
    "constraint_matrix",
    "eigenmodes",
    "get_preset",
    "ground_stiffness_basis",
    "ground_tilt",
    "level_leg_lengths",
    "load_config",
    "mass_matrix",
    "preset_config",
    "save_config",
    "stiffness_matrix",
    "with_fields",
]

#: The names of :mod:`seislvl.model` this package exports, imported on first use (PEP 562), so
#: that ``import seislvl`` (and the command line's start) loads no numerical package.
_FROM_MODEL = frozenset(__all__) - {"ConfigError", "SeislvlError"}


def __getattr__(name: str) -> Any:
    if name in _FROM_MODEL:
        value = getattr(importlib.import_module("seislvl.model"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'seislvl' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))

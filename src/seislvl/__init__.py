"""seislvl: a numerical model of the InSight SEIS leveling system (LVL).

Implements the 21-degree-of-freedom platform-and-three-legs model of Fayon et al. (2018),
"A Numerical Model of the SEIS Leveling System Transfer Matrix and Resonances", Space
Science Reviews 214:119: configurations and presets from the paper, mass and stiffness
matrices (Eqs. 1-13), eigenmodes, the validation ladder of Sect. 4.2 and the sensitivity
studies of Figs. 12 and 16.
"""

from seislvl.errors import ConfigError, SeislvlError
from seislvl.model import (
    PRESETS,
    TABLE1,
    LVLConfig,
    Modes,
    constraint_matrix,
    eigenmodes,
    get_preset,
    ground_stiffness_basis,
    ground_tilt,
    level_leg_lengths,
    load_config,
    mass_matrix,
    preset_config,
    save_config,
    stiffness_matrix,
    with_fields,
)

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

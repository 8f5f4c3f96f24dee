"""Named configurations from the paper, each with its source.

* ``table1-1`` ... ``table1-6``: the six ambient-noise measurements of Table 1 (mass, leg
  lengths, tilts, measured ``f_x`` and ``f_y``).  The paper fits no ground parameters for rows
  2-4, so every ``table1-N`` preset carries ``kh_g`` = 3e5 N/m and ``C_g`` = 5.73e3 N m/rad
  of Fig. 12, with ``kv_g`` by surface (below): they are starting points for fitting the
  ground (:mod:`seislvl.ground.inversion`), not predictions.
* ``fig13``, ``fig14``, ``fig15``: Table 1 rows 1, 5 and 6 with the ground parameters and Q the
  paper fitted to the measured transfer functions (captions of Figs. 13-15).
* ``fig12``: the parameter set of Fig. 12 on fully retracted legs.
* ``mars-nominal``: a deployment on Mars: shortest legs (the planned lowest deployment,
  Sect. 3.3.2), Table 2 mass, and ground parameters in the ranges of Sect. 5.1.1.

``kv_g`` is not fitted in the paper: hard lab floors (Figs. 13, 15) use the paper's 1e6 N/m
(Fig. 10, Fig. 12 caption), sand and Mars use 5.5e5 N/m, the stiffness measured for one SEIS
foot in Mojave simulant (Fig. 20); with the centre of gravity in the attachment plane
(:class:`seislvl.model.config.LVLConfig`, ``cg_height_m``) the horizontal frequencies do not depend
on it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from seislvl.errors import ConfigError
from seislvl.model.config import LVLConfig, config_to_dict, with_fields

__all__ = [
    "PRESETS",
    "TABLE1",
    "Preset",
    "Table1Row",
    "get_preset",
    "kv_g_for_surface",
    "preset_config",
    "preset_names",
]

#: Foot-ground vertical stiffness on hard lab floors: the paper's value of Fig. 10 (step b) and
#: of the Fig. 12 caption [N/m].
KV_G_HARD_FLOOR_N_M = 1.0e6
#: Vertical stiffness of one SEIS foot in Mojave simulant at 1640 kg/m^3 (Fig. 20) [N/m].
KV_G_REGOLITH_N_M = 5.5e5


@dataclass(frozen=True)
class Table1Row:
    """One measurement of Table 1 (ambient-noise transfer function of the LVL).

    Attributes
    ----------
    number
        Row number, 1-6.
    location, surface, lsa
        Test site, ground surface and load-shunt-assembly state as printed.
    mass_kg
        Total mass (row 6 is printed as "~9000 g").
    leg_lengths_m
        Legs 1-3, foot tip to ring attachment.
    tilt_x_deg, tilt_y_deg
        Printed tilt columns.
    fx_hz, fy_hz
        Measured horizontal resonance frequencies.  For row 6 they were measured on the SP
        axes, 120 degrees apart, not on X and Y (the table's asterisk).
    """

    number: int
    location: str
    surface: str
    mass_kg: float
    leg_lengths_m: tuple[float, float, float]
    tilt_x_deg: float
    tilt_y_deg: float
    lsa: str
    fx_hz: float
    fy_hz: float

    @property
    def measured_on_sp_axes(self) -> bool:
        """True for row 6, measured with the horizontal SP sensors."""
        return self.number == 6


TABLE1: tuple[Table1Row, ...] = (
    Table1Row(
        1, "MPS", "Floor coating", 9.082, (0.0755, 0.0755, 0.0755), 0, 0, "no LSA", 45.4, 45.4
    ),
    Table1Row(
        2, "MPS", "Magmatic rock", 9.082, (0.0755, 0.1257, 0.1257), 15, 0, "no LSA", 36.5, 34.7
    ),
    Table1Row(3, "CNES", "Sand", 8.924, (0.1047, 0.1130, 0.1076), 1.7, 1.4, "open", 34.8, 34.0),
    Table1Row(4, "CNES", "Sand", 8.924, (0.0894, 0.1214, 0.1129), 8.4, 2.2, "open", 33.0, 30.9),
    Table1Row(5, "CNES", "Sand", 8.924, (0.0788, 0.1333, 0.1100), 12.9, 6.1, "open", 36.1, 37.6),
    Table1Row(6, "CNES", "Aluminium", 9.0, (0.1045, 0.1045, 0.1045), 0, 0, "closed", 40.2, 40.1),
)
# fmt: on


@dataclass(frozen=True)
class Preset:
    """A named configuration with its source in the paper.

    Attributes
    ----------
    name
        Preset name (``seislvl modes --preset NAME``).
    source
        Where the numbers come from.
    config
        The configuration.
    measured
        The Table 1 measurement it describes, if any.
    """

    name: str
    source: str
    config: LVLConfig
    measured: Table1Row | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready view."""
        out: dict[str, Any] = {"name": self.name, "source": self.source}
        out["config"] = config_to_dict(self.config)
        if self.measured is not None:
            row = self.measured
            out["measured"] = {
                "table1_row": row.number,
                "surface": row.surface,
                "fx_hz": row.fx_hz,
                "fy_hz": row.fy_hz,
                "tilt_x_deg": row.tilt_x_deg,
                "tilt_y_deg": row.tilt_y_deg,
                "measured_on_sp_axes": row.measured_on_sp_axes,
            }
        return out


_FIG12_GROUND = {"kv_g": 1.0e6, "kh_g": 3.0e5, "c_g": 5.73e3}


def _row_config(row: Table1Row, **ground: Any) -> LVLConfig:
    return LVLConfig(total_mass_kg=row.mass_kg, leg_lengths_m=row.leg_lengths_m, **ground)


def kv_g_for_surface(surface: str) -> float:
    """The chosen foot-ground vertical stiffness for a Table 1 surface: sand 5.5e5 N/m
    (Fig. 20), hard floors (coating, rock, aluminium) 1e6 N/m (Fig. 10, Fig. 12 caption)."""
    return KV_G_REGOLITH_N_M if surface.lower() == "sand" else KV_G_HARD_FLOOR_N_M


def _build() -> dict[str, Preset]:
    presets: dict[str, Preset] = {}
    for row in TABLE1:
        name = f"table1-{row.number}"
        presets[name] = Preset(
            name,
            f"Table 1 row {row.number} ({row.location}, {row.surface}); kh_g, C_g of Fig. 12 "
            f"(not fitted), kv_g = {kv_g_for_surface(row.surface):.3g} N/m ({row.surface})",
            _row_config(row, kh_g=3.0e5, c_g=5.73e3, kv_g=kv_g_for_surface(row.surface)),
            row,
        )
    presets["fig13"] = Preset(
        "fig13",
        "Fig. 13: Table 1 row 1 (MPS floor coating), fitted Q = 33, kh_g = 3.15e5 N/m, "
        "C_g = 3.7e4 N m/rad; kv_g = 1e6 N/m (Fig. 10, Fig. 12 caption)",
        _row_config(TABLE1[0], kv_g=KV_G_HARD_FLOOR_N_M, kh_g=3.15e5, c_g=3.7e4, q=33.0),
        TABLE1[0],
    )
    presets["fig14"] = Preset(
        "fig14",
        "Fig. 14: Table 1 row 5 (CNES sand, 15 deg tilted), fitted Q = 60 and per-leg "
        "kh_g = 1.3e5, 6.1e5, 0.63e5 N/m, C_g = 6.88e4, 6.3e4, 1.1e4 N m/rad; "
        "kv_g = 5.5e5 N/m (Fig. 20, sand)",
        _row_config(
            TABLE1[4],
            kv_g=KV_G_REGOLITH_N_M,
            kh_g=(1.3e5, 6.1e5, 0.63e5),
            c_g=(6.88e4, 6.3e4, 1.1e4),
            q=60.0,
        ),
        TABLE1[4],
    )
    presets["fig15"] = Preset(
        "fig15",
        "Fig. 15: Table 1 row 6 (CNES aluminium, SP sensors), fitted Q = 40, kh_g = 2.9e5 "
        "N/m, C_g = 1.72e4 N m/rad; kv_g = 1e6 N/m (Fig. 10, Fig. 12 caption)",
        _row_config(TABLE1[5], kv_g=KV_G_HARD_FLOOR_N_M, kh_g=2.9e5, c_g=1.72e4, q=40.0),
        TABLE1[5],
    )
    presets["fig12"] = Preset(
        "fig12",
        "Fig. 12 caption: kv_p = 3.3e6 N/m, kv_g = 1e6 N/m, kh_g = 3e5 N/m, "
        "C_g = 5.73e3 N m/rad; Table 2 mass and inertia, legs fully retracted",
        LVLConfig(**_FIG12_GROUND),
    )
    presets["mars-nominal"] = Preset(
        "mars-nominal",
        "Mars deployment: legs fully retracted (lowest deployment), Table 2 mass and inertia; "
        "kh_g and C_g at the geometric centres of the Poulos & Davis ranges of Sect. 5.1.1 "
        "(8e5-2e6 N/m, 5e2-1.4e3 N m/rad), kv_g = 5.5e5 N/m (Fig. 20), Q = 40 (middle of the "
        "fitted 33-60)",
        LVLConfig(
            kv_g=KV_G_REGOLITH_N_M,
            kh_g=math.sqrt(8e5 * 2e6),
            c_g=math.sqrt(5e2 * 1.4e3),
            q=40.0,
        ),
    )
    return presets


PRESETS: dict[str, Preset] = _build()


def preset_names() -> tuple[str, ...]:
    """Names of all presets."""
    return tuple(PRESETS)


def get_preset(name: str) -> Preset:
    """Look a preset up by name.

    Raises
    ------
    ConfigError
        For an unknown name (the message lists the known ones).
    """
    try:
        return PRESETS[name]
    except KeyError:
        raise ConfigError("preset", name, f"one of {', '.join(PRESETS)}") from None


def preset_config(name: str, **changes: Any) -> LVLConfig:
    """Return the configuration of a named preset, optionally with fields replaced.

    Parameters
    ----------
    name : str
        One of :func:`preset_names`: ``table1-1`` ... ``table1-6``, ``fig12``, ``fig13``,
        ``fig14``, ``fig15``, ``mars-nominal`` (see the module docstring for their sources).
    **changes : Any
        Fields of :class:`~seislvl.model.config.LVLConfig` to replace, in its SI units (e.g.
        ``q=50.0``, ``kh_g=2e5`` [N/m]).

    Returns
    -------
    LVLConfig
        The preset's configuration, or a copy with ``changes`` applied and checked.

    Raises
    ------
    ConfigError
        For an unknown preset name (the message lists the known ones), a keyword that is
        not a field, or an invalid value.

    Notes
    -----
    The ``table1-N`` presets are the six measurements of Table 1 (mass and leg lengths) on the
    ground of Fig. 12; ``fig13``, ``fig14`` and ``fig15`` add the ground parameters and Q the
    paper fitted to Table 1 rows 1, 5 and 6 (captions of Figs. 13-15); ``mars-nominal`` takes
    ``kh_g`` and ``C_g`` inside the ranges of Sect. 5.1.1 and ``kv_g`` from Fig. 20.

    References
    ----------
    .. [1] Fayon, L. et al. (2018). A numerical model of the SEIS leveling system transfer
       matrix and resonances. Space Sci. Rev. 214:119.

    Examples
    --------
    >>> from seislvl import preset_config
    >>> preset_config("fig14").kh_g  # per foot [N/m] (Fig. 14)
    (130000.0, 610000.0, 63000.0)
    >>> preset_config("fig13", q=50.0).q
    50.0
    >>> preset_config("fig16")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    seislvl.errors.ConfigError: preset: invalid value 'fig16'; allowed: one of table1-1, ...
    """
    return with_fields(get_preset(name).config, **changes)

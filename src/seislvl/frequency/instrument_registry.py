"""Every instrument that ships: the LVL's (:data:`seislvl.model.instruments.INSTRUMENTS`,
built on a configuration) and those whose springs come from a physical ground (the geophone
base plate and the lander, each built on a named ground preset of
:data:`seislvl.ground.ground_presets.GROUND_PRESETS`, through the foot-impedance library's
static springs)."""

from __future__ import annotations

import dataclasses

from seislvl.frequency.geophone_plate import plate_springs, spike_foot
from seislvl.ground.foundation import FootGeometry, static_foot_stiffness
from seislvl.ground.ground_presets import get_ground_preset
from seislvl.model.config import LVLConfig
from seislvl.model.geophone_plate import CITATION, geophone_plate_instrument
from seislvl.model.instrument import Foot, Instrument
from seislvl.model.instruments import (
    INSTRUMENTS,
    ShippedInstrument,
    get_instrument,
    instrument_from_text,
)
from seislvl.model.lander import FOOTPAD_RADIUS_M, TREND_CITATION, lander_instrument

__all__ = [
    "LANDER_GROUND",
    "PLATE_GROUND",
    "SHIPPED",
    "get_shipped",
    "shipped_from_text",
    "uses_configuration",
]

#: The ground preset the lander stands on: InSight's (Brinkman et al. 2022).
LANDER_GROUND = "insight"
#: The ground preset the geophone plate stands on: the paper's sand (Sect. 5.1.1).
PLATE_GROUND = "insight-prelanding"


def _lander(_: LVLConfig) -> Instrument:
    g = get_ground_preset(LANDER_GROUND).ground
    k = static_foot_stiffness(g.material(0), FootGeometry(FOOTPAD_RADIUS_M))
    return dataclasses.replace(
        lander_instrument(k["horizontal"], k["vertical"], k["rocking"]),
        source=SHIPPED_SOURCES["lander"], foot=Foot(FOOTPAD_RADIUS_M),
    )  # fmt: skip


def _plate(_: LVLConfig) -> Instrument:
    k = plate_springs(get_ground_preset(PLATE_GROUND).ground.material(0))
    spike = spike_foot("surface")
    return dataclasses.replace(
        geophone_plate_instrument(k["horizontal"], k["vertical"], k["rocking"]),
        source=SHIPPED_SOURCES["geophone-plate"],
        foot=Foot(spike.radius_m, spike.embedment_m, spike.cone_length_m, spike.cone_diameter_m),
    )


#: The sources of the instruments built on a ground.
SHIPPED_SOURCES = {
    "geophone-plate": f"a three-component geophone on a plate with three spikes ({CITATION}, "
    "as the paper describes it; mass, height and spikes assumed), on the ground preset "
    f"{PLATE_GROUND} (the spikes' tops as surface disks)",
    "lander": f"a lander-sized deck on three footpads, rigid legs (InSight's mass; the "
    f"trend of {TREND_CITATION}), on the ground preset {LANDER_GROUND}",
}

#: Every shipped instrument, by name.
SHIPPED: dict[str, ShippedInstrument] = {
    **INSTRUMENTS,
    "geophone-plate": ShippedInstrument("geophone-plate", _plate,
                                        SHIPPED_SOURCES["geophone-plate"]),
    "lander": ShippedInstrument("lander", _lander, SHIPPED_SOURCES["lander"]),
}  # fmt: skip


def uses_configuration(name: str) -> bool:
    """Whether the shipped instrument ``name`` is built on the LVL configuration (the
    others are built on their ground preset alone)."""
    return name in INSTRUMENTS


def get_shipped(name: str, config: LVLConfig) -> Instrument:
    """The shipped instrument ``name`` (built on ``config`` where it uses one).

    Raises
    ------
    ConfigError
        For an unknown name.
    """
    return get_instrument(name, config, registry=SHIPPED)


def shipped_from_text(text: str, config: LVLConfig) -> Instrument:
    """A shipped instrument's name, or a TOML description file."""
    return instrument_from_text(text, config, registry=SHIPPED)

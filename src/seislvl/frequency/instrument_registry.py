"""Every instrument that ships: the LVL's (:data:`seislvl.model.instruments.INSTRUMENTS`,
built on a configuration) and those whose springs come from a physical ground (the geophone
base plate and the lander, each built on a named ground preset of
:data:`seislvl.ground.ground_presets.GROUND_PRESETS`, through the foot-impedance library's
static springs)."""

from __future__ import annotations

import dataclasses

from seislvl.frequency.field_tripod import field_tripod_feet
from seislvl.frequency.geophone_plate import plate_springs, spike_foot
from seislvl.ground.foundation import FootGeometry, static_foot_stiffness
from seislvl.ground.ground_presets import get_ground_preset
from seislvl.ground.site import PhysicalGround
from seislvl.model.config import LVLConfig
from seislvl.model.geophone_plate import CITATION, geophone_plate_instrument
from seislvl.model.instrument import Instrument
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
    "SHIPPED_FEET",
    "get_shipped",
    "shipped_from_text",
    "uses_configuration",
    "with_feet",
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
        source=SHIPPED_SOURCES["lander"],
    )


def _plate(_: LVLConfig) -> Instrument:
    k = plate_springs(get_ground_preset(PLATE_GROUND).ground.material(0))
    return dataclasses.replace(
        geophone_plate_instrument(k["horizontal"], k["vertical"], k["rocking"]),
        source=SHIPPED_SOURCES["geophone-plate"],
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


#: The feet of the shipped instruments that are not the SEIS foot: on a physical ground
#: (``--ground``) these replace the ground's foot geometry (:func:`with_feet`).
SHIPPED_FEET: dict[str, FootGeometry] = {
    "lander": FootGeometry(FOOTPAD_RADIUS_M),
    "geophone-plate": spike_foot("surface"),
    "field-tripod": field_tripod_feet(63.0).foot(0),
}


def with_feet(ground: PhysicalGround, foot: FootGeometry) -> PhysicalGround:
    """``ground`` with ``foot`` under all three feet (its material and layer kept)."""
    return dataclasses.replace(ground, radius_m=(foot.radius_m,) * 3,
                               embedment_m=(foot.embedment_m,) * 3,
                               cone_length_m=(foot.cone_length_m,) * 3,
                               cone_diameter_m=(foot.cone_diameter_m,) * 3)  # fmt: skip

"""The instruments that ship, by name, each with its source: builders of
:class:`~seislvl.model.instrument.Instrument` descriptions from a configuration (the LVL's
depend on its legs' lengths and its ground), and how to read a name or a TOML file."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from seislvl.errors import ConfigError
from seislvl.model.attachments import lsa_instrument
from seislvl.model.config import LVLConfig
from seislvl.model.field_tripod import (
    CONE_DIAMETER_M,
    CONE_LENGTH_M,
    CONTACT_RADIUS_M,
    field_tripod_config,
)
from seislvl.model.instrument import Foot, Instrument, load_instrument
from seislvl.model.lvl_instrument import lvl_instrument

__all__ = [
    "INSTRUMENTS",
    "INSTRUMENT_SOURCES",
    "TRIPOD_FOOT",
    "ShippedInstrument",
    "get_instrument",
    "instrument_from_text",
]


@dataclass(frozen=True)
class ShippedInstrument:
    """A named instrument: its builder (from a configuration) and its source."""

    name: str
    build: Callable[[LVLConfig], Instrument]
    source: str


#: The field tripod's feet on a physical ground: its cones, without a disk (assumed; the
#: constants of :mod:`seislvl.model.field_tripod`).
TRIPOD_FOOT = Foot(CONTACT_RADIUS_M, 0.0, CONE_LENGTH_M, CONE_DIAMETER_M)

#: Sources written into descriptions whose builder does not set its own.
INSTRUMENT_SOURCES = {
    "field-tripod": "a field tripod as Fayon et al. (2018, Sect. 3) describe Myhill et al. "
    "(2018)'s against the LVL: a third of the mass, legs 40 % wider apart, broader and "
    "shorter cones (the cones' length and the missing disk assumed); on the configuration's "
    "springs",
}

INSTRUMENTS: dict[str, ShippedInstrument] = {
    s.name: s
    for s in (
        ShippedInstrument(
            "insight-lvl", lambda c: lvl_instrument(c),
            "the InSight LVL of the configuration (Fayon et al. 2018, Sect. 4.1, Table 2)",
        ),
        ShippedInstrument(
            "insight-lvl-lsa-open", lambda c: lsa_instrument(c, open_lsa=True),
            "the LVL with its Load Shunt Assembly open (Sect. 3.1: 3.8 Hz radial, 5.1 Hz "
            "vertical and transverse; the 250 g pinning mass on the ring at leg 1)",
        ),
        ShippedInstrument(
            "insight-lvl-lsa-closed", lambda c: lsa_instrument(c, open_lsa=False),
            "the LVL with its LSA closed (bolted: rigid, as in Table 1 row 6)",
        ),
        ShippedInstrument(
            "field-tripod", lambda c: dataclasses.replace(
                lvl_instrument(field_tripod_config(c), name="field-tripod"),
                source=INSTRUMENT_SOURCES["field-tripod"], foot=TRIPOD_FOOT),
            "a field tripod as the paper describes Myhill et al. (2018)'s against the LVL: a "
            "third of its mass, legs 40 % wider apart (on the configuration's springs)",
        ),
    )
}  # fmt: skip


def get_instrument(name: str, config: LVLConfig, *,
                   registry: dict[str, ShippedInstrument] | None = None) -> Instrument:  # fmt: skip
    """The shipped instrument ``name`` of ``registry`` (default :data:`INSTRUMENTS`) built
    on ``config``.

    Raises
    ------
    ConfigError
        For an unknown name.
    """
    known = INSTRUMENTS if registry is None else registry
    if name not in known:
        raise ConfigError("instrument", name, f"one of {', '.join(known)} or a TOML file")
    return known[name].build(config)


def instrument_from_text(
    text: str, config: LVLConfig, *, registry: dict[str, ShippedInstrument] | None = None
) -> Instrument:
    """A shipped instrument's name (of ``registry``, default :data:`INSTRUMENTS`), or a TOML
    description file."""
    known = INSTRUMENTS if registry is None else registry
    if text not in known and (text.endswith(".toml") or Path(text).exists()):
        return load_instrument(text)
    return get_instrument(text, config, registry=known)

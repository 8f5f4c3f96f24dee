"""A three-component geophone on a base plate with three spikes, the case the paper builds on
(Sect. 4.1, introduction): Bagaini and Barajas-Olalde (2007) "analyze the coupling
performances of three-component geophones, mounted on a baseplate with three spikes with a
spacing of 50-65 mm.  This mounting leads to resonances at frequencies of about 100 Hz".

The plate and its geophone are one rigid body (named ``platform``: the body whose pair the
rule names and whose motion the transfer function gives) standing on three spikes at the
corners of an equilateral triangle; each spike is a point spring (horizontal and vertical)
and a rocking spring to the ground at the ground surface.  Their stiffnesses come from the
ground (:mod:`seislvl.frequency.geophone_plate`, which brackets a spike between two foot
models).

Numbers and their sources (each a named constant):

* :data:`SPACING_RANGE_M`: the spikes' spacing, 50-65 mm (the paper); the triangle's side is
  :data:`SPACING_M`, the middle of that range;
* :data:`MASS_KG`: the plate with its geophone, 0.5 kg (assumed: neither the paper nor the
  abstract gives a mass; the order of a three-component geophone case with its plate).  Every
  frequency of the model scales as ``1 / sqrt(mass)`` at a fixed shape (the inertia is the
  mass's), so the ground stiffness a frequency needs scales with the mass and the shear-wave
  speed with its square root (tested; the report shows the range);
* :data:`CG_HEIGHT_M`: the centre of gravity 30 mm above the ground (assumed), and the
  inertia of a uniform cylinder of the spikes' circumradius and twice that height (assumed);
* :data:`SPIKE_LENGTH_M`, :data:`SPIKE_DIAMETER_M`: spikes of one inch (25.4 mm) with an
  8 mm base (assumed; one inch is the spike length Krohn (1984) names for horizontal
  geophones).
"""

from __future__ import annotations

import math

from seislvl.errors import ConfigError
from seislvl.model.disk_on_feet import disk_platform, three_feet
from seislvl.model.instrument import Instrument

__all__ = [
    "CG_HEIGHT_M",
    "CITATION",
    "MASS_KG",
    "PUBLISHED_HZ",
    "SPACING_M",
    "SPACING_RANGE_M",
    "SPIKE_DIAMETER_M",
    "SPIKE_LENGTH_M",
    "geophone_plate_instrument",
]

#: Whose plate this is.
CITATION = "Bagaini and Barajas-Olalde (2007)"
#: The resonance the paper reports for it [Hz] ("about 100 Hz").
PUBLISHED_HZ = 100.0
#: The spikes' spacing the paper gives [m].
SPACING_RANGE_M = (0.050, 0.065)
#: The triangle's side [m]: the middle of :data:`SPACING_RANGE_M`.
SPACING_M = sum(SPACING_RANGE_M) / 2
#: The plate with its geophone [kg] (assumed; module docstring).
MASS_KG = 0.5
#: Its centre of gravity above the ground [m] (assumed).
CG_HEIGHT_M = 0.03
#: A spike's length [m]: one inch (assumed; Krohn 1984).
SPIKE_LENGTH_M = 0.0254
#: A spike's diameter at the ground surface [m] (assumed).
SPIKE_DIAMETER_M = 0.008


def geophone_plate_instrument(kh_n_m: float, kv_n_m: float, c_nm_rad: float, *,
                              mass_kg: float = MASS_KG, spacing_m: float = SPACING_M,
                              cg_height_m: float = CG_HEIGHT_M,
                              name: str = "geophone-plate") -> Instrument:  # fmt: skip
    """The plate (module docstring) on three spikes, each with horizontal and vertical springs
    ``kh_n_m``, ``kv_n_m`` [N/m] and a rocking spring ``c_nm_rad`` [N m/rad].

    Raises
    ------
    ConfigError
        For a mass, spacing or height that is not positive and finite (the springs are
        checked by :class:`~seislvl.model.instrument.PointLink` and ``TiltLink``).
    """
    for field, value in (("mass_kg", mass_kg), ("spacing_m", spacing_m),
                         ("cg_height_m", cg_height_m)):  # fmt: skip
        if (
            isinstance(value, bool)
            or not isinstance(value, int | float)
            or not (math.isfinite(value) and value > 0)
        ):
            raise ConfigError(field, value, "a positive finite number")
    r = spacing_m / math.sqrt(3.0)
    plate = disk_platform(mass_kg, r, 2.0 * cg_height_m, cg_height_m)
    links = three_feet("spike", r, kh_n_m, kv_n_m, c_nm_rad)
    source = (f"a three-component geophone on a plate with three spikes {spacing_m * 1000:g} mm "
              f"apart ({CITATION}, as the paper describes it); {mass_kg:g} kg, centre of "
              f"gravity {cg_height_m * 1000:g} mm up (assumed)")  # fmt: skip
    return Instrument((plate,), tuple(links), name, source)

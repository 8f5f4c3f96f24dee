"""A lander-sized instrument: a rigid deck of a few hundred kilograms on three footpads, to
show the model at another scale (the InSight lander itself, Murdoch et al. 2018, who model its
modes on the ground).

Numbers and their sources (each a named constant):

* :data:`MASS_KG`: 360 kg, the InSight lander's mass (DLR's mission page: "The spacecraft
  has a total mass of 360 kilograms");
* :data:`DECK_RADIUS_M`: the deck "measuring two metres across" (same page): the three
  footpads are taken under its rim, at 1 m from the centre (assumed);
* :data:`CG_HEIGHT_M`: the deck's top is "33 to 43 inches (83 to 108 centimeters) above
  Martian ground level" (NASA's InSight press kit): the centre of gravity is taken at
  0.9 m (assumed);
* :data:`FOOTPAD_RADIUS_M`: footpads of about 0.3 m diameter;
* the inertia of a uniform disk of the deck's radius and :data:`DECK_THICKNESS_M` (assumed).

The deck is the body named ``platform`` (the pair rule's and the transfer function's
body).  The legs are rigid here: each footpad is a point spring and a tilt spring to the ground at
its centre.  A real lander's telescopic legs and deck flex; where their own modes lie below
the rigid-body modes this model gives, those modes, not the ground, set the lander's
response (see :mod:`seislvl.frequency.lander`).
"""

from __future__ import annotations

from seislvl.model.disk_on_feet import disk_platform, three_feet
from seislvl.model.instrument import Instrument

__all__ = [
    "CG_HEIGHT_M",
    "DECK_RADIUS_M",
    "DECK_THICKNESS_M",
    "FOOTPAD_RADIUS_M",
    "MASS_KG",
    "TREND_CITATION",
    "lander_instrument",
]

#: Who report the trend of the lander's modes with the ground's stiffness.
TREND_CITATION = "Murdoch et al. (2018, Space Sci. Rev. 214:117)"
#: The lander's mass [kg] (DLR: 360 kg).
MASS_KG = 360.0
#: Footpads' distance from the centre [m]: under the rim of the 2 m deck (assumed).
DECK_RADIUS_M = 1.0
#: Centre of gravity above the ground [m] (the deck's top at 0.83-1.08 m; assumed 0.9).
CG_HEIGHT_M = 0.9
#: The deck as a uniform disk of this thickness, for its inertia [m] (assumed).
DECK_THICKNESS_M = 0.3
#: Footpad radius [m] (about 0.3 m diameter).
FOOTPAD_RADIUS_M = 0.15


def lander_instrument(kh_n_m: float, kv_n_m: float, c_nm_rad: float, *,
                      name: str = "lander") -> Instrument:  # fmt: skip
    """The lander (module docstring) on three footpads, each with horizontal and vertical
    springs ``kh_n_m``, ``kv_n_m`` [N/m] and a rocking spring ``c_nm_rad`` [N m/rad]."""
    deck = disk_platform(MASS_KG, DECK_RADIUS_M, DECK_THICKNESS_M, CG_HEIGHT_M)
    links = three_feet("footpad", DECK_RADIUS_M, kh_n_m, kv_n_m, c_nm_rad)
    source = ("a lander-sized deck: InSight's 360 kg (DLR) on three 0.3 m footpads under the "
              "rim of its 2 m deck, centre of gravity 0.9 m up (assumed from the deck's "
              "0.83-1.08 m, NASA press kit); rigid legs")  # fmt: skip
    return Instrument((deck,), tuple(links), name, source)

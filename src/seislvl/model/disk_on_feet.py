"""A rigid disk-like platform on three feet at 120 degrees: the body and the foot links of
the instruments that stand on the ground with no legs of their own (a lander on rigid legs,
a geophone's spiked base plate)."""

from __future__ import annotations

import math

from seislvl.model.instrument import GROUND, Body, PointLink, TiltLink

__all__ = ["disk_platform", "three_feet"]


def disk_platform(mass_kg: float, radius_m: float, height_m: float, cg_height_m: float) -> Body:
    """The body ``platform``: a uniform cylinder of ``radius_m`` and ``height_m`` [m] with
    its centre of gravity ``cg_height_m`` above the ground, on the z axis."""
    jx = mass_kg * (3 * radius_m**2 + height_m**2) / 12
    jz = mass_kg * radius_m**2 / 2
    return Body("platform", mass_kg, (0.0, 0.0, cg_height_m),
                ((jx, 0, 0), (0, jx, 0), (0, 0, jz)))  # fmt: skip


def three_feet(prefix: str, radius_m: float, kh_n_m: float, kv_n_m: float,
               c_nm_rad: float) -> list[PointLink | TiltLink]:  # fmt: skip
    """Three feet of ``platform`` on the ground at ``radius_m`` from the z axis, the first
    on +y: per foot a point link ``PREFIXi`` (``kh_n_m`` across, ``kv_n_m`` along z) and a
    tilt link ``PREFIXi rocking`` (``c_nm_rad`` about x and y), both carrying the ground's
    loss."""
    links: list[PointLink | TiltLink] = []
    for i in range(3):
        az = math.radians(90.0 + 120.0 * i)
        p = (radius_m * math.cos(az), radius_m * math.sin(az), 0.0)
        links += [PointLink(f"{prefix}{i + 1}", "platform", GROUND, p, kh_n_m, kv_n_m,
                            ground_loss=True),
                  TiltLink(f"{prefix}{i + 1} rocking", "platform", GROUND, c_nm_rad, c_nm_rad,
                           ground_loss=True)]  # fmt: skip
    return links

"""The data of a joint inversion (:mod:`seislvl.frequency.joint`,
:mod:`seislvl.frequency.joint_mcmc`): the resonances' frequencies, Q and directions with their
uncertainties, and the misfit of Eq. 18 extended to them."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from seislvl.errors import ConfigError
from seislvl.ground.ground_priors import GroundPriors, feet_can_differ

__all__ = ["JointData", "directions_used", "joint_chi2"]


@dataclass(frozen=True)
class JointData:
    """The measured resonances.

    Attributes
    ----------
    freq_hz, sigma_hz
        Frequencies [Hz] and their uncertainties (one to two), e.g. from
        ``ResonancePicks``.
    q, sigma_q
        Their Q and its uncertainty, NaN (or ``None`` for all) where not measured.
    azimuth_deg, sigma_deg
        The direction of each resonance's motion [deg from the model's x axis, modulo 180]
        and its uncertainty [deg], or ``None``; the difference is taken modulo 180 (a
        direction has no sign).  Used only where the feet differ: on feet alike the
        model's pair is degenerate and has no direction.
    """

    freq_hz: tuple[float, ...]
    sigma_hz: tuple[float, ...]
    q: tuple[float, ...] | None = None
    sigma_q: tuple[float, ...] | None = None
    azimuth_deg: tuple[float, ...] | None = None
    sigma_deg: tuple[float, ...] | None = None

    def to_dict(self) -> dict[str, Any]:
        """Plain data (``None`` for what was not given)."""
        return {name: None if getattr(self, name) is None else list(getattr(self, name))
                for name in ("freq_hz", "sigma_hz", "q", "sigma_q", "azimuth_deg",
                             "sigma_deg")}  # fmt: skip

    def __post_init__(self) -> None:
        self._check_directions()
        self._check_frequencies_and_q()

    def _check_directions(self) -> None:
        if (self.azimuth_deg is None) != (self.sigma_deg is None):
            raise ConfigError("azimuth_deg/sigma_deg", (self.azimuth_deg, self.sigma_deg),
                              "both or neither")  # fmt: skip
        if self.azimuth_deg is None:
            return
        az, sa = tuple(map(float, self.azimuth_deg)), tuple(map(float, self.sigma_deg or ()))
        if len(az) != len(self.freq_hz) or len(sa) != len(az):
            raise ConfigError("azimuth_deg/sigma_deg", (az, sa),
                              f"{len(self.freq_hz)} of each, in the order of freq_hz")  # fmt: skip
        if not all(math.isfinite(a) for a in az) or not all(0 < x <= 90 for x in sa):
            raise ConfigError("azimuth_deg/sigma_deg", (az, sa),
                              "finite azimuths [deg] with sigma 0-90 deg")  # fmt: skip
        order = np.argsort(np.asarray(self.freq_hz, dtype=float))
        object.__setattr__(self, "azimuth_deg", tuple(az[i] % 180.0 for i in order))
        object.__setattr__(self, "sigma_deg", tuple(sa[i] for i in order))

    def _check_frequencies_and_q(self) -> None:
        f, s = tuple(map(float, self.freq_hz)), tuple(map(float, self.sigma_hz))
        if not 1 <= len(f) <= 2 or len(s) != len(f):
            raise ConfigError("freq_hz/sigma_hz", (f, s), "one or two of each")
        if not all(math.isfinite(x) and x > 0 for x in f + s):
            raise ConfigError("freq_hz/sigma_hz", (f, s), "finite and > 0")
        order = np.argsort(f)
        object.__setattr__(self, "freq_hz", tuple(f[i] for i in order))
        object.__setattr__(self, "sigma_hz", tuple(s[i] for i in order))
        if self.q is None:
            return
        q = tuple(map(float, self.q))
        sq = tuple(map(float, self.sigma_q if self.sigma_q is not None else ()))
        if len(q) != len(f) or len(sq) != len(f):
            raise ConfigError("q/sigma_q", (q, sq), f"{len(f)} of each, NaN where missing")
        for x, sx in zip(q, sq, strict=True):
            if math.isnan(x):
                continue
            if not (math.isfinite(x) and x > 0 and math.isfinite(sx) and sx > 0):
                raise ConfigError("q/sigma_q", (x, sx), "Q > 0 with sigma > 0, or NaN")
        object.__setattr__(self, "q", tuple(q[i] for i in order))
        object.__setattr__(self, "sigma_q", tuple(sq[i] for i in order))


def directions_used(data: JointData, priors: GroundPriors) -> tuple[bool, list[str]]:
    """Whether the data's directions enter the misfit (given, and the priors' feet can
    differ: :func:`~seislvl.ground.ground_priors.feet_can_differ`), and the flag when given
    but not used."""
    use = data.azimuth_deg is not None and feet_can_differ(priors)
    if data.azimuth_deg is not None and not use:
        return False, ["directions not used: with the feet alike the model's horizontal pair "
                       "is degenerate and has no direction (Sect. 5.1)"]  # fmt: skip
    return use, []


def joint_chi2(f: NDArray, q: NDArray | None, data: JointData,
               az: NDArray | None = None) -> NDArray[np.float64]:  # fmt: skip
    """(n,) misfit of the model's two resonances (frequencies ``f`` (n, 2), their Q and
    azimuths) against the data, as a chi2: ``-2 ln`` of the likelihood up to a constant.

    Which measured resonance is which mode is not known: the likelihood is the mean over
    the assignments of the data to the two modes (both orders for two data, either mode for
    one), each the Gaussian of Eq. 18 extended to the Q and directions given.  Where the
    pair is split by many sigma only the sorted order counts and this is Eq. 18's chi2 plus
    ``2 ln 2``; where the modes are closer than the noise (the feet alike: a degenerate pair)
    sorting both sides would pair each datum with the wrong order statistic, and the mean
    does not."""
    k = len(data.freq_hz)
    orders = ((0, 1), (1, 0)) if k == 2 else ((0,), (1,))
    parts = []
    for order in orders:
        cols = list(order)
        chi = (((f[:, cols] - np.array(data.freq_hz)) / np.array(data.sigma_hz)) ** 2).sum(1)
        if az is not None and data.azimuth_deg is not None:
            diff = (az[:, cols] - np.array(data.azimuth_deg) + 90.0) % 180.0 - 90.0
            chi = chi + ((diff / np.array(data.sigma_deg)) ** 2).sum(axis=1)
        if q is not None and data.q is not None:
            dq, sq = np.array(data.q), np.array(data.sigma_q)
            given = ~np.isnan(dq)
            if given.any():
                model_q = q[:, cols][:, given]
                chi = chi + (((model_q - dq[given]) / sq[given]) ** 2).sum(axis=1)
        parts.append(chi)
    both = np.stack(parts)
    low = np.min(both, axis=0)
    with np.errstate(invalid="ignore"):
        mixed = low - 2 * np.log(0.5 * np.exp(-(both - low) / 2).sum(axis=0))
    return np.where(np.isposinf(low), np.inf, mixed)  # no assignment fits: no weight

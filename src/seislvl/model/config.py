"""Physical configuration of the SEIS leveling system (LVL).

One frozen dataclass, :class:`LVLConfig`, holds every number the 21-degree-of-freedom model of
Sect. 4.1 of Fayon et al. (2018) needs, in SI units.  Variants are made with
:func:`dataclasses.replace` (or :func:`with_fields`, which also accepts field names given as
strings, as on the command line); TOML files round-trip exactly (:func:`save_config`,
:func:`load_config`).

The defaults and the leg-length laws come from Table 2 (:mod:`seislvl.model.table2`); the leg
axes stand on a circle of radius 0.125 m (the ring's 25 cm diameter, Table 1's tilts:
:mod:`seislvl.model.geometry`).  Building a configuration lays out its bodies once
(:func:`lvl_bodies`, Eqs. 11-13): a platform whose inertia is not positive definite is refused.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import numbers
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import tomli_w

from seislvl.errors import ConfigError, DataError
from seislvl.io_safe import atomic_write_text, check_input_file
from seislvl.model.bodies import LVLBodies, bodies_from_key
from seislvl.model.table2 import (
    LEG_LENGTH_MIN_M,
    TABLE2_INERTIA_KG_M2,
    TABLE2_KV_P_N_M,
    TABLE2_TOTAL_MASS_KG,
    check_leg_length,
    kh_p_from_length,
    leg_mass_from_length,
)

__all__ = [
    "FIELD_NAMES",
    "Q_MIN",
    "STIFFNESS_MAX",
    "LVLConfig",
    "config_from_dict",
    "config_to_dict",
    "load_config",
    "lvl_bodies",
    "parse_field_value",
    "save_config",
    "with_fields",
]

#: Largest finite stiffness accepted [N/m for kv/kh, N m/rad for kr_p and c_g]; stiffer links
#: are ``math.inf`` (rigid, eliminated exactly).  Up to 1e12 the eigenfrequencies are within
#: 0.1 % of the rigid limit; above about 1e13 the stiffness matrix spans more than the ~16
#: digits of double precision against the masses, and the low modes are lost.
STIFFNESS_MAX = 1e12
#: Smallest quality factor: below 1 the ground's loss (1/Q) exceeds its elastic force, outside
#: the small-damping reading of Sect. 4.1.
Q_MIN = 1.0

_PER_FOOT = ("kv_g", "kh_g", "c_g")
_PER_LEG_OPTIONAL = ("leg_masses_kg", "kh_p")
_TRIPLES = ("leg_lengths_m", "kv_p", "kr_p", *_PER_FOOT, *_PER_LEG_OPTIONAL)


def _is_number(item: Any) -> bool:
    """A real number, not text and not a boolean (``true`` in TOML is no number)."""
    return isinstance(item, numbers.Real) and not isinstance(item, bool | np.bool_)


def _as_float(name: str, item: Any, whole: Any, allowed: str = "a number") -> float:
    if not _is_number(item):
        raise ConfigError(name, whole, f"{allowed} (not text or true/false)")
    if isinstance(item, numbers.Integral) and abs(item) > 2**1023:  # TOML allows huge ones
        raise ConfigError(name, whole, f"{allowed} within double precision")
    return float(item)


def _triple(name: str, value: Any) -> tuple[float, float, float]:
    allowed = "a number or a sequence of three numbers (one per leg)"
    if isinstance(value, str | bytes):
        raise ConfigError(name, value, allowed)
    if isinstance(value, Sequence | np.ndarray):
        items = value.ravel().tolist() if isinstance(value, np.ndarray) else list(value)
        if len(items) != 3:
            raise ConfigError(name, value, allowed)
    else:
        items = [value] * 3
    out = [_as_float(name, item, value, allowed) for item in items]
    return (out[0], out[1], out[2])


#: Physical ranges [kg, m]: wide enough for any seismometer on any stand, narrow enough for
#: double precision; checked before the numerics, so that the message names the field.
_RANGES = {"total_mass_kg": (1e-3, 1e4), "leg_circle_radius_m": (1e-3, 10.0)}
_RANGES["leg_masses_kg"] = (1e-9, 1e3)


def _check_positive(name: str, value: float, *, allow_inf: bool = False) -> None:
    lo, hi = _RANGES.get(name.split("[")[0], (0.0, math.inf))
    if not (lo <= value <= hi and value > 0) or not (math.isfinite(value) or allow_inf):
        rng = "> 0 (math.inf allowed)" if allow_inf else "> 0 and finite"
        raise ConfigError(name, value, rng if hi == math.inf else f"{lo:g} to {hi:g}")


def _check_stiffness(name: str, value: float) -> None:
    if not (0 <= value <= STIFFNESS_MAX or value == math.inf):  # also rejects NaN
        raise ConfigError(
            name, value, f"0 to {STIFFNESS_MAX:g}, or inf (math.inf) for a rigid link"
        )


@dataclass(frozen=True)
class LVLConfig:
    """A configuration of the LVL tripod and its ground coupling (Table 2 of the paper).

    Per-leg quantities accept one number (the same for all legs) or three (legs 1, 2, 3) and
    are stored as 3-tuples.  Stiffnesses may be ``0`` (no link), up to :data:`STIFFNESS_MAX`
    (1e12 N/m or N m/rad, where the eigen-solver still resolves the low modes), or
    ``math.inf`` (a rigid link: :func:`seislvl.model.matrices.constraint_matrix`).  Text and
    booleans are refused, not converted.

    The defaults are the paper's baseline: the LVL flight model with all legs fully retracted
    and the ground parameters fitted in Fig. 13 (Table 1, first row).

    Parameters
    ----------
    total_mass_kg : float
        Total mass of the assembly, platform plus legs [kg] (Table 2: 9.082 kg), 1e-3-1e4 kg.
    total_inertia_kg_m2 : sequence of sequence of float, shape (3, 3)
        Total inertia matrix about the assembly centre of gravity, 3 x 3, symmetric positive
        definite [kg m^2] (Table 2).
    leg_lengths_m : float or sequence of float
        Leg lengths from the foot tip to the attachment point on the ring (as Table 1 defines
        them) [m], 0.0755-0.1345 m.  Default 75.5 mm for all legs (fully retracted, Table 1 row 1).
    leg_circle_radius_m : float
        Radius of the circle of the leg axes [m], 1e-3-10 m; 0.125 m: the ring's 25 cm diameter.
    cg_height_m : float
        Height of the assembly CoG above the plane of the leg attachments (where the
        platform-leg springs act) [m].  Not in the paper.  Default 0, argued from the paper's
        statements rather than from a frequency: in this model the height
        couples the platform's horizontal translation to its rocking, and only through that
        coupling does ``kv_g`` reach the horizontal modes.  The paper finds that "if k_v^g
        increases by six orders of magnitude, neither of the horizontal resonance frequencies
        are impacted" (Sect. 5.1, Fig. 16), that ``kv_g`` "can be selected arbitrarily"
        (Sect. 4.1), and draws smooth Fig. 16 curves; its trade-off curve (Eq. 19) is the
        series law of a leg that does not rock.  All of these hold at 0 (``kv_g`` over
        1e5-1e11 N/m moves the Fig. 13 pair by <= 0.1 %) and fail at a few centimetres (1 cm:
        3-4 %, 3 cm: 14-16 %, with veering between translation and rocking).  Eq. 3 writes the
        spring ends relative to the platform's centre of mass and the paper gives no offset, so
        0 is also the plain reading of its equations.  The dependence of every Table 1 row on
        this field is in the report (``seislvl reproduce``, "Centre-of-gravity height").
    leg_tube_radius_m : float
        Radius of a leg as a solid cylinder, for its inertia (Eq. 13) [m].  Not in the paper;
        0.01 m (the foot cone is 10 mm wide, Sect. 2); the light legs make it matter little.
    leg_masses_kg : float or sequence of float or None
        Leg masses [kg], 1e-9-1e3 kg; ``None`` (default): the length law of Table 2.
    kv_p : float or sequence of float
        Platform-leg vertical spring constant [N/m] (Table 2: 3.3e6 N/m).
    kh_p : float or sequence of float or None
        Platform-leg horizontal spring constant [N/m]; ``None`` (default) derives it from the leg
        lengths with :func:`~seislvl.model.table2.kh_p_from_length` (Table 2 range).
    kr_p : float or sequence of float
        Platform-leg tilt stiffness [N m/rad], resisting the relative rotation of a leg and the
        platform about horizontal axes.  Default 0, the paper's model: Eqs. 7-9 join each leg
        to the platform by one point spring at the top of the leg, which transmits no moment,
        so without ground a leg swings freely about its top (six zero-frequency mechanisms on
        top of the six rigid-body modes).  The real legs are screwed to the ring at two places
        (Sect. 2), which resists that rotation; a positive value models it.
    kv_g : float or sequence of float
        Foot-ground vertical spring constant [N/m].  The paper fits no value for Figs. 13-15
        ("values for k_h^p and k_v^g can be selected arbitrarily", Sect. 4.1).  Default 1e6 N/m,
        the value the paper uses in its validation (Fig. 10, step b) and in the Fig. 12 caption;
        the sand and Mars presets use the 5.5e5 N/m measured for one SEIS foot in simulant
        (Fig. 20).  With ``cg_height_m`` = 0 the horizontal frequencies do not depend on it
        (< 0.1 %); it sets the rocking and vertical modes, which at 1e6 N/m lie below 50 Hz (the
        paper's "only two modes below 50 Hz", Sect. 5.1, then does not hold; see the README).
    kh_g : float or sequence of float
        Foot-ground horizontal spring constant [N/m] (Fig. 13 fit: 3.15e5).
    c_g : float or sequence of float
        Ground torque on each leg for tilts perpendicular to the vertical [N m/rad] (Eq. 10;
        Fig. 13 fit: 3.7e4).
    q : float
        Attenuation quality factor of the ground's elastic forces (Sect. 4.1; Fig. 13 fit: 33).
        It does not change eigenfrequencies; transfer functions scale the ground stiffnesses by
        (1 + i/Q).  At least :data:`Q_MIN` (1); ``math.inf`` means no attenuation.

    Raises
    ------
    ConfigError
        For any value out of its range, and when the platform's inertia (total inertia less the
        legs', Eq. 11) or mass is not positive.

    Notes
    -----
    Sect. 4.1 (Eqs. 1-13): 21 degrees of freedom, six for the platform and five per leg.

    References
    ----------
    .. [1] Fayon, L. et al. (2018). A numerical model of the SEIS leveling system transfer
       matrix and resonances. Space Sci. Rev. 214:119.

    Examples
    --------
    >>> from seislvl import LVLConfig  # Table 1 row 2 on the ground of Fig. 12
    >>> config = LVLConfig(leg_lengths_m=(0.0755, 0.1257, 0.1257), kh_g=3.0e5, c_g=5.73e3)
    >>> [round(k) for k in config.effective_kh_p]  # kh_p by the Table 2 length law [N/m]
    [1250000, 526780, 526780]
    >>> LVLConfig(q=0.5)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    seislvl.errors.ConfigError: q: invalid value 0.5; allowed: >= 1, or inf (math.inf) for no...
    """

    total_mass_kg: float = TABLE2_TOTAL_MASS_KG
    total_inertia_kg_m2: tuple[tuple[float, float, float], ...] = TABLE2_INERTIA_KG_M2
    leg_lengths_m: tuple[float, float, float] = (LEG_LENGTH_MIN_M,) * 3
    leg_circle_radius_m: float = 0.125
    cg_height_m: float = 0.0
    leg_tube_radius_m: float = 0.01
    leg_masses_kg: tuple[float, float, float] | None = None
    kv_p: tuple[float, float, float] = (TABLE2_KV_P_N_M,) * 3
    kh_p: tuple[float, float, float] | None = None
    kr_p: tuple[float, float, float] = (0.0,) * 3
    kv_g: tuple[float, float, float] = (1.0e6,) * 3
    kh_g: tuple[float, float, float] = (3.15e5,) * 3
    c_g: tuple[float, float, float] = (3.7e4,) * 3
    q: float = 33.0

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        for name in _TRIPLES:
            value = getattr(self, name)
            if value is None and name in _PER_LEG_OPTIONAL:
                continue
            set_(self, name, _triple(name, value))
        for name in (
            "total_mass_kg",
            "leg_circle_radius_m",
            "cg_height_m",
            "leg_tube_radius_m",
            "q",
        ):
            value = getattr(self, name)
            set_(self, name, _as_float(name, value, value))
        _check_positive("total_mass_kg", self.total_mass_kg)
        _check_positive("leg_circle_radius_m", self.leg_circle_radius_m)
        if not (math.isfinite(self.cg_height_m) and abs(self.cg_height_m) <= 0.5):
            raise ConfigError("cg_height_m", self.cg_height_m, "finite, -0.5 to 0.5 m")
        if not (0 < self.leg_tube_radius_m < self.leg_circle_radius_m):
            raise ConfigError(
                "leg_tube_radius_m",
                self.leg_tube_radius_m,
                f"> 0 and < leg_circle_radius_m = {self.leg_circle_radius_m} m",
            )
        if not (Q_MIN <= self.q < math.inf or self.q == math.inf):
            raise ConfigError("q", self.q, f">= {Q_MIN:g}, or inf (math.inf) for no attenuation")
        for i, length in enumerate(self.leg_lengths_m):
            check_leg_length(length, f"leg_lengths_m[{i}]")
        if self.leg_masses_kg is not None:
            for i, mass in enumerate(self.leg_masses_kg):
                _check_positive(f"leg_masses_kg[{i}]", mass)
        for name in ("kv_p", "kh_p", "kr_p", *_PER_FOOT):
            values = getattr(self, name)
            if values is None:
                continue
            for i, value in enumerate(values):
                _check_stiffness(f"{name}[{i}]", value)
        set_(self, "total_inertia_kg_m2", _check_inertia(self.total_inertia_kg_m2))
        if self.leg_masses_kg is None:
            masses = tuple(leg_mass_from_length(length) for length in self.leg_lengths_m)
        else:
            masses = self.leg_masses_kg
        if self.kh_p is None:
            kh_p = tuple(kh_p_from_length(length) for length in self.leg_lengths_m)
        else:
            kh_p = self.kh_p
        set_(self, "_derived", (masses, kh_p))
        legs_mass = sum(masses)
        if legs_mass >= self.total_mass_kg:
            raise ConfigError(
                "total_mass_kg/leg_masses_kg",
                (self.total_mass_kg, tuple(masses)),
                "legs lighter in total than the whole assembly (the platform mass "
                f"total_mass_kg - sum(leg_masses_kg) = {self.total_mass_kg - legs_mass:.4g} kg "
                "must be positive)",
            )
        # Platform inertia (Eq. 11) must be positive definite (computed once, cached).
        bodies_from_key(self.geometry_key)

    @property
    def effective_leg_masses_kg(self) -> tuple[float, float, float]:
        """Leg masses in use: ``leg_masses_kg`` or the length law (Table 2 range) [kg]."""
        return self._derived[0]

    @property
    def effective_kh_p(self) -> tuple[float, float, float]:
        """Platform-leg horizontal stiffnesses in use: ``kh_p`` or the length law [N/m]."""
        return self._derived[1]

    @property
    def geometry_key(self) -> tuple:
        """The fields that fix the bodies and spring points (not the stiffnesses)."""
        return (
            self.total_mass_kg,
            self.total_inertia_kg_m2,
            self.leg_lengths_m,
            self.leg_circle_radius_m,
            self.cg_height_m,
            self.leg_tube_radius_m,
            self.effective_leg_masses_kg,
        )

    @property
    def inertia_matrix(self) -> np.ndarray:
        """Total inertia as a (3, 3) array [kg m^2]."""
        return np.array(self.total_inertia_kg_m2, dtype=float)


def _check_inertia(value: Any) -> tuple[tuple[float, float, float], ...]:
    try:
        return _check_inertia_cached(value)
    except TypeError:  # unhashable (lists, arrays)
        return _check_inertia_cached.__wrapped__(value)


@functools.lru_cache(maxsize=256)
def _check_inertia_cached(value: Any) -> tuple[tuple[float, float, float], ...]:
    name = "total_inertia_kg_m2"
    if not _all_numbers(value):
        raise ConfigError(name, value, "a 3 x 3 matrix of numbers (not text or true/false)")
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ConfigError(name, value, "a 3 x 3 matrix of numbers") from None
    if arr.shape != (3, 3) or not np.all(np.isfinite(arr)):
        raise ConfigError(name, value, "a finite 3 x 3 matrix")
    scale = float(np.abs(arr).max()) or 1.0
    if float(np.abs(arr - arr.T).max()) > 1e-12 * scale:
        raise ConfigError(name, value, "a symmetric matrix")
    try:
        np.linalg.cholesky(arr)
    except np.linalg.LinAlgError:
        raise ConfigError(name, value, "a positive definite matrix") from None
    return tuple(tuple(float(x) for x in row) for row in arr)


def _all_numbers(value: Any) -> bool:
    if isinstance(value, np.ndarray):
        return value.dtype.kind in "fiu"
    if isinstance(value, Sequence) and not isinstance(value, str | bytes):
        return all(_all_numbers(v) for v in value)
    return _is_number(value)


#: Names of the fields of :class:`LVLConfig` (as the command line's ``--set`` and TOML take them).
FIELD_NAMES: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(LVLConfig) if f.init)


def parse_field_value(name: str, text: str) -> Any:
    """Parse a command-line value for field ``name`` (``"1e5"`` or ``"1e5,2e5,3e5"``).

    Raises
    ------
    ConfigError
        For an unknown field or an unparsable number.
    """
    if name not in FIELD_NAMES:
        raise ConfigError(name, text, f"one of the fields {', '.join(FIELD_NAMES)}")
    parts = [p.strip() for p in text.split(",")]
    try:
        numbers = [float(p) for p in parts]
    except ValueError:
        raise ConfigError(name, text, "a number or comma-separated numbers") from None
    if name == "total_inertia_kg_m2":
        if len(numbers) != 9:
            raise ConfigError(name, text, "nine comma-separated numbers (row by row)")
        return tuple(tuple(numbers[3 * i : 3 * i + 3]) for i in range(3))
    return numbers[0] if len(numbers) == 1 else tuple(numbers)


def with_fields(config: LVLConfig, **changes: Any) -> LVLConfig:
    """Return a copy of ``config`` with fields replaced (names checked).

    Raises
    ------
    ConfigError
        For an unknown field name or an invalid value.
    """
    for name in changes:
        if name not in FIELD_NAMES:
            raise ConfigError(name, changes[name], f"one of the fields {', '.join(FIELD_NAMES)}")
    return dataclasses.replace(config, **changes)


def config_to_dict(config: LVLConfig) -> dict[str, Any]:
    """Plain-data view of a configuration (lists for tuples; ``None`` fields left out)."""
    out: dict[str, Any] = {}
    for name in FIELD_NAMES:
        value = getattr(config, name)
        if value is None:
            continue
        if name == "total_inertia_kg_m2":
            value = [list(row) for row in value]
        elif isinstance(value, tuple):
            value = list(value)
        out[name] = value
    return out


def config_from_dict(data: Mapping[str, Any]) -> LVLConfig:
    """Build a configuration from plain data; unknown keys raise.

    Raises
    ------
    ConfigError
        For an unknown field or an invalid value.
    """
    for key in data:
        if key not in FIELD_NAMES:
            raise ConfigError(str(key), data[key], f"one of the fields {', '.join(FIELD_NAMES)}")
    return LVLConfig(**dict(data))


def save_config(config: LVLConfig, path: str | Path) -> None:
    """Write a configuration as TOML (exact round trip with :func:`load_config`).

    The file is written under a temporary name and renamed into place
    (:func:`seislvl.io_safe.atomic_write_text`).
    """
    atomic_write_text(path, tomli_w.dumps(config_to_dict(config)), "config file")


def load_config(path: str | Path) -> LVLConfig:
    """Read a TOML configuration written by :func:`save_config` or by hand.

    Parameters
    ----------
    path : str or pathlib.Path
        The file; its keys are fields of :class:`LVLConfig`, in its SI units (Table 2).

    Returns
    -------
    LVLConfig
        The configuration, checked as at construction.

    Raises
    ------
    ConfigError
        For a file that is not valid TOML, unknown fields or invalid values (each naming the
        field).  Values must have their TOML types: ``q = "33"``, ``q = true`` or ``kh_g =
        [true, true, true]`` are refused, not converted.
    DataError
        For a file that cannot be read or is not UTF-8 text.

    References
    ----------
    .. [1] Fayon, L. et al. (2018). A numerical model of the SEIS leveling system transfer
       matrix and resonances. Space Sci. Rev. 214:119.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from seislvl import load_config, preset_config, save_config
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "fig14.toml"
    >>> save_config(preset_config("fig14"), path)
    >>> load_config(path) == preset_config("fig14")
    True
    """
    try:
        data = tomllib.loads(check_input_file(path, "config file").read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError("config file", str(path), f"valid TOML ({exc})") from None
    except UnicodeDecodeError as exc:
        raise DataError(
            "config file", str(path), f"UTF-8 text ({exc.reason} at byte {exc.start})"
        ) from None
    except OSError as exc:
        raise DataError("config file", str(path), f"a readable file ({exc.strerror})") from None
    return config_from_dict(data)


def lvl_bodies(config: LVLConfig) -> LVLBodies:
    """Lay out the platform and legs of ``config`` (cached by geometry, Eqs. 11-13).

    Parameters
    ----------
    config
        The LVL configuration.

    Returns
    -------
    LVLBodies
        See :func:`seislvl.model.bodies.bodies_from_key`.
    """
    return bodies_from_key(config.geometry_key)

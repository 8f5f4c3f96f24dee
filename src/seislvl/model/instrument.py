"""An instrument described as rigid bodies joined by springs: the data of the general
assembler (:mod:`seislvl.model.assembly`), with its TOML round trip.

The paper's model (Sect. 4.1) is one such description: the platform and three legs, the
legs hung from the ring by point springs (Eqs. 7-9) and standing on the ground by point
springs and a ground torque (Eqs. 5, 10).  Written this way, any seismometer that stands on
feet (a geophone's spiked base plate, a field tripod, a lander on its footpads, a mass on a
bracket such as the LVL's Load Shunt Assembly) is a list of:

* :class:`Body`: a rigid body with its mass, centre of gravity, inertia tensor about it (in
  the instrument's frame) and the degrees of freedom it keeps (the LVL's legs have no
  rotation about their axis: ``rz`` is left out);
* :class:`PointLink`: a zero-length spring at a point, between two bodies or a body and the
  ground (``"ground"``): stiffness ``k_h`` across the unit axis ``n`` and ``k_v`` along it,
  ``1/2 d^T (k_h (I - n n^T) + k_v n n^T) d`` with ``d`` the relative displacement of the
  point (Eq. 5's form);
* :class:`TiltLink`: a rotational spring on the relative rotation about x and y (the LVL's
  ground torque ``C_g``, Eq. 10, and the platform-leg ``kr_p``), optionally about z;
* optionally a :class:`Foot`: the shape of its feet where it stands on a physical ground.

An infinite stiffness is a rigid link (a constraint); a zero one is no link.  Positions are
in the instrument's frame, metres, z up.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import tomli_w

from seislvl.errors import ConfigError, DataError
from seislvl.io_safe import atomic_write_text, check_input_file

__all__ = [
    "DOFS",
    "GROUND",
    "Body",
    "Foot",
    "Instrument",
    "PointLink",
    "TiltLink",
    "instrument_from_dict",
    "instrument_to_dict",
    "load_instrument",
    "save_instrument",
]

#: The degrees of freedom a body may keep, about its centre of gravity.
DOFS = ("ux", "uy", "uz", "rx", "ry", "rz")
#: The name of the ground (fixed, no degrees of freedom) in links.
GROUND = "ground"


def _vector(name: str, value: Any, n: int = 3) -> tuple[float, ...]:
    if isinstance(value, str | bytes) or any(isinstance(x, bool) for x in _iter(value)):
        raise ConfigError(name, value, f"{n} finite numbers")
    try:
        out = tuple(float(x) for x in value)
    except (TypeError, ValueError, OverflowError):
        raise ConfigError(name, value, f"{n} finite numbers") from None
    if len(out) != n or not all(math.isfinite(x) for x in out):
        raise ConfigError(name, value, f"{n} finite numbers")
    return out


def _iter(value: Any) -> tuple[Any, ...]:
    try:
        return tuple(value)
    except TypeError:
        return ()


def _finite_float(value: Any) -> float | None:
    """``value`` as a float, or None for what is not a (non-boolean) real number."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    try:
        return float(value)
    except OverflowError:
        return math.inf


def _stiffness(name: str, value: Any) -> float:
    x = _finite_float(value)
    if x is None or not x >= 0 or (math.isinf(x) and not (isinstance(value, float))):
        raise ConfigError(name, value, "a stiffness >= 0 (inf: rigid)")
    return x


@dataclass(frozen=True)
class Body:
    """A rigid body.

    Attributes
    ----------
    name
        Its name (unique in the instrument; not ``"ground"``).
    mass_kg
        Mass, > 0.
    cg_m
        Centre of gravity (3,) [m].
    inertia_kg_m2
        Inertia tensor about the centre of gravity, in the instrument's frame (3 x 3, row
        by row, symmetric positive definite where rotations are kept) [kg m^2].
    dofs
        The degrees of freedom it keeps, in :data:`DOFS` order.
    """

    name: str
    mass_kg: float
    cg_m: tuple[float, float, float]
    inertia_kg_m2: tuple[tuple[float, float, float], ...] = ((0.0,) * 3,) * 3
    dofs: tuple[str, ...] = DOFS

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name or self.name == GROUND:
            raise ConfigError("body.name", self.name, f"a name other than {GROUND!r}")
        mass = _finite_float(self.mass_kg)
        if mass is None or not (mass > 0 and math.isfinite(mass)):
            raise ConfigError(f"{self.name}.mass_kg", self.mass_kg, "a finite mass > 0 kg")
        object.__setattr__(self, "mass_kg", mass)
        object.__setattr__(self, "cg_m", _vector(f"{self.name}.cg_m", self.cg_m))
        try:
            rows = tuple(_vector(f"{self.name}.inertia_kg_m2", r) for r in self.inertia_kg_m2)
        except TypeError:
            rows = ()
        if len(rows) != 3:
            raise ConfigError(f"{self.name}.inertia_kg_m2", self.inertia_kg_m2,
                              "3 rows of 3 numbers")  # fmt: skip
        object.__setattr__(self, "inertia_kg_m2", rows)
        dofs = _iter(self.dofs) if not isinstance(self.dofs, str) else ()
        if (not dofs or not all(isinstance(d, str) for d in dofs) or len(set(dofs)) != len(dofs)
                or any(d not in DOFS for d in dofs)):  # fmt: skip
            raise ConfigError(f"{self.name}.dofs", self.dofs, f"distinct names of {DOFS}")
        object.__setattr__(self, "dofs", tuple(d for d in DOFS if d in dofs))
        j = np.array(rows)
        rot = [k for k, d in enumerate(("rx", "ry", "rz")) if d in dofs]
        sub = j[np.ix_(rot, rot)]
        if not np.all(np.abs(j - j.T) <= 1e-12 * np.max(np.abs(j))) or (
            rot and not np.all(np.linalg.eigvalsh(sub) > 0)
        ):
            raise ConfigError(f"{self.name}.inertia_kg_m2", rows, "symmetric, positive "
                              "definite over the rotations the body keeps")  # fmt: skip


@dataclass(frozen=True)
class PointLink:
    """A zero-length spring at ``point_m`` between bodies ``a`` and ``b`` (either may be
    ``"ground"``, not both): ``k_h`` across the unit ``axis`` and ``k_v`` along it [N/m].

    Attributes
    ----------
    name
        Its name (for the link's rows and messages).
    a, b
        The two bodies (``b``'s displacement less ``a``'s).
    point_m
        Where the spring acts (3,) [m].
    k_h, k_v
        Stiffness across and along ``axis``; ``inf`` for a rigid link, 0 for none.
    axis
        Unit vector of the spring's own axis (default vertical).
    ground_loss
        The spring carries the ground's loss (a foot's link; Sect. 4.1's ``(1 + i/Q)``).
    """

    name: str
    a: str
    b: str
    point_m: tuple[float, float, float]
    k_h: float
    k_v: float
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    ground_loss: bool = False

    def __post_init__(self) -> None:
        _check_ends(self.name, self.a, self.b)
        object.__setattr__(self, "point_m", _vector(f"{self.name}.point_m", self.point_m))
        object.__setattr__(self, "k_h", _stiffness(f"{self.name}.k_h", self.k_h))
        object.__setattr__(self, "k_v", _stiffness(f"{self.name}.k_v", self.k_v))
        n = np.array(_vector(f"{self.name}.axis", self.axis))
        if not abs(float(np.linalg.norm(n)) - 1.0) < 1e-9:
            raise ConfigError(f"{self.name}.axis", self.axis, "a unit vector")
        object.__setattr__(self, "axis", tuple(float(x) for x in n))
        _check_loss(self.name, self.ground_loss)


@dataclass(frozen=True)
class TiltLink:
    """A rotational spring on the relative rotation of ``b`` against ``a`` about x, y (and
    z) [N m/rad]: the LVL's ground torque (Eq. 10) and platform-leg ``kr_p``.

    Attributes
    ----------
    name, a, b, ground_loss
        As for :class:`PointLink`.
    k_rx, k_ry, k_rz
        Stiffness about each axis; ``inf`` rigid, 0 none.
    """

    name: str
    a: str
    b: str
    k_rx: float
    k_ry: float
    k_rz: float = 0.0
    ground_loss: bool = False

    def __post_init__(self) -> None:
        _check_ends(self.name, self.a, self.b)
        for axis in ("k_rx", "k_ry", "k_rz"):
            object.__setattr__(self, axis, _stiffness(f"{self.name}.{axis}", getattr(self, axis)))
        _check_loss(self.name, self.ground_loss)


def _check_loss(name: str, value: Any) -> None:
    if not isinstance(value, bool):
        raise ConfigError(f"{name}.ground_loss", value, "true or false")


def _check_ends(name: str, a: str, b: str) -> None:
    if not isinstance(name, str) or not name:
        raise ConfigError("link.name", name, "a name")
    if not (isinstance(a, str) and isinstance(b, str)) or a == b:
        raise ConfigError(f"{name}.a/b", (a, b), "two different bodies (or one and 'ground')")


@dataclass(frozen=True)
class Foot:
    """The shape of an instrument's feet where it stands on a physical ground (the foot of
    :class:`seislvl.ground.foundation.FootGeometry`, which checks it when it is used): a
    disk of ``radius_m``, sunk ``embedment_m``, with a cone of ``cone_length_m`` and
    ``cone_diameter_m`` under it (0 and 0: none) [m]."""

    radius_m: float
    embedment_m: float = 0.0
    cone_length_m: float = 0.0
    cone_diameter_m: float = 0.0

    def __post_init__(self) -> None:
        for name in ("radius_m", "embedment_m", "cone_length_m", "cone_diameter_m"):
            x = _finite_float(getattr(self, name))
            if x is None or x < 0 or (name == "radius_m" and x == 0):
                why = "a finite length [m], > 0 for the radius, >= 0 otherwise"
                raise ConfigError(f"foot.{name}", getattr(self, name), why)
            object.__setattr__(self, name, x)


@dataclass(frozen=True)
class Instrument:
    """Bodies and the links between them.

    Attributes
    ----------
    bodies
        The bodies, in the order of the degrees of freedom.
    links
        :class:`PointLink` and :class:`TiltLink` entries.
    name, source
        How to name it and where its numbers come from.
    foot
        The shape of its feet on a physical ground (:class:`Foot`), or None: the ground's
        own foot is used.
    """

    bodies: tuple[Body, ...]
    links: tuple[PointLink | TiltLink, ...]
    name: str = "instrument"
    source: str = ""
    foot: Foot | None = None

    def __post_init__(self) -> None:
        if self.foot is not None and not isinstance(self.foot, Foot):
            raise ConfigError("foot", self.foot, "a Foot (or none)")
        object.__setattr__(self, "bodies", tuple(self.bodies))
        object.__setattr__(self, "links", tuple(self.links))
        names = [b.name for b in self.bodies]
        if not names or len(set(names)) != len(names):
            raise ConfigError("bodies", names, "one or more bodies with distinct names")
        known = {*names, GROUND}
        seen = set()
        for link in self.links:
            for end in (link.a, link.b):
                if end not in known:
                    raise ConfigError(f"{link.name}.a/b", end, f"one of {sorted(known)}")
            if link.name in seen:
                raise ConfigError("links", link.name, "distinct link names")
            seen.add(link.name)

    def body(self, name: str) -> Body:
        """The body called ``name``."""
        for b in self.bodies:
            if b.name == name:
                return b
        raise ConfigError("body", name, f"one of {[b.name for b in self.bodies]}")

    @property
    def n_dof(self) -> int:
        """Number of degrees of freedom (the bodies' kept ones)."""
        return sum(len(b.dofs) for b in self.bodies)

    def dof_names(self) -> tuple[str, ...]:
        """``"body dof"`` for each degree of freedom, in matrix order."""
        return tuple(f"{b.name} {d}" for b in self.bodies for d in b.dofs)


def _plain(x: float) -> float | str:
    return "inf" if x == math.inf else x


def _number(x: Any) -> Any:
    return math.inf if x == "inf" else x


def instrument_to_dict(instrument: Instrument) -> dict[str, Any]:
    """Plain data (TOML): ``name``, ``source``, ``[[bodies]]``, ``[[links]]`` (``kind``
    ``"point"`` or ``"tilt"``; an infinite stiffness written ``"inf"``)."""
    bodies = [{"name": b.name, "mass_kg": b.mass_kg, "cg_m": list(b.cg_m),
               "inertia_kg_m2": [list(r) for r in b.inertia_kg_m2], "dofs": list(b.dofs)}
              for b in instrument.bodies]  # fmt: skip
    links = []
    for k in instrument.links:
        if isinstance(k, PointLink):
            links.append({"kind": "point", "name": k.name, "a": k.a, "b": k.b,
                          "point_m": list(k.point_m), "k_h": _plain(k.k_h),
                          "k_v": _plain(k.k_v), "axis": list(k.axis),
                          "ground_loss": k.ground_loss})  # fmt: skip
        else:
            links.append({"kind": "tilt", "name": k.name, "a": k.a, "b": k.b,
                          "k_rx": _plain(k.k_rx), "k_ry": _plain(k.k_ry),
                          "k_rz": _plain(k.k_rz), "ground_loss": k.ground_loss})  # fmt: skip
    out = {"name": instrument.name, "source": instrument.source, "bodies": bodies,
           "links": links}  # fmt: skip
    if instrument.foot is not None:
        out["foot"] = {k: getattr(instrument.foot, k) for k in _FOOT_KEYS}
    return out


_BODY_KEYS = ("name", "mass_kg", "cg_m", "inertia_kg_m2", "dofs")
_LINK_KEYS = {
    "point": ("name", "a", "b", "point_m", "k_h", "k_v", "axis", "ground_loss"),
    "tilt": ("name", "a", "b", "k_rx", "k_ry", "k_rz", "ground_loss"),
}
_LINK_REQUIRED = {"point": 6, "tilt": 5}  # the leading keys without a default
_STIFFNESS_KEYS = ("k_h", "k_v", "k_rx", "k_ry", "k_rz")
_FOOT_KEYS = ("radius_m", "embedment_m", "cone_length_m", "cone_diameter_m")


def _tables(data: dict[str, Any], key: str) -> list[dict[str, Any]]:
    value = data.get(key, [])
    if not isinstance(value, list) or not all(isinstance(t, dict) for t in value):
        raise ConfigError(key, value, f"a list of tables ([[{key}]])")
    return value


def _entry(table: dict[str, Any], keys: tuple[str, ...], required: int, where: str) -> None:
    extra = sorted(set(table) - set(keys))
    if extra:
        raise ConfigError(
            f"{where}.{extra[0]}", f"an unknown key (in {table.get('name')!r})", ", ".join(keys)
        )
    missing = [k for k in keys[:required] if k not in table]
    if missing:
        raise ConfigError(f"{where}.{missing[0]}", table.get("name"), "a value (missing)")


def instrument_from_dict(data: dict[str, Any]) -> Instrument:
    """The inverse of :func:`instrument_to_dict`.

    Raises
    ------
    ConfigError
        For a missing or unknown key, or an invalid value (naming the body or link).
    """
    if not isinstance(data, dict):
        raise ConfigError("instrument", data, "a table")
    unknown = set(data) - {"name", "source", "bodies", "links", "foot"}
    if unknown:
        raise ConfigError(sorted(unknown)[0], "a key", "name, source, bodies, links, foot")
    foot = data.get("foot")
    if foot is not None:
        if not isinstance(foot, dict):
            raise ConfigError("foot", foot, "a table ([foot])")
        _entry(foot, _FOOT_KEYS, 1, "foot")
        foot = Foot(**foot)
    bodies = []
    for entry in _tables(data, "bodies"):
        _entry(entry, _BODY_KEYS, 3, "bodies")
        bodies.append(Body(**entry))
    links: list[PointLink | TiltLink] = []
    for entry in _tables(data, "links"):
        entry = dict(entry)
        kind = entry.pop("kind", None)
        if kind not in _LINK_KEYS:
            raise ConfigError("links.kind", kind, "'point' or 'tilt'")
        _entry(entry, _LINK_KEYS[kind], _LINK_REQUIRED[kind], f"links.{entry.get('name')}")
        entry = {k: _number(v) if k in _STIFFNESS_KEYS else v for k, v in entry.items()}
        links.append(PointLink(**entry) if kind == "point" else TiltLink(**entry))
    return Instrument(tuple(bodies), tuple(links), str(data.get("name", "instrument")),
                      str(data.get("source", "")), foot)  # fmt: skip


def save_instrument(instrument: Instrument, path: str | Path) -> None:
    """Write ``instrument`` as TOML (exact round trip with :func:`load_instrument`)."""
    atomic_write_text(path, tomli_w.dumps(instrument_to_dict(instrument)), "instrument file")


def load_instrument(path: str | Path) -> Instrument:
    """An instrument from a TOML file (:func:`instrument_from_dict`).

    Raises
    ------
    ConfigError, DataError
        For a file that is not valid TOML or UTF-8, unreadable, or an invalid description.
    """
    try:
        text = check_input_file(path, "instrument file").read_text(encoding="utf-8")
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError("instrument file", str(path), f"valid TOML ({exc})") from None
    except UnicodeDecodeError as exc:
        raise DataError("instrument file", str(path), f"UTF-8 text ({exc.reason})") from None
    except OSError as exc:
        raise DataError("instrument file", str(path), f"a readable file ({exc.strerror})") from None
    return instrument_from_dict(data)

"""Sensor layouts as plain data and TOML files (``seislvl layout -o FILE.toml``).

Every field of every :class:`~seislvl.frequency.layout.Sensor` is written, with its source,
so that a file can be edited by hand and read back exactly; types are strict (a string or a
boolean where a number belongs is refused, naming the field).
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import tomli_w

from seislvl.errors import ConfigError, DataError
from seislvl.frequency.layout import MARS_GRAVITY_M_S2, Sensor, SensorLayout
from seislvl.io_safe import atomic_write_text, check_input_file

__all__ = ["layout_from_dict", "layout_to_dict", "load_layout", "save_layout"]


_SENSOR_FIELDS = (
    "name",
    "position_m",
    "axis",
    "inertia_ratio",
    "arm_m",
    "gain",
    "arm_direction",
    "source",
)


def layout_to_dict(layout: SensorLayout) -> dict[str, Any]:
    """Plain data for TOML: :meth:`SensorLayout.to_dict`."""
    return layout.to_dict()


def _typed(where: str, value: Any, kind: type | tuple[type, ...], allowed: str) -> Any:
    if isinstance(value, bool) and kind is not bool:
        raise ConfigError(where, value, allowed)
    if not isinstance(value, kind):
        raise ConfigError(where, value, allowed)
    return value


def _vector(where: str, value: Any) -> tuple[float, float, float]:
    if not (isinstance(value, list | tuple) and len(value) == 3):
        raise ConfigError(where, value, "three numbers")
    return tuple(float(_typed(where, x, int | float, "three numbers")) for x in value)


def layout_from_dict(data: Mapping[str, Any]) -> SensorLayout:
    """Build a layout from plain data (as :func:`layout_to_dict` writes); strict types.

    Raises
    ------
    ConfigError
        For an unknown key, a value of the wrong type or an invalid value.
    """
    for key in data:
        if key not in ("gravity_m_s2", "rotation_sensitivity", "sensor"):
            raise ConfigError(str(key), data[key], "gravity_m_s2, rotation_sensitivity, sensor")
    rows = data.get("sensor")
    if not isinstance(rows, list) or not rows:
        raise ConfigError("sensor", rows, "a list of [[sensor]] tables")
    sensors = []
    for k, row in enumerate(rows):
        if not isinstance(row, Mapping):
            raise ConfigError(f"sensor[{k}]", row, "a table")
        for key in row:
            if key not in _SENSOR_FIELDS:
                raise ConfigError(f"sensor[{k}].{key}", row[key], ", ".join(_SENSOR_FIELDS))
        for key in ("name", "position_m", "axis"):
            if key not in row:
                raise ConfigError(f"sensor[{k}].{key}", None, "present")
        where = f"sensor[{k}]"
        arm = row.get("arm_direction")
        sensors.append(
            Sensor(
                _typed(f"{where}.name", row["name"], str, "a string"),
                _vector(f"{where}.position_m", row["position_m"]),
                _vector(f"{where}.axis", row["axis"]),
                float(
                    _typed(
                        f"{where}.inertia_ratio",
                        row.get("inertia_ratio", 0.0),
                        int | float,
                        "a number >= 0",
                    )
                ),
                float(
                    _typed(f"{where}.arm_m", row.get("arm_m", 0.0), int | float, "a number >= 0")
                ),
                float(_typed(f"{where}.gain", row.get("gain", 1.0), int | float, "a number > 0")),
                None if arm is None else _vector(f"{where}.arm_direction", arm),
                _typed(f"{where}.source", row.get("source", ""), str, "a string"),
            )
        )
    return SensorLayout(
        tuple(sensors),
        float(
            _typed(
                "gravity_m_s2",
                data.get("gravity_m_s2", MARS_GRAVITY_M_S2),
                int | float,
                "a number >= 0",
            )
        ),
        _typed("rotation_sensitivity", data.get("rotation_sensitivity", True), bool, "true/false"),
    )


def save_layout(layout: SensorLayout, path: str | Path) -> None:
    """Write a layout as TOML (exact round trip with :func:`load_layout`), under a temporary
    name renamed into place (:func:`seislvl.io_safe.atomic_write_text`)."""
    atomic_write_text(path, tomli_w.dumps(layout_to_dict(layout)), "layout file")


def load_layout(path: str | Path) -> SensorLayout:
    """Read a TOML layout written by :func:`save_layout` or by hand.

    Raises
    ------
    ConfigError
        For a file that is not UTF-8 TOML, or holds an invalid layout.
    DataError
        For a file that cannot be read.
    """
    try:
        data = tomllib.loads(check_input_file(path, "layout file").read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ConfigError("layout file", str(path), f"valid UTF-8 TOML ({exc})") from None
    except OSError as exc:
        raise DataError("layout file", str(path), f"a readable file ({exc.strerror})") from None
    return layout_from_dict(data)

"""The geometry ``seislvl hp3`` writes beside its six-channel record (``hp3.json``): where the
source and the feet were, for the analysis of that record."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from seislvl.errors import DataError

__all__ = ["RecordGeometry", "record_geometry"]


@dataclass(frozen=True)
class RecordGeometry:
    """The source and the feet of a six-channel record, from its ``hp3.json``.

    Attributes
    ----------
    path
        The ``hp3.json`` read.
    source_xy_m
        (2,) source position in the LVL frame [m].
    feet_xy_m
        (3, 2) foot positions [m].
    """

    path: Path
    source_xy_m: NDArray[np.float64]
    feet_xy_m: NDArray[np.float64]

    @property
    def source_azimuth_deg(self) -> float:
        """Azimuth of the source from +X, anticlockwise [deg] (rounded to 1e-9 deg)."""
        x, y = self.source_xy_m
        return round(math.degrees(math.atan2(float(y), float(x))), 9)


def record_geometry(record_path: str | Path) -> RecordGeometry | None:
    """The ``hp3.json`` beside a record file, or None when there is none.

    Parameters
    ----------
    record_path
        The six-channel MiniSEED file.

    Returns
    -------
    RecordGeometry or None
        The source and feet positions.

    Raises
    ------
    DataError
        If the file is not the JSON that ``seislvl hp3`` writes (two finite source
        coordinates, three finite foot positions).
    """
    meta = Path(record_path).with_name("hp3.json")
    if not meta.is_file():
        return None
    try:
        data = json.loads(meta.read_text(encoding="utf-8"))
        source = np.asarray(data["source_xy_m"], dtype=float)
        feet = np.asarray(data["feet_xy_m"], dtype=float)
    except (ValueError, KeyError, TypeError, UnicodeDecodeError, OSError):
        raise DataError("hp3.json", str(meta), "the JSON that seislvl hp3 writes") from None
    if (
        source.shape != (2,)
        or feet.shape != (3, 2)
        or not np.all(np.isfinite([*source, *feet.ravel()]))
    ):
        raise DataError("hp3.json", str(meta), "a finite source (x, y) and three feet (x, y)")
    return RecordGeometry(meta, source, feet)

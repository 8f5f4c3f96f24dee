"""Where the real InSight SEIS files are: one lookup for the command line, the report and the
tests.

The files (StationXML of the VBB channels, the S0173a raw record, the SP RESP file; see
:data:`INSIGHT_FILES`) are public NASA/IPGP products that the project does not ship.  They
are looked up, in this order:

1. an explicit folder (``--data DIR`` on the command line, ``data=`` in Python);
2. the ``SEISLVL_DATA`` environment variable;
3. for development, ``../shared/data/insight`` next to the repository the package was
   imported from (found by walking up from the package's source file, then from the
   current folder, to a ``pyproject.toml``).

An explicit folder or ``SEISLVL_DATA`` that does not exist is an error, never a silent
fallback.  :func:`seislvl.response.fetch_inventory` downloads the same metadata from an
FDSN data centre (``seislvl fetch``).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from seislvl.errors import ConfigError, DataError

__all__ = [
    "DATA_ENV",
    "INSIGHT_FILES",
    "DataDir",
    "data_file",
    "find_data_dir",
]

#: Environment variable naming the InSight data folder.
DATA_ENV = "SEISLVL_DATA"

#: The real files the project uses, by role.
INSIGHT_FILES = {
    "vbb_inventory": "XB.ELYSE.03.BH_inventory.xml",
    "vbb_record": "XB.ELYSE.03.BH_S0173a_raw.mseed",
    "sp_resp": "RESP.XB.ELYSE.65.EHU",
}

_FALLBACK = Path("shared") / "data" / "insight"


@dataclass(frozen=True)
class DataDir:
    """A data folder and how it was found.

    Attributes
    ----------
    path
        The folder.
    source
        ``"--data"``, ``"SEISLVL_DATA"`` or ``"repository"`` (the development fallback).
    """

    path: Path
    source: str

    def file(self, name: str) -> Path | None:
        """``path / name`` if that file exists, else None."""
        p = self.path / name
        return p if p.is_file() else None


def _repository_fallbacks() -> list[Path]:
    out = []
    for start in (Path(__file__).resolve().parent, Path.cwd().resolve()):
        for d in (start, *start.parents):
            if (d / "pyproject.toml").is_file():
                out.append(d.parent / _FALLBACK)
                break
    return out


def find_data_dir(data: str | Path | None = None) -> DataDir | None:
    """The InSight data folder: ``data``, else ``$SEISLVL_DATA``, else the repository's
    ``../shared/data/insight``.

    Parameters
    ----------
    data
        Explicit folder (``--data``); must exist.

    Returns
    -------
    DataDir or None
        None when neither ``data`` nor ``SEISLVL_DATA`` is given and there is no repository
        fallback.

    Raises
    ------
    ConfigError
        If ``data`` or ``SEISLVL_DATA`` names something that is not a folder.
    """
    if data is not None:
        p = Path(data).expanduser()
        if not p.is_dir():
            raise ConfigError("--data", str(data), "an existing folder with the InSight files")
        return DataDir(p, "--data")
    env = os.environ.get(DATA_ENV)
    if env:
        p = Path(env).expanduser()
        if not p.is_dir():
            raise ConfigError(DATA_ENV, env, "an existing folder with the InSight files")
        return DataDir(p, DATA_ENV)
    for p in _repository_fallbacks():
        if p.is_dir():
            return DataDir(p, "repository")
    return None


def data_file(name: str, data: str | Path | None = None) -> Path:
    """Path of one InSight file (e.g. ``"XB.ELYSE.03.BH_inventory.xml"``).

    Raises
    ------
    DataError
        Naming where it looked, if the file is not there.
    """
    d = find_data_dir(data)
    if d is None:
        raise DataError(
            "data folder",
            None,
            f"--data DIR or {DATA_ENV} naming the folder with {name} (or `seislvl fetch`)",
        )
    p = d.file(name)
    if p is None:
        raise DataError(name, f"not in {d.path} (from {d.source})", "a folder holding it")
    return p

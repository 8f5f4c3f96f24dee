"""Exceptions raised by seislvl.

Every validation failure raises :class:`ConfigError` (a :class:`ValueError`), whose
message names the field, the offending value and the allowed range, so that the
command line can print it as one line.
"""

from __future__ import annotations

__all__ = ["ConfigError", "DataError", "SeislvlDeprecationWarning", "SeislvlError", "SolverError"]


class SeislvlError(Exception):
    """Base class of every error raised on purpose by seislvl."""


class ConfigError(SeislvlError, ValueError):
    """An invalid configuration value, preset name, field name or option.

    Parameters
    ----------
    field
        Name of the offending field (as written in the configuration or on the
        command line).
    value
        The value that was given.
    allowed
        Human-readable description of the allowed range.
    """

    def __init__(self, field: str, value: object, allowed: str) -> None:
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(_message(field, value, allowed))


def _message(field: str, value: object, allowed: str) -> str:
    """``FIELD: invalid value VALUE; allowed: RANGE``, or ``FIELD: missing; required: ...``
    for a value that was not given (None)."""
    if value is None:
        return f"{field}: missing; required: {allowed}"
    return f"{field}: invalid value {value!r}; allowed: {allowed}"


class DataError(SeislvlError, ValueError):
    """A record or file that cannot be used: missing channels, gaps, wrong rates, unreadable
    or unwritable files.  Same parameters and message as :class:`ConfigError`."""

    def __init__(self, field: str, value: object, allowed: str) -> None:
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(_message(field, value, allowed))


class SolverError(SeislvlError, ArithmeticError):
    """A numerical step that failed or could not be certified (with the reason)."""


class SeislvlDeprecationWarning(DeprecationWarning):
    """A name or option that still works for one release, with its replacement in the
    message.  The command line always shows it; Python shows it as any DeprecationWarning
    (in ``__main__``, notebooks and test runs)."""

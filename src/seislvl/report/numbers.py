"""How the report writes numbers: significant figures, zeros to round-off, and "n/a" where a
ratio has no meaning.

* :func:`significant`: a number to a given count of significant figures, positional from
  0.001 to 999999 (``34200``, ``0.512``), else in e-notation (``1.23e-05``);
* :func:`percent_text`: a percentage to :data:`PERCENT_DIGITS` figures, one that is zero to
  round-off as ``< 1e-10`` (:data:`ROUND_OFF` of the whole), NaN as "n/a";
* :func:`round_off`: a value that is zero to round-off (below :data:`ROUND_OFF` of its
  scale) as ``< 1e-12``, else the value itself (for a table cell);
* :func:`relative_text`: the "diff" of a comparison with the paper: the relative difference
  in percent, the difference in percentage points for a paper value that is itself a
  percentage, or "n/a" (a paper value of 0, or a range).
"""

from __future__ import annotations

import math
from typing import Any

__all__ = [
    "NOT_APPLICABLE",
    "PERCENT_DIGITS",
    "ROUND_OFF",
    "percent_text",
    "relative_text",
    "round_off",
    "significant",
]

#: Relative size below which a computed value is zero to round-off: double precision leaves
#: about 1e-16 of the largest term, and the report's sums and solves lose a few digits more.
ROUND_OFF = 1e-12
#: Significant figures of a percentage in the report's tables.
PERCENT_DIGITS = 3
#: What a cell or a difference says where a ratio has no meaning.
NOT_APPLICABLE = "n/a"


def significant(x: float, digits: int = PERCENT_DIGITS, *, sign: bool = False) -> str:
    """``x`` to ``digits`` significant figures: positional for magnitudes from 0.001 to
    999999 (``34232.18`` -> ``34200``, ``0.51160`` -> ``0.512``), else e-notation; with
    ``sign``, a ``+`` before a positive number.

    Parameters
    ----------
    x : float
        The number (NaN and infinity print as Python prints them).
    digits : int
        Significant figures, >= 1.
    sign : bool
        Write the sign of a positive number too.

    Returns
    -------
    str
        The number as text.

    Examples
    --------
    >>> significant(34232.18), significant(-0.51160), significant(7.057e-29)
    ('34200', '-0.512', '7.06e-29')
    >>> significant(1712.0, sign=True)
    '+1710'
    """
    digits = max(1, int(digits))
    x = float(x)
    plus = "+" if sign and x > 0 else ""
    if x == 0 or not math.isfinite(x):
        return f"{plus}{x:g}"
    exponent = math.floor(math.log10(abs(x)))
    rounded = round(x, digits - 1 - exponent)
    exponent = math.floor(math.log10(abs(rounded)))  # 999.7 -> 1000
    if -3 <= exponent < 6:
        decimals = max(digits - 1 - exponent, 0)
        return f"{plus}{rounded:.{decimals}f}"
    return f"{plus}{x:.{digits - 1}e}"


def percent_text(x: float, *, sign: bool = False) -> str:
    """A percentage in a table: :data:`PERCENT_DIGITS` significant figures, ``< 1e-10`` where
    it is zero to round-off (below :data:`ROUND_OFF` of the whole), :data:`NOT_APPLICABLE`
    for NaN (a ratio with no meaning, e.g. against 0).

    Parameters
    ----------
    x : float
        The percentage.
    sign : bool
        Write the sign of a positive number too.

    Returns
    -------
    str
        The percentage as text, without the ``%``.

    Examples
    --------
    >>> percent_text(6.789e-14), percent_text(-0.51160, sign=True), percent_text(float("nan"))
    ('< 1e-10', '-0.512', 'n/a')
    """
    x = float(x)
    if math.isnan(x):
        return NOT_APPLICABLE
    floor = 100.0 * ROUND_OFF
    if abs(x) < floor:
        return "0" if x == 0 else f"< {floor:g}"
    return significant(x, PERCENT_DIGITS, sign=sign)


def round_off(x: float, scale: float = 1.0) -> float | str:
    """``x``, or ``"< 1e-12"`` (:data:`ROUND_OFF` times ``scale``) where it is zero to
    round-off against ``scale``, the size of the quantities it was computed from.

    Parameters
    ----------
    x : float
        The value.
    scale : float
        Its scale: 1 for a share of a whole.

    Returns
    -------
    float or str
        ``x`` itself, or the text for a table cell.

    Examples
    --------
    >>> round_off(7.057e-29), round_off(0.9897)
    ('< 1e-12', 0.9897)
    """
    floor = ROUND_OFF * abs(float(scale))
    if math.isfinite(x) and 0 < abs(x) < floor:
        return f"< {floor:g}"
    return x


def relative_text(comparison: Any) -> str:
    """The "diff" column of a comparison with the paper
    (:class:`seislvl.report.results.Comparison`).

    * a single paper value in percent: the difference in percentage points (``+1710 pp``;
      a percentage of a percentage reads as nonsense: 5 % against 1717 % is not "+34232 %");
    * another single nonzero value: the relative difference in percent, to
      :data:`PERCENT_DIGITS` figures (``-0.512 %``);
    * a paper value of 0, a range, or a model range: :data:`NOT_APPLICABLE`.

    Parameters
    ----------
    comparison : Comparison
        The comparison (its ``paper.value``, ``paper.unit`` and ``model``).

    Returns
    -------
    str
        The text of the cell.
    """
    p, m = comparison.paper.value, comparison.model
    if isinstance(p, tuple) or isinstance(m, tuple) or not isinstance(p, int | float):
        return NOT_APPLICABLE
    if comparison.paper.unit == "%":
        return f"{percent_text(float(m) - float(p), sign=True)} pp"
    rel = comparison.relative_percent
    if rel is None or not math.isfinite(rel):
        return NOT_APPLICABLE
    return f"{percent_text(rel, sign=True)} %"

"""What explains a difference between the model and the paper: an explanation must state a
quantity the model computed, a number other than those of the paper value and its source, the
compared quantity's name or the statement, and other than the model value and its difference
from the paper's, to the precision it is written (:func:`explanation_problem`)."""

from __future__ import annotations

import math
import re
from collections.abc import Iterable

from seislvl.errors import SeislvlError
from seislvl.report.published import PaperValue

__all__ = [
    "ExplanationError",
    "explanation_problem",
    "formula",
    "numbers_in",
    "restated_values",
    "written_numbers",
]


#: A number as written in prose: ``45.4``, ``-3``, ``+6``, ``1.4e3``, ``2,000`` (not the digits
#: of a name such as ``fig13`` or ``SP2``, nor an exponent ``^2``).
_NUMBER = re.compile(r"(?<![\w.^])[+-]?\d+(?:,\d{3})*(?:\.\d+)?(?:e[+-]?\d+)?(?![\w^])")
#: A reference to a numbered part of the paper (``Fig. 14``, ``Eqs. 1-10``, ``Sect. 5.1.2``,
#: ``Table 1 row 5``): its numbers are no computed quantity.
_REFERENCE = re.compile(
    r"\b(?:Figs?|Eqs?|Tables?|Sects?)\.?\s+\d+(?:\.\d+)*(?:\s*(?:-|,|and)\s*\d+(?:\.\d+)*)*"
    r"(?:\s+rows?\s+\d+)?"
)


class ExplanationError(SeislvlError, ValueError):
    """An explanation that states no computed quantity: it only restates the verdict."""


def numbers_in(text: str) -> set[float]:
    """The magnitudes of the numbers written in ``text`` (``"13.8-35.3"``: 13.8 and 35.3),
    references to the paper's figures, equations, sections and tables left out."""
    plain = _REFERENCE.sub(" ", text)
    return {abs(float(m.group().replace(",", ""))) for m in _NUMBER.finditer(plain)}


def written_numbers(text: str) -> list[tuple[float, float]]:
    """The magnitudes of the numbers written in ``text`` with half a unit of each one's last
    written digit (``"27.99"``: 27.99 and 0.005; ``"1.3e+05"``: 1.3e5 and 5e3), references to
    the paper's figures, equations, sections and tables left out."""
    plain = _REFERENCE.sub(" ", text)
    out = []
    for m in _NUMBER.finditer(plain):
        word = m.group().replace(",", "").lstrip("+-")
        mantissa, _, exponent = word.lower().partition("e")
        decimals = len(mantissa.partition(".")[2])
        half = 0.5 * 10.0 ** (int(exponent or 0) - decimals)
        out.append((abs(float(word)), half))
    return out


def explanation_problem(
    text: str, given: Iterable[str] = (), *, model_values: Iterable[float] = ()
) -> str | None:
    """Why ``text`` does not explain a difference, or None where it does.

    An explanation states the measured quantity that causes the difference: it must hold a
    number that is not one of the numbers of ``given`` (the paper's printed value and its
    source, the name of the compared quantity, the statement), nor, to the precision it is
    written, one of ``model_values`` (the model's value and its difference from the paper's:
    restating them explains nothing), and must not be one of ``given`` itself.
    """
    given = [g for g in given if g]
    if not text.strip():
        return "it is empty"
    if any(text.strip() == g.strip() for g in given):
        return "it repeats the verdict's evidence or the paper"
    known: set[float] = set()
    for g in given:
        known |= numbers_in(g)
    restated = [abs(float(v)) for v in model_values if math.isfinite(v)]
    new = [
        (x, half)
        for x, half in written_numbers(text)
        if x not in known and not any(abs(x - v) <= half * (1 + 1e-9) for v in restated)
    ]
    if not new:
        return (
            "it states no computed quantity (no number beyond the paper's, the label's and "
            "the model value's)"
        )
    return None


def restated_values(paper: PaperValue, model: float | tuple[float, float]) -> tuple[float, ...]:
    """The numbers an explanation of ``model`` against ``paper`` may not count as its cause:
    the model value (or range ends), and its difference from the paper's, absolute and in
    percent (per end for ranges)."""
    p = paper.value
    ps = p if isinstance(p, tuple) else (p,)
    ms = model if isinstance(model, tuple) else (model,)
    pairs = zip(ps, ms, strict=True) if len(ps) == len(ms) else ((a, b) for a in ps for b in ms)
    out = list(ms)
    for pv, mv in pairs:
        out.append(mv - pv)
        if pv:
            out.append(100.0 * (mv - pv) / pv)
    return tuple(float(v) for v in out)


def formula(text: str) -> str:
    """``text`` unchanged: marks an algebraic formula in prose (``1/k = 1/kh_p + 1/kh_g``),
    whose integer constants are algebra, not data (the report's number scan allows them)."""
    return text

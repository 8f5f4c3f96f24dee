"""What a report section returns, and what it is given.

A section is a function ``Context -> SectionResult``.  It writes no file: its result holds the
text, tables and figures to show (in order, :attr:`SectionResult.blocks`), the numbers for
``results.json``, and its comparisons with the paper.  A figure is a :class:`FigureSpec`, a
drawing function and its data, so that it can be drawn where and when the renderer chooses
(in another process while the next section computes).

* :class:`Comparison`: a model number against a :class:`seislvl.report.published.PaperValue`:
  it *agrees* within the value's tolerance or *differs*, and a difference carries its
  explanation;
* :class:`Check`: a qualitative statement of the paper
  (:class:`seislvl.report.published.PaperStatement`) that holds in the model or does not, and
  why not.

An explanation is given as a function that builds it from the section's numbers, and it is
called only where the model differs (or the statement does not hold): an agreement has none.
What it returns must state a quantity the model computed, a number other than those of the
paper value and its source, the compared quantity's name or the statement, and other than the
model value and its difference from the paper's (:func:`explanation_problem`);
one that only restates the verdict raises :class:`ExplanationError` when the section is
built.  A difference given no explanation is shown as unexplained.

:class:`Settings` are the quick or full sizes (draws, record lengths, grid points), and
:class:`Context` gives a section the settings, the data folder and a cache shared between the
sections of one run (results one section computes and another reuses).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Hashable
from dataclasses import dataclass, field
from typing import Any

from seislvl.data import INSIGHT_FILES, DataDir
from seislvl.report.explanations import (
    ExplanationError,
    explanation_problem,
    formula,
    numbers_in,
    restated_values,
    written_numbers,
)
from seislvl.report.published import PaperStatement, PaperValue, paper_value

__all__ = [
    "Check",
    "Comparison",
    "Context",
    "Explanation",
    "ExplanationError",
    "FigureSpec",
    "Heading",
    "Paragraph",
    "RealDataUse",
    "SectionResult",
    "Settings",
    "Table",
    "explanation_problem",
    "formula",
    "numbers_in",
    "percent",
    "restated_values",
    "written_numbers",
]

#: An explanation: called, only where the model differs, to build the text from the numbers.
Explanation = Callable[[], str]


@dataclass(frozen=True)
class Paragraph:
    """A paragraph of plain text (escaped when rendered)."""

    text: str


@dataclass(frozen=True)
class Heading:
    """A sub-heading inside a section."""

    text: str


@dataclass(frozen=True)
class Table:
    """A table: header and rows of cells (floats are shown with 4 significant digits, NaN
    as empty)."""

    header: tuple[str, ...]
    rows: tuple[tuple[Any, ...], ...]


@dataclass(frozen=True)
class FigureSpec:
    """A figure to draw: ``draw(*args, **kwargs)`` returns a matplotlib Figure.

    ``draw`` is a module-level function and the arguments are picklable, so the figure can be
    drawn in another process.

    Attributes
    ----------
    name
        File name (PNG) in the report folder.
    caption
        Caption under the figure.
    """

    name: str
    caption: str
    draw: Callable[..., Any]
    args: tuple[Any, ...] = ()
    kwargs: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Comparison:
    """A model value next to the paper's.

    Attributes
    ----------
    quantity
        What is compared (e.g. ``"row 1, lower resonance"``).
    paper
        The paper's value, with its source and tolerance.
    model
        The model's value, or ``(low, high)`` (a range, or for a single paper value the span of
        the model's values it should lie in, e.g. over two frequency bands).
    explanation
        Why the model differs, built from the numbers (empty when it agrees).
    """

    quantity: str
    paper: PaperValue
    model: float | tuple[float, float]
    explanation: str = ""

    @property
    def agrees(self) -> bool:
        """Within the paper value's tolerance."""
        return self.paper.agrees(self.model)

    @property
    def status(self) -> str:
        """``"agrees"`` or ``"differs"``."""
        return "agrees" if self.agrees else "differs"

    @property
    def unexplained(self) -> bool:
        """A difference without an explanation."""
        return not self.agrees and not self.explanation.strip()

    @property
    def relative_percent(self) -> float | None:
        """(model - paper) / paper in percent for two single values, else None."""
        p, m = self.paper.value, self.model
        if isinstance(p, tuple) or isinstance(m, tuple) or p == 0:
            return None
        return 100.0 * (m - p) / p

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready record."""
        return {
            "quantity": self.quantity,
            "paper": self.paper.to_dict(),
            "model": list(self.model) if isinstance(self.model, tuple) else self.model,
            "status": self.status,
            "relative_percent": self.relative_percent,
            "explanation": self.explanation,
        }


@dataclass(frozen=True)
class Check:
    """A statement of the paper tested on the model.

    Attributes
    ----------
    statement
        The paper's claim and where it is made.
    holds
        Whether the model bears it out.
    evidence
        The model's numbers behind the verdict.
    explanation
        Why it does not hold (empty when it does).
    """

    statement: PaperStatement
    holds: bool
    evidence: str
    explanation: str = ""

    @property
    def status(self) -> str:
        """``"holds"`` or ``"does not hold"``."""
        return "holds" if self.holds else "does not hold"

    @property
    def unexplained(self) -> bool:
        """A failed statement without an explanation."""
        return not self.holds and not self.explanation.strip()

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready record."""
        return {
            "statement": self.statement.text,
            "key": self.statement.key,
            "source": self.statement.source,
            "status": self.status,
            "evidence": self.evidence,
            "explanation": self.explanation,
        }


@dataclass(frozen=True)
class RealDataUse:
    """Whether a section ran on one of the real InSight files, and where it was or why not."""

    section: str
    file: str
    ran: bool
    detail: str

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready record (the keys of ``results.json`` ``real_data.sections``)."""
        return {"section": self.section, "file": self.file, "ran": self.ran, "detail": self.detail}


@dataclass
class SectionResult:
    """The content of one report section.

    Attributes
    ----------
    name
        Registry name (``"table1"``, ...).
    title
        Heading; it names the paper's table, figure or equation.
    blocks
        Paragraphs, sub-headings, tables and figures in the order shown.
    results
        Entries of ``results.json`` (top-level keys, unique over the report).
    comparisons, checks
        The section's values and statements against the paper.
    real_data
        The real files the section can use and whether it ran on them.
    """

    name: str
    title: str
    blocks: list[Paragraph | Heading | Table | FigureSpec] = field(default_factory=list)
    results: dict[str, Any] = field(default_factory=dict)
    comparisons: list[Comparison] = field(default_factory=list)
    checks: list[Check] = field(default_factory=list)
    real_data: list[RealDataUse] = field(default_factory=list)

    def text(self, text: str) -> None:
        """Append a paragraph."""
        self.blocks.append(Paragraph(text))

    def heading(self, text: str) -> None:
        """Append a sub-heading."""
        self.blocks.append(Heading(text))

    def table(self, header: list[str] | tuple[str, ...], rows: list[list[Any]]) -> None:
        """Append a table."""
        self.blocks.append(Table(tuple(header), tuple(tuple(r) for r in rows)))

    def figure(
        self, name: str, caption: str, draw: Callable[..., Any], *args: Any, **kwargs: Any
    ) -> None:
        """Append a figure drawn by ``draw(*args, **kwargs)``."""
        self.blocks.append(FigureSpec(name, caption, draw, args, kwargs))

    def compare(
        self,
        quantity: str,
        paper: PaperValue,
        model: float | tuple[float, float],
        explanation: Explanation | None = None,
    ) -> Comparison:
        """Append a comparison; ``explanation()`` is called only where the model differs.

        Raises
        ------
        ExplanationError
            If the explanation states no computed quantity (:func:`explanation_problem`).
        TypeError
            If ``explanation`` is not callable (a text written in advance would be built
            whatever the numbers say).
        """
        c = Comparison(quantity, paper, _plain(model), "")
        if not c.agrees:
            text = _build(
                explanation,
                f"comparison {quantity!r}",
                (quantity, paper.printed, paper.source),
                model_values=restated_values(paper, c.model),
            )
            c = Comparison(quantity, paper, c.model, text)
        self.comparisons.append(c)
        return c

    def check(
        self,
        statement: PaperStatement,
        holds: bool,
        evidence: str,
        explanation: Explanation | None = None,
    ) -> Check:
        """Append a check; ``explanation()`` is called only where the statement does not hold.

        Raises
        ------
        ExplanationError, TypeError
            As :meth:`compare` (the evidence counts as given: repeating it explains nothing).
        """
        text = ""
        if not holds:
            text = _build(explanation, f"check {statement.key!r}", (statement.text,), evidence)
        c = Check(statement, bool(holds), evidence, text)
        self.checks.append(c)
        return c

    @property
    def tables(self) -> list[Table]:
        """The tables, in order."""
        return [b for b in self.blocks if isinstance(b, Table)]

    @property
    def figures(self) -> list[FigureSpec]:
        """The figures, in order."""
        return [b for b in self.blocks if isinstance(b, FigureSpec)]


def _build(
    explanation: Explanation | None,
    what: str,
    given: tuple[str, ...],
    evidence: str = "",
    *,
    model_values: tuple[float, ...] = (),
) -> str:
    """The explanation of a difference, built now and checked to state a computed quantity
    (numbers beyond those of ``given``); the ``evidence`` may hold such numbers, but
    repeating it whole explains nothing."""
    if explanation is None:
        return ""
    if not callable(explanation):
        raise TypeError(f"{what}: the explanation must be a function building the text")
    text = explanation()
    if not text.strip():
        return ""
    problem = explanation_problem(text, given, model_values=model_values)
    if problem is None and evidence and text.strip() == evidence.strip():
        problem = "it repeats the evidence"
    if problem is not None:
        raise ExplanationError(f"{what}: the explanation {text!r} is rejected: {problem}")
    return text


def _plain(model: Any) -> float | tuple[float, float]:
    if isinstance(model, tuple | list):
        lo, hi = (float(x) for x in model)
        return (lo, hi)
    return float(model)


@dataclass(frozen=True)
class Settings:
    """Sizes of one run: ``--quick`` or full.

    Attributes
    ----------
    quick
        Which of the two.
    sweep_points
        Points per parameter sweep (Figs. 12, 16) and per kv_g search (Sect. 5.1).
    transfer_points
        Frequencies of the transfer functions of Figs. 13-15 (5-100 Hz).
    inversion_draws
        Monte Carlo draws per Table 1 row with kv_g fixed (full: the paper's one million,
        ``inversion.draws`` of :data:`seislvl.report.published.PUBLISHED`).
    inversion_draws_kv_free
        Draws per row with kv_g drawn too.
    record_hours
        One-hour synthetic lab records per preset (Sects. 3.3-3.4).
    calibration_draws, one_at_a_time_draws
        Table 3 Monte Carlo draws (full: the paper's, ``calibration.draws``), and per error
        source alone.
    layout_draws
        Calibration draws per layout variant.
    """

    quick: bool
    sweep_points: int
    transfer_points: int
    inversion_draws: int
    inversion_draws_kv_free: int
    record_hours: int
    calibration_draws: int
    one_at_a_time_draws: int
    layout_draws: int

    @classmethod
    def for_mode(cls, quick: bool) -> Settings:
        """The quick or the full sizes."""
        if quick:
            return cls(True, 13, 800, 30_000, 15_000, 1, 40, 10, 10)
        paper_draws = int(paper_value("inversion.draws").value)  # type: ignore[arg-type]
        paper_calibration = int(paper_value("calibration.draws").value)  # type: ignore[arg-type]
        return cls(False, 41, 2400, paper_draws, 200_000, 2, paper_calibration, 30, 60)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready record."""
        return dict(self.__dict__)


@dataclass
class Context:
    """What a section is given: the sizes, the data folder, and a cache shared between the
    sections of one run.

    Attributes
    ----------
    settings
        Quick or full sizes.
    data
        The InSight data folder, or None when none was found.
    instrument
        The described instrument (:class:`seislvl.model.instrument.Instrument`) the section
        "instrument" describes, or None for its default.
    """

    settings: Settings
    data: DataDir | None = None
    instrument: Any = None
    _cache: dict[Hashable, Any] = field(default_factory=dict, repr=False)

    def shared(self, key: Hashable, compute: Callable[[], Any]) -> Any:
        """``compute()``, once per run: later sections asking for ``key`` get the same object."""
        if key not in self._cache:
            self._cache[key] = compute()
        return self._cache[key]

    def real_file(self, role: str, section: str) -> tuple[Any, RealDataUse]:
        """The InSight file of ``role`` (:data:`seislvl.data.INSIGHT_FILES`) or None, and the
        record of whether ``section`` ran on it (where it was found, or why not)."""
        from seislvl.data import DATA_ENV

        name = INSIGHT_FILES[role]
        path = self.data.file(name) if self.data is not None else None
        if path is not None:
            detail = f"{path} (from {self.data.source})"  # type: ignore[union-attr]
        elif self.data is not None:
            detail = f"{name} is not in {self.data.path} (from {self.data.source})"
        else:
            detail = f"no data folder (give --data DIR or set {DATA_ENV})"
        return path, RealDataUse(section, name, path is not None, detail)


def percent(model: float, paper: float) -> float:
    """``100 (model - paper) / paper``."""
    return 100.0 * (model - paper) / paper if paper else math.nan

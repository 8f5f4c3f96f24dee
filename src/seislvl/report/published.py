"""The paper's values and statements the report compares with, each stored once with its source.

A :class:`PaperValue` is kept as printed (``"45.4"``, ``"13.8-35.3"``, ``"8e5-2e6"``): its
number and its tolerance both follow from that string.  The tolerance is half a unit of the
last printed digit (``"45.4"``: 0.05; ``"8e5"``: 0.5e5), or the uncertainty the paper states
for the quantity where that is larger (the 0.3 Hz of the resonance measurements, Sect. 3.4).
A model value within the tolerance *agrees*; any other *differs*, and the report gives the
reason (:class:`seislvl.report.results.Comparison`).

Values the model itself is built from are not copied here: Table 1 (:data:`seislvl.model.TABLE1`)
and the ladder's Eq. 16 frequencies (:attr:`seislvl.model.LadderStep.paper_hz`) are read from
the model package by :func:`table1_value` and :func:`ladder_value`, which add the source and
the printed precision.  :data:`STATEMENTS` holds the paper's qualitative claims that the report
checks (:class:`seislvl.report.results.Check`).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from seislvl.errors import ConfigError
from seislvl.model import TABLE1, LadderStep

__all__ = [
    "PUBLISHED",
    "RESONANCE_SIGMA",
    "STATEMENTS",
    "TABLE1_TILT_DECIMALS",
    "PaperStatement",
    "PaperValue",
    "as_printed",
    "half_unit",
    "ladder_value",
    "paper_value",
    "statement",
    "table1_value",
]

_NUMBER = re.compile(r"^[+-]?(\d+)(?:\.(\d+))?(?:e([+-]?\d+))?$")


def half_unit(printed: str) -> float:
    """Half a unit of the last digit of a printed number: ``"45.4"`` -> 0.05, ``"15"`` -> 0.5,
    ``"1.4e3"`` -> 50, ``"8e5"`` -> 5e4.

    Raises
    ------
    ConfigError
        If ``printed`` is not a plain decimal number.
    """
    m = _NUMBER.match(printed.strip())
    if m is None:
        raise ConfigError("printed", printed, "a decimal number such as 45.4, 15 or 1.4e3")
    decimals = len(m.group(2) or "")
    exponent = int(m.group(3) or 0)
    return 0.5 * 10.0 ** (exponent - decimals)


def as_printed(value: float, like: str) -> str:
    """``value`` written with the precision and exponent of a printed number: ``1336.8`` like
    ``"1.4e3"`` -> ``"1.3e3"``, ``35.337`` like ``"35.3"`` -> ``"35.3"``.

    Raises
    ------
    ConfigError
        If ``like`` is not a plain decimal number.
    """
    m = _NUMBER.match(like.strip())
    if m is None:
        raise ConfigError("printed", like, "a decimal number such as 45.4, 15 or 1.4e3")
    decimals = len(m.group(2) or "")
    if m.group(3) is None:
        return f"{value:.{decimals}f}"
    exponent = int(m.group(3))
    return f"{value / 10.0**exponent:.{decimals}f}e{exponent}"


@dataclass(frozen=True)
class PaperValue:
    """One number (or range ``low-high``) of the paper, as printed.

    Attributes
    ----------
    key
        Unique name, e.g. ``"table1.row1.fx_hz"``.
    printed
        As printed: ``"45.4"``, or a range ``"13.8-35.3"``.
    unit
        SI unit (or ``%``) of the printed number.
    source
        Where in the paper: table, figure, equation or section.
    uncertainty
        An uncertainty the paper states for the quantity (same unit), or None.
    uncertainty_source
        Where that uncertainty is stated.
    """

    key: str
    printed: str
    unit: str
    source: str
    uncertainty: float | None = None
    uncertainty_source: str = ""

    def _parts(self) -> tuple[str, ...]:
        head, sep, tail = self.printed.partition("-")
        return (head, tail) if sep and head and not head.endswith("e") else (self.printed,)

    @property
    def printed_parts(self) -> tuple[str, ...]:
        """The printed number, or the two printed ends of a range (``"5e2"``, ``"1.4e3"``)."""
        return self._parts()

    @property
    def is_range(self) -> bool:
        """Whether the value is a printed range ``low-high``."""
        return len(self._parts()) == 2

    @property
    def value(self) -> float | tuple[float, float]:
        """The number, or ``(low, high)`` for a range."""
        parts = tuple(float(p) for p in self._parts())
        return parts if len(parts) == 2 else parts[0]  # type: ignore[return-value]

    @property
    def tolerance(self) -> float | tuple[float, float]:
        """Half a unit of the last printed digit, or the stated uncertainty if larger (per end
        of a range)."""
        extra = self.uncertainty or 0.0
        tol = tuple(max(half_unit(p), extra) for p in self._parts())
        return tol if len(tol) == 2 else tol[0]  # type: ignore[return-value]

    @property
    def tolerance_note(self) -> str:
        """Where the tolerance comes from."""
        digits = ", ".join(f"+-{half_unit(p):.3g}" for p in self._parts())
        if self.uncertainty and self.uncertainty > min(half_unit(p) for p in self._parts()):
            return f"+-{self.uncertainty:g} {self.unit} ({self.uncertainty_source})"
        return f"{digits} {self.unit} (printed precision)"

    def agrees(self, model: float | tuple[float, float]) -> bool:
        """Whether a model value lies within the tolerance (both ends for a range)."""
        paper = self.value
        tol = self.tolerance
        if isinstance(paper, tuple):
            if not isinstance(model, tuple | list) or len(model) != 2:
                return False
            return all(
                math.isfinite(m) and abs(m - p) <= t
                for m, p, t in zip(model, paper, tol, strict=True)  # type: ignore[arg-type]
            )
        if isinstance(model, tuple | list):
            lo, hi = min(model), max(model)
            return lo - tol <= paper <= hi + tol  # type: ignore[operator]
        return math.isfinite(model) and abs(model - paper) <= tol  # type: ignore[operator]

    def to_dict(self) -> dict[str, object]:
        """JSON-ready description."""
        return {
            "key": self.key,
            "printed": self.printed,
            "value": self.value,
            "unit": self.unit,
            "source": self.source,
            "tolerance": self.tolerance,
            "tolerance_note": self.tolerance_note,
        }


@dataclass(frozen=True)
class PaperStatement:
    """A qualitative claim of the paper, quoted or closely paraphrased, with its place."""

    key: str
    text: str
    source: str


#: The measurement uncertainty of a resonance frequency (Sect. 3.4, used in Eq. 18) [Hz].
RESONANCE_SIGMA = PaperValue("resonance_sigma_hz", "0.3", "Hz", "Sect. 3.4, Eq. 18")

#: Decimals of Table 1's printed tilt columns (rows 1, 2 and 6 are printed as integers).
TABLE1_TILT_DECIMALS = {1: 0, 2: 0, 3: 1, 4: 1, 5: 1, 6: 0}

_VALUES = (
    RESONANCE_SIGMA,
    PaperValue("fig8.psd_minus_tf_max_hz", "0.3", "Hz", "Sect. 3.4, Fig. 8"),
    PaperValue("poulos_davis.density", "1300-1500", "kg/m^3", "Sect. 5.1.1"),
    PaperValue("poulos_davis.speed", "110-164", "m/s", "Sect. 5.1.1 ('shear wave velocity')"),
    PaperValue("poulos_davis.nu", "0.22", "", "Sect. 5.1.1"),
    PaperValue("poulos_davis.radius", "3", "cm", "Sect. 5.1.1 (a; the 60 mm foot disk, Fig. 17)"),
    PaperValue(
        "poulos_davis.ratio", "1548", "rad/m^2", "Sect. 5.1.1, Eq. 17 (a = 3 cm, nu = 0.22)"
    ),
    PaperValue("poulos_davis.youngs_modulus", "13.8-35.3", "MPa", "Sect. 5.1.1"),
    PaperValue("poulos_davis.kh_g", "8e5-2e6", "N/m", "Sect. 5.1.1, Eq. 17"),
    PaperValue("poulos_davis.c_g", "5e2-1.4e3", "N m/rad", "Sect. 5.1.1, Eq. 17"),
    PaperValue("phase_velocity.10-20", "141", "m/s", "Sect. 5.2, Fig. 23"),
    PaperValue("phase_velocity.30-40", "131", "m/s", "Sect. 5.2, Fig. 23"),
    PaperValue("rayleigh_pole", "160", "m/s", "Sect. 5.2 (Kedar et al. 2017 model)"),
    PaperValue("calibration.acceleration", "0.35", "%", "Sect. 5.2, Fig. 24"),
    PaperValue("calibration.rotation_worst", "10", "%", "Sect. 5.2, Fig. 24 caption"),
    PaperValue("calibration.phase_velocity_spread", "5", "%", "Fig. 26 caption (+-5 %)"),
    PaperValue("inversion.draws", "1e6", "", "Sect. 5.1.2 ('one million times')"),
    PaperValue(
        "calibration.draws",
        "200",
        "",
        "Sect. 5.2, Fig. 24 caption ('200 random values of the transfer function')",
    ),
    PaperValue("sect51.two_modes_below_hz", "50", "Hz", "Sect. 5.1 ('below 50 Hz')"),
    PaperValue("sect5.horizontal_range_hz", "35-50", "Hz", "Sect. 5 ('between 35 and 50 Hz')"),
    PaperValue("sect331.sampling_rate_hz", "200", "Hz", "Sect. 3.3.1 (MPS: 'sampled at 200 Hz')"),
    PaperValue(
        "sect332.sampling_rate_hz", "100", "Hz", "Sect. 3.3.2 (CNES sand: 'sampled at 100 Hz')"
    ),
    PaperValue("sect6.input_rate_hz", "500", "Hz", "Sect. 6 ('initially 500 sps')"),
    PaperValue("sect6.output_rate_hz", "100", "Hz", "Sect. 6 ('the 100 sps acquisition')"),
)

#: Every report-only paper value, by key.
PUBLISHED: dict[str, PaperValue] = {v.key: v for v in _VALUES}

_STATEMENTS = (
    PaperStatement(
        "fig8.agreement",
        "the frequencies obtained from the transfer function and from the power density "
        "spectra show a close agreement, with a maximum deviation of 0.3 Hz",
        "Sect. 3.4, Fig. 8",
    ),
    PaperStatement(
        "ladder.a",
        "with only kh_g = 0, two modes at 0 Hz (horizontal translation of the CoG)",
        "Sect. 4.2, Fig. 10(a)",
    ),
    PaperStatement(
        "ladder.e", "with kh_g = 1e5 N/m the 0 Hz modes disappear", "Sect. 4.2, Fig. 10(e)"
    ),
    PaperStatement(
        "fig12.decrease",
        "when either the mass or the leg length increases, the horizontal frequencies decrease",
        "Sect. 4.2, Fig. 12",
    ),
    PaperStatement(
        "fig16.kv_g",
        "if k_v^g increases by six orders of magnitude, neither of the horizontal resonance "
        "frequencies are impacted",
        "Sect. 5.1, Fig. 16",
    ),
    PaperStatement(
        "fig16.kh_g_c_g",
        "an increase in k_h^g or C_h^g considerably increases the frequency values",
        "Sect. 5.1, Fig. 16",
    ),
    PaperStatement(
        "sect51.two_modes",
        "only two of the obtained frequencies are below 50 Hz",
        "Sect. 5.1",
    ),
    PaperStatement(
        "sect5.range",
        "the two horizontal translation modes of the platform, always observed between 35 and "
        "50 Hz in both the model results and the laboratory measurements",
        "Sect. 5",
    ),
    PaperStatement(
        "sect41.kh_p",
        "values for k_h^p and k_v^g can be selected arbitrarily as some numerical simulations "
        "show that they do not significantly influence the results",
        "Sect. 4.1",
    ),
    PaperStatement(
        "figs13_15.fits",
        "the model can faithfully predict the real LVL behaviour (Figs. 13, 14 and 15 fits)",
        "Sect. 4.2",
    ),
    PaperStatement(
        "eq19.trade_off",
        "a clear trade-off curve between the two parameters: B/C_h^g + A/k_h^g = 1",
        "Sect. 5.1.2, Eq. 19, Fig. 21",
    ),
    PaperStatement(
        "sect6.decimation",
        "energy above 50 Hz will be either lost by the anti-aliased filter, or signal will be "
        "aliased if no filter is implemented prior the 100 sps acquisition",
        "Sect. 6",
    ),
    PaperStatement(
        "sect52.sources",
        "the largest sources of errors are the dip angle of the VBBs and the calibration "
        "errors of both SPs and VBBs",
        "Sect. 5.2",
    ),
)

#: The paper's qualitative claims the report checks, by key.
STATEMENTS: dict[str, PaperStatement] = {s.key: s for s in _STATEMENTS}


def paper_value(key: str) -> PaperValue:
    """A report-only paper value by key.

    Raises
    ------
    ConfigError
        For an unknown key (the message lists the known ones).
    """
    try:
        return PUBLISHED[key]
    except KeyError:
        raise ConfigError("paper value", key, ", ".join(sorted(PUBLISHED))) from None


def statement(key: str) -> PaperStatement:
    """A paper statement by key.

    Raises
    ------
    ConfigError
        For an unknown key (the message lists the known ones).
    """
    try:
        return STATEMENTS[key]
    except KeyError:
        raise ConfigError("paper statement", key, ", ".join(sorted(STATEMENTS))) from None


def table1_value(row: int, column: str) -> PaperValue:
    """A Table 1 value read from :data:`seislvl.model.TABLE1`, with its printed precision.

    Parameters
    ----------
    row
        Row number, 1-6.
    column
        ``"tilt_x_deg"``, ``"tilt_y_deg"``, ``"fx_hz"`` or ``"fy_hz"``.  Frequencies carry the
        0.3 Hz measurement uncertainty of Sect. 3.4 (the paper's sigma of Eq. 18).

    Raises
    ------
    ConfigError
        For an unknown row or column.
    """
    rows = {r.number: r for r in TABLE1}
    if row not in rows:
        raise ConfigError("Table 1 row", row, "1-6")
    if column not in ("tilt_x_deg", "tilt_y_deg", "fx_hz", "fy_hz"):
        raise ConfigError("Table 1 column", column, "tilt_x_deg, tilt_y_deg, fx_hz, fy_hz")
    value = getattr(rows[row], column)
    source = f"Table 1 row {row}"
    if column.startswith("tilt"):
        return PaperValue(
            f"table1.row{row}.{column}",
            f"{value:.{TABLE1_TILT_DECIMALS[row]}f}",
            "deg",
            source,
        )
    sigma = RESONANCE_SIGMA
    return PaperValue(
        f"table1.row{row}.{column}",
        f"{value:.1f}",
        "Hz",
        source + (" (on the SP axes)" if rows[row].measured_on_sp_axes else ""),
        uncertainty=float(sigma.value),  # type: ignore[arg-type]
        uncertainty_source=f"measurement uncertainty, {sigma.source}",
    )


def ladder_value(step: LadderStep) -> PaperValue:
    """The frequency the paper prints for a validation step (Sect. 4.2, Eq. 16), read from the
    step itself.

    Raises
    ------
    ConfigError
        If the paper prints no frequency for this step.
    """
    if step.paper_hz is None:
        raise ConfigError("ladder step", step.key, "a step with a printed frequency (b, c)")
    return PaperValue(
        f"ladder.{step.key}_hz", f"{step.paper_hz:.1f}", "Hz", "Sect. 4.2, Eqs. 15-16"
    )

"""Report section "instrument": one described instrument (``seislvl reproduce --instrument
NAME|FILE.toml``; by default the shipped ``insight-lvl`` on preset fig13): what it is made
of, its modes with where their kinetic energy lies, the horizontal pair of its platform by
the generalised rule, and its transfer function from rigid ground motion, whose gain peaks
are checked against the pair's frequencies."""

from __future__ import annotations

from typing import Any

import numpy as np

from seislvl.canvas import new_figure
from seislvl.errors import SeislvlError
from seislvl.frequency.instrument_registry import get_shipped
from seislvl.frequency.instrument_transfer import instrument_response
from seislvl.model.assembly import assemble
from seislvl.model.instrument_modes import instrument_modes
from seislvl.model.presets import get_preset
from seislvl.report.results import Context, SectionResult, formula

__all__ = ["DEFAULT_INSTRUMENT", "DEFAULT_PRESET", "instrument_section"]

#: What the section describes when no instrument is given: a shipped name on a preset.
DEFAULT_INSTRUMENT = "insight-lvl"
DEFAULT_PRESET = "fig13"
#: Frequencies of the transfer function, per decade, and its span around the modes.
_PER_DECADE = 400
_SPAN = 3.0


def gain_figure(data: dict[str, Any]) -> Any:
    """The platform's horizontal gains against frequency, the pair marked."""
    fig = new_figure((5.5, 3.5))
    ax = fig.subplots()
    for name, gain in data["gains"].items():
        ax.loglog(data["freq_hz"], gain, label=name)
    for f in data["pair_hz"]:
        ax.axvline(f, color="grey", lw=0.8)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("gain [m/m]")
    ax.legend(fontsize="small")
    return fig


def instrument_section(ctx: Context) -> SectionResult:
    """The described instrument (module docstring)."""
    q = get_preset(DEFAULT_PRESET).config.q
    inst = ctx.instrument if ctx.instrument is not None else get_shipped(
        DEFAULT_INSTRUMENT, get_preset(DEFAULT_PRESET).config)  # fmt: skip
    sec = SectionResult("instrument", f"Instrument {inst.name}")
    a = assemble(inst)
    modes = instrument_modes(a)
    sec.text(
        f"{inst.name}: {inst.source or 'no source given'}. {len(inst.bodies)} bodies and "
        f"{len(inst.links)} links, {modes.frequencies_hz.size} modes (the degrees of freedom "
        "the bodies keep, less the rigid links' constraints)."
    )
    shares = modes.body_shares()
    rows = []
    for j, f in enumerate(modes.frequencies_hz):
        dof, share = modes.dominant(j)
        b = int(np.argmax(shares[j]))
        rows.append([str(j + 1), f"{f:.4f}", dof, f"{100 * share:.1f} %",
                     f"{modes.bodies[b]} {100 * shares[j, b]:.0f} %"])  # fmt: skip
    sec.table(["mode", "frequency [Hz]", "dominant motion", "its share", "body"], rows)
    try:
        pair = modes.horizontal_resonances()
    except SeislvlError as exc:
        sec.text(f"No horizontal pair is named: {exc}.")
        sec.results["instrument"] = {"name": inst.name, "modes": modes.to_dict(), "pair": None}
        return sec
    f_pair = [float(modes.frequencies_hz[i]) for i in pair.indices]
    flag = f" Flagged: {pair.reason}." if pair.reason else ""
    sec.text(
        f"The horizontal pair of its platform (the LVL's rule, generalised): modes "
        f"{pair.indices[0] + 1} and {pair.indices[1] + 1}, at {f_pair[0]:.4f} and "
        f"{f_pair[1]:.4f} Hz.{flag}"
    )
    lo = max(float(modes.frequencies_hz[0]) / _SPAN, 1e-3)
    hi = float(modes.frequencies_hz[-1]) * _SPAN
    freq = np.logspace(np.log10(lo), np.log10(hi), int(_PER_DECADE * np.log10(hi / lo)) + 1)
    tf = instrument_response(a, freq, q=q)
    gains = {f"platform {c} / ground {c}": np.abs(tf.get(f"platform {c}", f"ground {c}"))
             for c in ("x", "y")}  # fmt: skip
    peaks = {k: float(freq[int(np.argmax(g))]) for k, g in gains.items()}
    step = float(freq[1] / freq[0] - 1)
    worst = max(min(abs(p / f - 1) for f in f_pair) for p in peaks.values())
    sec.text(
        "Its transfer function from rigid ground motion (the ground's links scaled by "
        f"{formula('1 + i/Q')}, Q = {q:g}, the preset {DEFAULT_PRESET}'s): the horizontal "
        "gains peak at "
        + " and ".join(f"{p:.3f} Hz ({k})" for k, p in peaks.items())
        + f", within {100 * worst:.2g} % of the pair (the grid's step is "
        f"{100 * step:.2g} %; damping moves a peak by about {formula('1/(2 Q^2)')})."
    )
    sec.figure(
        "instrument_gain",
        f"{inst.name}: the platform's horizontal gains from rigid ground motion; the lines "
        "mark the pair",
        gain_figure,
        {"freq_hz": freq.tolist(), "gains": {k: v.tolist() for k, v in gains.items()},
         "pair_hz": f_pair},
    )  # fmt: skip
    sec.results["instrument"] = {
        "name": inst.name, "source": inst.source, "q": q, "modes": modes.to_dict(),
        "pair": pair.to_dict(), "pair_hz": f_pair, "gain_peaks_hz": peaks,
        "grid_step_rel": step, "peak_to_pair_rel": worst,
    }  # fmt: skip
    return sec

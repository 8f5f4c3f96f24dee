"""Report section "Other instruments": the general assembler against the hand-derived LVL,
the LVL's Load Shunt Assembly against its measured resonances (Sect. 3.1), the field tripod
of Myhill et al. (2018) against the paper's "vertical resonance at frequencies above 20 Hz",
a geophone on a three-spike base plate against the "about 100 Hz" the paper quotes from
Bagaini and Barajas-Olalde (2007), and a lander-sized deck against the trend Murdoch et al.
(2018) report."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from seislvl.canvas import new_figure
from seislvl.frequency.field_tripod import tripod_vertical, vs_for_vertical_hz
from seislvl.frequency.geophone_plate import (
    DENSITY_KG_M3,
    POISSON,
    SPIKE_MODELS,
    plate_on_ground,
    vs_for_horizontal_hz,
)
from seislvl.frequency.lander import lander_modes
from seislvl.ground.ground_presets import GROUND_PRESETS
from seislvl.model import (
    get_preset,
    ground_stiffness,
    mass_matrix,
    preset_config,
    stiffness_matrix,
)
from seislvl.model.assembly import assemble
from seislvl.model.attachments import (
    LSA_CLOSED_PRESET,
    LSA_MASS_KG,
    LSA_RADIAL_HZ,
    LSA_TRANSVERSE_HZ,
    lsa_instrument,
    lsa_stiffness,
)
from seislvl.model.field_tripod import (
    CITATION,
    MASS_SHARE,
    SPACING_RATIO,
    VERTICAL_ABOVE_HZ,
)
from seislvl.model.geophone_plate import CITATION as PLATE_CITATION
from seislvl.model.geophone_plate import MASS_KG as PLATE_MASS_KG
from seislvl.model.geophone_plate import PUBLISHED_HZ, SPACING_M, SPACING_RANGE_M
from seislvl.model.instrument_modes import instrument_modes
from seislvl.model.lander import FOOTPAD_RADIUS_M, MASS_KG, TREND_CITATION
from seislvl.model.lvl_instrument import lvl_instrument
from seislvl.model.presets import preset_names
from seislvl.report.results import Context, SectionResult

__all__ = [
    "LANDER_VS_M_S",
    "PLATE_MASS_RANGE_KG",
    "TRIPOD_VS_M_S",
    "other_instruments_section",
]

#: The shear-wave speeds the tripod and the lander are shown on [m/s].
TRIPOD_VS_M_S = (20.0, 50.0, 100.0, 200.0)
LANDER_VS_M_S = (30.0, 63.0, 120.0)
#: The plate masses [kg] the Vs its resonance needs is shown for (its mass is assumed).
PLATE_MASS_RANGE_KG = (0.25, 1.0)
#: The frequency the paper's tripod resonance lies above [Hz] (Myhill et al. 2018).
TRIPOD_ABOVE_HZ = VERTICAL_ABOVE_HZ


def _rel(a: Any, b: Any) -> float:
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(b)))


def _lvl_check() -> dict[str, float]:
    worst = {"m": 0.0, "k": 0.0, "k_ground": 0.0}
    for name in preset_names():
        cfg = get_preset(name).config
        a = assemble(lvl_instrument(cfg))
        worst["m"] = max(worst["m"], _rel(a.m, mass_matrix(cfg)))
        worst["k"] = max(worst["k"], _rel(a.k, stiffness_matrix(cfg)))
        worst["k_ground"] = max(worst["k_ground"], _rel(a.stiffness(ground=True),
                                                        ground_stiffness(cfg)))  # fmt: skip
    return worst


def _plate_on_presets() -> list[dict[str, Any]]:
    """The plate's lower horizontal resonance on every ground preset, both spike models."""
    rows = []
    for name, preset in GROUND_PRESETS.items():
        g = preset.ground.material(0)
        hz = {}
        for model in SPIKE_MODELS:
            m = plate_on_ground(g.vs_m_s, spike_model=model, density_kg_m3=g.density_kg_m3,
                                poisson=g.poisson)  # fmt: skip
            hz[model] = float(m.frequencies_hz[m.horizontal_resonances().indices[0]])
        inside = min(hz.values()) <= PUBLISHED_HZ <= max(hz.values())
        rows.append({"preset": name, "vs_m_s": g.vs_m_s, "density_kg_m3": g.density_kg_m3,
                     "horizontal_hz": hz, "brackets_published": inside})  # fmt: skip
    return rows


def _plate_text(sec: SectionResult) -> dict[str, Any]:
    """The geophone plate's paragraph and table; returns its results."""
    rows = _plate_on_presets()
    need = {m: vs_for_horizontal_hz(PUBLISHED_HZ, spike_model=m) for m in SPIKE_MODELS}
    span = {m: [vs_for_horizontal_hz(PUBLISHED_HZ, spike_model=m, mass_kg=w)
                for w in PLATE_MASS_RANGE_KG] for m in SPIKE_MODELS}  # fmt: skip
    sec.text(
        f"The geophone on a three-spike base plate of {PLATE_CITATION}, the case the paper "
        f"builds on (spikes {SPACING_RANGE_M[0] * 1000:g}-{SPACING_RANGE_M[1] * 1000:g} mm "
        f"apart, resonances of about {PUBLISHED_HZ:g} Hz): one rigid body of "
        f"{PLATE_MASS_KG:g} kg on spikes {SPACING_M * 1000:g} mm apart (the mass, its height "
        "and the spikes' size are assumptions: the paper gives none). The foot-impedance "
        "library has no laterally loaded spike, so a spike is bracketed between its top as "
        "a surface disk and a cylinder sunk its whole length (past the embedment formulas' "
        "range, flagged). Its lower horizontal resonance on each ground preset (as a half-space: "
        "a preset's layer is left out):"
    )
    sec.table(["ground preset", "Vs [m/s]", "surface spike [Hz]", "sunk spike [Hz]",
               f"brackets {PUBLISHED_HZ:g} Hz"],
              [[r["preset"], f"{r['vs_m_s']:g}", f"{r['horizontal_hz']['surface']:.1f}",
                f"{r['horizontal_hz']['sunk']:.1f}", "yes" if r["brackets_published"] else "no"]
               for r in rows])  # fmt: skip
    inside = [r["preset"] for r in rows if r["brackets_published"]]
    above = [r["preset"] for r in rows if min(r["horizontal_hz"].values()) > PUBLISHED_HZ]
    verdict = (
        f"a stiffness real grounds have: the bracket holds it on the presets {', '.join(inside)}"
        if inside else "on none of the ground presets"
    )  # fmt: skip
    sec.text(
        f"On a ground of {DENSITY_KG_M3:g} kg/m^3 and Poisson's ratio {POISSON:g}, "
        f"{PUBLISHED_HZ:g} Hz needs Vs between {need['sunk']:.3g} (sunk spike) and "
        f"{need['surface']:.3g} m/s (surface spike); the Vs goes as the square root of the "
        f"mass, so {PLATE_MASS_RANGE_KG[0]:g} to {PLATE_MASS_RANGE_KG[1]:g} kg moves the "
        f"bracket to {span['sunk'][0]:.3g}-{span['surface'][0]:.3g} and "
        f"{span['sunk'][1]:.3g}-{span['surface'][1]:.3g} m/s. The published resonance thus "
        f"asks for a soft ground, {verdict}. On "
        f"{', '.join(above) if above else 'no preset'} both spike models put it above; "
        "which soil they planted in, the paper does not say."
    )
    return {"presets": rows, "vs_for_published": need,
            "vs_for_published_by_mass": {"mass_kg": list(PLATE_MASS_RANGE_KG), **span}}  # fmt: skip


def tripod_figure(data: dict[str, Any]) -> Any:
    """The tripod's vertical mode against Vs, static and on the physical ground."""
    fig = new_figure((5.0, 3.3))
    ax = fig.subplots()
    ax.plot(data["vs_m_s"], data["static_hz"], "o-", label="static springs")
    ax.plot(data["vs_m_s"], data["damped_hz"], "s--", label="physical ground")
    ax.axhline(data["above_hz"], color="grey", lw=0.8, label="the paper's lower bound")
    ax.set_xlabel("Vs [m/s]")
    ax.set_ylabel("vertical mode [Hz]")
    ax.legend(fontsize="small")
    return fig


def other_instruments_section(ctx: Context) -> SectionResult:
    """Other instruments (module docstring)."""
    sec = SectionResult("other-instruments", "Other instruments: bodies and springs described")
    worst = _lvl_check()
    sec.text(
        "The general assembler builds the mass and stiffness matrices from a description of "
        "bodies and links alone. The LVL described so, on every preset, against the "
        f"hand-derived matrices of Sect. 4.1: largest relative difference {worst['m']:.1g} in "
        f"M, {worst['k']:.1g} in K and {worst['k_ground']:.1g} in K's ground part (two "
        "derivations of the same model)."
    )
    cfg = preset_config(LSA_CLOSED_PRESET)
    closed = instrument_modes(lsa_instrument(cfg, open_lsa=False)).frequencies_hz
    plain = instrument_modes(lvl_instrument(cfg)).frequencies_hz
    opened = instrument_modes(lsa_instrument(cfg))
    k_across, k_radial = lsa_stiffness()
    lift = math.sqrt(cfg.total_mass_kg / (cfg.total_mass_kg - LSA_MASS_KG))
    rows = [[f"{opened.frequencies_hz[j]:.3f}", opened.dominant(j)[0],
             f"{100 * opened.dominant(j)[1]:.1f} %"] for j in range(3)]  # fmt: skip
    sec.text(
        f"The Load Shunt Assembly (Sect. 3.1), modelled as a {LSA_MASS_KG * 1000:g} g mass (the "
        "tether's pinning mass, taken as what the fold carries: an assumption, the paper "
        "weighs no fold) on the ring at the first leg, on a point link with its axis radial, "
        "stiffness "
        f"{k_radial:.4g} N/m along it and {k_across:.4g} N/m across it, from the measured "
        f"{LSA_RADIAL_HZ:g} Hz (radial) and {LSA_TRANSVERSE_HZ:g} Hz (vertical and transverse) "
        "on a fixed base. Closed (rigid), it moves no frequency of Table 1 row 6 by more than "
        f"{_rel(closed, plain):.1g} (relative). Open, its three modes:"
    )
    sec.table(["frequency [Hz]", "dominant motion", "its energy share"], rows)
    plain_modes = instrument_modes(lvl_instrument(cfg))
    pair0 = plain_modes.frequencies_hz[list(plain_modes.horizontal_resonances().indices)]
    pair1 = opened.frequencies_hz[list(opened.horizontal_resonances().indices)]
    sec.text(
        "Above its own resonances the open LSA no longer moves with the platform: the model's "
        f"horizontal pair on preset {LSA_CLOSED_PRESET} (the configuration of Table 1 row 6) "
        f"rises from {pair0[0]:.2f} and {pair0[1]:.2f} Hz to "
        f"{pair1[0]:.2f} and {pair1[1]:.2f} Hz (a factor {pair1[0] / pair0[0]:.4f} and "
        f"{pair1[1] / pair0[1]:.4f}, against sqrt(M / (M - m)) = {lift:.4f}), and the mass "
        "off the axis splits it."
    )
    vs = TRIPOD_VS_M_S if not ctx.settings.quick else TRIPOD_VS_M_S[:2]
    tri = tripod_vertical(vs)
    need = vs_for_vertical_hz(TRIPOD_ABOVE_HZ)
    sec.text(
        f"The field tripod of {CITATION}, as the paper describes it against the LVL: "
        f"{MASS_SHARE:.3g} of the mass, the legs {SPACING_RATIO:g} times as far apart, cones "
        "twice as broad and shorter; half as long and without a disk are assumptions (the "
        "paper quantifies neither). Its vertical platform mode:"
    )
    sec.table(["Vs [m/s]", "static springs [Hz]", "physical ground [Hz]", "Q"],
              [[f"{v:g}", f"{s:.1f}", f"{d:.1f}", f"{q:.1f}"] for v, s, d, q in
               zip(tri.vs_m_s, tri.static_hz, tri.damped_hz, tri.q, strict=True)])  # fmt: skip
    sec.text(
        f"The paper reports a vertical resonance above {TRIPOD_ABOVE_HZ:g} Hz; the model puts "
        f"it at {TRIPOD_ABOVE_HZ:g} Hz only for Vs = {need:.3g} m/s under the cones, so any "
        "firmer ground puts it higher, as observed. Which frequency they saw, the paper does "
        "not say, and the tripod's springs and contact are not known: the model cannot be "
        "held to more than that bound."
    )
    plate = _plate_text(sec)
    lander = lander_modes(LANDER_VS_M_S)
    sec.text(
        f"A lander-sized deck ({MASS_KG:g} kg, InSight's, on three footpads of "
        f"{2 * FOOTPAD_RADIUS_M:g} m diameter, rigid legs): every spring is the ground's, so "
        f"every mode scales as Vs (from Vs {LANDER_VS_M_S[0]:g} to {LANDER_VS_M_S[-1]:g} m/s "
        f"its lowest mode goes from {lander.frequencies_hz[0, 0]:.3g} to "
        f"{lander.frequencies_hz[-1, 0]:.3g} Hz), the trend {TREND_CITATION} report. "
        "A real lander's legs and deck flex: where they are softer than the ground their "
        "own modes set its response, and these rigid-body frequencies are upper bounds."
    )
    sec.results["other_instruments"] = {
        "lvl_vs_hand_derived": worst,
        "lsa": {"closed_max_rel_change": _rel(closed, plain),
                "open_modes_hz": opened.frequencies_hz[:3].tolist(),
                "pair_before_hz": pair0.tolist(), "pair_open_hz": pair1.tolist(),
                "lift_predicted": lift},
        "tripod": {**tri.to_dict(), "vs_for_above_hz": need},
        "geophone_plate": plate,
        "lander": lander.to_dict(),
    }  # fmt: skip
    sec.figure(
        "field_tripod",
        "The field tripod's vertical mode against the ground's Vs: on the feet's static "
        "springs and on the physical ground; the line is the paper's lower bound",
        tripod_figure,
        {**tri.to_dict(), "above_hz": TRIPOD_ABOVE_HZ},
    )
    return sec

"""``seislvl invert mc`` and ``seislvl invert mcmc``: the ground parameters from two resonance
frequencies (Sect. 5.1.2)."""

from __future__ import annotations

import argparse
import warnings
from typing import Any

from seislvl.cli import invert_ground
from seislvl.cli.common import (
    FINITE,
    FREQ,
    FREQ_MAX_HZ,
    MAX_DRAWS,
    RADIUS,
    STIFF,
    add_command,
    add_config_args,
    add_json_arg,
    add_plot_arg,
    add_seed_arg,
    compact,
    config_from_args,
    instrument_from_args,
    number,
    refuse,
    renamed_fields,
)
from seislvl.cli.emit import CommandOutput
from seislvl.defaults import (
    FOOT_DISK_RADIUS_M,
    INSTRUMENT_DRAWS,
    INSTRUMENT_MCMC_STEPS,
    MC_DRAWS,
    MCMC_STEPS,
    PRIOR_C_G,
    PRIOR_KH_G,
    SIGMA_DIRECTION_DEG,
    SIGMA_FREQ_HZ,
)
from seislvl.errors import SeislvlDeprecationWarning

__all__ = ["METHODS", "legacy_argv", "register", "run_mc", "run_mcmc"]

#: The methods, each a sub-command: ``seislvl invert mc``, ``mcmc`` and ``ground`` (the
#: physical ground, :mod:`seislvl.cli.invert_ground`).
METHODS = ("mc", "mcmc", "ground")


def legacy_argv(arguments: list[str]) -> list[str]:
    """``seislvl invert [--method mc|mcmc] ...``, the form before the sub-commands, turned
    into ``seislvl invert mc|mcmc ...``, with a deprecation warning (one release)."""
    if (
        arguments[:1] != ["invert"]
        or len(arguments) == 1
        or arguments[1] in (*METHODS, "-h", "--help")
    ):
        return arguments  # the new form, or bare `invert`: its usage names the two methods
    rest, method = list(arguments[1:]), "mc"
    for k, a in enumerate(rest):
        if a == "--method" and k + 1 < len(rest):
            method = rest[k + 1]
            del rest[k : k + 2]
            break
        if a.startswith("--method="):
            method = a.split("=", 1)[1]
            del rest[k]
            break
    warnings.warn(
        f"seislvl invert --method {method} is deprecated: use seislvl invert {method}",
        SeislvlDeprecationWarning,
        stacklevel=2,
    )
    return ["invert", method, *rest]


def register(subparsers: Any) -> None:
    """Add ``seislvl invert mc`` and ``seislvl invert mcmc`` to ``subparsers``."""
    p = subparsers.add_parser(
        "invert",
        help="ground parameters from two resonance frequencies",
        description="Invert the two measured horizontal resonances for the ground "
        "stiffnesses (Eq. 18), by Monte Carlo draws (invert mc; its plot is Fig. 21's "
        "trade-off A/kh_g + B/C_g = 1) or by an emcee posterior (invert mcmc); or for the "
        "ground's physical properties, Vs, nu, density and damping, with priors (invert "
        "ground).",
        epilog="Example: seislvl invert mc --preset table1-1 --fx 45.4 --fy 45.4 "
        "--draws 100000 --plot fig21.png",
    )
    methods = p.add_subparsers(
        dest="method", required=True, metavar="mc|mcmc|ground", parser_class=type(p)
    )
    mc = add_command(
        methods,
        "mc",
        help="Monte Carlo draws kept within delta chi2 of the best (Eq. 18, Fig. 21)",
        description="Draw the ground parameters log-uniformly, keep those within delta chi2 "
        "of the best fit of the two frequencies (Eq. 18), and fit Fig. 21's trade-off "
        "A/kh_g + B/C_g = 1 (Eq. 19); per foot with --per-foot.",
        example="seislvl invert mc --preset table1-1 --fx 45.4 --fy 45.4 --draws 100000 "
        "--plot fig21.png",
        handler=run_mc,
        outputs={"plot": "plot"},
    )
    _shared(mc)
    mc.add_argument(
        "--draws",
        type=number(1, MAX_DRAWS, integer=True),
        help=f"number of draws, at most {compact(MAX_DRAWS)} (default {compact(MC_DRAWS)}; "
        f"with --instrument default {compact(INSTRUMENT_DRAWS)}, solved draw by draw)",
    )
    mc.add_argument(
        "--instrument",
        metavar="NAME|FILE.toml",
        help="invert for the ground springs of a described instrument (see `seislvl "
        "instruments`): kh_g, C_g (and kv_g with --kv-range) on every link to the ground, "
        "the pair of its body named platform, by the exact solver per draw (default: the "
        "LVL of the configuration, by the batched kernel)",
    )
    mc.add_argument(
        "--per-foot",
        action="store_true",
        help="six unknowns, kh_g and C_g per foot (default: the same ground under the three feet)",
    )
    mc.add_argument(
        "--kv-range",
        type=STIFF,
        nargs=2,
        metavar=("MIN", "MAX"),
        help="also draw kv_g, log-uniform in this range [N/m] (default: the configuration's kv_g)",
    )
    mc.add_argument(
        "--directions",
        type=FINITE,
        nargs=2,
        metavar=("DX", "DY"),
        help="measured mode azimuths [deg from +X, modulo 180] in the order of --fx --fy; "
        "they add ((model - measured) / sigma-dir)^2 to chi2.  They constrain the draws where "
        "the azimuths depend on the ground: per foot (--per-foot), or with legs of different "
        "lengths; with three equal legs and the same ground under each foot the azimuths are "
        "fixed by the inertia and only test the fit (default: none)",
    )
    mc.add_argument(
        "--sigma-dir",
        type=number(0.01, 90, what="[deg]"),
        help=f"with --directions: azimuth uncertainty [deg], 0.01-90 (default "
        f"{SIGMA_DIRECTION_DEG:g})",
    )
    mc.add_argument(
        "--dask",
        nargs="?",
        const="local",
        metavar="local|ADDRESS",
        help="split the draws over Dask workers, local ones when given bare or a scheduler "
        "ADDRESS (default: no Dask)",
    )
    mc.add_argument("--quiet", action="store_true", help="no progress bar (default: shown)")
    add_json_arg(mc, "the summary")
    add_plot_arg(mc, "with shared ground parameters: Fig. 21's trade-off")
    mcmc = add_command(
        methods,
        "mcmc",
        help="the emcee posterior of (kh_g, C_g) or (E, nu)",
        description="Sample the posterior of the ground parameters given the two "
        "frequencies (Eq. 18 as the likelihood, log-uniform priors) with emcee, in (kh_g, "
        "C_g) or in (E, nu) through Eq. 17, with shared ground under the three feet.",
        example="seislvl invert mcmc --preset table1-1 --fx 45.4 --fy 45.4 --parameters E_nu",
        handler=run_mcmc,
    )
    _shared(mcmc)
    mcmc.add_argument(
        "--parameters",
        choices=["kh_c", "E_nu"],
        default="kh_c",
        help="sample (kh_g, C_g), or (E, nu) through Eq. 17 (default kh_c)",
    )
    mcmc.add_argument(
        "--radius",
        type=RADIUS,
        help=f"with --parameters E_nu: foot disk radius [m] (default {FOOT_DISK_RADIUS_M:g})",
    )
    mcmc.add_argument(
        "--steps",
        type=number(30, 1_000_000, integer=True),
        help=f"steps per walker, a third of them burn-in (default {MCMC_STEPS}; with "
        f"--instrument default {INSTRUMENT_MCMC_STEPS}); the summary says whether the chain "
        "is longer than 50 autocorrelation times",
    )
    mcmc.add_argument(
        "--instrument",
        metavar="NAME|FILE.toml",
        help="sample the ground springs of a described instrument (see `seislvl "
        "instruments`; kh_c only, 16 walkers, the exact solver per sample; priors centred on "
        "its own springs unless given) (default: the LVL of the configuration)",
    )
    mcmc.add_argument("--quiet", action="store_true", help="no progress bar (default: shown)")
    add_json_arg(mcmc, "the summary")
    invert_ground.register(methods)


def _shared(p: argparse.ArgumentParser) -> None:
    """The options of both methods: the configuration, the data, the priors, the seed."""
    add_config_args(p)
    p.add_argument(
        "--fx",
        type=FREQ,
        required=True,
        help="measured resonance along the LVL's X axis (Table 1's f_x) [Hz], required; the "
        "model's pair and the data are compared sorted, so which is which does not change chi2",
    )
    p.add_argument(
        "--fy",
        type=FREQ,
        required=True,
        help="measured resonance along the LVL's Y axis (Table 1's f_y) [Hz], required",
    )
    p.add_argument(
        "--sigma",
        type=number(1e-4, FREQ_MAX_HZ, what="[Hz]"),
        default=SIGMA_FREQ_HZ,
        help=f"uncertainty of the frequencies [Hz], at least 1e-4 (default {SIGMA_FREQ_HZ:g}, "
        "Sect. 3.4)",
    )
    for name, (lo, hi), unit in (("kh", PRIOR_KH_G, "N/m"), ("c", PRIOR_C_G, "N m/rad")):
        p.add_argument(
            f"--{name}-range",
            type=STIFF,
            nargs=2,
            metavar=("MIN", "MAX"),
            help=f"log-uniform prior of {name}_g [{unit}] (default {compact(lo)} {compact(hi)})",
        )
    add_seed_arg(p)


def _priors(args: argparse.Namespace) -> Any:
    from seislvl.ground import Priors

    return Priors(
        kh_g=tuple(args.kh_range or PRIOR_KH_G),
        c_g=tuple(args.c_range or PRIOR_C_G),
        kv_g=tuple(args.kv_range) if getattr(args, "kv_range", None) else None,
    )


def run_mc(args: argparse.Namespace) -> CommandOutput:
    """``invert mc``: the Monte Carlo inversion (:func:`seislvl.ground.monte_carlo`)."""
    from seislvl.ground import monte_carlo

    if args.sigma_dir is not None and args.directions is None:
        raise refuse("--sigma-dir", args.sigma_dir, "only with --directions DX DY")
    if args.plot is not None and args.per_foot:
        raise refuse("--plot", args.plot, "only with shared ground parameters (Fig. 21)")
    if args.instrument is not None:
        return _run_instrument(args)
    res = monte_carlo(
        config_from_args(args),
        (args.fx, args.fy),
        sigma_hz=args.sigma,
        draws=MC_DRAWS if args.draws is None else args.draws,
        seed=args.seed,
        priors=_priors(args),
        per_foot=args.per_foot,
        progress=False if args.quiet else None,
        dask=args.dask,
        directions_deg=args.directions,
        sigma_direction_deg=(SIGMA_DIRECTION_DEG if args.sigma_dir is None else args.sigma_dir),
    )
    return CommandOutput.of(res)


def _run_instrument(args: argparse.Namespace) -> CommandOutput:
    """``invert mc --instrument`` (:mod:`seislvl.ground.instrument_inversion`)."""
    from seislvl.ground.instrument_inversion import instrument_monte_carlo

    for option, value in (("--per-foot", args.per_foot or None), ("--directions", args.directions),
                          ("--dask", args.dask)):  # fmt: skip
        if value is not None:
            raise refuse(option, value, "not with --instrument (shared springs, frequencies "
                         "only, in process)")  # fmt: skip
    instrument = instrument_from_args(args, config_from_args(args))
    priors = _instrument_priors(args, instrument)
    res = instrument_monte_carlo(
        instrument,
        (args.fx, args.fy),
        sigma_hz=args.sigma,
        draws=INSTRUMENT_DRAWS if args.draws is None else args.draws,
        seed=args.seed,
        priors=priors,
        progress=False if args.quiet else None,
    )
    return CommandOutput.of(res)


def run_mcmc(args: argparse.Namespace) -> CommandOutput:
    """``invert mcmc``: the emcee posterior (:func:`seislvl.ground.mcmc`)."""
    from seislvl.ground import mcmc

    if args.radius is not None and args.parameters != "E_nu":
        raise refuse("--radius", args.radius, "only with --parameters E_nu")
    if args.instrument is not None:
        return _run_instrument_mcmc(args)
    if args.parameters == "E_nu":
        for option, value in (("--kh-range", args.kh_range), ("--c-range", args.c_range)):
            if value is not None:
                raise refuse(option, value, "only with --parameters kh_c (E_nu samples E, nu)")
    res = mcmc(
        config_from_args(args),
        (args.fx, args.fy),
        sigma_hz=args.sigma,
        parameters=args.parameters,
        radius_m=FOOT_DISK_RADIUS_M if args.radius is None else args.radius,
        priors=_priors(args),
        seed=args.seed,
        progress=False if args.quiet else None,
        n_steps=MCMC_STEPS if args.steps is None else args.steps,
        burn=(MCMC_STEPS if args.steps is None else args.steps) // 3,
    )
    return CommandOutput.of(res, plots=())


def _run_instrument_mcmc(args: argparse.Namespace) -> CommandOutput:
    """``invert mcmc --instrument`` (:mod:`seislvl.ground.instrument_inversion`)."""
    from seislvl.ground.instrument_inversion import instrument_mcmc

    if args.parameters != "kh_c":
        raise refuse("--parameters", args.parameters, "kh_c with --instrument")
    instrument = instrument_from_args(args, config_from_args(args))
    res = instrument_mcmc(
        instrument,
        (args.fx, args.fy),
        sigma_hz=args.sigma,
        priors=_instrument_priors(args, instrument),
        n_steps=INSTRUMENT_MCMC_STEPS if args.steps is None else args.steps,
        seed=args.seed,
        progress=False if args.quiet else None,
    )
    return CommandOutput.of(res, plots=())


def _instrument_priors(args: argparse.Namespace, instrument: Any) -> Any:
    """The priors of an instrument's inversion: the ranges given, the others around its own
    springs (:func:`seislvl.ground.instrument_inversion.instrument_priors`)."""
    from seislvl.ground.instrument_inversion import instrument_priors

    kv = getattr(args, "kv_range", None)
    with renamed_fields({"prior kh_g": "--kh-range", "prior c_g": "--c-range",
                         "prior kv_g": "--kv-range"}):  # fmt: skip
        return instrument_priors(
            instrument, kh_g=tuple(args.kh_range) if args.kh_range else None,
            c_g=tuple(args.c_range) if args.c_range else None,
            kv_g=tuple(kv) if kv else None,
        )  # fmt: skip

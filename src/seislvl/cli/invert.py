"""``seislvl invert``: the ground parameters from two resonance frequencies (Sect. 5.1)."""

from __future__ import annotations

import argparse
from typing import Any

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
    number,
    refuse,
)
from seislvl.cli.emit import Result
from seislvl.defaults import (
    FOOT_DISK_RADIUS_M,
    MC_DRAWS,
    PRIOR_C_G,
    PRIOR_KH_G,
    SIGMA_DIRECTION_DEG,
    SIGMA_FREQ_HZ,
)

__all__ = ["register", "run"]

# The options that only some methods use default to None (so that a given one can be told
# from an unused default); their defaults are the library's, from seislvl.defaults.
DRAWS = MC_DRAWS
RADIUS_M = FOOT_DISK_RADIUS_M
KH_RANGE = PRIOR_KH_G
C_RANGE = PRIOR_C_G
SIGMA_DIR_DEG = SIGMA_DIRECTION_DEG


def register(subparsers: Any) -> None:
    """Add ``seislvl invert`` and its options to ``subparsers``."""
    p = add_command(
        subparsers,
        "invert",
        help="ground parameters from two resonance frequencies",
        description="Invert the two measured horizontal resonances for the ground "
        "stiffnesses (Eq. 18): Monte Carlo draws (--method mc; the plot is Fig. 21's "
        "trade-off A/kh_g + B/C_g = 1) or an emcee posterior (--method mcmc).",
        example="seislvl invert --preset table1-1 --fx 45.4 --fy 45.4 --draws 100000 "
        "--plot fig21.png",
        handler=run,
        outputs={"plot": "plot"},
    )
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
        type=number(0, FREQ_MAX_HZ, lo_open=True, what="[Hz]"),
        default=SIGMA_FREQ_HZ,
        help=f"uncertainty of the frequencies [Hz] (default {SIGMA_FREQ_HZ:g}, Sect. 3.4)",
    )
    p.add_argument(
        "--method",
        choices=["mc", "mcmc"],
        default="mc",
        help="mc: Monte Carlo draws kept within delta chi2 of the best (Eq. 18, Fig. 21); "
        "mcmc: the emcee posterior (default mc)",
    )
    p.add_argument(
        "--draws",
        type=number(1, MAX_DRAWS, integer=True),
        help=f"--method mc: number of draws, at most {compact(MAX_DRAWS)} "
        f"(default {compact(DRAWS)})",
    )
    p.add_argument(
        "--per-foot",
        action="store_true",
        help="--method mc: six unknowns, kh_g and C_g per foot (default: the same ground "
        "under the three feet)",
    )
    p.add_argument(
        "--parameters",
        choices=["kh_c", "E_nu"],
        help="--method mcmc: sample (kh_g, C_g), or (E, nu) through Eq. 17 (default kh_c)",
    )
    p.add_argument(
        "--radius",
        type=RADIUS,
        help=f"--parameters E_nu: foot disk radius [m] (default {RADIUS_M:g})",
    )
    for name, (lo, hi), unit in (("kh", KH_RANGE, "N/m"), ("c", C_RANGE, "N m/rad")):
        p.add_argument(
            f"--{name}-range",
            type=STIFF,
            nargs=2,
            metavar=("MIN", "MAX"),
            help=f"log-uniform prior of {name}_g [{unit}] (default {compact(lo)} {compact(hi)})",
        )
    p.add_argument(
        "--kv-range",
        type=STIFF,
        nargs=2,
        metavar=("MIN", "MAX"),
        help="--method mc: also draw kv_g, log-uniform in this range [N/m] (default: the "
        "configuration's kv_g)",
    )
    p.add_argument(
        "--directions",
        type=FINITE,
        nargs=2,
        metavar=("DX", "DY"),
        help="--method mc: measured mode azimuths [deg from +X, modulo 180] in the order of "
        "--fx --fy; they add ((model - measured) / sigma-dir)^2 to chi2.  They constrain the "
        "draws where the azimuths depend on the ground: per foot (--per-foot), or with legs "
        "of different lengths; with three equal legs and the same ground under each foot "
        "the azimuths are fixed by the inertia and only test the fit (default: none)",
    )
    p.add_argument(
        "--sigma-dir",
        type=number(0, 90, lo_open=True, what="[deg]"),
        help=f"with --directions: azimuth uncertainty [deg] (default {SIGMA_DIR_DEG:g})",
    )
    add_seed_arg(p)
    p.add_argument(
        "--dask",
        nargs="?",
        const="local",
        metavar="local|ADDRESS",
        help="--method mc: split the draws over Dask workers, local ones when given bare or "
        "a scheduler ADDRESS (default: no Dask)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar (default: shown)")
    add_json_arg(p, "the summary")
    add_plot_arg(p, "--method mc with shared ground: Fig. 21's trade-off")


def _check(args: argparse.Namespace) -> None:
    """Refuse every option the chosen method would not use."""
    if args.sigma_dir is not None and args.directions is None:
        raise refuse("--sigma-dir", args.sigma_dir, "only with --directions DX DY")
    if args.plot is not None and (args.per_foot or args.method == "mcmc"):
        raise refuse(
            "--plot",
            args.plot,
            "only with --method mc and shared ground parameters (the Fig. 21 trade-off)",
        )
    mc_only = {
        "--per-foot": args.per_foot or None,
        "--dask": args.dask,
        "--directions": args.directions,
        "--kv-range": args.kv_range,
        "--draws": args.draws,
    }
    mcmc_only = {"--parameters": args.parameters, "--radius": args.radius}
    if args.method == "mcmc":
        for option, value in mc_only.items():
            if value is not None:
                raise refuse(
                    option, value, "only with --method mc (the emcee sampler fits the two "
                    "frequencies with shared kh_g, C_g and the configuration's kv_g)",
                )  # fmt: skip
    else:
        for option, value in mcmc_only.items():
            if value is not None:
                raise refuse(option, value, "only with --method mcmc")
    if args.radius is not None and args.parameters != "E_nu":
        raise refuse("--radius", args.radius, "only with --parameters E_nu")
    if args.parameters == "E_nu":
        for option, value in (("--kh-range", args.kh_range), ("--c-range", args.c_range)):
            if value is not None:
                raise refuse(option, value, "only with --parameters kh_c (E_nu samples E, nu)")


def _priors(args: argparse.Namespace) -> Any:
    from seislvl.ground import Priors

    return Priors(
        kh_g=tuple(args.kh_range or KH_RANGE),
        c_g=tuple(args.c_range or C_RANGE),
        kv_g=tuple(args.kv_range) if args.kv_range else None,
    )


def _mcmc(args: argparse.Namespace) -> Result:
    from seislvl.ground import mcmc

    res = mcmc(
        config_from_args(args),
        (args.fx, args.fy),
        sigma_hz=args.sigma,
        parameters=args.parameters or "kh_c",
        radius_m=RADIUS_M if args.radius is None else args.radius,
        priors=_priors(args),
        seed=args.seed,
        progress=False if args.quiet else None,
    )
    return Result.of(res, plots=())


def run(args: argparse.Namespace) -> Result:
    """The ground parameters from the two frequencies (Monte Carlo or emcee)."""
    from seislvl.ground import monte_carlo

    _check(args)
    if args.method == "mcmc":
        return _mcmc(args)
    sigma_dir = SIGMA_DIR_DEG if args.sigma_dir is None else args.sigma_dir
    res = monte_carlo(
        config_from_args(args),
        (args.fx, args.fy),
        sigma_hz=args.sigma,
        draws=DRAWS if args.draws is None else args.draws,
        seed=args.seed,
        priors=_priors(args),
        per_foot=args.per_foot,
        progress=False if args.quiet else None,
        dask=args.dask,
        directions_deg=args.directions,
        sigma_direction_deg=sigma_dir,
    )
    return Result.of(res)

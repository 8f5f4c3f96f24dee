"""``seislvl invert ground``: the ground's physical properties (Vs, nu or Vp, density, its
damping, the legs' Q) from the resonance frequencies and their Q, with priors
(:func:`seislvl.frequency.joint.joint_inversion`)."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from seislvl.cli.common import (
    FREQ,
    FREQ_MAX_HZ,
    add_command,
    add_config_args,
    add_json_arg,
    add_plot_arg,
    add_seed_arg,
    config_from_args,
    instrument_from_args,
    number,
    refuse,
)
from seislvl.cli.emit import CommandOutput
from seislvl.defaults import INSTRUMENT_GROUND_DRAWS

__all__ = ["register", "run"]

_PRIORS = ("insight", "sect511", "none")


def register(methods: Any) -> None:
    """Add ``seislvl invert ground`` to the sub-commands of ``invert``."""
    p = add_command(
        methods,
        "ground",
        help="the ground's Vs, nu, density and damping from the frequencies (and Q)",
        description="Monte Carlo draws of the ground's physical properties from priors, or an "
        "emcee chain (--sampler mcmc), each solved on the physical ground (the feet's "
        "impedances) and weighted by the chi2 of the frequencies and, if given, their Q and "
        "directions; the median and 68 / 95 % intervals, the effective sample size (no "
        "interval below 50, or for a chain that has not converged), the predicted "
        "frequencies and Q against the data, and which parameters the data constrain.",
        example="seislvl invert ground --preset mars-nominal --ground-prior insight --fx 31.6 "
        "--fy 31.7 --sigma 0.2",
        handler=run,
        outputs={"plot": "plot"},
    )
    add_config_args(p)
    p.add_argument(
        "--ground-prior",
        default="insight",
        metavar="NAME|FILE.toml",
        help="priors: " + ", ".join(_PRIORS) + " (Brinkman et al. 2022; the paper's Sect. "
        "5.1.1; wide) or a TOML file (default insight)",
    )
    p.add_argument("--fx", type=FREQ, required=True, help="one measured resonance [Hz]")
    p.add_argument("--fy", type=FREQ, required=True, help="the other measured resonance [Hz]")
    p.add_argument(
        "--sigma",
        type=number(1e-4, FREQ_MAX_HZ, what="[Hz]"),
        nargs="+",
        default=[0.3],
        metavar="S",
        help="uncertainty of the frequencies [Hz]: one for both, or one each in the order of "
        "--fx --fy, e.g. the picks' (default 0.3, Sect. 3.4)",
    )
    p.add_argument(
        "--q",
        type=number(1e-3, 1e6, lo_open=True),
        nargs=2,
        metavar=("QX", "QY"),
        help="the measured Q of the two resonances (dimensionless), in the order of --fx --fy "
        "(default: none; a Q not given is left out of chi2)",
    )
    p.add_argument(
        "--sigma-q",
        type=number(1e-6, 1e6, lo_open=True),
        nargs=2,
        metavar=("SX", "SY"),
        help="with --q: their uncertainties (dimensionless; default: none, required with --q)",
    )
    p.add_argument(
        "--azimuth",
        type=number(-360.0, 360.0),
        nargs=2,
        metavar=("AX", "AY"),
        help="the directions of the two resonances' motion [deg from the LVL's x axis, "
        "modulo 180], in the order of --fx --fy; used where the feet differ (default: none)",
    )
    p.add_argument(
        "--sigma-deg",
        type=number(1e-3, 90.0, lo_open=True),
        nargs=2,
        metavar=("SX", "SY"),
        help="with --azimuth: their uncertainties [deg] (default: none, required with --azimuth)",
    )
    p.add_argument(
        "--sampler",
        choices=("mc", "mcmc"),
        default="mc",
        help="mc: draws from the priors weighted by the likelihood; mcmc: emcee's ensemble "
        "sampler with a convergence test (default mc)",
    )
    p.add_argument(
        "--walkers",
        type=number(4, 1024, integer=True),
        default=None,
        help="with --sampler mcmc: walkers, at least twice the free parameters (default 32)",
    )
    p.add_argument(
        "--steps",
        type=number(500, 1_000_000, integer=True),
        default=None,
        help="with --sampler mcmc: most steps; the chain stops once converged (default 20000)",
    )
    p.add_argument(
        "--draws",
        type=number(100, 1_000_000_000, integer=True),
        default=None,
        help="with --sampler mc: draws from the priors, 100 to 1e9, streamed in chunks "
        "(default 100000)",
    )
    p.add_argument(
        "--max-exact",
        type=number(10, 1_000_000, integer=True),
        default=None,
        help="most draws solved on the physical ground (default 100000 on a half-space, "
        "batched, about 0.2 ms each; 1500 on a layer, about 6 ms each)",
    )
    p.add_argument(
        "--dask",
        nargs="?",
        const="local",
        metavar="local|ADDRESS",
        help="with --sampler mc: run the chunks of draws on Dask workers, local ones when "
        "given bare or a scheduler ADDRESS; the same draws as in-process (default: no Dask)",
    )
    p.add_argument(
        "--instrument",
        metavar="NAME|FILE.toml",
        help="the ground under a described instrument (see `seislvl instruments`): every "
        f"draw solved by its damped pair, one at a time (--sampler mc, --draws default "
        f"{INSTRUMENT_GROUND_DRAWS}, at most 1e5; no --azimuth) (default: the LVL of the "
        "configuration, by its batched forward model)",
    )
    add_seed_arg(p)
    add_json_arg(p, "the summary")
    add_plot_arg(
        p,
        "the posterior of Vs; FILE_corner.png: the corner plot of the parameters; "
        "FILE_tf.png: the posterior-predictive transfer function (platform x per "
        "ground x) with its 68 / 95 %% bands, where intervals are reported",
    )


def run(args: argparse.Namespace) -> CommandOutput:
    """The joint inversion of the frequencies (and Q, and directions) for the ground."""
    from seislvl.frequency.joint import JointData, joint_inversion
    from seislvl.frequency.joint_mcmc import joint_mcmc
    from seislvl.frequency.joint_predictive import predictive_transfer
    from seislvl.ground.ground_priors import priors_from_text

    if len(args.sigma) not in (1, 2):
        raise refuse("--sigma", args.sigma, "one value, or two (one per frequency)")
    for a, b in (("q", "sigma_q"), ("azimuth", "sigma_deg")):
        if (getattr(args, a) is None) != (getattr(args, b) is None):
            given = a if getattr(args, a) is not None else b
            raise refuse(
                f"--{given.replace('_', '-')}",
                getattr(args, given),
                f"--{a.replace('_', '-')} and --{b.replace('_', '-')} together",
            )
    mc_only = {"--draws": args.draws, "--max-exact": args.max_exact, "--dask": args.dask}
    for option, value in mc_only.items():
        if value is not None and args.sampler != "mc":
            raise refuse(option, value, "only with --sampler mc")
    for option, value in (("--walkers", args.walkers), ("--steps", args.steps)):
        if value is not None and args.sampler != "mcmc":
            raise refuse(option, value, "only with --sampler mcmc")
    sigma = tuple(args.sigma) * (2 // len(args.sigma))
    data = JointData(
        (args.fx, args.fy), sigma,
        None if args.q is None else tuple(args.q),
        None if args.sigma_q is None else tuple(args.sigma_q),
        None if args.azimuth is None else tuple(args.azimuth),
        None if args.sigma_deg is None else tuple(args.sigma_deg),
    )  # fmt: skip
    priors = priors_from_text(args.ground_prior)
    config = config_from_args(args)
    if args.instrument is not None:
        return _instrument(args, data, priors, config)
    if args.sampler == "mcmc":
        result: Any = joint_mcmc(config, data, priors, walkers=args.walkers or 32,
                                 steps=args.steps or 20_000, seed=args.seed)  # fmt: skip
    else:
        result = joint_inversion(config, data, priors,
                                 draws=100_000 if args.draws is None else args.draws,
                                 seed=args.seed, max_exact=args.max_exact,
                                 dask=args.dask)  # fmt: skip
    out = CommandOutput.of(result)
    out.plots.append(("_corner", lambda: result.corner().figure))
    if any(v is not None for v in result.summary.values()):
        freq = np.linspace(PREDICTIVE_LOW_HZ, PREDICTIVE_TOP * max(data.freq_hz), 600)
        out.plots.append(("_tf", lambda: predictive_transfer(config, result, freq).plot().figure))
    return out


#: The posterior-predictive transfer function's band: from this frequency [Hz] to this many
#: times the higher measured resonance.
PREDICTIVE_LOW_HZ, PREDICTIVE_TOP = 1.0, 2.0


def _instrument(args: argparse.Namespace, data: Any, priors: Any, config: Any) -> CommandOutput:
    """``--instrument`` (:mod:`seislvl.frequency.instrument_joint`)."""
    from seislvl.frequency.instrument_joint import instrument_joint_inversion

    for option, value in (("--sampler", None if args.sampler == "mc" else args.sampler),
                          ("--max-exact", args.max_exact), ("--dask", args.dask),
                          ("--azimuth", args.azimuth)):  # fmt: skip
        if value is not None:
            raise refuse(option, value, "not with --instrument (every draw is solved by its "
                         "damped pair, in process; no directions)")  # fmt: skip
    if args.draws is not None and args.draws > 100_000:
        raise refuse("--draws", args.draws, "100 to 1e5 with --instrument")
    instrument = instrument_from_args(args, config)
    result = instrument_joint_inversion(
        instrument, data, priors,
        draws=INSTRUMENT_GROUND_DRAWS if args.draws is None else args.draws, seed=args.seed,
    )  # fmt: skip
    out = CommandOutput.of(result)
    out.plots.append(("_corner", lambda: result.corner().figure))
    if any(v is not None for v in result.summary.values()):
        from seislvl.frequency.joint_predictive import predictive_transfer

        freq = np.linspace(PREDICTIVE_LOW_HZ, PREDICTIVE_TOP * max(data.freq_hz), 600)
        out.plots.append(("_tf", lambda: predictive_transfer(
            None, result, freq, instrument=instrument).plot().figure))  # fmt: skip
    return out

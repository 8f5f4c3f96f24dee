"""``seislvl ground``: the Poulos & Davis stiffnesses of one foot (Eq. 17)."""

from __future__ import annotations

import argparse
from typing import Any

from seislvl.cli.common import (
    FINITE,
    RADIUS,
    SPEED,
    UsageError,
    add_command,
    add_json_arg,
    number,
    refuse,
)
from seislvl.cli.emit import CommandOutput
from seislvl.defaults import FOOT_DISK_RADIUS_M, POISSON_RATIO

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add ``seislvl ground`` and its options to ``subparsers``."""
    p = add_command(
        subparsers,
        "ground",
        help="Poulos & Davis stiffness of a foot (Eq. 17)",
        description="The horizontal, rocking and vertical stiffnesses of a rigid disk on an "
        "elastic half-space (Eq. 17), from Young's modulus or from the density and a wave "
        "speed.",
        example="seislvl ground --rho 1300 --v-p-modulus 110",
        handler=run,
    )
    g = p.add_mutually_exclusive_group()
    g.add_argument(
        "--E",
        type=number(0, 1e13, lo_open=True, what="[Pa]"),
        help="Young's modulus [Pa] (default: from --rho and a speed)",
    )
    p.add_argument(
        "--rho",
        type=number(0, 1e5, lo_open=True, what="[kg/m^3]"),
        help="density [kg/m^3], with --vs or --v-p-modulus (default: none)",
    )
    g.add_argument(
        "--vs", type=SPEED, help="shear-wave speed [m/s]: E = 2 rho Vs^2 (1+nu) (default: none)"
    )
    g.add_argument(
        "--v-p-modulus",
        dest="vp_modulus",
        type=SPEED,
        help="speed V [m/s] with rho V^2 the P-wave modulus (the paper's 13.8-35.3 MPa) "
        "(default: none)",
    )
    p.add_argument(
        "--nu",
        type=FINITE,
        default=POISSON_RATIO,
        help=f"Poisson's ratio (dimensionless; default {POISSON_RATIO:g})",
    )
    p.add_argument(
        "--radius",
        type=RADIUS,
        default=FOOT_DISK_RADIUS_M,
        help=f"foot disk radius [m] (default {FOOT_DISK_RADIUS_M:g})",
    )
    add_json_arg(p, "the stiffnesses")


def run(args: argparse.Namespace) -> CommandOutput:
    """The stiffnesses of one foot (Eq. 17, :func:`seislvl.ground.foot_stiffness`)."""
    from seislvl.ground import foot_stiffness

    if args.E is not None and args.rho is not None:
        raise refuse("--rho", args.rho, "only with --vs or --v-p-modulus, not with --E")
    if args.E is None and (args.rho is None or (args.vs is None) == (args.vp_modulus is None)):
        raise UsageError("give --E, or --rho with --vs (or --v-p-modulus)")
    return CommandOutput.of(
        foot_stiffness(
            nu=args.nu,
            youngs_modulus_pa=args.E,
            density_kg_m3=args.rho,
            vs_m_s=args.vs,
            p_modulus_speed_m_s=args.vp_modulus,
            radius_m=args.radius,
        ),
        plots=(),
    )

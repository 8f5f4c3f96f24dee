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
    """The stiffnesses of one foot (Eq. 17)."""
    from seislvl.ground import (
        plate_stiffness,
        stiffness_ratio,
        youngs_modulus_from_p_modulus_relation,
        youngs_modulus_from_vs,
    )

    out: dict[str, float] = {}
    if args.E is not None:
        if args.rho is not None:
            raise refuse("--rho", args.rho, "only with --vs or --v-p-modulus, not with --E")
        e = args.E
    elif args.rho is not None and args.vs is not None:
        e = youngs_modulus_from_vs(args.rho, args.vs, args.nu)
        out["E_from_vs_pa"] = e
    elif args.rho is not None and args.vp_modulus is not None:
        e = youngs_modulus_from_p_modulus_relation(args.rho, args.vp_modulus, args.nu)
        out["E_from_p_modulus_relation_pa"] = e
    else:
        raise UsageError("give --E, or --rho with --vs (or --v-p-modulus)")
    p = plate_stiffness(e, args.nu, radius_m=args.radius)
    out.update(
        {
            "E_pa": float(e),
            "nu": args.nu,
            "radius_m": args.radius,
            "kh_g_n_m": float(p.kh_n_m),
            "c_g_n_m_rad": float(p.c_n_m_rad),
            "kv_g_n_m": float(p.kv_n_m),
            "kh_over_c_rad_m2": float(stiffness_ratio(args.nu, radius_m=args.radius)),
        }
    )
    return CommandOutput(data=out, lines=[f"{_LABELS[k]:58s} {v:.5g}" for k, v in out.items()])


#: What each number is, with its unit, for the text output (the JSON keeps the names).
_LABELS = {
    "E_from_vs_pa": "Young's modulus from 2 rho Vs^2 (1 + nu) [Pa]",
    "E_from_p_modulus_relation_pa": "Young's modulus from rho V^2 as the P-wave modulus [Pa]",
    "E_pa": "Young's modulus used [Pa]",
    "nu": "Poisson's ratio",
    "radius_m": "foot (disk) radius [m]",
    "kh_g_n_m": "horizontal stiffness of one foot kh_g (Eq. 17) [N/m]",
    "c_g_n_m_rad": "torque stiffness of one foot C_g (Eq. 17) [N m/rad]",
    "kv_g_n_m": "vertical stiffness of one foot kv_g [N/m]",
    "kh_over_c_rad_m2": "kh_g / C_g [rad/m^2]",
}

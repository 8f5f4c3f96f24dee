"""The ground: plate and half-space stiffness, the certified forward kernel, Monte Carlo and MCMC
inversion and the Monte Carlo uncertainty of a run (Sect. 5.1).
"""

from __future__ import annotations

from seislvl.ground.forward import (
    ForwardGeometry,
    HorizontalModes,
    forward_geometry,
    horizontal_frequencies,
    horizontal_modes,
)
from seislvl.ground.inversion import (
    DELTA_CHI2_95,
    CurveCheck,
    Priors,
    TradeOff,
    chi2,
    direction_chi2,
    fit_trade_off,
)
from seislvl.ground.link_loss import LinkLoss
from seislvl.ground.mcmc import (
    MCMCResult,
    mcmc,
)
from seislvl.ground.monte_carlo import (
    KEEP_CHI2,
    MonteCarloResult,
    monte_carlo,
)
from seislvl.ground.plate import (
    FOOT_DISK_RADIUS_M,
    GroundModuli,
    PlateStiffness,
    foot_stiffness,
    moduli_from_plate,
    plate_stiffness,
    stiffness_ratio,
    youngs_modulus_from_p_modulus_relation,
    youngs_modulus_from_vs,
)
from seislvl.ground.split_half import MIN_HALF_ACCEPTED, split_half

__all__ = [
    "DELTA_CHI2_95",
    "FOOT_DISK_RADIUS_M",
    "KEEP_CHI2",
    "MIN_HALF_ACCEPTED",
    "CurveCheck",
    "ForwardGeometry",
    "GroundModuli",
    "HorizontalModes",
    "LinkLoss",
    "MCMCResult",
    "MonteCarloResult",
    "PlateStiffness",
    "Priors",
    "TradeOff",
    "chi2",
    "direction_chi2",
    "fit_trade_off",
    "foot_stiffness",
    "forward_geometry",
    "horizontal_frequencies",
    "horizontal_modes",
    "mcmc",
    "moduli_from_plate",
    "monte_carlo",
    "plate_stiffness",
    "split_half",
    "stiffness_ratio",
    "youngs_modulus_from_p_modulus_relation",
    "youngs_modulus_from_vs",
]

# %% [markdown]
# # Ground stiffness from two measured resonance frequencies
#
# A user has measured the LVL's two horizontal resonances on some ground (here 36.0 and
# 35.2 Hz, +-0.3 Hz as in Sect. 3.4) with the legs of Table 1 row 3 (unequal legs on sand:
# on equal legs with the same ground under each foot the pair is nearly degenerate and
# cannot split by almost 1 Hz).  The Monte Carlo
# inversion of Sect. 5.1 (Eq. 18, Fig. 21) draws the foot-ground horizontal stiffness k_h^g
# and torque C_h^g log-uniformly, keeps the draws within the 95 % chi2 region, and fits the
# trade-off curve A/k_h^g + B/C_h^g = 1 along which the two trade.  Seed 0: the same seed
# gives the same numbers.
#
# Run: `python examples/invert_two_frequencies.py [OUT_DIR]`.  Writes
# `invert_two_frequencies.png`.

# %%
import dataclasses
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import numpy as np

from seislvl import eigenmodes, get_preset
from seislvl.ground import monte_carlo
from seislvl.plotting import plot_trade_off

out_dir = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(".")
out_dir.mkdir(parents=True, exist_ok=True)
measured_hz = (36.0, 35.2)
config = get_preset("table1-3").config  # masses and legs of Table 1 row 3

r = monte_carlo(config, measured_hz, sigma_hz=0.3, draws=100_000, seed=0, progress=False)
kh, cg = r.kh_g[r.accepted], r.c_g[r.accepted]
print(f"draws accepted (95 % region): {r.accepted.sum()} of {r.n_draws}")
fits = "fits" if r.chi2_min < 5.99 else "does NOT fit"
print(f"chi2_min {r.chi2_min:.2f}: the model {fits} both frequencies (95 % limit 5.99)")
print(f"accepted kh_g: {kh.min():.3g} to {kh.max():.3g} N/m")
print(f"accepted C_g: {cg.min():.3g} to {cg.max():.3g} N m/rad")
t = r.trade_off
print(
    f"trade-off curve (Eq. 19): A = {t.a_n_m:.3g} +- {t.a_err:.2g} N/m, "
    f"B = {t.b_n_m_rad:.3g} +- {t.b_err:.2g} N m/rad"
)

# %% [markdown]
# ## Check: a point of the accepted region gives the measured frequencies back

# %%
k = int(np.argmin(r.chi2[r.accepted]))
check = eigenmodes(dataclasses.replace(config, kh_g=float(kh[k]), c_g=float(cg[k])))
freqs = " / ".join(f"{x:.2f}" for x in check.horizontal_frequencies_hz)
print(f"forward model at the best accepted point: {freqs} Hz")

ax = plot_trade_off(r)
path = out_dir / "invert_two_frequencies.png"
ax.figure.savefig(path, dpi=120)
print(f"wrote {path}")

# %% [markdown]
# # Fig. 13 from scratch
#
# The LVL flight model on the MPS floor coating (Table 1, row 1; Fayon et al. 2018,
# Fig. 13): the configuration is written out field by field from the paper's numbers
# (Table 2 masses and inertias, Table 1 leg lengths, the Fig. 13 caption's fitted Q,
# k_h^g and C_h^g, the paper's k_v^g = 1e6 N/m of Fig. 10), then the 21-DOF eigenmodes
# (Eqs. 1-13) and the horizontal transfer functions (Eq. 14) are computed and drawn
# against the resonances measured in Table 1 (45.4 Hz on X and on Y).
#
# Run: `python examples/fig13_from_scratch.py [OUT_DIR]`.  Writes `fig13_from_scratch.png`.

# %%
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from seislvl import LVLConfig, eigenmodes, get_preset
from seislvl.frequency import frequency_response

out_dir = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(".")
out_dir.mkdir(parents=True, exist_ok=True)

config = LVLConfig(
    total_mass_kg=9.082,  # Table 2
    total_inertia_kg_m2=((0.237, -0.012, -0.002), (-0.012, 0.244, -0.001), (-0.002, -0.001, 0.108)),
    leg_lengths_m=(0.0755, 0.0755, 0.0755),  # Table 1 row 1
    kv_p=(3.3e6,) * 3,  # Table 2
    kv_g=(1e6,) * 3,  # Fig. 10, Fig. 12 caption
    kh_g=(3.15e5,) * 3,  # Fig. 13 caption
    c_g=(3.7e4,) * 3,  # Fig. 13 caption
    q=33.0,  # Fig. 13 caption
)
same = config == get_preset("fig13").config
print(f"configuration written out equals the fig13 preset: {same}")

# %% [markdown]
# ## Eigenmodes: the two horizontal resonances

# %%
modes = eigenmodes(config)
fx, fy = modes.horizontal_frequencies_hz
print(f"horizontal resonances: {fx:.2f} and {fy:.2f} Hz (Table 1 row 1 measured 45.4 / 45.4 Hz)")
for k in modes.horizontal_pair():
    print(f"  mode {k + 1}: {modes.frequencies_hz[k]:.2f} Hz, {modes.labels[k]}")

# %% [markdown]
# ## Horizontal transfer functions (Fig. 13)

# %%
f = np.linspace(20.0, 70.0, 2001)
h = frequency_response(config, f)  # (6 platform outputs, 3 ground inputs, n_freq)
gx = np.abs(h.get("platform x", "ground x"))
gy = np.abs(h.get("platform y", "ground y"))
peak_x, peak_y = f[np.argmax(gx)], f[np.argmax(gy)]
print(f"transfer-function peaks: x {peak_x:.2f} Hz (gain {gx.max():.1f}), y {peak_y:.2f} Hz")

fig, axes = plt.subplots(2, 1, figsize=(6, 5), sharex=True, layout="constrained")
for ax, g, name in zip(axes, (gx, gy), ("x", "y"), strict=True):
    ax.semilogy(f, g, color="tab:red", label="model")
    ax.axvline(45.4, color="tab:blue", ls="--", label="measured resonance (Table 1)")
    ax.set_ylabel(f"gain, {name} axis")
    ax.legend(fontsize="small")
axes[-1].set_xlabel("frequency [Hz]")
fig.suptitle("Fig. 13: LVL FM on the floor coating, Q = 33", fontsize="medium")
path = out_dir / "fig13_from_scratch.png"
fig.savefig(path, dpi=120)
print(f"wrote {path}")

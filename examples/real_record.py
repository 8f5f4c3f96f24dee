# %% [markdown]
# # A real InSight record, and a record where the LVL resonances can be seen
#
# The marsquake S0173a as the VBB recorded it (XB.ELYSE.03.BHU/BHV/BHW, 10 sps, raw counts)
# is read, corrected for the instrument response and rotated from U/V/W to Z/N/E with the
# StationXML inventory (ObsPy).  Its PSD goes up to the Nyquist frequency, 5 Hz; the LVL
# horizontal resonances that the model predicts (45 Hz for the Fig. 13 configuration, Fayon
# et al. 2018, Sect. 3.4) lie far above it, so they cannot be in this record (Sect. 6: the
# SEIS FIR decimation removes them).  A synthetic 100 sps SP-like record of ambient noise
# through the LVL model shows the same analysis where the resonances are in band.
#
# Run: `python examples/real_record.py [OUT_DIR]` with the InSight files found through
# `SEISLVL_DATA` (or `../shared/data/insight` in a checkout).  Writes two PNG figures.

# %%
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import obspy

from seislvl import eigenmodes, get_preset
from seislvl.data import data_file
from seislvl.records import (
    check_band,
    pick_from_psd,
    prepare_record,
    record_psd,
    synthetic_lab_record,
)

out_dir = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(".")
out_dir.mkdir(parents=True, exist_ok=True)
config = get_preset("fig13").config
predicted = eigenmodes(config).horizontal_frequencies_hz
print(f"predicted LVL resonances (fig13): {predicted[0]:.2f} and {predicted[1]:.2f} Hz")

# %% [markdown]
# ## The S0173a record: read, remove the response, rotate with the inventory

# %%
inventory = obspy.read_inventory(str(data_file("XB.ELYSE.03.BH_inventory.xml")))
raw = obspy.read(str(data_file("XB.ELYSE.03.BH_S0173a_raw.mseed")))
record = prepare_record(raw, inventory, remove_response=True)
for step in record.steps:
    print(f"done: {step}")
fs = record.stream[0].stats.sampling_rate
check = check_band((1.0, fs / 2), fs, predicted, model="preset fig13")
print(f"S0173a: {check.statement}")
ax = record.psd(segment_s=100.0).plot(predicted_hz=predicted).ax
ax.set_title("S0173a, VBB Z/N/E (10 sps): LVL resonances out of band")
ax.figure.savefig(out_dir / "real_record_s0173a.png", dpi=110)

# %% [markdown]
# ## A synthetic 100 sps SP-like record: the resonances are below its 50 Hz Nyquist frequency

# %%
synthetic = synthetic_lab_record(config, hours=0.25, fs_hz=100.0, seed=3)
check = check_band((20.0, 50.0), 100.0, predicted, model="preset fig13")
print(f"synthetic 100 sps: {check.statement}")
picks = pick_from_psd(synthetic.test, band_hz=check.band_hz)
for f0, prom, flags in zip(picks.freq_hz, picks.prominence, picks.flags, strict=True):
    status = ", ".join(flags) if flags else "not flagged"
    print(f"pick {f0:.2f} Hz, prominence {prom:.0f} ({status})")
# unit-variance ground noise: the samples are in arbitrary units
ax = record_psd(synthetic.test, units="a.u.").plot(picks=picks, predicted_hz=predicted).ax
ax.set_title("synthetic 100 sps record on the LVL: resonances in band")
ax.figure.savefig(out_dir / "real_record_synthetic_100sps.png", dpi=110)

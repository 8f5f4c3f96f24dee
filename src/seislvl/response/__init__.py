"""Instrument response: the LVL as a response stage, StationXML export, SEIS decimation, removal,
FDSN fetch.
"""

from __future__ import annotations

from seislvl.response.stage import (
    ChannelResponse,
    LVLExport,
    LVLPolesZeros,
    append_lvl_stage,
    apply_lvl_response,
    channel_lvl_response,
    decimate_like_seis,
    fetch_inventory,
    fetch_waveforms,
    fir_stages,
    ground_to_counts,
    lvl_channel_export,
    lvl_poles_zeros,
    lvl_response_stage,
    minimal_poles_zeros,
    read_channel_response,
    remove_lvl_response,
    sensor_for_channel,
    verify_lvl_response,
    write_lvl_inventory,
)

__all__ = [
    "ChannelResponse",
    "LVLExport",
    "LVLPolesZeros",
    "append_lvl_stage",
    "apply_lvl_response",
    "channel_lvl_response",
    "decimate_like_seis",
    "fetch_inventory",
    "fetch_waveforms",
    "fir_stages",
    "ground_to_counts",
    "lvl_channel_export",
    "lvl_poles_zeros",
    "lvl_response_stage",
    "minimal_poles_zeros",
    "read_channel_response",
    "remove_lvl_response",
    "sensor_for_channel",
    "verify_lvl_response",
    "write_lvl_inventory",
]

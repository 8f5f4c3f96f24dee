"""Instrument response: the LVL as poles and zeros and as a response stage, StationXML export
and verification, SEIS decimation, application and removal, FDSN fetch.
"""

from __future__ import annotations

from seislvl.response.channel import (
    VBB_BAND_CODES,
    ChannelResponse,
    channel_lvl_response,
    ground_to_counts,
    layout_without_gravity,
    read_channel_response,
    sensor_for_channel,
)
from seislvl.response.decimation import (
    decimate_like_seis,
    fir_stages,
)
from seislvl.response.export import (
    LVLExport,
    lvl_channel_export,
    write_lvl_inventory,
)
from seislvl.response.fdsn import (
    fetch_inventory,
    fetch_waveforms,
)
from seislvl.response.poles_zeros import (
    LVLPolesZeros,
    lvl_poles_zeros,
    lvl_state_space,
    minimal_poles_zeros,
    zpk_response,
)
from seislvl.response.removal import (
    apply_lvl_response,
    remove_lvl_response,
)
from seislvl.response.stage import (
    append_lvl_stage,
    lvl_response_stage,
)
from seislvl.response.verify import (
    VERIFIED_BY,
    ResponseCheck,
    verify_lvl_response,
)

__all__ = [
    "VBB_BAND_CODES",
    "VERIFIED_BY",
    "ChannelResponse",
    "LVLExport",
    "LVLPolesZeros",
    "ResponseCheck",
    "append_lvl_stage",
    "apply_lvl_response",
    "channel_lvl_response",
    "decimate_like_seis",
    "fetch_inventory",
    "fetch_waveforms",
    "fir_stages",
    "ground_to_counts",
    "layout_without_gravity",
    "lvl_channel_export",
    "lvl_poles_zeros",
    "lvl_response_stage",
    "lvl_state_space",
    "minimal_poles_zeros",
    "read_channel_response",
    "remove_lvl_response",
    "sensor_for_channel",
    "verify_lvl_response",
    "write_lvl_inventory",
    "zpk_response",
]

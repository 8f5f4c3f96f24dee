"""Records: synthetic lab records, spectra, resonance picking and tracking (Sects. 2.3, 6)."""

from __future__ import annotations

from seislvl.records.resonance import (
    BandCheck,
    PreparedRecord,
    RelativeTransfer,
    ResonancePicks,
    ResonanceTrack,
    WindowedTransfer,
    alignment_angle,
    check_band,
    check_streams,
    pick_from_psd,
    pick_from_transfer,
    prepare_record,
    record_span,
    relative_transfer,
    relative_transfer_from_files,
    rotate_horizontal,
    track_resonances,
)
from seislvl.records.synthetic import (
    HISTORY_S,
    SyntheticRecord,
    coloured_noise,
    lab_record_blocks,
    synthetic_lab_record,
    write_lab_record,
)

__all__ = [
    "HISTORY_S",
    "BandCheck",
    "PreparedRecord",
    "RelativeTransfer",
    "ResonancePicks",
    "ResonanceTrack",
    "SyntheticRecord",
    "WindowedTransfer",
    "alignment_angle",
    "check_band",
    "check_streams",
    "coloured_noise",
    "lab_record_blocks",
    "pick_from_psd",
    "pick_from_transfer",
    "prepare_record",
    "record_span",
    "relative_transfer",
    "relative_transfer_from_files",
    "rotate_horizontal",
    "synthetic_lab_record",
    "track_resonances",
    "write_lab_record",
]

"""Records: synthetic lab records, spectra, resonance picking and tracking (Sects. 3.3-3.4, 6)."""

from __future__ import annotations

from seislvl.records.analysis import (
    PickInversion,
    ResonanceAnalysis,
    analyse_records,
    invert_picks,
)
from seislvl.records.analysis_files import (
    analyse_psd_file,
    analyse_record_files,
)
from seislvl.records.band import (
    BandCheck,
    check_band,
)
from seislvl.records.files import (
    WindowedTransfer,
    record_span,
    relative_transfer_from_files,
)
from seislvl.records.lab_size import (
    LAB_RECORD_BYTES_PER_SAMPLE,
    LAB_RECORD_MAX_SAMPLES,
    check_lab_record_size,
    warn_above_nyquist,
)
from seislvl.records.picking import (
    MAX_SUB_WINDOWS_LEFT_OUT,
    MIN_PICK_COHERENCE,
    MIN_PROMINENCE,
    ResonancePicks,
    pick_from_psd,
    pick_from_transfer,
    pick_quality,
)
from seislvl.records.prepare import (
    PreparedRecord,
    prepare_record,
)
from seislvl.records.psd import RecordPSD, record_psd
from seislvl.records.reading import read_record
from seislvl.records.relative import (
    ALIGNMENT_BAND_HZ,
    RelativeTransfer,
    alignment_angle,
    relative_transfer,
)
from seislvl.records.sources import SourceAnalysis, analyse_sources, read_inventory
from seislvl.records.spectra import MIN_SEGMENTS_PSD, MIN_SEGMENTS_TRANSFER, SUB_WINDOWS
from seislvl.records.streams import (
    channel_component,
    check_streams,
    rotate_horizontal,
    turn_horizontal,
)
from seislvl.records.synthetic import (
    SyntheticRecord,
    coloured_noise,
    synthetic_lab_record,
    write_lab_record,
)
from seislvl.records.tracking import ResonanceTrack, track_resonances

__all__ = [
    "ALIGNMENT_BAND_HZ",
    "LAB_RECORD_BYTES_PER_SAMPLE",
    "LAB_RECORD_MAX_SAMPLES",
    "MAX_SUB_WINDOWS_LEFT_OUT",
    "MIN_PICK_COHERENCE",
    "MIN_PROMINENCE",
    "MIN_SEGMENTS_PSD",
    "MIN_SEGMENTS_TRANSFER",
    "SUB_WINDOWS",
    "BandCheck",
    "PickInversion",
    "PreparedRecord",
    "RecordPSD",
    "RelativeTransfer",
    "ResonanceAnalysis",
    "ResonancePicks",
    "ResonanceTrack",
    "SourceAnalysis",
    "SyntheticRecord",
    "WindowedTransfer",
    "alignment_angle",
    "analyse_psd_file",
    "analyse_record_files",
    "analyse_records",
    "analyse_sources",
    "channel_component",
    "check_band",
    "check_lab_record_size",
    "check_streams",
    "coloured_noise",
    "invert_picks",
    "pick_from_psd",
    "pick_from_transfer",
    "pick_quality",
    "prepare_record",
    "read_inventory",
    "read_record",
    "record_psd",
    "record_span",
    "relative_transfer",
    "relative_transfer_from_files",
    "rotate_horizontal",
    "synthetic_lab_record",
    "track_resonances",
    "turn_horizontal",
    "warn_above_nyquist",
    "write_lab_record",
]

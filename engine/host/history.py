"""The relaxation history (one record per solver step) as CSV text, for export and the demo.

Records are dicts with the fields of ``engine.droplet.StepRecord`` (``as_dict()``); the host keeps
them as plain dicts so that they survive a save and reload as JSON on the object.
"""
from __future__ import annotations

import csv
import io
from typing import Iterable

HISTORY_FIELDS = ("step", "energy", "volume", "volume_rel_error", "contact_angle_deg", "residual", "wall_s")


def history_csv(records: Iterable[dict]) -> str:
    """CSV text: a header of HISTORY_FIELDS and one row per record (full float precision)."""
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=list(HISTORY_FIELDS), extrasaction="ignore", lineterminator="\n")
    writer.writeheader()
    for record in records:
        missing = [name for name in HISTORY_FIELDS if name not in record]
        if missing:
            raise ValueError(f"history: record lacks {', '.join(missing)}")
        writer.writerow({k: repr(record[k]) if isinstance(record[k],
                                                          float) else record[k] for k in HISTORY_FIELDS})
    return out.getvalue()

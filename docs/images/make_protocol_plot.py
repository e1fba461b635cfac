"""Makes docs/images/protocol_plot.png: the picture droplet.protocol shows in Blender (engine.host's
numpy rasteriser), for a hysteresis loop: advancing 110, receding 70 degrees on a uniform substrate,
the volume raised from a hemisphere's to 3x and back down to 0.5x.

    .venv/bin/python docs/images/make_protocol_plot.py docs/images/protocol_plot.png
"""
import struct
import sys
import zlib
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from engine.droplet import spherical_cap  # noqa: E402
from engine.droplet.protocol import run_protocol  # noqa: E402
from engine.host import jump_volumes, protocol_plot  # noqa: E402
from engine.substrate import uniform_substrate  # noqa: E402


def write_png(path: str, rgba: np.ndarray) -> None:
    """8-bit RGBA PNG (row 0 at the top)."""
    a = np.clip(np.rint(rgba * 255), 0, 255).astype(np.uint8)
    raw = b"".join(b"\x00" + row.tobytes() for row in a)

    def chunk(tag, body):
        return struct.pack(">I", len(body)) + tag + body + struct.pack(">I", zlib.crc32(tag + body) & 0xFFFFFFFF)
    header = struct.pack(">IIBBBBB", a.shape[1], a.shape[0], 8, 6, 0, 0, 0)
    Path(path).write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9))
                           + chunk(b"IEND", b""))


drop = spherical_cap(16, base_radius=1.0, contact_angle=90.0).with_physics(
    contact_line="free", substrate=uniform_substrate(90.0, 110.0, 70.0))
v0 = drop.physics.volume
volumes = np.r_[np.linspace(v0, 3 * v0, 9), np.linspace(3 * v0, 0.5 * v0, 11)[1:]]
p = run_protocol(drop, volumes)
s = p.states
img = protocol_plot([x["volume"] for x in s], [x["contact_angle_deg"]["mean"] for x in s],
                    [x["base_radius"]["mean"] for x in s], [x["contact_angle_deg"]["min"] for x in s],
                    [x["contact_angle_deg"]["max"] for x in s], jumps=jump_volumes(p.jumps))
write_png(sys.argv[1], img)
print("wrote", sys.argv[1], len(s), "states", len(p.jumps), "jumps")

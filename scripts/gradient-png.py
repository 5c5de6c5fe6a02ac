#!/usr/bin/env python3
"""Write fixtures/gradient.png: a 64 x 4 grey ramp, black at the left
edge's pixel column to white at the right's (column k is round(255 k / 63)),
the picture the image-field fixture maps onto tile heights. Standard
library only, so it runs on a fresh machine; the file it writes is
committed, and tests/fixtures.rs checks its pixels."""
import struct
import sys
import zlib
from pathlib import Path

W, H = 64, 4


def chunk(kind: bytes, data: bytes) -> bytes:
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))


def main() -> None:
    row = bytes(round(255 * k / (W - 1)) for k in range(W))
    raw = b"".join(b"\x00" + row for _ in range(H))  # filter 0 per row
    png = (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 0, 0, 0, 0))  # 8-bit grey
        + chunk(b"IDAT", zlib.compress(raw, 9))
        + chunk(b"IEND", b"")
    )
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).parent.parent / "fixtures" / "gradient.png"
    out.write_bytes(png)
    print(f"wrote {out} ({len(png)} bytes)")


if __name__ == "__main__":
    main()

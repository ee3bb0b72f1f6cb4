#!/usr/bin/env python3
"""Writes packed_orm.png, a 64 x 64 packed occlusion-roughness-metallic texture (glTF 2.0
section 3.9.3: R occlusion, G roughness, B metallic, linear 8-bit) for packed.json: R is
0.25..1 in horizontal bands, G 0.1..0.9 in vertical bands, B 0 or 1 on a 4 x 4 checker, so
that each channel varies where the others are constant and a value read from the wrong
channel (orm-channels-swapped) changes the image. Plumb's own, same licence as plumb.
Usage: make_packed_orm.py packed_orm.png"""
import struct
import sys
import zlib

N = 64


def texel(x, y):
    r = 0.25 + 0.75 * ((y * 5) // N) / 4.0
    g = 0.1 + 0.8 * ((x * 6) // N) / 5.0
    b = 1.0 if ((x * 4 // N) + (y * 4 // N)) % 2 == 0 else 0.0
    return bytes(int(round(255 * c)) for c in (r, g, b))


def chunk(kind, data):
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)


rows = b"".join(b"\0" + b"".join(texel(x, y) for x in range(N)) for y in range(N))
png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", N, N, 8, 2, 0, 0, 0)) +
       chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b""))
with open(sys.argv[1], "wb") as f:
    f.write(png)

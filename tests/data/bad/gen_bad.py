#!/usr/bin/env python3
"""Writes the hostile files of tests/data/bad/ (run from that folder).

Each is a file a decoder has been known to choke on (exrs keeps a corpus
of such: huge sizes, truncated offset tables, DWA sections claiming
terabytes; image-rs's HDR decoder had no allocation limit). Every one must
be refused with a message naming it, within the allocation cap
(tests/app/input/alloc_cap.rs, tests/core/probe/input.rs). Files that the fuzzer found
are added beside these, named fuzz-<decoder>-<case>-<seed>.
"""
import struct, zlib

def attr(name, kind, value):
    return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(value)) + value

def chlist(channels):
    out = b""
    for name, ptype in channels:
        out += name.encode() + b"\0" + struct.pack("<iB3xii", ptype, 0, 1, 1)
    return out + b"\0"

def box(x0, y0, x1, y1):
    return struct.pack("<iiii", x0, y0, x1, y1)

HALF, FLOAT = 1, 2

def exr_header(width, height, channels=(("B", HALF), ("G", HALF), ("R", HALF)), compression=0, tiles=None, display=None):
    flags = 2 | (0x200 if tiles else 0)
    h = struct.pack("<I", 20000630) + struct.pack("<I", flags)
    h += attr("channels", "chlist", chlist(channels))
    h += attr("compression", "compression", bytes([compression]))
    h += attr("dataWindow", "box2i", box(0, 0, width - 1, height - 1))
    h += attr("displayWindow", "box2i", display or box(0, 0, width - 1, height - 1))
    h += attr("lineOrder", "lineOrder", b"\0")
    h += attr("pixelAspectRatio", "float", struct.pack("<f", 1.0))
    h += attr("screenWindowCenter", "v2f", struct.pack("<ff", 0, 0))
    h += attr("screenWindowWidth", "float", struct.pack("<f", 1.0))
    if tiles:
        h += attr("tiles", "tiledesc", struct.pack("<IIB", tiles[0], tiles[1], 0))
    return h + b"\0"

def uncompressed_exr(width=8, height=4):
    """A valid 8×4 uncompressed half RGB file: one scan line per chunk."""
    header = exr_header(width, height)
    line = b"".join(struct.pack("<e", 0.5) * width for _ in range(3))
    chunks = [struct.pack("<ii", y, len(line)) + line for y in range(height)]
    start = len(header) + 8 * height
    offsets, pos = b"", start
    for c in chunks:
        offsets += struct.pack("<Q", pos)
        pos += len(c)
    return header, offsets, chunks

def write(name, data):
    with open(name, "wb") as f:
        f.write(data)

# Sizes far past the limit, claimed by the data window alone.
write("exr-huge-data-window.exr", exr_header(2**31 - 1, 2**31 - 1))
# Within the texel limit, but 64 float channels: 8 GiB of samples.
write("exr-over-budget-channels.exr", exr_header(8192, 4096, [("C%02d" % i, FLOAT) for i in range(64)]))
# 1×1 tiles over 8192×4096: 33 million offsets in a file of a few hundred bytes.
write("exr-tiny-tiles-huge-window.exr", exr_header(8192, 4096, tiles=(1, 1)))
# One tile of 2^30×2^30 texels over a 64×32 image.
write("exr-huge-tile.exr", exr_header(64, 32, tiles=(2**30, 2**30)))
# A display window of 2^31 texels a side over a small data window.
write("exr-huge-display-window.exr", exr_header(8, 4, display=box(-2**31 + 1, -2**31 + 1, 2**31 - 2, 2**31 - 2)))
header, offsets, chunks = uncompressed_exr()
# The offset table cut in half.
write("exr-truncated-offsets.exr", header + offsets[:12])
# Offsets far past the end of the file.
write("exr-offsets-past-end.exr", header + struct.pack("<Q", 2**62) * 4 + b"".join(chunks))
# The first chunk claims 2 GiB of data.
bad = bytearray(chunks[0]); bad[4:8] = struct.pack("<i", 2**31 - 1)
write("exr-chunk-claims-2gib.exr", header + offsets + bytes(bad) + b"".join(chunks[1:]))
# A DWAB chunk whose section sizes claim terabytes (DWAB = compression 9).
dwa_header = exr_header(8, 4, compression=9)
dwa = struct.pack("<9Q", 2, 2**40, 2**40, 2**40, 2**40, 2**40, 2**41, 2**40, 2**40) + struct.pack("<Q", 0)
chunk = struct.pack("<ii", 0, len(dwa)) + dwa
write("exr-dwab-claims-terabytes.exr", dwa_header + struct.pack("<Q", len(dwa_header) + 8) + chunk)
# The long fuzz run's third find, rebuilt by hand: one half channel, one scan
# line 2^24 texels wide, DWAA (compression 8). Within the texel limit, but
# DWA's DCT keeps 768 bytes per 8×8 cell of the block: 1.5 GiB for one line.
wide_header = exr_header(2**24, 1, channels=(("Y", HALF),), compression=8)
wide_chunk = struct.pack("<ii", 0, len(dwa)) + dwa
write("exr-dwaa-one-line-16m-wide.exr", wide_header + struct.pack("<Q", len(wide_header) + 8) + wide_chunk)

# Radiance: a header claiming 16384×8192, a negative size, a run past the line.
write("hdr-huge-header.hdr", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8192 +X 16384\n")
write("hdr-negative-size.hdr", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y -4 +X 8\n")
write("hdr-rle-run-past-line.hdr", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 16\n" + bytes([2, 2, 0, 16]) + bytes([255, 7]) * 8)
write("hdr-header-without-end.hdr", b"#?RADIANCE\n" + b"FORMAT=32-bit_rle_rgbe" * 2000)

def png_chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

PNG = b"\x89PNG\r\n\x1a\n"
def ihdr(w, h, depth=8, colour=2):
    return png_chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, depth, colour, 0, 0, 0))

write("png-huge-ihdr.png", PNG + ihdr(16384, 8192) + png_chunk(b"IDAT", b"\x78\x9c\0\0"))
write("png-zero-size.png", PNG + ihdr(0, 0) + png_chunk(b"IEND", b""))
# A valid IHDR and a zlib stream that inflates to far more than the image.
write("png-inflate-bomb.png", PNG + ihdr(4, 2) + png_chunk(b"IDAT", zlib.compress(b"\0" * (64 << 20), 9)) + png_chunk(b"IEND", b""))
# A chunk claiming 2 GiB.
write("png-chunk-claims-2gib.png", PNG + ihdr(4, 2) + struct.pack(">I", 2**31 - 1) + b"IDAT" + b"\0" * 16)

# JPEG: a start-of-frame claiming 65500×65500, then nothing.
sof = struct.pack(">HBHHB", 17, 8, 65500, 65500, 3) + b"\x01\x22\x00\x02\x11\x01\x03\x11\x01"
write("jpeg-huge-frame.jpg", b"\xff\xd8" + b"\xff\xc0" + sof + b"\xff\xd9")
write("jpeg-only-soi.jpg", b"\xff\xd8\xff")

# Lessons and links.
write("lesson-unclosed-front-matter.md", b"+++\nid = \"x\"\ntitle = \"never closed\"\n")
write("lesson-huge-numbers.md", b"+++\nid = \"huge\"\ntitle = \"t\"\nslide = \"Title\"\n[scene]\norder = 99999999999999999999\n+++\nbody\n")
write("lesson-not-utf8.md", b"+++\nid = \"\xff\xfe\"\n+++\n")
write("lesson-only-markers.md", b"+++\n+++")
write("link-huge-values.link", b"#order=18446744073709551616&camera=1e39,nan,inf&window=lanczos&effects=" + b"sh," * 1000 + b"&mesh=&&&=&lesson=")

"""A small OpenEXR reader for the bench scripts: scanline files, NONE/ZIPS/ZIP, standard library only."""

import array
import itertools
import struct
import zlib


def read_exr(path):
    """Returns (width, height, {channel name: array('f')}), rows top to bottom."""
    with open(path, "rb") as f:
        d = f.read()
    if d[:4] != b"\x76\x2f\x31\x01":
        raise ValueError(f"{path}: not an EXR file")
    # Version flags: 0x02 tiled, 0x08 deep, 0x10 multi-part. 0x04 (long attribute and channel
    # names, which Blender sets) changes nothing in the layout read here.
    if d[5] & 0x1a:
        raise ValueError(f"{path}: tiled, deep or multi-part EXR not supported here")
    p, attrs = 8, {}
    while d[p] != 0:
        e = d.index(b"\0", p)
        name = d[p:e].decode()
        e2 = d.index(b"\0", e + 1)
        (n,) = struct.unpack_from("<i", d, e2 + 1)
        attrs[name] = d[e2 + 5:e2 + 5 + n]
        p = e2 + 5 + n
    p += 1
    chl, q, chans = attrs["channels"], 0, []
    while chl[q] != 0:
        e = chl.index(b"\0", q)
        chans.append((chl[q:e].decode(), struct.unpack_from("<i", chl, e + 1)[0]))
        q = e + 17
    comp = attrs["compression"][0]
    if comp not in (0, 2, 3):
        raise ValueError(f"{path}: EXR compression {comp} not supported here (NONE, ZIPS, ZIP)")
    x0, y0, x1, y1 = struct.unpack("<4i", attrs["dataWindow"])
    w, h = x1 - x0 + 1, y1 - y0 + 1
    lines = {0: 1, 2: 1, 3: 16}[comp]
    size = {0: 4, 1: 2, 2: 4}
    code = {0: "I", 1: "e", 2: "f"}
    offsets = struct.unpack_from(f"<{(h + lines - 1) // lines}Q", d, p)
    out = {name: array.array("f", bytes(4 * w * h)) for name, _ in chans}
    for off in offsets:
        y, n = struct.unpack_from("<ii", d, off)
        raw = d[off + 8:off + 8 + n]
        nl = min(lines, y1 - y + 1)
        if n < nl * w * sum(size[t] for _, t in chans):
            t = zlib.decompress(raw)
            t = bytes((v + 128) & 255 for v in itertools.accumulate(b - 128 for b in t))
            half = (len(t) + 1) // 2
            b = bytearray(len(t))
            b[0::2], b[1::2] = t[:half], t[half:]
            raw = bytes(b)
        q = 0
        for line in range(nl):
            row = (y - y0 + line) * w
            for name, pt in chans:
                out[name][row:row + w] = array.array("f", struct.unpack_from(f"<{w}{code[pt]}", raw, q))
                q += w * size[pt]
    return w, h, out

#!/usr/bin/python3
"""pngcheck.py FILE [W H] - is FILE a complete, non-blank PNG (of W x H)?

Checks the signature, every chunk's CRC, IHDR, IEND; inflates the IDAT
stream and undoes the scanline filters (0-4) for 8- and 16-bit grey, RGB,
grey+alpha, RGBA and palette images (palette and grey also at 1, 2, 4
bits); counts the distinct colours.  Prints one line, e.g.
"png 1200x800 colours 187", and exits 0; or prints the reason
("pngcheck: FILE: blank image (1 colour)") and exits 1.  Standard library
only (zlib, struct): Debian's /usr/bin/python3 without PIL.
"""
import struct
import sys
import zlib

SIGNATURE = b"\x89PNG\r\n\x1a\n"
CHANNELS = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}
MIN_COLOURS = 4


class Bad(Exception):
    pass


def chunks(data):
    pos = len(SIGNATURE)
    while pos + 12 <= len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if len(body) != length or pos + 12 + length > len(data):
            raise Bad("truncated %s chunk" % kind.decode("latin-1"))
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        if zlib.crc32(kind + body) & 0xFFFFFFFF != crc:
            raise Bad("bad crc in %s chunk" % kind.decode("latin-1"))
        yield kind, body
        pos += 12 + length
        if kind == b"IEND":
            return
    raise Bad("truncated file: no IEND chunk")


def add_bytes(a, b):
    """a + b, byte by byte, modulo 256 (SWAR on big integers)."""
    n = len(a)
    if n == 0:
        return b""
    x = int.from_bytes(a, "big")
    y = int.from_bytes(b, "big")
    lo = int.from_bytes(b"\x7f" * n, "big")
    hi = int.from_bytes(b"\x80" * n, "big")
    s = ((x & lo) + (y & lo)) ^ ((x ^ y) & hi)
    return s.to_bytes(n, "big")


def unfilter(raw, height, stride, bpp):
    out = bytearray()
    prior = bytes(stride)
    pos = 0
    for row in range(height):
        if pos + 1 + stride > len(raw):
            raise Bad("image data too short (row %d of %d)" % (row, height))
        ftype = raw[pos]
        line = raw[pos + 1:pos + 1 + stride]
        pos += 1 + stride
        if ftype == 0:
            cur = bytes(line)
        elif ftype == 1:
            cur = bytearray(line)
            for i in range(bpp, stride):
                cur[i] = (cur[i] + cur[i - bpp]) & 0xFF
            cur = bytes(cur)
        elif ftype == 2:
            cur = add_bytes(line, prior)
        elif ftype == 3:
            cur = bytearray(line)
            for i in range(stride):
                left = cur[i - bpp] if i >= bpp else 0
                cur[i] = (cur[i] + ((left + prior[i]) >> 1)) & 0xFF
            cur = bytes(cur)
        elif ftype == 4:
            cur = bytearray(line)
            for i in range(stride):
                a = cur[i - bpp] if i >= bpp else 0
                b = prior[i]
                c = prior[i - bpp] if i >= bpp else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                if pa <= pb and pa <= pc:
                    pred = a
                elif pb <= pc:
                    pred = b
                else:
                    pred = c
                cur[i] = (cur[i] + pred) & 0xFF
            cur = bytes(cur)
        else:
            raise Bad("bad filter type %d in row %d" % (ftype, row))
        out += cur
        prior = cur
    return bytes(out)


def count_colours(pixels, width, height, stride, depth, channels):
    if depth >= 8:
        size = channels * depth // 8
        seen = set()
        for row in range(height):
            line = pixels[row * stride:(row + 1) * stride]
            seen.update(line[i:i + size] for i in range(0, len(line), size))
        return len(seen)
    seen = set()
    per_byte = 8 // depth
    mask = (1 << depth) - 1
    for row in range(height):
        line = pixels[row * stride:(row + 1) * stride]
        for x in range(width):
            byte = line[x // per_byte]
            shift = 8 - depth * (x % per_byte + 1)
            seen.add((byte >> shift) & mask)
    return len(seen)


def check(path, want=None):
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise Bad(e.strerror.lower() if e.strerror else str(e))
    if len(data) < len(SIGNATURE) or data[:len(SIGNATURE)] != SIGNATURE:
        raise Bad("bad signature: not a png file")
    ihdr = None
    idat = []
    for kind, body in chunks(data):
        if ihdr is None and kind != b"IHDR":
            raise Bad("first chunk is %s, not IHDR" % kind.decode("latin-1"))
        if kind == b"IHDR":
            if len(body) != 13:
                raise Bad("bad IHDR length %d" % len(body))
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
    width, height, depth, ctype, comp, filt, interlace = ihdr
    if width == 0 or height == 0:
        raise Bad("empty image %dx%d" % (width, height))
    if want and (width, height) != want:
        raise Bad("size %dx%d, expected %dx%d" % (width, height, want[0], want[1]))
    if ctype not in CHANNELS:
        raise Bad("bad colour type %d" % ctype)
    if comp != 0 or filt != 0:
        raise Bad("bad compression or filter method")
    if interlace != 0:
        raise Bad("interlaced png not supported")
    if depth not in (1, 2, 4, 8, 16) or (depth < 8 and ctype not in (0, 3)) \
            or (depth == 16 and ctype == 3):
        raise Bad("bad bit depth %d for colour type %d" % (depth, ctype))
    if not idat:
        raise Bad("no IDAT chunk")
    try:
        raw = zlib.decompress(b"".join(idat))
    except zlib.error as e:
        raise Bad("bad image data (%s)" % e)
    channels = CHANNELS[ctype]
    bits = channels * depth
    stride = (width * bits + 7) // 8
    bpp = max(1, bits // 8)
    pixels = unfilter(raw, height, stride, bpp)
    colours = count_colours(pixels, width, height, stride, depth, channels)
    if colours < MIN_COLOURS:
        raise Bad("blank image (%d colour%s)" % (colours, "" if colours == 1 else "s"))
    return width, height, colours


def main(argv):
    if len(argv) not in (2, 4):
        print("usage: pngcheck.py FILE [W H]", file=sys.stderr)
        return 2
    want = None
    if len(argv) == 4:
        try:
            want = (int(argv[2]), int(argv[3]))
        except ValueError:
            print("usage: pngcheck.py FILE [W H] (W and H are integers)", file=sys.stderr)
            return 2
    try:
        width, height, colours = check(argv[1], want)
    except Bad as e:
        print("pngcheck: %s: %s" % (argv[1], e))
        return 1
    print("png %dx%d colours %d" % (width, height, colours))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

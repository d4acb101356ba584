#!/usr/bin/env python3
"""xwd.py: what xterm.sh reads of a screenshot (an X window dump, `xwd -id WINDOW`).

  xwd.py png SHOT.xwd OUT.png        the dump as a PNG, to look at
  xwd.py cells SHOT.xwd COLS ROWS X0 Y0 X1 Y1 [X0 Y0 X1 Y1 ...]
                                     of the cells X0..X1-1, Y0..Y1-1 of a COLS x ROWS
                                     terminal, a line each: the fractions of pixels that are sky (the
                                     view's pale blue, not the instruments' pure blue),
                                     ground (the view's greys, greens and browns), dark
                                     (near black) and white (the terminal's background), and
                                     a digest of the pixels
  xwd.py diff A.xwd B.xwd COLS ROWS X0 Y0 X1 Y1
                                     the fraction of those pixels that differ

The format is the X11 window dump (XWDFileHeader, X11/XWDFile.h): 25 big-endian 32-bit
fields, the window's name, the colour map, then ZPixmap rows; the true-colour pixels are
read through the header's masks, in its byte order.
"""
import hashlib
import struct
import sys
import zlib


def load(path):
    """(width, height, rgb): rgb a bytes of width x height x 3, top row first"""
    data = open(path, "rb").read()
    h = struct.unpack(">25I", data[:100])
    hsize, _ver, fmt, _depth, w, ht = h[0], h[1], h[2], h[3], h[4], h[5]
    byte_order, bpp, bpl = h[7], h[11], h[12]
    masks = h[14:17]
    ncolors = h[19]
    if fmt != 2 or bpp not in (24, 32):
        raise SystemExit("%s: not a true-colour ZPixmap dump (format %d, %d bits)" % (path, fmt, bpp))
    off = hsize + 12 * ncolors
    step = bpp // 8
    shifts = [(m & -m).bit_length() - 1 for m in masks]
    out = bytearray(w * ht * 3)
    if bpp == 32 and byte_order == 0 and masks == (0xFF0000, 0xFF00, 0xFF) and bpl == 4 * w:
        px = data[off: off + 4 * w * ht]  # B, G, R, unused: the common case, by slices
        out[0::3], out[1::3], out[2::3] = px[2::4], px[1::4], px[0::4]
        return w, ht, bytes(out)
    order = "little" if byte_order == 0 else "big"
    for y in range(ht):
        row = data[off + y * bpl: off + y * bpl + w * step]
        for x in range(w):
            p = int.from_bytes(row[x * step: x * step + step], order)
            for c in range(3):
                out[(y * w + x) * 3 + c] = (p & masks[c]) >> shifts[c]
    return w, ht, bytes(out)


def write_png(path, w, h, rgb):
    raw = b"".join(b"\0" + rgb[y * w * 3:(y + 1) * w * 3] for y in range(h))

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b"")
    open(path, "wb").write(png)


def box(w, h, cols, rows, x0, y0, x1, y1):
    """the pixel rectangle of cells x0..x1-1, y0..y1-1 (cells of w / cols x h / rows)"""
    cw, ch = w / cols, h / rows
    return int(x0 * cw), int(y0 * ch), int(x1 * cw), int(y1 * ch)


def pixels(w, rgb, px):
    """every other pixel of every other row of the rectangle (enough for fractions)"""
    X0, Y0, X1, Y1 = px
    for y in range(Y0, Y1, 2):
        for x in range(X0, X1, 2):
            i = (y * w + x) * 3
            yield rgb[i], rgb[i + 1], rgb[i + 2]


def kind(r, g, b):
    if r == g == b == 255:
        return "white"  # the terminal's background (xterm's default), never the view's
    # the view's sky: a pale blue with red in it; the instruments' sky is a pure blue (r 0)
    if r >= 60 and b >= 150 and b > r + 25:
        return "sky"
    if r + g + b < 90:
        return "dark"
    # the view's ground: not white, not a saturated text colour
    if r + g + b < 600 and max(r, g, b) - min(r, g, b) < 110:
        return "ground"
    return "other"


def main(argv):
    if argv[1] == "png":
        w, h, rgb = load(argv[2])
        write_png(argv[3], w, h, rgb)
        return 0
    if argv[1] == "cells":
        w, h, rgb = load(argv[2])
        cols, rows = int(argv[3]), int(argv[4])
        for i in range(5, len(argv), 4):
            x0, y0, x1, y1 = map(int, argv[i:i + 4])
            n, digest = 0, hashlib.sha1()
            count = {"sky": 0, "ground": 0, "dark": 0, "white": 0, "other": 0}
            for p in pixels(w, rgb, box(w, h, cols, rows, x0, y0, x1, y1)):
                count[kind(*p)] += 1
                digest.update(bytes(p))
                n += 1
            n = max(n, 1)
            print("sky %.3f ground %.3f dark %.3f white %.4f digest %s" % (
                count["sky"] / n, count["ground"] / n, count["dark"] / n, count["white"] / n,
                digest.hexdigest()[:16]))
        return 0
    if argv[1] == "diff":
        wa, ha, a = load(argv[2])
        wb, hb, b = load(argv[3])
        if (wa, ha) != (wb, hb):
            print("1.000")
            return 0
        cols, rows, x0, y0, x1, y1 = map(int, argv[4:10])
        px = box(wa, ha, cols, rows, x0, y0, x1, y1)
        n = d = 0
        for p, q in zip(pixels(wa, a, px), pixels(wb, b, px)):
            n += 1
            d += p != q
        print("%.3f" % (d / max(n, 1)))
        return 0
    raise SystemExit("usage: see the top of xwd.py")


if __name__ == "__main__":
    sys.exit(main(sys.argv))

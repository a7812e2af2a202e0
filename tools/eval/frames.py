"""8-bit grayscale frames from PNG or binary PGM files, with numpy and zlib only (the runtime
venv has no image library): what `scout-sim dataset` writes and `scout-nn run` reads.

PNG: 8-bit grayscale (colour type 0), not interlaced, the five row filters. PGM: P5, maxval 255.
Anything else is refused with the file name and the reason.
"""
import struct
import zlib

import numpy as np


class FrameError(ValueError):
    """A file that is not an 8-bit grayscale PNG or PGM; the message names it."""


def _paeth_row(raw, prev):
    # Each pixel predicts from its left neighbour's decoded value: a sequential loop.
    out = bytearray(len(raw))
    left = up_left = 0
    for i, (r, b) in enumerate(zip(raw, prev)):
        p = left + b - up_left
        pa, pb, pc = abs(p - left), abs(p - b), abs(p - up_left)
        pred = left if pa <= pb and pa <= pc else (b if pb <= pc else up_left)
        left = out[i] = (r + pred) & 0xFF
        up_left = b
    return np.frombuffer(bytes(out), np.uint8)


def _average_row(raw, prev):
    out = bytearray(len(raw))
    left = 0
    for i, (r, b) in enumerate(zip(raw, prev)):
        left = out[i] = (r + ((left + b) >> 1)) & 0xFF
    return np.frombuffer(bytes(out), np.uint8)


def _unfilter(data, h, w, path):
    if len(data) != h * (w + 1):
        raise FrameError("%s: %d bytes of image data for %dx%d" % (path, len(data), w, h))
    rows = np.frombuffer(data, np.uint8).reshape(h, w + 1)
    img = np.zeros((h, w), np.uint8)
    prev = np.zeros(w, np.uint8)
    for y in range(h):
        f, raw = rows[y, 0], rows[y, 1:]
        if f == 0:
            cur = raw.copy()
        elif f == 1:
            cur = np.cumsum(raw, dtype=np.uint8)  # wraps modulo 256
        elif f == 2:
            cur = raw + prev
        elif f == 3:
            cur = _average_row(raw.tobytes(), prev.tobytes())
        elif f == 4:
            cur = _paeth_row(raw.tobytes(), prev.tobytes())
        else:
            raise FrameError("%s: row %d has PNG filter %d" % (path, y, f))
        img[y] = cur
        prev = img[y]
    return img


def _png_chunks(data, path):
    pos = 8
    while pos + 8 <= len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        if pos + 12 + n > len(data):
            raise FrameError("%s: truncated PNG chunk %r" % (path, kind))
        yield kind, data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IEND":
            return
    raise FrameError("%s: PNG without IEND" % path)


def _read_png(data, path):
    header, idat = None, []
    for kind, body in _png_chunks(data, path):
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
    if header is None:
        raise FrameError("%s: PNG without IHDR" % path)
    w, h, depth, colour, _, _, interlace = header
    if depth != 8 or colour != 0 or interlace != 0:
        raise FrameError("%s: PNG is %d-bit colour type %d%s, not 8-bit grayscale" %
                         (path, depth, colour, " interlaced" if interlace else ""))
    try:
        raw = zlib.decompress(b"".join(idat))
    except zlib.error as e:
        raise FrameError("%s: PNG data: %s" % (path, e)) from None
    return _unfilter(raw, h, w, path)


def _read_pgm(data, path):
    fields, pos = [], 2
    while len(fields) < 3:
        while pos < len(data) and data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.find(b"\n", pos) + 1 or len(data)
            continue
        end = pos
        while end < len(data) and not data[end:end + 1].isspace():
            end += 1
        if end == pos:
            raise FrameError("%s: truncated PGM header" % path)
        fields.append(int(data[pos:end]))
        pos = end
    w, h, maxval = fields
    if maxval != 255 or len(data) < pos + 1 + w * h:
        raise FrameError("%s: PGM %dx%d maxval %d: need maxval 255 and %d pixels" % (path, w, h, maxval, w * h))
    return np.frombuffer(data, np.uint8, w * h, pos + 1).reshape(h, w)


def read_gray(path):
    """[H, W] uint8 pixels of a PNG or PGM file. Raises FrameError (or OSError)."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] == b"\x89PNG\r\n\x1a\n":
        return _read_png(data, path)
    if data[:2] == b"P5":
        return _read_pgm(data, path)
    raise FrameError("%s: not a PNG or binary PGM file" % path)


def write_pgm(path, img):
    """Writes [H, W] uint8 pixels as a binary PGM."""
    with open(path, "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (img.shape[1], img.shape[0]))
        f.write(np.ascontiguousarray(img, dtype=np.uint8).tobytes())

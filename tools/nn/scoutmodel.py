"""Writer and reader of the scout binary model format (docs/model_format.md).

Mirrors gap8_accel/include/nn/nn_model.h: a 64-byte header, a tensor table (48 B records), a
layer table (64 B records), an index pool of uint16 input ids, a 128-byte SSD config and a data
area of 16-byte aligned blobs. Only numpy and the standard library are needed.

Class names: `Model.ssd["labels"]` (a list of num_classes names, optional) becomes the label
blob; `read_labels` / `label_names` read it back and `with_labels` adds one to an image.
"""
import struct
import zlib

import numpy as np

MAGIC = 0x4E4E4353  # "SCNN"
VERSION = 1
HEADER_BYTES, TENSOR_BYTES, LAYER_BYTES, SSD_BYTES = 64, 48, 64, 128
NO_TENSOR = 0xFFFF
MAX_LABEL_BYTES = 31  # NN_MAX_LABEL_BYTES

OPS = {"CONV_2D": 1, "DEPTHWISE_CONV_2D": 2, "ADD": 3, "PAD": 4, "RESHAPE": 5,
       "CONCATENATION": 6, "LOGISTIC": 7, "QUANTIZE": 8}
OP_NAMES = {v: k for k, v in OPS.items()}
INT8, INT32 = 1, 2
ACTIVATION, CONSTANT = 0, 1
SAME, VALID = 0, 1

_TENSOR = struct.Struct("<BBBB4ii6I")
_LAYER = struct.Struct("<BBHHHHHbbBBBBBBBB4hHIIii4I")
_HEADER = struct.Struct("<IHHII6H6I3I")
_SSD = struct.Struct("<6HBBBBII4iiiiii2i8i8B8B3I")
assert _TENSOR.size == TENSOR_BYTES and _LAYER.size == LAYER_BYTES
assert _HEADER.size == HEADER_BYTES and _SSD.size == SSD_BYTES
# Offset of labels_off, labels_size, reserved in the SSD config (the last 12 bytes, nn_model.h).
SSD_LABELS_FIELD = 116
assert _SSD.size == SSD_LABELS_FIELD + 12


def f32_bits(x):
    return struct.unpack("<I", struct.pack("<f", float(x)))[0]


def bits_f32(b):
    return struct.unpack("<f", struct.pack("<I", b))[0]


def q16(x):
    # Round half away from zero, as the C side converts.
    v = float(x) * 65536.0
    return int(np.floor(v + 0.5)) if v >= 0 else -int(np.floor(-v + 0.5))


class Tensor:
    def __init__(self, name, shape, dtype=INT8, kind=ACTIVATION, scales=None, zero_point=0,
                 quant_axis=0xFF, data=None):
        self.name = name
        self.shape = [int(d) for d in shape]
        self.dtype, self.kind = dtype, kind
        self.scales = None if scales is None else [float(np.float32(s)) for s in scales]
        self.zero_point = int(zero_point)
        self.quant_axis = quant_axis
        self.data = data

    @property
    def scale(self):
        return self.scales[0] if self.scales else 0.0


class Layer:
    def __init__(self, op, inputs, output, weights=NO_TENSOR, bias=NO_TENSOR, act=(-128, 127),
                 kernel=(0, 0), stride=(0, 0), dilation=(0, 0), depth_multiplier=0, padding=0,
                 pads=(0, 0, 0, 0), multipliers=None, shifts=None, param0=0, lut=None, name=""):
        self.op = OPS[op] if isinstance(op, str) else op
        self.inputs, self.output = list(inputs), output
        self.weights, self.bias = weights, bias
        self.act = act
        self.kernel, self.stride, self.dilation = kernel, stride, dilation
        self.depth_multiplier, self.padding, self.pads = depth_multiplier, padding, pads
        self.multipliers = [] if multipliers is None else [int(m) for m in multipliers]
        self.shifts = [] if shifts is None else [int(s) for s in shifts]
        self.param0 = param0
        self.lut = lut
        self.name = name


class Model:
    """In-memory model: tensors, layers in execution order, the I/O ids and the SSD config."""

    def __init__(self):
        self.tensors, self.layers = [], []
        self.input = self.box = self.score = None
        self.ssd = {}

    def add_tensor(self, t):
        self.tensors.append(t)
        return len(self.tensors) - 1


class _Data:
    def __init__(self, start):
        self.start = start
        self.buf = bytearray()

    def put(self, raw, align=16):
        while (self.start + len(self.buf)) % align:
            self.buf.append(0)
        off = self.start + len(self.buf)
        self.buf += raw
        return off


def _pad4(b):
    while len(b) % 4:
        b.append(0)


def _layer_index(m):
    """The flat input index; sets each layer's input_index into it."""
    index = []
    for l in m.layers:
        l.input_index = len(index)
        index += l.inputs
    return index


def _tensor_record(t, data):
    doff = dsize = 0
    if t.kind == CONSTANT:
        arr = np.ascontiguousarray(t.data, dtype=np.int8 if t.dtype == INT8 else "<i4")
        assert list(arr.shape) == t.shape or arr.size == int(np.prod(t.shape)), t.name
        doff = data.put(arr.tobytes())
        dsize = arr.nbytes
    soff = 0
    sbits = 0
    if t.scales:
        soff = data.put(np.asarray(t.scales, dtype="<f4").tobytes(), 4)
        sbits = f32_bits(t.scales[0])
    dims = t.shape + [1] * (4 - len(t.shape))
    return _TENSOR.pack(t.dtype, t.kind, len(t.shape), t.quant_axis, *dims, t.zero_point,
                        doff, dsize, soff, len(t.scales or []), sbits, 0)


def _layer_record(l, data):
    roff = 0
    if l.multipliers:
        roff = data.put(np.asarray(l.multipliers + l.shifts, dtype="<i4").tobytes(), 4)
    p0 = l.param0
    if l.lut is not None:
        p0 = data.put(np.asarray(l.lut, dtype=np.int8).tobytes(), 4)
    return _LAYER.pack(l.op, l.padding, len(l.inputs), l.input_index, l.output, l.weights,
                       l.bias, int(l.act[0]), int(l.act[1]), l.kernel[0], l.kernel[1],
                       l.stride[0], l.stride[1], l.dilation[0], l.dilation[1],
                       l.depth_multiplier, 0, *l.pads, 0, roff, len(l.multipliers), p0,
                       0, 0, 0, 0, 0)


def encode_labels(names, num_classes):
    """The label blob of `names`: each 1..31 printable ASCII bytes + NUL; ValueError if not."""
    names = list(names)
    if len(names) != num_classes:
        raise ValueError("%d labels for %d classes" % (len(names), num_classes))
    blob = bytearray()
    for k, n in enumerate(names):
        if not isinstance(n, str) or not all(" " <= ch <= "~" for ch in n):
            raise ValueError("label %d (%r) must be printable ASCII" % (k, n))
        if not 1 <= len(n) <= MAX_LABEL_BYTES:
            raise ValueError("label %d (%r) must have 1..%d bytes" % (k, n, MAX_LABEL_BYTES))
        blob += n.encode("ascii") + b"\0"
    return bytes(blob)


def _ssd_record(s, data):
    aoff = 0
    if s.get("anchors") is not None:
        a = np.asarray([[q16(v) for v in row] for row in s["anchors"]], dtype="<i4")
        aoff = data.put(a.tobytes(), 4)
    loff = lsize = 0
    if s.get("labels"):
        blob = encode_labels(s["labels"], s["num_classes"])
        loff, lsize = data.put(blob), len(blob)
    aspects = [q16(a) for a in s["aspects"]] + [0] * (8 - len(s["aspects"]))
    gh = [g[0] for g in s["grids"]] + [0] * (8 - len(s["grids"]))
    gw = [g[1] for g in s["grids"]] + [0] * (8 - len(s["grids"]))
    return _SSD.pack(s["num_classes"], s["max_detections"], s["image_h"], s["image_w"],
                     len(s["grids"]), len(s["aspects"]), int(s["reduce_lowest"]),
                     int(s["scores_are_logits"]), s["class_offset"], 0, s["num_anchors"], aoff,
                     *[q16(v) for v in s["scales"]], q16(s["score_threshold"]),
                     q16(s["iou_threshold"]), q16(s["min_scale"]), q16(s["max_scale"]),
                     q16(s["interpolated"]), q16(1.0), q16(1.0), *aspects, *gh, *gw, loff, lsize, 0)


def serialize(m):
    """Returns the bytes of model `m` (CRC and sizes filled in)."""
    nt, nl = len(m.tensors), len(m.layers)
    index = _layer_index(m)
    tensor_off = HEADER_BYTES
    layer_off = tensor_off + nt * TENSOR_BYTES
    index_off = layer_off + nl * LAYER_BYTES
    ssd_off = index_off + ((2 * len(index) + 3) // 4) * 4
    data_off = ssd_off + SSD_BYTES
    data = _Data(data_off)
    # The data section in this order: tensors' data and scales, layers' tables, anchors, labels.
    trecs = [_tensor_record(t, data) for t in m.tensors]
    lrecs = [_layer_record(l, data) for l in m.layers]
    ssd = _ssd_record(m.ssd, data)
    body = bytearray()
    for r in trecs + lrecs:
        body += r
    body += struct.pack("<%dH" % len(index), *index)
    _pad4(body)
    body += ssd
    body += data.buf
    _pad4(body)
    total = HEADER_BYTES + len(body)
    head_tail = struct.pack("<6H6I3I", nt, nl, m.input, m.box, m.score, len(index), tensor_off,
                            layer_off, index_off, ssd_off, data_off, len(data.buf) + (-len(data.buf)) % 4,
                            0, 0, 0)
    crc = zlib.crc32(head_tail + bytes(body)) & 0xFFFFFFFF
    return struct.pack("<IHHII", MAGIC, VERSION, HEADER_BYTES, total, crc) + head_tail + bytes(body)


def fix_crc(buf):
    """Recomputes the CRC field of a (possibly edited) model image; returns new bytes."""
    b = bytearray(buf)
    struct.pack_into("<I", b, 12, zlib.crc32(bytes(b[16:])) & 0xFFFFFFFF)
    return bytes(b)


def read_header(buf):
    f = _HEADER.unpack_from(buf, 0)
    keys = ["magic", "version", "header_bytes", "total_size", "crc32", "num_tensors", "num_layers",
            "input_tensor", "box_tensor", "score_tensor", "num_index", "tensor_off", "layer_off",
            "index_off", "ssd_off", "data_off", "data_size", "flags", "r0", "r1"]
    return dict(zip(keys, f))


def read_tensors(buf):
    h = read_header(buf)
    out = []
    for i in range(h["num_tensors"]):
        f = _TENSOR.unpack_from(buf, h["tensor_off"] + i * TENSOR_BYTES)
        dtype, kind, rank, axis = f[0:4]
        dims = list(f[4:8])[:rank]
        scale = bits_f32(f[13]) if f[12] else 0.0
        out.append({"dtype": dtype, "kind": kind, "shape": dims, "quant_axis": axis,
                    "zero_point": f[8], "scale": scale, "data_off": f[9], "data_size": f[10],
                    "scale_off": f[11], "scale_count": f[12]})
    return out


def read_layers(buf):
    h = read_header(buf)
    idx = struct.unpack_from("<%dH" % h["num_index"], buf, h["index_off"])
    out = []
    for i in range(h["num_layers"]):
        f = _LAYER.unpack_from(buf, h["layer_off"] + i * LAYER_BYTES)
        out.append({"op": OP_NAMES.get(f[0], "?"), "inputs": list(idx[f[3]:f[3] + f[2]]),
                    "output": f[4], "weights": f[5], "bias": f[6]})
    return out


_SSD_KEYS = ["num_classes", "max_detections", "image_h", "image_w", "num_layers", "num_aspects",
             "reduce_lowest", "scores_are_logits", "class_offset", "reserved0", "num_anchors",
             "anchors_off"]


def read_ssd(buf):
    """The SSD config's scalar fields (Q16 fields left out), labels_off and labels_size."""
    h = read_header(buf)
    f = _SSD.unpack_from(buf, h["ssd_off"])
    d = dict(zip(_SSD_KEYS, f))
    d["labels_off"], d["labels_size"], d["reserved"] = f[-3:]
    return d


def read_labels(buf):
    """The class names stored in the image, or None without a label blob. A blob that breaks
    the format's rules (docs/model_format.md) raises ValueError, as the C loader rejects it."""
    s = read_ssd(buf)
    off, size = s["labels_off"], s["labels_size"]
    if off == 0 and size == 0:
        return None
    h = read_header(buf)
    if off < h["data_off"] or off + size > h["data_off"] + h["data_size"] or size == 0:
        raise ValueError("labels outside the data area")
    raw = bytes(buf[off:off + size])
    if not raw.endswith(b"\0"):
        raise ValueError("the last label is not NUL-terminated")
    names = [n.decode("ascii", errors="replace") for n in raw[:-1].split(b"\0")]
    encode_labels(names, s["num_classes"])  # same rules as the writer
    return names


def label_names(buf):
    """The class names, class_1, class_2 ... for an image without labels (as nn_model_label)."""
    names = read_labels(buf)
    return names if names is not None else ["class_%d" % (k + 1) for k in range(read_ssd(buf)["num_classes"])]


def with_labels(buf, names):
    """A copy of image `buf` (data area at its end, as serialize writes it, no labels yet) with
    the label blob of `names` appended to the data area; sizes and CRC fixed."""
    h = read_header(buf)
    s = read_ssd(buf)
    if h["data_off"] + h["data_size"] != len(buf) or s["labels_off"] or s["labels_size"]:
        raise ValueError("with_labels needs an image without labels whose data area ends the file")
    blob = encode_labels(names, s["num_classes"])
    b = bytearray(buf)
    while len(b) % 16:
        b.append(0)
    off = len(b)
    b += blob
    _pad4(b)
    struct.pack_into("<I", b, 8, len(b))
    struct.pack_into("<I", b, 48, len(b) - h["data_off"])
    struct.pack_into("<II", b, h["ssd_off"] + SSD_LABELS_FIELD, off, len(blob))
    return fix_crc(b)

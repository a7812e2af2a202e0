#!/usr/bin/env python3
"""Golden vectors for the int8 kernels (tests/nn/kernels/golden/).

Builds small int8 TFLite models with TensorFlow/Keras (random shapes, weights, biases and input
ranges, full-integer quantization with a representative dataset), runs them with ai-edge-litert's
reference kernels (OpResolverType.BUILTIN_REF, every tensor kept) on random int8 inputs, and
writes, for every CONV_2D, DEPTHWISE_CONV_2D, ADD, PAD, CONCATENATION, LOGISTIC, QUANTIZE and
DEQUANTIZE op of each model, its inputs, parameters (as TFLite's Prepare computes them) and
outputs as a C header, one header per model. It also writes the SSD anchors of the default
configuration as computed here in float32 the way the TF Object Detection API does, and the
detections of TFLite's own TFLite_Detection_PostProcess op (a one-op model written directly as a
flatbuffer) on random box and score bytes over those anchors.

The helpers quantize_multiplier, activation_range, logistic_lut and ssd_anchors are importable
(`from gen_golden import ...`) by the model tools.

Run with the project venv:  build/venv/bin/python tools/nn/gen_golden.py [--out DIR]
"""
import argparse
import math
import os
import sys

GENERATOR_VERSION = "1.0"

os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "3")

import numpy as np  # noqa: E402


# ---------------------------------------------------------------------------------------------
# TFLite integer arithmetic helpers (QuantizeMultiplier etc.), also used by the model tools.

def tflite_round(x):
    """std::round: half away from zero."""
    return math.floor(x + 0.5) if x >= 0 else -math.floor(-x + 0.5)


def quantize_multiplier(real):
    """TFLite QuantizeMultiplier(double) -> (Q31 multiplier, shift)."""
    if real == 0.0:
        return 0, 0
    q, shift = math.frexp(real)
    q_fixed = int(tflite_round(q * (1 << 31)))
    if q_fixed == (1 << 31):
        q_fixed //= 2
        shift += 1
    if shift < -31:
        shift = 0
        q_fixed = 0
    if shift > 30:
        shift = 30
        q_fixed = (1 << 31) - 1
    return q_fixed, shift


def activation_range(fused, scale, zp):
    """CalculateActivationRangeQuantized for int8 (fused: 0 none, 1 relu, 2 relu_n1_to_1, 3 relu6)."""
    scale = np.float32(scale)

    def q(f):
        return zp + int(tflite_round(float(np.float32(f) / scale)))

    lo, hi = -128, 127
    if fused == 1:
        lo = max(lo, q(0.0))
    elif fused == 2:
        lo, hi = max(lo, q(-1.0)), min(hi, q(1.0))
    elif fused == 3:
        lo, hi = max(lo, q(0.0)), min(hi, q(6.0))
    elif fused != 0:
        raise ValueError("unsupported fused activation %d" % fused)
    return lo, hi


def logistic_lut(in_scale, in_zp, out_scale, out_zp):
    """The 256-entry int8 LOGISTIC table as desktop TFLite builds it (float32), lut[(uint8)q]."""
    lut = np.zeros(256, dtype=np.int8)
    inv = np.float32(1.0) / np.float32(out_scale)
    for v in range(-128, 128):
        x = np.float32(in_scale) * np.float32(v - in_zp)
        y = np.float32(1.0) / (np.float32(1.0) + np.exp(-x, dtype=np.float32))
        r = float(np.float32(y * inv))
        qv = int(tflite_round(r) + out_zp)
        lut[v & 0xFF] = max(-128, min(127, qv))
    return lut


def padding_out_and_before(same, size, k, stride, dil):
    eff = (k - 1) * dil + 1
    out = (size + stride - 1) // stride if same else (size - eff + stride) // stride
    total = max((out - 1) * stride + eff - size, 0)
    return out, (total // 2 if same else 0)


# ---------------------------------------------------------------------------------------------
# SSD anchors as multiple_grid_anchor_generator.create_ssd_anchors + _generate compute them.

SSD_DEFAULT = dict(num_layers=6, min_scale=0.2, max_scale=0.95,
                   aspect_ratios=(1.0, 2.0, 0.5, 3.0, 1.0 / 3.0),
                   interpolated_scale_aspect_ratio=1.0, reduce_boxes_in_lowest_layer=True,
                   base_anchor_size=(1.0, 1.0), image=(240, 320),
                   grids=((15, 20), (8, 10), (4, 5), (2, 3), (1, 2), (1, 1)))


def ssd_anchors(cfg=SSD_DEFAULT):
    """Anchors [N, 4] float32 (yc, xc, h, w), normalised, in the OD API order."""
    f32 = np.float32
    n = cfg["num_layers"]
    scales = [cfg["min_scale"] + (cfg["max_scale"] - cfg["min_scale"]) * i / (n - 1)
              for i in range(n)] + [1.0]
    specs = []
    for layer, scale, scale_next in zip(range(n), scales[:-1], scales[1:]):
        if layer == 0 and cfg["reduce_boxes_in_lowest_layer"]:
            s = [(0.1, 1.0), (scale, 2.0), (scale, 0.5)]
        else:
            s = [(scale, ar) for ar in cfg["aspect_ratios"]]
            if cfg["interpolated_scale_aspect_ratio"] > 0.0:
                s.append((np.sqrt(scale * scale_next), cfg["interpolated_scale_aspect_ratio"]))
        specs.append(s)
    im_h, im_w = f32(cfg["image"][0]), f32(cfg["image"][1])
    min_dim = min(im_h, im_w)
    base = (f32(min_dim / im_h) * f32(cfg["base_anchor_size"][0]),
            f32(min_dim / im_w) * f32(cfg["base_anchor_size"][1]))
    out = []
    for (gh, gw), spec in zip(cfg["grids"], specs):
        sc = np.array([a for a, _ in spec], dtype=f32)
        ar = np.array([b for _, b in spec], dtype=f32)
        rs = np.sqrt(ar)
        heights = sc / rs * base[0]
        widths = sc * rs * base[1]
        sy, sx = f32(1.0) / f32(gh), f32(1.0) / f32(gw)
        yc = np.arange(gh, dtype=f32) * sy + f32(0.5) * sy
        xc = np.arange(gw, dtype=f32) * sx + f32(0.5) * sx
        for y in yc:
            for x in xc:
                for h, w in zip(heights, widths):
                    # corners (_center_size_bbox_to_corners_bbox) and back to centre-size
                    # (BoxList.get_center_coordinates_and_sizes), as the exporter stores them
                    ymin, xmin = y - f32(0.5) * h, x - f32(0.5) * w
                    ymax, xmax = y + f32(0.5) * h, x + f32(0.5) * w
                    hh, ww = ymax - ymin, xmax - xmin
                    out.append((ymin + hh / f32(2), xmin + ww / f32(2), hh, ww))
    return np.array(out, dtype=f32)


# ---------------------------------------------------------------------------------------------
# C output

def c_array(ctype, name, values, per_line=16):
    vals = list(values)
    lines = []
    for i in range(0, len(vals), per_line):
        lines.append("  " + ", ".join(vals[i:i + per_line]) + ",")
    if not vals:
        lines.append("  0,")
    return "static const %s %s[] = {\n%s\n};\n" % (ctype, name, "\n".join(lines))


def ints(a):
    return [str(int(v)) for v in np.asarray(a).reshape(-1)]


def floats(a):
    return [float(np.float32(v)).hex() + "f" for v in np.asarray(a, dtype=np.float32).reshape(-1)]


def hexf(v):
    return float(np.float32(v)).hex() + "f"


def dims4(shape):
    s = [1] * (4 - len(shape)) + [int(v) for v in shape]
    return "{%d, %d, %d, %d}" % tuple(s)


class Writer:
    def __init__(self, case):
        self.case = case
        self.body = []
        self.records = {k: [] for k in
                        ("conv", "add", "pad", "concat", "logistic", "quantize", "dequantize")}

    def emit(self, s):
        self.body.append(s)


# ---------------------------------------------------------------------------------------------
# Models

def build_models(tf, keras, rng):
    """(name, keras model, input float range, input type) for every case."""
    L = keras.layers
    cases = []

    def conv(name, hwc, filters, k, s, pad, act, seed, dil=1):
        keras.utils.set_random_seed(seed)
        x = keras.Input(hwc, batch_size=1)
        y = L.Conv2D(filters, k, strides=s, padding=pad, activation=act, dilation_rate=dil,
                     bias_initializer="random_normal")(x)
        cases.append((name, keras.Model(x, y), (-1.5, 2.5), "int8"))

    def dw(name, hwc, k, s, pad, act, mult, seed, dil=1):
        keras.utils.set_random_seed(seed)
        x = keras.Input(hwc, batch_size=1)
        y = L.DepthwiseConv2D(k, strides=s, padding=pad, activation=act, depth_multiplier=mult,
                              dilation_rate=dil, bias_initializer="random_normal")(x)
        cases.append((name, keras.Model(x, y), (-2.0, 3.0), "int8"))

    conv("conv_k3s2_same_relu6", (9, 11, 3), 8, 3, 2, "same", "relu6", 1)
    conv("conv_k3s1_valid", (7, 8, 5), 6, 3, 1, "valid", None, 2)
    conv("conv_k5s2_valid_relu", (10, 9, 4), 7, 5, 2, "valid", "relu", 3)
    conv("conv_k2s2_same", (6, 7, 8), 4, 2, 2, "same", None, 4)
    conv("conv_k3s2_same_even", (8, 10, 3), 16, 3, 2, "same", "relu6", 5)
    conv("conv1x1_relu6", (6, 5, 16), 24, 1, 1, "same", "relu6", 6)
    conv("conv1x1_odd", (5, 7, 13), 9, 1, 1, "valid", None, 7)
    conv("conv1x1_s2", (7, 7, 8), 12, 1, 2, "valid", None, 8)
    conv("conv_k3_dil2_valid", (9, 10, 4), 5, 3, 1, "valid", "relu", 9, dil=2)
    dw("dw_k3s1_same_relu6", (9, 10, 8), 3, 1, "same", "relu6", 1, 11)
    dw("dw_k3s2_same_relu6", (11, 9, 6), 3, 2, "same", "relu6", 1, 12)
    dw("dw_k3s2_same_even", (8, 10, 16), 3, 2, "same", "relu6", 1, 13)
    dw("dw_k3s2_valid", (8, 8, 5), 3, 2, "valid", None, 1, 14)
    dw("dw_k3s1_mult2", (7, 6, 3), 3, 1, "same", None, 2, 15)
    dw("dw_k5s1_same", (6, 7, 4), 5, 1, "same", "relu", 1, 16)
    dw("dw_k3_dil2_valid", (9, 8, 6), 3, 1, "valid", "relu6", 1, 17, dil=2)

    # Residual ADD (two branches so the inputs have different scales).
    for i, (hwc, act) in enumerate((((6, 7, 10), None), ((5, 5, 24), "relu"))):
        keras.utils.set_random_seed(20 + i)
        x = keras.Input(hwc, batch_size=1)
        a = L.Conv2D(hwc[2], 1, bias_initializer="random_normal")(x)
        y = L.Add()([x, a])
        if act:
            y = L.ReLU()(y)
        cases.append(("add_%d" % i, keras.Model(x, y), (-1.0, 2.0), "int8"))

    # PAD (symmetric and MobileNet's asymmetric ((0,1),(0,1))).
    for i, pad in enumerate((((1, 1), (1, 1)), ((0, 1), (0, 1)), ((2, 0), (1, 3)))):
        x = keras.Input((5, 6, 3), batch_size=1)
        y = L.ZeroPadding2D(pad)(x)
        cases.append(("pad_%d" % i, keras.Model(x, y), (-1.0, 4.0), "int8"))

    # CONCATENATION of differently scaled branches (the converter requantizes with QUANTIZE),
    # along channels and along the anchor axis after a reshape, as the SSD heads do.
    keras.utils.set_random_seed(30)
    x = keras.Input((4, 5, 6), batch_size=1)
    a = L.Conv2D(4, 1, bias_initializer="random_normal")(x)
    b = L.Conv2D(3, 3, padding="same", bias_initializer="random_normal")(x)
    cases.append(("concat_c", keras.Model(x, L.Concatenate(axis=-1)([a, b])), (-1.0, 1.0), "int8"))
    keras.utils.set_random_seed(31)
    x = keras.Input((4, 5, 8), batch_size=1)
    a = L.Reshape((-1, 4))(L.Conv2D(8, 1, bias_initializer="random_normal")(x))
    b = L.Reshape((-1, 4))(L.Conv2D(4, 3, strides=2, padding="same")(x))
    cases.append(("concat_anchors", keras.Model(x, L.Concatenate(axis=1)([a, b])), (-1.0, 1.0),
                  "int8"))

    # LOGISTIC: input all 256 values.
    for i, rng_in in enumerate(((-6.0, 6.0), (-3.0, 9.0))):
        x = keras.Input((256,), batch_size=1)
        y = L.Activation("sigmoid")(x)
        cases.append(("logistic_%d" % i, keras.Model(x, y), rng_in, "int8"))

    # Model edges: float in (QUANTIZE f32->s8), uint8 in (QUANTIZE u8->s8), float out
    # (DEQUANTIZE).
    keras.utils.set_random_seed(40)
    x = keras.Input((4, 4, 3), batch_size=1)
    y = L.Conv2D(5, 3, padding="same", bias_initializer="random_normal")(x)
    cases.append(("edges_float", keras.Model(x, y), (0.0, 1.0), "float32"))
    cases.append(("edges_uint8", keras.Model(x, y), (-0.5, 1.5), "uint8"))
    return cases


def convert(tf, model, in_range, in_type, rng):
    shape = [int(d) for d in model.inputs[0].shape]

    def rep():
        for _ in range(24):
            yield [rng.uniform(in_range[0], in_range[1], shape).astype(np.float32)]

    c = tf.lite.TFLiteConverter.from_keras_model(model)
    c.optimizations = [tf.lite.Optimize.DEFAULT]
    c.representative_dataset = rep
    c.target_spec.supported_ops = [tf.lite.OpsSet.TFLITE_BUILTINS_INT8]
    if in_type == "int8":
        c.inference_input_type = tf.int8
        c.inference_output_type = tf.int8
    elif in_type == "uint8":
        c.inference_input_type = tf.uint8
        c.inference_output_type = tf.int8
    return c.convert()


# ---------------------------------------------------------------------------------------------
# Per-op records

def op_options(tflite, op, cls):
    t = op.BuiltinOptions()
    o = cls()
    o.Init(t.Bytes, t.Pos)
    return o


def qparams(det):
    q = det["quantization_parameters"]
    return np.asarray(q["scales"], dtype=np.float32), np.asarray(q["zero_points"])


class DumpOp:
    """One operator of a model being dumped: its tensors' values and quantization, and the writer."""

    def __init__(self, tflite, interp, details, w, op, name, index):
        self.tflite, self.interp, self.details, self.w = tflite, interp, details, w
        self.op, self.name = op, name
        self.ins = [op.Inputs(j) for j in range(op.InputsLength())]
        self.outs = [op.Outputs(j) for j in range(op.OutputsLength())]
        self.tag = "%s_op%d" % (w.case, index)

    def g(self, t):
        return self.interp.get_tensor(t)

    def q(self, t):
        return qparams(self.details[t])


def dump_conv(d):
    tflite, w, tag, ins, outs = d.tflite, d.w, d.tag, d.ins, d.outs
    dw = d.name == "DEPTHWISE_CONV_2D"
    opt = op_options(tflite, d.op, tflite.DepthwiseConv2DOptions if dw else
                     tflite.Conv2DOptions)
    x, f, o = d.g(ins[0]), d.g(ins[1]), d.g(outs[0])
    bias = d.g(ins[2]) if len(ins) > 2 and ins[2] >= 0 else None
    s_in, z_in = d.q(ins[0])
    s_f, _ = d.q(ins[1])
    s_out, z_out = d.q(outs[0])
    cout = f.shape[3] if dw else f.shape[0]
    if len(s_f) == 1:
        s_f = np.repeat(s_f, cout)
    mult, shift = zip(*[quantize_multiplier(float(s_in[0]) * float(sf) / float(s_out[0]))
                        for sf in s_f])
    same = opt.Padding() == tflite.Padding.SAME
    sh, sw = opt.StrideH(), opt.StrideW()
    dh, dwf = opt.DilationHFactor(), opt.DilationWFactor()
    oh, pt = padding_out_and_before(same, x.shape[1], f.shape[1], sh, dh)
    ow, pl = padding_out_and_before(same, x.shape[2], f.shape[2], sw, dwf)
    assert (oh, ow) == tuple(o.shape[1:3]), (oh, ow, o.shape)
    act = opt.FusedActivationFunction()
    lo, hi = activation_range(act, s_out[0], int(z_out[0]))
    w.emit(c_array("int8_t", tag + "_in", ints(x)))
    w.emit(c_array("int8_t", tag + "_filter", ints(f)))
    w.emit(c_array("int32_t", tag + "_bias", ints(bias if bias is not None else [])))
    w.emit(c_array("int32_t", tag + "_mult", ints(mult), 8))
    w.emit(c_array("int32_t", tag + "_shift", ints(shift)))
    w.emit(c_array("float", tag + "_fscale", floats(s_f), 6))
    w.emit(c_array("int8_t", tag + "_out", ints(o)))
    w.records["conv"].append(
        "{\"%s\", %d, %s, %s, %s, %d, %d, %d, %d, %d, %d, %d, %d, %d, %d, %d, %d, %s, %s, "
        "%s_in, %s_filter, %s, %s_mult, %s_shift, %s_fscale, %s_out}" % (
            tag, 1 if dw else 0, dims4(x.shape), dims4(f.shape), dims4(o.shape),
            0 if same else 1, sh, sw, dh, dwf, pt, pl, int(z_in[0]), int(z_out[0]), act,
            lo, hi, hexf(s_in[0]), hexf(s_out[0]), tag, tag,
            (tag + "_bias") if bias is not None else "NULL", tag, tag, tag, tag))


def dump_add(d):
    w, tag, ins, outs = d.w, d.tag, d.ins, d.outs
    opt = op_options(d.tflite, d.op, d.tflite.AddOptions)
    a, b, o = d.g(ins[0]), d.g(ins[1]), d.g(outs[0])
    assert a.shape == b.shape == o.shape, "broadcast ADD not generated"
    (s1,), (z1,) = d.q(ins[0])
    (s2,), (z2,) = d.q(ins[1])
    (so,), (zo,) = d.q(outs[0])
    act = opt.FusedActivationFunction()
    lo, hi = activation_range(act, so, int(zo))
    tm = 2.0 * max(float(s1), float(s2))
    m1 = quantize_multiplier(float(s1) / tm)
    m2 = quantize_multiplier(float(s2) / tm)
    mo = quantize_multiplier(tm / ((1 << 20) * float(so)))
    w.emit(c_array("int8_t", tag + "_a", ints(a)))
    w.emit(c_array("int8_t", tag + "_b", ints(b)))
    w.emit(c_array("int8_t", tag + "_out", ints(o)))
    w.records["add"].append(
        "{\"%s\", %d, %d, %d, %d, %s, %s, %s, %d, %d, %d, {%d, %d}, {%d, %d}, {%d, %d}, "
        "%s_a, %s_b, %s_out}" % (
            tag, a.size, int(z1), int(z2), int(zo), hexf(s1), hexf(s2), hexf(so), act, lo,
            hi, m1[0], m1[1], m2[0], m2[1], mo[0], mo[1], tag, tag, tag))


def dump_pad(d):
    w, tag, ins, outs = d.w, d.tag, d.ins, d.outs
    x, pads, o = d.g(ins[0]), d.g(ins[1]), d.g(outs[0])
    _, (zo,) = d.q(outs[0])
    value = int(d.g(ins[2]).reshape(-1)[0]) if d.name == "PADV2" else int(zo)
    r = 4 - x.shape.__len__()
    before = [0] * r + [int(p[0]) for p in pads]
    after = [0] * r + [int(p[1]) for p in pads]
    w.emit(c_array("int8_t", tag + "_in", ints(x)))
    w.emit(c_array("int8_t", tag + "_out", ints(o)))
    w.records["pad"].append(
        "{\"%s\", %s, %s, {%s}, {%s}, %d, %s_in, %s_out}" % (
            tag, dims4(x.shape), dims4(o.shape), ", ".join(map(str, before)),
            ", ".join(map(str, after)), value, tag, tag))


def dump_concat(d):
    w, tag, ins, outs = d.w, d.tag, d.ins, d.outs
    opt = op_options(d.tflite, d.op, d.tflite.ConcatenationOptions)
    o = d.g(outs[0])
    axis = opt.Axis()
    if axis < 0:
        axis += len(o.shape)
    axis += 4 - len(o.shape)
    (so,), (zo,) = d.q(outs[0])
    dims, ptrs, rq = [], [], []
    for j, t in enumerate(ins):
        x = d.g(t)
        (si,), (zi,) = d.q(t)
        w.emit(c_array("int8_t", "%s_in%d" % (tag, j), ints(x)))
        dims.append(dims4(x.shape))
        ptrs.append("%s_in%d" % (tag, j))
        m = quantize_multiplier(float(si) / float(so))
        same = int(si == so and zi == zo)
        rq.append("{%d, %d, %d, %d, %d}" % (same, int(zi), int(zo), m[0], m[1]))
    w.emit("static const nn_dims_t %s_dims[] = {%s};\n" % (tag, ", ".join(dims)))
    w.emit("static const int8_t *const %s_ins[] = {%s};\n" % (tag, ", ".join(ptrs)))
    w.emit("static const golden_requant_t %s_rq[] = {%s};\n" % (tag, ", ".join(rq)))
    w.emit(c_array("int8_t", tag + "_out", ints(o)))
    w.records["concat"].append("{\"%s\", %d, %d, %s_dims, %s_ins, %s_rq, %s, %s_out}" % (
        tag, axis, len(ins), tag, tag, tag, dims4(o.shape), tag))


def dump_logistic(d):
    w, tag, ins, outs = d.w, d.tag, d.ins, d.outs
    x, o = d.g(ins[0]), d.g(outs[0])
    (si,), (zi,) = d.q(ins[0])
    (so,), (zo,) = d.q(outs[0])
    lut = logistic_lut(si, int(zi), so, int(zo))
    w.emit(c_array("int8_t", tag + "_lut", ints(lut)))
    w.emit(c_array("int8_t", tag + "_in", ints(x)))
    w.emit(c_array("int8_t", tag + "_out", ints(o)))
    w.records["logistic"].append(
        "{\"%s\", %d, %s, %d, %s, %d, %s_lut, %s_in, %s_out}" % (
            tag, x.size, hexf(si), int(zi), hexf(so), int(zo), tag, tag, tag))


def dump_quantize(d):
    w, tag, ins, outs = d.w, d.tag, d.ins, d.outs
    x, o = d.g(ins[0]), d.g(outs[0])
    (so,), (zo,) = d.q(outs[0])
    if x.dtype == np.float32:
        kind, si, zi, m = 2, np.float32(0), 0, (0, 0)
        w.emit(c_array("float", tag + "_in", floats(x), 6))
    else:
        (si,), (zi,) = d.q(ins[0])
        kind = 1 if x.dtype == np.uint8 else 0
        m = quantize_multiplier(float(si) / float(so))
        w.emit(c_array("uint8_t" if kind == 1 else "int8_t", tag + "_in", ints(x)))
    w.emit(c_array("int8_t", tag + "_out", ints(o)))
    w.records["quantize"].append(
        "{\"%s\", %d, %d, %s, %d, %s, %d, %d, %d, %s_in, %s_out}" % (
            tag, kind, x.size, hexf(si), int(zi), hexf(so), int(zo), m[0], m[1], tag, tag))


def dump_dequantize(d):
    w, tag = d.w, d.tag
    x, o = d.g(d.ins[0]), d.g(d.outs[0])
    (si,), (zi,) = d.q(d.ins[0])
    w.emit(c_array("int8_t", tag + "_in", ints(x)))
    w.emit(c_array("float", tag + "_out", floats(o), 6))
    w.records["dequantize"].append("{\"%s\", %d, %s, %d, %s_in, %s_out}" % (
        tag, x.size, hexf(si), int(zi), tag, tag))


DUMPERS = {"CONV_2D": dump_conv, "DEPTHWISE_CONV_2D": dump_conv, "ADD": dump_add, "PAD": dump_pad,
           "PADV2": dump_pad, "CONCATENATION": dump_concat, "LOGISTIC": dump_logistic,
           "QUANTIZE": dump_quantize, "DEQUANTIZE": dump_dequantize}


def dump_model(tflite, interp, buf, w):
    """Every op of DUMPERS in the model: inputs, parameters and outputs into w (others skipped)."""
    model = tflite.Model.GetRootAsModel(buf, 0)
    sg = model.Subgraphs(0)
    details = {d["index"]: d for d in interp.get_tensor_details()}
    bo = tflite.BuiltinOperator
    names = {v: k for k, v in bo.__dict__.items() if not k.startswith("_")}
    for i in range(sg.OperatorsLength()):
        op = sg.Operators(i)
        oc = model.OperatorCodes(op.OpcodeIndex())
        code = max(oc.BuiltinCode(), oc.DeprecatedBuiltinCode())
        name = names.get(code, str(code))
        if name in DUMPERS:
            DUMPERS[name](DumpOp(tflite, interp, details, w, op, name, i))


# ---------------------------------------------------------------------------------------------
# TFLite_Detection_PostProcess: a one-op model written directly as a flatbuffer (the converter
# only emits this custom op from the OD API export graph); the int8 box and score bytes are
# dequantized in float32 as the op's own int8 path does, the anchors are float.

def _fb_ivec(b, start, vals):
    start(b, len(vals))
    for v in reversed(vals):
        b.PrependInt32(v)
    return b.EndVector()


def _fb_offsets(b, start, offsets):
    """A vector of tables (offsets in file order)."""
    start(b, len(offsets))
    for t in reversed(offsets):
        b.PrependUOffsetTRelative(t)
    return b.EndVector()


def _fb_tensor(tflite, b, name, shape, ttype, buf):
    nm = b.CreateString(name)
    sh = _fb_ivec(b, tflite.TensorStartShapeVector, shape)
    tflite.TensorStart(b)
    tflite.TensorAddShape(b, sh)
    tflite.TensorAddType(b, ttype)
    tflite.TensorAddBuffer(b, buf)
    tflite.TensorAddName(b, nm)
    return tflite.TensorEnd(b)


def _pp_custom_options(num_classes, opts):
    """The op's flexbuffer options (fast NMS, one class per detection, the OD API box scales)."""
    from flatbuffers import flexbuffers

    fbb = flexbuffers.Builder()
    with fbb.Map():
        fbb.Int("max_detections", opts["max_detections"])
        fbb.Int("max_classes_per_detection", 1)
        fbb.Int("detections_per_class", 100)
        fbb.Bool("use_regular_nms", False)
        fbb.Float("nms_score_threshold", opts["score_threshold"])
        fbb.Float("nms_iou_threshold", opts["iou_threshold"])
        fbb.Int("num_classes", num_classes)
        fbb.Float("y_scale", 10.0)
        fbb.Float("x_scale", 10.0)
        fbb.Float("h_scale", 5.0)
        fbb.Float("w_scale", 5.0)
    return bytes(fbb.Finish())


def _pp_tensors(tflite, b, n, num_classes, m):
    """Boxes, scores, anchors (buffer 1) and the four outputs: the tensors vector."""
    T = tflite.TensorType
    tens = [_fb_tensor(tflite, b, "boxes", [1, n, 4], T.FLOAT32, 0),
            _fb_tensor(tflite, b, "scores", [1, n, num_classes + 1], T.FLOAT32, 0),
            _fb_tensor(tflite, b, "anchors", [n, 4], T.FLOAT32, 1),
            _fb_tensor(tflite, b, "det_boxes", [1, m, 4], T.FLOAT32, 0),
            _fb_tensor(tflite, b, "det_classes", [1, m], T.FLOAT32, 0),
            _fb_tensor(tflite, b, "det_scores", [1, m], T.FLOAT32, 0),
            _fb_tensor(tflite, b, "num_det", [1], T.FLOAT32, 0)]
    return _fb_offsets(b, tflite.SubGraphStartTensorsVector, tens)


def _pp_subgraph(tflite, b, tensors, custom):
    """The one operator (opcode 0, inputs 0..2, outputs 3..6) and its subgraph."""
    co = b.CreateNumpyVector(np.frombuffer(custom, dtype=np.uint8))
    ins = _fb_ivec(b, tflite.OperatorStartInputsVector, [0, 1, 2])
    outs = _fb_ivec(b, tflite.OperatorStartOutputsVector, [3, 4, 5, 6])
    tflite.OperatorStart(b)
    tflite.OperatorAddOpcodeIndex(b, 0)
    tflite.OperatorAddInputs(b, ins)
    tflite.OperatorAddOutputs(b, outs)
    tflite.OperatorAddCustomOptions(b, co)
    tflite.OperatorAddCustomOptionsFormat(b, tflite.CustomOptionsFormat.FLEXBUFFERS)
    op = tflite.OperatorEnd(b)
    ov = _fb_offsets(b, tflite.SubGraphStartOperatorsVector, [op])
    si = _fb_ivec(b, tflite.SubGraphStartInputsVector, [0, 1])
    so = _fb_ivec(b, tflite.SubGraphStartOutputsVector, [3, 4, 5, 6])
    tflite.SubGraphStart(b)
    tflite.SubGraphAddTensors(b, tensors)
    tflite.SubGraphAddInputs(b, si)
    tflite.SubGraphAddOutputs(b, so)
    tflite.SubGraphAddOperators(b, ov)
    return tflite.SubGraphEnd(b)


def _pp_opcode(tflite, b):
    cc = b.CreateString("TFLite_Detection_PostProcess")
    tflite.OperatorCodeStart(b)
    tflite.OperatorCodeAddDeprecatedBuiltinCode(b, tflite.BuiltinOperator.CUSTOM)
    tflite.OperatorCodeAddBuiltinCode(b, tflite.BuiltinOperator.CUSTOM)
    tflite.OperatorCodeAddCustomCode(b, cc)
    tflite.OperatorCodeAddVersion(b, 1)
    return tflite.OperatorCodeEnd(b)


def _pp_buffers(tflite, b, anchors):
    """Buffer 0 empty, buffer 1 the float32 anchors: the buffers vector."""
    data = b.CreateNumpyVector(np.frombuffer(anchors.astype(np.float32).tobytes(), dtype=np.uint8))
    tflite.BufferStart(b)
    empty = tflite.BufferEnd(b)
    tflite.BufferStart(b)
    tflite.BufferAddData(b, data)
    abuf = tflite.BufferEnd(b)
    return _fb_offsets(b, tflite.ModelStartBuffersVector, [empty, abuf])


def _pp_finish(tflite, b, buffers, opcode, subgraph):
    ocv = _fb_offsets(b, tflite.ModelStartOperatorCodesVector, [opcode])
    sgv = _fb_offsets(b, tflite.ModelStartSubgraphsVector, [subgraph])
    desc = b.CreateString("scout gen_golden TFLite_Detection_PostProcess")
    tflite.ModelStart(b)
    tflite.ModelAddVersion(b, 3)
    tflite.ModelAddOperatorCodes(b, ocv)
    tflite.ModelAddSubgraphs(b, sgv)
    tflite.ModelAddDescription(b, desc)
    tflite.ModelAddBuffers(b, buffers)
    b.Finish(tflite.ModelEnd(b), file_identifier=b"TFL3")
    return bytes(b.Output())


def postprocess_model(tflite, anchors, num_classes, opts):
    import flatbuffers

    b = flatbuffers.Builder(1 << 16)
    custom = _pp_custom_options(num_classes, opts)
    tensors = _pp_tensors(tflite, b, len(anchors), num_classes, opts["max_detections"])
    subgraph = _pp_subgraph(tflite, b, tensors, custom)
    opcode = _pp_opcode(tflite, b)
    buffers = _pp_buffers(tflite, b, anchors)
    return _pp_finish(tflite, b, buffers, opcode, subgraph)


POSTPROCESS_CASES = (
    # name, seed, box (scale, zp), score (scale, zp), score threshold, IoU threshold, max det
    ("pp_default", 1, (0.05, 0), (1.0 / 256, -128), 0.5, 0.5, 10),
    ("pp_iou06", 2, (0.04, 3), (1.0 / 256, -128), 0.3, 0.6, 10),
    ("pp_sparse", 3, (0.06, -2), (0.0045, -120), 0.9, 0.5, 10),
)


def write_postprocess(tflite, lit, out_dir, stamp, headers):
    anchors = ssd_anchors()
    n = len(anchors)
    recs = []
    body = []
    for name, seed, bq, sq, thr, iou, m in POSTPROCESS_CASES:
        buf = postprocess_model(tflite, anchors, 2,
                                dict(max_detections=m, score_threshold=thr, iou_threshold=iou))
        it = lit.Interpreter(model_content=buf,
                             experimental_op_resolver_type=lit.OpResolverType.BUILTIN_REF)
        it.allocate_tensors()
        r = np.random.default_rng(seed)
        boxes = r.integers(-60, 61, (1, n, 4)).astype(np.int8)
        scores = r.integers(-128, 128, (1, n, 3)).astype(np.int8)
        ind = {d["name"]: d["index"] for d in it.get_tensor_details()}
        f32 = np.float32
        it.set_tensor(ind["boxes"], (f32(bq[0]) * (boxes.astype(f32) - f32(bq[1]))).astype(f32))
        it.set_tensor(ind["scores"], (f32(sq[0]) * (scores.astype(f32) - f32(sq[1]))).astype(f32))
        it.invoke()
        count = int(it.get_tensor(ind["num_det"])[0])
        det_boxes = it.get_tensor(ind["det_boxes"])[0][:count]
        det_cls = it.get_tensor(ind["det_classes"])[0][:count].astype(np.int64)
        det_sc = it.get_tensor(ind["det_scores"])[0][:count]
        size = np.array([240.0, 320.0, 240.0, 320.0])
        px16 = [[int(tflite_round(float(v) * s * 16.0)) for v, s in zip(bx, size)]
                for bx in det_boxes]
        q16 = [[int(tflite_round(float(v) * 65536.0)) for v in bx] for bx in det_boxes]
        mb, mbs = quantize_multiplier(float(np.float32(bq[0])) * 65536.0)
        ms, mss = quantize_multiplier(float(np.float32(sq[0])) * 65536.0)
        body.append(c_array("int8_t", name + "_boxes", ints(boxes)))
        body.append(c_array("int8_t", name + "_scores", ints(scores)))
        body.append(c_array("int32_t", name + "_px16", ints(px16 or [0]), 8))
        body.append(c_array("int32_t", name + "_q16", ints(q16 or [0]), 8))
        body.append(c_array("int32_t", name + "_cls", ints(det_cls if count else [0])))
        body.append(c_array("int32_t", name + "_score_q16",
                            ints([tflite_round(float(v) * 65536.0) for v in det_sc] or [0])))
        recs.append("{\"%s\", %d, %d, {%d, %d}, %d, {%d, %d}, %d, %d, %d, %d, %s_boxes, "
                    "%s_scores, %s_px16, %s_q16, %s_cls, %s_score_q16}" % (
                        name, count, bq[1], mb, mbs, sq[1], ms, mss,
                        int(tflite_round(thr * 65536.0)), int(tflite_round(iou * 65536.0)), m, n,
                        name, name, name, name, name, name))
        print("%-24s TFLite_Detection_PostProcess, %d detections" % (name, count))
    with open(os.path.join(out_dir, "ssd_postprocess.h"), "w") as f:
        f.write("/* Generated by tools/nn/gen_golden.py (%s). Do not edit.\n"
                " * TFLite_Detection_PostProcess (fast NMS) on random int8 inputs with the default\n"
                " * anchors (ssd_anchors.h): boxes in 1/16 pixel of 240x320 and in Q16. */\n"
                "#include <stdint.h>\n#include \"nn/nn_types.h\"\n" % stamp)
        f.write("typedef struct golden_postprocess {\n  const char *name;\n  int32_t count, box_zp;\n"
                "  nn_quant_t box_quant;\n  int32_t score_zp;\n  nn_quant_t score_quant;\n"
                "  int32_t score_threshold_q16, iou_threshold_q16, max_detections, num_anchors;\n"
                "  const int8_t *boxes, *scores;\n  const int32_t *px16, *q16, *cls, *score_q16;\n"
                "} golden_postprocess_t;\n")
        f.write("".join(body))
        f.write("static const golden_postprocess_t golden_postprocess[] = {\n  %s,\n};\n"
                % ",\n  ".join(recs))
        f.write("#define GOLDEN_POSTPROCESS_COUNT %d\n" % len(recs))
    headers.append("ssd_postprocess.h")


# ---------------------------------------------------------------------------------------------

RECORD_TYPES = dict(conv="golden_conv_t", add="golden_add_t", pad="golden_pad_t",
                    concat="golden_concat_t", logistic="golden_logistic_t",
                    quantize="golden_quantize_t", dequantize="golden_dequantize_t")


def case_input(inp, name, in_range, rng):
    """The random input of one case: float in in_range, any uint8, every int8 value once for
    logistic cases, else any int8."""
    shape = inp["shape"]
    if inp["dtype"] == np.float32:
        return rng.uniform(in_range[0], in_range[1], shape).astype(np.float32)
    if inp["dtype"] == np.uint8:
        return rng.integers(0, 256, shape, dtype=np.uint8)
    if name.startswith("logistic"):
        return rng.permutation(np.arange(-128, 128, dtype=np.int8)).reshape(shape)
    return rng.integers(-128, 128, shape, dtype=np.int8)


def write_case(tf, tflite, lit, case, rng, out_dir, stamp):
    """Converts, runs and dumps one model into <name>.h; returns (file name, its Writer)."""
    name, model, in_range, in_type = case
    buf = convert(tf, model, in_range, in_type, rng)
    it = lit.Interpreter(model_content=buf,
                         experimental_op_resolver_type=lit.OpResolverType.BUILTIN_REF,
                         experimental_preserve_all_tensors=True)
    it.allocate_tensors()
    inp = it.get_input_details()[0]
    it.set_tensor(inp["index"], case_input(inp, name, in_range, rng))
    it.invoke()
    w = Writer(name)
    dump_model(tflite, it, buf, w)
    fname = "%s.h" % name
    with open(os.path.join(out_dir, fname), "w") as f:
        f.write("/* Generated by tools/nn/gen_golden.py (%s). Do not edit. */\n" % stamp)
        f.write("".join(w.body))
    print("%-24s %s" % (name, ", ".join("%s x%d" % (k, len(v))
                                      for k, v in w.records.items() if v)))
    return fname, w


def write_anchors(out_dir, stamp, headers):
    anchors = ssd_anchors()
    q16 = np.array([[int(tflite_round(float(v) * 65536.0)) for v in a] for a in anchors])
    with open(os.path.join(out_dir, "ssd_anchors.h"), "w") as f:
        f.write("/* Generated by tools/nn/gen_golden.py (%s). Do not edit.\n"
                " * SSD anchors of the default configuration (yc, xc, h, w) x 65536. */\n"
                "#include <stdint.h>\n" % stamp)
        f.write("#define GOLDEN_SSD_ANCHOR_COUNT %d\n" % len(q16))
        f.write(c_array("int32_t", "golden_ssd_anchors_q16", ints(q16), 8))
    headers.append("ssd_anchors.h")


def write_index(out_dir, stamp, headers, all_records):
    """golden_all.h: the stamp, every header, and one record table per op kind."""
    with open(os.path.join(out_dir, "golden_all.h"), "w") as f:
        f.write("/* Generated by tools/nn/gen_golden.py. Do not edit. */\n")
        f.write("#ifndef GOLDEN_ALL_H\n#define GOLDEN_ALL_H\n#include \"golden_types.h\"\n")
        f.write("#define GOLDEN_STAMP \"%s\"\n" % stamp)
        for h in headers:
            f.write("#include \"%s\"\n" % h)
        for k, recs in all_records.items():
            f.write("static const %s golden_%s[] = {\n  %s,\n};\n" % (
                RECORD_TYPES[k], k, ",\n  ".join(recs) if recs else "{0}"))
            f.write("#define GOLDEN_%s_COUNT %d\n" % (k.upper(), len(recs)))
        f.write("#endif\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--out", default=os.path.join(here, "..", "..", "tests", "nn", "kernels",
                                                  "golden"))
    ap.add_argument("--seed", type=int, default=2024)
    args = ap.parse_args()

    import tensorflow as tf
    import keras
    import tflite
    from ai_edge_litert import interpreter as lit
    from importlib.metadata import version

    stamp = "generator %s, tensorflow %s, ai-edge-litert %s, tflite %s, numpy %s" % (
        GENERATOR_VERSION, tf.__version__, version("ai-edge-litert"), version("tflite"),
        np.__version__)
    out_dir = os.path.abspath(args.out)
    os.makedirs(out_dir, exist_ok=True)
    rng = np.random.default_rng(args.seed)
    headers = []
    all_records = {k: [] for k in RECORD_TYPES}
    for case in build_models(tf, keras, rng):
        fname, w = write_case(tf, tflite, lit, case, rng, out_dir, stamp)
        headers.append(fname)
        for k in all_records:
            all_records[k] += w.records[k]
    write_anchors(out_dir, stamp, headers)
    write_postprocess(tflite, lit, out_dir, stamp, headers)
    write_index(out_dir, stamp, headers, all_records)
    total = sum(os.path.getsize(os.path.join(out_dir, h)) for h in headers)
    print("wrote %d headers, %d bytes, to %s" % (len(headers) + 1, total, out_dir))
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Import an int8 .tflite SSD detector into the scout model format (docs/model_format.md).

  python3 tools/nn/import_tflite.py MODEL.tflite -o MODEL.bin [--labels bottle,tin_can] [SSD flags]

Supported ops: CONV_2D, DEPTHWISE_CONV_2D, ADD, PAD/PADV2, RESHAPE, CONCATENATION, LOGISTIC,
QUANTIZE (int8 -> int8 inside the graph; float -> int8 at the input edge), DEQUANTIZE (at the
output edge) and a final TFLite_Detection_PostProcess custom op, whose anchors and options are
then taken from the model. Without it the model's outputs must be box encodings [1, N, 4] and
class scores [1, N, C+1] (raw or after LOGISTIC) and the anchors follow the SSD flags.

All integer kernel parameters (per-channel Q31 multipliers and shifts, ADD parameters,
activation clamps, LOGISTIC tables) are computed here exactly as TFLite's Prepare functions do.
Needs numpy, tflite and flatbuffers (tools/nn/requirements-runtime.txt).

The class names (--labels, in class order; by default bottle,tin_can for a model of 2 classes,
the scout dataset's categories, else none) go into the model's label blob.
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scoutmodel as sm  # noqa: E402
from add_postprocess import ANCHOR_SETS, anchor_set, default_grids  # noqa: E402

try:
    import tflite
except ImportError:  # pragma: no cover
    sys.exit("import_tflite: the 'tflite' package is missing (pip install -r tools/nn/requirements-runtime.txt)")


class ImportError_(Exception):
    pass


def tf_round(x):
    # std::round / TfLiteRound: half away from zero.
    return math.floor(x + 0.5) if x >= 0 else -math.floor(-x + 0.5)


def quantize_multiplier(d):
    """TFLite QuantizeMultiplier: d ~= m * 2^(shift - 31), m in [2^30, 2^31)."""
    if d == 0.0:
        return 0, 0
    q, shift = math.frexp(d)
    q_fixed = int(tf_round(q * (1 << 31)))
    if q_fixed == (1 << 31):
        q_fixed //= 2
        shift += 1
    if shift < -31:
        return 0, 0
    if shift > 30:
        shift, q_fixed = 30, (1 << 31) - 1
    return q_fixed, shift


def activation_range(act, scale, zp):
    s = np.float32(scale)

    def q(f):
        return zp + int(tf_round(float(np.float32(f) / s)))

    if act == 0:  # NONE
        return -128, 127
    if act == 1:  # RELU
        return max(-128, q(0.0)), 127
    if act == 2:  # RELU_N1_TO_1
        return max(-128, q(-1.0)), min(127, q(1.0))
    if act == 3:  # RELU6
        return max(-128, q(0.0)), min(127, q(6.0))
    raise ImportError_("fused activation %d is not supported" % act)


def logistic_lut(s_in, zp_in, s_out, zp_out):
    # Desktop TFLite's LUTPopulate in float32: round(sigmoid(s_in (q - zp_in)) / s_out) + zp_out.
    s_in, s_out = np.float32(s_in), np.float32(s_out)
    inv = np.float32(1.0) / s_out
    lut = np.zeros(256, dtype=np.int8)
    for v in range(-128, 128):
        deq = np.float32(s_in * np.float32(v - zp_in))
        tr = np.float32(np.float32(1.0) / (np.float32(1.0) + np.exp(np.float32(-deq))))
        r = np.float32(tr * inv)
        r = np.float32(tf_round(float(r)))
        qv = int(r + np.float32(zp_out))
        lut[v & 0xFF] = max(-128, min(127, qv))
    return lut


def same_pads(size, k, s):
    out = (size + s - 1) // s
    total = max((out - 1) * s + k - size, 0)
    return total // 2, total - total // 2


OPNAMES = {v: k for k, v in tflite.BuiltinOperator.__dict__.items() if not k.startswith("_")}
TYPES = {v: k for k, v in tflite.TensorType.__dict__.items() if not k.startswith("_")}


def options(op, cls):
    o = cls()
    t = op.BuiltinOptions()
    if t is None:
        return None
    o.Init(t.Bytes, t.Pos)
    return o


class Importer:
    def __init__(self, path, args):
        self.buf = open(path, "rb").read()
        self.args = args
        self.m = tflite.Model.GetRootAsModel(self.buf, 0)
        if self.m.SubgraphsLength() != 1:
            raise ImportError_("models with %d subgraphs are not supported" % self.m.SubgraphsLength())
        self.sg = self.m.Subgraphs(0)
        self.out = sm.Model()
        self.ids = {}
        self.producer = {}
        for i in range(self.sg.OperatorsLength()):
            for t in self.sg.Operators(i).OutputsAsNumpy():
                self.producer[int(t)] = i

    # -- tflite helpers ------------------------------------------------------------------------
    def opname(self, op):
        oc = self.m.OperatorCodes(op.OpcodeIndex())
        code = max(oc.BuiltinCode(), oc.DeprecatedBuiltinCode())
        if code == tflite.BuiltinOperator.CUSTOM:
            return "CUSTOM:" + (oc.CustomCode() or b"").decode()
        return OPNAMES.get(code, "op %d" % code)

    def tensor(self, i):
        return self.sg.Tensors(int(i))

    def tname(self, i):
        return self.tensor(i).Name().decode(errors="replace")

    def shape(self, i):
        t = self.tensor(i)
        return [int(d) for d in t.ShapeAsNumpy()] if t.ShapeLength() else []

    def ttype(self, i):
        return TYPES.get(self.tensor(i).Type(), "?")

    def quant(self, i):
        q = self.tensor(i).Quantization()
        if q is None or q.ScaleLength() == 0:
            return None, None, 0
        return ([float(s) for s in q.ScaleAsNumpy()],
                [int(z) for z in q.ZeroPointAsNumpy()] if q.ZeroPointLength() else [0],
                q.QuantizedDimension())

    def data(self, i):
        t = self.tensor(i)
        b = self.m.Buffers(t.Buffer())
        if b is None:
            return None
        if b.DataLength() > 0:
            raw = b.DataAsNumpy().tobytes()
        elif b.Offset() > 1:
            raw = self.buf[b.Offset():b.Offset() + b.Size()]
        else:
            return None
        dt = {"INT8": np.int8, "INT32": "<i4", "FLOAT32": "<f4", "UINT8": np.uint8,
              "INT64": "<i8"}.get(self.ttype(i))
        if dt is None:
            raise ImportError_("tensor %s has unsupported constant type %s" % (self.tname(i), self.ttype(i)))
        return np.frombuffer(raw, dtype=dt).reshape(self.shape(i))

    # -- our tensors ---------------------------------------------------------------------------
    def act(self, i):
        i = int(i)
        if i in self.ids:
            return self.ids[i]
        if self.ttype(i) != "INT8":
            raise ImportError_("activation %s is %s, only int8 is supported" % (self.tname(i), self.ttype(i)))
        scales, zps, _ = self.quant(i)
        if not scales or len(scales) != 1:
            raise ImportError_("activation %s needs one scale" % self.tname(i))
        shape = self.shape(i)
        if not 1 <= len(shape) <= 4:
            raise ImportError_("activation %s has rank %d" % (self.tname(i), len(shape)))
        tid = self.out.add_tensor(sm.Tensor(self.tname(i), shape, scales=scales, zero_point=zps[0]))
        self.ids[i] = tid
        return tid

    def const(self, i, want):
        arr = self.data(i)
        if arr is None:
            raise ImportError_("tensor %s should be a constant" % self.tname(i))
        scales, zps, axis = self.quant(i)
        if want == "INT8":
            if self.ttype(i) != "INT8":
                raise ImportError_("weights %s are %s, expected int8" % (self.tname(i), self.ttype(i)))
            if any(z != 0 for z in zps):
                raise ImportError_("weights %s are not symmetric" % self.tname(i))
            t = sm.Tensor(self.tname(i), arr.shape, sm.INT8, sm.CONSTANT, scales=scales,
                          quant_axis=axis if len(scales) > 1 else 0xFF, data=arr)
        else:
            if self.ttype(i) != "INT32":
                raise ImportError_("bias %s is %s, expected int32" % (self.tname(i), self.ttype(i)))
            t = sm.Tensor(self.tname(i), arr.shape, sm.INT32, sm.CONSTANT, data=arr)
        return self.out.add_tensor(t), scales

    def scale_zp(self, i):
        scales, zps, _ = self.quant(i)
        return scales[0], zps[0]

    # -- graph -----------------------------------------------------------------------------------
    def run(self):
        sg = self.sg
        ins = [int(i) for i in sg.InputsAsNumpy()]
        outs = [int(i) for i in sg.OutputsAsNumpy()]
        if len(ins) != 1:
            raise ImportError_("the model has %d inputs, expected 1 image" % len(ins))
        skip = set()
        graph_in = self.graph_input(ins[0], skip)
        post = self.find_postprocess()
        ssd = self.default_ssd()
        if post is not None:
            box, score = self.outputs_from_postprocess(post, ssd, skip)
        else:
            box, score = self.outputs_from_shapes(outs)
        # Float outputs behind DEQUANTIZE: take the int8 tensor.
        box = self.before_dequantize(box, skip)
        score = self.before_dequantize(score, skip)
        bs, ss = self.check_output_shapes(box, score)
        needed = self.needed_ops(graph_in, box, score, skip)
        self.emit(graph_in, box, score, needed)
        self.finish_ssd(ssd, post, graph_in, score, bs, ss)
        self.out.ssd = ssd
        return self.out

    def graph_input(self, graph_in, skip):
        """The int8 input: a float input must feed exactly one QUANTIZE (skipped)."""
        sg = self.sg
        if self.ttype(graph_in) != "FLOAT32":
            return graph_in
        cons = [k for k in range(sg.OperatorsLength()) if graph_in in sg.Operators(k).InputsAsNumpy()]
        if len(cons) != 1 or self.opname(sg.Operators(cons[0])) != "QUANTIZE":
            raise ImportError_("float input must feed exactly one QUANTIZE op")
        skip.add(cons[0])
        return int(sg.Operators(cons[0]).OutputsAsNumpy()[0])

    def find_postprocess(self):
        """Index of the last TFLite_Detection_PostProcess op, or None."""
        post = None
        for k in range(self.sg.OperatorsLength()):
            if self.opname(self.sg.Operators(k)) == "CUSTOM:TFLite_Detection_PostProcess":
                post = k
        return post

    def outputs_from_postprocess(self, post, ssd, skip):
        """Box and score tensors feeding the post-processing op; its anchors and options go to ssd."""
        op = self.sg.Operators(post)
        pin = [int(i) for i in op.InputsAsNumpy()]
        box, score = pin[0], pin[1]
        anchors = self.data(pin[2])
        if anchors is None:
            raise ImportError_("TFLite_Detection_PostProcess anchors are not a constant")
        anchors = anchors.astype(np.float64)
        sc, zp, _ = self.quant(pin[2])
        if sc and self.ttype(pin[2]) != "FLOAT32":
            anchors = (anchors - zp[0]) * sc[0]
        opts = self.custom_options(op)
        skip.add(post)
        ssd.update(anchors=anchors.reshape(-1, 4).tolist(), grids=[], aspects=[1.0])
        ssd["num_classes"] = int(opts.get("num_classes", ssd["num_classes"]))
        ssd["max_detections"] = int(opts.get("max_detections", ssd["max_detections"]))
        ssd["score_threshold"] = float(opts.get("nms_score_threshold", ssd["score_threshold"]))
        ssd["iou_threshold"] = float(opts.get("nms_iou_threshold", ssd["iou_threshold"]))
        ssd["scales"] = [float(opts.get(k, d)) for k, d in
                         (("y_scale", 10.0), ("x_scale", 10.0), ("h_scale", 5.0), ("w_scale", 5.0))]
        if int(opts.get("max_classes_per_detection", 1)) != 1:
            raise ImportError_("max_classes_per_detection != 1 is not supported")
        if opts.get("use_regular_nms", False):
            print("import_tflite: note: the model asks for regular NMS; scout does fast NMS")
        return box, score

    def outputs_from_shapes(self, outs):
        """Box and score among the two graph outputs: --box-output, the one ending in 4, or 'box'."""
        if len(outs) != 2:
            raise ImportError_("expected 2 outputs (box encodings [1,N,4], class scores [1,N,C+1]) "
                               "or a TFLite_Detection_PostProcess op; got %d outputs" % len(outs))
        if self.args.box_output is not None:
            box = outs[self.args.box_output]
        else:
            box = self.pick_box_output(outs)
        score = outs[1] if box == outs[0] else outs[0]
        return box, score

    def pick_box_output(self, outs):
        fours = [o for o in outs if self.shape(o)[-1:] == [4]]
        named = [o for o in fours if "box" in self.tname(o).lower()]
        if len(fours) == 1:
            return fours[0]
        if len(named) == 1:
            return named[0]
        if fours:
            raise ImportError_("both outputs end in 4: pick the box output with --box-output")
        raise ImportError_("no output of shape [1, N, 4] (box encodings)")

    def before_dequantize(self, t, skip):
        """The int8 tensor behind a DEQUANTIZE that makes `t` (the DEQUANTIZE skipped), else t."""
        if self.ttype(t) == "FLOAT32" and t in self.producer and \
                self.opname(self.sg.Operators(self.producer[t])) == "DEQUANTIZE":
            skip.add(self.producer[t])
            t = int(self.sg.Operators(self.producer[t]).InputsAsNumpy()[0])
        return t

    def check_output_shapes(self, box, score):
        bs, ss = self.shape(box), self.shape(score)
        if len(bs) != 3 or bs[0] != 1 or bs[2] != 4:
            raise ImportError_("box encodings %s have shape %s, expected [1, N, 4]" % (self.tname(box), bs))
        if len(ss) != 3 or ss[0] != 1 or ss[1] != bs[1] or ss[2] < 2:
            raise ImportError_("class scores %s have shape %s, expected [1, N, C+1]" % (self.tname(score), ss))
        return bs, ss

    def needed_ops(self, graph_in, box, score, skip):
        """Ops needed for the two outputs (from the input, skipped ones left out)."""
        needed, stack = set(), [box, score]
        while stack:
            t = stack.pop()
            if t == graph_in or t not in self.producer:
                continue
            k = self.producer[t]
            if k in needed or k in skip:
                continue
            needed.add(k)
            stack += [int(i) for i in self.sg.Operators(k).InputsAsNumpy() if i >= 0]
        return needed

    def emit(self, graph_in, box, score, needed):
        """Our tensors and layers, in file order; both outputs must come from the input."""
        self.out.input = self.act(graph_in)
        for k in sorted(needed):
            self.convert(k)
        self.out.box = self.act(box)
        self.out.score = self.act(score)
        for t in (box, score):
            if t not in self.producer or self.producer[t] not in needed:
                raise ImportError_("output %s is not computed from the input" % self.tname(t))

    def finish_ssd(self, ssd, post, graph_in, score, bs, ss):
        """Image size, class columns, logits or probabilities, and the anchors' count."""
        n = bs[1]
        in_shape = self.shape(graph_in)
        ssd["image_h"], ssd["image_w"] = in_shape[1], in_shape[2]
        ssd["class_offset"] = ss[2] - ssd["num_classes"] if post is not None else 1
        if post is None:
            ssd["num_classes"] = ss[2] - 1
        if ssd["class_offset"] not in (0, 1):
            raise ImportError_("score columns %d do not match %d classes" % (ss[2], ssd["num_classes"]))
        last = self.producer.get(score)
        ssd["scores_are_logits"] = not (last is not None and self.opname(self.sg.Operators(last)) == "LOGISTIC")
        ssd["num_anchors"] = n
        if post is None and self.args.anchor_set != "odapi":
            grids = ssd["grids"] or default_grids(in_shape[1], in_shape[2], self.args.num_layers)
            ssd.update(anchors=anchor_set(self.args.anchor_set, in_shape[1], in_shape[2],
                                          grids).astype(np.float64).tolist(),
                       grids=[], aspects=[1.0])
        if ssd.get("anchors") is None:
            self.check_generated_anchors(ssd, n, in_shape)
        elif len(ssd["anchors"]) != n:
            raise ImportError_("%d anchors for %d boxes" % (len(ssd["anchors"]), n))

    def check_generated_anchors(self, ssd, n, in_shape):
        """Without a post-processing op: grids (given or halved from input / 16) must give n anchors."""
        if not ssd["grids"]:
            g, h, w = [], -(-in_shape[1] // 16), -(-in_shape[2] // 16)
            for _ in range(self.args.num_layers):
                g.append((h, w))
                h, w = -(-h // 2), -(-w // 2)
            ssd["grids"] = g
        cnt = sum(gh * gw * (3 if (i == 0 and ssd["reduce_lowest"]) else
                             len(ssd["aspects"]) + (1 if ssd["interpolated"] > 0 else 0))
                  for i, (gh, gw) in enumerate(ssd["grids"]))
        if cnt != n:
            raise ImportError_("the anchor generator gives %d anchors, the outputs have %d: set "
                               "--grids/--num-layers to the model's feature maps" % (cnt, n))

    def default_ssd(self):
        a = self.args
        grids = []
        if a.grids:
            grids = [tuple(int(v) for v in g.split("x")) for g in a.grids.split(",")]
        return {"num_classes": 0, "max_detections": a.max_detections,
                "score_threshold": a.score_threshold, "iou_threshold": a.iou_threshold,
                "scales": [10.0, 10.0, 5.0, 5.0], "min_scale": a.min_scale, "max_scale": a.max_scale,
                "aspects": [float(eval_ratio(r)) for r in a.aspect_ratios.split(",")],
                "interpolated": 1.0, "reduce_lowest": not a.no_reduce_lowest, "grids": grids,
                "anchors": None}

    def custom_options(self, op):
        raw = op.CustomOptionsAsNumpy()
        if isinstance(raw, int) or raw is None:
            return {}
        from flatbuffers import flexbuffers
        return flexbuffers.Loads(bytes(raw.tobytes()))

    def convert(self, k):
        op = self.sg.Operators(k)
        name = self.opname(op)
        ins = [int(i) for i in op.InputsAsNumpy()]
        out_t = int(op.OutputsAsNumpy()[0])
        converters = {"CONV_2D": self.conv, "DEPTHWISE_CONV_2D": self.conv, "ADD": self.add,
                      "PAD": self.pad, "PADV2": self.pad, "RESHAPE": self.reshape,
                      "CONCATENATION": self.concatenation, "LOGISTIC": self.logistic,
                      "QUANTIZE": self.quantize}
        try:
            if name not in converters:
                raise ImportError_("unsupported op %s" % name)
            converters[name](op, name, ins, out_t)
        except ImportError_ as e:
            raise ImportError_("op %d (%s, output %s): %s" % (k, name, self.tname(out_t), e))

    def add(self, op, name, ins, out_t):
        o = options(op, tflite.AddOptions)
        act = o.FusedActivationFunction() if o else 0
        s1, z1 = self.scale_zp(ins[0])
        s2, z2 = self.scale_zp(ins[1])
        so, zo = self.scale_zp(out_t)
        if self.shape(ins[0]) != self.shape(out_t) or self.shape(ins[1]) != self.shape(out_t):
            raise ImportError_("broadcasting ADD is not supported")
        s1f, s2f, sof = np.float32(s1), np.float32(s2), np.float32(so)
        twice = float(np.float32(2) * max(s1f, s2f))
        m1 = quantize_multiplier(float(s1f) / twice)
        m2 = quantize_multiplier(float(s2f) / twice)
        mo = quantize_multiplier(twice / float(np.float32((1 << 20) * sof)))
        a_ = self.act(ins[0]), self.act(ins[1])
        self.out.layers.append(sm.Layer("ADD", a_, self.act(out_t), act=activation_range(act, so, zo),
                                        multipliers=[m1[0], m2[0], mo[0]], shifts=[m1[1], m2[1], mo[1]],
                                        param0=20, name=self.tname(out_t)))

    def pad(self, op, name, ins, out_t):
        pads = self.data(ins[1])
        if pads is None or pads.shape != (4, 2):
            raise ImportError_("paddings must be a constant [4, 2]")
        if pads[0].any() or pads[3].any():
            raise ImportError_("padding of the batch or channel axis is not supported")
        if name == "PADV2":
            v = self.data(ins[2])
            if v is None or int(v.reshape(-1)[0]) != self.scale_zp(out_t)[1]:
                raise ImportError_("PADV2 with a value other than the zero point")
        p = [int(pads[1][0]), int(pads[2][0]), int(pads[1][1]), int(pads[2][1])]
        self.out.layers.append(sm.Layer("PAD", [self.act(ins[0])], self.act(out_t), pads=p,
                                        name=self.tname(out_t)))

    def reshape(self, op, name, ins, out_t):
        self.out.layers.append(sm.Layer("RESHAPE", [self.act(ins[0])], self.act(out_t), name=self.tname(out_t)))

    def concatenation(self, op, name, ins, out_t):
        o = options(op, tflite.ConcatenationOptions)
        if o.FusedActivationFunction() != 0:
            raise ImportError_("a fused activation on CONCATENATION is not supported")
        axis = o.Axis()
        rank = len(self.shape(out_t))
        if axis < 0:
            axis += rank
        self.out.layers.append(sm.Layer("CONCATENATION", [self.act(i) for i in ins], self.act(out_t),
                                        param0=axis, name=self.tname(out_t)))

    def logistic(self, op, name, ins, out_t):
        si, zi = self.scale_zp(ins[0])
        so, zo = self.scale_zp(out_t)
        self.out.layers.append(sm.Layer("LOGISTIC", [self.act(ins[0])], self.act(out_t),
                                        lut=logistic_lut(si, zi, so, zo), name=self.tname(out_t)))

    def quantize(self, op, name, ins, out_t):
        if self.ttype(ins[0]) != "INT8":
            raise ImportError_("QUANTIZE from %s inside the graph is not supported" % self.ttype(ins[0]))
        si, _ = self.scale_zp(ins[0])
        so, _ = self.scale_zp(out_t)
        m = quantize_multiplier(float(np.float32(si)) / float(np.float32(so)))
        self.out.layers.append(sm.Layer("QUANTIZE", [self.act(ins[0])], self.act(out_t),
                                        multipliers=[m[0]], shifts=[m[1]], name=self.tname(out_t)))

    def conv(self, op, name, ins, out_t):
        dw = name == "DEPTHWISE_CONV_2D"
        o = options(op, tflite.DepthwiseConv2DOptions if dw else tflite.Conv2DOptions)
        if o.DilationHFactor() != 1 or o.DilationWFactor() != 1:
            raise ImportError_("dilation is not supported")
        x = self.act(ins[0])
        wid, wscales = self.const(ins[1], "INT8")
        bid = sm.NO_TENSOR
        if len(ins) > 2 and ins[2] >= 0:
            bid, _ = self.const(ins[2], "INT32")
        ws = self.shape(ins[1])
        xs, os_ = self.shape(ins[0]), self.shape(out_t)
        kh, kw = ws[1], ws[2]
        sh, sw = o.StrideH(), o.StrideW()
        cout = os_[3]
        if dw and cout != xs[3]:
            raise ImportError_("depth multiplier %d is not supported" % (cout // xs[3]))
        padding = sm.SAME if o.Padding() == tflite.Padding.SAME else sm.VALID
        if padding == sm.SAME:
            pt, pb = same_pads(xs[1], kh, sh)
            pl, pr = same_pads(xs[2], kw, sw)
        else:
            pt = pb = pl = pr = 0
        si, _ = self.scale_zp(ins[0])
        so, zo = self.scale_zp(out_t)
        if len(wscales) == 1:
            wscales = wscales * cout
        mult, shift = [], []
        for c in range(cout):
            m, s = quantize_multiplier(float(np.float32(si)) * float(np.float32(wscales[c])) / float(np.float32(so)))
            mult.append(m)
            shift.append(s)
        self.out.layers.append(sm.Layer(
            name, [x], self.act(out_t), weights=wid, bias=bid,
            act=activation_range(o.FusedActivationFunction(), so, zo), kernel=(kh, kw),
            stride=(sh, sw), dilation=(1, 1), depth_multiplier=1 if dw else 0, padding=padding,
            pads=(pt, pl, pb, pr), multipliers=mult, shifts=shift, name=self.tname(out_t)))


DEFAULT_LABELS = ("bottle", "tin_can")


def pick_labels(arg, num_classes):
    """The class names for --labels ARG (None: the default), or None for a file without them."""
    if arg is None:
        return list(DEFAULT_LABELS) if num_classes == len(DEFAULT_LABELS) else None
    if arg == "":
        return None
    names = arg.split(",")
    try:
        sm.encode_labels(names, num_classes)
    except ValueError as e:
        raise ImportError_("--labels: %s" % e)
    return names


def eval_ratio(r):
    if "/" in r:
        a, b = r.split("/")
        return float(a) / float(b)
    return float(r)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("model", help="input .tflite (int8)")
    ap.add_argument("-o", "--output", required=True, help="output scout model (.bin)")
    g = ap.add_argument_group("SSD config (used when the model has no TFLite_Detection_PostProcess)")
    g.add_argument("--max-detections", type=int, default=10)
    g.add_argument("--score-threshold", type=float, default=1e-8)
    g.add_argument("--iou-threshold", type=float, default=0.5)
    g.add_argument("--min-scale", type=float, default=0.2)
    g.add_argument("--max-scale", type=float, default=0.95)
    g.add_argument("--aspect-ratios", default="1,2,0.5,3,1/3")
    g.add_argument("--num-layers", type=int, default=6, help="feature maps (grids from the input size)")
    g.add_argument("--grids", default="", help="feature-map grids, e.g. 15x20,8x10,4x5,2x3,1x2,1x1")
    g.add_argument("--no-reduce-lowest", action="store_true", help="6 boxes on the lowest layer too")
    g.add_argument("--anchor-set", choices=ANCHOR_SETS, default="odapi",
                   help="odapi: the generator flags above (nothing embedded); objects: "
                        "add_postprocess.py's set for bottles and cans, embedded in the model")
    g.add_argument("--box-output", type=int, default=None, help="index of the box output")
    ap.add_argument("--labels", default=None,
                    help="class names in class order, comma-separated, each 1..31 printable ASCII "
                         "characters (default: bottle,tin_can for 2 classes, else none; '' for none)")
    a = ap.parse_args(argv)
    if not os.path.exists(a.model):
        sys.exit("import_tflite: %s: no such file" % a.model)
    try:
        model = Importer(a.model, a).run()
        model.ssd["labels"] = pick_labels(a.labels, model.ssd["num_classes"])
        data = sm.serialize(model)
    except ImportError_ as e:
        sys.exit("import_tflite: %s: %s" % (a.model, e))
    except Exception as e:  # a malformed .tflite
        sys.exit("import_tflite: %s: cannot parse (%s: %s)" % (a.model, type(e).__name__, e))
    with open(a.output, "wb") as f:
        f.write(data)
    print("import_tflite: %s -> %s: %d layers, %d tensors, %d bytes, labels %s" %
          (a.model, a.output, len(model.layers), len(model.tensors), len(data),
           ",".join(model.ssd["labels"]) if model.ssd["labels"] else "none"))


if __name__ == "__main__":
    main()

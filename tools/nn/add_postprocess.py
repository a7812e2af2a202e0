#!/usr/bin/env python3
"""Append a TFLite_Detection_PostProcess custom op to an SSD .tflite whose outputs are box
encodings [1, N, 4] and class scores [1, N, C+1] (as the TF OD API export does), with the
anchors of the SSD config as a float32 constant and the options as flexbuffer custom options.
Used to test the importer's post-processing path and to compare detections with TFLite's.

  python3 tools/nn/add_postprocess.py in.tflite -o out.tflite [--max-detections 10]
          [--score-threshold 1e-8] [--iou-threshold 0.5]

Needs TensorFlow's flatbuffer schema module (tools/nn/requirements-tools.txt).
"""
import argparse
import math
import os
import sys

import numpy as np

os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "3")


def _odapi_layer_boxes(n, min_scale, max_scale, ratios, reduce_lowest):
    """(scale, w/h ratio) boxes of each of n layers, as create_ssd_anchors lists them."""
    scales = [min_scale + (max_scale - min_scale) * i / (n - 1) for i in range(n)] + [1.0]
    layers = []
    for i in range(n):
        if i == 0 and reduce_lowest:
            layers.append([(0.1, 1.0), (scales[0], 2.0), (scales[0], 0.5)])
        else:
            layers.append([(scales[i], r) for r in ratios] +
                          [(math.sqrt(scales[i] * scales[i + 1]), 1.0)])
    return layers


def _grid_anchors(image_h, image_w, grids, layers):
    # Sizes are relative to the shorter side, normalised per axis.
    min_dim = min(image_h, image_w)
    base_h, base_w = min_dim / image_h, min_dim / image_w
    out = []
    for (gh, gw), boxes in zip(grids, layers):
        for y in range(gh):
            for x in range(gw):
                for s, r in boxes:
                    h = s / math.sqrt(r) * base_h
                    w = s * math.sqrt(r) * base_w
                    out.append(((y + 0.5) / gh, (x + 0.5) / gw, h, w))
    return np.asarray(out, dtype=np.float32)


def ssd_anchors(image_h, image_w, grids, min_scale=0.2, max_scale=0.95,
                ratios=(1.0, 2.0, 0.5, 3.0, 1.0 / 3.0), reduce_lowest=True):
    """TF OD API multiple_grid_anchor_generator.create_ssd_anchors, centre-size (yc, xc, h, w)."""
    layers = _odapi_layer_boxes(len(grids), min_scale, max_scale, ratios, reduce_lowest)
    return _grid_anchors(image_h, image_w, grids, layers)


# Named anchor sets. "odapi": the OD API defaults above (the paper's SSD-MobileNetV2 config).
# "objects": the same number of boxes per cell (3 on the stride-16 map, 6 on the others, so the
# graph is the same) shaped for bottles and tin cans as the AI-deck camera sees them, 5-80 px
# tall with width / height 0.25-0.6: on the two finest maps tall boxes of 11-60 px (ratio 1/3)
# and 17-55 px (ratio 0.6), the coarser maps as in "odapi". On the held-out set's boxes 16-24 px
# tall the best anchor's median IoU goes from 0.19 to 0.30, 24-40 px from 0.29 to 0.42
# (docs/training.md, "Anchors").
ANCHOR_SETS = ("odapi", "objects")
_OBJECT_LOW_LAYERS = [
    [(0.045, 1.0 / 3.0), (0.065, 1.0 / 3.0), (0.07, 0.6)],
    [(0.09, 1.0 / 3.0), (0.13, 1.0 / 3.0), (0.19, 1.0 / 3.0), (0.1, 0.6), (0.15, 0.6),
     (0.25, 1.0)],
]


def anchor_set(name, image_h, image_w, grids):
    """The anchors of a named set (ANCHOR_SETS) for these feature-map grids."""
    if name == "odapi":
        return ssd_anchors(image_h, image_w, grids)
    if name != "objects":
        raise ValueError("unknown anchor set %r (known: %s)" % (name, ", ".join(ANCHOR_SETS)))
    layers = _odapi_layer_boxes(len(grids), 0.2, 0.95, (1.0, 2.0, 0.5, 3.0, 1.0 / 3.0), True)
    layers[:len(_OBJECT_LOW_LAYERS)] = _OBJECT_LOW_LAYERS[:len(grids)]
    return _grid_anchors(image_h, image_w, grids, layers)


def default_grids(image_h, image_w, layers=6):
    """Feature maps of build_ssd's graph: ceil(H/16) x ceil(W/16), then halved (ceil)."""
    grids, h, w = [], -(-image_h // 16), -(-image_w // 16)
    for _ in range(layers):
        grids.append((h, w))
        h, w = -(-h // 2), -(-w // 2)
    return grids


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("model")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--max-detections", type=int, default=10)
    ap.add_argument("--score-threshold", type=float, default=1e-8)
    ap.add_argument("--iou-threshold", type=float, default=0.5)
    a = ap.parse_args()
    from flatbuffers import flexbuffers
    import flatbuffers
    from tensorflow.lite.python import schema_py_generated as S

    m = S.ModelT.InitFromObj(S.Model.GetRootAsModel(open(a.model, "rb").read(), 0))
    sg = m.subgraphs[0]
    outs = list(sg.outputs)
    box = [o for o in outs if list(sg.tensors[o].shape)[-1] == 4][0]
    score = [o for o in outs if o != box][0]
    n = int(sg.tensors[box].shape[1])
    classes = int(sg.tensors[score].shape[2]) - 1
    ih, iw = int(sg.tensors[sg.inputs[0]].shape[1]), int(sg.tensors[sg.inputs[0]].shape[2])
    grids, h, w = [], -(-ih // 16), -(-iw // 16)
    for _ in range(6):
        grids.append((h, w))
        h, w = -(-h // 2), -(-w // 2)
    anchors = ssd_anchors(ih, iw, grids)
    if len(anchors) != n:
        sys.exit("add_postprocess: %d anchors for %d boxes" % (len(anchors), n))

    def tensor(name, shape, ttype, data=None):
        t = S.TensorT()
        t.name, t.shape, t.type = name.encode(), list(shape), ttype
        b = S.BufferT()
        if data is not None:
            b.data = np.frombuffer(data.tobytes(), dtype=np.uint8)
        m.buffers.append(b)
        t.buffer = len(m.buffers) - 1
        sg.tensors.append(t)
        return len(sg.tensors) - 1

    anc = tensor("anchors", anchors.shape, S.TensorType.FLOAT32, anchors)
    k = a.max_detections
    det = [tensor("detection_boxes", (1, k, 4), S.TensorType.FLOAT32),
           tensor("detection_classes", (1, k), S.TensorType.FLOAT32),
           tensor("detection_scores", (1, k), S.TensorType.FLOAT32),
           tensor("num_detections", (1,), S.TensorType.FLOAT32)]
    # TFLite's post-processing kernel reads float (or uint8) inputs: dequantize the int8 heads.
    dq = S.OperatorCodeT()
    dq.builtinCode = dq.deprecatedBuiltinCode = S.BuiltinOperator.DEQUANTIZE
    dq.version = 2
    m.operatorCodes.append(dq)
    heads = []
    for t in (box, score):
        f = tensor(sg.tensors[t].name.decode() + "/float", sg.tensors[t].shape, S.TensorType.FLOAT32)
        d = S.OperatorT()
        d.opcodeIndex = len(m.operatorCodes) - 1
        d.inputs, d.outputs = [t], [f]
        sg.operators.append(d)
        heads.append(f)
    code = S.OperatorCodeT()
    code.builtinCode = S.BuiltinOperator.CUSTOM
    code.deprecatedBuiltinCode = S.BuiltinOperator.CUSTOM
    code.customCode = b"TFLite_Detection_PostProcess"
    m.operatorCodes.append(code)
    op = S.OperatorT()
    op.opcodeIndex = len(m.operatorCodes) - 1
    op.inputs, op.outputs = [heads[0], heads[1], anc], det
    fb = flexbuffers.Dumps({"max_detections": k, "max_classes_per_detection": 1, "detections_per_class": 100,
                            "use_regular_nms": False, "nms_score_threshold": a.score_threshold,
                            "nms_iou_threshold": a.iou_threshold, "num_classes": classes,
                            "y_scale": 10.0, "x_scale": 10.0, "h_scale": 5.0, "w_scale": 5.0})
    op.customOptions = list(fb)
    op.customOptionsFormat = S.CustomOptionsFormat.FLEXBUFFERS
    sg.operators.append(op)
    sg.outputs = det
    b = flatbuffers.Builder(1024)
    b.Finish(m.Pack(b), file_identifier=b"TFL3")
    with open(a.output, "wb") as f:
        f.write(b.Output())
    print("add_postprocess: %s -> %s (%d anchors, %d classes)" % (a.model, a.output, n, classes))


if __name__ == "__main__":
    main()

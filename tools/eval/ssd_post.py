"""SSD post-processing in numpy for the float and TFLite back-ends of evaluate.py: the anchors
of tools/nn/add_postprocess.py (ssd_anchors, the engine's), the 10/10/5/5 centre-size box
coder, a score threshold, NMS and top-k.

NMS `fast` is the engine's (gap8_accel nn_ssd_detect) and TFLite_Detection_PostProcess's
default: each anchor keeps its best class (the first of equal scores), one NMS over all
classes in decreasing score order (equal scores: lower anchor first), a box suppressed when
its IoU with a kept one is > the threshold (IoU 0 when either box is empty). `per-class` is
the OD API's regular NMS: the same per class, then the best max_detections of all classes.
Boxes are not clipped here (the engine does not clip box_q16 either).
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "nn"))
from add_postprocess import ANCHOR_SETS, anchor_set, default_grids  # noqa: E402,F401

COORD_SCALES = (10.0, 10.0, 5.0, 5.0)  # y, x, h, w
NMS_MODES = ("fast", "per-class")


def anchors_for(image_h, image_w, count, name="odapi"):
    """The 6-layer anchors of the named set for a HxW input (grids ceil(H/16) x ceil(W/16),
    then halved)."""
    a = anchor_set(name, image_h, image_w, default_grids(image_h, image_w)).astype(np.float64)
    if len(a) != count:
        raise ValueError("%d anchors for a %dx%d input, but the model has %d boxes" % (len(a), image_h, image_w, count))
    return a


def decode_boxes(enc, anchors):
    """Box encodings [N, 4] (ty, tx, th, tw) -> [N, 4] ymin, xmin, ymax, xmax (normalised)."""
    sy, sx, sh, sw = COORD_SCALES
    yc = enc[:, 0] / sy * anchors[:, 2] + anchors[:, 0]
    xc = enc[:, 1] / sx * anchors[:, 3] + anchors[:, 1]
    h = np.exp(enc[:, 2] / sh) * anchors[:, 2]
    w = np.exp(enc[:, 3] / sw) * anchors[:, 3]
    return np.stack([yc - h / 2, xc - w / 2, yc + h / 2, xc + w / 2], axis=1)


def _iou_above(box, others, thr):
    """IoU(box, others[i]) > thr, TFLite's rule (0 for an empty box)."""
    ah = (box[2] - box[0]) * (box[3] - box[1])
    bh = (others[:, 2] - others[:, 0]) * (others[:, 3] - others[:, 1])
    iy = np.clip(np.minimum(box[2], others[:, 2]) - np.maximum(box[0], others[:, 0]), 0, None)
    ix = np.clip(np.minimum(box[3], others[:, 3]) - np.maximum(box[1], others[:, 1]), 0, None)
    inter = iy * ix
    empty = (box[2] <= box[0]) | (box[3] <= box[1]) | (others[:, 2] <= others[:, 0]) | (others[:, 3] <= others[:, 1])
    return ~empty & (inter > thr * (ah + bh - inter))


def nms(boxes, scores, candidates, iou_thr, max_det):
    """Greedy NMS over `candidates` (anchor indices, best first): the kept indices."""
    active = np.ones(len(candidates), dtype=bool)
    keep = []
    for i in range(len(candidates)):
        if len(keep) >= max_det:
            break
        if not active[i]:
            continue
        keep.append(candidates[i])
        rest = np.arange(i + 1, len(candidates))
        rest = rest[active[rest]]
        active[rest[_iou_above(boxes[candidates[i]], boxes[candidates[rest]], iou_thr)]] = False
    return keep


def _ranked(scores, thr):
    """Indices with score >= thr in decreasing score order, lower index first among equals."""
    idx = np.flatnonzero(scores >= thr)
    return idx[np.argsort(-scores[idx], kind="stable")]


def detect(boxes, class_scores, score_thr=0.01, iou_thr=0.5, max_det=100, mode="fast"):
    """Decoded boxes [N, 4] and per-class probabilities [N, C] (background removed) ->
    detections best first: a list of (anchor, class, score, ymin, xmin, ymax, xmax)."""
    if mode == "fast":
        cls = np.argmax(class_scores, axis=1)
        best = class_scores[np.arange(len(cls)), cls]
        keep = nms(boxes, best, _ranked(best, score_thr), iou_thr, max_det)
        found = [(a, int(cls[a]), float(best[a])) for a in keep]
    elif mode == "per-class":
        found = []
        for c in range(class_scores.shape[1]):
            s = class_scores[:, c]
            found += [(a, c, float(s[a])) for a in nms(boxes, s, _ranked(s, score_thr), iou_thr, max_det)]
        order = sorted(range(len(found)), key=lambda k: (-found[k][2], found[k][0], found[k][1]))
        found = [found[k] for k in order[:max_det]]
    else:
        raise ValueError("NMS mode %r is not one of %s" % (mode, ", ".join(NMS_MODES)))
    return [(int(a), c, s) + tuple(float(v) for v in boxes[a]) for a, c, s in found]

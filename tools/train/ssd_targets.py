"""SSD training targets and loss, matching the C post-process (gap8_accel/src/kernels/nn_ssd.c).

Anchors: tools/nn/add_postprocess.py `anchor_set` ("odapi": the TF OD API generator the engine
follows, scales 0.2..0.95, ratios {1, 2, 1/2, 3, 1/3} + interpolated scale, 3 boxes on the lowest
layer; "objects": the same counts shaped for bottles and cans, embedded in the exported model),
centre-size (yc, xc, h, w), normalised, in the order of the box predictor's outputs (feature
map, row, column, anchor).

Matching (the OD API's argmax matcher, thresholds 0.5 / 0.5, forced best anchor per box): an
anchor is positive for the box it overlaps most when IoU >= 0.5, and every box also claims the
anchor that overlaps it most. Box targets use the faster-RCNN coder with scales 10/10/5/5:
ty = 10 (yc - ya) / ha, tx = 10 (xc - xa) / wa, th = 5 log(h / ha), tw = 5 log(w / wa).
Class targets are one-hot over [background, class 1..C] for the sigmoid scores.

Ignore regions (the Caltech "reasonable" / KITTI rule; crowd boxes and boxes under
train.py --min-height): they take part in the matching like any box, but an anchor matched to
one (IoU >= 0.5, or forced to it) is neither positive nor background: its classification
weight is 0 and it has no box loss. An ignore region's forced anchor never takes an anchor that
a real box matches at IoU >= 0.5, and a real box's forced anchor is always its own.
"""
import os
import sys

import numpy as np
import tensorflow as tf

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "nn"))
from add_postprocess import anchor_set  # noqa: E402

SCALES = (10.0, 10.0, 5.0, 5.0)
MATCH_IOU = 0.5
MAX_BOXES = 32  # ground-truth boxes kept per image (the renderer's frames hold far fewer)


def model_grids(model):
    """Feature-map sizes (h, w) of the box predictors box_0 .. box_5 of build_ssd's graph."""
    grids = []
    for i in range(16):
        try:
            shape = model.get_layer("box_%d" % i).output.shape
        except ValueError:
            break
        grids.append((int(shape[1]), int(shape[2])))
    return grids


def anchors_for(model, image_h, image_w, name="odapi"):
    """The anchors of the named set (add_postprocess.ANCHOR_SETS) for build_ssd's graph."""
    return anchor_set(name, image_h, image_w, model_grids(model))


def _corners(a):
    return tf.stack([a[:, 0] - a[:, 2] / 2, a[:, 1] - a[:, 3] / 2,
                     a[:, 0] + a[:, 2] / 2, a[:, 1] + a[:, 3] / 2], axis=1)


def _iou(anchor_corners, boxes):
    """IoU [N, M] of anchors (corners) and boxes [M, 4] (ymin, xmin, ymax, xmax)."""
    a = anchor_corners[:, None, :]
    b = boxes[None, :, :]
    ih = tf.maximum(tf.minimum(a[..., 2], b[..., 2]) - tf.maximum(a[..., 0], b[..., 0]), 0.0)
    iw = tf.maximum(tf.minimum(a[..., 3], b[..., 3]) - tf.maximum(a[..., 1], b[..., 1]), 0.0)
    inter = ih * iw
    area_a = (a[..., 2] - a[..., 0]) * (a[..., 3] - a[..., 1])
    area_b = (b[..., 2] - b[..., 0]) * (b[..., 3] - b[..., 1])
    return inter / tf.maximum(area_a + area_b - inter, 1e-9)


def _match(anchors, boxes, ignore):
    """Matched box index [N] and the matched mask [N] (IoU >= MATCH_IOU or forced)."""
    m = tf.shape(boxes)[0]
    iou = _iou(_corners(anchors), boxes)
    best_box = tf.argmax(iou, axis=1, output_type=tf.int32)
    best_iou = tf.reduce_max(iou, axis=1)
    # Each box claims its best anchor (the OD API's force_match_for_each_row): ignore regions
    # first and only where no box matches at the threshold, then the real boxes.
    forced = tf.argmax(iou, axis=0, output_type=tf.int32)
    free = tf.gather(best_iou, forced) < MATCH_IOU
    for sel in (ignore & free, tf.logical_not(ignore)):
        idx = tf.boolean_mask(forced, sel)[:, None]
        best_box = tf.tensor_scatter_nd_update(best_box, idx, tf.boolean_mask(tf.range(m), sel))
        best_iou = tf.tensor_scatter_nd_update(best_iou, idx, tf.ones(tf.shape(idx)[:1]))
    return best_box, best_iou >= MATCH_IOU


def encode(anchors, boxes, labels, num_classes, ignore=None):
    """Targets for one image: box targets [N, 4], one-hot classes [N, C+1], positive mask [N],
    classification weight [N] (0 on anchors matched to an ignore region, else 1).

    boxes: [M, 4] normalised (ymin, xmin, ymax, xmax), labels: [M] int32 in 1..C; M may be 0;
    ignore: [M] bool, True for ignore regions (default none).
    """
    anchors = tf.constant(anchors) if not isinstance(anchors, tf.Tensor) else anchors
    n = tf.shape(anchors)[0]
    m = tf.shape(boxes)[0]
    if ignore is None:
        ignore = tf.zeros([m], tf.bool)

    def unmatched():
        return tf.zeros([n], tf.int32), tf.zeros([n], tf.bool)

    best_box, matched = tf.cond(m > 0, lambda: _match(anchors, boxes, ignore), unmatched)
    safe_ignore = tf.concat([ignore, tf.zeros([1], tf.bool)], 0)
    hits_ignore = matched & tf.gather(safe_ignore, tf.where(matched, best_box, m))
    pos = matched & tf.logical_not(hits_ignore)
    safe = tf.concat([boxes, tf.constant([[0.0, 0.0, 1.0, 1.0]])], 0)
    g = tf.gather(safe, tf.where(pos, best_box, m))
    gh, gw = g[:, 2] - g[:, 0], g[:, 3] - g[:, 1]
    gy, gx = g[:, 0] + gh / 2, g[:, 1] + gw / 2
    ya, xa, ha, wa = anchors[:, 0], anchors[:, 1], anchors[:, 2], anchors[:, 3]
    t = tf.stack([SCALES[0] * (gy - ya) / ha, SCALES[1] * (gx - xa) / wa,
                  SCALES[2] * tf.math.log(tf.maximum(gh, 1e-6) / ha),
                  SCALES[3] * tf.math.log(tf.maximum(gw, 1e-6) / wa)], axis=1)
    safe_labels = tf.concat([labels, tf.zeros([1], tf.int32)], 0)
    cls = tf.where(pos, tf.gather(safe_labels, tf.where(pos, best_box, m)), 0)
    return (tf.where(pos[:, None], t, 0.0), tf.one_hot(cls, num_classes + 1),
            tf.cast(pos, tf.float32), 1.0 - tf.cast(hits_ignore, tf.float32))


def decode(anchors, enc):
    """Normalised corners [N, 4] (ymin, xmin, ymax, xmax) from box encodings [N, 4] (numpy)."""
    ya, xa, ha, wa = (anchors[:, k] for k in range(4))
    yc = enc[:, 0] / SCALES[0] * ha + ya
    xc = enc[:, 1] / SCALES[1] * wa + xa
    h = np.exp(np.clip(enc[:, 2] / SCALES[2], -10, 10)) * ha
    w = np.exp(np.clip(enc[:, 3] / SCALES[3], -10, 10)) * wa
    return np.stack([yc - h / 2, xc - w / 2, yc + h / 2, xc + w / 2], axis=1)


def focal_loss(probs, target, alpha=0.25, gamma=2.0):
    """Sigmoid focal loss per element (Lin et al. 2017) on probabilities."""
    p = tf.clip_by_value(probs, 1e-6, 1.0 - 1e-6)
    pt = tf.where(target > 0.5, p, 1.0 - p)
    w = tf.where(target > 0.5, alpha, 1.0 - alpha)
    return -w * tf.pow(1.0 - pt, gamma) * tf.math.log(pt)


def hard_negative_loss(probs, target, pos, ratio=3.0, min_negatives=3, weight=None):
    """Sigmoid cross-entropy with the OD API's hard-negative mining: all positives and the
    `ratio` x positives (at least `min_negatives`) highest-loss negatives of each image
    (anchors of weight 0, the ignored ones, are never mined)."""
    p = tf.clip_by_value(probs, 1e-6, 1.0 - 1e-6)
    ce = -(target * tf.math.log(p) + (1.0 - target) * tf.math.log(1.0 - p))
    if weight is not None:
        ce = ce * weight[..., None]
    per_anchor = tf.reduce_sum(ce, axis=-1)
    neg_loss = tf.where(pos > 0, 0.0, per_anchor)
    k = tf.cast(tf.maximum(tf.reduce_sum(pos, axis=1) * ratio, min_negatives), tf.int32)
    sorted_neg = tf.sort(neg_loss, axis=1, direction="DESCENDING")
    idx = tf.minimum(k - 1, tf.shape(neg_loss)[1] - 1)
    kth = tf.gather(sorted_neg, idx[:, None], batch_dims=1)
    keep = tf.logical_or(pos > 0, neg_loss >= kth)
    return tf.where(keep[..., None], ce, 0.0)


def ssd_loss(pred_boxes, pred_scores, t_boxes, t_cls, pos, cls_loss="focal", box_weight=1.0,
             cls_weight=None):
    """Mean over the batch of (classification + box_weight x Huber box loss) / positives;
    cls_weight [B, N] (encode's fourth output) scales each anchor's classification loss."""
    npos = tf.maximum(tf.reduce_sum(pos), 1.0)
    if cls_loss == "focal":
        lc = focal_loss(pred_scores, t_cls)
        if cls_weight is not None:
            lc = lc * cls_weight[..., None]
    else:
        lc = hard_negative_loss(pred_scores, t_cls, pos, weight=cls_weight)
    huber = tf.keras.losses.Huber(delta=1.0, reduction="none")
    lb = huber(t_boxes[..., None], pred_boxes[..., None]) * pos[..., None]
    cls_term = tf.reduce_sum(lc) / npos
    box_term = tf.reduce_sum(lb) / npos
    return cls_term + box_weight * box_term, cls_term, box_term

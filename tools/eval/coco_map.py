#!/usr/bin/env python3
"""COCO bounding-box mAP of a detections list against COCO annotations (numpy only).

  python3 tools/eval/coco_map.py annotations.json detections.json [--json out.json]
          [--min-height PX]

Written from the COCO detection evaluation definition (cocodataset.org/#detection-eval), with
the rules of its reference evaluator for boxes:

- IoU thresholds 0.50:0.05:0.95 (10), recall points 0:0.01:1 (101), at most 100 detections
  per image and category (the highest scored), area ranges all / small (< 32^2) / medium
  (32^2 .. 96^2) / large (> 96^2) on the annotation's `area` (w * h where it has none) and the
  detection's w * h.
- Per image and category, detections in decreasing score order each take the unmatched
  ground-truth box of highest IoU >= the threshold (ties: the later box); a box outside the
  area range or with `iscrowd` is an ignored box, taken only when no counted box qualifies;
  a crowd box can take any number of detections and its IoU is intersection / detection area.
  Detections matched to an ignored box, and unmatched detections outside the area range, do
  not count.
- Per category, all images' counted detections in decreasing score order (ties: image id,
  then the image's own order) give the precision / recall curve; precision is made
  non-increasing from the right and read at the first detection reaching each recall point
  (0 past the last). AP is the mean over the 101 points; categories without a counted
  ground-truth box have no AP (None) and are left out of the means.

Ignore rule (--min-height PX, the Caltech "reasonable" / KITTI protocols for objects too small
to detect): ground-truth boxes shorter than PX pixels become crowd boxes, so that a detection on
one is neither a true nor a false positive and missing it costs no recall (`ignore_short`).

Detections: [{"image_id", "category_id", "bbox": [x, y, w, h], "score"}] (COCO results
format), pixels of the annotated image. Every image_id must be an annotated image and every
category_id one of the annotation file's categories.
"""
import argparse
import json
import sys

import numpy as np

IOU_THRESHOLDS = np.linspace(0.5, 0.95, 10)
RECALL_POINTS = np.linspace(0.0, 1.0, 101)
MAX_DETECTIONS = 100
AREA_RANGES = {"all": (0.0, 1e10), "small": (0.0, 32.0 ** 2), "medium": (32.0 ** 2, 96.0 ** 2),
               "large": (96.0 ** 2, 1e10)}


class CocoInputError(ValueError):
    """Malformed annotations or detections; the message names the file and the entry."""


def _box(entry, where):
    b = entry.get("bbox") if isinstance(entry, dict) else None
    if not isinstance(b, (list, tuple)) or len(b) != 4:
        raise CocoInputError("%s: bbox must be [x, y, w, h]" % where)
    try:
        v = [float(x) for x in b]
    except (TypeError, ValueError):
        raise CocoInputError("%s: bbox %r is not four numbers" % (where, b)) from None
    if not all(np.isfinite(v)) or v[2] < 0 or v[3] < 0:
        raise CocoInputError("%s: bbox %r needs finite values and w, h >= 0" % (where, b))
    return v


def _field(entry, key, where):
    if not isinstance(entry, dict) or key not in entry:
        raise CocoInputError("%s: no %s" % (where, key))
    return entry[key]


class GroundTruth:
    """Validated annotations: image ids (sorted), categories and boxes per (image, category)."""

    def __init__(self, doc, name="annotations"):
        if not isinstance(doc, dict):
            raise CocoInputError("%s: not a COCO annotation object" % name)
        self.name = name
        self.images = sorted(int(_field(im, "id", "%s: images[%d]" % (name, i)))
                             for i, im in enumerate(doc.get("images", [])))
        self.image_set = set(self.images)
        if len(self.image_set) != len(self.images):
            dup = [i for i in self.image_set if self.images.count(i) > 1]
            raise CocoInputError("%s: image id %d appears more than once in images" % (name, dup[0]))
        self.categories = {}
        for i, c in enumerate(doc.get("categories", [])):
            where = "%s: categories[%d]" % (name, i)
            self.categories[int(_field(c, "id", where))] = str(c.get("name", _field(c, "id", where)))
        self.boxes = {}  # (image, category) -> dict of arrays box [n, 4], area [n], crowd [n]
        rows = {}
        for i, a in enumerate(doc.get("annotations", [])):
            where = "%s: annotations[%d]" % (name, i)
            img, cat = int(_field(a, "image_id", where)), int(_field(a, "category_id", where))
            if img not in self.image_set:
                raise CocoInputError("%s: image_id %d is not in images" % (where, img))
            if cat not in self.categories:
                raise CocoInputError("%s: category_id %d is not in categories" % (where, cat))
            b = _box(a, where)
            area = float(a["area"]) if "area" in a else b[2] * b[3]
            rows.setdefault((img, cat), []).append((b, area, bool(a.get("iscrowd", 0))))
        for key, r in rows.items():
            self.boxes[key] = {"box": np.array([x[0] for x in r], dtype=np.float64).reshape(-1, 4),
                               "area": np.array([x[1] for x in r], dtype=np.float64),
                               "crowd": np.array([x[2] for x in r], dtype=bool)}

    @classmethod
    def load(cls, path, min_height=0.0):
        try:
            with open(path) as f:
                doc = json.load(f)
        except (OSError, ValueError) as e:
            raise CocoInputError("%s: %s" % (path, e)) from None
        if not isinstance(doc, dict):
            raise CocoInputError("%s: not a COCO annotation object" % path)
        return cls(ignore_short(doc, min_height)[0], path)


def ignore_short(doc, min_height):
    """A copy of a COCO annotation object whose boxes shorter than min_height pixels are crowd
    boxes (iscrowd 1: ignore regions), and how many it marked (crowd ones already excluded)."""
    if not min_height or min_height <= 0:
        return doc, 0
    out, marked = dict(doc, annotations=[]), 0
    for a in doc.get("annotations", []):
        b = a.get("bbox") if isinstance(a, dict) else None
        if isinstance(b, (list, tuple)) and len(b) == 4 and not a.get("iscrowd", 0) and \
                isinstance(b[3], (int, float)) and b[3] < min_height:
            a = dict(a, iscrowd=1)
            marked += 1
        out["annotations"].append(a)
    return out, marked


def group_detections(gt, detections, name="detections"):
    """COCO results list -> {(image, category): (boxes [n, 4], scores [n])} in list order."""
    if not isinstance(detections, list):
        raise CocoInputError("%s: not a list of detections" % name)
    rows = {}
    for i, d in enumerate(detections):
        where = "%s[%d]" % (name, i)
        img, cat = int(_field(d, "image_id", where)), int(_field(d, "category_id", where))
        if img not in gt.image_set:
            raise CocoInputError("%s: image_id %d is not an annotated image" % (where, img))
        if cat not in gt.categories:
            raise CocoInputError("%s: category_id %d is not a category of %s" % (where, cat, gt.name))
        score = float(_field(d, "score", where))
        if not np.isfinite(score):
            raise CocoInputError("%s: score %r is not finite" % (where, d["score"]))
        rows.setdefault((img, cat), []).append((_box(d, where), score))
    return {k: (np.array([r[0] for r in v], dtype=np.float64).reshape(-1, 4),
                np.array([r[1] for r in v], dtype=np.float64)) for k, v in rows.items()}


def box_iou(det, gt, crowd):
    """IoU [n_det, n_gt] of [x, y, w, h] boxes; a crowd box's union is the detection's area."""
    dx1, dy1 = det[:, 0:1], det[:, 1:2]
    dx2, dy2 = dx1 + det[:, 2:3], dy1 + det[:, 3:4]
    gx1, gy1 = gt[:, 0], gt[:, 1]
    gx2, gy2 = gx1 + gt[:, 2], gy1 + gt[:, 3]
    iw = np.clip(np.minimum(dx2, gx2) - np.maximum(dx1, gx1), 0.0, None)
    ih = np.clip(np.minimum(dy2, gy2) - np.maximum(dy1, gy1), 0.0, None)
    inter = iw * ih
    da = det[:, 2:3] * det[:, 3:4]
    union = np.where(crowd[None, :], da, da + (gt[:, 2] * gt[:, 3])[None, :] - inter)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(union > 0, inter / union, 0.0)


def _pick(iou_row, allowed):
    """Per threshold, the allowed box of highest IoU (the last of equals), or -1."""
    cand = np.where(allowed, iou_row[None, :], -1.0)
    last = cand.shape[1] - 1 - np.argmax(cand[:, ::-1], axis=1)
    return np.where(cand.max(axis=1) >= 0.0, last, -1)


class ImageCategory:
    """The boxes of one image and category (detections best first, at most max_det) and their
    IoU, computed once for every area range."""

    def __init__(self, gt, det, max_det):
        self.g_box = gt["box"] if gt else np.zeros((0, 4))
        self.g_area = gt["area"] if gt else np.zeros(0)
        self.g_crowd = gt["crowd"] if gt else np.zeros(0, dtype=bool)
        d_box, d_score = det if det else (np.zeros((0, 4)), np.zeros(0))
        keep = np.argsort(-d_score, kind="stable")[:max_det]
        self.d_box, self.scores = d_box[keep], d_score[keep]
        self.d_area = self.d_box[:, 2] * self.d_box[:, 3]
        self.iou = box_iou(self.d_box, self.g_box, self.g_crowd)

    def match(self, area_range):
        """Greedy matching for one area range: matched [T, D], ignored [T, D], counted boxes."""
        lo, hi = area_range
        g_ignored = self.g_crowd | (self.g_area < lo) | (self.g_area > hi)
        order = np.argsort(g_ignored, kind="stable")  # counted boxes first
        t, n_det = len(IOU_THRESHOLDS), len(self.scores)
        matched = np.zeros((t, n_det), dtype=bool)
        ignored = np.zeros((t, n_det), dtype=bool)
        if n_det and len(order):
            _greedy(self.iou[:, order], self.g_crowd[order], g_ignored[order], matched, ignored)
        outside = (self.d_area < lo) | (self.d_area > hi)
        ignored |= ~matched & outside[None, :]
        return matched, ignored, int(np.count_nonzero(~g_ignored))


def _greedy(iou, crowd, gt_ignored, matched, ignored):
    # The threshold just under 1 lets a perfect match count at IoU 0.95 like any other.
    thr = np.minimum(IOU_THRESHOLDS, 1 - 1e-10)[:, None]
    taken = np.zeros((len(IOU_THRESHOLDS), iou.shape[1]), dtype=bool)
    rows = np.arange(len(IOU_THRESHOLDS))
    # A detection under the lowest threshold with every box can match none.
    for d in np.flatnonzero(iou.max(axis=1) >= thr[0, 0]):
        ok = (~taken | crowd[None, :]) & (iou[d][None, :] >= thr)
        g = _pick(iou[d], ok & ~gt_ignored[None, :])
        g = np.where(g >= 0, g, _pick(iou[d], ok & gt_ignored[None, :]))
        hit = g >= 0
        matched[hit, d] = True
        ignored[hit, d] = gt_ignored[g[hit]]
        taken[rows[hit], g[hit]] = True


def precision_curve(scores, matched, ignored, n_gt):
    """101-point interpolated precision [T, 101] and final recall [T] of one category."""
    order = np.argsort(-scores, kind="stable")
    matched, ignored = matched[:, order], ignored[:, order]
    tp = np.cumsum(matched & ~ignored, axis=1, dtype=np.float64)
    fp = np.cumsum(~matched & ~ignored, axis=1, dtype=np.float64)
    precision = np.zeros((len(IOU_THRESHOLDS), len(RECALL_POINTS)))
    recall = np.zeros(len(IOU_THRESHOLDS))
    for t in range(len(IOU_THRESHOLDS)):
        if tp.shape[1] == 0:
            continue
        rc = tp[t] / n_gt
        pr = tp[t] / (tp[t] + fp[t] + np.spacing(1))
        pr = np.maximum.accumulate(pr[::-1])[::-1]
        recall[t] = rc[-1]
        at = np.searchsorted(rc, RECALL_POINTS, side="left")
        valid = at < len(pr)
        precision[t, valid] = pr[at[valid]]
    return precision, recall


def category_curve(cells, area_range):
    """Precision [T, 101] and recall [T] of one category over all images (its ImageCategory
    list in image id order) for one area range, or None without a counted box."""
    scores, matched, ignored, n_gt = [], [], [], 0
    for c in cells:
        m, i, n = c.match(area_range)
        scores.append(c.scores)
        matched.append(m)
        ignored.append(i)
        n_gt += n
    if n_gt == 0:
        return None
    return precision_curve(np.concatenate(scores), np.concatenate(matched, axis=1),
                           np.concatenate(ignored, axis=1), n_gt)


def _mean(values):
    values = [v for v in values if v is not None]
    return float(np.mean(values)) if values else None


def _counts(gt, dets, cat):
    return {"id": cat, "gt": sum(len(v["area"]) for k, v in gt.boxes.items() if k[1] == cat),
            "detections": sum(len(v[1]) for k, v in dets.items() if k[1] == cat)}


def _class_figures(curve):
    """AP@[.5:.95], AP@.5, AP@.75 and AR of one category's curve (None each without GT)."""
    if curve is None:
        return {"ap": None, "ap50": None, "ap75": None, "ar": None}
    p, r = curve
    i75 = int(np.argmin(np.abs(IOU_THRESHOLDS - 0.75)))
    return {"ap": float(p.mean()), "ap50": float(p[0].mean()), "ap75": float(p[i75].mean()),
            "ar": float(r.mean())}


def evaluate(gt, detections, max_det=MAX_DETECTIONS):
    """COCO bbox metrics: overall and per category, AP as fractions in [0, 1] (None: no GT).

    Keys: ap (IoU .50:.95), ap50, ap75, ap_small, ap_medium, ap_large, ar (recall at max_det,
    mean over the thresholds), and per_class {name: {id, gt, detections, ap, ap50, ap75, ar}}.
    """
    dets = group_detections(gt, detections) if isinstance(detections, list) else detections
    per_class, areas = {}, {a: [] for a in AREA_RANGES if a != "all"}
    for cat, name in sorted(gt.categories.items()):
        cells = [ImageCategory(gt.boxes.get((img, cat)), dets.get((img, cat)), max_det)
                 for img in gt.images]
        per_class[name] = dict(_counts(gt, dets, cat),
                               **_class_figures(category_curve(cells, AREA_RANGES["all"])))
        for area in areas:
            curve = category_curve(cells, AREA_RANGES[area])
            areas[area].append(None if curve is None else float(curve[0].mean()))
    out = {k: _mean([c[k] for c in per_class.values()]) for k in ("ap", "ap50", "ap75")}
    out.update({"ap_" + a: _mean(v) for a, v in areas.items()})
    out.update({"ar": _mean([c["ar"] for c in per_class.values()]), "max_detections": max_det,
                "images": len(gt.images), "per_class": per_class})
    return out


def fmt(v):
    """A fraction as a percentage with one decimal, '-' for None."""
    return "-" if v is None else "%.1f" % (100.0 * v)


def format_table(m):
    lines = ["AP@[.5:.95] %s  AP@.5 %s  AP@.75 %s  AP small/medium/large %s/%s/%s  AR@%d %s  (%d images)"
             % (fmt(m["ap"]), fmt(m["ap50"]), fmt(m["ap75"]), fmt(m["ap_small"]), fmt(m["ap_medium"]),
                fmt(m["ap_large"]), m["max_detections"], fmt(m["ar"]), m["images"]),
             "%-12s %6s %6s %11s %6s %7s %6s" % ("class", "gt", "dets", "AP@[.5:.95]", "AP@.5", "AP@.75",
                                                  "AR")]
    for name, c in m["per_class"].items():
        lines.append("%-12s %6d %6d %11s %6s %7s %6s" % (name, c["gt"], c["detections"], fmt(c["ap"]),
                                                         fmt(c["ap50"]), fmt(c["ap75"]), fmt(c["ar"])))
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("annotations", help="COCO annotations.json")
    ap.add_argument("detections", help="COCO results: a JSON list of detections")
    ap.add_argument("--max-detections", type=int, default=MAX_DETECTIONS,
                    help="detections per image and category (COCO: 100)")
    ap.add_argument("--json", help="write the metrics to this file")
    ap.add_argument("--min-height", type=float, default=0.0, metavar="PX",
                    help="ground-truth boxes shorter than PX pixels are ignored (crowd); 0 = off")
    a = ap.parse_args(argv)
    if a.max_detections < 1:
        ap.error("--max-detections must be >= 1")
    if a.min_height < 0:
        ap.error("--min-height must be >= 0")
    try:
        gt = GroundTruth.load(a.annotations, a.min_height)
        try:
            with open(a.detections) as f:
                dets = json.load(f)
        except (OSError, ValueError) as e:
            raise CocoInputError("%s: %s" % (a.detections, e)) from None
        m = evaluate(gt, group_detections(gt, dets, a.detections), a.max_detections)
    except CocoInputError as e:
        sys.exit("coco_map: %s" % e)
    print(format_table(m))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(m, f, indent=2)
            f.write("\n")


if __name__ == "__main__":
    main()

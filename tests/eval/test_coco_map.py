#!/usr/bin/env python3
"""tools/eval/coco_map.py against pycocotools' COCOeval (ctest eval_coco_map, needs build/venv
with pycocotools: tools/nn/requirements-runtime.txt).

  test_coco_map.py ROOT

On the same annotations and detections, every summary figure (AP@[.5:.95], AP@.5, AP@.75, AP
small / medium / large, AR@100) and every class's AP@[.5:.95] / @.5 / @.75 must equal
COCOeval's to three decimals (|difference| < 5e-4; the largest difference is printed). Cases:
perturbed detections with random scores (misses, duplicates, wrong classes, false positives,
crowd boxes, three sizes, images without boxes, a category without ground truth), the same with
scores on a 1/256 grid (ties), a perfect detector (1.0), no detections (0.0), a flood of false
positives (more than 100 per image and class), boxes under 16 px made ignore regions
(coco_map.ignore_short, --min-height). Then hand-computed cases (with and without the ignore
rule), the command line and the input checks. pycocotools missing is a failure, not a skip.
"""
import contextlib
import copy
import io
import json
import os
import subprocess
import sys
import tempfile

try:
    import numpy as np
    from pycocotools.coco import COCO
    from pycocotools.cocoeval import COCOeval
except ImportError as e:
    sys.exit("FAIL numpy or pycocotools is not installed in this Python (%s): %s; "
             "run tools/nn/venv.sh" % (sys.executable, e))

ROOT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tools", "eval"))
import coco_map  # noqa: E402

failures = 0
CATEGORIES = [{"id": 1, "name": "bottle"}, {"id": 2, "name": "tin_can"}, {"id": 3, "name": "cup"}]


def check(cond, what):
    global failures
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures += 1


def synthetic_gt(rng, n_images=40, crowd=0.05):
    """Boxes of 3..160 px on 320x240 images (categories 1, 2; 3 has none), some crowd, some
    images empty; `area` is a fraction of w * h, as a visible-pixel area is."""
    images, anns = [], []
    for i in range(n_images):
        images.append({"id": i, "file_name": "%06d.png" % i, "width": 320, "height": 240})
        for _ in range(rng.poisson(2.5) if i % 7 else 0):
            w, h = np.exp(rng.uniform(np.log(3), np.log(160), 2))
            x, y = rng.uniform(0, 320 - w), rng.uniform(0, 240 - h)
            anns.append({"id": len(anns) + 1, "image_id": i, "category_id": int(rng.integers(1, 3)),
                         "bbox": [float(x), float(y), float(w), float(h)],
                         "area": float(w * h * rng.uniform(0.6, 1.0)),
                         "iscrowd": int(rng.uniform() < crowd)})
    return {"images": images, "annotations": anns, "categories": CATEGORIES}


def random_box(rng):
    w, h = np.exp(rng.uniform(np.log(3), np.log(160), 2))
    return [float(rng.uniform(0, 320 - w)), float(rng.uniform(0, 240 - h)), float(w), float(h)]


def perturbed(rng, gt, fp_rate=3.0, grid=None):
    """Misses (15%), shifted and scaled boxes, duplicates (20%), wrong classes (10%), random
    false positives (also of category 3); uniform scores, or on a 1/grid lattice."""
    dets = []
    for a in gt["annotations"]:
        if rng.uniform() < 0.15:
            continue
        for _ in range(1 + int(rng.uniform() < 0.2)):
            x, y, w, h = a["bbox"]
            s = np.exp(rng.normal(0, 0.15, 2))
            b = [x + rng.normal(0, 0.12) * w, y + rng.normal(0, 0.12) * h, w * s[0], h * s[1]]
            cat = a["category_id"] if rng.uniform() > 0.1 else 3 - a["category_id"]
            dets.append({"image_id": a["image_id"], "category_id": cat, "bbox": [float(v) for v in b]})
    for im in gt["images"]:
        for _ in range(rng.poisson(fp_rate)):
            dets.append({"image_id": im["id"], "category_id": int(rng.integers(1, 4)), "bbox": random_box(rng)})
    order = rng.permutation(len(dets))
    dets = [dets[i] for i in order]
    for d in dets:
        u = rng.uniform()
        d["score"] = float(np.floor(u * grid) / grid) if grid else float(u)
    return dets


def pycoco_metrics(gt_doc, dets):
    """COCOeval bbox: summary stats and per category precision, as coco_map.evaluate keys."""
    with contextlib.redirect_stdout(io.StringIO()):
        gt = COCO()
        gt.dataset = copy.deepcopy(gt_doc)
        gt.createIndex()
        if dets:
            res = gt.loadRes(copy.deepcopy(dets))
        else:  # loadRes cannot take an empty list
            res = COCO()
            res.dataset = {"images": gt_doc["images"], "categories": gt_doc["categories"], "annotations": []}
            res.createIndex()
        e = COCOeval(gt, res, "bbox")
        e.evaluate()
        e.accumulate()
        e.summarize()
    s = [None if v < 0 else float(v) for v in e.stats]
    out = {"ap": s[0], "ap50": s[1], "ap75": s[2], "ap_small": s[3], "ap_medium": s[4],
           "ap_large": s[5], "ar": s[8], "per_class": {}}
    p = e.eval["precision"]  # [T, R, K, A, M]
    for k, cat in enumerate(e.params.catIds):
        name = [c["name"] for c in gt_doc["categories"] if c["id"] == cat][0]
        c = {}
        for key, t in (("ap", slice(None)), ("ap50", 0), ("ap75", 5)):
            v = p[t, :, k, 0, 2]
            c[key] = float(v[v > -1].mean()) if (v > -1).any() else None
        out["per_class"][name] = c
    return out


def differ(a, b):
    return (a is None) != (b is None) or (a is not None and abs(a - b) >= 5e-4)


def expect_checks(name, ours, expect):
    for k, v in expect.items():
        got = ours["per_class"][k[0]][k[1]] if isinstance(k, tuple) else ours[k]
        check(got == v if v is None else got is not None and abs(got - v) < 1e-9,
              "%s: %s = %s (expected %s)" % (name, k, got, v))


def compare(name, gt_doc, dets, expect=None):
    """Our metrics vs COCOeval's (and vs `expect`, {key: value}, where given)."""
    ours = coco_map.evaluate(coco_map.GroundTruth(gt_doc), dets)
    ref = pycoco_metrics(gt_doc, dets)
    pairs = [(k, ours[k], ref[k]) for k in ("ap", "ap50", "ap75", "ap_small", "ap_medium", "ap_large", "ar")]
    for cls, c in ref["per_class"].items():
        pairs += [("%s.%s" % (cls, k), ours["per_class"][cls][k], v) for k, v in c.items()]
    bad = [p for p in pairs if differ(p[1], p[2])]
    diff = max([abs(a - b) for _, a, b in pairs if a is not None and b is not None] or [0.0])
    check(not bad, "%s: %d figures equal to COCOeval's (max |diff| %.1e; AP %s, AP50 %s)%s"
          % (name, len(pairs), diff, coco_map.fmt(ours["ap"]), coco_map.fmt(ours["ap50"]),
             "" if not bad else ": " + ", ".join("%s %s != %s" % p for p in bad)))
    expect_checks(name, ours, expect or {})
    return ours


def pycocotools_cases():
    rng = np.random.default_rng(11)
    gt = synthetic_gt(rng)
    n_gt = len(gt["annotations"])
    check(n_gt > 60 and any(a["iscrowd"] for a in gt["annotations"]), "synthetic set: %d boxes, crowd ones" % n_gt)
    m = compare("perturbed, random scores", gt, perturbed(rng, gt), {("cup", "ap"): None})
    check(0.05 < m["ap"] < 0.95, "perturbed: AP %.3f is neither 0 nor 1" % m["ap"])
    compare("perturbed, scores on a 1/256 grid (ties)", gt, perturbed(rng, gt, grid=256))
    compare("perturbed, scores on a 1/4 grid (many ties)", gt, perturbed(rng, gt, grid=4))
    plain = synthetic_gt(np.random.default_rng(5), crowd=0.0)
    perfect = [{"image_id": a["image_id"], "category_id": a["category_id"], "bbox": list(a["bbox"]),
                "score": float(s)} for a, s in zip(plain["annotations"], rng.uniform(size=len(plain["annotations"])))]
    compare("perfect detector", plain, perfect, {"ap": 1.0, "ap50": 1.0, "ap75": 1.0, "ar": 1.0})
    compare("no detections", gt, [], {"ap": 0.0, "ap50": 0.0, "ar": 0.0, ("cup", "ap"): None})
    flood = perturbed(rng, gt, fp_rate=0.0) + [
        {"image_id": im["id"], "category_id": int(rng.integers(1, 3)), "bbox": random_box(rng),
         "score": float(rng.uniform())} for im in gt["images"] for _ in range(260)]
    compare("false-positive flood (> 100 per image and class)", gt, flood)
    one_class = {"images": gt["images"], "categories": CATEGORIES,
                 "annotations": [a for a in gt["annotations"] if a["category_id"] == 1]}
    compare("tin_can and cup without ground truth", one_class, perturbed(rng, one_class),
            {("tin_can", "ap"): None, ("cup", "ap50"): None})
    ignore_rule_cases(rng, gt)


def ignore_rule_cases(rng, gt):
    """Boxes under 16 px made crowd boxes: still equal to COCOeval on the marked set."""
    short, marked = coco_map.ignore_short(gt, 16)
    n_short = sum(1 for a in gt["annotations"] if a["bbox"][3] < 16 and not a["iscrowd"])
    check(marked == n_short > 10 and sum(a["iscrowd"] for a in short["annotations"]) > marked
          and not any(a.get("iscrowd") for a in gt["annotations"] if a["bbox"][3] < 16 and not a["iscrowd"]),
          "ignore_short(16): %d boxes marked crowd, the input left as it was" % marked)
    dets = perturbed(rng, gt)
    plain_m = compare("perturbed, no ignore rule", gt, dets)
    short_m = compare("perturbed, boxes under 16 px ignored (--min-height 16)", short, dets)
    check(abs(short_m["ap"] - plain_m["ap"]) > 1e-3, "the ignore rule changes AP (%.3f -> %.3f)"
          % (plain_m["ap"], short_m["ap"]))


def near(a, b):
    # Precision is tp / (tp + fp + eps), as COCOeval computes it: 1 is 1 - 2e-16.
    return a is not None and abs(a - b) < 1e-9


def hand_cases():
    """Figures worked out by hand from the definition."""
    doc = {"images": [{"id": 1, "width": 100, "height": 100}, {"id": 2, "width": 100, "height": 100}],
           "categories": CATEGORIES[:1],
           "annotations": [{"id": 1, "image_id": 1, "category_id": 1, "bbox": [10, 10, 40, 40], "area": 1600}]}
    gt = coco_map.GroundTruth(doc)
    det = lambda img, b, s: {"image_id": img, "category_id": 1, "bbox": b, "score": s}  # noqa: E731
    # A false positive scored above the true one: precision 1/2 at every recall point.
    m = coco_map.evaluate(gt, [det(2, [0, 0, 10, 10], 0.9), det(1, [10, 10, 40, 40], 0.8)])
    check(near(m["ap"], 0.5) and near(m["ar"], 1.0), "FP above the TP: AP 0.5, AR 1 (%s)" % m["ap"])
    # Shifted by 10 px: IoU 30*40 / (2*1600 - 1200) = 0.6 counts at 0.50, 0.55, 0.60 (>=), not above.
    m = coco_map.evaluate(gt, [det(1, [20, 10, 40, 40], 0.5)])
    check(near(m["ap"], 0.3) and near(m["ap50"], 1.0) and m["ap75"] == 0.0,
          "IoU 0.6: matched at 3 of 10 thresholds, AP 0.3 (%s)" % m["ap"])
    # A duplicate below the match is a false positive: precision 1 up to recall 1 still.
    m = coco_map.evaluate(gt, [det(1, [10, 10, 40, 40], 0.9), det(1, [10, 10, 40, 40], 0.1)])
    check(near(m["ap"], 1.0), "duplicate below the match: AP 1.0 (%s)" % m["ap"])
    # A crowd box takes any number of detections and they do not count.
    doc["annotations"].append({"id": 2, "image_id": 2, "category_id": 1, "bbox": [0, 0, 100, 100],
                               "area": 10000, "iscrowd": 1})
    m = coco_map.evaluate(coco_map.GroundTruth(doc), [det(2, [0, 0, 20, 20], 0.95), det(2, [50, 50, 20, 20], 0.95),
                                                      det(1, [10, 10, 40, 40], 0.8)])
    check(near(m["ap"], 1.0), "detections inside a crowd box ignored: AP 1.0 (%s)" % m["ap"])
    short_box_cases(det)


def short_box_cases(det):
    """A 40 px box found, a 10 px box found, a 10 px box missed, a false positive below both."""
    doc = {"images": [{"id": 1, "width": 100, "height": 100}], "categories": CATEGORIES[:1],
           "annotations": [{"id": 1, "image_id": 1, "category_id": 1, "bbox": [10, 10, 20, 40]},
                           {"id": 2, "image_id": 1, "category_id": 1, "bbox": [60, 10, 5, 10]},
                           {"id": 3, "image_id": 1, "category_id": 1, "bbox": [60, 60, 5, 10]}]}
    dets = [det(1, [10, 10, 20, 40], 0.9), det(1, [60, 10, 5, 10], 0.8), det(1, [0, 70, 20, 20], 0.7)]
    # All three count: recall 1/3, 2/3 at precision 1, then a FP: precision 1 up to recall 2/3
    # (67 of the 101 recall points), 0 beyond.
    m = coco_map.evaluate(coco_map.GroundTruth(doc), dets)
    check(near(m["ap"], 67 / 101) and near(m["ap50"], 67 / 101),
          "no ignore rule: AP = AP@.5 = 67/101 (%s)" % m["ap"])
    # --min-height 16: only the 40 px box counts; the detection on a 10 px box is neither TP nor
    # FP, the missed one costs nothing: recall 1 at precision 1, then the FP.
    short, marked = coco_map.ignore_short(doc, 16)
    m = coco_map.evaluate(coco_map.GroundTruth(short), dets)
    check(marked == 2 and near(m["ap"], 1.0) and m["per_class"]["bottle"]["gt"] == 3,
          "--min-height 16: 2 boxes ignored, AP 1.0 (%s)" % m["ap"])
    short, marked = coco_map.ignore_short(doc, 10)
    check(marked == 0, "--min-height 10: a 10 px box is not shorter than 10 px (none ignored)")


def cli_and_errors(tmp):
    doc = synthetic_gt(np.random.default_rng(2), n_images=6)
    dets = perturbed(np.random.default_rng(3), doc)
    ann, res, out = (os.path.join(tmp, n) for n in ("annotations.json", "dets.json", "m.json"))
    json.dump(doc, open(ann, "w"))
    json.dump(dets, open(res, "w"))
    tool = os.path.join(ROOT, "tools", "eval", "coco_map.py")
    r = subprocess.run([sys.executable, tool, ann, res, "--json", out], capture_output=True, text=True)
    ok = r.returncode == 0 and os.path.exists(out)
    m = json.load(open(out)) if ok else {}
    check(ok and "AP@[.5:.95]" in r.stdout and "tin_can" in r.stdout and set(m.get("per_class", {})) ==
          {"bottle", "tin_can", "cup"} and abs(m["ap"] - coco_map.evaluate(coco_map.GroundTruth(doc), dets)["ap"]) < 1e-12,
          "CLI: table on stdout, the same metrics in --json")
    gt = coco_map.GroundTruth(doc)
    for bad, needle in (([{"image_id": 99, "category_id": 1, "bbox": [0, 0, 1, 1], "score": 1}], "detections[0]: image_id 99"),
                        ([dets[0], {"image_id": 0, "category_id": 7, "bbox": [0, 0, 1, 1], "score": 1}], "detections[1]: category_id 7"),
                        ([{"image_id": 0, "category_id": 1, "bbox": [0, 0, 1], "score": 1}], "bbox must be"),
                        ([{"image_id": 0, "category_id": 1, "bbox": [0, 0, -1, 1], "score": 1}], "w, h >= 0"),
                        ([{"image_id": 0, "category_id": 1, "bbox": [0, 0, 1, 1]}], "no score")):
        try:
            coco_map.group_detections(gt, bad)
            check(False, "bad detections refused (%s)" % needle)
        except coco_map.CocoInputError as e:
            check(needle in str(e), "bad detections refused: %s" % e)
    broken = copy.deepcopy(doc)
    broken["annotations"][0]["category_id"] = 9
    try:
        coco_map.GroundTruth(broken, "ann.json")
        check(False, "annotation with an unknown category refused")
    except coco_map.CocoInputError as e:
        check("ann.json: annotations[0]: category_id 9" in str(e), "bad annotations refused: %s" % e)
    twice = copy.deepcopy(doc)
    twice["images"].append(dict(twice["images"][0]))
    try:
        coco_map.GroundTruth(twice, "ann.json")
        check(False, "an image id given twice refused")
    except coco_map.CocoInputError as e:
        check("image id 0 appears more than once" in str(e), "image id twice refused: %s" % e)
    out16 = os.path.join(tmp, "m16.json")
    r = subprocess.run([sys.executable, tool, ann, res, "--json", out16, "--min-height", "16"],
                       capture_output=True, text=True)
    want = coco_map.evaluate(coco_map.GroundTruth(coco_map.ignore_short(doc, 16)[0]), dets)["ap"]
    check(r.returncode == 0 and abs(json.load(open(out16))["ap"] - want) < 1e-12,
          "CLI --min-height 16: the metrics of ignore_short(16)")
    r = subprocess.run([sys.executable, tool, ann, os.path.join(tmp, "missing.json")], capture_output=True, text=True)
    check(r.returncode != 0 and "missing.json" in r.stderr, "CLI: a missing file fails with its name")


def main():
    pycocotools_cases()
    hand_cases()
    with tempfile.TemporaryDirectory() as tmp:
        cli_and_errors(tmp)
    print("%d failure(s)" % failures)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""tools/eval/evaluate.py end to end (ctest eval_evaluate, needs build/venv with ai-edge-litert,
tflite, flatbuffers and pycocotools: tools/nn/requirements-runtime.txt).

  test_evaluate.py ROOT SCOUT_SIM SCOUT_NN

- frames.py decodes PNG rows of all five filters (a PNG written here) and PGM, and refuses a
  colour PNG with the file name;
- the numpy post-processing turns box encodings made from the ground truth (each box on its
  best free anchor) back into the same boxes: AP of 1 on a rendered set (coordinate order,
  anchors, coder, pixel scaling and the class -> category map are right);
- on `scout-sim dataset --n 16 --seed 3` with models/ssd_050.tflite (16 frames: only structure
  and agreement are checked, not the mAP) TFLite int8 (BUILTIN_REF) and the engine give
  the same detections (same image, anchor and class, scores within the 5-decimal rounding,
  boxes within 0.05 px) and the same mAP; the JSON report has every documented field; the
  saved detections scored by coco_map.py's command line give the report's figures; XNNPACK
  and per-class NMS run;
- the ignore rule (--min-height): hand-made detections on a hand-made set through
  evaluate.py's own scoring give AP 67/101 without it and 1.0 with it (a detection on a short
  box neither TP nor FP, a missed short box no lost recall); on the rendered set the report
  counts the ignored boxes and carries both protocols;
- a model file that keeps 10 detections says so; a frame size that is not the model's, a
  missing model and no back-end at all fail with a message.
"""
import json
import os
import struct
import subprocess
import sys
import tempfile
import zlib

ROOT, SIM, NN = sys.argv[1:4]
sys.path.insert(0, os.path.join(ROOT, "tools", "eval"))
try:
    import numpy as np
    import ai_edge_litert  # noqa: F401
    import flatbuffers  # noqa: F401
    import pycocotools  # noqa: F401
    import tflite  # noqa: F401
except ImportError as e:
    sys.exit("FAIL %s lacks the runtime tools (tools/nn/venv.sh): %s" % (sys.executable, e))
import coco_map  # noqa: E402
import evaluate  # noqa: E402
import frames  # noqa: E402

EVAL = os.path.join(ROOT, "tools", "eval", "evaluate.py")
failures = 0


def check(cond, what):
    global failures
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures += 1


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def png_bytes(img, filters, colour=0):
    """A PNG of `img` [H, W] with row r filtered by filters[r % len] (0 none .. 4 Paeth)."""
    h, w = img.shape
    rows, prev = [], np.zeros(w, np.int32)
    for y in range(h):
        f, x = filters[y % len(filters)], img[y].astype(np.int32)
        a = np.concatenate([[0], x[:-1]])
        c = np.concatenate([[0], prev[:-1]])
        if f == 4:
            p = a + prev - c
            pa, pb, pc = abs(p - a), abs(p - prev), abs(p - c)
            pred = np.where((pa <= pb) & (pa <= pc), a, np.where(pb <= pc, prev, c))
        else:
            pred = [np.zeros(w, np.int32), a, prev, (a + prev) // 2][f]
        rows.append(bytes([f]) + ((x - pred) & 0xFF).astype(np.uint8).tobytes())
        prev = x

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
    head = struct.pack(">IIBBBBB", w, h, 8, colour, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", head) + chunk(b"IDAT", zlib.compress(b"".join(rows)))
            + chunk(b"IEND", b""))


def frame_checks(tmp):
    img = np.random.default_rng(4).integers(0, 256, (37, 53)).astype(np.uint8)
    img[5:20] = np.linspace(0, 255, 53).astype(np.uint8)  # smooth rows as well as noise
    p = os.path.join(tmp, "f.png")
    open(p, "wb").write(png_bytes(img, [0, 1, 2, 3, 4]))
    check(np.array_equal(frames.read_gray(p), img), "PNG with rows of all five filters decodes exactly")
    frames.write_pgm(os.path.join(tmp, "f.pgm"), img)
    check(np.array_equal(frames.read_gray(os.path.join(tmp, "f.pgm")), img), "PGM round trip")
    open(p, "wb").write(png_bytes(img, [0], colour=2))
    try:
        frames.read_gray(p)
        check(False, "colour PNG refused")
    except frames.FrameError as e:
        check("f.png" in str(e) and "grayscale" in str(e), "colour PNG refused: %s" % e)


def oracle_check(data_dir):
    """Ground-truth boxes encoded on their best free anchors come back as the same boxes."""
    doc = json.load(open(os.path.join(data_dir, "annotations.json")))
    data = evaluate.Dataset(data_dir, None, None, 0)
    args = evaluate.parse_args(["--data", data_dir, "--tflite", "x"])
    post = evaluate.Post(args)
    anchors = evaluate.ssd_post.anchors_for(240, 320, 1554)
    a_box = np.stack([anchors[:, 0] - anchors[:, 2] / 2, anchors[:, 1] - anchors[:, 3] / 2,
                      anchors[:, 0] + anchors[:, 2] / 2, anchors[:, 1] + anchors[:, 3] / 2], axis=1)
    results = []
    for img_id, _ in data.images:
        enc, probs = np.zeros((1554, 4)), np.full((1554, 3), 0.001)
        for a in (a for a in doc["annotations"] if a["image_id"] == img_id):
            x, y, w, h = a["bbox"]
            g = np.array([y / 240, x / 320, (y + h) / 240, (x + w) / 320])
            inter = (np.clip(np.minimum(a_box[:, 2], g[2]) - np.maximum(a_box[:, 0], g[0]), 0, None) *
                     np.clip(np.minimum(a_box[:, 3], g[3]) - np.maximum(a_box[:, 1], g[1]), 0, None))
            iou = inter / (anchors[:, 2] * anchors[:, 3] + (g[2] - g[0]) * (g[3] - g[1]) - inter)
            k = int(np.argmax(np.where(probs.max(axis=1) > 0.5, -1.0, iou)))  # an anchor not yet used
            yc, xc, ah, aw = anchors[k]
            enc[k] = [((g[0] + g[2]) / 2 - yc) / ah * 10, ((g[1] + g[3]) / 2 - xc) / aw * 10,
                      np.log((g[2] - g[0]) / ah) * 5, np.log((g[3] - g[1]) / aw) * 5]
            probs[k, a["category_id"]] = 0.9
        results += evaluate.to_coco(img_id, post(enc, probs, (240, 320)), data.categories, 240, 320)
    m = coco_map.evaluate(data.gt, results)
    check(m["ap50"] > 0.999 and m["ap"] > 0.999,
          "ground truth through the coder and NMS: AP@.5 %.4f, AP %.4f (1)" % (m["ap50"], m["ap"]))


class FixedBackend:
    """A back-end that returns given detections, image by image (id order)."""
    name = "fixed"
    source = "hand-made"
    info = {}

    def __init__(self, per_image):
        self.per_image = iter(per_image)

    def __call__(self, img):
        return next(self.per_image)


def min_height_hand_check(tmp):
    """Image 1: a 40 px box found, a 10 px box found, a 10 px box missed; image 2: a false
    positive scored below both detections. Boxes in pixels of 320x240 frames."""
    data_dir = os.path.join(tmp, "hand")
    os.makedirs(data_dir)
    for i in (1, 2):
        frames.write_pgm(os.path.join(data_dir, "%d.pgm" % i), np.zeros((240, 320), np.uint8))
    boxes = [[10, 10, 20, 40], [60, 10, 5, 10], [60, 60, 5, 10]]
    doc = {"images": [{"id": i, "file_name": "%d.pgm" % i, "width": 320, "height": 240} for i in (1, 2)],
           "categories": [{"id": 1, "name": "bottle"}, {"id": 2, "name": "tin_can"}],
           "annotations": [{"id": k + 1, "image_id": 1, "category_id": 1, "bbox": b, "area": b[2] * b[3],
                            "iscrowd": 0} for k, b in enumerate(boxes)]}
    json.dump(doc, open(os.path.join(data_dir, "annotations.json"), "w"))

    def det(anchor, score, b):
        x, y, w, h = b
        return (anchor, 0, score, y / 240, x / 320, (y + h) / 240, (x + w) / 320)
    dets = [[det(0, 0.9, boxes[0]), det(1, 0.8, boxes[1])], [det(2, 0.7, [100, 100, 30, 30])]]
    want = {0: 67 / 101, 16: 1.0}
    for mh in (0, 16):
        data = evaluate.Dataset(data_dir, None, None, 0, mh)
        entry, _, _ = evaluate.run_backend(FixedBackend(dets), data, False)
        m = entry["metrics"]
        ok = abs(m["ap50"] - want[mh]) < 1e-9 and abs(m["ap"] - want[mh]) < 1e-9 and data.ignored == (2 if mh else 0)
        if mh:
            plain = entry["metrics_all_boxes"]
            ok = ok and abs(plain["ap50"] - want[0]) < 1e-9
        else:
            ok = ok and "metrics_all_boxes" not in entry
        check(ok, "hand-made set, --min-height %d: AP = AP@.5 = %.4f (expected %.4f), %d boxes ignored"
              % (mh, m["ap50"], want[mh], data.ignored))


def min_height_cli_check(data, tfl, tmp):
    doc = json.load(open(os.path.join(data, "annotations.json")))
    first = sorted(im["id"] for im in doc["images"])[:4]
    short = sum(1 for a in doc["annotations"] if a["image_id"] in first and a["bbox"][3] < 16)
    out = os.path.join(tmp, "mh.json")
    p = run([sys.executable, EVAL, "--data", data, "--limit", "4", "--tflite", tfl, "--min-height", "16", "--out", out])
    r = json.load(open(out)) if p.returncode == 0 else {}
    e = r.get("backends", [{}])[0]
    check(p.returncode == 0 and r["min_height"] == 16 and r["ignored_boxes"] == short and
          "metrics_all_boxes" in e and "boxes under 16 px ignored (%d of" % short in p.stdout and
          "all boxes (plain COCO)" in p.stdout,
          "evaluate.py --min-height 16: %d boxes ignored, both protocols in the report%s"
          % (short, "" if p.returncode == 0 else ": " + p.stderr))
    p = run([sys.executable, EVAL, "--data", data, "--tflite", tfl, "--min-height", "-1"])
    check(p.returncode == 2 and "--min-height >= 0" in p.stderr, "a negative --min-height is refused")


def structure_checks(r, n_images):
    names = [e["backend"] for e in r["backends"]]
    check(names == ["tflite-int8", "engine"] and r["images"] == n_images, "report: backends %s, %d images" % (names, r["images"]))
    for e in r["backends"]:
        m = e["metrics"]
        ok = all(k in m for k in ("ap", "ap50", "ap75", "ar", "per_class")) and set(m["per_class"]) == {"bottle", "tin_can"}
        ok = ok and all(0.0 <= m[k] <= 1.0 for k in ("ap", "ap50", "ap75"))
        ok = ok and 0 < e["detections_per_image"] <= 100 and e["images_per_s"] > 0 and e["settings"]["score_threshold"] == 0.01
        check(ok, "%s: metrics, per-class AP, %.1f detections / image, %.2f images/s" %
              (e["backend"], e["detections_per_image"], e["images_per_s"]))
    eng = r["backends"][1]
    check(eng["settings"]["file_max_detections"] == 100 and eng.get("labels") == ["bottle", "tin_can"],
          "engine: the model file keeps 100 detections, labels bottle, tin_can")


def agreement_checks(r):
    g = r["agreement"][0]
    t, e = r["backends"][0], r["backends"][1]
    check(g["a"] == "engine" and g["only_a"] == 0 and g["only_b"] == 0 and g["common"] == t["detections"] == e["detections"],
          "engine vs TFLite BUILTIN_REF: all %d detections identical in image, anchor and class" % g["common"])
    check(g["max_score_diff"] < 1e-4 and g["max_box_diff_px"] < 0.05,
          "engine vs TFLite: scores within %.1e, boxes within %.3f px" % (g["max_score_diff"], g["max_box_diff_px"]))
    for k in ("ap", "ap50", "ap75"):
        check(abs(t["metrics"][k] - e["metrics"][k]) < 5e-4, "engine %s %.4f = TFLite %.4f" % (k, e["metrics"][k], t["metrics"][k]))


def saved_detections_check(data_dir, dets_dir, r, tmp):
    out = os.path.join(tmp, "m.json")
    p = run([sys.executable, os.path.join(ROOT, "tools", "eval", "coco_map.py"),
             os.path.join(data_dir, "annotations.json"), os.path.join(dets_dir, "engine.json"), "--json", out])
    m = json.load(open(out)) if p.returncode == 0 else {}
    check(m.get("ap") == r["backends"][1]["metrics"]["ap"] and m.get("ap50") == r["backends"][1]["metrics"]["ap50"],
          "saved engine detections through coco_map.py: the report's AP")


def error_checks(data_dir, tmp, model10):
    p = run([sys.executable, EVAL, "--data", data_dir, "--model", os.path.join(tmp, "none.bin"), "--scout-nn", NN])
    check(p.returncode == 1 and "none.bin: no such model file" in p.stderr, "missing model: %s" % p.stderr.strip())
    p = run([sys.executable, EVAL, "--data", data_dir])
    check(p.returncode == 2 and "at least one of" in p.stderr, "no back-end: usage error")
    p = run([sys.executable, EVAL, "--data", data_dir, "--limit", "1", "--tflite", os.path.join(ROOT, "models", "ssd_tiny.tflite")])
    check(p.returncode == 1 and "frame 320x240 (w x h), the model takes 64x48" in p.stderr, "wrong frame size: %s" % p.stderr.strip())
    out = os.path.join(tmp, "e10.json")
    p = run([sys.executable, EVAL, "--data", data_dir, "--limit", "2", "--model", model10, "--scout-nn", NN, "--out", out])
    s = json.load(open(out))["backends"][0] if p.returncode == 0 else {}
    check(s.get("settings", {}).get("file_max_detections") == 10 and s["detections_per_image"] <= 10,
          "a default model file keeps 10 detections and the report says so")


def main():
    with tempfile.TemporaryDirectory() as tmp:
        frame_checks(tmp)
        min_height_hand_check(tmp)
        data = os.path.join(tmp, "data")
        p = run([SIM, "dataset", "--rooms", os.path.join(ROOT, "rooms", "paper.json"), "--n", "16", "--seed", "3", "--out", data])
        check(p.returncode == 0, "scout-sim dataset: %s" % (p.stdout + p.stderr).strip())
        oracle_check(data)
        tfl = os.path.join(ROOT, "models", "ssd_050.tflite")
        imp = os.path.join(ROOT, "tools", "nn", "import_tflite.py")
        model, model10 = os.path.join(tmp, "ssd_050_100.bin"), os.path.join(tmp, "ssd_050.bin")
        p = run([sys.executable, imp, tfl, "-o", model, "--max-detections", "100", "--score-threshold", "0.01"])
        q = run([sys.executable, imp, tfl, "-o", model10])
        check(p.returncode == 0 and q.returncode == 0, "import_tflite: ssd_050 with 100 and 10 detections")
        out, dets = os.path.join(tmp, "eval.json"), os.path.join(tmp, "dets")
        p = run([sys.executable, EVAL, "--data", data, "--tflite", tfl, "--tflite-reference", "--model", model,
                 "--scout-nn", NN, "--threads", "2", "--out", out, "--save-detections", dets])
        print(p.stdout + p.stderr)
        check(p.returncode == 0 and "AP@[.5:.95]" in p.stdout and "engine vs tflite-int8" in p.stdout, "evaluate.py: table printed")
        if p.returncode == 0:
            r = json.load(open(out))
            structure_checks(r, 16)
            agreement_checks(r)
            saved_detections_check(data, dets, r, tmp)
        p = run([sys.executable, EVAL, "--data", data, "--limit", "3", "--tflite", tfl, "--nms", "per-class", "--out", out])
        r = json.load(open(out)) if p.returncode == 0 else {"images": 0, "backends": [{"settings": {}}]}
        st = r["backends"][0]["settings"]
        check(r["images"] == 3 and st.get("nms") == "per-class" and st.get("kernels") == "default",
              "TFLite default kernels, per-class NMS, --limit 3%s" % ("" if p.returncode == 0 else ": " + p.stderr))
        min_height_cli_check(data, tfl, tmp)
        error_checks(data, tmp, model10)
    print("%d failure(s)" % failures)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""COCO mAP of the detector on a COCO folder, with up to three back-ends side by side.

  python3 tools/eval/evaluate.py --data DIR [--annotations FILE]
          [--keras-weights W.weights.h5 --alpha A]   float Keras graph (tools/nn/build_ssd.py)
          [--tflite M.tflite [--tflite-reference]]     TFLite int8 (ai-edge-litert)
          [--model M.bin [--scout-nn PATH]]            our engine (scout-nn run per image)
          [--score-threshold 0.01] [--iou-threshold 0.5] [--max-detections 100]
          [--nms fast|per-class] [--classes bottle,tin_can] [--limit N]
          [--min-height PX] [--out eval.json] [--save-detections DIR]

Every image (8-bit grayscale, the model's input size) becomes the network input as the engine
makes it (docs/detector.md): the gray frame in every channel, p / 127.5 - 1 (float), quantized
with the input's scale and zero point, half away from zero (int8). Keras and TFLite outputs
(box encodings, class probabilities; TFLite's dequantized) go through ssd_post.py: anchors of
tools/nn/add_postprocess.py, the 10/10/5/5 coder, score >= threshold, NMS (`fast`, the
engine's, by default), top max-detections. The engine back-end runs `scout-nn run` on each
frame (written as PGM, the same pixels) and takes its detections.json: the engine's own
fixed-point post-processing, with the score threshold, NMS and max detections stored in the
model file (tools/nn/import_tflite.py --max-detections 100 --score-threshold 0.01 for this
evaluation; the default file keeps 10), then the same threshold and top-k as the others.
Boxes are clipped to the image and scored with coco_map.py (COCO rules, 100 detections per
image). Model class k is the k-th category of the annotations by id unless --classes names them.

--min-height PX applies the ignore rule for objects too small to detect (the Caltech
"reasonable" / KITTI protocols; train.py --min-height is its training side): ground-truth boxes
shorter than PX pixels become crowd boxes (coco_map.ignore_short), so a detection on one is
neither a true nor a false positive and missing one costs no recall. The report's `metrics` are
then the figures under the rule and `metrics_all_boxes` the plain COCO ones (both printed).

Prints per back-end AP@[.5:.95], AP@.5, AP@.75, each class's AP@.5, detections per image and
images/s (inference and post-processing; the engine's includes starting scout-nn and loading
the model for every frame), then how far each pair of back-ends agrees detection by detection
(same image, anchor and class: score and box differences).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
import coco_map  # noqa: E402
import frames  # noqa: E402
import ssd_post  # noqa: E402

os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "3")


class EvalError(RuntimeError):
    """A setup or input problem; the message says which file and why."""


# ---- data ----------------------------------------------------------------------------------

class Dataset:
    """The annotated images (id order, up to `limit`) and the model class -> category map."""

    def __init__(self, data_dir, ann_path, classes, limit, min_height=0.0):
        ann_path = ann_path or os.path.join(data_dir, "annotations.json")
        doc = self._read(ann_path)
        self.ann_path = ann_path
        files = {int(im["id"]): im for im in doc.get("images", [])}
        ids = self.gt.images[:limit] if limit else self.gt.images
        if limit:
            keep = set(ids)
            doc = dict(doc, images=[files[i] for i in ids],
                       annotations=[a for a in doc.get("annotations", []) if int(a["image_id"]) in keep])
            self.gt = coco_map.GroundTruth(doc, ann_path)
        # The plain COCO ground truth, and the one with the ignore rule (the same without it).
        self.gt_all = self.gt
        if min_height > 0:
            self.gt = coco_map.GroundTruth(coco_map.ignore_short(doc, min_height)[0], ann_path)
        self.images = []
        for i in ids:
            if "file_name" not in files[i]:
                raise EvalError("%s: image %d has no file_name" % (ann_path, i))
            self.images.append((i, os.path.join(data_dir, files[i]["file_name"])))
        self.categories = self._class_map(classes)
        self.ignored = sum(int(v["crowd"].sum()) for v in self.gt.boxes.values()) - \
            sum(int(v["crowd"].sum()) for v in self.gt_all.boxes.values())
        self.boxes = sum(len(v["crowd"]) for v in self.gt.boxes.values())

    def _read(self, ann_path):
        try:
            with open(ann_path) as f:
                doc = json.load(f)
            if not isinstance(doc, dict):
                raise ValueError("%s: not a COCO annotation object" % ann_path)
            self.gt = coco_map.GroundTruth(doc, ann_path)
        except (OSError, ValueError) as e:
            raise EvalError(str(e)) from None
        return doc

    def _class_map(self, classes):
        by_name = {n: c for c, n in self.gt.categories.items()}
        if not classes:
            return sorted(self.gt.categories)
        names = [n.strip() for n in classes.split(",")]
        missing = [n for n in names if n not in by_name]
        if missing:
            raise EvalError("--classes: %s not among the categories of %s (%s)" %
                            (", ".join(missing), self.ann_path, ", ".join(sorted(by_name))))
        return [by_name[n] for n in names]

    def frames(self):
        """(image id, [H, W] uint8) in id order."""
        for img, path in self.images:
            try:
                yield img, frames.read_gray(path)
            except OSError as e:
                raise EvalError("%s: %s" % (path, e.strerror)) from None


def input_table(scale, zero_point):
    """int8 input of each pixel value: round((p / 127.5 - 1) / scale) + zp, half away from 0."""
    x = (np.arange(256, dtype=np.float64) / 127.5 - 1.0) / scale
    q = np.sign(x) * np.floor(np.abs(x) + 0.5) + zero_point
    return np.clip(q, -128, 127).astype(np.int8)


def check_size(img, shape, what):
    if img.shape != tuple(shape):
        raise EvalError("%s: frame %dx%d (w x h), the model takes %dx%d" %
                        (what, img.shape[1], img.shape[0], shape[1], shape[0]))


# ---- back-ends: frame -> detections (anchor, class, score, ymin, xmin, ymax, xmax) ----------

class Post:
    """The numpy post-processing settings shared by the Keras and TFLite back-ends."""

    def __init__(self, a):
        self.score, self.iou, self.max_det, self.nms = a.score_threshold, a.iou_threshold, a.max_detections, a.nms
        self.anchor_set = a.anchors
        self.anchors = None

    def __call__(self, enc, probs, image_hw):
        if self.anchors is None:
            self.anchors = ssd_post.anchors_for(image_hw[0], image_hw[1], len(enc), self.anchor_set)
        boxes = ssd_post.decode_boxes(enc.astype(np.float64), self.anchors)
        return ssd_post.detect(boxes, probs[:, 1:].astype(np.float64), self.score, self.iou, self.max_det, self.nms)

    def settings(self):
        return {"post": "numpy (ssd_post.py)", "anchors": self.anchor_set, "nms": self.nms, "score_threshold": self.score,
                "iou_threshold": self.iou, "max_detections": self.max_det}


class KerasBackend:
    name = "keras-float"

    def __init__(self, a, n_classes, post):
        sys.path.insert(0, os.path.join(ROOT, "tools", "nn"))
        try:
            import build_ssd
        except ImportError as e:
            raise EvalError("--keras-weights needs TensorFlow (tools/nn/venv.sh --tools): %s" % e) from None
        if not os.path.exists(a.keras_weights):
            raise EvalError("%s: no such weights file" % a.keras_weights)
        self.shape = (a.input_h, a.input_w)
        self.model = build_ssd.build_model(a.alpha, (a.input_h, a.input_w, 3), n_classes, a.explicit_padding)
        try:
            self.model.load_weights(a.keras_weights)
        except (ValueError, OSError) as e:
            raise EvalError("%s: %s" % (a.keras_weights, e)) from None
        import tensorflow as tf
        self.run = tf.function(lambda x: self.model(x, training=False))
        self.post, self.source = post, a.keras_weights
        self.info = dict(post.settings(), alpha=a.alpha)
        self.run(np.zeros((1, a.input_h, a.input_w, 3), np.float32))  # trace once, outside the timing

    def __call__(self, img):
        check_size(img, self.shape, self.name)
        x = np.repeat((img.astype(np.float32) / 127.5 - 1.0)[None, :, :, None], 3, axis=3)
        box, cls = self.run(x)
        return self.post(np.asarray(box)[0], np.asarray(cls)[0], img.shape)


class TFLiteBackend:
    name = "tflite-int8"

    def __init__(self, a, n_classes, post):
        try:
            from ai_edge_litert.interpreter import Interpreter, OpResolverType
        except ImportError as e:
            raise EvalError("--tflite needs ai-edge-litert (tools/nn/venv.sh): %s" % e) from None
        kw = {"experimental_op_resolver_type": OpResolverType.BUILTIN_REF} if a.tflite_reference else {}
        try:
            self.it = Interpreter(model_path=a.tflite, **kw)
        except (ValueError, RuntimeError) as e:
            raise EvalError("%s: %s" % (a.tflite, e)) from None
        self.it.allocate_tensors()
        self.inp = self.it.get_input_details()[0]
        outs = self.it.get_output_details()
        box = [o for o in outs if len(o["shape"]) == 3 and o["shape"][-1] == 4]
        if len(outs) != 2 or len(box) != 1:
            raise EvalError("%s: outputs %s are not box encodings [1, N, 4] and scores [1, N, C+1] (a model "
                            "ending in TFLite_Detection_PostProcess is not supported)" %
                            (a.tflite, [list(o["shape"]) for o in outs]))
        self.box, self.cls = box[0], [o for o in outs if o is not box[0]][0]
        if self.cls["shape"][-1] - 1 != n_classes:
            raise EvalError("%s: %d classes, but %d categories to map them to (--classes)" %
                            (a.tflite, self.cls["shape"][-1] - 1, n_classes))
        scale, zp = self.inp["quantization"]
        self.table = input_table(scale, zp) if self.inp["dtype"] == np.int8 else None
        self.post, self.source = post, a.tflite
        self.info = dict(post.settings(), kernels="BUILTIN_REF" if a.tflite_reference else "default")
        self.it.invoke()  # the first run sets the kernels up: outside the timing

    def _output(self, d):
        v = self.it.get_tensor(d["index"])[0]
        scale, zp = d["quantization"]
        return (v.astype(np.float64) - zp) * scale if d["dtype"] != np.float32 else v.astype(np.float64)

    def __call__(self, img):
        check_size(img, self.inp["shape"][1:3], self.name)
        c = int(self.inp["shape"][3])
        x = self.table[img] if self.table is not None else img.astype(np.float32) / 127.5 - 1.0
        self.it.set_tensor(self.inp["index"], np.repeat(x[None, :, :, None], c, axis=3).astype(self.inp["dtype"]))
        self.it.invoke()
        return self.post(self._output(self.box), self._output(self.cls), img.shape)


class EngineBackend:
    name = "engine"

    def __init__(self, a, n_classes, post):
        self.exe = a.scout_nn or os.path.join(ROOT, "build", "host-release", "bin", "scout-nn")
        if not os.access(self.exe, os.X_OK):
            raise EvalError("%s: no scout-nn binary (build it, or give --scout-nn PATH)" % self.exe)
        if not os.path.exists(a.model):
            raise EvalError("%s: no such model file" % a.model)
        self.model, self.threads, self.source = a.model, a.threads, a.model
        self.score, self.max_det = a.score_threshold, a.max_detections
        self.tmp = tempfile.TemporaryDirectory(prefix="scout-eval-")
        self.info = {"post": "engine (nn_ssd_detect, fixed point)", "nms": "fast",
                     "score_threshold": a.score_threshold, "max_detections": a.max_detections,
                     "threads": a.threads, "file_max_detections": self._file_max_detections()}
        self.n_classes = n_classes
        self.labels = None

    def _file_max_detections(self):
        try:
            sys.path.insert(0, os.path.join(ROOT, "tools", "nn"))
            import scoutmodel
            with open(self.model, "rb") as f:
                return int(scoutmodel.read_ssd(f.read())["max_detections"])
        except Exception:  # the figure is informative only: scout-nn validates the file
            return None

    def __call__(self, img):
        src, out = os.path.join(self.tmp.name, "frame.pgm"), os.path.join(self.tmp.name, "out")
        frames.write_pgm(src, img)
        r = subprocess.run([self.exe, "run", self.model, "--input", src, "--out", out, "--threads", str(self.threads)],
                           capture_output=True, text=True)
        if r.returncode != 0:
            raise EvalError("scout-nn run %s failed (%d): %s" % (self.model, r.returncode, r.stderr.strip()))
        with open(os.path.join(out, "detections.json")) as f:
            doc = json.load(f)
        dets = []
        for d in doc["detections"]:
            if d["class"] >= self.n_classes:
                raise EvalError("%s: class %d, but %d categories to map it to" % (self.model, d["class"], self.n_classes))
            if "label" in d:
                self.labels = self.labels or {}
                self.labels[d["class"]] = d["label"]
            if d["score"] >= self.score:
                dets.append((d["anchor"], d["class"], d["score"]) + tuple(d["box"]))
        return dets[:self.max_det]


# ---- running and scoring -------------------------------------------------------------------

def to_coco(img_id, dets, categories, h, w):
    """Normalised detections -> COCO results, boxes clipped to the image, in pixels."""
    out = []
    for _, c, s, y0, x0, y1, x1 in dets:
        x0, x1 = min(max(x0 * w, 0.0), w), min(max(x1 * w, 0.0), w)
        y0, y1 = min(max(y0 * h, 0.0), h), min(max(y1 * h, 0.0), h)
        out.append({"image_id": img_id, "category_id": categories[c], "score": round(float(s), 6),
                    "bbox": [round(x0, 3), round(y0, 3), round(x1 - x0, 3), round(y1 - y0, 3)]})
    return out


def run_backend(backend, data, progress):
    """Runs one back-end over the data set: its report entry and per-image detections."""
    results, per_image, busy = [], {}, 0.0
    for k, (img_id, img) in enumerate(data.frames()):
        t0 = time.perf_counter()
        dets = backend(img)
        busy += time.perf_counter() - t0
        per_image[img_id] = (dets, img.shape)
        results += to_coco(img_id, dets, data.categories, img.shape[0], img.shape[1])
        if progress:
            print("\r%s: %d/%d images" % (backend.name, k + 1, len(data.images)), end="", file=sys.stderr, flush=True)
    if progress:
        print(file=sys.stderr)
    grouped = coco_map.group_detections(data.gt, results, backend.name)
    metrics = coco_map.evaluate(data.gt, grouped)
    n = len(data.images)
    entry = {"backend": backend.name, "model": backend.source, "settings": backend.info, "metrics": metrics,
             "detections": len(results), "detections_per_image": len(results) / n if n else 0.0,
             "seconds": busy, "images_per_s": n / busy if busy > 0 else None}
    if data.gt_all is not data.gt:
        entry["metrics_all_boxes"] = coco_map.evaluate(data.gt_all, grouped)
    if getattr(backend, "labels", None):
        entry["labels"] = [backend.labels.get(k) for k in range(len(data.categories))]
    return entry, results, per_image


def agreement(name_a, a, name_b, b):
    """Detections of two back-ends matched by (image, anchor, class)."""
    common = only_a = only_b = 0
    score_diff = box_diff = 0.0
    for img, (da, shape) in a.items():
        h, w = shape
        ka = {(d[0], d[1]): d for d in da}
        kb = {(d[0], d[1]): d for d in b[img][0]}
        both = ka.keys() & kb.keys()
        common += len(both)
        only_a, only_b = only_a + len(ka) - len(both), only_b + len(kb) - len(both)
        for k in both:
            pa = np.clip(np.array(ka[k][3:]) * [h, w, h, w], 0, [h, w, h, w])
            pb = np.clip(np.array(kb[k][3:]) * [h, w, h, w], 0, [h, w, h, w])
            score_diff = max(score_diff, abs(ka[k][2] - kb[k][2]))
            box_diff = max(box_diff, float(np.abs(pa - pb).max()))
    return {"a": name_a, "b": name_b, "common": common, "only_a": only_a, "only_b": only_b,
            "max_score_diff": score_diff, "max_box_diff_px": box_diff}


def format_report(report, categories):
    names = [report["categories"][str(c)] for c in categories]
    head = "%-12s %11s %6s %7s " % ("backend", "AP@[.5:.95]", "AP@.5", "AP@.75")
    head += " ".join("%12s" % ("AP@.5 " + n[:6]) for n in names) + " %8s %9s" % ("dets/img", "images/s")
    lines = ["%d images, %s" % (report["images"], report["annotations"])]
    tables = [("metrics", None)]
    if report.get("min_height"):
        tables = [("metrics_all_boxes", "all boxes (plain COCO):"),
                  ("metrics", "--min-height %g: boxes under %g px ignored (%d of %d ground-truth boxes):" %
                   (report["min_height"], report["min_height"], report["ignored_boxes"],
                    report["ground_truth_boxes"]))]
    for key, title in tables:
        lines += ([title] if title else []) + [head]
        for e in report["backends"]:
            m = e[key]
            row = "%-12s %11s %6s %7s " % (e["backend"], coco_map.fmt(m["ap"]), coco_map.fmt(m["ap50"]), coco_map.fmt(m["ap75"]))
            row += " ".join("%12s" % coco_map.fmt(m["per_class"][n]["ap50"]) for n in names)
            ips = e["images_per_s"]
            row += " %8.1f %9s" % (e["detections_per_image"], "-" if ips is None else "%.2f" % ips)
            lines.append(row)
    for g in report["agreement"]:
        lines.append("%s vs %s: %d detections in common (same image, anchor, class), %d / %d only in one; "
                     "max |score diff| %.2g, max box diff %.3g px" %
                     (g["a"], g["b"], g["common"], g["only_a"], g["only_b"], g["max_score_diff"], g["max_box_diff_px"]))
    return "\n".join(lines)


# ---- command line --------------------------------------------------------------------------

def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", required=True, help="COCO folder: annotations.json and the images it names")
    ap.add_argument("--annotations", help="annotations file (default DATA/annotations.json)")
    ap.add_argument("--keras-weights", help="Keras weights (.weights.h5) of tools/nn/build_ssd.py's graph")
    ap.add_argument("--alpha", type=float, help="width of the Keras graph (1.0, 0.75, 0.5)")
    ap.add_argument("--explicit-padding", action="store_true", help="the Keras graph with PAD + VALID convolutions")
    ap.add_argument("--input", default="240x320", help="Keras graph input HxW (default 240x320)")
    ap.add_argument("--tflite", help="int8 .tflite (outputs: box encodings and class scores)")
    ap.add_argument("--tflite-reference", action="store_true", help="TFLite BUILTIN_REF kernels (slow)")
    ap.add_argument("--model", help="scout model file (.bin) for the engine")
    ap.add_argument("--scout-nn", help="scout-nn binary (default build/host-release/bin/scout-nn)")
    ap.add_argument("--threads", type=int, default=1, help="scout-nn run --threads (1..8)")
    ap.add_argument("--score-threshold", type=float, default=0.01)
    ap.add_argument("--iou-threshold", type=float, default=0.5)
    ap.add_argument("--max-detections", type=int, default=100)
    ap.add_argument("--anchors", choices=ssd_post.ANCHOR_SETS, default="odapi",
                    help="anchor set of the Keras / TFLite back-ends (the training run's --anchors; the engine's model carries its own)")
    ap.add_argument("--nms", choices=ssd_post.NMS_MODES, default="fast",
                    help="NMS of the Keras and TFLite back-ends (the engine's is fast)")
    ap.add_argument("--classes", help="category names of the model's classes, in class order")
    ap.add_argument("--limit", type=int, default=0, help="only the first N images (by id)")
    ap.add_argument("--min-height", type=float, default=0.0, metavar="PX",
                    help="ground-truth boxes shorter than PX pixels are ignore regions (crowd); 0 = off")
    ap.add_argument("--out", help="write the report as JSON")
    ap.add_argument("--save-detections", metavar="DIR", help="write each back-end's COCO results to DIR/<backend>.json")
    ap.add_argument("--quiet", action="store_true", help="no progress line")
    a = ap.parse_args(argv)
    if not (a.keras_weights or a.tflite or a.model):
        ap.error("give at least one of --keras-weights, --tflite, --model")
    if a.keras_weights and a.alpha is None:
        ap.error("--keras-weights needs --alpha")
    try:
        a.input_h, a.input_w = (int(v) for v in a.input.lower().split("x"))
    except ValueError:
        ap.error("--input must be HxW, e.g. 240x320")
    if not (0 <= a.score_threshold <= 1 and 0 <= a.iou_threshold <= 1 and a.max_detections >= 1
            and 1 <= a.threads <= 8 and a.limit >= 0 and a.min_height >= 0):
        ap.error("--score-threshold and --iou-threshold in [0, 1], --max-detections >= 1, --threads 1..8, "
                 "--limit >= 0, --min-height >= 0")
    return a


def evaluate(a):
    data = Dataset(a.data, a.annotations, a.classes, a.limit, a.min_height)
    post = Post(a)
    kinds = [(a.keras_weights, KerasBackend), (a.tflite, TFLiteBackend), (a.model, EngineBackend)]
    backends = [cls(a, len(data.categories), post) for given, cls in kinds if given]
    report = {"data": a.data, "annotations": data.ann_path, "images": len(data.images),
              "categories": {str(c): n for c, n in sorted(data.gt.categories.items())},
              "class_to_category": data.categories, "min_height": a.min_height,
              "ground_truth_boxes": data.boxes, "ignored_boxes": data.ignored,
              "backends": [], "agreement": []}
    runs = []
    for b in backends:
        entry, results, per_image = run_backend(b, data, not a.quiet and sys.stderr.isatty())
        names = [data.gt.categories[c] for c in data.categories]
        if entry.get("labels") and entry["labels"] != names:
            print("evaluate: note: %s labels its classes %s, scored as categories %s (--classes)" %
                  (b.name, entry["labels"], names), file=sys.stderr)
        report["backends"].append(entry)
        runs.append((b.name, per_image))
        if a.save_detections:
            os.makedirs(a.save_detections, exist_ok=True)
            with open(os.path.join(a.save_detections, b.name + ".json"), "w") as f:
                json.dump(results, f)
    for i in range(len(runs)):
        for j in range(i + 1, len(runs)):
            report["agreement"].append(agreement(runs[j][0], runs[j][1], runs[i][0], runs[i][1]))
    return report, data.categories


def main(argv=None):
    a = parse_args(argv)
    try:
        report, categories = evaluate(a)
    except (EvalError, frames.FrameError, coco_map.CocoInputError, ValueError) as e:
        sys.exit("evaluate: %s" % e)
    print(format_report(report, categories))
    if a.out:
        with open(a.out, "w") as f:
            json.dump(report, f, indent=2)
            f.write("\n")


if __name__ == "__main__":
    main()

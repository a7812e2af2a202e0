#!/usr/bin/env python3
"""End-to-end checks of tools/train on a small data set made here (48x64 frames, width 0.25):
the data-set check refuses bad sets before training with the file and entry at fault, a run
trains, checkpoints and resumes, refuses another configuration in its folder, and its export
imports into the scout format and runs in scout-nn with class names. The ignore rule
(--min-height, crowd boxes): an ignored box makes no positive and no background anchor and no
loss, a real box beside it is unaffected, and a run whose every box is ignored has no box loss.
The "objects" anchor set: same boxes per cell as "odapi" (the graph is unchanged), trained,
embedded by the export, and the engine's boxes equal TFLite's decoded with the same set.

  test_train.py SCOUT_NN REPO_ROOT
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

SCOUT_NN, ROOT = sys.argv[1], sys.argv[2]
PY = sys.executable
TRAIN = os.path.join(ROOT, "tools", "train", "train.py")
EXPORT = os.path.join(ROOT, "tools", "train", "export.py")
EVALUATE = os.path.join(ROOT, "tools", "eval", "evaluate.py")
H, W = 48, 64
failures = []
passes = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    (passes if cond else failures).append(what)


def run(args, **kw):
    env = dict(os.environ, TF_CPP_MIN_LOG_LEVEL="3")
    return subprocess.run([PY] + args, capture_output=True, text=True, env=env, **kw)


def write_pgm(path, img):
    with open(path, "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (img.shape[1], img.shape[0]))
        f.write(img.astype(np.uint8).tobytes())


def make_set(folder, n, seed):
    """Frames with one bright upright bar (bottle) and one dark square (tin can) each."""
    rng = np.random.default_rng(seed)
    os.makedirs(folder, exist_ok=True)
    images, anns = [], []
    for i in range(n):
        img = rng.normal(110, 12, (H, W)).clip(0, 255)
        name = "%03d.pgm" % i
        bx, by = int(rng.integers(2, W - 14)), int(rng.integers(2, H - 26))
        img[by:by + 24, bx:bx + 10] = 230
        cx, cy = int(rng.integers(2, W - 14)), int(rng.integers(2, H - 14))
        img[cy:cy + 12, cx:cx + 12] = 20
        write_pgm(os.path.join(folder, name), img)
        images.append({"id": i, "file_name": name, "width": W, "height": H})
        anns.append({"id": 2 * i + 1, "image_id": i, "category_id": 1, "bbox": [bx, by, 10, 24],
                     "area": 240, "iscrowd": 0})
        anns.append({"id": 2 * i + 2, "image_id": i, "category_id": 2, "bbox": [cx, cy, 12, 12],
                     "area": 144, "iscrowd": 0})
    doc = {"images": images, "annotations": anns,
           "categories": [{"id": 1, "name": "bottle"}, {"id": 2, "name": "tin_can"}]}
    with open(os.path.join(folder, "annotations.json"), "w") as f:
        json.dump(doc, f)
    return doc


def bad_copy(good, folder, edit):
    shutil.copytree(good, folder)
    path = os.path.join(folder, "annotations.json")
    doc = json.load(open(path))
    edit(doc, folder)
    json.dump(doc, open(path, "w"))


def train_args(data, out, steps=4, extra=()):
    return [TRAIN, "--data", data, "--out", out, "--input", "%dx%d" % (H, W), "--alpha", "0.25",
            "--steps", str(steps), "--batch", "4", "--ckpt-every", "2", "--log-every", "2",
            "--warmup", "2"] + list(extra)


def test_bad_sets(tmp, good):
    cases = {
        "missing image": (lambda d, f: os.remove(os.path.join(f, "003.pgm")),
                          ["images[3] (003.pgm)", "is missing"]),
        "box outside": (lambda d, f: d["annotations"][5].update(bbox=[60, 10, 10, 10]),
                        ["annotations[5] (id 6, image 2)", "outside the 64x48 image"]),
        "unknown class": (lambda d, f: d["categories"].append({"id": 7, "name": "cup"}),
                          ["categories[2] (id 7, 'cup')", "unknown class"]),
        "wrong size": (lambda d, f: d["images"][1].update(width=320),
                       ["images[1] (001.pgm)", "is not the model input 64x48"]),
    }
    for name, (edit, needles) in cases.items():
        folder = os.path.join(tmp, "bad_" + name.replace(" ", "_"))
        bad_copy(good, folder, edit)
        out = os.path.join(tmp, "run_" + name.replace(" ", "_"))
        r = run(train_args(folder, out))
        check(r.returncode == 2, "%s: exit 2 (got %d)" % (name, r.returncode))
        check(all(s in r.stderr for s in needles), "%s: message names %s" % (name, needles))
        check(not os.path.exists(os.path.join(out, "ckpt")), "%s: nothing trained" % name)
    r = run(train_args(good, os.path.join(tmp, "x"), extra=["--class-map", "bottle"]))
    check(r.returncode == 2 and "SRC=DST" in r.stderr, "bad --class-map refused")


def test_train_resume(tmp, good):
    out = os.path.join(tmp, "run")
    r = run(train_args(good, out))
    check(r.returncode == 0, "train 4 steps (rc %d) %s" % (r.returncode, r.stderr[-400:]))
    log = open(os.path.join(out, "train_log.csv")).read().splitlines()
    check(len(log) == 3 and log[0].startswith("step,loss"), "train_log.csv: header + 2 rows")
    losses = [float(row.split(",")[1]) for row in log[1:]]
    check(all(np.isfinite(losses)), "losses finite %s" % losses)
    check(os.path.exists(os.path.join(out, "model.weights.h5")), "weights written")
    # Resume: drop the last checkpoint, the run continues from step 2 and ends at step 4.
    ck = os.path.join(out, "ckpt")
    for f in os.listdir(ck):
        if f.startswith("ckpt-4"):
            os.remove(os.path.join(ck, f))
    with open(os.path.join(ck, "checkpoint"), "w") as f:
        f.write('model_checkpoint_path: "ckpt-2"\nall_model_checkpoint_paths: "ckpt-2"\n')
    r = run(train_args(good, out))
    check(r.returncode == 0 and "at step 2" in r.stdout, "resumed at step 2")
    check("step     4/4" in r.stdout, "resumed run reaches step 4")
    runs = json.load(open(os.path.join(out, "runs.json")))
    check([x["steps_run"] for x in runs] == [4, 2], "runs.json: 4 then 2 steps")
    r = run(train_args(good, out, extra=["--lr", "0.01"]))
    check(r.returncode != 0 and "other settings" in r.stderr, "other settings refused")
    r = run(train_args(good, out, steps=8))
    check(r.returncode != 0 and "only be given before the end of the warm-up" in r.stderr,
          "--steps changed after the warm-up refused")
    return out


def test_new_steps_in_warmup(tmp, good):
    """Stopped at step 2 (the end of the 2-step warm-up), a run may go on with other --steps."""
    out = os.path.join(tmp, "run_steps")
    r = run(train_args(good, out, steps=2))
    r2 = run(train_args(good, out, steps=4))
    check(r.returncode == 0 and r2.returncode == 0 and "--steps 2 -> 4 at step 2" in r2.stdout and
          "step     4/4" in r2.stdout, "--steps 2 -> 4 at the end of the warm-up (rc %d, %d) %s"
          % (r.returncode, r2.returncode, r2.stderr[-300:]))
    cfg = json.load(open(os.path.join(out, "config.json")))["config"]
    check(cfg["steps"] == 4, "config.json says 4 steps")
    # A run stopped at step 2 of 6 gives its weights with --save-weights (no training).
    os.remove(os.path.join(out, "model.weights.h5"))
    r = run(train_args(good, out, steps=6, extra=["--save-weights"]))
    check(r.returncode != 0 and "other settings" in r.stderr, "--save-weights with other settings refused")
    stopped = os.path.join(tmp, "run_stopped")
    shutil.copytree(out, stopped)
    with open(os.path.join(stopped, "ckpt", "checkpoint"), "w") as f:
        f.write('model_checkpoint_path: "ckpt-2"\nall_model_checkpoint_paths: "ckpt-2"\n')
    r = run(train_args(good, stopped, steps=4, extra=["--save-weights"]))
    check(r.returncode == 0 and "weights of step 2 of 4 written" in r.stdout and
          os.path.exists(os.path.join(stopped, "model.weights.h5")),
          "--save-weights: a stopped run's weights (rc %d) %s" % (r.returncode, r.stderr[-300:]))


def test_export(tmp, good, out):
    prefix = os.path.join(tmp, "exported", "m")
    r = run([EXPORT, "--run", out, "--calibration-data", good, "--samples", "8", "-o", prefix])
    check(r.returncode == 0, "export rc %d %s" % (r.returncode, r.stderr[-400:]))
    check(os.path.getsize(prefix + ".tflite") > 1000 and os.path.getsize(prefix + ".bin") > 1000,
          "export wrote .tflite and .bin")
    info = subprocess.run([SCOUT_NN, "info", prefix + ".bin", "--json"], capture_output=True,
                          text=True)
    check(info.returncode == 0 and "tin_can" in info.stdout, "scout-nn info shows the labels")
    det_dir = os.path.join(tmp, "det")
    r = subprocess.run([SCOUT_NN, "run", prefix + ".bin", "--input",
                        os.path.join(good, "000.pgm"), "--out", det_dir], capture_output=True,
                       text=True)
    check(r.returncode == 0, "scout-nn run on the export (rc %d) %s" % (r.returncode, r.stderr))
    dets = json.load(open(os.path.join(det_dir, "detections.json")))
    entries = dets["detections"] if isinstance(dets, dict) else dets
    check(len(entries) > 0 and all(e["label"] in ("bottle", "tin_can") for e in entries),
          "detections carry class names")


def test_ignore_targets():
    """ssd_targets.encode / ssd_loss with ignore regions, on hand-made anchors."""
    sys.path.insert(0, os.path.join(ROOT, "tools", "train"))
    import tensorflow as tf
    import ssd_targets
    import train as trainer
    anchors = np.array([[0.5, 0.5, 0.2, 0.2], [0.1, 0.1, 0.1, 0.1], [0.8, 0.8, 0.1, 0.1],
                        [0.5, 0.52, 0.2, 0.2], [0.12, 0.1, 0.1, 0.1]], np.float32)
    # A 0.2-high box (48 px of 240) on anchors 0 and 3, a 0.08-high one (19 px) on anchors 1, 4.
    boxes = tf.constant([[0.4, 0.4, 0.6, 0.6], [0.06, 0.06, 0.14, 0.14]], tf.float32)
    labels = tf.constant([1, 2])
    _, cls, pos, w = ssd_targets.encode(anchors, boxes, labels, 2)
    check(list(pos.numpy()) == [1, 1, 0, 1, 1] and list(w.numpy()) == [1] * 5 and
          list(cls.numpy().argmax(1)) == [1, 2, 0, 1, 2], "no ignore: anchors 0, 3 -> class 1, 1, 4 -> 2")
    for mh, want_pos, want_w in ((20, [1, 0, 0, 1, 0], [1, 0, 1, 1, 0]),
                                 (19, [1, 1, 0, 1, 1], [1] * 5),
                                 (50, [0, 0, 0, 0, 0], [0, 0, 1, 0, 0])):
        ign = trainer.ignore_mask(boxes, labels, 240, mh)
        t_box, cls, pos, w = ssd_targets.encode(anchors, boxes, labels, 2, ign)
        check(list(pos.numpy()) == want_pos and list(w.numpy()) == want_w and
              not np.any(t_box.numpy()[np.asarray(want_pos) == 0]),
              "--min-height %d: positives %s, classification weights %s, no box target off them"
              % (mh, pos.numpy().astype(int).tolist(), w.numpy().astype(int).tolist()))
    ign = trainer.ignore_mask(boxes, tf.constant([1, -2]), 240, 0)
    _, _, pos, w = ssd_targets.encode(anchors, boxes, labels, 2, ign)
    check(list(w.numpy()) == [1, 0, 1, 1, 0] and list(pos.numpy()) == [1, 0, 0, 1, 0],
          "a crowd box (negative label) is an ignore region without --min-height")
    # A tiny box's forced anchor never steals one that a real box matches at IoU >= 0.5.
    tiny = tf.constant([[0.4, 0.4, 0.6, 0.6], [0.49, 0.49, 0.51, 0.51]], tf.float32)
    _, _, pos, w = ssd_targets.encode(anchors, tiny, labels, 2, tf.constant([False, True]))
    check(list(pos.numpy()) == [1, 0, 0, 1, 0] and list(w.numpy()) == [1] * 5,
          "an ignore region inside a real box takes none of its anchors")
    # The loss does not see the ignored anchors: any scores there give the same loss.
    ign = trainer.ignore_mask(boxes, labels, 240, 20)
    t_box, cls, pos, w = (v[None] for v in ssd_targets.encode(anchors, boxes, labels, 2, ign))
    pred_box = tf.zeros([1, 5, 4])
    for mode in ("focal", "hnm"):
        losses = []
        for p_obj in (0.01, 0.99):
            sc = np.full((1, 5, 3), 0.3, np.float32)
            sc[0, [1, 4]] = [1 - p_obj, p_obj, p_obj]
            losses.append(float(ssd_targets.ssd_loss(pred_box, tf.constant(sc), t_box, cls, pos, mode,
                                                     cls_weight=w)[0]))
        check(abs(losses[0] - losses[1]) < 1e-6, "%s loss: the scores of ignored anchors do not "
              "count (%.5f, %.5f)" % (mode, losses[0], losses[1]))


def test_crowd_and_min_height_run(tmp, good):
    """A crowd box stays in the set as an ignore region; with --min-height 47 every box (24 and
    12 px high, at most 40 px after the 0.6 zoom-in) is ignored: the box loss is 0, and the
    folder refuses another --min-height."""
    crowd = os.path.join(tmp, "crowd")
    bad_copy(good, crowd, lambda d, f: d["annotations"][0].update(iscrowd=1))
    sys.path.insert(0, os.path.join(ROOT, "tools", "train"))
    import coco_data
    st = coco_data.CocoSet(crowd, ["bottle", "tin_can"], {}, (H, W)).stats()
    check(st["boxes"] == 23 and st["crowd"] == 1, "crowd box kept as an ignore region: %s" % st)
    out = os.path.join(tmp, "run_mh")
    r = run(train_args(crowd, out, steps=2, extra=["--min-height", "47"]))
    check(r.returncode == 0 and "are ignore regions" in r.stdout,
          "train --min-height 47 (rc %d) %s" % (r.returncode, r.stderr[-400:]))
    log = open(os.path.join(out, "train_log.csv")).read().splitlines() if r.returncode == 0 else []
    box = [float(row.split(",")[3]) for row in log[1:]]
    cls = [float(row.split(",")[2]) for row in log[1:]]
    check(box == [0.0] and cls and cls[0] > 0, "every box ignored: box loss %s, class loss %s" % (box, cls))
    cfg = json.load(open(os.path.join(out, "config.json")))["config"] if r.returncode == 0 else {}
    check(cfg.get("min_height") == 47.0, "config.json records min_height 47")
    r = run(train_args(crowd, out, steps=2, extra=["--min-height", "16"]))
    check(r.returncode != 0 and "min_height 47.0 -> 16.0" in r.stderr, "another --min-height refused")
    r = run(train_args(crowd, out, steps=2, extra=["--min-height", "48"]))
    check(r.returncode == 2 and "--min-height must be in" in r.stderr, "--min-height >= frame height refused")


def test_anchor_sets():
    sys.path.insert(0, os.path.join(ROOT, "tools", "nn"))
    import add_postprocess as ap
    for h, w in ((240, 320), (H, W)):
        grids = ap.default_grids(h, w)
        odapi, objects = ap.anchor_set("odapi", h, w, grids), ap.anchor_set("objects", h, w, grids)
        check(np.array_equal(odapi, ap.ssd_anchors(h, w, grids)) and odapi.shape == objects.shape,
              "%dx%d: odapi is ssd_anchors' default set, objects has as many anchors (%d)" %
              (h, w, len(objects)))
        n0 = grids[0][0] * grids[0][1] * 3
        ratio = objects[:n0, 3] * w / (objects[:n0, 2] * h)
        check(np.all(ratio < 0.8) and not np.allclose(objects[:n0], odapi[:n0]),
              "%dx%d: objects' finest boxes are tall (w/h %.2f-%.2f)" % (h, w, ratio.min(), ratio.max()))
    try:
        ap.anchor_set("ssd", 240, 320, ap.default_grids(240, 320))
        check(False, "unknown anchor set refused")
    except ValueError as e:
        check("unknown anchor set" in str(e), "unknown anchor set refused: %s" % e)


def test_objects_anchors(tmp, good):
    out = os.path.join(tmp, "run_obj")
    r = run(train_args(good, out, steps=2, extra=["--anchors", "objects"]))
    check(r.returncode == 0, "train --anchors objects (rc %d) %s" % (r.returncode, r.stderr[-400:]))
    cfg = json.load(open(os.path.join(out, "config.json")))["config"] if r.returncode == 0 else {}
    check(cfg.get("anchors") == "objects", "config.json records the anchor set")
    prefix = os.path.join(tmp, "exported_obj", "m")
    r = run([EXPORT, "--run", out, "--calibration-data", good, "--samples", "8", "-o", prefix])
    info = json.load(open(prefix + ".export.json")) if r.returncode == 0 else {}
    check(r.returncode == 0 and info.get("anchors") == "objects",
          "export embeds the objects set (rc %d) %s" % (r.returncode, r.stderr[-300:]))
    for name, want in (("objects", True), ("odapi", False)):
        rep = os.path.join(tmp, "eval_%s.json" % name)
        r = run([EVALUATE, "--data", good, "--tflite", prefix + ".tflite", "--model", prefix + ".bin",
                 "--scout-nn", SCOUT_NN, "--anchors", name, "--score-threshold", "0",
                 "--max-detections", "10", "--quiet", "--out", rep])
        g = json.load(open(rep))["agreement"][0] if r.returncode == 0 else {}
        # Equal scores at the top-10 cut may order differently (a random 2-step model has many):
        # the boxes of the detections both keep decide.
        same = g.get("max_box_diff_px", 99) < 0.05 and \
            g.get("common", 0) >= 0.9 * (g.get("common", 0) + g.get("only_a", 0))
        check(r.returncode == 0 and g.get("common", 0) > 0 and same == want,
              "engine vs TFLite decoded with the %s set: %s common, %s / %s apart, box diff %.3g px (%s)" %
              (name, g.get("common"), g.get("only_a"), g.get("only_b"), g.get("max_box_diff_px", -1), "equal" if want else "differ"))


def main():
    tmp = tempfile.mkdtemp(prefix="scout_train_")
    try:
        good = os.path.join(tmp, "good")
        make_set(good, 12, 5)
        test_bad_sets(tmp, good)
        test_ignore_targets()
        test_crowd_and_min_height_run(tmp, good)
        out = test_train_resume(tmp, good)
        test_new_steps_in_warmup(tmp, good)
        test_export(tmp, good, out)
        test_anchor_sets()
        test_objects_anchors(tmp, good)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("train checks: %d passed, %d failed" % (len(passes), len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

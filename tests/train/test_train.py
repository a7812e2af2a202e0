#!/usr/bin/env python3
"""End-to-end checks of tools/train on a small data set made here (48x64 frames, width 0.25):
the data-set check refuses bad sets before training with the file and entry at fault, a run
trains, checkpoints and resumes, refuses another configuration in its folder, and its export
imports into the scout format and runs in scout-nn with class names.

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
    return out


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


def main():
    tmp = tempfile.mkdtemp(prefix="scout_train_")
    try:
        good = os.path.join(tmp, "good")
        make_set(good, 12, 5)
        test_bad_sets(tmp, good)
        out = test_train_resume(tmp, good)
        test_export(tmp, good, out)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("train checks: %d passed, %d failed" % (len(passes), len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

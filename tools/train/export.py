#!/usr/bin/env python3
"""Quantize a trained detector to full int8 and export it: .tflite, then the scout model.

  build/venv/bin/python tools/train/export.py --run build/train/ssd_050 \\
      --calibration-data out/ds_train -o models/ssd_050 [--weights W.weights.h5] [--samples 200]

Post-training quantization: TensorFlow Lite's converter with int8 input and output and a
representative set of frames of the calibration data (the first --samples of a seeded
permutation, preprocessed as the engine does: gray in all three channels, p / 127.5 - 1).
Writes OUT.tflite, OUT.bin (tools/nn/import_tflite.py, with the run's class names as the label
map) and OUT.export.json (what was done). A QAT run (tools/train/qat.py) exports its own
.tflite, which this script can import with --tflite.
"""
import argparse
import json
import os
import subprocess
import sys
import time

os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "nn"))

import numpy as np  # noqa: E402

import coco_data  # noqa: E402


def load_run(run):
    path = os.path.join(run, "config.json")
    try:
        with open(path) as f:
            return json.load(f)["config"]
    except (OSError, ValueError, KeyError) as e:
        sys.exit("export: %s is not a training run folder (%s)" % (run, e))


def calibration_frames(data_path, names, size, samples, seed):
    data = coco_data.CocoSet(data_path, names, {}, tuple(size))
    order = np.random.default_rng(seed).permutation(len(data))[:samples]
    frames = []
    for i in order:
        frames.append(coco_data.read_gray(data.files[int(i)]))
    return np.stack(frames)


def model_input(frames_u8):
    x = frames_u8.astype(np.float32) / 127.5 - 1.0
    return np.repeat(x[..., None], 3, axis=-1)


def convert_ptq(model, frames):
    import tensorflow as tf

    def rep():
        for f in frames:
            yield [model_input(f[None])]

    conv = tf.lite.TFLiteConverter.from_keras_model(model)
    conv.optimizations = [tf.lite.Optimize.DEFAULT]
    conv.representative_dataset = rep
    conv.target_spec.supported_ops = [tf.lite.OpsSet.TFLITE_BUILTINS_INT8]
    conv.inference_input_type = tf.int8
    conv.inference_output_type = tf.int8
    return conv.convert()


def import_to_scout(tflite_path, bin_path, names, anchors="odapi"):
    cmd = [sys.executable, os.path.join(HERE, "..", "nn", "import_tflite.py"), tflite_path,
           "-o", bin_path, "--labels", ",".join(names), "--anchor-set", anchors]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("export: import_tflite failed:\n%s%s" % (r.stdout, r.stderr))
    return r.stdout.strip()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--run", required=True, help="training run folder (config.json)")
    ap.add_argument("--weights", default="", help="weights (default RUN/model.weights.h5)")
    ap.add_argument("--tflite", default="", help="import this int8 .tflite instead of converting")
    ap.add_argument("--calibration-data", default="", help="COCO folder of calibration frames")
    ap.add_argument("--samples", type=int, default=200, help="representative frames")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("-o", "--output", required=True, help="output prefix: OUT.tflite, OUT.bin")
    a = ap.parse_args(argv)
    cfg = load_run(a.run)
    out_dir = os.path.dirname(os.path.abspath(a.output))
    os.makedirs(out_dir, exist_ok=True)
    tfl_path = a.output + ".tflite"
    t0 = time.time()
    info = {"run": a.run, "alpha": cfg["alpha"], "classes": cfg["classes"]}
    if a.tflite:
        if os.path.abspath(a.tflite) != os.path.abspath(tfl_path):
            with open(a.tflite, "rb") as f, open(tfl_path, "wb") as g:
                g.write(f.read())
        info["quantization"] = "given .tflite (%s)" % a.tflite
    else:
        if not a.calibration_data:
            ap.error("--calibration-data is needed for post-training quantization")
        if a.samples < 1:
            ap.error("--samples must be >= 1")
        import build_ssd
        weights = a.weights or os.path.join(a.run, "model.weights.h5")
        if not os.path.exists(weights):
            sys.exit("export: weights %s not found" % weights)
        model = build_ssd.build_model(cfg["alpha"], tuple(cfg["input"]) + (3,),
                                      len(cfg["classes"]), False)
        model.load_weights(weights)
        try:
            frames = calibration_frames(a.calibration_data, cfg["classes"], cfg["input"],
                                        a.samples, a.seed)
        except coco_data.DataError as e:
            sys.exit("export: calibration data rejected:\n%s" % e)
        with open(tfl_path, "wb") as f:
            f.write(convert_ptq(model, frames))
        info.update({"quantization": "post-training full int8", "weights": weights,
                     "calibration": {"data": a.calibration_data, "frames": len(frames),
                                     "seed": a.seed}})
    info["anchors"] = cfg.get("anchors", "odapi")
    info["import"] = import_to_scout(tfl_path, a.output + ".bin", cfg["classes"], info["anchors"])
    info["wall_s"] = round(time.time() - t0, 1)
    with open(a.output + ".export.json", "w") as f:
        json.dump(info, f, indent=1)
    print("export: wrote %s.tflite, %s.bin (%.1f s)" % (a.output, a.output, info["wall_s"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())

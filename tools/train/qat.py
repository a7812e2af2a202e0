#!/usr/bin/env python3
"""Quantization-aware fine-tuning of a trained detector, then export to int8 .tflite.

  build/venv/bin/python tools/train/qat.py --run build/train/ssd_050 --data out/ds_train \\
      --steps 200 -o build/train/ssd_050/qat.tflite [--lr 2e-4] [--batch 16]

The float weights of the run (Keras 3, `RUN/model.weights.h5`) are copied layer by layer into
the same graph built with tf_keras (build_ssd's code, under TF_USE_LEGACY_KERAS), which the
TensorFlow Model Optimization toolkit rewrites for quantization-aware training: batch norm
folded into the convolutions, per-channel int8 fake quantization of the weights and per-tensor
int8 fake quantization of the activations with learnt ranges. It is fine-tuned with the
training loss and augmentation of train.py, then converted to a full-int8 TFLite model whose
ranges are the learnt ones. tools/train/export.py --tflite imports it into the scout format.
"""
import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def dump_weights(run, weights, npz):
    """In a Keras 3 process: the run's weights by layer name, to an .npz file."""
    os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")
    sys.path.insert(0, os.path.join(HERE, "..", "nn"))
    import numpy as np
    import build_ssd
    with open(os.path.join(run, "config.json")) as f:
        cfg = json.load(f)["config"]
    model = build_ssd.build_model(cfg["alpha"], tuple(cfg["input"]) + (3,), len(cfg["classes"]),
                                  False)
    model.load_weights(weights)
    arrays = {}
    for layer in model.layers:
        for k, w in enumerate(layer.get_weights()):
            arrays["%s/%d" % (layer.name, k)] = w
    np.savez(npz, **arrays)


def legacy_model(cfg, npz):
    """build_ssd's graph in tf_keras with the float weights, batch size free."""
    import numpy as np
    import build_ssd
    model = build_ssd.build_model(cfg["alpha"], tuple(cfg["input"]) + (3,), len(cfg["classes"]),
                                  False, batch_size=None)
    data = np.load(npz)
    for layer in model.layers:
        n = len(layer.get_weights())
        if n:
            layer.set_weights([data["%s/%d" % (layer.name, k)] for k in range(n)])
    return model


def fine_tune(tf, qmodel, cfg, a, images, data, anchors):
    import ssd_targets
    import train as trainer
    targs = argparse.Namespace(batch=a.batch, steps=a.steps, seed=a.seed + 1000, size=tuple(cfg["input"]),
                               names=cfg["classes"], lr=a.lr, warmup=max(1, a.steps // 10),
                               min_height=cfg.get("min_height", 0.0))
    opt = tf.keras.optimizers.Adam(learning_rate=a.lr, global_clipnorm=10.0)

    @tf.function
    def step(x, t_box, t_cls, pos, w_cls, lr):
        opt.learning_rate.assign(lr)
        with tf.GradientTape() as tape:
            boxes, scores = qmodel(x, training=True)
            loss, lc, lb = ssd_targets.ssd_loss(boxes, scores, t_box, t_cls, pos, cfg["cls_loss"],
                                                cls_weight=w_cls)
        grads = tape.gradient(loss, qmodel.trainable_variables)
        opt.apply_gradients(zip(grads, qmodel.trainable_variables))
        return tf.stack([loss, lc, lb])

    t0 = time.time()
    k = 0
    for x, t_box, t_cls, pos, w_cls in trainer.make_dataset(tf, images, data, anchors, targs, 0):
        lr = trainer.lr_at(k, targs)
        losses = step(x, t_box, t_cls, pos, w_cls, tf.constant(lr, tf.float32)).numpy()
        k += 1
        if k % 10 == 0 or k == a.steps:
            print("qat: step %d/%d loss %.4f (cls %.4f box %.4f) lr %.2e %.1f img/s" %
                  (k, a.steps, losses[0], losses[1], losses[2], lr,
                   k * a.batch / (time.time() - t0)), flush=True)
    return time.time() - t0


def convert(tf, qmodel, cfg):
    import numpy as np
    h, w = cfg["input"]
    inp = tf.keras.Input(shape=(h, w, 3), batch_size=1, name="image")
    fixed = tf.keras.Model(inp, qmodel(inp))
    conv = tf.lite.TFLiteConverter.from_keras_model(fixed)
    conv.optimizations = [tf.lite.Optimize.DEFAULT]
    rng = np.random.default_rng(0)

    def rep():
        for _ in range(4):
            yield [rng.uniform(-1, 1, (1, h, w, 3)).astype("float32")]

    conv.representative_dataset = rep
    conv.target_spec.supported_ops = [tf.lite.OpsSet.TFLITE_BUILTINS_INT8]
    conv.inference_input_type = tf.int8
    conv.inference_output_type = tf.int8
    return conv.convert()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--run", required=True)
    ap.add_argument("--data", required=True, help="COCO training data")
    ap.add_argument("--weights", default="")
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--batch", type=int, default=16)
    ap.add_argument("--lr", type=float, default=2e-4)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("-o", "--output", required=True, help="output .tflite")
    ap.add_argument("--dump-npz", default="", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    weights = a.weights or os.path.join(a.run, "model.weights.h5")
    if a.dump_npz:
        dump_weights(a.run, weights, a.dump_npz)
        return 0
    if a.steps < 1:
        ap.error("--steps must be >= 1")
    npz = a.output + ".float.npz"
    r = subprocess.run([sys.executable, os.path.abspath(__file__), "--run", a.run, "--data", a.data,
                        "--weights", weights, "-o", a.output, "--dump-npz", npz])
    if r.returncode != 0:
        sys.exit("qat: cannot read the float weights %s" % weights)
    os.environ["TF_USE_LEGACY_KERAS"] = "1"
    os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")
    sys.path.insert(0, HERE)
    sys.path.insert(0, os.path.join(HERE, "..", "nn"))
    import tensorflow as tf
    import tensorflow_model_optimization as tfmot
    import coco_data
    import ssd_targets
    with open(os.path.join(a.run, "config.json")) as f:
        cfg = json.load(f)["config"]
    data = coco_data.CocoSet(a.data, cfg["classes"], {}, tuple(cfg["input"]))
    images = data.load_images()
    model = legacy_model(cfg, npz)
    qmodel = tfmot.quantization.keras.quantize_model(model)
    anchors = ssd_targets.anchors_for(model, *cfg["input"], cfg.get("anchors", "odapi"))
    wall = fine_tune(tf, qmodel, cfg, a, images, data, anchors)
    with open(a.output, "wb") as f:
        f.write(convert(tf, qmodel, cfg))
    os.remove(npz)
    with open(a.output + ".json", "w") as f:
        json.dump({"run": a.run, "steps": a.steps, "batch": a.batch, "lr": a.lr,
                   "wall_s": round(wall, 1), "data": data.path}, f, indent=1)
    print("qat: wrote %s (%d steps, %.0f s)" % (a.output, a.steps, wall))
    return 0


if __name__ == "__main__":
    sys.exit(main())

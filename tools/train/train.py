#!/usr/bin/env python3
"""Train the SSD-MobileNetV2 detector of tools/nn/build_ssd.py on a COCO-format data set.

  build/venv/bin/python tools/train/train.py --data out/ds_train --alpha 0.5 --steps 1500 \\
      --out build/train/ssd_050 [--batch 16] [--lr 2e-3] [--cls-loss focal|hnm]

The graph is build_ssd's own (same layers, names and anchors), built with a free batch size;
the weights it writes (`OUT/model.weights.h5`) load into build_ssd's batch-1 graph for
conversion (tools/train/export.py). The run resumes from `OUT/ckpt` when it exists (same
configuration required), saves a checkpoint every --ckpt-every steps and on SIGINT / SIGTERM,
and prints loss, learning rate, throughput and the time left every --log-every steps (also
`OUT/train_log.csv`).

Batch norm: statistics are learnt for the first --freeze-bn fraction of the steps, then frozen
(the layers act with their moving averages and only gamma / beta learn), which halves the step
time on a CPU; the converter folds them either way.
"""
import argparse
import csv
import json
import math
import os
import signal
import sys
import time

os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "nn"))

import numpy as np  # noqa: E402

import coco_data  # noqa: E402

CONFIG_KEYS = ("alpha", "classes", "batch", "steps", "lr", "warmup", "cls_loss", "seed",
               "freeze_bn", "weight_decay", "input")


def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", required=True, help="COCO data set folder or annotations.json")
    ap.add_argument("--out", required=True, help="run folder (checkpoints, log, weights)")
    ap.add_argument("--alpha", type=float, default=0.5, help="width multiplier (1.0, 0.75, 0.5)")
    ap.add_argument("--input", default="240x320", help="HxW of the frames (default 240x320)")
    ap.add_argument("--classes", default="bottle,tin_can", help="model classes, in id order")
    ap.add_argument("--class-map", default="", help="SRC=DST renames of data set category names")
    ap.add_argument("--steps", type=int, default=1500)
    ap.add_argument("--batch", type=int, default=16)
    ap.add_argument("--lr", type=float, default=2e-3, help="peak learning rate (AdamW)")
    ap.add_argument("--warmup", type=int, default=100, help="linear warm-up steps")
    ap.add_argument("--weight-decay", type=float, default=4e-5)
    ap.add_argument("--cls-loss", choices=("focal", "hnm"), default="focal",
                    help="sigmoid focal loss, or cross-entropy with 3:1 hard-negative mining")
    ap.add_argument("--freeze-bn", type=float, default=0.5,
                    help="fraction of the steps with batch-norm statistics learnt (1 = always)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--init", default="", help="start from these weights (.weights.h5)")
    ap.add_argument("--ckpt-every", type=int, default=100)
    ap.add_argument("--log-every", type=int, default=10)
    ap.add_argument("--check-only", action="store_true", help="validate the data set and stop")
    a = ap.parse_args(argv)
    try:
        a.size = tuple(int(v) for v in a.input.lower().split("x"))
        if len(a.size) != 2 or min(a.size) < 16:
            raise ValueError
    except ValueError:
        ap.error("--input must be HxW, e.g. 240x320")
    if a.steps < 1 or a.batch < 1 or a.lr <= 0 or not 0 < a.alpha <= 1.5:
        ap.error("--steps, --batch, --lr and --alpha must be positive (alpha at most 1.5)")
    if not 0.0 <= a.freeze_bn <= 1.0:
        ap.error("--freeze-bn must be in [0, 1]")
    try:
        a.names, a.renames = coco_data.parse_class_map(a.classes, a.class_map)
    except ValueError as e:
        ap.error(str(e))
    return a


def run_config(a):
    return {"alpha": a.alpha, "classes": a.names, "batch": a.batch, "steps": a.steps,
            "lr": a.lr, "warmup": a.warmup, "cls_loss": a.cls_loss, "seed": a.seed,
            "freeze_bn": a.freeze_bn, "weight_decay": a.weight_decay, "input": list(a.size)}


def check_resume(a, cfg):
    """The run folder's config.json must be this run's (a resumed run continues the same run)."""
    path = os.path.join(a.out, "config.json")
    if os.path.exists(path):
        with open(path) as f:
            old = json.load(f)
        diff = [k for k in CONFIG_KEYS if old.get("config", {}).get(k) != cfg[k]]
        if diff:
            sys.exit("train: %s holds a run with other settings (%s); use another --out" %
                     (a.out, ", ".join("%s %s -> %s" % (k, old["config"].get(k), cfg[k])
                                       for k in diff)))


def lr_at(step, a):
    """Linear warm-up, then cosine decay to 1 % of the peak."""
    if step < a.warmup:
        return a.lr * (step + 1) / a.warmup
    t = (step - a.warmup) / max(1, a.steps - a.warmup)
    return a.lr * (0.01 + 0.99 * 0.5 * (1.0 + math.cos(math.pi * min(t, 1.0))))


def sample_order(n, a):
    """Sample index of every (step, slot): a fresh permutation per epoch, from the seed."""
    per_epoch = []
    total = a.steps * a.batch
    epoch = 0
    while sum(len(p) for p in per_epoch) < total:
        per_epoch.append(np.random.default_rng((a.seed, epoch)).permutation(n))
        epoch += 1
    return np.concatenate(per_epoch)[:total]


def make_dataset(tf, images, data, anchors, a, start_step):
    import augment
    import ssd_targets
    order = sample_order(len(images), a)
    pad = ssd_targets.MAX_BOXES

    def gen():
        for k in range(start_step * a.batch, len(order)):
            i = int(order[k])
            b = data.boxes[i][:pad]
            boxes = np.zeros((pad, 4), np.float32)
            labels = np.zeros((pad,), np.int32)
            boxes[:len(b)] = b[:, :4]
            labels[:len(b)] = b[:, 4].astype(np.int32)
            yield images[i], boxes, labels, np.int32(len(b)), np.asarray([a.seed, k], np.int64)

    sig = (tf.TensorSpec(a.size, tf.uint8), tf.TensorSpec((pad, 4), tf.float32),
           tf.TensorSpec((pad,), tf.int32), tf.TensorSpec((), tf.int32),
           tf.TensorSpec((2,), tf.int64))
    anchors_t = tf.constant(anchors)

    def prepare(img, boxes, labels, n, seed):
        img, boxes, labels = augment.augment(img, boxes[:n], labels[:n], seed)
        t_box, t_cls, pos = ssd_targets.encode(anchors_t, boxes, labels, len(a.names))
        return augment.to_model_input(img), t_box, t_cls, pos

    ds = tf.data.Dataset.from_generator(gen, output_signature=sig)
    ds = ds.map(prepare, num_parallel_calls=1, deterministic=True)
    return ds.batch(a.batch, drop_remainder=True).prefetch(2)


class Progress:
    """One line per --log-every steps, and the same figures in OUT/train_log.csv."""

    def __init__(self, a, start_step):
        self.a = a
        self.t0 = time.time()
        self.start = start_step
        path = os.path.join(a.out, "train_log.csv")
        new = not os.path.exists(path) or start_step == 0
        self.f = open(path, "w" if new else "a", newline="")
        self.w = csv.writer(self.f)
        if new:
            self.w.writerow(["step", "loss", "cls", "box", "lr", "img_per_s", "elapsed_s"])
        self.acc = np.zeros(3)
        self.n = 0
        self.tl = time.time()

    def add(self, step, losses, lr):
        self.acc += losses
        self.n += 1
        if (step + 1) % self.a.log_every and step + 1 != self.a.steps:
            return
        now = time.time()
        rate = self.n * self.a.batch / max(now - self.tl, 1e-9)
        done = step + 1 - self.start
        eta = (now - self.t0) / done * (self.a.steps - step - 1)
        m = self.acc / self.n
        print("step %5d/%d  ep %.2f  loss %.4f (cls %.4f box %.4f)  lr %.2e  %.1f img/s  "
              "elapsed %s  left %s" % (step + 1, self.a.steps, (step + 1) * self.a.batch / self.n_images,
                                       m[0], m[1], m[2], lr, rate, hms(now - self.t0), hms(eta)),
              flush=True)
        self.w.writerow([step + 1, "%.5f" % m[0], "%.5f" % m[1], "%.5f" % m[2], "%.3e" % lr,
                         "%.2f" % rate, "%.1f" % (now - self.t0)])
        self.f.flush()
        self.acc[:] = 0
        self.n = 0
        self.tl = now


def hms(s):
    s = int(s)
    return "%d:%02d:%02d" % (s // 3600, s // 60 % 60, s % 60)


def build(tf, a):
    import build_ssd
    from fused_bn import FusedBatchNormalization
    model = build_ssd.build_model(a.alpha, a.size + (3,), len(a.names), False, batch_size=None,
                                  batch_norm=FusedBatchNormalization)
    if a.init:
        model.load_weights(a.init)
    else:
        init_score_bias(model)
    opt = tf.keras.optimizers.AdamW(learning_rate=a.lr, weight_decay=a.weight_decay,
                                    global_clipnorm=10.0)
    return model, opt


def init_score_bias(model, prior=0.01):
    """Class predictors start at the prior of a rare foreground (RetinaNet's initialisation):
    object columns at p = prior and the background column at 1 - prior, so that the first
    steps are not spent unlearning 0.5 everywhere."""
    b0 = math.log(prior / (1.0 - prior))
    for layer in model.layers:
        if layer.name.startswith("cls_") and not layer.name.endswith("reshape"):
            k, b = layer.get_weights()
            cols = model.output[1].shape[-1]
            b = np.full(b.shape, b0, np.float32)
            b[0::cols] = -b0
            layer.set_weights([k, b])


def save_plain_weights(model, a, path):
    """The weights in build_ssd's own batch-1 graph (plain batch-norm layers), copied by layer
    name: the file loads with build_ssd.py --weights, export.py and qat.py."""
    import build_ssd
    plain = build_ssd.build_model(a.alpha, a.size + (3,), len(a.names), False)
    for layer in plain.layers:
        if layer.get_weights():
            layer.set_weights(model.get_layer(layer.name).get_weights())
    plain.save_weights(path)


def make_step(tf, model, opt, a, bn_training):
    import ssd_targets

    @tf.function(reduce_retracing=True)
    def step(x, t_box, t_cls, pos, lr):
        opt.learning_rate.assign(lr)
        with tf.GradientTape() as tape:
            boxes, scores = model(x, training=bn_training)
            loss, lc, lb = ssd_targets.ssd_loss(boxes, scores, t_box, t_cls, pos, a.cls_loss)
        grads = tape.gradient(loss, model.trainable_variables)
        opt.apply_gradients(zip(grads, model.trainable_variables))
        return tf.stack([loss, lc, lb])

    return step


def load(a):
    data = coco_data.CocoSet(a.data, a.names, a.renames, a.size)
    st = data.stats()
    print("train: %s: %d images, %d boxes, %d images without boxes" %
          (data.path, st["images"], st["boxes"], st["images_without_boxes"]), flush=True)
    return data


def finished_run(tf, a):
    """True when the run folder's latest checkpoint is at the last step."""
    latest = tf.train.latest_checkpoint(os.path.join(a.out, "ckpt"))
    if not latest:
        return False
    check_resume(a, run_config(a))
    return int(tf.train.load_variable(latest, "step/.ATTRIBUTES/VARIABLE_VALUE")) >= a.steps


def resave(tf, a):
    """A finished run: its final weights written again (no frames decoded, no training)."""
    model, opt = build(tf, a)
    ckpt = tf.train.Checkpoint(model=model, optimizer=opt, step=tf.Variable(0, dtype=tf.int64))
    latest = tf.train.latest_checkpoint(os.path.join(a.out, "ckpt"))
    ckpt.restore(latest).expect_partial()
    save_plain_weights(model, a, os.path.join(a.out, "model.weights.h5"))
    print("train: the run was complete (%s); weights written again" % latest)
    return 0


def train(a):
    import tensorflow as tf
    import ssd_targets
    data = load(a)
    if a.check_only:
        return 0
    if finished_run(tf, a):
        return resave(tf, a)
    t_load = time.time()
    images = data.load_images(lambda k, n: print("train: decoded %d / %d frames" % (k, n),
                                                 flush=True))
    print("train: frames decoded in %.1f s" % (time.time() - t_load), flush=True)
    os.makedirs(a.out, exist_ok=True)
    cfg = run_config(a)
    check_resume(a, cfg)
    model, opt = build(tf, a)
    anchors = ssd_targets.anchors_for(model, *a.size)
    step_var = tf.Variable(0, dtype=tf.int64, name="step")
    ckpt = tf.train.Checkpoint(model=model, optimizer=opt, step=step_var)
    mgr = tf.train.CheckpointManager(ckpt, os.path.join(a.out, "ckpt"), max_to_keep=2)
    if mgr.latest_checkpoint:
        ckpt.restore(mgr.latest_checkpoint).expect_partial()
        print("train: resumed from %s at step %d" % (mgr.latest_checkpoint, int(step_var)),
              flush=True)
    with open(os.path.join(a.out, "config.json"), "w") as f:
        json.dump({"config": cfg, "data": data.path, "anchors": int(len(anchors))}, f, indent=1)
    start = int(step_var)
    stop = {"now": False}

    def on_signal(signum, frame):
        stop["now"] = True
        print("train: signal %d: saving a checkpoint after this step" % signum, flush=True)

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    freeze_at = int(round(a.freeze_bn * a.steps))
    steps = {True: make_step(tf, model, opt, a, True), False: make_step(tf, model, opt, a, False)}
    prog = Progress(a, start)
    prog.n_images = len(images)
    t_start = time.time()
    k = start
    for x, t_box, t_cls, pos in make_dataset(tf, images, data, anchors, a, start):
        lr = lr_at(k, a)
        losses = steps[k < freeze_at](x, t_box, t_cls, pos, tf.constant(lr, tf.float32)).numpy()
        if not np.all(np.isfinite(losses)):
            mgr.save(checkpoint_number=k)
            sys.exit("train: loss is not finite at step %d (%s); last checkpoint kept" % (k, losses))
        prog.add(k, losses, lr)
        k += 1
        step_var.assign(k)
        if k % a.ckpt_every == 0 or stop["now"] or k == a.steps:
            mgr.save(checkpoint_number=k)
        if stop["now"]:
            print("train: stopped at step %d; run the same command to resume" % k)
            return 130
    wall = time.time() - t_start
    save_plain_weights(model, a, os.path.join(a.out, "model.weights.h5"))
    if k == start:
        print("train: the run was complete at step %d; weights written again" % k)
        return 0
    summary = {"config": cfg, "data": data.path, "images": len(images), "steps_run": k - start,
               "wall_s_this_run": round(wall, 1), "final_step": k}
    hist_path = os.path.join(a.out, "runs.json")
    hist = json.load(open(hist_path)) if os.path.exists(hist_path) else []
    hist.append(summary)
    with open(hist_path, "w") as f:
        json.dump(hist, f, indent=1)
    print("train: wrote %s (%d steps this run, %s)" %
          (os.path.join(a.out, "model.weights.h5"), k - start, hms(wall)), flush=True)
    return 0


def main(argv=None):
    a = parse_args(argv)
    try:
        return train(a)
    except coco_data.DataError as e:
        print("train: data set rejected before training:\n%s" % e, file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())

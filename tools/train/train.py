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
from add_postprocess import ANCHOR_SETS  # noqa: E402

CONFIG_KEYS = ("alpha", "classes", "batch", "steps", "lr", "warmup", "cls_loss", "seed",
               "freeze_bn", "weight_decay", "input", "min_height", "anchors")
CONFIG_DEFAULTS = {"min_height": 0.0, "anchors": "odapi"}  # keys older run folders lack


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
    ap.add_argument("--min-height", type=float, default=0.0, metavar="PX",
                    help="boxes shorter than PX pixels (after augmentation) are ignore regions: "
                         "their anchors get no loss (0 = off; crowd boxes always are)")
    ap.add_argument("--anchors", choices=ANCHOR_SETS, default="odapi",
                    help="anchor set (tools/nn/add_postprocess.py): odapi (the OD API defaults) "
                         "or objects (shaped for bottles and cans; export embeds them)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--init", default="", help="start from these weights (.weights.h5)")
    ap.add_argument("--ckpt-every", type=int, default=100)
    ap.add_argument("--log-every", type=int, default=10)
    ap.add_argument("--frames-cache", default="", metavar="FILE.npy",
                    help="keep the decoded frames in this file (and FILE.json, the list of "
                         "frames it holds) and take them from it when it holds this set's")
    ap.add_argument("--save-weights", action="store_true",
                    help="write OUT/model.weights.h5 from the latest checkpoint of a stopped run "
                         "(the same settings) and stop, without training")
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
    if not 0.0 <= a.min_height < a.size[0]:
        ap.error("--min-height must be in [0, frame height)")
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
            "freeze_bn": a.freeze_bn, "weight_decay": a.weight_decay, "input": list(a.size),
            "min_height": a.min_height, "anchors": a.anchors}


def check_resume(a, cfg, free=()):
    """The run folder's config.json must be this run's (a resumed run continues the same run);
    keys in `free` may differ. Returns the folder's configuration (None for a new folder)."""
    path = os.path.join(a.out, "config.json")
    if os.path.exists(path):
        with open(path) as f:
            old = json.load(f)
        oc = dict(CONFIG_DEFAULTS, **old.get("config", {}))
        diff = [k for k in CONFIG_KEYS if oc.get(k) != cfg[k] and k not in free]
        if diff:
            sys.exit("train: %s holds a run with other settings (%s); use another --out" %
                     (a.out, ", ".join("%s %s -> %s" % (k, oc.get(k), cfg[k])
                                       for k in diff)))
        return oc
    return None


def check_new_steps(a, old, step):
    """--steps may change on resume while the run is still in its warm-up: up to there the
    learning rate and the sample order do not depend on it, so the run is the one a fresh start
    with the new --steps makes (a way to fit a run to the time it has, from the measured step
    time)."""
    if old is None or old["steps"] == a.steps:
        return
    if step > a.warmup or a.steps <= step:
        sys.exit("train: %s holds a run with --steps %d at step %d; --steps %d can only be given "
                 "before the end of the warm-up (%d steps)" % (a.out, old["steps"], step, a.steps,
                                                              a.warmup))
    print("train: --steps %d -> %d at step %d (still in the warm-up)" % (old["steps"], a.steps,
                                                                        step), flush=True)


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
        ignore = ignore_mask(boxes, labels, a.size[0], a.min_height)
        t_box, t_cls, pos, w_cls = ssd_targets.encode(anchors_t, boxes, tf.abs(labels),
                                                      len(a.names), ignore)
        return augment.to_model_input(img), t_box, t_cls, pos, w_cls

    ds = tf.data.Dataset.from_generator(gen, output_signature=sig)
    ds = ds.map(prepare, num_parallel_calls=1, deterministic=True)
    return ds.batch(a.batch, drop_remainder=True).prefetch(2)


def ignore_mask(boxes, labels, image_h, min_height):
    """Ignore regions among the boxes of one (augmented) frame: crowd boxes (negative labels)
    and boxes shorter than min_height pixels (the Caltech "reasonable" / KITTI rule)."""
    import tensorflow as tf
    short = (boxes[:, 2] - boxes[:, 0]) * float(image_h) < min_height
    return tf.logical_or(labels < 0, short)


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
        load_plain_weights(model, a, a.init)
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


def load_plain_weights(model, a, path):
    """--init: weights of build_ssd's plain graph (model.weights.h5 of a run), copied by layer
    name (the training graph's batch-norm layers are of another class, so the file does not
    load into it directly)."""
    import build_ssd
    plain = build_ssd.build_model(a.alpha, a.size + (3,), len(a.names), False)
    try:
        plain.load_weights(path)
    except (ValueError, OSError) as e:
        sys.exit("train: --init %s: %s" % (path, str(e).splitlines()[0]))
    n = 0
    for layer in plain.layers:
        if layer.get_weights():
            model.get_layer(layer.name).set_weights(layer.get_weights())
            n += 1
    print("train: --init: %d layers' weights from %s" % (n, path), flush=True)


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
    def step(x, t_box, t_cls, pos, w_cls, lr):
        opt.learning_rate.assign(lr)
        with tf.GradientTape() as tape:
            boxes, scores = model(x, training=bn_training)
            loss, lc, lb = ssd_targets.ssd_loss(boxes, scores, t_box, t_cls, pos, a.cls_loss,
                                                cls_weight=w_cls)
        grads = tape.gradient(loss, model.trainable_variables)
        opt.apply_gradients(zip(grads, model.trainable_variables))
        return tf.stack([loss, lc, lb])

    return step


def load(a):
    data = coco_data.CocoSet(a.data, a.names, a.renames, a.size)
    st = data.stats()
    print("train: %s: %d images, %d boxes, %d crowd boxes, %d images without boxes" %
          (data.path, st["images"], st["boxes"], st["crowd"], st["images_without_boxes"]),
          flush=True)
    if a.min_height > 0:
        h = np.concatenate([b[b[:, 4] > 0, 2] - b[b[:, 4] > 0, 0] for b in data.boxes]) * a.size[0]
        print("train: --min-height %g: %d of %d boxes (%.1f %%) are ignore regions before "
              "augmentation" % (a.min_height, int((h < a.min_height).sum()), len(h),
                                100.0 * float((h < a.min_height).mean()) if len(h) else 0.0),
              flush=True)
    return data


def load_frames(data, cache):
    """All frames [N, H, W] uint8, from the cache when it lists exactly these files (paths,
    sizes and modification times), else decoded (and written to the cache when one is named)."""
    key = [[f, os.path.getsize(f), int(os.path.getmtime(f))] for f in data.files]
    if cache and os.path.exists(cache) and os.path.exists(cache + ".json"):
        with open(cache + ".json") as f:
            held = json.load(f)
        if held.get("frames") == key and held.get("shape") == [len(key)] + list(data.size):
            print("train: frames from %s" % cache, flush=True)
            return np.load(cache)
    images = data.load_images(lambda k, n: print("train: decoded %d / %d frames" % (k, n),
                                                 flush=True))
    if cache:
        np.save(cache, images)
        with open(cache + ".json", "w") as f:
            json.dump({"shape": list(images.shape), "frames": key}, f)
    return images


def finished_run(tf, a):
    """True when the run folder's latest checkpoint is at the last step."""
    latest = tf.train.latest_checkpoint(os.path.join(a.out, "ckpt"))
    if not latest:
        return False
    old = check_resume(a, run_config(a), free=("steps",))
    if old is not None and old["steps"] != a.steps:
        return False  # train() takes or refuses the new --steps (check_new_steps)
    return int(tf.train.load_variable(latest, "step/.ATTRIBUTES/VARIABLE_VALUE")) >= a.steps


def resave(tf, a, stopped=False):
    """A finished run: its final weights written again (no frames decoded, no training); with
    --save-weights, a stopped run's weights at its latest checkpoint."""
    model, opt = build(tf, a)
    step = tf.Variable(0, dtype=tf.int64)
    ckpt = tf.train.Checkpoint(model=model, optimizer=opt, step=step)
    latest = tf.train.latest_checkpoint(os.path.join(a.out, "ckpt"))
    if not latest:
        sys.exit("train: --save-weights: %s has no checkpoint" % a.out)
    ckpt.restore(latest).expect_partial()
    save_plain_weights(model, a, os.path.join(a.out, "model.weights.h5"))
    if stopped:
        print("train: weights of step %d of %d written (%s)" % (int(step), a.steps, latest))
    else:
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
    if a.save_weights:
        check_resume(a, run_config(a))
        return resave(tf, a, stopped=True)
    os.makedirs(a.out, exist_ok=True)
    cfg = run_config(a)
    old_cfg = check_resume(a, cfg, free=("steps",))
    model, opt = build(tf, a)  # before decoding: a bad --init fails at once
    anchors = ssd_targets.anchors_for(model, *a.size, a.anchors)
    step_var = tf.Variable(0, dtype=tf.int64, name="step")
    ckpt = tf.train.Checkpoint(model=model, optimizer=opt, step=step_var)
    mgr = tf.train.CheckpointManager(ckpt, os.path.join(a.out, "ckpt"), max_to_keep=2)
    if mgr.latest_checkpoint:
        ckpt.restore(mgr.latest_checkpoint).expect_partial()
        print("train: resumed from %s at step %d" % (mgr.latest_checkpoint, int(step_var)),
              flush=True)
    check_new_steps(a, old_cfg, int(step_var))
    t_load = time.time()
    images = load_frames(data, a.frames_cache)
    print("train: frames decoded in %.1f s" % (time.time() - t_load), flush=True)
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
    for x, t_box, t_cls, pos, w_cls in make_dataset(tf, images, data, anchors, a, start):
        lr = lr_at(k, a)
        losses = steps[k < freeze_at](x, t_box, t_cls, pos, w_cls,
                                      tf.constant(lr, tf.float32)).numpy()
        if not np.all(np.isfinite(losses)):
            mgr.save(checkpoint_number=k)
            sys.exit("train: loss is not finite at step %d (%s); last checkpoint kept" % (k, losses))
        prog.add(k, losses, lr)
        k += 1
        step_var.assign(k)
        if k % a.ckpt_every == 0 or stop["now"] or k == a.steps:
            mgr.save(checkpoint_number=k)
        if stop["now"]:
            print("train: stopped at step %d; run the same command to resume" % k, flush=True)
            # The checkpoint is written; leave at once: an interpreter exit waits on the input
            # pipeline's generator thread, which can keep a stopped run alive for minutes.
            sys.stderr.flush()
            os._exit(130)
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

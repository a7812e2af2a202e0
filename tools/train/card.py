#!/usr/bin/env python3
"""Model card of a trained detector, from the files the pipeline wrote.

  python3 tools/train/card.py --run RUN [--run RUN2 ...] --export OUT.export.json \\
      --eval "held-out synthetic=heldout.json" --eval "shifted domain=shifted.json" \\
      --command "the commands that reproduce it" -o models/ssd_050.md

RUN/config.json and RUN/runs.json give the data, steps and wall time of every training session
(several --run: the runs in order, each continuing the one before, and their total time); the
export record the quantization; each tools/eval/evaluate.py report one table row per back-end
(float Keras, TFLite int8, our engine), and a second one under the ignore rule when the report
was made with --min-height.
"""
import argparse
import json
import os
import sys


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        sys.exit("card: cannot read %s: %s" % (path, e))


def pct(v):
    return "-" if v is None or v < 0 else "%.1f" % (100.0 * v)


def hms(s):
    s = int(s)
    return "%d h %02d min" % (s // 3600, s // 60 % 60) if s >= 3600 else "%d min %02d s" % (s // 60, s % 60)


def run_wall(run):
    path = os.path.join(run, "runs.json")
    return sum(r["wall_s_this_run"] for r in load(path)) if os.path.exists(path) else 0.0


def training_section(run, title="## Training"):
    cfg = load(os.path.join(run, "config.json"))
    runs = load(os.path.join(run, "runs.json")) if os.path.exists(os.path.join(run, "runs.json")) else []
    c = cfg["config"]
    wall = sum(r["wall_s_this_run"] for r in runs)
    lines = [title, "",
             "| | |", "|---|---|",
             "| graph | tools/nn/build_ssd.py, width %g, input %dx%dx3 (gray in every channel), %d anchors |"
             % (c["alpha"], c["input"][0], c["input"][1], cfg.get("anchors", 0)),
             "| anchor set | %s (docs/training.md, Anchors) |" % c.get("anchors", "odapi"),
             "| classes | %s |" % ", ".join(c["classes"]),
             "| data | `%s` (%s images) |" % (cfg["data"], runs[-1]["images"] if runs else "?"),
             "| steps | %d x batch %d (%.2f epochs), AdamW peak lr %g, warm-up %d, cosine; weight decay %g |"
             % (c["steps"], c["batch"], c["steps"] * c["batch"] / max(1, runs[-1]["images"] if runs else 1),
                c["lr"], c["warmup"], c["weight_decay"]),
             "| loss | %s classification + Huber box loss (10/10/5/5 coder) |"
             % ("sigmoid focal" if c["cls_loss"] == "focal" else "cross-entropy, 3:1 hard negatives"),
             "| batch norm | statistics learnt for the first %d %% of the steps, then frozen |"
             % round(100 * c["freeze_bn"]),
             "| ignore rule | %s |" % ("boxes under %g px tall (after augmentation) and crowd boxes are ignore "
                                      "regions (--min-height %g)" % (c["min_height"], c["min_height"])
                                      if c.get("min_height") else "crowd boxes only"),
             "| wall time | %s on this machine over %d session(s) (%s) |"
             % (hms(wall), len(runs), ", ".join("%d steps in %s" % (r["steps_run"], hms(r["wall_s_this_run"]))
                                                for r in runs))]
    return lines


def eval_section(evals):
    lines = ["## Accuracy (COCO mAP, tools/eval/evaluate.py)", "",
             "| test set | images | protocol | back-end | AP@[.5:.95] | AP@.5 | AP@.75 | AP@.5 per class | images/s |",
             "|---|---|---|---|---|---|---|---|---|"]
    for name, path in evals:
        r = load(path)
        protocols = [("metrics", "all boxes")]
        if r.get("min_height"):
            protocols = [("metrics_all_boxes", "all boxes"),
                         ("metrics", "h >= %g px (%d of %d ignored)" % (r["min_height"], r["ignored_boxes"],
                                                                     r["ground_truth_boxes"]))]
        for key, proto in protocols:
            for e in r["backends"]:
                m = e[key]
                per = ", ".join("%s %s" % (k, pct(v["ap50"])) for k, v in m["per_class"].items())
                ips = e.get("images_per_s")
                lines.append("| %s | %d | %s | %s | %s | %s | %s | %s | %s |" %
                             (name, r["images"], proto, e["backend"], pct(m["ap"]), pct(m["ap50"]),
                              pct(m["ap75"]), per, "-" if ips is None else "%.1f" % ips))
    return lines


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--run", action="append", required=True,
                    help="a training run folder; several: in order, each continuing the one before")
    ap.add_argument("--export", required=True)
    ap.add_argument("--eval", action="append", default=[], metavar="NAME=FILE")
    ap.add_argument("--title", default="")
    ap.add_argument("--command", action="append", default=[], help="a command that reproduces it")
    ap.add_argument("--note", action="append", default=[])
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args(argv)
    evals = []
    for item in a.eval:
        if "=" not in item:
            ap.error("--eval takes NAME=FILE")
        evals.append(tuple(item.split("=", 1)))
    ex = load(a.export)
    lines = ["# %s" % (a.title or os.path.splitext(os.path.basename(a.output))[0]), ""]
    lines += a.note + ([""] if a.note else [])
    if len(a.run) == 1:
        lines += training_section(a.run[0]) + [""]
    else:
        lines += ["## Training", "", "%d runs, each starting from the weights of the one before; "
                  "%s in all on this machine." % (len(a.run), hms(sum(run_wall(r) for r in a.run))), ""]
        for k, run in enumerate(a.run):
            lines += training_section(run, "### Run %d (`%s`)" % (k + 1, run)) + [""]
    cal = ex.get("calibration", {})
    lines += ["## Quantization", "", "%s%s; `%s`." %
              (ex["quantization"], (" with %d calibration frames of `%s`" % (cal["frames"], cal["data"]))
               if cal else "", ex["import"]), ""]
    lines += eval_section(evals) + [""]
    if a.command:
        lines += ["## Reproduce", "", "```sh"] + a.command + ["```", ""]
    with open(a.output, "w") as f:
        f.write("\n".join(lines))
    print("card: wrote %s" % a.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())

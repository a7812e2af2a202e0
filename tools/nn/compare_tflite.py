#!/usr/bin/env python3
"""Compare every intermediate tensor of our engine with TFLite's reference kernels.

  python3 tools/nn/compare_tflite.py MODEL.tflite [--scout build/host/bin/scout-nn]
          [--inputs 2] [--seed 1] [--path reference|tiled] [--threads 8] [--kernels ref|auto]

The .tflite is imported (tools/nn/import_tflite.py) to a temporary model; for each random int8
input, ai-edge-litert runs the model with BUILTIN_REF kernels and all tensors preserved, and
`scout-nn run --dump-all` runs ours; the output of every layer is compared byte for byte with
the TFLite tensor it stands for. Exit status 0 only when every byte of every layer matches.
"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import import_tflite  # noqa: E402
import scoutmodel as sm  # noqa: E402


def default_scout():
    root = os.path.dirname(os.path.dirname(HERE))
    for preset in ("host-release", "host"):
        p = os.path.join(root, "build", preset, "bin", "scout-nn")
        if os.path.exists(p):
            return p
    return "scout-nn"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("model", help="int8 .tflite")
    ap.add_argument("--scout", default=None, help="scout-nn executable")
    ap.add_argument("--inputs", type=int, default=2, help="random inputs to try")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--path", default="reference", choices=["reference", "tiled"])
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--kernels", default="auto", choices=["ref", "auto"])
    ap.add_argument("--quiet", action="store_true", help="only the summary")
    a = ap.parse_args(argv)
    try:
        from ai_edge_litert.interpreter import Interpreter, OpResolverType
    except ImportError:
        sys.exit("compare_tflite: ai-edge-litert is not installed (tools/nn/requirements-runtime.txt)")
    scout = a.scout or default_scout()
    if not os.path.exists(a.model):
        sys.exit("compare_tflite: %s: no such file" % a.model)

    args = import_tflite.main.__globals__["argparse"].Namespace(
        max_detections=10, score_threshold=1e-8, iou_threshold=0.5, min_scale=0.2, max_scale=0.95,
        aspect_ratios="1,2,0.5,3,1/3", num_layers=6, grids="", no_reduce_lowest=False, box_output=None,
        anchor_set="odapi")
    imp = import_tflite.Importer(a.model, args)
    model = imp.run()
    inverse = {ours: theirs for theirs, ours in imp.ids.items()}
    rng = np.random.default_rng(a.seed)
    interp = Interpreter(model_path=a.model, experimental_op_resolver_type=OpResolverType.BUILTIN_REF,
                         experimental_preserve_all_tensors=True)
    interp.allocate_tensors()
    inp = interp.get_input_details()[0]
    if inp["dtype"] not in (np.int8, np.float32):
        sys.exit("compare_tflite: the model input is %s; compare needs an int8 or float input" % inp["dtype"])
    # A float model is fed floats; our engine gets the int8 tensor TFLite's QUANTIZE made of them.
    q_input = inverse[model.input]
    threads = a.threads
    total_bad = 0
    with tempfile.TemporaryDirectory() as tmp:
        bin_path = os.path.join(tmp, "model.bin")
        with open(bin_path, "wb") as f:
            f.write(sm.serialize(model))
        for k in range(a.inputs):
            if inp["dtype"] == np.int8:
                x = rng.integers(-128, 128, size=inp["shape"], dtype=np.int8)
            else:
                x = rng.uniform(-1, 1, size=inp["shape"]).astype(np.float32)
            interp.set_tensor(inp["index"], x)
            interp.invoke()
            np.save(os.path.join(tmp, "in.npy"), interp.get_tensor(q_input).astype(np.int8))
            out = os.path.join(tmp, "out%d" % k)
            cmd = [scout, "run", bin_path, "--input", os.path.join(tmp, "in.npy"), "--out", out,
                   "--dump-all", "--path", a.path, "--threads", str(threads), "--kernels", a.kernels]
            r = subprocess.run(cmd, capture_output=True, text=True)
            if r.returncode != 0:
                sys.exit("compare_tflite: scout-nn failed (%d): %s" % (r.returncode, r.stderr.strip()))
            same = 0
            ops = {}
            for li, layer in enumerate(model.layers):
                ours = np.load(os.path.join(out, "layers", "layer_%03d.npy" % li))
                theirs = interp.get_tensor(inverse[layer.output])
                opn = sm.OP_NAMES[layer.op]
                ok = ours.tobytes() == theirs.astype(np.int8).tobytes()
                ops.setdefault(opn, [0, 0])[0 if ok else 1] += 1
                if ok:
                    same += 1
                else:
                    d = ours.astype(np.int32).reshape(-1) - theirs.astype(np.int32).reshape(-1)
                    total_bad += 1
                    print("input %d layer %3d %-18s %-40.40s MISMATCH %d of %d bytes, max |diff| %d" %
                          (k, li, opn, layer.name, int(np.count_nonzero(d)), d.size, int(np.abs(d).max())))
            summary = ", ".join("%s %d/%d" % (o, v[0], v[0] + v[1]) for o, v in sorted(ops.items()))
            print("compare_tflite: %s input %d (%s path, %d threads, %s kernels): %d/%d layers identical (%s)" %
                  (os.path.basename(a.model), k, a.path, threads, a.kernels, same, len(model.layers), summary))
    if total_bad:
        print("compare_tflite: FAILED: %d layer outputs differ" % total_bad)
        return 1
    print("compare_tflite: OK: every byte of every layer output matches TFLite BUILTIN_REF")
    return 0


if __name__ == "__main__":
    sys.exit(main())

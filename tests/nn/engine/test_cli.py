#!/usr/bin/env python3
"""Command-line checks of scout-nn and the model tools (ctest nn_cli_tools, needs build/venv).

  test_cli.py SCOUT_NN ROOT

- the importer reproduces the committed models/ssd_tiny.bin byte for byte (deterministic, and
  a regression check of every precomputed parameter), labels bottle,tin_can included; --labels
  sets them, '' leaves them out (the same bytes minus the label blob), bad names are refused;
- scoutmodel reads the labels back; it and the C loader (scout-nn info) agree on seeded
  mutations of a label blob;
- a file that is not a .tflite, a missing file and a model with an unsupported op (named)
  fail with a message;
- model_to_c.py refuses a corrupted model and writes an aligned array for a good one;
- scout-nn: info (text and JSON totals, labels), run on .npy / .pgm inputs writes the documented
  files with the documented shapes, each detection with its label and COCO bbox; wrong sizes, formats, options and models fail with a
  message and a non-zero status (usage for bad arguments);
- a 320x240 PGM frame through ssd_050 given once to the first convolution (grayscale input) and
  as three copies gives identical tensors in every layer, with both kernel sets.
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

failures = 0
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "tools", "nn"))
import scoutmodel as sm  # noqa: E402


def check(cond, what):
    global failures
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures += 1


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def check_detections(d, names, what):
    """Every entry: its class's label and bbox = [x, y, w, h] of box_px clipped to the image."""
    h, w = d["image_h"], d["image_w"]
    ok = len(d["detections"]) > 0
    for e in d["detections"]:
        y0, x0, y1, x1 = e["box_px"]
        cy0, cx0 = min(max(y0, 0), h), min(max(x0, 0), w)
        cy1, cx1 = min(max(y1, 0), h), min(max(x1, 0), w)
        ok = ok and e["label"] == names[e["class"]] and e["bbox"] == [cx0, cy0, cx1 - cx0, cy1 - cy0]
        ok = ok and all(isinstance(v, int) for v in e["bbox"]) and {"score", "anchor", "box"} <= set(e)
    check(ok, "detections.json (%s): label and bbox [x, y, w, h] in every entry" % what)


def labels_checks(py, tools, tiny_tfl, tiny_bin, tmp):
    """--labels on the importer, the labels read back by scoutmodel."""
    imp = os.path.join(tools, "import_tflite.py")
    tiny = open(tiny_bin, "rb").read()
    check(sm.read_labels(tiny) == ["bottle", "tin_can"], "ssd_tiny.bin carries the labels bottle, tin_can")
    out = os.path.join(tmp, "lab.bin")
    r = run([py, imp, tiny_tfl, "-o", out, "--labels", "can,Bottle 2"])
    check(r.returncode == 0 and sm.read_labels(open(out, "rb").read()) == ["can", "Bottle 2"],
          "import --labels can,'Bottle 2': read back")
    r = run([py, imp, tiny_tfl, "-o", out, "--labels", ""])
    plain = open(out, "rb").read() if r.returncode == 0 else b""
    check(r.returncode == 0 and sm.read_labels(plain) is None and sm.label_names(plain) == ["class_1", "class_2"],
          "import --labels '': no labels (class_1, class_2)")
    check(plain and sm.with_labels(plain, ["bottle", "tin_can"]) == tiny,
          "the labelled file is the unlabelled one plus the label blob")
    for arg, want in (("a,b,c", "--labels: 3 labels for 2 classes"), ("a,tab\there", "must be printable ASCII"),
                      ("a," + "x" * 32, "must have 1..31 bytes")):
        r = run([py, imp, tiny_tfl, "-o", out, "--labels", arg])
        check(r.returncode != 0 and want in r.stderr, "import --labels %r refused: %s" % (arg, want))
    # The writer's rules without an import each: an empty name, UTF-8, 31 bytes and a space.
    for names, want in ((["a", ""], "must have 1..31 bytes"), (["a", "caf\u00e9"], "must be printable ASCII")):
        try:
            sm.encode_labels(names, 2)
            got = "accepted"
        except ValueError as e:
            got = str(e)
        check(want in got, "encode_labels %r refused: %s" % (names, want))
    check(sm.encode_labels(["x" * 31, "tin can"], 2) == b"x" * 31 + b"\0tin can\0", "encode_labels: 31 bytes, a space")


def labelled_synthetic_checks(scout, root, tmp):
    """A labelled model made by the Python writer: names with a quote and a backslash reach
    info and detections.json escaped."""
    names = ['a "quoted" can', "back\\slash"]
    syn = sm.with_labels(open(os.path.join(root, "models", "synthetic_ops.bin"), "rb").read(), names)
    path = os.path.join(tmp, "syn_labels.bin")
    open(path, "wb").write(syn)
    check(sm.read_labels(syn) == names, "with_labels: read back")
    r = run([scout, "info", path, "--json"])
    check(r.returncode == 0 and json.loads(r.stdout).get("labels") == names, "info --json: escaped labels")
    shape = sm.read_tensors(syn)[sm.read_header(syn)["input_tensor"]]["shape"]
    npy = os.path.join(tmp, "syn_in.npy")
    np.save(npy, np.random.default_rng(1).integers(-128, 128, size=shape, dtype=np.int8))
    r = run([scout, "run", path, "--input", npy, "--out", os.path.join(tmp, "syn_out")])
    d = json.load(open(os.path.join(tmp, "syn_out", "detections.json"))) if r.returncode == 0 else {"detections": []}
    check(r.returncode == 0, "run on the labelled synthetic model")
    check_detections(d, names, "synthetic, escaped labels")


def label_parity_checks(scout, root, tmp, n=12):
    """Seeded mutations of a label blob (its bytes, size and offset): scoutmodel.read_labels
    accepts exactly what the C loader accepts."""
    base = bytearray(sm.with_labels(open(os.path.join(root, "models", "synthetic_ops.bin"), "rb").read(),
                                    ["bottle", "tin_can"]))
    so = sm.read_header(base)["ssd_off"]
    loff, lsize = sm.read_ssd(base)["labels_off"], sm.read_ssd(base)["labels_size"]
    rng = np.random.default_rng(2024)
    agree, accepted = 0, 0
    for k in range(n):
        b = bytearray(base)
        what = k % 3
        if what == 0:  # a byte of the blob: a NUL, a bound of the printable range, or anything
            b[loff + int(rng.integers(lsize))] = int(rng.choice([0, 0x1F, 0x20, 0x41, 0x7E, 0x7F, 0xC3]))
        elif what == 1:
            struct_size = lsize + int(rng.integers(-8, 3))
            b[so + 120:so + 124] = int(max(struct_size, 0)).to_bytes(4, "little")
        else:
            b[so + 116:so + 120] = int(loff + int(rng.integers(-3, 4)) * 4).to_bytes(4, "little")
        b = sm.fix_crc(b)
        try:
            sm.read_labels(b)
            py_ok = True
        except ValueError:
            py_ok = False
        path = os.path.join(tmp, "mut.bin")
        open(path, "wb").write(b)
        c_ok = run([scout, "info", path]).returncode == 0
        agree += py_ok == c_ok
        accepted += c_ok
    check(agree == n and 0 < accepted < n, "label blob mutations: scoutmodel and the loader agree "
          "(%d of %d, %d accepted)" % (agree, n, accepted))


def main():
    scout, root = sys.argv[1], sys.argv[2]
    py = sys.executable
    tools = os.path.join(root, "tools", "nn")
    tiny_tfl = os.path.join(root, "models", "ssd_tiny.tflite")
    tiny_bin = os.path.join(root, "models", "ssd_tiny.bin")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "tiny.bin")
        r = run([py, os.path.join(tools, "import_tflite.py"), tiny_tfl, "-o", out])
        check(r.returncode == 0, "import_tflite imports ssd_tiny.tflite")
        check(open(out, "rb").read() == open(tiny_bin, "rb").read(), "import is byte-identical to models/ssd_tiny.bin")
        labels_checks(py, tools, tiny_tfl, tiny_bin, tmp)

        junk = os.path.join(tmp, "junk.tflite")
        open(junk, "wb").write(b"\x00" * 64)
        r = run([py, os.path.join(tools, "import_tflite.py"), junk, "-o", os.path.join(tmp, "j.bin")])
        check(r.returncode != 0 and "import_tflite:" in r.stderr, "import of a non-model fails with a message")
        r = run([py, os.path.join(tools, "import_tflite.py"), os.path.join(tmp, "none.tflite"), "-o", out])
        check(r.returncode != 0 and "no such file" in r.stderr, "import of a missing file fails")

        r = run([py, os.path.join(tools, "import_tflite.py"), os.path.join(root, "models", "unsupported_slice.tflite"),
                 "-o", os.path.join(tmp, "u.bin")])
        check(r.returncode != 0 and "unsupported op SLICE" in r.stderr, "an unsupported op is named")

        bad = bytearray(open(tiny_bin, "rb").read())
        bad[-1] ^= 0xFF
        badp = os.path.join(tmp, "bad.bin")
        open(badp, "wb").write(bad)
        r = run([py, os.path.join(tools, "model_to_c.py"), badp, "-o", os.path.join(tmp, "m.c")])
        check(r.returncode != 0 and "CRC32" in r.stderr, "model_to_c refuses a corrupted model")
        r = run([py, os.path.join(tools, "model_to_c.py"), tiny_bin, "-o", os.path.join(tmp, "m.c"), "--name",
                 "m", "--header", os.path.join(tmp, "m.h")])
        src = open(os.path.join(tmp, "m.c")).read() if r.returncode == 0 else ""
        check(r.returncode == 0 and "_Alignas(16) const unsigned char m[450096]" in src, "model_to_c writes the array")

        # scout-nn info
        r = run([scout, "info", tiny_bin, "--json"])
        info = json.loads(r.stdout) if r.returncode == 0 else {}
        check(info.get("num_layers") == 104 and info.get("anchors") == 84, "info --json: layers and anchors")
        check(info.get("params") == sum(l["params"] for l in info.get("layers", [])), "info --json: params total")
        check(info.get("macs") == sum(l["macs"] for l in info.get("layers", [])) > 0, "info --json: macs total")
        check(0 < info.get("l2_peak_bytes", 0) <= 250000 and 0 < info.get("l1_peak_bytes", 0) <= 52736,
              "info --json: memory plan within the budgets")
        check(info.get("labels") == ["bottle", "tin_can"] and info.get("labels_in_file") is True,
              "info --json: the labels")
        r = run([scout, "info", tiny_bin])
        check(r.returncode == 0 and "l2_peak_bytes" in r.stdout and "params" in r.stdout, "info (text)")
        check("\nlabels: bottle, tin_can\n" in r.stdout, "info (text): the labels")
        r = run([scout, "info", os.path.join(root, "models", "synthetic_ops.bin"), "--json"])
        info = json.loads(r.stdout) if r.returncode == 0 else {}
        check(info.get("labels") == ["class_1", "class_2"] and info.get("labels_in_file") is False,
              "info --json on a model without labels: class_1, class_2")

        # scout-nn run on .npy and .pgm
        x = np.random.default_rng(3).integers(-128, 128, size=(1, 48, 64, 3), dtype=np.int8)
        npy = os.path.join(tmp, "in.npy")
        np.save(npy, x)
        o1 = os.path.join(tmp, "o1")
        r = run([scout, "run", tiny_bin, "--input", npy, "--out", o1])
        ok = r.returncode == 0 and all(os.path.exists(os.path.join(o1, f))
                                       for f in ("boxes.npy", "scores.npy", "detections.json"))
        check(ok, "run writes boxes.npy, scores.npy, detections.json")
        if ok:
            b, s = np.load(os.path.join(o1, "boxes.npy")), np.load(os.path.join(o1, "scores.npy"))
            check(b.shape == (1, 84, 4) and s.shape == (1, 84, 3) and b.dtype == np.int8, "output shapes and dtype")
            d = json.load(open(os.path.join(o1, "detections.json")))
            check(1 <= d["count"] <= 10 and len(d["detections"]) == d["count"], "detections.json count")
            check_detections(d, ["bottle", "tin_can"], "ssd_tiny")
        o2 = os.path.join(tmp, "o2")
        np.save(npy, x[0])  # without the batch dimension
        r = run([scout, "run", tiny_bin, "--input", npy, "--out", o2, "--threads", "4", "--kernels", "ref"])
        check(r.returncode == 0 and open(os.path.join(o2, "scores.npy"), "rb").read() ==
              open(os.path.join(o1, "scores.npy"), "rb").read(), "HWC .npy, 4 threads, ref kernels: same scores")
        pgm = os.path.join(tmp, "f.pgm")
        with open(pgm, "wb") as f:
            f.write(b"P5\n# comment\n64 48\n255\n" + bytes(range(256)) * 12)
        r = run([scout, "run", tiny_bin, "--input", pgm, "--out", os.path.join(tmp, "o3")])
        check(r.returncode == 0, "run on a 64x48 PGM frame")
        with open(pgm, "wb") as f:
            f.write(b"P5\n32 48\n255\n" + b"\x00" * (32 * 48))
        r = run([scout, "run", tiny_bin, "--input", pgm, "--out", os.path.join(tmp, "o4")])
        check(r.returncode == 1 and "the model needs 64x48" in r.stderr, "wrong frame size: clear error")
        np.save(npy, x.astype(np.float32))
        r = run([scout, "run", tiny_bin, "--input", npy, "--out", os.path.join(tmp, "o5")])
        check(r.returncode == 1 and "int8" in r.stderr, "float .npy: clear error")
        txt = os.path.join(tmp, "f.txt")
        open(txt, "w").write("x")
        r = run([scout, "run", tiny_bin, "--input", txt, "--out", os.path.join(tmp, "o6")])
        check(r.returncode == 1 and "unknown input format" in r.stderr, "unknown input format: clear error")
        r = run([scout, "run", badp, "--input", npy, "--out", os.path.join(tmp, "o7")])
        check(r.returncode == 1 and "CRC32" in r.stderr, "corrupted model: clear error")
        for args, what in ((["run", tiny_bin], "run without --input/--out"), (["frobnicate"], "unknown command"),
                           (["run", tiny_bin, "--input", npy, "--out", tmp, "--threads", "0"], "--threads 0"),
                           (["run", tiny_bin, "--input", npy, "--out", tmp, "--kernels", "fast"], "--kernels fast"),
                           (["info", tiny_bin, "--l1", "-3"], "--l1 -3"), ([], "no arguments")):
            r = run([scout] + args)
            check(r.returncode == 2 and "usage:" in r.stderr, "bad arguments (%s): usage, exit 2" % what)
        # The grayscale first convolution: a PGM frame given once (the default for frames) and
        # its three copies (--no-gray) give identical bytes in every layer, on both kernel sets;
        # so do the runs with the residual 1x1 CONV_2D + ADD pairs layer by layer (--no-fuse),
        # on one and on three threads.
        s050 = os.path.join(tmp, "s050.bin")
        r = run([py, os.path.join(tools, "import_tflite.py"), os.path.join(root, "models", "ssd_050.tflite"),
                 "-o", s050])
        check(r.returncode == 0, "import_tflite imports ssd_050.tflite")
        frame = np.random.default_rng(5).integers(0, 256, size=(240, 320), dtype=np.uint8)
        gpgm = os.path.join(tmp, "g.pgm")
        with open(gpgm, "wb") as f:
            f.write(b"P5\n320 240\n255\n" + frame.tobytes())
        dumps = {}
        for name, extra in (("gray", []), ("copies", ["--no-gray"]), ("gray_ref", ["--kernels", "ref"]),
                            ("copies_ref", ["--no-gray", "--kernels", "ref"]),
                            ("gray_nofuse", ["--no-fuse"]), ("copies_nofuse", ["--no-gray", "--no-fuse"]),
                            ("gray_ref_nofuse", ["--kernels", "ref", "--no-fuse"]),
                            ("gray_3t", ["--threads", "3"]), ("gray_3t_nofuse", ["--threads", "3", "--no-fuse"])):
            od = os.path.join(tmp, "g_" + name)
            r = run([scout, "run", s050, "--input", gpgm, "--out", od, "--dump-all"] + extra)
            check(r.returncode == 0, "run on a 320x240 PGM frame (%s)" % name)
            files = sorted(os.listdir(os.path.join(od, "layers"))) if r.returncode == 0 else []
            dumps[name] = {f: open(os.path.join(od, "layers", f), "rb").read() for f in files}
            for f in ("boxes.npy", "scores.npy"):
                if r.returncode == 0:
                    dumps[name][f] = open(os.path.join(od, f), "rb").read()
        check(len(dumps["gray"]) == 100, "every layer dumped")
        for name in ("copies", "gray_ref", "copies_ref", "gray_nofuse", "copies_nofuse", "gray_ref_nofuse",
                     "gray_3t", "gray_3t_nofuse"):
            check(dumps[name] == dumps["gray"], "grayscale input and three copies: identical tensors (%s)" % name)
        r = run([scout, "bench", s050, "--gray", "--iters", "1", "--json"])
        check(r.returncode == 0 and json.loads(r.stdout).get("gray") is True, "bench --gray runs the gray layer")
        # bench lists every layer, fused ones marked (a 1x1 CONV_2D head, the ADD after it).
        nl = len(dumps["gray"]) - 2
        for extra, want in (([], True), (["--no-fuse"], False)):
            r = run([scout, "bench", s050, "--iters", "1", "--json"] + extra)
            js = json.loads(r.stdout) if r.returncode == 0 else {"layers": []}
            ly = js["layers"]
            heads = [l["index"] for l in ly if l.get("fused") == "head"]
            ok = (len(ly) == nl and js.get("fuse") is want and all(l.get("fused") in ("none", "head", "tail") for l in ly)
                  and all(ly[i]["op"] == "CONV_2D" and ly[i + 1]["op"] == "ADD" and ly[i + 1]["fused"] == "tail"
                          for i in heads))
            check(ok and (len(heads) > 0) == want, "bench %s: every layer listed, fused pairs marked" % (extra or "fused"))
        r = run([scout, "bench", tiny_bin, "--gray", "--iters", "1"])
        check(r.returncode == 1 and "grayscale input needs" in r.stderr, "bench --gray on a PAD-first model: clear error")
        r = run([scout, "bench", s050, "--gray", "--iters", "1", "--path", "tiled"])
        check(r.returncode == 1 and "reference path" in r.stderr, "bench --gray on the tiled path: clear error")

        r = run([scout, "info", tiny_bin, "--l1", "256"])
        check(r.returncode == 1 and "no tiling fits" in r.stderr, "impossible L1 budget: the layer is named")
        labelled_synthetic_checks(scout, root, tmp)
        label_parity_checks(scout, root, tmp)
    print("%d failed" % failures)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Time our engine, TFLite with XNNPACK (ai-edge-litert) and ONNX Runtime on the same int8
models and the same input, at each thread count, interleaved in one run; print each engine's
best and median latency over the rounds, the ratios to ours and the fraction of this machine's
measured int8 multiply-accumulate peak.

  build/venv/bin/python tools/bench/compare.py MODEL.tflite [MODEL.tflite ...] [--threads 1,2]
          [--rounds 5] [--iters 20] [--scout PATH] [--kernels auto|ref] [--no-onnx]
          [--json OUT.json]

- ours: `scout-nn bench MODEL.bin --threads N` (the .tflite imported by tools/nn/import_tflite.py);
- XNNPACK: ai_edge_litert Interpreter(num_threads=N), the default delegate;
- ONNX Runtime: the .tflite converted by tf2onnx (cached next to the import), N intra-op
  threads and one inter-op thread, sequential execution, all graph optimizations;
- peak: tools/bench/int8_peak.c (AVX2 VPMADDUBSW/VPMADDWD, and AVX-512 VNNI VPDPBUSD where the
  CPU has it; the best is the reference, one core), compiled with the system cc.
A round times every (model, threads, engine) once: two warm-up runs, then --iters timed runs,
the median kept. The engines' order rotates from round to round, so that a slow spell of the
machine falls on each engine in turn. The table gives, per engine, the best of the rounds'
medians and the median of them; the ratios are the peer's latency / ours (above 1.0: we are
faster), from the best medians and from the medians of medians. The CPU model and the load
average (/proc/loadavg, before and after) are printed with the table: on a shared machine
other work only ever slows a run down, so the best medians are the figures to compare.
Needs build/venv with tools/nn/requirements-runtime.txt (+ onnxruntime and tf2onnx for ONNX).
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
WORK = os.path.join(ROOT, "build", "bench")


def median_ms(fn, iters):
    for _ in range(2):
        fn()
    t = []
    for _ in range(iters):
        t0 = time.perf_counter()
        fn()
        t.append((time.perf_counter() - t0) * 1e3)
    return float(np.median(t))


def peak_gmacs():
    exe = os.path.join(WORK, "int8_peak")
    src = os.path.join(HERE, "int8_peak.c")
    if not os.path.exists(exe) or os.path.getmtime(exe) < os.path.getmtime(src):
        subprocess.check_call(["cc", "-O2", "-o", exe, src])
    out = subprocess.check_output([exe, "100000000"], text=True).split()
    return float(out[0]), " ".join(out[1:-1])


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown CPU"


def load_average():
    try:
        with open("/proc/loadavg") as f:
            return " ".join(f.read().split()[:3])
    except OSError:
        return "n/a"


class Scout:
    """Our engine through `scout-nn bench` (a process per measurement; its own warm-ups)."""

    def __init__(self, scout, tflite, kernels):
        stem = os.path.splitext(os.path.basename(tflite))[0]
        self.bin = os.path.join(WORK, stem + ".bin")
        subprocess.check_call([sys.executable, os.path.join(ROOT, "tools", "nn", "import_tflite.py"), tflite,
                               "-o", self.bin], stdout=subprocess.DEVNULL)
        self.scout, self.kernels, self.macs = scout, kernels, None

    def time(self, threads, iters):
        r = subprocess.run([self.scout, "bench", self.bin, "--threads", str(threads), "--iters", str(iters),
                            "--kernels", self.kernels, "--json"], capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit("compare: scout-nn bench failed: %s" % r.stderr.strip())
        d = json.loads(r.stdout)
        self.macs = d["macs"]
        return d["median_ms"]


class Xnnpack:
    def __init__(self, tflite, threads, x_of):
        from ai_edge_litert.interpreter import Interpreter
        self.it = Interpreter(model_path=tflite, num_threads=threads)
        self.it.allocate_tensors()
        self.inp = self.it.get_input_details()[0]
        self.x = x_of(self.inp["shape"])

    def time(self, iters):
        def once():
            self.it.set_tensor(self.inp["index"], self.x)
            self.it.invoke()
        return median_ms(once, iters)


class Onnx:
    def __init__(self, tflite, threads, x_of):
        import onnxruntime as ort
        stem = os.path.splitext(os.path.basename(tflite))[0]
        path = os.path.join(WORK, stem + ".onnx")
        if not os.path.exists(path) or os.path.getmtime(path) < os.path.getmtime(tflite):
            subprocess.check_call([sys.executable, "-m", "tf2onnx.convert", "--tflite", tflite, "--output", path,
                                   "--opset", "17"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        so = ort.SessionOptions()
        so.intra_op_num_threads = threads
        so.inter_op_num_threads = 1
        so.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
        so.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL
        self.sess = ort.InferenceSession(path, so, providers=["CPUExecutionProvider"])
        self.name = self.sess.get_inputs()[0].name
        self.x = x_of(self.sess.get_inputs()[0].shape)

    def time(self, iters):
        return median_ms(lambda: self.sess.run(None, {self.name: self.x}), iters)


def input_of(shape):
    return np.random.default_rng(5).integers(-128, 128, size=tuple(shape), dtype=np.int8)


def make_peers(models, threads, no_onnx):
    """(model, threads) -> {engine name: object with .time(iters)} for the peers available."""
    peers = {}
    onnx_ok = not no_onnx
    for m in models:
        for t in threads:
            p = {"TFLite XNNPACK": Xnnpack(m, t, input_of)}
            if onnx_ok:
                try:
                    p["ONNX Runtime"] = Onnx(m, t, input_of)
                except (ImportError, subprocess.CalledProcessError) as e:
                    print("compare: ONNX Runtime skipped (%s)" % e)
                    onnx_ok = False
            peers[(m, t)] = p
    return peers


def run_rounds(a, ours, peers):
    """times[(model, threads, engine)] = [median of each round]."""
    times = {}
    for r in range(a.rounds):
        for m in a.models:
            for t in a.threads:
                jobs = [("scout", lambda: ours[m].time(t, a.iters))]
                jobs += [(name, lambda p=p: p.time(a.iters)) for name, p in peers[(m, t)].items()]
                k = r % len(jobs)
                for name, fn in jobs[k:] + jobs[:k]:
                    times.setdefault((m, t, name), []).append(fn())
        print("compare: round %d/%d done, load average %s" % (r + 1, a.rounds, load_average()), file=sys.stderr)
    return times


def summarize(a, ours, peers, times, peak):
    rows = []
    for m in a.models:
        for t in a.threads:
            base = times[(m, t, "scout")]
            for name in ["scout"] + list(peers[(m, t)].keys()):
                v = times[(m, t, name)]
                best, med = min(v), float(np.median(v))
                g = ours[m].macs / (best * 1e6)
                rows.append({"model": m, "threads": t, "engine": name, "best_ms": best, "median_ms": med,
                             "rounds": v, "ratio_best": best / min(base),
                             "ratio_median": med / float(np.median(base)), "gmacs": g,
                             "peak_fraction": g / (peak * t), "macs": ours[m].macs})
    return rows


def print_table(rows, peak, peak_desc, loads):
    print("CPU: %s; int8 peak of one core: %.1f GMAC/s (%s)" % (cpu_model(), peak, peak_desc))
    print("load average before: %s, after: %s" % loads)
    print("%-28s %3s %-16s %8s %8s %10s %10s %7s %8s" % ("model", "thr", "engine", "best ms", "med ms",
                                                        "peer/us b", "peer/us m", "GMAC/s", "of peak"))
    for r in rows:
        print("%-28s %3d %-16s %8.2f %8.2f %10.2f %10.2f %7.1f %7.1f%%" % (
            os.path.basename(r["model"]), r["threads"], r["engine"], r["best_ms"], r["median_ms"], r["ratio_best"],
            r["ratio_median"], r["gmacs"], 100 * r["peak_fraction"]))
    print("(peer/us = that engine's latency / ours, from the best medians (b) and the medians of the rounds'"
          " medians (m): above 1.0 means we are faster; 'of peak' is against the one-core peak times the threads)")


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("models", nargs="+")
    ap.add_argument("--threads", default="1", help="comma-separated thread counts (default 1)")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--iters", type=int, default=20)
    ap.add_argument("--scout", default=None, help="scout-nn (default build/host-release/bin/scout-nn)")
    ap.add_argument("--kernels", default="auto", choices=["auto", "ref"])
    ap.add_argument("--no-onnx", action="store_true")
    ap.add_argument("--json", help="also write the results as JSON")
    a = ap.parse_args()
    try:
        a.threads = [int(t) for t in a.threads.split(",")]
    except ValueError:
        sys.exit("compare: --threads wants comma-separated counts, e.g. 1,2")
    if min(a.threads) < 1 or a.rounds < 1 or a.iters < 1:
        sys.exit("compare: --threads, --rounds and --iters must be at least 1")
    return a


def main():
    a = parse_args()
    scout = a.scout or os.path.join(ROOT, "build", "host-release", "bin", "scout-nn")
    if not os.path.exists(scout):
        sys.exit("compare: %s not found (cmake --preset host-release && cmake --build --preset host-release)" % scout)
    for m in a.models:
        if not os.path.exists(m):
            sys.exit("compare: %s: no such file" % m)
    os.makedirs(WORK, exist_ok=True)
    ours = {m: Scout(scout, m, a.kernels) for m in a.models}
    peers = make_peers(a.models, a.threads, a.no_onnx)
    load0 = load_average()
    times = run_rounds(a, ours, peers)
    loads = (load0, load_average())
    peak, peak_desc = peak_gmacs()
    rows = summarize(a, ours, peers, times, peak)
    print_table(rows, peak, peak_desc, loads)
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"cpu": cpu_model(), "load_average": loads, "peak_gmacs": peak, "peak": peak_desc,
                       "rounds": a.rounds, "iters": a.iters, "results": rows}, f, indent=1)


if __name__ == "__main__":
    main()

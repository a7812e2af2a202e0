#!/usr/bin/env python3
"""Per-layer roofline of our engine on this machine: each layer's time (the best of several
`scout-nn bench --json` medians), its multiply-accumulates, GMAC/s and fraction of the one-core
int8 peak that tools/bench/int8_peak.c measures (times the threads), and the bytes it moves at
least once (inputs + int8 weights + int32 bias + output) with the rate and the arithmetic
intensity (MACs per byte), so that the distance to the limit is visible layer by layer.

  build/venv/bin/python tools/bench/roofline.py MODEL.bin [--threads 1] [--runs 5] [--iters 20]
          [--scout PATH] [--min-ms 0.02] [--markdown] [--peak GMACS]

Prints figures; it is not a test. The CPU model and the load average are printed with the table.
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import compare  # noqa: E402  (peak_gmacs, cpu_model, load_average)


def prod(dims):
    n = 1
    for d in dims:
        n *= d
    return n


def bytes_moved(layer):
    """Inputs + output (int8) + weights (int8) and bias (int32, one per output channel)."""
    b = sum(prod(d) for d in layer["inputs"]) + prod(layer["output"])
    if layer["op"] in ("CONV_2D", "DEPTHWISE_CONV_2D"):
        ch = layer["output"][-1]
        b += (layer["params"] - ch) + 4 * ch
    return b


def best_layers(scout, model, threads, runs, iters):
    best = None
    for _ in range(runs):
        out = subprocess.check_output([scout, "bench", model, "--threads", str(threads), "--iters", str(iters),
                                       "--json"], text=True)
        d = json.loads(out)
        ms = [lay["ms"] for lay in d["layers"]]
        best = ms if best is None else [min(a, b) for a, b in zip(best, ms)]
    return best


def rows_of(info, ms, peak, threads, min_ms):
    rows = []
    for lay, t in zip(info["layers"], ms):
        if t < min_ms:
            continue
        mb = bytes_moved(lay)
        g = lay["macs"] / (t * 1e6) if t > 0 else 0.0
        rows.append({"index": lay["index"], "op": lay["op"], "output": "x".join(str(v) for v in lay["output"][1:]),
                     "kernel": lay.get("kernel"), "stride": lay.get("stride"), "ms": t, "mmac": lay["macs"] / 1e6,
                     "gmacs": g, "peak": g / (peak * threads), "kb": mb / 1e3, "gbs": mb / (t * 1e6) if t > 0 else 0.0,
                     "intensity": lay["macs"] / mb if mb else 0.0})
    return rows


def describe(r):
    if r["op"] in ("CONV_2D", "DEPTHWISE_CONV_2D") and r["kernel"]:
        k = "%dx%d" % tuple(r["kernel"])
        s = "" if r["stride"] == [1, 1] else " s%d" % r["stride"][0]
        return ("dw " if r["op"] == "DEPTHWISE_CONV_2D" else "conv ") + k + s
    return r["op"].lower()


def print_rows(rows, markdown):
    head = ("#", "layer", "output", "ms", "MMAC", "GMAC/s", "of peak", "KB moved", "GB/s", "MAC/B")
    if markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        fmt = "| %d | %s | %s | %.3f | %.2f | %.1f | %.1f %% | %.0f | %.2f | %.1f |"
    else:
        print("%4s %-12s %-12s %8s %8s %8s %8s %9s %7s %7s" % head)
        fmt = "%4d %-12s %-12s %8.3f %8.2f %8.1f %7.1f%% %9.0f %7.2f %7.1f"
    for r in rows:
        print(fmt % (r["index"], describe(r), r["output"], r["ms"], r["mmac"], r["gmacs"], 100 * r["peak"], r["kb"],
                     r["gbs"], r["intensity"]))


def best_peak(given):
    """The peak given, else the best of three int8_peak runs (other work only lowers it)."""
    if given is not None:
        return given, "given"
    runs = [compare.peak_gmacs() for _ in range(3)]
    return max(runs, key=lambda r: r[0])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("model")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--iters", type=int, default=20)
    ap.add_argument("--scout", default=os.path.join(ROOT, "build", "host-release", "bin", "scout-nn"))
    ap.add_argument("--min-ms", type=float, default=0.02, help="leave out layers faster than this")
    ap.add_argument("--markdown", action="store_true")
    ap.add_argument("--peak", type=float, default=None,
                    help="one-core int8 peak in GMAC/s (default: the best of 3 int8_peak runs)")
    a = ap.parse_args()
    if not os.path.exists(a.scout) or not os.path.exists(a.model):
        sys.exit("roofline: %s or %s not found" % (a.scout, a.model))
    if a.threads < 1 or a.runs < 1 or a.iters < 1:
        sys.exit("roofline: --threads, --runs and --iters must be at least 1")
    os.makedirs(compare.WORK, exist_ok=True)
    info = json.loads(subprocess.check_output([a.scout, "info", a.model, "--json"], text=True))
    load0 = compare.load_average()
    ms = best_layers(a.scout, a.model, a.threads, a.runs, a.iters)
    peak, desc = best_peak(a.peak)
    print("CPU: %s; int8 peak of one core %.1f GMAC/s (%s); %d thread(s); load average %s / %s" % (
        compare.cpu_model(), peak, desc, a.threads, load0, compare.load_average()))
    print_rows(rows_of(info, ms, peak, a.threads, a.min_ms), a.markdown)
    print("total %.3f ms (sum of the layers' best medians)" % sum(ms))


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Input and report of the GVSOC bench (tools/gap8/gvsoc.sh bench; docs/gvsoc.md). Standard
library only.

  gvsoc_bench.py input --shape 1 48 64 3 --out DIR [--seed 1]
      DIR/input.npy (int8, for the host engine) and DIR/input.bin (the same bytes, raw, for the
      GVSOC image): a deterministic pseudo-random tensor
  gvsoc_bench.py report --log gvsoc.log --host DIR --model NAME --out gvsoc.json [--mhz 160]
      parses the image's console lines (gap8_accel/port/gvsoc/gvsoc_bench.c), compares its
      output tensors with the host engine's DIR/boxes.npy and DIR/scores.npy byte for byte and
      writes gvsoc.json
"""
import argparse
import ast
import json
import os
import struct
import sys


def lcg_bytes(n, seed):
    """n bytes of a 32-bit linear congruential generator (top byte of each state)."""
    x = seed & 0xFFFFFFFF
    out = bytearray(n)
    for i in range(n):
        x = (x * 1103515245 + 12345) & 0xFFFFFFFF
        out[i] = x >> 24
    return bytes(out)


def write_npy(path, data, shape):
    header = "{'descr': '|i1', 'fortran_order': False, 'shape': (%s), }" % "".join(
        "%d, " % d for d in shape)
    pad = 64 - (10 + len(header) + 1) % 64
    header = header + " " * pad + "\n"
    with open(path, "wb") as f:
        f.write(b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode("latin1"))
        f.write(data)


def read_npy_bytes(path):
    """The raw payload of an int8 .npy (v1-v3) and its shape."""
    with open(path, "rb") as f:
        b = f.read()
    if b[:6] != b"\x93NUMPY":
        raise ValueError("%s: not a .npy file" % path)
    if b[6] == 1:
        hlen, start = struct.unpack("<H", b[8:10])[0], 10
    else:
        hlen, start = struct.unpack("<I", b[8:12])[0], 12
    head = ast.literal_eval(b[start:start + hlen].decode("latin1"))
    if head["descr"] not in ("|i1", "<i1"):
        raise ValueError("%s: dtype %s is not int8" % (path, head["descr"]))
    return b[start + hlen:], list(head["shape"])


def cmd_input(a):
    n = 1
    for d in a.shape:
        if d <= 0:
            sys.exit("gvsoc_bench.py: --shape needs positive dims")
        n *= d
    data = lcg_bytes(n, a.seed)
    os.makedirs(a.out, exist_ok=True)
    write_npy(os.path.join(a.out, "input.npy"), data, a.shape)
    with open(os.path.join(a.out, "input.bin"), "wb") as f:
        f.write(data)
    return 0


def parse_log(path):
    """Layers, totals and output tensors from the image's console."""
    layers, total, tensors, errors, done = [], None, {"cores": 0}, [], False
    with open(path, errors="replace") as f:
        for line in f:
            w = line.split()
            if not w:
                continue
            if w[0] == "layer" and len(w) == 8:
                layers.append({
                    "index": int(w[1]), "op": w[2], "macs": int(w[3]), "cycles": int(w[4]),
                    "instructions": int(w[5]), "load_stalls": int(w[6]),
                    "instruction_misses": int(w[7])})
            elif w[0] == "total" and len(w) == 4:
                total = {"macs": int(w[1]), "cycles": int(w[2]), "instructions": int(w[3])}
            elif w[0] == "tensor" and len(w) == 4:
                tensors[w[1]] = bytes.fromhex(w[3])
                if len(tensors[w[1]]) != int(w[2]):
                    errors.append("tensor %s: %d bytes announced, %d printed" %
                                  (w[1], int(w[2]), len(tensors[w[1]])))
            elif w[0] in ("error", "gvsoc:"):
                errors.append(line.strip())
            elif w[0] == "cores" and len(w) == 2:
                tensors["cores"] = int(w[1])
            elif w[0] == "done":
                done = True
    return layers, total, tensors, errors, done


def per_kind(layers):
    kinds = {}
    for l in layers:
        k = kinds.setdefault(l["op"], {"layers": 0, "macs": 0, "cycles": 0})
        k["layers"] += 1
        k["macs"] += l["macs"]
        k["cycles"] += l["cycles"]
    for k in kinds.values():
        k["mac_per_cycle"] = round(k["macs"] / k["cycles"], 4) if k["cycles"] else 0.0
    return kinds


def compare_host(tensors, host_dir):
    """1 when the box and score tensors equal the host engine's, byte for byte; and why not."""
    why = []
    for name, file in (("box", "boxes.npy"), ("score", "scores.npy")):
        host, _ = read_npy_bytes(os.path.join(host_dir, file))
        got = tensors.get(name)
        if got is None:
            why.append("%s: not printed by the image" % name)
        elif got != host:
            diff = sum(1 for x, y in zip(got, host) if x != y) + abs(len(got) - len(host))
            why.append("%s: %d of %d bytes differ" % (name, diff, len(host)))
    return not why, why


def cmd_report(a):
    layers, total, tensors, errors, done = parse_log(a.log)
    if not done or total is None:
        print("gvsoc_bench.py: the image did not finish: %s" % ("; ".join(errors) or
              "no 'done' line in %s" % a.log), file=sys.stderr)
        return 1
    cores = tensors.pop("cores")
    matches, why = compare_host(tensors, a.host)
    hz = a.mhz * 1e6
    rep = {
        "model": a.model,
        "target": "gvsoc ai_deck (GAP8): " + (
            "engine tiled path, tiles on %d cluster cores" % cores if cores else
            "engine reference path on the fabric controller"),
        "cluster_cores": cores,
        "clock_mhz": a.mhz,
        "macs": total["macs"],
        "cycles": total["cycles"],
        "instructions": total["instructions"],
        "mac_per_cycle": round(total["macs"] / total["cycles"], 4),
        "fps": round(hz / total["cycles"], 3),
        "l3_bytes": 0,
        "matches_host": matches,
        "mismatch": why,
        "per_kind": per_kind(layers),
        "layers": layers,
    }
    for l in layers:
        l["mac_per_cycle"] = round(l["macs"] / l["cycles"], 4) if l["cycles"] else 0.0
    with open(a.out, "w") as f:
        json.dump(rep, f, indent=2)
        f.write("\n")
    print("gvsoc: %s: %d MACs in %d cycles: %.3f MAC/cycle, %.2f fps at %g MHz, matches_host %s"
          % (a.model, rep["macs"], rep["cycles"], rep["mac_per_cycle"], rep["fps"], a.mhz,
             "yes" if matches else "NO (" + "; ".join(why) + ")"))
    return 0 if matches else 1


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    i = sub.add_parser("input")
    i.add_argument("--shape", type=int, nargs="+", required=True)
    i.add_argument("--out", required=True)
    i.add_argument("--seed", type=int, default=1)
    r = sub.add_parser("report")
    r.add_argument("--log", required=True)
    r.add_argument("--host", required=True)
    r.add_argument("--model", required=True)
    r.add_argument("--out", required=True)
    r.add_argument("--mhz", type=float, default=160.0)
    a = p.parse_args()
    return cmd_input(a) if a.cmd == "input" else cmd_report(a)


if __name__ == "__main__":
    sys.exit(main())

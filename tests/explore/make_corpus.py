#!/usr/bin/env python3
"""Writes the seed corpus of fuzz_explore_step (tests/explore/corpus/): plausible flights that
take off and explore, with a few faults. Python stdlib only; deterministic."""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def record(ranges, status=0, age=0, x=1.0, y=1.0, z=0.5, yaw=0.0, batt=3.9, dt=20, flags=0):
    b = b""
    for r in ranges:
        b += struct.pack("<HBI", r, status, age)
    b += struct.pack("<7f", x, y, z, yaw, 0.0, 0.0, batt)
    b += struct.pack("<IB", dt & 0xFFFFFFFF, flags)
    assert len(b) == 68
    return b


def flight(policy, n, fault=None):
    out = bytes([policy, 100, policy & 1, 7])
    for i in range(n):
        z = min(0.5, 0.01 * i)
        front = 3000 - 10 * (i % 250)
        kw = {"yaw": (i * 0.5) % 360 - 180}
        if fault == "nan" and i % 50 == 0:
            kw["yaw"] = float("nan")
        if fault == "stale" and i > n // 2:
            kw["age"] = 5000
        if fault == "back" and i % 40 == 0:
            kw["dt"] = -500
        out += record([front, 2000, 600, 1500, 32767], z=z, **kw)
    return out


def main():
    d = os.path.join(HERE, "corpus")
    os.makedirs(d, exist_ok=True)
    seeds = {
        "random": flight(0, 200),
        "wall": flight(1, 200),
        "spiral_nan": flight(2, 200, "nan"),
        "rotate_stale": flight(3, 200, "stale"),
        "random_back": flight(0, 200, "back"),
        "frontier_nan": flight(4, 200, "nan"),
    }
    for name, data in seeds.items():
        with open(os.path.join(d, name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main()

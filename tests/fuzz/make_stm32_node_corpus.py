#!/usr/bin/env python3
"""Writes the seed corpus of fuzz_stm32_node: missions as the simulator sends them to the STM32
node (a START, then ToF, state and clock records step by step), in the record format of
fuzz_stm32_node.cpp, one per policy, one with NaN state estimates and one with GAP8 link bytes
(status and detection frames of make_link_corpus.py) between the steps.
Usage: make_stm32_node_corpus.py [out_dir]"""
import math
import os
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_link_corpus import detections, status  # noqa: E402

MISSION, TOF, STATE, CLOCK, LINK = 0, 1, 2, 3, 4


def record(kind, payload):
    return bytes([kind]) + struct.pack("<H", len(payload)) + payload


def start(policy, speed=0.5, seed=1, mission_s=180.0, period_ms=20):
    return record(MISSION, struct.pack("<BiBfqfi", 1, 1, policy, speed, seed, mission_s, period_ms))


def tof(t, ranges):
    p = struct.pack("<i", t)
    for r in ranges:
        p += struct.pack("<hhi", r, 0, t - 20)
    return record(TOF, p)


def state(t, x, y, z, yaw=0.0, vx=0.0, vy=0.0, battery=4.0):
    return record(STATE, struct.pack("<i7f", t, x, y, z, yaw, vx, vy, battery))


def clock(step, t):
    return record(CLOCK, struct.pack("<qi", step, t))


def mission(policy, steps=60, nan_from=None, link=None):
    data = start(policy)
    for k in range(steps):
        t = 20 * k
        if k % 3 == 0:
            front = 1500 - 10 * k
            data += tof(t, [front, 2000, 800, 900, 2500])
        x = math.nan if nan_from is not None and k >= nan_from else 0.5 + 0.005 * k
        data += state(t, x, 0.5, min(0.5, 0.01 * k))
        if link and k in link:
            data += record(LINK, struct.pack("<i", t) + link[k])
        data += clock(k, t)
    return data


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "corpus",
                                                             "stm32_node")
    os.makedirs(out, exist_ok=True)
    seeds = {f"policy_{p}": mission(p) for p in range(5)}
    seeds["nan_state"] = mission(0, nan_from=30)
    seeds["link"] = mission(4, link={
        10: status(1, 1, 128, 5, 1000, 2000, 1, 2, 3),
        40: detections(3, 2500, [(1, 200, 100, 60, 180, 200), (2, 90, 0, 0, 319, 239)]),
    })
    seeds["quit"] = start(1) + clock(0, 0) + record(MISSION, struct.pack("<B", 2))
    for name, data in sorted(seeds.items()):
        with open(os.path.join(out, name + ".bin"), "wb") as f:
            f.write(data)
    print(f"{len(seeds)} seeds in {out}")


if __name__ == "__main__":
    main()

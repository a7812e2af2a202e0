#!/usr/bin/env python3
"""Writes the seed corpus of fuzz_pil_msg (its three input forms, picked by the first byte):
0 + one raw packet of every PIL message type, as pil_msg.c lays it out (docs/sim.md, "Processor
in the loop"); 1 + serial byte streams (a mission as the simulator's QEMU node sends it, the
firmware's answers, noise between frames); 2 + records of the well-framed messages for the
firmware (a mission per policy with ToF, state, GAP8 link bytes, clocks, a report and a QUIT).
Usage: make_pil_msg_corpus.py [out_dir]"""
import os
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_link_corpus import detections, frame, status  # noqa: E402

STM32, WIFI_HOST, TEST = 1, 3, 0x0E
MISSION, TOF, STATE, CLOCK, LINK, REPORT = 0x10, 0x11, 0x12, 0x13, 0x14, 0x15
HELLO, ACK, SETPOINT, TARGET, LINK_STATS, MAP_STATS, REPORT_END, ERROR = range(0x20, 0x28)


def down(t):
    return t < 0x20


def route(t):
    dst, src = (STM32, WIFI_HOST) if down(t) else (WIFI_HOST, STM32)
    return bytes([dst | (src << 3) | 0x40, TEST])


# Wire data of each type: the type byte, then the fields in pil_msg.c's table order.
def mission(cmd=1, mid=1, policy=0, speed=0.5, seed=1, time_s=180.0, period=20):
    return struct.pack("<BBiBfIfI", MISSION, cmd, mid, policy, speed, seed, time_s, period)


def tof(t, ranges, decoded=1):
    return (struct.pack("<B5H", TOF, *ranges) + bytes([0] * 5) +
            struct.pack("<5iB", *([t - 20] * 5), decoded))


def state(t, x, y, z, yaw=0.0, vx=0.0, vy=0.0, battery=4.0):
    return struct.pack("<Bi7f", STATE, t, x, y, z, yaw, vx, vy, battery)


def clock(step, t):
    return struct.pack("<Bii", CLOCK, step, t)


def link(t, data):
    return struct.pack("<Bi", LINK, t) + data


SAMPLES = {
    "mission": mission(policy=4, mid=-5, seed=0xFFFFFFFF),
    "quit": mission(cmd=2),
    "tof": tof(100, [1500, 2000, 800, 900, 0xFFFF]),
    "state": state(100, 0.5, 0.5, 0.3, 90.0, 0.1, -0.1, 3.9),
    "clock": clock(1, 20),
    "link": link(40, status(1, 1, 128, 5, 1000, 2000, 1, 2, 3)),
    "report": bytes([REPORT]),
    "hello": bytes([HELLO, 1]),
    "ack": struct.pack("<BiB", ACK, 1, 0),
    "setpoint": struct.pack("<Bii4fBBBiI", SETPOINT, 7, 140, 0.3, 0.0, 10.0, 0.5, 3, 2, 1, 1, 2),
    "target": struct.pack("<B4B3f3I", TARGET, 0, 1, 2, 200, 1.5, 2.0, 0.04, 3, 1000, 2500),
    "link_stats": struct.pack("<B14IBI", LINK_STATS, *range(14), 1, 2),
    "map_stats": struct.pack("<B10IBIB", MAP_STATS, *range(10), 1, 123456, 2),
    "report_end": struct.pack("<B6IB", REPORT_END, *range(6), 2),
    "error": struct.pack("<BiB", ERROR, -5, CLOCK),
}


def packet(data, function=TEST, version=0, length=None):
    r = route(data[0])
    src, dst = (r[0] >> 3) & 7, r[0] & 7
    n = len(data) if length is None else length
    return bytes([0, function, version, src, dst, 1, n]) + data


def pil_frame(data):
    return frame(route(data[0]), data)


def flight(policy, steps=40):
    out = [mission(policy=policy)]
    for k in range(steps):
        t = 20 * k
        if k % 3 == 0:
            out.append(tof(t, [1500 - 10 * k, 2000, 800, 900, 2500]))
        out.append(state(t, 0.5 + 0.005 * k, 0.5, min(0.5, 0.01 * k)))
        if k == 10:
            out.append(link(t, status(1, 1, 128, 5, 1000, 2000, 1, 2, 3)))
        if k == 25:
            out.append(link(t, detections(3, 2500, [(1, 200, 100, 60, 180, 200)])))
        out.append(clock(k, t))
    return out + [bytes([REPORT]), mission(cmd=2)]


# Records of form 2: [kind][length][payload], the payload the fields without the type byte
# (kind & 7 is the index of the type in fuzz_pil_msg.c's make_msg; a mission's command byte
# is 0 for START).
KIND = {MISSION: 0, TOF: 1, STATE: 2, CLOCK: 3, LINK: 4, REPORT: 5}


def record(data):
    kind = KIND[data[0]]
    payload = data[1:]
    if data[0] == MISSION:
        payload = bytes([7 if data[1] == 2 else 0]) + payload[1:]
    return bytes([kind, len(payload)]) + payload


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "corpus",
                                                             "pil_msg")
    os.makedirs(out, exist_ok=True)
    seeds = {f"packet_{name}": packet(data) for name, data in SAMPLES.items()}
    seeds["packet_long"] = packet(SAMPLES["link"], length=255)
    seeds["packet_version"] = packet(SAMPLES["clock"], version=1)
    seeds["stream_flight"] = bytes([1]) + b"".join(pil_frame(d) for d in flight(2))
    seeds["stream_answers"] = bytes([1]) + b"".join(
        pil_frame(SAMPLES[n]) for n in ("hello", "ack", "setpoint", "target", "link_stats",
                                        "map_stats", "report_end", "error"))
    seeds["stream_noise"] = bytes([1]) + b"\x00\xff\x13" + pil_frame(mission()) + b"\xff\xff" + \
        pil_frame(clock(0, 0)) + pil_frame(SAMPLES["setpoint"])
    for p in range(5):
        seeds[f"records_policy_{p}"] = bytes([2]) + b"".join(record(d) for d in flight(p))
    for name, data in sorted(seeds.items()):
        with open(os.path.join(out, name + ".bin"), "wb") as f:
            f.write(data)
    print(f"{len(seeds)} seeds in {out}")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Writes the seed corpus of fuzz_target_link (tests/explore/corpus_target_link/): a still drone's
poses, GAP8 heartbeats and detections as UART frames (docs/link_protocol.md), a raw packet and a
raw box, in the fuzzer's record format. Python stdlib only; deterministic."""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def pose(x=1.0, y=1.0, z=0.5, yaw=0.0, front=3000, dt=20):
    return bytes([0, dt]) + struct.pack("<4fHB", x, y, z, yaw, front, 0)


def frame(data):
    body = bytes([0xFF, 2 + len(data), 0x61, 0x05]) + data  # GAP8 -> STM32, last, APP
    x = 0
    for b in body:
        x ^= b
    return body + bytes([x])


def heartbeat(uptime):
    return frame(struct.pack("<BBBBIHIHHH", 2, 0, 1, 128, 10, 160, uptime, 0, 0, 0))


def detections(frame_id, ts, boxes):
    d = struct.pack("<BIIB", 1, frame_id, ts, len(boxes))
    for cls, score, x0, y0, x1, y1 in boxes:
        d += bytes([cls, score]) + (x0 | y0 << 12).to_bytes(3, "little")
        d += (x1 | y1 << 12).to_bytes(3, "little")
    return frame(d)


def chunk(b):
    out = b""
    while b:
        part, b = b[:255], b[255:]
        out += bytes([1, len(part)]) + part
    return out


def main():
    d = os.path.join(HERE, "corpus_target_link")
    os.makedirs(d, exist_ok=True)
    still = b"".join(pose() for _ in range(50))
    det = detections(1, 110, [(1, 200, 150, 100, 170, 160), (2, 90, 60, 130, 80, 150)])
    seeds = {
        "stream": still + chunk(heartbeat(100)) + pose() + chunk(det) + still,
        "split": still + chunk(heartbeat(100) + det[:9]) + chunk(det[9:]) + still,
        "raw": still + bytes([2, 5, 0, 3, 3, 1, 0]) + bytes([3, 1, 200]) +
               struct.pack("<4H", 150, 100, 170, 160) + bytes([10]),
        "turning": b"".join(pose(yaw=3.0 * i - 180.0, x=0.01 * i) for i in range(120)) +
                   chunk(heartbeat(500) + detections(2, 480, [(1, 250, 140, 90, 180, 170)])),
    }
    for name, data in seeds.items():
        with open(os.path.join(d, name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Writes the seed corpus of fuzz_faults: the shipped schedules (faults/*.json, one per kind),
one with every kind at the edges of its ranges, and a few malformed ones, each breaking one rule of the parser (docs/sim.md, "Faults"): not
JSON, a number too large for a double, a wrong type, an unknown kind or field, a missing
parameter, a value out of range, a parameter set that does nothing, overlapping restarts.
Usage: make_faults_corpus.py [out_dir]"""
import glob
import json
import os
import shutil
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def entry(kind, start=5, duration=2, **params):
    return {"kind": kind, "start_s": start, "duration_s": duration, **params}


MALFORMED = {
    "not_json": '{"faults": [',
    "number_overflow": '{"faults": [{"kind": "gust", "start_s": 1e999, "duration_s": 1, '
                       '"force_n": 0.1}]}',
    "top_array": "[]",
    "empty_list": {"faults": []},
    "unknown_top": {"faults": [entry("link_silent")], "extra": 1},
    "unknown_kind": {"faults": [entry("tof_melted", sensor="front")]},
    "unknown_field": {"faults": [entry("gust", force_n=0.1, speed=3)]},
    "missing_param": {"faults": [entry("link_corrupt")]},
    "missing_sensor": {"faults": [entry("tof_stuck")]},
    "sensor_name": {"faults": [entry("tof_dropout", sensor="down")]},
    "valid_status": {"faults": [entry("tof_invalid", sensor="all", status=3)]},
    "fractional_copies": {"faults": [entry("link_duplicate", copies=2.5)]},
    "out_of_range": {"faults": [entry("battery_sag", drop_v=5.0)]},
    "zero_duration": {"faults": [entry("link_flood", duration=0, bytes_per_s=100)]},
    "does_nothing": {"faults": [entry("estimate_jump", dx_m=0, dy_m=0, dyaw_deg=0)]},
    "restart_overlap": {"faults": [entry("stm32_restart", 10, 5), entry("stm32_restart", 12, 1)]},
    "string_number": {"faults": [entry("gust", force_n="0.1")]},
}

# Valid, at the edges of the ranges: every kind once, with its largest or smallest values.
EDGES = {
    "all_kinds": {"description": "one of each, back to back", "faults": [
        entry("tof_stuck", 1, sensor="all", note="n"), entry("tof_dropout", 2, sensor="up"),
        entry("tof_invalid", 3, sensor="left", status=255), entry("estimate_drift", 4, yaw_dps=5),
        entry("estimate_jump", 5, dyaw_deg=-180), entry("link_silent", 6),
        entry("link_corrupt", 7, byte_error_rate=1), entry("link_duplicate", 8, copies=10),
        entry("link_flood", 9, bytes_per_s=1e6), entry("frame_late", 10, delay_ms=0, jitter_ms=60000),
        entry("battery_sag", 11, drop_v=4, ramp_s=3600),
        entry("gust", 12, force_n=1, direction_deg=-360), entry("stm32_restart", 86400, 86400)]},
}


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "corpus", "faults")
    os.makedirs(out, exist_ok=True)
    shipped = sorted(glob.glob(os.path.join(HERE, "..", "..", "faults", "*.json")))
    for path in shipped:
        shutil.copyfile(path, os.path.join(out, os.path.basename(path)))
    docs = {"bad_" + k: v for k, v in MALFORMED.items()}
    docs.update(EDGES)
    for name, doc in sorted(docs.items()):
        text = doc if isinstance(doc, str) else json.dumps(doc)
        with open(os.path.join(out, name + ".json"), "w") as f:
            f.write(text)
    print(f"{len(shipped)} shipped, {len(MALFORMED)} malformed and {len(EDGES)} edge schedules in "
          f"{out}")


if __name__ == "__main__":
    main()

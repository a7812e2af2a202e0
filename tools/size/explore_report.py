#!/usr/bin/env python3
"""Size and stack report of the exploration library (libexplore.a) in an stm32 build.

Usage: explore_report.py STM32_BUILD_DIR [--text-limit B] [--target-text-limit B] [--ram-limit B]
                         [--stack-limit B]

Sizes come from arm-none-eabi-size on libexplore.a (text includes read-only data): the policies
and supervisor against --text-limit, the target map's objects (target_map, target_link) against
--target-text-limit. The stack depth of one explore_step() call, and of each target map entry
the firmware calls (TARGET_ROOTS), is the deepest path through the call graph that GCC writes with
-fcallgraph-info=su (.ci files of libexplore and libscout_common), each function counted with its
-fstack-usage frame. Functions outside those graphs (the C library's memcpy / memset, emitted by
the compiler for struct copies) are counted with a fixed, documented allowance. The graph must be
free of recursion, indirect calls and dynamic frames, or the report fails. Python stdlib only.
"""
import argparse
import glob
import os
import re
import subprocess
import sys

# Frame allowance for C-library leaf routines the compiler may call (newlib-nano memcpy/memset
# push at most a few registers); anything else unknown is an error.
LIBC_ALLOWANCE = {"memcpy": 32, "memset": 32, "memmove": 32}
ROOT = "explore_step"
# The target map: its objects have their own text budget, its entry points the same stack limit.
TARGET_OBJECTS = ("target_map.c", "target_link.c")
TARGET_ROOTS = ("target_link_feed", "target_link_packet", "target_map_push_pose")
# The frontier policy (not in the paper; its grid search) has its own text budget too.
FRONTIER_OBJECTS = ("explore_frontier.c",)

NODE_RE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE_RE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
BYTES_RE = re.compile(r"\\n(\d+) bytes \(([a-z,]+)\)")


def lib_sizes(size_tool, lib):
    out = subprocess.run([size_tool, "-t", lib], check=True, capture_output=True, text=True).stdout
    rows = []
    for line in out.splitlines()[1:]:
        f = line.split()
        if len(f) >= 6 and f[0].isdigit():
            rows.append((int(f[0]), int(f[1]), int(f[2]), " ".join(f[5:])))
    return rows


def load_graph(dirs):
    frames, kinds, edges = {}, {}, {}
    for d in dirs:
        for ci in sorted(glob.glob(os.path.join(d, "**", "*.ci"), recursive=True)):
            with open(ci, encoding="utf-8") as fh:
                for line in fh:
                    m = NODE_RE.search(line)
                    if m:
                        b = BYTES_RE.search(m.group(2))
                        if b:
                            frames[m.group(1)] = int(b.group(1))
                            kinds[m.group(1)] = b.group(2)
                        continue
                    m = EDGE_RE.search(line)
                    if m:
                        edges.setdefault(m.group(1), set()).add(m.group(2))
    return frames, kinds, edges


def deepest(root, frames, kinds, edges, errors):
    """Deepest stack from root (iterative DFS with memo; a cycle is an error)."""
    memo, path_of = {}, {}
    state = {}
    stack = [(root, 0)]
    while stack:
        node, phase = stack.pop()
        if phase == 0:
            if node in memo:
                continue
            if state.get(node) == 1:
                errors.append("recursion through " + node)
                memo[node] = 0
                path_of[node] = [node]
                continue
            state[node] = 1
            stack.append((node, 1))
            for callee in sorted(edges.get(node, ())):
                if callee not in memo and callee in frames:
                    stack.append((callee, 0))
        else:
            state[node] = 2
            if kinds.get(node, "static") != "static":
                errors.append("%s has a %s frame" % (node, kinds[node]))
            best, best_path = 0, []
            for callee in sorted(edges.get(node, ())):
                if callee in frames:
                    d, p = memo.get(callee, 0), path_of.get(callee, [callee])
                elif callee in LIBC_ALLOWANCE:
                    d, p = LIBC_ALLOWANCE[callee], [callee + " (allowance)"]
                elif callee == "__indirect_call":
                    errors.append("indirect call in " + node)
                    continue
                else:
                    errors.append("no stack data for %s (called by %s)" % (callee, node))
                    continue
                if d > best:
                    best, best_path = d, p
            memo[node] = frames[node] + best
            path_of[node] = [node] + best_path
    return memo.get(root, 0), path_of.get(root, [root])


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("build_dir")
    ap.add_argument("--text-limit", type=int, default=12 * 1024)
    ap.add_argument("--target-text-limit", type=int, default=6 * 1024)
    ap.add_argument("--frontier-text-limit", type=int, default=5 * 1024)
    ap.add_argument("--ram-limit", type=int, default=1024)
    ap.add_argument("--stack-limit", type=int, default=512)
    ap.add_argument("--size-tool", default="arm-none-eabi-size")
    return ap.parse_args()


def report_sizes(a, lib):
    """Per-object and total sizes of libexplore.a against the budgets; True when within them."""
    rows = lib_sizes(a.size_tool, lib)
    print("libexplore.a (stm32, MinSizeRel), bytes:")
    print("  %7s %6s %6s  %s" % ("text", "data", "bss", "object"))
    text = data = bss = target = frontier = 0
    for t, d, b, name in rows:
        if name.startswith("(TOTALS)"):
            continue
        text, data, bss = text + t, data + d, bss + b
        target += t if name.startswith(TARGET_OBJECTS) else 0
        frontier += t if name.startswith(FRONTIER_OBJECTS) else 0
        print("  %7d %6d %6d  %s" % (t, d, b, name.split(" ")[0]))
    print("  %7d %6d %6d  total" % (text, data, bss))
    text -= target + frontier
    print("  .text      %6d / %d %s (policies, supervisor)" % (text, a.text_limit, "ok" if text <= a.text_limit else "OVER"))
    print("  .text      %6d / %d %s (target map)" % (target, a.target_text_limit, "ok" if target <= a.target_text_limit else "OVER"))
    print("  .text      %6d / %d %s (frontier policy)" % (frontier, a.frontier_text_limit, "ok" if frontier <= a.frontier_text_limit else "OVER"))
    print("  .data+.bss %6d / %d %s" % (data + bss, a.ram_limit, "ok" if data + bss <= a.ram_limit else "OVER"))
    return (text <= a.text_limit and target <= a.target_text_limit and
            frontier <= a.frontier_text_limit and data + bss <= a.ram_limit)


def report_common(a):
    """Text of the shared-core objects the library calls (informative, no budget)."""
    common = os.path.join(a.build_dir, "lib", "libscout_common.a")
    if os.path.isfile(common):
        used = [r for r in lib_sizes(a.size_tool, common) if re.match(r"(angle|rng|link)\.c", r[3])]
        extra = sum(r[0] for r in used)
        print("  + scout_common objects it calls (angle, rng, link): text %d" % extra)


def report_stack(a, root=ROOT):
    """Deepest stack of one root call against the budget; True when within it, None without a graph."""
    dirs = [os.path.join(a.build_dir, "stm32_host"), os.path.join(a.build_dir, "common")]
    frames, kinds, edges = load_graph(dirs)
    if root not in frames:
        print("explore_report: no call graph for %s (missing -fcallgraph-info=su?)" % root, file=sys.stderr)
        return None
    errors = []
    depth, path = deepest(root, frames, kinds, edges, errors)
    print("stack of one %s call (-fstack-usage frames along the deepest call chain):" % root)
    for n in path:
        name = n.split(":")[-1]
        size = frames.get(n, LIBC_ALLOWANCE.get(n.split(" ")[0], 0))
        print("  %5d  %s" % (size, name))
    print("  %5d  total / %d %s" % (depth, a.stack_limit, "ok" if depth < a.stack_limit else "OVER"))
    for e in errors:
        print("  error: " + e)
    return depth < a.stack_limit and not errors


def main():
    a = parse_args()
    lib = os.path.join(a.build_dir, "lib", "libexplore.a")
    if not os.path.isfile(lib):
        print("explore_report: %s not found (build the stm32 preset first)" % lib, file=sys.stderr)
        return 2
    ok = report_sizes(a, lib)
    report_common(a)
    for root in (ROOT,) + TARGET_ROOTS:
        stack_ok = report_stack(a, root)
        if stack_ok is None:
            return 2
        ok = ok and stack_ok
    print("explore budget: " + ("ok" if ok else "FAILED"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""tools/stack_usage.py - worst-case stack depth of the flight module's entry points.

Why: spec §11.1 bounds the RAM of one guidance instance (state + scratch, 32 KiB); the
stack that init/reset/step use is scratch too, so its worst case must be known, not
guessed. GCC's -fstack-usage -fcallgraph-info=su writes one .ci call graph per object
(every function with its static frame in bytes); this script walks the graph from the
executive's entry points (and the rig link's) and prints the deepest chain.

It fails (exit 1), naming the function, on: a cycle (recursion: flight code has none),
a frame that is dynamic or unbounded, an indirect call (no target in the graph), and a
call to an external function that is not a known library leaf (memcpy/memset/memmove,
charged LIBRARY_LEAF_BYTES each: their frames are not in the .ci files).

Usage: stack_usage.py --target NAME --budget BYTES --csv OUT.csv [--append] CI_FILE...
Stdlib only.
"""
import argparse
import csv
import re
import sys

# Library leaves called by flight code; their frames are not in the .ci files. Charged
# this many bytes each (glibc's aarch64 memset/memcpy/memmove are leaf assembly with no
# frame; newlib-nano's Thumb versions push at most a few registers).
KNOWN_LEAVES = {"memset", "memcpy", "memmove"}
LIBRARY_LEAF_BYTES = 64

# Entry points: (name, regular expression on the demangled label's first line).
ENTRIES = [
    ("init<ArithF32>", r"pinpoint::flight::init\(FlightGuidance<A>&.*\[with A = ArithF32\]"),
    ("init<ArithQ15>", r"pinpoint::flight::init\(FlightGuidance<A>&.*\[with A = ArithQ15\]"),
    ("reset<ArithF32>", r"pinpoint::flight::reset\(FlightGuidance<A>&\) \[with A = ArithF32\]"),
    ("reset<ArithQ15>", r"pinpoint::flight::reset\(FlightGuidance<A>&\) \[with A = ArithQ15\]"),
    ("step<ArithF32>", r"pinpoint::flight::step\(FlightGuidance<A>&.*\[with A = ArithF32\]"),
    ("step<ArithQ15>", r"pinpoint::flight::step\(FlightGuidance<A>&.*\[with A = ArithQ15\]"),
    ("link::decoder_push", r"pinpoint::flight::link::decoder_push\("),
    ("link::encode_frame", r"pinpoint::flight::link::encode_frame\("),
]

NODE_RE = re.compile(r'^node: \{ title: "([^"]+)" label: "([^"]*)"(.*)\}\s*$')
EDGE_RE = re.compile(r'^edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
FRAME_RE = re.compile(r"(\d+) bytes \(([a-z,]+)\)")


class StackError(Exception):
    """A property the flight code must have does not hold (named in the message)."""


def bare(title):
    """The linkage name of a node title ("file.cpp:_Z..." for local/comdat symbols)."""
    i = title.rfind(":")
    return title[i + 1:] if i >= 0 else title


def parse_ci(paths):
    """Nodes {title: (label, bytes or None, qualifier)} and edges {title: [target]}."""
    nodes, edges = {}, {}
    for path in paths:
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                m = NODE_RE.match(line)
                if m:
                    title, label = m.group(1), m.group(2).split("\\n")
                    fr = FRAME_RE.search(m.group(2))
                    frame = (int(fr.group(1)), fr.group(2)) if fr else (None, "external")
                    old = nodes.get(title)
                    if old is None or old[1] is None:
                        nodes[title] = (label[0], frame[0], frame[1])
                    continue
                m = EDGE_RE.match(line)
                if m:
                    edges.setdefault(m.group(1), []).append(m.group(2))
    return nodes, edges


def definitions(nodes):
    """Linkage name -> titles of the nodes defining it (one per object for comdat code)."""
    by_bare = {}
    for title, (_, size, _) in nodes.items():
        if size is not None:
            by_bare.setdefault(bare(title), []).append(title)
    return by_bare


def resolve(target, nodes, by_bare):
    """The defined nodes a call edge may reach; [] for an external function."""
    if target in nodes and nodes[target][1] is not None:
        return [target]
    return by_bare.get(bare(target), [])


def check_frames(nodes):
    """Every defined function must have a static (bounded, fixed) frame."""
    for title, (label, size, qual) in nodes.items():
        if size is not None and qual != "static":
            raise StackError(f"{label}: stack frame is '{qual}' ({size} bytes): not statically bounded")


class Walker:
    """Depth-first walk with memoised worst depths; a node met again on the path is a cycle."""

    def __init__(self, nodes, edges):
        self.nodes, self.edges = nodes, edges
        self.by_bare = definitions(nodes)
        self.memo = {}
        self.path = []

    def external(self, target, caller):
        name = bare(target)
        if name == "__indirect_call" or "indirect" in name:
            raise StackError(f"{self.nodes[caller][0]}: indirect call: its target cannot be resolved")
        if name not in KNOWN_LEAVES:
            raise StackError(f"{self.nodes[caller][0]}: calls external '{name}' (stack unknown; "
                             f"not one of the library leaves {sorted(KNOWN_LEAVES)})")
        return LIBRARY_LEAF_BYTES, [(f"{name} (library leaf, assumed)", LIBRARY_LEAF_BYTES)]

    def worst(self, title):
        """(bytes, chain) of the deepest call chain starting at node `title`."""
        if title in self.memo:
            return self.memo[title]
        if title in self.path:
            cycle = self.path[self.path.index(title):] + [title]
            raise StackError("recursion (call-graph cycle): " + " -> ".join(self.nodes[t][0] for t in cycle))
        self.path.append(title)
        label, size, _ = self.nodes[title]
        best = (0, [])
        try:
            for target in self.edges.get(title, []):
                defs = resolve(target, self.nodes, self.by_bare)
                options = [self.worst(d) for d in defs] if defs else [self.external(target, title)]
                for option in options:
                    best = max(best, option, key=lambda o: o[0])
        finally:
            self.path.pop()
        result = (size + best[0], [(label, size)] + best[1])
        self.memo[title] = result
        return result


def find_entry(nodes, pattern):
    """The node whose label matches `pattern` (the largest frame if several objects define it)."""
    rx = re.compile(pattern)
    hits = [t for t, (label, size, _) in nodes.items() if size is not None and rx.search(label)]
    if not hits:
        raise StackError(f"entry point /{pattern}/ not found in the call graph")
    return max(hits, key=lambda t: nodes[t][1])


def short(label, width=110):
    return label if len(label) <= width else label[:width - 3] + "..."


def report(target, budget, walker, nodes):
    """Prints every entry's worst chain; returns CSV rows and whether all fit the budget."""
    rows, ok = [], True
    for name, pattern in ENTRIES:
        total, chain = walker.worst(find_entry(nodes, pattern))
        verdict = "ok" if total <= budget else "OVER"
        ok = ok and total <= budget
        print(f"  {name}: {total} bytes worst case (budget {budget}: {verdict}), {len(chain)} frames")
        for depth, (label, size) in enumerate(chain):
            print(f"    {'  ' * depth}{size:6d}  {short(label)}")
        rows.append([target, name, total, budget, verdict, len(chain),
                     " > ".join(f"{label} [{size}]" for label, size in chain)])
    return rows, ok


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--target", required=True)
    ap.add_argument("--budget", type=int, required=True)
    ap.add_argument("--csv", required=True)
    ap.add_argument("--append", action="store_true")
    ap.add_argument("ci", nargs="+")
    a = ap.parse_args(argv)
    nodes, edges = parse_ci(a.ci)
    print(f"== stack ({a.target}): {len(nodes)} call-graph nodes from {len(a.ci)} .ci files")
    try:
        check_frames(nodes)
        rows, ok = report(a.target, a.budget, Walker(nodes, edges), nodes)
    except StackError as e:
        print(f"stack_usage: {a.target}: FAIL: {e}", file=sys.stderr)
        return 1
    with open(a.csv, "a" if a.append else "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        if not a.append:
            w.writerow(["target", "entry", "worst_bytes", "budget_bytes", "verdict", "frames", "chain"])
        w.writerows(rows)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

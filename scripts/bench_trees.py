#!/usr/bin/env python3
"""Tick cost of hoi-bt against py_trees 2.6.0 on the same trees, timed in the same run.

    python3 -m venv target/bench-venv && target/bench-venv/bin/pip install py_trees==2.6.0
    cargo build --release
    target/bench-venv/bin/python scripts/bench_trees.py --hoi-bt target/release/hoi-bt trees/bench/*.xml

For each tree file (BehaviorTree.CPP XML using Sequence, Fallback, ReactiveSequence,
ReactiveFallback, Inverter, ForceSuccess, ForceFailure, AlwaysSuccess, AlwaysFailure) it builds
the equivalent py_trees tree (Sequence/Selector with memory=True for the memory nodes,
memory=False for the reactive ones; FailureIsSuccess for ForceSuccess, SuccessIsFailure for
ForceFailure), checks that both visit the same number of nodes per tick, and times both in
`--rounds` interleaved rounds (py_trees, then hoi-bt, per round). It prints one JSON line per tree
with the medians over the rounds and the ratio py_trees / hoi-bt.

`--generate-mixed PATH` writes the seeded 1,000-node mixed tree whose ticks stop early (66 of
1,000 nodes visited); `--generate-visited-mix PATH` writes the seeded 1,000-node mix whose ticks
visit most of it (885 of 1,000).
"""

import argparse
import json
import random
import statistics
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

CONTROLS = ["Sequence", "Fallback", "ReactiveSequence", "ReactiveFallback"]


def generate_mixed(path, nodes=1000, seed=7):
    """A seeded random tree of exactly `nodes` nodes: controls with 2-6 children,
    Inverters, and mostly-succeeding leaves so that most of the tree is visited."""
    rng = random.Random(seed)
    count = [0]

    def make(budget, depth, want_success):
        # budget: how many nodes this subtree must contain (>= 1). Leaves lean towards the
        # result that lets their parent go on (success under sequences, failure under
        # fallbacks), so that ticks visit a good part of the tree.
        count[0] += 1
        if budget == 1 or depth > 12:
            ok = rng.random() < (0.95 if want_success else 0.1)
            return ("AlwaysSuccess" if ok else "AlwaysFailure"), []
        if budget == 2 or rng.random() < 0.08:
            return "Inverter", [make(budget - 1, depth + 1, not want_success)]
        kind = rng.choice(CONTROLS)
        rest = budget - 1
        k = min(rest, rng.randint(2, 6))
        sizes = [1] * k
        for _ in range(rest - k):
            sizes[rng.randrange(k)] += 1
        child_success = kind.endswith("Sequence")
        return kind, [make(s, depth + 1, child_success) for s in sizes]

    write_tree(path, make(nodes, 0, True), f"a seeded ({seed}) mixed tree of {nodes} nodes")


def generate_visited_mix(path, nodes=1000, seed=139, flip=0.005):
    """A seeded random tree of exactly `nodes` nodes of the same kinds as `generate_mixed`,
    where every child wants the result that lets its parent go on (the last child of a control
    the result the control must return), and a leaf gives the other result with probability
    `flip`: a tick visits most of the tree (885 of 1,000 nodes with the defaults)."""
    rng = random.Random(seed)

    def make(budget, depth, want_success):
        if budget == 1 or depth > 12:
            ok = want_success if rng.random() >= flip else not want_success
            return ("AlwaysSuccess" if ok else "AlwaysFailure"), []
        if budget == 2 or rng.random() < 0.08:
            return "Inverter", [make(budget - 1, depth + 1, not want_success)]
        kind = rng.choice(CONTROLS)
        rest = budget - 1
        k = min(rest, rng.randint(2, 6))
        sizes = [1] * k
        for _ in range(rest - k):
            sizes[rng.randrange(k)] += 1
        go_on = kind.endswith("Sequence")
        wants = [go_on] * k
        if want_success != go_on:
            wants[-1] = want_success
        return kind, [make(s, depth + 1, w) for s, w in zip(sizes, wants)]

    write_tree(path, make(nodes, 0, True),
               f"a seeded ({seed}) 1,000-node mix whose ticks visit most of it")


def write_tree(path, tree, what):
    def emit(node, indent):
        tag, kids = node
        pad = "  " * indent
        if not kids:
            return f"{pad}<{tag}/>\n"
        inner = "".join(emit(c, indent + 1) for c in kids)
        return f"{pad}<{tag}>\n{inner}{pad}</{tag}>\n"

    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n')
        f.write(f"<!-- Benchmark: {what}, written by scripts/bench_trees.py. -->\n")
        f.write('<root BTCPP_format="4" main_tree_to_execute="Main">\n')
        f.write('  <BehaviorTree ID="Main">\n')
        f.write(emit(tree, 2))
        f.write("  </BehaviorTree>\n</root>\n")


def to_py_trees(elem):
    import py_trees

    tag = elem.tag
    kids = [to_py_trees(c) for c in elem]
    if tag == "Sequence":
        return py_trees.composites.Sequence(name=tag, memory=True, children=kids)
    if tag == "ReactiveSequence":
        return py_trees.composites.Sequence(name=tag, memory=False, children=kids)
    if tag == "Fallback":
        return py_trees.composites.Selector(name=tag, memory=True, children=kids)
    if tag == "ReactiveFallback":
        return py_trees.composites.Selector(name=tag, memory=False, children=kids)
    if tag == "Inverter":
        return py_trees.decorators.Inverter(name=tag, child=kids[0])
    if tag == "ForceSuccess":
        return py_trees.decorators.FailureIsSuccess(name=tag, child=kids[0])
    if tag == "ForceFailure":
        return py_trees.decorators.SuccessIsFailure(name=tag, child=kids[0])
    if tag == "AlwaysSuccess":
        return py_trees.behaviours.Success(name=tag)
    if tag == "AlwaysFailure":
        return py_trees.behaviours.Failure(name=tag)
    raise SystemExit(f"unsupported node <{tag}> for the py_trees comparison")


def time_py_trees(path, ticks):
    import py_trees

    root_elem = ET.parse(path).getroot().find("BehaviorTree")[0]
    root = to_py_trees(root_elem)
    tree = py_trees.trees.BehaviourTree(root)
    tree.setup()
    visited = sum(1 for _ in root.tick())  # one counted tick
    for _ in range(max(1, ticks // 10)):
        tree.tick()
    start = time.perf_counter()
    for _ in range(ticks):
        tree.tick()
    seconds = time.perf_counter() - start
    return {"visited": visited, "ns_per_tick": seconds * 1e9 / ticks}


def time_hoi_bt(binary, path, ticks):
    out = subprocess.run(
        [binary, "bench", "tree", path, "--ticks", str(ticks)],
        check=True, capture_output=True, text=True,
    ).stdout
    return json.loads(out.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("trees", nargs="*")
    ap.add_argument("--hoi-bt", default="target/release/hoi-bt")
    ap.add_argument("--py-ticks", type=int, default=2000)
    ap.add_argument("--hoi-ticks", type=int, default=200000)
    ap.add_argument("--rounds", type=int, default=5, help="interleaved rounds; medians are printed")
    ap.add_argument("--generate-mixed")
    ap.add_argument("--generate-visited-mix")
    args = ap.parse_args()
    if args.generate_mixed:
        generate_mixed(args.generate_mixed)
    if args.generate_visited_mix:
        generate_visited_mix(args.generate_visited_mix)
    for path in args.trees:
        py_runs, hoi_runs = [], []
        for _ in range(max(1, args.rounds)):
            py_runs.append(time_py_trees(path, args.py_ticks))
            hoi_runs.append(time_hoi_bt(args.hoi_bt, path, args.hoi_ticks))
        py_visited, hoi_visited = py_runs[0]["visited"], hoi_runs[0]["visited"]
        if abs(py_visited - hoi_visited) > 1e-9:
            print(f"{path}: visit counts differ (py_trees {py_visited}, hoi-bt {hoi_visited})",
                  file=sys.stderr)
        py_ns = statistics.median(r["ns_per_tick"] for r in py_runs)
        hoi_ns = statistics.median(r["ns_per_tick"] for r in hoi_runs)
        print(json.dumps({
            "tree": path,
            "visited": hoi_visited,
            "rounds": len(hoi_runs),
            "hoi_bt_ns_per_tick": round(hoi_ns, 1),
            "hoi_bt_ns_per_node_tick": round(hoi_ns / max(hoi_visited, 1), 2),
            "py_trees_ns_per_tick": round(py_ns, 1),
            "py_trees_ns_per_node_tick": round(py_ns / max(py_visited, 1), 1),
            "speedup": round(py_ns / hoi_ns, 1),
        }), flush=True)


if __name__ == "__main__":
    main()

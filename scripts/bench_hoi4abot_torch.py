#!/usr/bin/env python3
"""Speed of the PyTorch HOI4ABOT reference (scripts/hoi4abot_reference.py) on CPU, the same
shapes as `hoi-bt bench model`: one clip, `--humans` humans, P objects and P pairs, T frames,
random features; median ms per call over `--reps` timed calls after 2 warm-ups, no autograd,
and the process's CPU time per call (all threads).

    python scripts/bench_hoi4abot_torch.py --config paper --pairs 1,8,32,128 --frames 6 --threads 2

`--last-token-only` runs the Human Blender over the last human token only (what the candle
model's forward does; exact, since a blender block has no self-attention); without it the
whole human window goes through the Human Blender (a straightforward implementation).
Prints one JSON line.

`--serve` is for `hoi-bt bench model --torch PYTHON`, which interleaves these calls with
candle's: the script prints one JSON line `{"impl","threads"}`, then reads one JSON request per
line from stdin, `{"pairs": P, "calls": N}`, and answers each with `{"pairs": P, "ms": [...]}`
(N timed calls; a pair count's first request is preceded by 2 untimed warm-up calls), until
stdin closes.
"""

import argparse
import json
import os
import statistics
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import torch  # noqa: E402

from hoi4abot_reference import CONFIGS, HOI4ABOT  # noqa: E402


def batch(cfg, pairs, humans, frames, gen):
    n = cfg["patch_grid"][0] * cfg["patch_grid"][1]
    d = cfg["feature_dim"]

    def boxes(count):
        corner = torch.rand(count, frames, 2, generator=gen) * 0.6
        size = 0.1 + torch.rand(count, frames, 2, generator=gen) * 0.3
        return torch.cat([corner, corner + size], -1)

    return {
        "patch_tokens": torch.randn(1, frames, n, d, generator=gen),
        "cls_tokens": torch.randn(1, frames, d, generator=gen),
        "human_boxes": boxes(humans),
        "human_clips": torch.zeros(humans, dtype=torch.int64),
        "object_boxes": boxes(pairs),
        "object_semantics": torch.randn(pairs, cfg["semantic_dim"], generator=gen),
        "object_clips": torch.zeros(pairs, dtype=torch.int64),
        "pairs": torch.tensor([[i % humans, i] for i in range(pairs)], dtype=torch.int64),
    }


def serve(model, cfg, args, gen):
    print(json.dumps({"impl": "pytorch " + torch.__version__, "threads": torch.get_num_threads()}), flush=True)
    inputs = {}
    with torch.inference_mode():
        for line in sys.stdin:
            if not line.strip():
                continue
            request = json.loads(line)
            pairs, calls = int(request["pairs"]), int(request.get("calls", 1))
            if pairs not in inputs:
                inputs[pairs] = batch(cfg, pairs, args.humans, args.frames, gen)
                for _ in range(2):
                    model(inputs[pairs], last_token_only=args.last_token_only)
            ms = []
            cpu_before = time.process_time()
            for _ in range(calls):
                start = time.perf_counter()
                model(inputs[pairs], last_token_only=args.last_token_only).sum().item()
                ms.append((time.perf_counter() - start) * 1e3)
            cpu_ms = (time.process_time() - cpu_before) * 1e3
            print(json.dumps({"pairs": pairs, "ms": ms, "cpu_ms": cpu_ms}), flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", default="paper", choices=sorted(CONFIGS))
    parser.add_argument("--variant", default="dual", choices=["dual", "stacked", "single"])
    parser.add_argument("--pairs", default="1,8,32,128")
    parser.add_argument("--frames", type=int, default=6)
    parser.add_argument("--humans", type=int, default=1)
    parser.add_argument("--threads", type=int, default=None)
    parser.add_argument("--reps", type=int, default=11)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--last-token-only", action="store_true")
    parser.add_argument("--serve", action="store_true", help="answer timing requests on stdin (see above)")
    args = parser.parse_args()
    if args.threads:
        torch.set_num_threads(args.threads)
    torch.manual_seed(args.seed)
    gen = torch.Generator().manual_seed(args.seed)
    cfg = CONFIGS[args.config]
    model = HOI4ABOT(cfg, args.variant).eval()
    if args.serve:
        serve(model, cfg, args, gen)
        return
    results = []
    with torch.inference_mode():
        for pairs in [int(p) for p in args.pairs.split(",")]:
            inp = batch(cfg, pairs, args.humans, args.frames, gen)
            for _ in range(2):
                model(inp, last_token_only=args.last_token_only)
            ms = []
            cpu_before = time.process_time()
            for _ in range(args.reps):
                start = time.perf_counter()
                model(inp, last_token_only=args.last_token_only).sum().item()
                ms.append((time.perf_counter() - start) * 1e3)
            cpu_ms = (time.process_time() - cpu_before) * 1e3 / args.reps
            print(f"bench torch: {pairs} pairs: median {statistics.median(ms):.2f} ms", file=sys.stderr)
            results.append({"pairs": pairs, "median_ms": statistics.median(ms), "min_ms": min(ms), "max_ms": max(ms),
                            "cpu_ms_per_call": cpu_ms})
    print(json.dumps({
        "impl": "pytorch " + torch.__version__,
        "config": args.config,
        "variant": args.variant,
        "last_token_only": args.last_token_only,
        "frames": args.frames,
        "humans": args.humans,
        "threads": torch.get_num_threads(),
        "reps": args.reps,
        "results": results,
    }))


if __name__ == "__main__":
    main()

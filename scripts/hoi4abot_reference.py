#!/usr/bin/env python3
"""PyTorch reference implementation of HOI4ABOT, the same architecture as
perception/src/model/hoi4abot.rs (variable names match), and the golden-tensor generator.

    python scripts/hoi4abot_reference.py --out perception/tests/data/hoi4abot_golden.safetensors

writes, for the tiny config and each variant (dual, stacked, single), the weights
(`{variant}/weights/<rust name>`), the inputs (`{variant}/input/…`) and every intermediate
(`{variant}/trace/…`). Needs torch, numpy and safetensors (CPU). The Rust test
perception/tests/hoi4abot_golden.rs reads the file; CI needs no Python.

`bench_hoi4abot_torch.py` imports `HOI4ABOT` and `CONFIGS` from here.
"""

import argparse
import functools
import math

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

CONFIGS = {
    # Mirrors Config::paper(), Config::small(), Config::tiny() in hoi4abot.rs.
    "paper": dict(feature_dim=384, patch_grid=(16, 16), fourier_features=192, depth=4, heads=8,
                  mlp_ratio=4, semantic_dim=768, classes=50, horizons=4, eps=1e-5),
    "small": dict(feature_dim=64, patch_grid=(16, 16), fourier_features=32, depth=2, heads=4,
                  mlp_ratio=4, semantic_dim=32, classes=50, horizons=4, eps=1e-5),
    "tiny": dict(feature_dim=8, patch_grid=(4, 4), fourier_features=4, depth=2, heads=2,
                 mlp_ratio=2, semantic_dim=6, classes=3, horizons=4, eps=1e-5),
}


@functools.lru_cache(maxsize=None)
def sinusoidal(length, dim):
    table = np.zeros((length, dim), dtype=np.float64)
    for pos in range(length):
        for k in range(dim // 2):
            angle = pos / 10000.0 ** (2.0 * k / dim)
            table[pos, 2 * k] = math.sin(angle)
            table[pos, 2 * k + 1] = math.cos(angle)
    return torch.from_numpy(table.astype(np.float32))


def patch_weights(boxes, grid):
    """Fraction of every patch a box covers, normalised to sum 1: boxes (E, T, 4) → (E, T, N)."""
    rows, cols = grid

    def overlap(lo, hi, cells):
        starts = torch.arange(cells, dtype=torch.float32) / cells
        ends = (torch.arange(cells, dtype=torch.float32) + 1) / cells
        return (torch.minimum(hi, ends) - torch.maximum(lo, starts)).clamp(min=0) * cells

    x = overlap(boxes[..., 0:1], boxes[..., 2:3], cols)
    y = overlap(boxes[..., 1:2], boxes[..., 3:4], rows)
    cover = (y.unsqueeze(3) * x.unsqueeze(2)).reshape(*boxes.shape[:2], rows * cols)
    return cover / cover.sum(-1, keepdim=True).clamp(min=1e-12)


def patch_weights_from_mask(boxes_px, grid, patch_px):
    """The paper's definition (binary pixel mask, 2-D average pooling, normalised), for a check."""
    rows, cols = grid
    e, t, _ = boxes_px.shape
    mask = torch.zeros(e, t, rows * patch_px, cols * patch_px)
    for i in range(e):
        for j in range(t):
            x1, y1, x2, y2 = [int(v) for v in boxes_px[i, j]]
            mask[i, j, y1:y2, x1:x2] = 1.0
    pooled = F.avg_pool2d(mask.reshape(e * t, 1, *mask.shape[2:]), patch_px).reshape(e, t, -1)
    return pooled / pooled.sum(-1, keepdim=True).clamp(min=1e-12)


class Block(nn.Module):
    """Pre-norm block: x += Attn(LN(x), LN_kv(ctx)); x += MLP(LN(x)). No norm_context = self-attention."""

    def __init__(self, width, heads, mlp_ratio, eps, cross):
        super().__init__()
        self.heads = heads
        self.norm_query = nn.LayerNorm(width, eps=eps)
        self.norm_context = nn.LayerNorm(width, eps=eps) if cross else None
        self.query = nn.Linear(width, width)
        self.key = nn.Linear(width, width)
        self.value = nn.Linear(width, width)
        self.out = nn.Linear(width, width)
        self.norm_mlp = nn.LayerNorm(width, eps=eps)
        self.fc1 = nn.Linear(width, mlp_ratio * width)
        self.fc2 = nn.Linear(mlp_ratio * width, width)

    def split(self, x):
        n, l, w = x.shape
        return x.reshape(n, l, self.heads, w // self.heads).transpose(1, 2)

    def key_values(self, context):
        norm = self.norm_context if self.norm_context is not None else self.norm_query
        c = norm(context)
        return self.split(self.key(c)), self.split(self.value(c))

    def forward(self, x, kv):
        keys, values = kv
        n, lq, w = x.shape
        q = self.split(self.query(self.norm_query(x))) * (1.0 / math.sqrt(w // self.heads))
        att = torch.softmax(q @ keys.transpose(2, 3), dim=-1) @ values
        x = x + self.out(att.transpose(1, 2).reshape(n, lq, w))
        return x + self.fc2(F.gelu(self.fc1(self.norm_mlp(x))))


class Backbone(nn.Module):
    def __init__(self, cfg, variant):
        super().__init__()
        f, w = cfg["feature_dim"], 2 * cfg["feature_dim"]
        bw = 2 * w if variant == "stacked" else w
        args = (bw, cfg["heads"], cfg["mlp_ratio"], cfg["eps"])
        self.box_merge = nn.Linear(4 * cfg["fourier_features"], f)
        self.human_query = nn.Parameter(torch.randn(w) * 0.02)
        self.cls_proj = nn.Linear(f, w)
        self.semantic_proj = nn.Linear(cfg["semantic_dim"], w)
        if variant == "dual":
            self.object_blender = nn.ModuleList([Block(*args, cross=True) for _ in range(cfg["depth"])])
        if variant in ("dual", "single"):
            self.human_blender = nn.ModuleList([Block(*args, cross=True) for _ in range(cfg["depth"])])
        if variant == "stacked":
            self.object_query = nn.Parameter(torch.randn(w) * 0.02)
            self.stacked = nn.ModuleList([Block(*args, cross=False) for _ in range(cfg["depth"])])
        self.final_norm = nn.LayerNorm(bw, eps=cfg["eps"])


class HOI4ABOT(nn.Module):
    def __init__(self, cfg, variant="dual"):
        super().__init__()
        self.cfg, self.variant = cfg, variant
        bw = 4 * cfg["feature_dim"] if variant == "stacked" else 2 * cfg["feature_dim"]
        self.register_buffer("box_gaussian", torch.randn(2, cfg["fourier_features"]))
        self.backbone = Backbone(cfg, variant)
        self.heads = nn.ModuleList([nn.Linear(bw, cfg["classes"]) for _ in range(cfg["horizons"])])

    def rust_state_dict(self):
        """Weights under the Rust variable names."""
        out = {}
        for name, tensor in self.state_dict().items():
            out["buffers.box_gaussian" if name == "box_gaussian" else name] = tensor.detach().clone().contiguous()
        return out

    def box_embedding(self, boxes):
        e, t, _ = boxes.shape
        corners = boxes.reshape(e * t * 2, 2) * 2.0 - 1.0
        projected = (corners @ self.box_gaussian) * (2.0 * math.pi)
        fourier = torch.cat([projected.sin(), projected.cos()], dim=-1).reshape(e, t, -1)
        return self.backbone.box_merge(fourier)

    def merge(self, patch_tokens, weights, clips):
        # e[i, t] = Σ_n W[i, t, n] E[clip_i, t, n]
        return torch.einsum("etn,etnd->etd", weights, patch_tokens[clips])

    def forward(self, inp, trace=None, last_token_only=False):
        """inp: dict of patch_tokens (B,T,N,D), cls_tokens (B,T,D), human_boxes (H,T,4), human_clips (H),
        object_boxes (O,T,4), object_semantics (O,S), object_clips (O), pairs (P,2)."""
        bb = self.backbone
        rec = (lambda k, v: trace.__setitem__(k, v.detach().clone().contiguous())) if trace is not None else (lambda k, v: None)
        t = inp["patch_tokens"].shape[1]
        w = 2 * self.cfg["feature_dim"]
        ph, po = inp["pairs"][:, 0], inp["pairs"][:, 1]
        ent = {}
        for kind in ("human", "object"):
            boxes, clips = inp[f"{kind}_boxes"], inp[f"{kind}_clips"]
            weights = patch_weights(boxes, self.cfg["patch_grid"])
            feats = self.merge(inp["patch_tokens"], weights, clips)
            emb = self.box_embedding(boxes)
            rec(f"{kind}_patch_weights", weights)
            rec(f"{kind}_features", feats)
            rec(f"{kind}_box_embedding", emb)
            ent[kind] = torch.cat([emb, feats], dim=-1)
        humans, objects = ent["human"].shape[0], ent["object"].shape[0]
        cls = bb.cls_proj(inp["cls_tokens"].mean(1))[inp["human_clips"]]
        hw = torch.cat([bb.human_query.expand(humans, 1, w), cls.unsqueeze(1), ent["human"]], 1) + sinusoidal(t + 2, w)
        sem = bb.semantic_proj(inp["object_semantics"]).unsqueeze(1)
        ow = torch.cat([sem, ent["object"]], 1) + sinusoidal(t + 1, w)
        rec("human_window", hw)
        rec("object_window", ow)
        if self.variant in ("dual", "single"):
            if self.variant == "dual":
                x = ow[po]
                for block in bb.object_blender:
                    k, v = block.key_values(hw)  # once per human
                    x = block(x, (k[ph], v[ph]))
                rec("blended_object_window", x)
                ctx, ctx_index = x, None
            else:
                ctx, ctx_index = ow, po
            h = hw[ph]
            if last_token_only:
                h = h[:, -1:]
            for block in bb.human_blender:
                k, v = block.key_values(ctx)
                if ctx_index is not None:
                    k, v = k[ctx_index], v[ctx_index]
                h = block(h, (k, v))
            if not last_token_only:
                rec("blended_human_window", h)
            last = h[:, -1]
        else:
            oq = bb.object_query.expand(objects, 1, w)
            x = torch.cat([hw[ph], torch.cat([oq, ow], 1)[po]], dim=-1)
            rec("stacked_window", x)
            for i, block in enumerate(bb.stacked):
                kv = block.key_values(x)
                if last_token_only and i + 1 == len(bb.stacked):
                    x = block(x[:, -1:], kv)
                else:
                    x = block(x, kv)
            if not last_token_only:
                rec("blended_stacked_window", x)
            last = x[:, -1]
        rec("last_token", last)
        normed = bb.final_norm(last)
        logits = torch.stack([head(normed) for head in self.heads], 0)
        rec("logits", logits)
        return logits


def random_input(cfg, gen, clips, frames, humans, objects, pairs=None):
    """humans/objects: lists of clip indices."""
    n = cfg["patch_grid"][0] * cfg["patch_grid"][1]
    d = cfg["feature_dim"]

    def boxes(count):
        a = torch.rand(count, frames, 2, generator=gen) * 0.6
        size = 0.15 + torch.rand(count, frames, 2, generator=gen) * 0.4
        return torch.cat([a, (a + size).clamp(max=1.0)], -1)

    inp = {
        "patch_tokens": torch.randn(clips, frames, n, d, generator=gen),
        "cls_tokens": torch.randn(clips, frames, d, generator=gen),
        "human_boxes": boxes(len(humans)),
        "human_clips": torch.tensor(humans, dtype=torch.int64),
        "object_boxes": boxes(len(objects)),
        "object_semantics": torch.randn(len(objects), cfg["semantic_dim"], generator=gen),
        "object_clips": torch.tensor(objects, dtype=torch.int64),
    }
    if pairs is None:
        pairs = [[h, o] for h in range(len(humans)) for o in range(len(objects)) if humans[h] == objects[o]]
    inp["pairs"] = torch.tensor(pairs, dtype=torch.int64)
    return inp


def check_patch_merger():
    # The analytic overlap equals the paper's average-pooled binary mask for pixel-aligned boxes.
    grid, patch_px = (4, 4), 14
    boxes_px = torch.tensor([[[0, 0, 56, 56], [3, 5, 30, 41]], [[13, 14, 15, 55], [20, 0, 21, 1]]], dtype=torch.float32)
    analytic = patch_weights(boxes_px / (grid[0] * patch_px), grid)
    pooled = patch_weights_from_mask(boxes_px, grid, patch_px)
    assert torch.allclose(analytic, pooled, atol=1e-6), (analytic - pooled).abs().max()


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default="perception/tests/data/hoi4abot_golden.safetensors")
    parser.add_argument("--seed", type=int, default=9)
    args = parser.parse_args()
    from safetensors.torch import save_file

    check_patch_merger()
    cfg = CONFIGS["tiny"]
    torch.manual_seed(args.seed)
    gen = torch.Generator().manual_seed(args.seed)
    tensors = {}
    for variant in ("dual", "stacked", "single"):
        model = HOI4ABOT(cfg, variant).eval()
        with torch.no_grad():
            # Non-trivial LayerNorm affine parameters so the test sees them.
            for name, p in model.named_parameters():
                if "norm" in name:
                    p.add_(0.1 * torch.randn(p.shape, generator=gen))
        # Two clips, entities of both clips interleaved; one human absent (zero box) in a frame.
        inp = random_input(cfg, gen, clips=2, frames=3, humans=[0, 1, 0], objects=[1, 0, 0, 1])
        inp["human_boxes"][1, 0] = 0.0
        trace = {}
        with torch.no_grad():
            logits = model(inp, trace=trace)
            fast = model(inp, last_token_only=True)
        assert torch.allclose(logits, fast, atol=1e-6)
        for name, tensor in model.rust_state_dict().items():
            tensors[f"{variant}/weights/{name}"] = tensor
        for name, tensor in inp.items():
            tensors[f"{variant}/input/{name}"] = tensor.contiguous()
        for name, tensor in trace.items():
            tensors[f"{variant}/trace/{name}"] = tensor
    save_file(tensors, args.out)
    total = sum(t.numel() * t.element_size() for t in tensors.values())
    print(f"wrote {len(tensors)} tensors ({total} bytes) to {args.out}")


if __name__ == "__main__":
    main()

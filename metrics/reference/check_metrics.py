#!/usr/bin/env python3
"""Second, independent implementation of ST-Gaze's VidHOI metrics, for cross-checking.

README. This script recomputes triplet mAP@0.5 (Full / Rare / Non-Rare, per-class AP) and the
person-wise top-k metrics of `hoi-bt eval` with numpy, written from the definitions in
`hoi-model-notes.md` §4 and from reading ST-Gaze's `common/metrics.py`
(`mean_average_precision_qpic`, `human_centric_top_k_all`), not from the Rust code. For every
`metrics/tests/data/synthetic_*.json` it writes `synthetic_*.expected.json` beside it; the Rust
test `metrics/tests/synthetic_crosscheck.rs` asserts that `hoi_metrics` agrees to 1e-9, so CI
needs no Python. Regenerate (from the repository root, needs numpy) with

    python3 metrics/reference/make_synthetic.py && python3 metrics/reference/check_metrics.py

Tie rules (both implementations): inside a frame, candidates are ranked as ST-Gaze sorts its
(score, pair, predicate) tuples, descending; elsewhere, equal scores keep their collection
order (a stable sort), where ST-Gaze's `np.argsort` leaves it to numpy's unstable sort.
Undefined means (NaN) are written as null.
"""

import json
import math
from pathlib import Path

import numpy as np

DATA = Path(__file__).resolve().parent.parent / "tests" / "data"
IOU_THRESHOLD = 0.5
RARE_LIMIT = 25
TOP_CANDIDATES = 100
KS = [1, 3, 5, 10, 20]
THRESHOLDS = [0.5, 0.3]


def iou_matrix(a, b):
    """IoU of every box of a (n, 4) against every box of b (m, 4), no +1, 0 without overlap."""
    a = np.asarray(a, dtype=np.float64).reshape(-1, 4)
    b = np.asarray(b, dtype=np.float64).reshape(-1, 4)
    ix1 = np.maximum(a[:, None, 0], b[None, :, 0])
    iy1 = np.maximum(a[:, None, 1], b[None, :, 1])
    ix2 = np.minimum(a[:, None, 2], b[None, :, 2])
    iy2 = np.minimum(a[:, None, 3], b[None, :, 3])
    inter = np.clip(ix2 - ix1, 0, None) * np.clip(iy2 - iy1, 0, None)
    area_a = (a[:, 2] - a[:, 0]) * (a[:, 3] - a[:, 1])
    area_b = (b[:, 2] - b[:, 0]) * (b[:, 3] - b[:, 1])
    union = area_a[:, None] + area_b[None, :] - inter
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(inter > 0, inter / np.where(inter > 0, union, 1.0), 0.0)
    return out


def label_match(frame):
    """bool (gt boxes, detected boxes): same label and IoU >= 0.5."""
    gt_labels = np.asarray(frame["labels_gt"])
    det_labels = np.asarray(frame["pred_labels"])
    if len(gt_labels) == 0 or len(det_labels) == 0:
        return np.zeros((len(gt_labels), len(det_labels)), dtype=bool), np.zeros((len(gt_labels), len(det_labels)))
    ious = iou_matrix(frame["bboxes_gt"], frame["bboxes"])
    same = gt_labels[:, None] == det_labels[None, :]
    return same & (ious >= IOU_THRESHOLD), ious


def exists(frame):
    n = len(frame["pair_idxes_gt"])
    mask = frame.get("exist_mask")
    return np.ones(n, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)


def voc07(tp, n_gt):
    tp = np.asarray(tp, dtype=np.float64)
    if tp.size == 0:
        return 0.0
    hits = np.cumsum(tp)
    rec = hits / n_gt
    prec = hits / np.arange(1, tp.size + 1)
    total = 0.0
    for t in np.arange(0.0, 1.1, 0.1):
        reached = rec >= t
        total += (prec[reached].max() if reached.any() else 0.0) / 11.0
    return total


def triplet_map(frames):
    counts = {}  # class -> count, insertion order = first appearance
    frame_gt = []
    for fr in frames:
        labels = fr["labels_gt"]
        alive = exists(fr)
        trip = []
        for k, (pair, row) in enumerate(zip(fr["pair_idxes_gt"], fr["interactions_gt"])):
            if not alive[k]:
                continue
            for c in np.flatnonzero(np.asarray(row) >= 1):
                trip.append((pair[0], int(c), pair[1]))
                cls = (labels[pair[0]], int(c), labels[pair[1]])
                counts[cls] = counts.get(cls, 0) + 1
        frame_gt.append(trip)

    scored = {cls: [] for cls in counts}  # class -> [(score, tp)]
    for fr, trip in zip(frames, frame_gt):
        if not trip or not fr["pair_idxes"]:
            continue
        match, _ = label_match(fr)
        conf = np.asarray(fr["confidences"], dtype=np.float64)
        pairs = np.asarray(fr["pair_idxes"])
        dist = np.asarray(fr["interaction_distribution"], dtype=np.float64)
        scores = dist * conf[pairs[:, 0]][:, None] * conf[pairs[:, 1]][:, None]
        cands = [(scores[j, c], j, c) for j in range(len(pairs)) for c in range(dist.shape[1]) if scores[j, c] >= 0]
        cands = sorted(cands, reverse=True)[:TOP_CANDIDATES]
        for score, j, c in cands:
            s, o = int(pairs[j, 0]), int(pairs[j, 1])
            cls = (fr["pred_labels"][s], c, fr["pred_labels"][o])
            if cls not in scored:
                continue
            hit = any(gc == c and match[gs, s] and match[go, o] for gs, gc, go in trip)
            scored[cls].append((float(score), 1 if hit else 0))

    per_class = []
    for cls, n in counts.items():
        entries = scored[cls]
        sc = np.array([e[0] for e in entries], dtype=np.float64)
        tp = np.array([e[1] for e in entries], dtype=np.float64)
        order = np.argsort(-sc, kind="stable")
        per_class.append({
            "subject": int(cls[0]), "predicate": int(cls[1]), "object": int(cls[2]),
            "gt_count": n, "rare": n < RARE_LIMIT, "ap": float(voc07(tp[order], n)),
        })
    aps = np.array([c["ap"] for c in per_class])
    rare = np.array([c["rare"] for c in per_class], dtype=bool)

    def mean(x):
        return float(np.mean(x)) if x.size else math.nan

    return {
        "map_full": mean(aps), "map_rare": mean(aps[rare]), "map_non_rare": mean(aps[~rare]),
        "num_classes": len(per_class), "per_class": per_class,
    }


def top_k(frames, threshold):
    values = {k: {"recall": [], "precision": [], "accuracy": [], "f1": []} for k in KS}
    for fr in frames:
        pairs = fr["pair_idxes"]
        if len(pairs) == 0:
            n_humans = len({p[0] for p in fr["pair_idxes_gt"]})
            for k in KS:
                values[k]["recall"] += [0.0] * n_humans
                values[k]["precision"] += [math.nan] * n_humans
                values[k]["accuracy"] += [0.0] * n_humans
                values[k]["f1"] += [0.0] * n_humans
            continue
        _, ious = label_match(fr)
        alive = exists(fr)
        conf = np.asarray(fr["confidences"], dtype=np.float64)
        dist = np.asarray(fr["interaction_distribution"], dtype=np.float64)
        n_pred = dist.shape[1]
        gt_rows = np.asarray(fr["interactions_gt"], dtype=np.float64).reshape(-1, n_pred)
        labels_gt, labels = fr["labels_gt"], fr["pred_labels"]
        taken = set()
        truth = []  # per detected pair: label row, or None when dropped
        for s, o in pairs:
            best, best_overlap = None, 0.0
            for g, (gs, go) in enumerate(fr["pair_idxes_gt"]):
                if labels_gt[gs] != labels[s] or labels_gt[go] != labels[o]:
                    continue
                si, oi = ious[gs, s], ious[go, o]
                if si >= IOU_THRESHOLD and oi >= IOU_THRESHOLD and min(si, oi) > best_overlap:
                    best, best_overlap = g, min(si, oi)
            if best is None:
                truth.append(np.zeros(n_pred))
            elif not alive[best]:
                taken.add(best)
                truth.append(None)
            elif best in taken:
                truth.append(np.zeros(n_pred))
            else:
                taken.add(best)
                truth.append(gt_rows[best])
        humans = []
        for h in dict.fromkeys(p[0] for p in pairs):
            idx = [j for j, p in enumerate(pairs) if p[0] == h and truth[j] is not None]
            if not idx:
                continue
            sc = np.concatenate([dist[j] * conf[pairs[j][0]] * conf[pairs[j][1]] for j in idx])
            gt = np.concatenate([truth[j] for j in idx]) != 0
            pr = np.concatenate([dist[j] for j in idx])
            order = np.argsort(-sc, kind="stable")
            humans.append((gt[order], pr[order], int(gt.sum())))
        for k in KS:
            rec, prec, acc, f1 = [], [], [], []
            top_positives = 0
            for gt, pr, n_pos in humans:
                g, p = gt[:k], pr[:k] >= threshold
                hits, n_p = int(np.sum(g & p)), int(np.sum(p))
                top_positives += int(np.sum(g))
                if n_pos > 0:
                    rec.append(hits / n_pos)
                if n_p > 0:
                    prec.append(hits / n_p)
                if n_pos > 0 or n_p > 0:
                    acc.append(hits / (n_p + n_pos - hits))
                    f1.append(2 * hits / (n_pos + n_p))
            values[k]["recall"].append(np.mean(rec) if rec else math.nan)
            values[k]["precision"].append(np.mean(prec) if prec else (0.0 if top_positives > 0 else math.nan))
            values[k]["accuracy"].append(np.mean(acc) if acc else math.nan)
            values[k]["f1"].append(np.mean(f1) if f1 else math.nan)

    def nanmean(x):
        x = np.asarray(x, dtype=np.float64)
        x = x[~np.isnan(x)]
        return float(x.mean()) if x.size else math.nan

    return {str(k): {m: nanmean(v) for m, v in values[k].items()} for k in KS}


def finite_or_none(obj):
    if isinstance(obj, float):
        return None if math.isnan(obj) else obj
    if isinstance(obj, dict):
        return {k: finite_or_none(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [finite_or_none(v) for v in obj]
    return obj


def main():
    for path in sorted(DATA.glob("synthetic_*.json")):
        if path.name.endswith(".expected.json"):
            continue
        frames = json.loads(path.read_text())
        out = {"frames": len(frames), **triplet_map(frames)}
        out["top_k"] = {str(t): top_k(frames, t) for t in THRESHOLDS}
        target = path.with_name(path.stem + ".expected.json")
        target.write_text(json.dumps(finite_or_none(out), indent=1) + "\n")
        rare = sum(c["rare"] for c in out["per_class"])
        print(f"{target.name}: {len(frames)} frames, {out['num_classes']} classes ({rare} rare), "
              f"mAP {out['map_full']:.4f} / {out['map_rare']:.4f} / {out['map_non_rare']:.4f}, "
              f"top-5 recall {out['top_k']['0.5']['5']['recall']:.4f}")


if __name__ == "__main__":
    main()

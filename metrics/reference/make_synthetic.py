#!/usr/bin/env python3
"""Synthetic ST-Gaze/VidHOI result sets for cross-checking `hoi-bt eval`.

README. Writes three seeded, deterministic result files in ST-Gaze's `all_results.json` format
to `metrics/tests/data/`:

- `synthetic_oracle.json`: boxes and labels are the ground truth, every confidence is 1.0, and
  the interaction probabilities are rounded to 3 decimals, so many candidates tie;
- `synthetic_detection.json`: a simulated detector misses boxes, jitters them (some IoUs fall
  below 0.5), flips labels, adds duplicate and false boxes and has confidences < 1; some frames
  have no detection at all;
- `synthetic_anticipation.json`: like detection, plus an `exist_mask` that marks some
  ground-truth pairs as gone at the anticipated frame.

Each has 220 frames, C = 50 predicates (as VidHOI), person-person and person-object pairs,
frames without any positive label, and more than 100 candidates in most frames (so the top-100
cut matters). `check_metrics.py` computes the expected metrics from these files. Run from the
repository root (needs numpy):

    python3 metrics/reference/make_synthetic.py && python3 metrics/reference/check_metrics.py
"""

import json
from pathlib import Path

import numpy as np

NUM_FRAMES = 220
NUM_PREDICATES = 50
PERSON = 0
OBJECT_LABELS = [8, 13, 24, 30, 52]  # bottle, table, cup, and two more VidHOI classes
# Predicate frequencies: a few common ones (spatial relations, hold) and a long tail.
PREDICATE_WEIGHTS = np.array([30.0, 25.0, 20.0, 12.0, 8.0] + [1.0] * (NUM_PREDICATES - 5))
PREDICATE_WEIGHTS /= PREDICATE_WEIGHTS.sum()
WIDTH, HEIGHT = 640.0, 480.0
OUT = Path(__file__).resolve().parent.parent / "tests" / "data"


def random_box(rng):
    w = rng.uniform(30, 200)
    h = rng.uniform(30, 250)
    x1 = rng.uniform(0, WIDTH - w)
    y1 = rng.uniform(0, HEIGHT - h)
    return [round(x1, 2), round(y1, 2), round(x1 + w, 2), round(y1 + h, 2)]


def jitter(rng, box, scale):
    w = box[2] - box[0]
    h = box[3] - box[1]
    d = rng.normal(0, scale, 4) * np.array([w, h, w, h])
    x1, y1, x2, y2 = (np.array(box) + d).tolist()
    x1, x2 = min(x1, x2), max(x1, x2)
    y1, y2 = min(y1, y2), max(y1, y2)
    return [round(x1, 2), round(y1, 2), round(x2 + 1.0, 2), round(y2 + 1.0, 2)]


def ground_truth(rng, frame_index):
    humans = int(rng.integers(1, 4))
    objects = int(rng.integers(1, 4))
    labels = [PERSON] * humans + [int(rng.choice(OBJECT_LABELS)) for _ in range(objects)]
    boxes = [random_box(rng) for _ in labels]
    pairs, interactions = [], []
    no_positives = rng.random() < 0.08  # some frames have nothing to find
    for s in range(humans):
        for o in range(len(labels)):
            if o == s or (o < humans and rng.random() < 0.6):
                continue
            row = [0] * NUM_PREDICATES
            if not no_positives:
                for c in rng.choice(NUM_PREDICATES, size=int(rng.integers(0, 4)), replace=False, p=PREDICATE_WEIGHTS):
                    row[int(c)] = 1
            pairs.append([s, o])
            interactions.append(row)
    return {
        "video_name": f"synthetic/{frame_index // 20:04d}",
        "frame_id": f"{frame_index % 20 * 15:06d}",
        "bboxes_gt": boxes,
        "labels_gt": labels,
        "pair_idxes_gt": pairs,
        "interactions_gt": interactions,
    }


def probabilities(rng, truth_row, quality):
    """A sigmoid-like output: high for true predicates, low otherwise; rounded (ties on purpose)."""
    out = []
    for c in range(NUM_PREDICATES):
        if truth_row is not None and truth_row[c]:
            p = rng.beta(2.0 + 4.0 * quality, 2.0)
        else:
            p = rng.beta(1.0, 6.0 + 10.0 * quality)
        out.append(round(float(p), 3))
    return out


def oracle_frame(rng, gt):
    record = dict(gt)
    record["bboxes"] = [list(b) for b in gt["bboxes_gt"]]
    record["pred_labels"] = list(gt["labels_gt"])
    record["confidences"] = [1.0] * len(gt["labels_gt"])
    order = rng.permutation(len(gt["pair_idxes_gt"])).tolist()  # pair order differs from GT's
    record["pair_idxes"] = [list(gt["pair_idxes_gt"][i]) for i in order]
    record["interaction_distribution"] = [probabilities(rng, gt["interactions_gt"][i], rng.random()) for i in order]
    # ST-Gaze writes ground-truth labels as floats in oracle dumps.
    record["interactions_gt"] = [[float(v) for v in row] for row in gt["interactions_gt"]]
    return record


def detection_frame(rng, gt):
    record = dict(gt)
    boxes, labels, confidences, origin = [], [], [], []
    if rng.random() >= 0.05:  # else: the detector found nothing in this frame
        for i, (box, label) in enumerate(zip(gt["bboxes_gt"], gt["labels_gt"])):
            copies = 0 if rng.random() < 0.12 else (2 if rng.random() < 0.1 else 1)
            for _ in range(copies):
                boxes.append(jitter(rng, box, rng.choice([0.03, 0.08, 0.25])))
                labels.append(label if rng.random() > 0.05 else int(rng.choice(OBJECT_LABELS)))
                confidences.append(round(float(rng.uniform(0.3, 1.0)), 3))
                origin.append(i)
        for _ in range(int(rng.poisson(0.6))):
            boxes.append(random_box(rng))
            labels.append(PERSON if rng.random() < 0.4 else int(rng.choice(OBJECT_LABELS)))
            confidences.append(round(float(rng.uniform(0.2, 0.8)), 3))
            origin.append(None)
    gt_pair_of = {tuple(p): k for k, p in enumerate(gt["pair_idxes_gt"])}
    pairs, distributions = [], []
    humans = [i for i, label in enumerate(labels) if label == PERSON]
    for s in humans:
        for o in range(len(labels)):
            if o == s or (labels[o] == PERSON and rng.random() < 0.5):
                continue
            key = (origin[s], origin[o])
            truth = gt["interactions_gt"][gt_pair_of[key]] if key in gt_pair_of else None
            pairs.append([s, o])
            distributions.append(probabilities(rng, truth, rng.random()))
    record["bboxes"] = boxes
    record["pred_labels"] = labels
    record["confidences"] = confidences
    record["pair_idxes"] = pairs
    record["interaction_distribution"] = distributions
    return record


def write(name, records):
    path = OUT / name
    with path.open("w") as f:
        json.dump(records, f, separators=(",", ":"))
        f.write("\n")
    print(f"{path}: {len(records)} frames")


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(20231105)
    write("synthetic_oracle.json", [oracle_frame(rng, ground_truth(rng, i)) for i in range(NUM_FRAMES)])
    rng = np.random.default_rng(4041)
    write("synthetic_detection.json", [detection_frame(rng, ground_truth(rng, i)) for i in range(NUM_FRAMES)])
    rng = np.random.default_rng(5)
    frames = []
    for i in range(NUM_FRAMES):
        record = detection_frame(rng, ground_truth(rng, i))
        record["exist_mask"] = [bool(rng.random() > 0.15) for _ in record["pair_idxes_gt"]]
        record["future_frame_id"] = f"{int(record['frame_id']) + 30:06d}"
        frames.append(record)
    write("synthetic_anticipation.json", frames)


if __name__ == "__main__":
    main()

//! Triplet mAP@0.5 exactly as ST-Gaze's `mean_average_precision_qpic` computes it.
//!
//! Definitions (`hoi-model-notes.md` §4), which differ from a textbook AP in ways that change
//! the numbers:
//! - a triplet class is (subject label, predicate, object label); the classes and their
//!   ground-truth counts come from the evaluated set itself (pairs that do not exist at the
//!   anticipated frame contribute nothing), and a class is Rare when it has fewer than
//!   [`MapOptions::rare_limit`] (25) instances;
//! - frames without a positive ground-truth triplet are skipped entirely;
//! - per frame, every (pair, predicate) is a candidate scored `p · conf_subject · conf_object`;
//!   candidates are sorted descending and only the first [`MapOptions::candidates_per_frame`]
//!   (100) are kept; a candidate whose class has no ground truth anywhere is ignored;
//! - a candidate is a true positive when some positive ground-truth triplet of its frame has
//!   the same predicate and both boxes match (same label, IoU ≥ 0.5). There is no duplicate
//!   suppression: several candidates may hit the same ground-truth triplet;
//! - AP per class is VOC-2007's 11-point AP at recall thresholds `i × 0.1` computed in f64 (so
//!   a recall of exactly 0.3 does not reach the 0.3000…04 point), and a class without any
//!   candidate has AP 0; mAP is the plain mean over classes (Full, Rare, Non-Rare), NaN (printed
//!   `null`) when a group is empty.
//!
//! Ties: within a frame, ST-Gaze sorts `(score, pair, predicate)` tuples descending, so equal
//! scores go to the higher pair index, then the higher predicate — reproduced exactly. Across
//! frames, ST-Gaze's `np.argsort(-scores)` leaves the order of equal scores to numpy's unstable
//! sort; here (CHOICE) equal scores keep the order in which the candidates were collected
//! (frame order, then the in-frame order above).

use std::cmp::Ordering;
use std::collections::HashMap;

use serde::Serialize;

use crate::results::{FrameResult, ResultSet, iou};

/// The knobs of the evaluation, with ST-Gaze's values as the default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapOptions {
    /// Box IoU at which a detection matches a ground-truth box (0.5).
    pub iou_threshold: f64,
    /// Classes with fewer ground-truth instances than this are Rare (25).
    pub rare_limit: usize,
    /// Candidates kept per frame after sorting by score (100).
    pub candidates_per_frame: usize,
}

impl Default for MapOptions {
    fn default() -> Self {
        Self {
            iou_threshold: 0.5,
            rare_limit: 25,
            candidates_per_frame: 100,
        }
    }
}

/// A triplet class: (subject label, predicate index, object label).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub struct TripletClass {
    /// Object class of the subject (VidHOI person: 0).
    pub subject: u32,
    /// Predicate index into the distribution (0..C).
    pub predicate: usize,
    /// Object class of the object.
    pub object: u32,
}

/// The AP of one triplet class.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClassAp {
    /// The class.
    #[serde(flatten)]
    pub class: TripletClass,
    /// Its positive ground-truth triplets in the evaluated set.
    pub gt_count: usize,
    /// Whether `gt_count` is below the rare limit.
    pub rare: bool,
    /// VOC-2007 11-point AP.
    pub ap: f64,
}

/// Triplet mAP over a result set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapReport {
    /// Mean AP over all classes with ground truth.
    pub map_full: f64,
    /// Mean AP over the Rare classes (NaN when there are none).
    pub map_rare: f64,
    /// Mean AP over the Non-Rare classes (NaN when there are none).
    pub map_non_rare: f64,
    /// Every class, in order of first appearance in the ground truth (as ST-Gaze lists them).
    pub classes: Vec<ClassAp>,
}

/// VOC-2007 11-point AP of one class, from its candidates' true-positive flags sorted by
/// descending score and the class's ground-truth count: the mean over `t = i × 0.1`,
/// i = 0…10, of the highest precision at any rank whose recall is ≥ t (0 if none is).
///
/// `tp = [true, false, true]` with 2 ground-truth instances gives 28/33 = 0.8484…
pub fn voc07_ap(tp_sorted: &[bool], gt_count: usize) -> f64 {
    if gt_count == 0 {
        return 0.0;
    }
    let mut recall = Vec::with_capacity(tp_sorted.len());
    let mut precision = Vec::with_capacity(tp_sorted.len());
    let mut hits = 0usize;
    for (rank, &tp) in tp_sorted.iter().enumerate() {
        hits += usize::from(tp);
        recall.push(hits as f64 / gt_count as f64);
        precision.push(hits as f64 / (rank + 1) as f64);
    }
    let mut ap = 0.0;
    for i in 0..=10 {
        // `np.arange(0.0, 1.1, 0.1)` computes its points as i × 0.1, e.g. 0.30000000000000004.
        let threshold = f64::from(i) * 0.1;
        let best = recall
            .iter()
            .zip(&precision)
            .filter(|(r, _)| **r >= threshold)
            .map(|(_, p)| *p)
            .fold(None, |best: Option<f64>, p| {
                Some(best.map_or(p, |b| b.max(p)))
            });
        ap += best.unwrap_or(0.0) / 11.0;
    }
    ap
}

/// A positive ground-truth triplet of one frame: box indices into `bboxes_gt` and a predicate.
#[derive(Debug, Clone, Copy)]
struct GtTriplet {
    subject: usize,
    predicate: usize,
    object: usize,
}

/// The positive ground-truth triplets of a frame (pairs that exist only).
fn positive_triplets(frame: &FrameResult) -> Vec<GtTriplet> {
    let mut triplets = Vec::new();
    for (pair_index, (pair, labels)) in frame
        .pair_idxes_gt
        .iter()
        .zip(&frame.interactions_gt)
        .enumerate()
    {
        if !frame.gt_pair_exists(pair_index) {
            continue;
        }
        for (predicate, &label) in labels.iter().enumerate() {
            if label >= 1.0 {
                triplets.push(GtTriplet {
                    subject: pair[0],
                    predicate,
                    object: pair[1],
                });
            }
        }
    }
    triplets
}

/// A scored (pair, predicate) candidate of one frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Candidate {
    pub score: f64,
    pub pair: usize,
    pub predicate: usize,
}

/// Every candidate of `frame` with its ST-Gaze score, sorted as ST-Gaze sorts its tuples:
/// by score, then pair index, then predicate, all descending.
pub(crate) fn ranked_candidates(frame: &FrameResult) -> Vec<Candidate> {
    let mut candidates = Vec::new();
    for (pair_index, (pair, distribution)) in frame
        .pair_idxes
        .iter()
        .zip(&frame.interaction_distribution)
        .enumerate()
    {
        let subject_confidence = frame.confidences[pair[0]];
        let object_confidence = frame.confidences[pair[1]];
        for (predicate, &p) in distribution.iter().enumerate() {
            // Same evaluation order as ST-Gaze, `p * conf_s * conf_o`, for identical rounding.
            let score = p * subject_confidence * object_confidence;
            // ST-Gaze keeps scores ≥ 0 only; with validated probabilities that is all of them.
            if score >= 0.0 {
                candidates.push(Candidate {
                    score,
                    pair: pair_index,
                    predicate,
                });
            }
        }
    }
    candidates.sort_by(|a, b| {
        b.score
            .partial_cmp(&a.score)
            .unwrap_or(Ordering::Equal)
            .then(b.pair.cmp(&a.pair))
            .then(b.predicate.cmp(&a.predicate))
    });
    candidates
}

/// For each detected box, the ground-truth boxes it matches: same label and IoU ≥ threshold.
fn box_matches(frame: &FrameResult, iou_threshold: f64) -> Vec<Vec<usize>> {
    frame
        .bboxes
        .iter()
        .zip(&frame.pred_labels)
        .map(|(detected, label)| {
            frame
                .bboxes_gt
                .iter()
                .zip(&frame.labels_gt)
                .enumerate()
                .filter(|(_, (gt, gt_label))| {
                    *gt_label == label && iou(gt, detected) >= iou_threshold
                })
                .map(|(gt_index, _)| gt_index)
                .collect()
        })
        .collect()
}

/// One class's running tally.
struct ClassTally {
    class: TripletClass,
    gt_count: usize,
    /// (score, is true positive) of every candidate, in collection order.
    candidates: Vec<(f64, bool)>,
}

/// Triplet mAP of a result set (see the module documentation for the exact definition).
pub fn triplet_map(results: &ResultSet, options: &MapOptions) -> MapReport {
    let frames = results.frames();

    // Classes and their counts from the ground truth, in order of first appearance.
    let mut tallies: Vec<ClassTally> = Vec::new();
    let mut class_index: HashMap<TripletClass, usize> = HashMap::new();
    let frame_triplets: Vec<Vec<GtTriplet>> = frames.iter().map(positive_triplets).collect();
    for (frame, triplets) in frames.iter().zip(&frame_triplets) {
        for triplet in triplets {
            let class = TripletClass {
                subject: frame.labels_gt[triplet.subject],
                predicate: triplet.predicate,
                object: frame.labels_gt[triplet.object],
            };
            let index = *class_index.entry(class).or_insert_with(|| {
                tallies.push(ClassTally {
                    class,
                    gt_count: 0,
                    candidates: Vec::new(),
                });
                tallies.len() - 1
            });
            tallies[index].gt_count += 1;
        }
    }

    for (frame, triplets) in frames.iter().zip(&frame_triplets) {
        if triplets.is_empty() {
            continue;
        }
        let matches = box_matches(frame, options.iou_threshold);
        let mut candidates = ranked_candidates(frame);
        candidates.truncate(options.candidates_per_frame);
        for candidate in candidates {
            let [subject, object] = frame.pair_idxes[candidate.pair];
            let class = TripletClass {
                subject: frame.pred_labels[subject],
                predicate: candidate.predicate,
                object: frame.pred_labels[object],
            };
            let Some(&index) = class_index.get(&class) else {
                continue;
            };
            let hit = triplets.iter().any(|gt| {
                gt.predicate == candidate.predicate
                    && matches[subject].contains(&gt.subject)
                    && matches[object].contains(&gt.object)
            });
            tallies[index].candidates.push((candidate.score, hit));
        }
    }

    let classes: Vec<ClassAp> = tallies
        .into_iter()
        .map(|mut tally| {
            // Stable: equal scores keep their collection order (see the module documentation).
            tally
                .candidates
                .sort_by(|a, b| b.0.partial_cmp(&a.0).unwrap_or(Ordering::Equal));
            let tp: Vec<bool> = tally.candidates.iter().map(|c| c.1).collect();
            ClassAp {
                class: tally.class,
                gt_count: tally.gt_count,
                rare: tally.gt_count < options.rare_limit,
                ap: voc07_ap(&tp, tally.gt_count),
            }
        })
        .collect();
    MapReport {
        map_full: mean(classes.iter().map(|c| c.ap)),
        map_rare: mean(classes.iter().filter(|c| c.rare).map(|c| c.ap)),
        map_non_rare: mean(classes.iter().filter(|c| !c.rare).map(|c| c.ap)),
        classes,
    }
}

/// The arithmetic mean, NaN for no values (as `np.mean([])`).
fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, count) = values.fold((0.0, 0usize), |(sum, count), v| (sum + v, count + 1));
    if count == 0 {
        f64::NAN
    } else {
        sum / count as f64
    }
}

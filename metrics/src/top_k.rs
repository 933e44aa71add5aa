//! Person-wise top-k recall, precision, accuracy and F1, exactly as ST-Gaze's
//! `human_centric_top_k_all` computes them (`hoi-model-notes.md` §4).
//!
//! Per frame:
//! - every detected pair is matched to the ground-truth pair with the highest
//!   min(IoU_subject, IoU_object), among those with the same labels and both IoUs ≥ 0.5 (the
//!   first such pair on a tie). A ground-truth pair is taken once: a later detected pair whose best
//!   match is already taken gets all-zero labels, as does an unmatched one. A detected pair whose
//!   match does not exist at the anticipated frame (`exist_mask`) is dropped (and still takes its
//!   ground-truth pair);
//! - per detected human (subject box), in order of first appearance, all (pair, predicate)
//!   entries of its remaining pairs are ranked by `score = p · conf_s · conf_o`; a human with no
//!   remaining pair is left out. Its positives are all ground-truth 1s of its matched pairs;
//! - for each k, the top k entries; predicted = raw probability `p ≥ threshold`;
//!   hits = predicted ∧ ground truth. recall = hits / positives (humans with positives only),
//!   precision = hits / predicted (humans with predictions only; if none has any, 0 when the
//!   top-k entries hold a positive, else undefined), accuracy = hits / (predicted + positives −
//!   hits) and F1 = 2 hits / (positives + predicted) (humans with positives or predictions);
//!   the frame's value is the mean over those humans, undefined (NaN) without any;
//! - a frame with no detected pair instead contributes, per distinct ground-truth subject,
//!   recall 0, precision undefined, accuracy 0 and F1 0.
//!
//! The metric is the mean of the defined values over all contributions (`np.nanmean`), NaN when
//! none is defined.
//!
//! Ties: ST-Gaze ranks a human's entries with `np.argsort(-scores)`, whose order among equal
//! scores is numpy's unstable sort's; here (CHOICE) equal scores keep their collection order
//! (the human's pairs in file order, predicates ascending).

use std::cmp::Ordering;

use serde::Serialize;

use crate::results::{FrameResult, ResultSet, distinct_subjects, iou};

/// The k values `hoi-bt eval` reports (ST-Gaze's configuration).
pub const DEFAULT_KS: [usize; 5] = [1, 3, 5, 10, 20];

/// Person-wise metrics at one k.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TopKMetrics {
    /// Mean recall (NaN, printed `null`, when undefined everywhere).
    pub recall: f64,
    /// Mean precision.
    pub precision: f64,
    /// Mean accuracy (Jaccard index of predicted and true sets).
    pub accuracy: f64,
    /// Mean F1.
    pub f1: f64,
}

/// The knobs of the evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct TopKOptions {
    /// The k values, each ≥ 1.
    pub ks: Vec<usize>,
    /// A predicate is predicted when its raw probability is ≥ this (0.5).
    pub threshold: f64,
    /// Box IoU at which a detection matches a ground-truth box (0.5).
    pub iou_threshold: f64,
}

impl Default for TopKOptions {
    fn default() -> Self {
        Self {
            ks: DEFAULT_KS.to_vec(),
            threshold: 0.5,
            iou_threshold: 0.5,
        }
    }
}

/// What one detected pair is evaluated against.
#[derive(Debug, Clone, Copy)]
enum PairTruth {
    /// The labels of its ground-truth pair.
    Matched(usize),
    /// All-zero labels (no match, or the match was taken by an earlier pair).
    Negative,
    /// Dropped: its ground-truth pair does not exist at the anticipated frame.
    Gone,
}

/// One ranked (pair, predicate) entry of a human.
#[derive(Debug, Clone, Copy)]
struct Entry {
    score: f64,
    probability: f64,
    positive: bool,
}

/// A human's ranked entries and the number of their positives.
struct HumanRanking {
    entries: Vec<Entry>,
    positives: usize,
}

/// The running sums behind one (k, metric) `nanmean`.
#[derive(Debug, Clone, Copy, Default)]
struct NanMean {
    sum: f64,
    count: usize,
}

impl NanMean {
    fn push(&mut self, value: f64) {
        if !value.is_nan() {
            self.sum += value;
            self.count += 1;
        }
    }
    fn value(self) -> f64 {
        if self.count == 0 {
            f64::NAN
        } else {
            self.sum / self.count as f64
        }
    }
}

#[derive(Debug, Clone, Copy, Default)]
struct Accumulator {
    recall: NanMean,
    precision: NanMean,
    accuracy: NanMean,
    f1: NanMean,
}

/// Person-wise top-k metrics for each k of `options.ks`, in that order.
pub fn person_wise_top_k(results: &ResultSet, options: &TopKOptions) -> Vec<TopKMetrics> {
    let mut accumulators = vec![Accumulator::default(); options.ks.len()];
    for frame in results.frames() {
        if frame.pair_idxes.is_empty() {
            let gt_humans = distinct_subjects(&frame.pair_idxes_gt).len();
            for acc in &mut accumulators {
                for _ in 0..gt_humans {
                    acc.recall.push(0.0);
                    acc.precision.push(f64::NAN);
                    acc.accuracy.push(0.0);
                    acc.f1.push(0.0);
                }
            }
            continue;
        }
        let humans = rank_humans(frame, options.iou_threshold);
        for (acc, &k) in accumulators.iter_mut().zip(&options.ks) {
            let frame_metrics = frame_top_k(&humans, k, options.threshold);
            acc.recall.push(frame_metrics.recall);
            acc.precision.push(frame_metrics.precision);
            acc.accuracy.push(frame_metrics.accuracy);
            acc.f1.push(frame_metrics.f1);
        }
    }
    accumulators
        .into_iter()
        .map(|acc| TopKMetrics {
            recall: acc.recall.value(),
            precision: acc.precision.value(),
            accuracy: acc.accuracy.value(),
            f1: acc.f1.value(),
        })
        .collect()
}

/// Greedy matching of the detected pairs to ground-truth pairs, in detection order.
fn match_pairs(frame: &FrameResult, iou_threshold: f64) -> Vec<PairTruth> {
    let mut taken = vec![false; frame.pair_idxes_gt.len()];
    frame
        .pair_idxes
        .iter()
        .map(|&[subject, object]| {
            let mut best: Option<usize> = None;
            let mut best_overlap = 0.0;
            for (gt_index, &[gt_subject, gt_object]) in frame.pair_idxes_gt.iter().enumerate() {
                if frame.labels_gt[gt_subject] != frame.pred_labels[subject]
                    || frame.labels_gt[gt_object] != frame.pred_labels[object]
                {
                    continue;
                }
                let subject_iou = iou(&frame.bboxes_gt[gt_subject], &frame.bboxes[subject]);
                let object_iou = iou(&frame.bboxes_gt[gt_object], &frame.bboxes[object]);
                if subject_iou >= iou_threshold && object_iou >= iou_threshold {
                    let overlap = subject_iou.min(object_iou);
                    if overlap > best_overlap {
                        best_overlap = overlap;
                        best = Some(gt_index);
                    }
                }
            }
            let Some(gt_index) = best else {
                return PairTruth::Negative;
            };
            let first_claim = !taken[gt_index];
            taken[gt_index] = true;
            if !frame.gt_pair_exists(gt_index) {
                PairTruth::Gone
            } else if first_claim {
                PairTruth::Matched(gt_index)
            } else {
                PairTruth::Negative
            }
        })
        .collect()
}

/// The ranked entries of every detected human that keeps at least one pair.
fn rank_humans(frame: &FrameResult, iou_threshold: f64) -> Vec<HumanRanking> {
    let truths = match_pairs(frame, iou_threshold);
    let mut humans = Vec::new();
    for human in distinct_subjects(&frame.pair_idxes) {
        let mut entries = Vec::new();
        for (pair_index, pair) in frame.pair_idxes.iter().enumerate() {
            if pair[0] != human {
                continue;
            }
            let labels: Option<&[f64]> = match truths[pair_index] {
                PairTruth::Gone => continue,
                PairTruth::Negative => None,
                PairTruth::Matched(gt_index) => Some(&frame.interactions_gt[gt_index]),
            };
            let confidence_s = frame.confidences[pair[0]];
            let confidence_o = frame.confidences[pair[1]];
            for (predicate, &p) in frame.interaction_distribution[pair_index]
                .iter()
                .enumerate()
            {
                entries.push(Entry {
                    score: p * confidence_s * confidence_o,
                    probability: p,
                    positive: labels.is_some_and(|labels| labels[predicate] != 0.0),
                });
            }
        }
        if entries.is_empty() {
            continue;
        }
        let positives = entries.iter().filter(|e| e.positive).count();
        // Stable: equal scores keep their collection order (see the module documentation).
        entries.sort_by(|a, b| b.score.partial_cmp(&a.score).unwrap_or(Ordering::Equal));
        humans.push(HumanRanking { entries, positives });
    }
    humans
}

/// One frame's metrics at one k: means over its humans, NaN where no human defines a metric.
fn frame_top_k(humans: &[HumanRanking], k: usize, threshold: f64) -> TopKMetrics {
    let mut recalls = NanMean::default();
    let mut precisions = NanMean::default();
    let mut accuracies = NanMean::default();
    let mut f1s = NanMean::default();
    let mut positives_in_top_k = 0usize;
    for human in humans {
        let top = &human.entries[..k.min(human.entries.len())];
        let predicted = top.iter().filter(|e| e.probability >= threshold).count();
        let hits = top
            .iter()
            .filter(|e| e.probability >= threshold && e.positive)
            .count();
        positives_in_top_k += top.iter().filter(|e| e.positive).count();
        let positives = human.positives;
        if positives > 0 {
            recalls.push(hits as f64 / positives as f64);
        }
        if predicted > 0 {
            precisions.push(hits as f64 / predicted as f64);
        }
        if positives > 0 || predicted > 0 {
            accuracies.push(hits as f64 / (predicted + positives - hits) as f64);
            f1s.push((2 * hits) as f64 / (positives + predicted) as f64);
        }
    }
    let precision = if precisions.count > 0 {
        precisions.value()
    } else if positives_in_top_k > 0 {
        // Nobody predicted anything although the top-k entries held positives.
        0.0
    } else {
        f64::NAN
    };
    TopKMetrics {
        recall: recalls.value(),
        precision,
        accuracy: accuracies.value(),
        f1: f1s.value(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_frames::*;

    fn evaluate(frames: Vec<Frame>, ks: &[usize]) -> Vec<TopKMetrics> {
        let options = TopKOptions {
            ks: ks.to_vec(),
            ..TopKOptions::default()
        };
        let set = ResultSet::new(frames.into_iter().map(Frame::build).collect()).unwrap();
        person_wise_top_k(&set, &options)
    }

    fn assert_metrics(actual: TopKMetrics, expected: [f64; 4]) {
        let got = [actual.recall, actual.precision, actual.accuracy, actual.f1];
        for (name, (g, e)) in ["recall", "precision", "accuracy", "f1"]
            .iter()
            .zip(got.iter().zip(expected))
        {
            let same = (g.is_nan() && e.is_nan()) || (g - e).abs() < 1e-12;
            assert!(same, "{name}: got {g}, expected {e} ({actual:?})");
        }
    }

    #[test]
    fn one_human_at_several_k() {
        // hold is true; ranked hold .9 (hit), lift .6 (false alarm), next_to .2 (not predicted).
        let m = evaluate(
            vec![Frame::oracle_person_cup(&[1], [0.2, 0.9, 0.6])],
            &[1, 2, 3, 20],
        );
        assert_metrics(m[0], [1.0, 1.0, 1.0, 1.0]);
        assert_metrics(m[1], [1.0, 0.5, 0.5, 2.0 / 3.0]);
        assert_metrics(m[2], [1.0, 0.5, 0.5, 2.0 / 3.0]);
        // k beyond the human's 3 entries takes them all.
        assert_metrics(m[3], [1.0, 0.5, 0.5, 2.0 / 3.0]);
    }

    #[test]
    fn positives_outside_the_top_k_still_count() {
        // next_to and hold are both true; top-1 is next_to: 1 hit of 2 positives.
        let m = evaluate(
            vec![Frame::oracle_person_cup(&[0, 1], [0.9, 0.8, 0.1])],
            &[1, 2],
        );
        assert_metrics(m[0], [0.5, 1.0, 0.5, 2.0 / 3.0]);
        assert_metrics(m[1], [1.0, 1.0, 1.0, 1.0]);
    }

    #[test]
    fn ranking_uses_confidences_but_prediction_the_raw_probability() {
        // One human, two cups. Cup A (true hold) is detected at confidence 0.5, so its hold
        // scores 0.8 · 0.5 = 0.4 and ranks below cup B's false lift at 0.45 · 1; top-1 is that
        // lift, which is not predicted (0.45 < 0.5): 0 hits, 0 predicted. Precision: nobody
        // predicted and the top-1 holds no positive → undefined.
        let frame = Frame::default()
            .gt_box(PERSON, slot(0))
            .gt_box(CUP, slot(1))
            .gt_box(CUP, slot(2))
            .gt_pair([0, 1], &[1])
            .gt_pair([0, 2], &[])
            .det_box(PERSON, slot(0), 1.0)
            .det_box(CUP, slot(1), 0.5)
            .det_box(CUP, slot(2), 1.0)
            .det_pair([0, 1], [0.0, 0.8, 0.0])
            .det_pair([0, 2], [0.0, 0.0, 0.45]);
        let m = evaluate(vec![frame], &[1, 2]);
        assert_metrics(m[0], [0.0, f64::NAN, 0.0, 0.0]);
        // Top-2 reaches the hold: predicted (0.8 ≥ 0.5) and true.
        assert_metrics(m[1], [1.0, 1.0, 1.0, 1.0]);
    }

    #[test]
    fn precision_is_zero_when_positives_in_the_top_k_are_all_missed() {
        // The true hold ranks first at 0.4: not predicted, but a positive in the top-1.
        let m = evaluate(vec![Frame::oracle_person_cup(&[1], [0.1, 0.4, 0.0])], &[1]);
        assert_metrics(m[0], [0.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn a_ground_truth_pair_is_matched_once() {
        // Two person boxes on the same person, both paired with the cup. The better-overlapping
        // second detection is processed later but the GT pair is taken by the first one, so the
        // second's (correct) hold counts as a false alarm.
        let frame = Frame::default()
            .gt_box(PERSON, slot(0))
            .gt_box(CUP, slot(1))
            .gt_pair([0, 1], &[1])
            .det_box(PERSON, [0.0, 0.0, 10.0, 9.0], 1.0)
            .det_box(PERSON, slot(0), 1.0)
            .det_box(CUP, slot(1), 1.0)
            .det_pair([0, 2], [0.0, 0.9, 0.0])
            .det_pair([1, 2], [0.0, 0.8, 0.0]);
        let m = evaluate(vec![frame], &[1]);
        // Human 0: hit (R 1, P 1, A 1, F1 1). Human 1: no positives, one false alarm (P 0, A 0,
        // F1 0). Frame means: R 1 (human 1 has no positives), P 0.5, A 0.5, F1 0.5.
        assert_metrics(m[0], [1.0, 0.5, 0.5, 0.5]);
    }

    #[test]
    fn best_overlap_wins_among_candidate_ground_truth_pairs() {
        // Two GT persons overlapping the detected person box; it matches the one with the larger
        // min(IoU_s, IoU_o), whose labels say lift rather than hold.
        let frame = Frame::default()
            .gt_box(PERSON, [0.0, 0.0, 10.0, 7.0]) // IoU 0.7 with the detection
            .gt_box(PERSON, [0.0, 0.0, 10.0, 9.0]) // IoU 0.9
            .gt_box(CUP, slot(1))
            .gt_pair([0, 2], &[1])
            .gt_pair([1, 2], &[2])
            .det_box(PERSON, slot(0), 1.0)
            .det_box(CUP, slot(1), 1.0)
            .det_pair([0, 1], [0.0, 0.6, 0.9]);
        let m = evaluate(vec![frame], &[1]);
        assert_metrics(m[0], [1.0, 1.0, 1.0, 1.0]);
    }

    #[test]
    fn frames_without_detected_pairs_contribute_zeros_per_ground_truth_human() {
        let perfect = Frame::oracle_person_cup(&[1], [0.0, 0.9, 0.0]);
        // Two GT humans (three GT pairs), nothing detected.
        let missed = Frame::default()
            .gt_box(PERSON, slot(0))
            .gt_box(PERSON, slot(1))
            .gt_box(CUP, slot(2))
            .gt_box(CUP, slot(3))
            .gt_pair([0, 2], &[1])
            .gt_pair([0, 3], &[0])
            .gt_pair([1, 3], &[])
            .det_box(CUP, slot(2), 1.0);
        let m = evaluate(vec![perfect, missed], &[5]);
        // recall (1 + 0 + 0) / 3; precision only from the first frame; accuracy, F1 like recall.
        assert_metrics(m[0], [1.0 / 3.0, 1.0, 1.0 / 3.0, 1.0 / 3.0]);
    }

    #[test]
    fn frames_where_nothing_is_defined_are_left_out_of_the_mean() {
        // The second frame's only human has no positives and predicts nothing: all NaN.
        let perfect = Frame::oracle_person_cup(&[1], [0.0, 0.9, 0.0]);
        let nothing = Frame::oracle_person_cup(&[], [0.1, 0.2, 0.3]);
        let m = evaluate(vec![perfect, nothing], &[3]);
        assert_metrics(m[0], [1.0, 1.0, 1.0, 1.0]);
        // Alone it leaves every metric undefined.
        let m = evaluate(vec![Frame::oracle_person_cup(&[], [0.1, 0.2, 0.3])], &[3]);
        assert_metrics(m[0], [f64::NAN; 4]);
    }

    #[test]
    fn humans_are_evaluated_separately_and_averaged_per_frame() {
        // Human A hits hold; human B misses its true next_to (predicts lift instead).
        let frame = Frame::default()
            .gt_box(PERSON, slot(0))
            .gt_box(CUP, slot(1))
            .gt_box(PERSON, slot(2))
            .gt_box(CUP, slot(3))
            .gt_pair([0, 1], &[1])
            .gt_pair([2, 3], &[0])
            .det_box(PERSON, slot(0), 1.0)
            .det_box(CUP, slot(1), 1.0)
            .det_box(PERSON, slot(2), 1.0)
            .det_box(CUP, slot(3), 1.0)
            .det_pair([0, 1], [0.0, 0.9, 0.0])
            .det_pair([2, 3], [0.3, 0.0, 0.7]);
        let m = evaluate(vec![frame], &[1]);
        // A: R 1, P 1, A 1, F1 1. B: R 0, P 0, A 0, F1 0.
        assert_metrics(m[0], [0.5, 0.5, 0.5, 0.5]);
    }

    #[test]
    fn pairs_gone_at_the_anticipated_frame_are_dropped() {
        // The human's pair with cup 2 no longer exists; its confident false lift is not counted.
        let frame = Frame::default()
            .gt_box(PERSON, slot(0))
            .gt_box(CUP, slot(1))
            .gt_box(CUP, slot(2))
            .gt_pair([0, 1], &[1])
            .gt_pair([0, 2], &[])
            .exist_mask(&[true, false])
            .det_box(PERSON, slot(0), 1.0)
            .det_box(CUP, slot(1), 1.0)
            .det_box(CUP, slot(2), 1.0)
            .det_pair([0, 1], [0.0, 0.6, 0.0])
            .det_pair([0, 2], [0.0, 0.0, 0.99]);
        let m = evaluate(vec![frame], &[1]);
        assert_metrics(m[0], [1.0, 1.0, 1.0, 1.0]);
        // A human whose only pair is gone is left out: nothing defined in that frame.
        let gone = Frame::oracle_person_cup(&[1], [0.0, 0.0, 0.99]).exist_mask(&[false]);
        let m = evaluate(vec![gone], &[1]);
        assert_metrics(m[0], [f64::NAN; 4]);
    }
}

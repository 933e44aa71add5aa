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

#[cfg(test)]
mod tests {
    use super::*;

    use crate::test_frames::*;

    fn evaluate(frames: Vec<Frame>) -> MapReport {
        evaluate_with(frames, &MapOptions::default())
    }

    fn evaluate_with(frames: Vec<Frame>, options: &MapOptions) -> MapReport {
        let set = ResultSet::new(frames.into_iter().map(Frame::build).collect()).unwrap();
        triplet_map(&set, options)
    }

    fn class_ap(report: &MapReport, subject: u32, predicate: usize, object: u32) -> f64 {
        let class = TripletClass {
            subject,
            predicate,
            object,
        };
        report
            .classes
            .iter()
            .find(|c| c.class == class)
            .map(|c| c.ap)
            .unwrap_or_else(|| panic!("no class {class:?} in {report:?}"))
    }

    fn assert_near(actual: f64, expected: f64) {
        assert!(
            (actual - expected).abs() < 1e-12,
            "got {actual}, expected {expected}"
        );
    }

    #[test]
    fn eleven_point_ap_cases_of_the_notes() {
        // Recall .5,.5,1, precision 1,.5,2/3: six points at 1, five at 2/3.
        assert_near(
            voc07_ap(&[true, false, true], 2),
            (6.0 + 5.0 * 2.0 / 3.0) / 11.0,
        );
        assert_near(voc07_ap(&[true, false, true], 2), 0.848_484_848_484_848_5);
        // Recall reaches exactly 0.3 = 3/10, which is below the 0.30000000000000004 point.
        assert_near(voc07_ap(&[true, true, true, false], 10), 3.0 / 11.0);
        // Precision .5 up to recall 1/3 (points 0, .1, .2, .3), then .4 up to 2/3 (.4, .5, .6).
        assert_near(
            voc07_ap(&[false, true, false, false, true], 3),
            (4.0 * 0.5 + 3.0 * 0.4) / 11.0,
        );
        assert_near(
            voc07_ap(&[false, true, false, false, true], 3),
            0.290_909_090_909_090_9,
        );
        assert_eq!(voc07_ap(&[false, false], 1), 0.0);
        assert_eq!(voc07_ap(&[], 4), 0.0);
        // A recall of exactly 0.5 does reach the 0.5 point (5 × 0.1 rounds to 0.5).
        assert_near(voc07_ap(&[true], 2), 6.0 / 11.0);
    }

    #[test]
    fn perfect_oracle_gives_one() {
        let report = evaluate(vec![
            Frame::oracle_person_cup(&[1], [0.1, 0.9, 0.2]),
            Frame::oracle_person_cup(&[0, 1], [0.8, 0.7, 0.1]),
        ]);
        // Classes: hold(cup) with 2 GT and next_to(cup) with 1; lift(cup) has no GT.
        assert_eq!(report.classes.len(), 2);
        assert_eq!(
            report.classes[0].class.predicate, 1,
            "first appearance order"
        );
        assert_eq!(report.classes[0].gt_count, 2);
        // hold: candidates .9 (TP), .7 (TP) → AP 1. next_to: .8 (TP), .1 (FP, first frame) → 1.
        assert_near(class_ap(&report, PERSON, 1, CUP), 1.0);
        assert_near(class_ap(&report, PERSON, 0, CUP), 1.0);
        assert_near(report.map_full, 1.0);
        assert_near(report.map_rare, 1.0);
        assert!(report.map_non_rare.is_nan(), "no class has 25 instances");
    }

    #[test]
    fn false_positive_ranked_first_lowers_ap() {
        // hold(cup): frame 1 predicts hold 0.9 without GT hold (FP), frame 2 holds at 0.6 (TP).
        let report = evaluate(vec![
            Frame::oracle_person_cup(&[0], [0.95, 0.9, 0.0]),
            Frame::oracle_person_cup(&[1], [0.0, 0.6, 0.0]),
        ]);
        // tp [0, 1] with 1 GT: precision 1/2 at recall 1 for all 11 points.
        assert_near(class_ap(&report, PERSON, 1, CUP), 0.5);
    }

    #[test]
    fn frames_without_positive_gt_are_skipped() {
        // The second frame's GT pair has no positive label, so its confident hold prediction
        // would be a false positive — but the frame is not evaluated at all.
        let report = evaluate(vec![
            Frame::oracle_person_cup(&[1], [0.0, 0.5, 0.0]),
            Frame::oracle_person_cup(&[], [0.0, 0.99, 0.0]),
        ]);
        assert_near(class_ap(&report, PERSON, 1, CUP), 1.0);
        // Counter-check: with a positive (of another class) in that frame, the FP counts.
        let report = evaluate(vec![
            Frame::oracle_person_cup(&[1], [0.0, 0.5, 0.0]),
            Frame::oracle_person_cup(&[0], [0.0, 0.99, 0.0]),
        ]);
        assert_near(class_ap(&report, PERSON, 1, CUP), 0.5);
    }

    #[test]
    fn frames_without_detections_only_add_ground_truth() {
        let undetected = Frame::default()
            .gt_box(PERSON, slot(0))
            .gt_box(CUP, slot(1))
            .gt_pair([0, 1], &[1]);
        let report = evaluate(vec![
            Frame::oracle_person_cup(&[1], [0.0, 0.7, 0.0]),
            undetected,
        ]);
        // tp [1] with 2 GT: recall 0.5, precision 1 → 6/11.
        assert_near(class_ap(&report, PERSON, 1, CUP), 6.0 / 11.0);
    }

    #[test]
    fn duplicate_hits_on_one_ground_truth_all_count() {
        // Two GT hold(cup) pairs: one detected twice (two person boxes on the same person),
        // the other once at a lower score. No duplicate suppression: tp [1, 1, 1] → AP 1, where a
        // textbook AP (second hit a false positive: [1, 0, 1]) would give 28/33.
        let frame = Frame::default()
            .gt_box(PERSON, slot(0))
            .gt_box(CUP, slot(1))
            .gt_box(PERSON, slot(2))
            .gt_box(CUP, slot(3))
            .gt_pair([0, 1], &[1])
            .gt_pair([2, 3], &[1])
            .det_box(PERSON, slot(0), 1.0)
            .det_box(PERSON, [0.0, 0.0, 10.0, 9.0], 1.0) // IoU 0.9 with the same person
            .det_box(CUP, slot(1), 1.0)
            .det_box(PERSON, slot(2), 1.0)
            .det_box(CUP, slot(3), 1.0)
            .det_pair([0, 2], [0.0, 0.9, 0.0])
            .det_pair([1, 2], [0.0, 0.8, 0.0])
            .det_pair([3, 4], [0.0, 0.7, 0.0]);
        let report = evaluate(vec![frame]);
        assert_near(class_ap(&report, PERSON, 1, CUP), 1.0);
        assert_near(report.map_full, 1.0);
    }

    #[test]
    fn classes_absent_from_the_ground_truth_are_ignored() {
        // hold(bottle) has no GT anywhere: its 0.99 candidate is dropped, not a false positive
        // of any class, and the class is not in the report. lift(cup) has no GT either.
        let frame = Frame::oracle_person_cup(&[1], [0.0, 0.6, 0.9])
            .gt_box(BOTTLE, slot(2))
            .det_box(BOTTLE, slot(2), 1.0)
            .det_pair([0, 2], [0.0, 0.99, 0.0]);
        let report = evaluate(vec![frame]);
        assert_eq!(report.classes.len(), 1);
        assert_near(class_ap(&report, PERSON, 1, CUP), 1.0);
    }

    #[test]
    fn a_candidate_needs_both_boxes_label_and_predicate() {
        // GT hold(cup). Detections: the cup box shifted to IoU exactly 0.5 (still a match), and a
        // wrong-label copy of the person (label 1) with the same box (never a match).
        let frame = Frame::default()
            .gt_box(PERSON, slot(0))
            .gt_box(CUP, slot(1))
            .gt_pair([0, 1], &[1])
            .det_box(PERSON, slot(0), 1.0)
            .det_box(CUP, [20.0, 0.0, 30.0, 5.0], 1.0) // 50 / 100
            .det_box(1, slot(0), 1.0)
            .det_pair([0, 1], [0.0, 0.5, 0.0])
            .det_pair([2, 1], [0.0, 0.9, 0.0]);
        let report = evaluate(vec![frame]);
        // Class (1, hold, cup) has no GT: ignored. The IoU-0.5 pair is a TP.
        assert_near(class_ap(&report, PERSON, 1, CUP), 1.0);
        // Just below 0.5 it is not.
        let frame = Frame::default()
            .gt_box(PERSON, slot(0))
            .gt_box(CUP, slot(1))
            .gt_pair([0, 1], &[1])
            .det_box(PERSON, slot(0), 1.0)
            .det_box(CUP, [20.0, 0.0, 30.0, 4.999], 1.0)
            .det_pair([0, 1], [0.0, 0.5, 0.0]);
        assert_eq!(class_ap(&evaluate(vec![frame]), PERSON, 1, CUP), 0.0);
    }

    #[test]
    fn score_multiplies_the_detection_confidences() {
        // Two frames, each with one GT hold(cup). Frame 1's TP has p 0.9 but confidences 0.5·0.5
        // (score 0.225); frame 2 has an FP hold on a far-away cup at 0.3 · 1 · 1 and its TP at
        // 0.2. Ranking 0.3 (FP), 0.225 (TP), 0.2 (TP): precisions 0, 1/2, 2/3 at recalls 0, .5, 1,
        // so every one of the 11 points takes 2/3.
        let f1 = Frame::default()
            .gt_box(PERSON, slot(0))
            .gt_box(CUP, slot(1))
            .gt_pair([0, 1], &[1])
            .det_box(PERSON, slot(0), 0.5)
            .det_box(CUP, slot(1), 0.5)
            .det_pair([0, 1], [0.0, 0.9, 0.0]);
        let f2 = Frame::oracle_person_cup(&[1], [0.0, 0.2, 0.0])
            .det_box(CUP, slot(5), 1.0)
            .det_pair([0, 2], [0.0, 0.3, 0.0]);
        let report = evaluate(vec![f1, f2]);
        assert_near(class_ap(&report, PERSON, 1, CUP), 2.0 / 3.0);
    }

    #[test]
    fn in_frame_ties_rank_higher_pair_then_higher_predicate_first() {
        let frame = Frame::oracle_person_cup(&[1], [0.5, 0.5, 0.5])
            .det_box(CUP, slot(5), 1.0)
            .det_pair([0, 2], [0.5, 0.5, 0.5])
            .build();
        let order: Vec<(usize, usize)> = ranked_candidates(&frame)
            .iter()
            .map(|c| (c.pair, c.predicate))
            .collect();
        assert_eq!(order, [(1, 2), (1, 1), (1, 0), (0, 2), (0, 1), (0, 0)]);
    }

    /// One GT hold(cup) at slot 0/1, detected with hold probability 0.05, plus `decoys`
    /// person–cup pairs on far-away cups with every probability 0.5 (3 candidates each).
    fn crowded_frame(decoys: usize) -> Frame {
        let mut frame = Frame::oracle_person_cup(&[1], [0.0, 0.05, 0.0]);
        for d in 0..decoys {
            frame = frame
                .det_box(CUP, slot(10 + d), 1.0)
                .det_pair([0, 2 + d], [0.5, 0.5, 0.5]);
        }
        frame
    }

    #[test]
    fn only_the_top_100_candidates_of_a_frame_count() {
        // 33 decoys: 99 candidates at 0.5, so the TP at 0.05 is the 100th of 102 (its pair's two
        // 0.0 candidates come last): kept. hold(cup) ranks 33 FPs then the TP: AP = (1/34) · 11/11.
        let report = evaluate(vec![crowded_frame(33)]);
        assert_near(class_ap(&report, PERSON, 1, CUP), 1.0 / 34.0);
        // 34 decoys: 102 candidates at 0.5 come first, the TP is cut, hold(cup) has only FPs.
        let report = evaluate(vec![crowded_frame(34)]);
        assert_eq!(class_ap(&report, PERSON, 1, CUP), 0.0);
        // With a larger cut it is back (34 of the decoys' hold candidates precede it).
        let options = MapOptions {
            candidates_per_frame: 200,
            ..MapOptions::default()
        };
        let report = evaluate_with(vec![crowded_frame(34)], &options);
        assert_near(class_ap(&report, PERSON, 1, CUP), 1.0 / 35.0);
    }

    #[test]
    fn rare_is_decided_by_counts_in_the_evaluated_set() {
        let hold = || Frame::oracle_person_cup(&[1], [0.0, 0.9, 0.0]);
        let next_to = || Frame::oracle_person_cup(&[0], [0.8, 0.1, 0.0]);
        // 25 hold(cup) instances → Non-Rare; next_to(cup) with 24 → Rare.
        let mut frames: Vec<Frame> = (0..25).map(|_| hold()).collect();
        frames.extend((0..24).map(|_| next_to()));
        let report = evaluate(frames);
        let rare: Vec<(usize, bool)> = report
            .classes
            .iter()
            .map(|c| (c.class.predicate, c.rare))
            .collect();
        assert_eq!(rare, [(1, false), (0, true)]);
        // hold: 25 TPs at 0.9 then 24 FPs at 0.1 → 1. next_to: 24 FPs of the hold frames at 0.0
        // rank after its 24 TPs at 0.8 → 1.
        assert_near(report.map_non_rare, 1.0);
        assert_near(report.map_rare, 1.0);
        // One hold frame fewer: hold(cup) becomes Rare too.
        let mut frames: Vec<Frame> = (0..24).map(|_| hold()).collect();
        frames.extend((0..24).map(|_| next_to()));
        let report = evaluate(frames);
        assert!(report.classes.iter().all(|c| c.rare));
        assert!(report.map_non_rare.is_nan());
    }

    #[test]
    fn pairs_gone_at_the_anticipated_frame_have_no_ground_truth() {
        // Two GT pairs, both hold(cup); the second no longer exists. Its detected pair cannot
        // match any counted triplet, so it is a false positive of hold(cup).
        let frame = Frame::default()
            .gt_box(PERSON, slot(0))
            .gt_box(CUP, slot(1))
            .gt_box(CUP, slot(2))
            .gt_pair([0, 1], &[1])
            .gt_pair([0, 2], &[1])
            .exist_mask(&[true, false])
            .det_box(PERSON, slot(0), 1.0)
            .det_box(CUP, slot(1), 1.0)
            .det_box(CUP, slot(2), 1.0)
            .det_pair([0, 1], [0.0, 0.6, 0.0])
            .det_pair([0, 2], [0.0, 0.9, 0.0]);
        let report = evaluate(vec![frame]);
        assert_eq!(report.classes[0].gt_count, 1);
        assert_near(class_ap(&report, PERSON, 1, CUP), 0.5);
        // A frame whose only positive pair is gone is skipped like one without positives.
        let gone = Frame::oracle_person_cup(&[1], [0.0, 0.9, 0.0]).exist_mask(&[false]);
        let report = evaluate(vec![gone, Frame::oracle_person_cup(&[1], [0.0, 0.2, 0.0])]);
        assert_near(class_ap(&report, PERSON, 1, CUP), 1.0);
    }
}

//! The ST-Gaze / VidHOI per-frame result format (`all_results.json`) and its validation.
//!
//! A result file is a JSON array with one record per evaluated key frame. Each record holds the
//! predictions (detected boxes, their labels and confidences, the human–object pairs and one
//! sigmoid distribution over the C predicates per pair) and the frame's ground truth (boxes,
//! labels, pairs, one 0/1 vector per pair). Oracle mode (boxes from the ground truth) has all
//! confidences 1.0; detection mode has the detector's; anticipation adds `exist_mask`, which says
//! per ground-truth pair whether the pair still exists at the anticipated frame. Other fields
//! (`video_name`, `frame_id`, `change_mask`, `ids_gt`, …) are accepted and not used: ST-Gaze's
//! metrics do not use them either.

use std::collections::HashSet;

use serde::{Deserialize, Deserializer, Serialize};

use crate::error::InputError;

/// An axis-aligned box `[x1, y1, x2, y2]` in pixels (x1 ≤ x2, y1 ≤ y2).
pub type BBox = [f64; 4];

/// One frame of an `all_results.json` file, with the field names of ST-Gaze.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub struct FrameResult {
    /// Detected (or, in oracle mode, ground-truth) boxes.
    pub bboxes: Vec<BBox>,
    /// Object class of each detected box (VidHOI: person 0, bottle 8, cup 24, …).
    pub pred_labels: Vec<u32>,
    /// Detection confidence of each box in [0, 1]; 1.0 in oracle mode.
    pub confidences: Vec<f64>,
    /// Detected human–object pairs as (subject, object) indices into `bboxes`.
    pub pair_idxes: Vec<[usize; 2]>,
    /// Per detected pair, the probability in [0, 1] of each of the C predicates.
    pub interaction_distribution: Vec<Vec<f64>>,
    /// Ground-truth boxes.
    pub bboxes_gt: Vec<BBox>,
    /// Object class of each ground-truth box.
    pub labels_gt: Vec<u32>,
    /// Ground-truth pairs as (subject, object) indices into `bboxes_gt`.
    pub pair_idxes_gt: Vec<[usize; 2]>,
    /// Per ground-truth pair, 1 for each predicate that holds and 0 for the others.
    pub interactions_gt: Vec<Vec<f64>>,
    /// Anticipation only: whether each ground-truth pair still exists at the anticipated frame
    /// (`true`/`false`, or 1/0 as a tensor dump writes it). Absent: every pair exists.
    #[serde(
        default,
        deserialize_with = "deserialize_exist_mask",
        skip_serializing_if = "Option::is_none"
    )]
    pub exist_mask: Option<Vec<bool>>,
}

impl FrameResult {
    /// Whether ground-truth pair `pair` exists at the evaluated frame (always, without a mask).
    pub fn gt_pair_exists(&self, pair: usize) -> bool {
        self.exist_mask
            .as_ref()
            .is_none_or(|mask| mask.get(pair).copied().unwrap_or(true))
    }
}

/// A validated result set: every index in range, every length consistent, every probability in
/// [0, 1], and the same number of predicates in every distribution and ground-truth vector.
#[derive(Debug, Clone, PartialEq)]
pub struct ResultSet {
    frames: Vec<FrameResult>,
    num_predicates: usize,
}

impl ResultSet {
    /// Validates `frames`; the error names the first offending value by its JSON path.
    pub fn new(frames: Vec<FrameResult>) -> Result<Self, InputError> {
        if frames.is_empty() {
            return Err(InputError::invalid(
                "",
                "the result array holds no frame to evaluate",
            ));
        }
        let mut predicates = PredicateCount::default();
        for (index, frame) in frames.iter().enumerate() {
            validate_frame(index, frame, &mut predicates)?;
        }
        Ok(Self {
            frames,
            num_predicates: predicates.count.map_or(0, |(count, _)| count),
        })
    }

    /// Parses and validates the text of an `all_results.json` file.
    pub fn from_json(json: &str) -> Result<Self, InputError> {
        Self::new(InputError::parse_json(json)?)
    }

    /// The frames, in file order.
    pub fn frames(&self) -> &[FrameResult] {
        &self.frames
    }

    /// C, the number of predicates (50 for VidHOI); 0 when no frame has a pair at all.
    pub fn num_predicates(&self) -> usize {
        self.num_predicates
    }
}

/// Intersection over union of two boxes as ST-Gaze computes it: continuous coordinates (no +1),
/// and 0 when the boxes do not overlap.
pub fn iou(a: &BBox, b: &BBox) -> f64 {
    let x1 = a[0].max(b[0]);
    let y1 = a[1].max(b[1]);
    let x2 = a[2].min(b[2]);
    let y2 = a[3].min(b[3]);
    let intersection = (x2 - x1).max(0.0) * (y2 - y1).max(0.0);
    if intersection == 0.0 {
        return 0.0;
    }
    let area_a = (a[2] - a[0]) * (a[3] - a[1]);
    let area_b = (b[2] - b[0]) * (b[3] - b[1]);
    intersection / (area_a + area_b - intersection)
}

/// The number of predicates seen so far and the path of the first vector that fixed it.
#[derive(Default)]
struct PredicateCount {
    count: Option<(usize, String)>,
}

impl PredicateCount {
    fn check(&mut self, path: String, len: usize) -> Result<(), InputError> {
        match &self.count {
            None => {
                self.count = Some((len, path));
                Ok(())
            }
            Some((count, _)) if *count == len => Ok(()),
            Some((count, first)) => Err(InputError::invalid(
                path,
                format!("has {len} predicates, but {first} has {count}"),
            )),
        }
    }
}

fn validate_frame(
    index: usize,
    frame: &FrameResult,
    predicates: &mut PredicateCount,
) -> Result<(), InputError> {
    let at = |field: &str| format!("[{index}].{field}");

    // Predictions.
    let boxes = frame.bboxes.len();
    same_len(at("pred_labels"), frame.pred_labels.len(), "bboxes", boxes)?;
    same_len(at("confidences"), frame.confidences.len(), "bboxes", boxes)?;
    validate_boxes(&at("bboxes"), &frame.bboxes)?;
    for (i, &confidence) in frame.confidences.iter().enumerate() {
        unit_interval(format!("{}[{i}]", at("confidences")), confidence)?;
    }
    validate_pairs(&at("pair_idxes"), &frame.pair_idxes, "bboxes", boxes)?;
    same_len(
        at("interaction_distribution"),
        frame.interaction_distribution.len(),
        "pair_idxes",
        frame.pair_idxes.len(),
    )?;
    for (i, row) in frame.interaction_distribution.iter().enumerate() {
        let row_path = format!("{}[{i}]", at("interaction_distribution"));
        predicates.check(row_path.clone(), row.len())?;
        for (c, &p) in row.iter().enumerate() {
            unit_interval(format!("{row_path}[{c}]"), p)?;
        }
    }

    // Ground truth.
    let gt_boxes = frame.bboxes_gt.len();
    same_len(
        at("labels_gt"),
        frame.labels_gt.len(),
        "bboxes_gt",
        gt_boxes,
    )?;
    validate_boxes(&at("bboxes_gt"), &frame.bboxes_gt)?;
    validate_pairs(
        &at("pair_idxes_gt"),
        &frame.pair_idxes_gt,
        "bboxes_gt",
        gt_boxes,
    )?;
    same_len(
        at("interactions_gt"),
        frame.interactions_gt.len(),
        "pair_idxes_gt",
        frame.pair_idxes_gt.len(),
    )?;
    for (i, row) in frame.interactions_gt.iter().enumerate() {
        let row_path = format!("{}[{i}]", at("interactions_gt"));
        predicates.check(row_path.clone(), row.len())?;
        for (c, &value) in row.iter().enumerate() {
            // ST-Gaze's mAP counts a positive where the value is ≥ 1 and its top-k where it is
            // non-zero; only 0/1 labels make the two agree.
            if value != 0.0 && value != 1.0 {
                return Err(InputError::invalid(
                    format!("{row_path}[{c}]"),
                    format!("ground-truth label {value} is neither 0 nor 1"),
                ));
            }
        }
    }
    if let Some(mask) = &frame.exist_mask {
        same_len(
            at("exist_mask"),
            mask.len(),
            "pair_idxes_gt",
            frame.pair_idxes_gt.len(),
        )?;
    }
    Ok(())
}

fn same_len(path: String, len: usize, other: &str, other_len: usize) -> Result<(), InputError> {
    if len == other_len {
        Ok(())
    } else {
        Err(InputError::invalid(
            path,
            format!("has {len} entries, but {other} has {other_len}"),
        ))
    }
}

fn unit_interval(path: String, value: f64) -> Result<(), InputError> {
    if (0.0..=1.0).contains(&value) {
        Ok(())
    } else {
        Err(InputError::invalid(
            path,
            format!("{value} is not a probability in [0, 1]"),
        ))
    }
}

fn validate_boxes(path: &str, boxes: &[BBox]) -> Result<(), InputError> {
    for (i, b) in boxes.iter().enumerate() {
        if b.iter().any(|c| !c.is_finite()) || b[2] < b[0] || b[3] < b[1] {
            return Err(InputError::invalid(
                format!("{path}[{i}]"),
                format!(
                    "box {b:?} is not [x1, y1, x2, y2] with x1 <= x2 and y1 <= y2 (finite pixels)"
                ),
            ));
        }
    }
    Ok(())
}

fn validate_pairs(
    path: &str,
    pairs: &[[usize; 2]],
    boxes_field: &str,
    boxes: usize,
) -> Result<(), InputError> {
    for (i, pair) in pairs.iter().enumerate() {
        for (side, &index) in pair.iter().enumerate() {
            if index >= boxes {
                return Err(InputError::invalid(
                    format!("{path}[{i}][{side}]"),
                    format!("box index {index} is out of range ({boxes_field} has {boxes} boxes)"),
                ));
            }
        }
    }
    Ok(())
}

/// The distinct subjects (box indices) of `pairs`, in order of first appearance.
pub(crate) fn distinct_subjects(pairs: &[[usize; 2]]) -> Vec<usize> {
    let mut seen = HashSet::new();
    pairs
        .iter()
        .map(|pair| pair[0])
        .filter(|&subject| seen.insert(subject))
        .collect()
}

/// `exist_mask` entries as ST-Gaze writes them (`true`/`false`) or as a tensor dump does (1/0).
fn deserialize_exist_mask<'de, D: Deserializer<'de>>(
    deserializer: D,
) -> Result<Option<Vec<bool>>, D::Error> {
    let flags: Option<Vec<ExistFlag>> = Option::deserialize(deserializer)?;
    Ok(flags.map(|flags| flags.into_iter().map(|flag| flag.0).collect()))
}

/// One `exist_mask` entry.
struct ExistFlag(bool);

impl<'de> Deserialize<'de> for ExistFlag {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct FlagVisitor;
        impl serde::de::Visitor<'_> for FlagVisitor {
            type Value = ExistFlag;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("true, false, 1 or 0")
            }
            fn visit_bool<E: serde::de::Error>(self, v: bool) -> Result<ExistFlag, E> {
                Ok(ExistFlag(v))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<ExistFlag, E> {
                match v {
                    0 => Ok(ExistFlag(false)),
                    1 => Ok(ExistFlag(true)),
                    _ => Err(E::invalid_value(serde::de::Unexpected::Unsigned(v), &self)),
                }
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<ExistFlag, E> {
                match v {
                    0 => Ok(ExistFlag(false)),
                    1 => Ok(ExistFlag(true)),
                    _ => Err(E::invalid_value(serde::de::Unexpected::Signed(v), &self)),
                }
            }
        }
        deserializer.deserialize_any(FlagVisitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame_json(extra: &str) -> String {
        format!(
            r#"{{"bboxes":[[0,0,10,10],[20,0,30,10]],"pred_labels":[0,24],"confidences":[1.0,1.0],
               "pair_idxes":[[0,1]],"interaction_distribution":[[0.9,0.1]],
               "bboxes_gt":[[0,0,10,10],[20,0,30,10]],"labels_gt":[0,24],"pair_idxes_gt":[[0,1]],
               "interactions_gt":[[1,0]]{extra}}}"#
        )
    }

    #[test]
    fn iou_is_continuous_without_plus_one() {
        // Two 10×10 boxes overlapping in a 5×10 strip: 50 / (100 + 100 − 50).
        assert_eq!(
            iou(&[0.0, 0.0, 10.0, 10.0], &[5.0, 0.0, 15.0, 10.0]),
            1.0 / 3.0
        );
        assert_eq!(iou(&[0.0, 0.0, 10.0, 10.0], &[10.0, 0.0, 20.0, 10.0]), 0.0);
        assert_eq!(iou(&[0.0, 0.0, 10.0, 10.0], &[0.0, 0.0, 10.0, 10.0]), 1.0);
    }

    #[test]
    fn parses_st_gaze_records_and_ignores_other_fields() {
        let json = format!(
            "[{}]",
            frame_json(r#","video_name":"0001/2793806282","frame_id":"000031","ids_gt":[3,4]"#)
        );
        let set = ResultSet::from_json(&json).unwrap();
        assert_eq!(set.frames().len(), 1);
        assert_eq!(set.num_predicates(), 2);
        assert!(set.frames()[0].gt_pair_exists(0));
    }

    #[test]
    fn exist_mask_accepts_bools_and_zero_one() {
        let json = format!(
            "[{},{}]",
            frame_json(r#","exist_mask":[false]"#),
            frame_json(r#","exist_mask":[1]"#)
        );
        let set = ResultSet::from_json(&json).unwrap();
        assert!(!set.frames()[0].gt_pair_exists(0));
        assert!(set.frames()[1].gt_pair_exists(0));
        let err =
            ResultSet::from_json(&format!("[{}]", frame_json(r#","exist_mask":[2]"#))).unwrap_err();
        assert_eq!(err.path(), "[0].exist_mask[0]");
    }

    #[test]
    fn type_errors_name_their_json_path() {
        let good = frame_json("");
        let bad = good.replace(r#""pair_idxes":[[0,1]]"#, r#""pair_idxes":[[0,"one"]]"#);
        let err = ResultSet::from_json(&format!("[{good},{bad}]")).unwrap_err();
        assert_eq!(err.path(), "[1].pair_idxes[0][1]");
        assert!(
            err.to_string()
                .starts_with("[1].pair_idxes[0][1]: invalid type")
        );
        let missing = good.replace(r#""labels_gt":[0,24],"#, "");
        let err = ResultSet::from_json(&format!("[{missing}]")).unwrap_err();
        assert!(
            err.to_string().contains("missing field `labels_gt`"),
            "{err}"
        );
    }

    #[test]
    fn content_errors_name_their_json_path() {
        let good = frame_json("");
        let cases = [
            (
                good.replace(
                    "[[0,1]],\"interaction_distribution\"",
                    "[[0,2]],\"interaction_distribution\"",
                ),
                "[0].pair_idxes[0][1]",
            ),
            (
                good.replace("[[0.9,0.1]]", "[[0.9,1.5]]"),
                "[0].interaction_distribution[0][1]",
            ),
            // The first vector read fixes C; the disagreeing one is reported.
            (
                good.replace("[[0.9,0.1]]", "[[0.9]]"),
                "[0].interactions_gt[0]",
            ),
            (
                good.replace("[[0.9,0.1]]", "[]"),
                "[0].interaction_distribution",
            ),
            (good.replace("[1.0,1.0]", "[1.0]"), "[0].confidences"),
            (
                good.replace("[[1,0]]", "[[1,0.5]]"),
                "[0].interactions_gt[0][1]",
            ),
            (
                good.replace("[[1,0]]", "[[1,0,0]]"),
                "[0].interactions_gt[0]",
            ),
            (
                good.replace(r#""bboxes":[[0,0,10,10]"#, r#""bboxes":[[10,0,0,10]"#),
                "[0].bboxes[0]",
            ),
            (frame_json(r#","exist_mask":[true,true]"#), "[0].exist_mask"),
        ];
        for (json, path) in cases {
            let err = ResultSet::from_json(&format!("[{json}]")).unwrap_err();
            assert_eq!(err.path(), path, "{err}");
            assert!(err.to_string().starts_with(path), "{err}");
        }
    }

    #[test]
    fn predicate_count_must_agree_across_frames() {
        let good = frame_json("");
        let three = good
            .replace("[[0.9,0.1]]", "[[0.9,0.1,0.2]]")
            .replace("[[1,0]]", "[[1,0,0]]");
        let err = ResultSet::from_json(&format!("[{good},{three}]")).unwrap_err();
        assert_eq!(err.path(), "[1].interaction_distribution[0]");
        assert!(
            err.to_string()
                .contains("[0].interaction_distribution[0] has 2"),
            "{err}"
        );
    }

    #[test]
    fn empty_and_broken_documents_are_errors() {
        assert!(ResultSet::from_json("[]").is_err());
        let err = ResultSet::from_json("{\"bboxes\":[]}").unwrap_err();
        assert!(err.to_string().contains("expected a sequence"), "{err}");
        assert!(ResultSet::from_json(&format!("[{}] x", frame_json(""))).is_err());
    }
}

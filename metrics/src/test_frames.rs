//! Test helpers: result frames built piece by piece.

use crate::results::{BBox, FrameResult};

pub const PERSON: u32 = 0;
pub const CUP: u32 = 24;
pub const BOTTLE: u32 = 8;
/// Predicates in these tests: 0 "next_to", 1 "hold", 2 "lift".
pub const C: usize = 3;

/// A frame built piece by piece; `ResultSet::new` validates it.
#[derive(Default)]
pub struct Frame(FrameResultBuilder);

#[derive(Default)]
pub struct FrameResultBuilder {
    bboxes: Vec<BBox>,
    pred_labels: Vec<u32>,
    confidences: Vec<f64>,
    pair_idxes: Vec<[usize; 2]>,
    interaction_distribution: Vec<Vec<f64>>,
    bboxes_gt: Vec<BBox>,
    labels_gt: Vec<u32>,
    pair_idxes_gt: Vec<[usize; 2]>,
    interactions_gt: Vec<Vec<f64>>,
    exist_mask: Option<Vec<bool>>,
}

/// The i-th of a row of disjoint 10×10 boxes.
pub fn slot(i: usize) -> BBox {
    let x = 20.0 * i as f64;
    [x, 0.0, x + 10.0, 10.0]
}

impl Frame {
    pub fn gt_box(mut self, label: u32, b: BBox) -> Self {
        self.0.bboxes_gt.push(b);
        self.0.labels_gt.push(label);
        self
    }
    pub fn gt_pair(mut self, pair: [usize; 2], positives: &[usize]) -> Self {
        let mut labels = vec![0.0; C];
        for &c in positives {
            labels[c] = 1.0;
        }
        self.0.pair_idxes_gt.push(pair);
        self.0.interactions_gt.push(labels);
        self
    }
    pub fn exist_mask(mut self, mask: &[bool]) -> Self {
        self.0.exist_mask = Some(mask.to_vec());
        self
    }
    pub fn det_box(mut self, label: u32, b: BBox, confidence: f64) -> Self {
        self.0.bboxes.push(b);
        self.0.pred_labels.push(label);
        self.0.confidences.push(confidence);
        self
    }
    pub fn det_pair(mut self, pair: [usize; 2], distribution: [f64; C]) -> Self {
        self.0.pair_idxes.push(pair);
        self.0.interaction_distribution.push(distribution.to_vec());
        self
    }
    /// A person at slot 0 and a cup at slot 1 with GT `positives`, detected exactly (oracle).
    pub fn oracle_person_cup(positives: &[usize], distribution: [f64; C]) -> Self {
        Frame::default()
            .gt_box(PERSON, slot(0))
            .gt_box(CUP, slot(1))
            .gt_pair([0, 1], positives)
            .det_box(PERSON, slot(0), 1.0)
            .det_box(CUP, slot(1), 1.0)
            .det_pair([0, 1], distribution)
    }
    pub fn build(self) -> FrameResult {
        let b = self.0;
        FrameResult {
            bboxes: b.bboxes,
            pred_labels: b.pred_labels,
            confidences: b.confidences,
            pair_idxes: b.pair_idxes,
            interaction_distribution: b.interaction_distribution,
            bboxes_gt: b.bboxes_gt,
            labels_gt: b.labels_gt,
            pair_idxes_gt: b.pair_idxes_gt,
            interactions_gt: b.interactions_gt,
            exist_mask: b.exist_mask,
        }
    }
}

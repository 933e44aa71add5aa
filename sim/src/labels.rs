//! Ground-truth human–object interaction labels, computed every frame for every human–object
//! pair by these rules (VidHOI predicate names):
//!
//! - `next_to`: the horizontal distance between the human's torso axis and the object's axis is
//!   at most [`NEXT_TO_DISTANCE`] (0.6 m: standing at the table in front of it);
//! - `hold`: the object is attached to the human's hand (from the scripted `grab` until
//!   `release`).
//!
//! Other VidHOI predicates (`look_at`, `in_front_of`, …) are not produced yet.

use serde::Serialize;

use crate::camera::Observation;

/// Largest torso–object horizontal distance for `next_to` (m).
pub const NEXT_TO_DISTANCE: f64 = 0.6;

/// One ground-truth interaction.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct HoiLabel {
    /// Track id of the human.
    pub human: u32,
    /// Track id of the object.
    pub object: u32,
    /// Class of the object.
    pub object_class: String,
    /// The predicate (`next_to`, `hold`).
    pub interaction: String,
}

/// Pose features of a person, as the camera reports them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PoseFeatures {
    /// Hand height above the floor (m).
    pub hand_height_m: f64,
    /// Horizontal distance from the torso axis to the hand (m).
    pub reach_m: f64,
}

/// One line of a `hoi-bt sim --record` file: a frame's observation and its labels.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameRecord {
    /// Frame number.
    pub frame: u64,
    /// The camera's observation.
    pub observation: Observation,
    /// Ground-truth labels of the frame.
    pub labels: Vec<HoiLabel>,
}

impl FrameRecord {
    /// The record as one JSON line (no trailing newline).
    pub fn to_json_line(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string(self)
    }
}

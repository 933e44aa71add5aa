//! The frames of a `hoi-bt sim --record` file, as perception reads them: one JSON object per
//! line with the camera's observation (boxes, track ids, classes, appearance ids, pose features)
//! and the frame's ground-truth HOI labels. The field names are those `hoi_sim::labels::FrameRecord`
//! writes; this crate does not depend on the simulator, so it reads them on its own.

use serde::Deserialize;

/// A box in pixels.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub struct PixelBox {
    /// Left edge (px).
    pub x_min: f64,
    /// Top edge (px).
    pub y_min: f64,
    /// Right edge (px).
    pub x_max: f64,
    /// Bottom edge (px).
    pub y_max: f64,
}

impl PixelBox {
    /// `[x1, y1, x2, y2]`.
    pub fn to_array(&self) -> [f64; 4] {
        [self.x_min, self.y_min, self.x_max, self.y_max]
    }
}

/// A person's pose features as the camera reports them.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub struct PoseFeatures {
    /// Hand height above the floor (m).
    pub hand_height_m: f64,
    /// Horizontal distance from the torso axis to the hand (m).
    pub reach_m: f64,
}

/// One thing in view.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct EntityObservation {
    /// Stable track id.
    pub track_id: u32,
    /// Class (`person`, `cup`, `bottle`, …).
    pub class: String,
    /// Appearance id (what a re-identification model would compute).
    pub appearance_id: u32,
    /// Box in the image.
    pub bbox: PixelBox,
    /// Pose features (persons only).
    #[serde(default)]
    pub pose: Option<PoseFeatures>,
}

impl EntityObservation {
    /// Whether this is a person (a subject of HOI pairs).
    pub fn is_person(&self) -> bool {
        self.class == "person"
    }
}

/// One camera frame.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Observation {
    /// Simulated time (s).
    pub time_s: f64,
    /// Everything in view.
    pub entities: Vec<EntityObservation>,
}

impl Observation {
    /// The entity with track id `track`, if in view.
    pub fn entity(&self, track: u32) -> Option<&EntityObservation> {
        self.entities.iter().find(|e| e.track_id == track)
    }
}

/// One ground-truth interaction.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
pub struct HoiLabel {
    /// Track id of the human.
    pub human: u32,
    /// Track id of the object.
    pub object: u32,
    /// Class of the object.
    pub object_class: String,
    /// Predicate name (`next_to`, `hold`).
    pub interaction: String,
}

/// One line of a record file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct FrameRecord {
    /// Frame number.
    pub frame: u64,
    /// The camera's observation.
    pub observation: Observation,
    /// Ground-truth labels.
    pub labels: Vec<HoiLabel>,
}

/// A record file that cannot be read.
#[derive(Debug, thiserror::Error)]
#[error("line {line}: {source}")]
pub struct RecordParseError {
    /// 1-based line number.
    pub line: usize,
    /// What serde said.
    #[source]
    pub source: serde_json::Error,
}

/// Parses the text of a record file (JSON lines; blank lines skipped).
pub fn parse_records(text: &str) -> Result<Vec<FrameRecord>, RecordParseError> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            serde_json::from_str(l).map_err(|source| RecordParseError { line: i + 1, source })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_recorded_line_parses() {
        let line = r#"{"frame":3,"observation":{"time_s":0.3,"entities":[{"track_id":2,"class":"cup","appearance_id":7,"bbox":{"x_min":1.0,"y_min":2.0,"x_max":3.0,"y_max":4.0},"pose":null},{"track_id":101,"class":"person","appearance_id":9,"bbox":{"x_min":0.0,"y_min":0.0,"x_max":5.0,"y_max":6.0},"pose":{"hand_height_m":1.0,"reach_m":0.25}}]},"labels":[{"human":101,"object":2,"object_class":"cup","interaction":"next_to"}]}"#;
        let records = parse_records(&format!("{line}\n\n{line}\n")).unwrap();
        assert_eq!(records.len(), 2);
        assert_eq!(records[0].observation.entities[1].pose.unwrap().reach_m, 0.25);
        assert!(records[0].observation.entity(101).unwrap().is_person());
        let err = parse_records("{}\n").unwrap_err();
        assert_eq!(err.line, 1);
    }
}

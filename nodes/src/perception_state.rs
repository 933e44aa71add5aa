//! [`PerceptionState`]: the resource through which HOI nodes see perception.

use std::time::Duration;

use hoi_perception::wire::prediction_from_json;
use hoi_perception::{
    Health, HoiPrediction, ObjectInstance, Perception, PerceptionFrame, TrackedObject,
};

/// The latest predictions and object poses, as of the last perception step. The run loop
/// inserts it into the tree's resources and fills it at every perception step
/// ([`PerceptionState::step`]); tree tests fill it with [`PerceptionState::set_predictions`].
#[derive(Debug, Clone, PartialEq)]
pub struct PerceptionState {
    /// The local (simulated) time of the last update.
    pub time: Duration,
    /// The source's health at the last update.
    pub health: Health,
    /// The latest prediction per (human, object, predicate, horizon).
    pub predictions: Vec<HoiPrediction>,
    /// The latest pose per object.
    pub objects: Vec<TrackedObject>,
}

impl Default for PerceptionState {
    /// Nothing perceived yet: no predictions and health [`Health::Lost`].
    fn default() -> Self {
        PerceptionState {
            time: Duration::ZERO,
            health: Health::Lost,
            predictions: Vec::new(),
            objects: Vec::new(),
        }
    }
}

impl PerceptionState {
    /// Nothing perceived yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Takes one step's frame and the source's health.
    pub fn update(&mut self, frame: PerceptionFrame, health: Health) {
        self.time = frame.time;
        self.health = health;
        self.predictions = frame.predictions;
        self.objects = frame.objects;
    }

    /// Steps `source` at `now` and takes its frame and health.
    pub fn step(&mut self, source: &mut dyn Perception, now: Duration) {
        let frame = source.step(now);
        let health = source.health(now);
        self.update(frame, health);
    }

    /// Replaces the predictions with `predictions` as a fresh update at `now` (tree tests).
    pub fn set_predictions(&mut self, now: Duration, predictions: Vec<HoiPrediction>) {
        self.time = now;
        self.health = Health::Fresh;
        self.predictions = predictions;
    }

    /// Replaces the predictions with a JSON array of predictions in the stream's form
    /// (`[{"human":1,"object":"cup#1","interaction":"next_to","horizon_s":3,"confidence":0.72}]`,
    /// `docs/perception-stream.md`), observed at `now` — what a tree test's `predictions:`
    /// step field holds. On an error nothing changes; the message names the bad element.
    pub fn set_predictions_json(
        &mut self,
        now: Duration,
        predictions: &serde_json::Value,
    ) -> Result<(), String> {
        let list = predictions
            .as_array()
            .ok_or_else(|| "`predictions` must be a list of predictions".to_string())?;
        let parsed = list
            .iter()
            .enumerate()
            .map(|(i, v)| {
                prediction_from_json(v, now).map_err(|e| format!("predictions[{i}]: {e}"))
            })
            .collect::<Result<Vec<_>, _>>()?;
        self.set_predictions(now, parsed);
        Ok(())
    }

    /// The latest pose of `instance`, if it is tracked.
    pub fn pose_of(&self, instance: &ObjectInstance) -> Option<&TrackedObject> {
        self.objects.iter().find(|o| &o.instance == instance)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tree_test_predictions_parse() {
        let mut s = PerceptionState::new();
        let v = serde_json::json!([
            {"human": 1, "object": "cup#1", "interaction": "next_to", "horizon_s": 3, "confidence": 0.72}
        ]);
        s.set_predictions_json(Duration::from_secs(2), &v).unwrap();
        assert_eq!(s.health, Health::Fresh);
        assert_eq!(s.predictions.len(), 1);
        assert_eq!(s.predictions[0].time, Duration::from_secs(2));
        let bad = serde_json::json!([{"human": 1, "object": "cup", "interaction": "hold", "confidence": 0.5}]);
        let e = s
            .set_predictions_json(Duration::from_secs(3), &bad)
            .unwrap_err();
        assert!(e.starts_with("predictions[0]: field `object`"), "{e}");
        assert_eq!(s.predictions.len(), 1, "unchanged on error");
    }
}

//! [`PerceptionState`]: the resource through which HOI nodes see perception.

use std::time::Duration;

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

    /// The latest pose of `instance`, if it is tracked.
    pub fn pose_of(&self, instance: &ObjectInstance) -> Option<&TrackedObject> {
        self.objects.iter().find(|o| &o.instance == instance)
    }
}

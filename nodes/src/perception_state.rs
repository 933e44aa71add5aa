//! [`PerceptionState`]: the resource through which HOI nodes see perception.
//!
//! Besides the latest frame it keeps, per (human, object, predicate, horizon), how long the
//! confidence has been high ([`PerceptionState::onset`]): the *order* in which holds began,
//! which `HoiCondition pick="earliest"` serves by, even for holds that began while no
//! condition was being ticked (a branch was running).

use std::collections::HashMap;
use std::time::Duration;

use hoi_perception::wire::prediction_from_json;
use hoi_perception::{
    Health, HoiPrediction, ObjectInstance, Perception, PerceptionFrame, TrackId, TrackedObject,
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
    /// Confidence history per pair, for [`PerceptionState::onset`].
    onsets: HashMap<PairKey, OnsetRecord>,
}

/// (human, object class, object track, predicate, horizon in ms).
type PairKey = (TrackId, String, TrackId, hoi_perception::Interaction, i64);

fn pair_key(p: &HoiPrediction) -> PairKey {
    (
        p.human,
        p.object_class.clone(),
        p.object,
        p.interaction.clone(),
        (p.horizon_s * 1000.0).round() as i64,
    )
}

/// The most entries an [`OnsetRecord`] keeps (a confidence rising over this many
/// observations in a row loses its oldest, lowest levels: onsets below them read later).
const MAX_ONSET_LEVELS: usize = 64;

/// One pair's confidence history, reduced to what onset queries need: a stack of
/// observations with strictly increasing confidence (bottom to top), each with the time of
/// the observation that followed it. The latest observation at or below a level θ is
/// always on the stack (only a later, lower observation removes one), so the onset of the
/// current run above θ is the time of the observation after the topmost entry ≤ θ.
#[derive(Debug, Clone, PartialEq)]
struct OnsetRecord {
    /// The first observation's time, or (after the stack was capped) the earliest onset
    /// still known.
    first: Duration,
    /// `(time, confidence, time of the next observation)`, oldest first.
    levels: Vec<(Duration, f64, Option<Duration>)>,
}

impl OnsetRecord {
    fn new(time: Duration, confidence: f64) -> Self {
        Self {
            first: time,
            levels: vec![(time, confidence, None)],
        }
    }

    fn observe(&mut self, time: Duration, confidence: f64) {
        if let Some(last) = self.levels.last_mut() {
            if time <= last.0 {
                return; // the same observation again
            }
            last.2 = Some(time);
        }
        while self.levels.last().is_some_and(|l| l.1 >= confidence) {
            self.levels.pop();
        }
        self.levels.push((time, confidence, None));
        if self.levels.len() > MAX_ONSET_LEVELS {
            let dropped = self.levels.remove(0);
            self.first = dropped.2.unwrap_or(dropped.0);
        }
    }

    /// Since when the confidence has stayed above `level`; `None` if the latest
    /// observation is not above it.
    fn onset(&self, level: f64) -> Option<Duration> {
        let top = self.levels.last()?;
        if top.1 <= level {
            return None;
        }
        match self.levels.iter().rev().find(|l| l.1 <= level) {
            Some(l) => l.2,
            None => Some(self.first),
        }
    }
}

impl Default for PerceptionState {
    /// Nothing perceived yet: no predictions and health [`Health::Lost`].
    fn default() -> Self {
        PerceptionState {
            time: Duration::ZERO,
            health: Health::Lost,
            predictions: Vec::new(),
            objects: Vec::new(),
            onsets: HashMap::new(),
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
        self.record_onsets();
    }

    /// Adds the current predictions to the onset records; a pair the source no longer
    /// reports loses its record (its next report starts a new run).
    fn record_onsets(&mut self) {
        let mut seen = std::collections::HashSet::new();
        for p in &self.predictions {
            if !p.confidence.is_finite() {
                continue;
            }
            let key = pair_key(p);
            match self.onsets.get_mut(&key) {
                Some(r) => r.observe(p.time, p.confidence),
                None => {
                    self.onsets
                        .insert(key.clone(), OnsetRecord::new(p.time, p.confidence));
                }
            }
            seen.insert(key);
        }
        self.onsets.retain(|k, _| seen.contains(k));
    }

    /// Since when `prediction`'s pair (human, object, predicate, horizon) has been reported
    /// with a confidence above `level` without interruption (the observation time of the
    /// first such report); `None` if its latest report is not above `level`.
    pub fn onset(&self, prediction: &HoiPrediction, level: f64) -> Option<Duration> {
        self.onsets.get(&pair_key(prediction))?.onset(level)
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
        self.record_onsets();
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

    fn hold(human: u32, cup: u32, confidence: f64, t_ms: u64) -> HoiPrediction {
        HoiPrediction {
            time: Duration::from_millis(t_ms),
            human: TrackId(human),
            object: TrackId(cup),
            object_class: "cup".into(),
            interaction: hoi_perception::Interaction::from_name("hold"),
            horizon_s: 0.0,
            confidence,
        }
    }

    #[test]
    fn onsets_are_the_start_of_the_current_run_above_a_level() {
        let mut s = PerceptionState::new();
        let series = [0.1, 0.6, 0.8, 0.55, 0.9, 0.3, 0.7, 0.95];
        for (k, c) in series.iter().enumerate() {
            let t = 100 * k as u64;
            s.set_predictions(Duration::from_millis(t), vec![hold(1, 1, *c, t)]);
        }
        let p = hold(1, 1, 0.0, 0);
        let ms_of = |s: &PerceptionState, l: f64| s.onset(&p, l).map(|d| d.as_millis());
        let ms = |l: f64| ms_of(&s, l);
        // Above 0.5: since 0.7 at 600 ms (0.3 at 500 ms broke the run).
        assert_eq!(ms(0.5), Some(600));
        assert_eq!(
            ms(0.2),
            Some(100),
            "0.1 at 0 ms is the last at or below 0.2"
        );
        assert_eq!(
            ms(0.05),
            Some(0),
            "never at or below: since the first report"
        );
        assert_eq!(ms(0.75), Some(700));
        assert_eq!(ms(0.96), None, "the latest report is not above");
        // The same observation again changes nothing; a pair no longer reported is forgotten.
        s.set_predictions(Duration::from_millis(800), vec![hold(1, 1, 0.95, 700)]);
        assert_eq!(ms_of(&s, 0.5), Some(600));
        s.set_predictions(Duration::from_millis(900), vec![hold(2, 2, 0.9, 900)]);
        assert_eq!(ms_of(&s, 0.5), None);
        s.set_predictions(Duration::from_millis(1000), vec![hold(1, 1, 0.9, 1000)]);
        assert_eq!(ms_of(&s, 0.5), Some(1000));
    }

    #[test]
    fn a_long_rise_keeps_a_bounded_record() {
        let mut s = PerceptionState::new();
        for k in 0..1000u64 {
            let c = k as f64 / 1000.0;
            s.set_predictions(Duration::from_millis(k), vec![hold(1, 1, c, k)]);
        }
        let r = s.onsets.values().next().unwrap();
        assert_eq!(r.levels.len(), MAX_ONSET_LEVELS);
        let p = hold(1, 1, 0.0, 0);
        assert_eq!(s.onset(&p, 0.99).map(|d| d.as_millis()), Some(991));
        assert!(s.onset(&p, 0.5).is_some());
    }
}

//! The perception feed: the source stepped at its own rate at the exact millisecond it is due,
//! its frame into [`PerceptionState`] and a `prediction` event into the trace; the ground-truth
//! history and the humans' forecast the `sim-oracle` reads; the camera frames the `sim-model`
//! scores after its latency.

use std::collections::VecDeque;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use bt_engine::Tree;
use bt_engine::event::LogLevel;
use hoi_nodes::PerceptionState;
use hoi_perception::{
    GroundTruth, Health, Interaction, Label, ObjectInstance, Perception, SourceStats, TrackId,
};
use hoi_sim::SimWorld;
use hoi_sim::labels::{HoiLabel, forecast_labels};
use hoi_sim::names::SceneNames;

use super::EpisodeReport;
use super::object_poses::ObjectPoseFeed;
use crate::robot_lock::{lock_data, lock_robot};
use crate::trace::{self, Prediction, PredictionEvent};

/// Humans farther than this from the table's centre (horizontally, m) are out of the scene.
pub const SCENE_RADIUS_M: f64 = 2.5;
/// How long the ground-truth history reaches back (s).
const HISTORY_S: f64 = 10.0;
/// Period of the ground-truth history samples (ms).
pub(crate) const HISTORY_MS: u64 = 10;
/// Sample period of the humans' forecast (s).
const FORECAST_SAMPLE_S: f64 = 0.05;

/// The `sim-model` source with its camera: a frame is taken at every perception step and
/// handed to the model once the model latency has passed on the simulated clock.
#[cfg(feature = "model")]
pub(crate) struct CameraFeed {
    pub(crate) model: Arc<Mutex<hoi_perception::sim_model::SimModelSource>>,
    pub(crate) camera: hoi_sim::camera::PinholeCamera,
    /// Frames taken and not yet handed to the model, oldest first, with their times.
    pub(crate) pending: VecDeque<(Duration, hoi_perception::model::record::Observation)>,
    pub(crate) latency: Duration,
}

#[cfg(feature = "model")]
impl CameraFeed {
    /// Takes a frame of `world` at `now` and hands the model every frame whose latency has
    /// passed.
    fn capture(&mut self, world: &SimWorld, now: Duration) -> Result<(), String> {
        let seen = world.observe(&self.camera);
        // The simulator's and perception's observations have the same fields.
        let mut frame: hoi_perception::model::record::Observation = serde_json::to_value(&seen)
            .and_then(serde_json::from_value)
            .map_err(|e| format!("camera frame at {:.3} s: {e}", now.as_secs_f64()))?;
        frame.time_s = now.as_secs_f64();
        self.pending.push_back((now, frame));
        let mut model = lock_data(&self.model);
        while self
            .pending
            .front()
            .is_some_and(|(t, _)| *t + self.latency <= now)
        {
            if let Some((_, f)) = self.pending.pop_front() {
                model.observe(f, Vec::new());
            }
        }
        Ok(())
    }

    pub(crate) fn compute(&self) -> hoi_perception::sim_model::ComputeStats {
        lock_data(&self.model).compute_stats()
    }
}

/// The camera feed without the `model` feature: there is no `sim-model` source to feed.
#[cfg(not(feature = "model"))]
pub(crate) struct CameraFeed {
    pub(crate) latency: Duration,
}

#[cfg(not(feature = "model"))]
impl CameraFeed {
    fn capture(&mut self, _world: &SimWorld, _now: Duration) -> Result<(), String> {
        Ok(())
    }
}

/// The shared `sim-model` source as the episode's [`Perception`].
#[cfg(feature = "model")]
pub(crate) struct SharedModel(pub(crate) Arc<Mutex<hoi_perception::sim_model::SimModelSource>>);

#[cfg(feature = "model")]
impl Perception for SharedModel {
    fn name(&self) -> String {
        lock_data(&self.0).name()
    }

    fn step(&mut self, now: Duration) -> hoi_perception::PerceptionFrame {
        lock_data(&self.0).step(now)
    }

    fn health(&self, now: Duration) -> Health {
        lock_data(&self.0).health(now)
    }

    fn stats(&self) -> SourceStats {
        lock_data(&self.0).stats()
    }
}

/// Ground truth shared between the world stepper (which records it) and the oracle.
#[derive(Debug, Default)]
pub(crate) struct TruthLog {
    /// `(time, labels)` every [`HISTORY_MS`], oldest first.
    history: VecDeque<(Duration, Vec<Label>)>,
    /// The latest forecast.
    forecast: Vec<(Duration, Vec<Label>)>,
    /// Pairs in the scene, per history sample time (the latest).
    pairs: Vec<(TrackId, ObjectInstance)>,
}

/// The oracle's view of [`TruthLog`].
#[derive(Debug, Clone)]
pub(crate) struct SharedTruth(pub(crate) Arc<Mutex<TruthLog>>);

impl GroundTruth for SharedTruth {
    fn labels_at(&self, t: Duration) -> Vec<Label> {
        let log = lock_data(&self.0);
        let recorded = log.history.back().map(|(at, _)| *at);
        if recorded.is_some_and(|r| t <= r) {
            // The last sample at or before t.
            let i = log.history.partition_point(|(at, _)| *at <= t);
            return i
                .checked_sub(1)
                .map(|i| log.history[i].1.clone())
                .unwrap_or_default();
        }
        let i = log.forecast.partition_point(|(at, _)| *at <= t);
        match i.checked_sub(1) {
            Some(i) => log.forecast[i].1.clone(),
            None => log
                .history
                .back()
                .map(|(_, l)| l.clone())
                .unwrap_or_default(),
        }
    }

    fn pairs_at(&self, _t: Duration) -> Vec<(TrackId, ObjectInstance)> {
        lock_data(&self.0).pairs.clone()
    }
}

/// A ground-truth label with the scene's names: the human by the scenario's id, the object by
/// its scene instance (`cup#1`), as every source the simulator feeds reports them.
fn to_label(l: &HoiLabel, names: &SceneNames) -> Label {
    Label {
        human: TrackId(names.human_id(l.human).unwrap_or(l.human)),
        object: ObjectInstance::new(
            l.object_class.clone(),
            names.object_number(l.object).unwrap_or(l.object),
        ),
        interaction: Interaction::from_name(&l.interaction),
    }
}

/// The `sim-model`'s predictions (made on the camera's track ids) with the scene's names.
fn to_scene_names(frame: &mut hoi_perception::PerceptionFrame, names: &SceneNames) {
    for p in &mut frame.predictions {
        p.human = TrackId(names.human_id(p.human.0).unwrap_or(p.human.0));
        p.object = TrackId(names.object_number(p.object.0).unwrap_or(p.object.0));
    }
}

/// The perception source and what feeds it.
pub struct PerceptionFeed {
    pub(crate) source: Box<dyn Perception>,
    /// The `sim-model`'s camera, when that is the source.
    pub(crate) camera: Option<CameraFeed>,
    /// The oracle's ground truth, when that is the source.
    pub(crate) truth: Option<Arc<Mutex<TruthLog>>>,
    pub(crate) horizons_max_s: f64,
    /// The source was fresh at least once (a source never fresh is not "lost").
    pub(crate) ever_fresh: bool,
    last_labels: Vec<HoiLabel>,
    problems: ProblemLog,
}

/// How every `log` line about the perception source's problems starts (a headless run
/// echoes these on stderr).
pub const PROBLEM_LOG_PREFIX: &str = "perception `";

/// Logs the source's problems (malformed stream lines, connection errors) as they come, at
/// most [`ProblemLog::BURST`] lines per simulated second; the rest are counted and said in
/// the next burst, so a flood of bad lines cannot flood the trace or stderr.
#[derive(Debug, Default)]
struct ProblemLog {
    /// Malformed lines and disconnects already accounted for.
    seen: u64,
    /// Problems not logged since the last burst.
    suppressed: u64,
    /// The simulated time of the last burst.
    last_burst: Option<Duration>,
}

impl ProblemLog {
    /// Lines per burst.
    const BURST: usize = 3;

    /// The lines to log at `now` for the source's `stats`.
    fn lines(&mut self, stats: &SourceStats, source: &str, now: Duration) -> Vec<String> {
        let total = stats.malformed + stats.disconnects;
        let new = total.saturating_sub(self.seen);
        self.seen = total;
        if new == 0 && self.suppressed == 0 {
            return Vec::new();
        }
        let due = self
            .last_burst
            .is_none_or(|t| now.saturating_sub(t) >= Duration::from_secs(1));
        if !due {
            self.suppressed += new;
            return Vec::new();
        }
        self.last_burst = Some(now);
        let shown = (new as usize)
            .min(Self::BURST)
            .min(stats.recent_problems.len());
        let mut out: Vec<String> = stats.recent_problems[stats.recent_problems.len() - shown..]
            .iter()
            .map(|p| format!("{PROBLEM_LOG_PREFIX}{source}`: {p}"))
            .collect();
        let hidden = self.suppressed + new - shown as u64;
        if hidden > 0 {
            out.push(format!(
                "{PROBLEM_LOG_PREFIX}{source}`: {hidden} more problems since the last report"
            ));
        }
        self.suppressed = 0;
        out
    }
}

/// No source: what the feed holds for the moment [`PerceptionFeed::wrap_source`] takes the
/// source out; it is never stepped.
struct Unplugged;

impl Perception for Unplugged {
    fn name(&self) -> String {
        "unplugged".into()
    }

    fn step(&mut self, now: Duration) -> hoi_perception::PerceptionFrame {
        hoi_perception::PerceptionFrame {
            time: now,
            ..Default::default()
        }
    }

    fn health(&self, _now: Duration) -> Health {
        Health::Lost
    }
}

/// Where the scene is: the table's centre and the names of its entities.
pub(crate) struct SceneLayout<'a> {
    pub(crate) centre: [f64; 3],
    pub(crate) names: &'a SceneNames,
}

impl PerceptionFeed {
    pub(crate) fn new(
        source: Box<dyn Perception>,
        camera: Option<CameraFeed>,
        truth: Option<Arc<Mutex<TruthLog>>>,
        horizons_max_s: f64,
    ) -> Self {
        PerceptionFeed {
            source,
            camera,
            truth,
            horizons_max_s,
            ever_fresh: false,
            last_labels: Vec::new(),
            problems: ProblemLog::default(),
        }
    }

    /// Puts the source behind `wrap` (the camera and the ground-truth feed stay, feeding the
    /// wrapped source as before): `hoi-bt soak`'s scheduled dropouts.
    pub(crate) fn wrap_source(
        &mut self,
        wrap: impl FnOnce(Box<dyn Perception>) -> Box<dyn Perception>,
    ) {
        let source = std::mem::replace(&mut self.source, Box::new(Unplugged));
        self.source = wrap(source);
    }

    /// Replaces the source (an `App`'s): the oracle's ground-truth feed and the camera go.
    pub(crate) fn replace_source(&mut self, source: Box<dyn Perception>) {
        self.source = source;
        self.camera = None;
        self.truth = None;
        self.horizons_max_s = 0.0;
    }

    /// The source's health at `now`.
    pub fn health(&self, now: Duration) -> Health {
        self.source.health(now)
    }

    /// The source's name.
    pub fn name(&self) -> String {
        self.source.name()
    }

    /// The source's counters.
    pub fn stats(&self) -> SourceStats {
        self.source.stats()
    }

    /// Records the ground truth at `now`: its changes as `log` events (`ground truth: human
    /// 1 next_to cup#1 begins`), the label onsets in `report`, and the history the oracle
    /// reads.
    pub(crate) fn record_truth(
        &mut self,
        tree: &mut Tree,
        world: &Mutex<SimWorld>,
        scene: &SceneLayout<'_>,
        report: &mut EpisodeReport,
        now: Duration,
    ) {
        let current = lock_robot(world).labels();
        for l in current.iter().filter(|l| !self.last_labels.contains(l)) {
            let named = to_label(l, scene.names);
            tree.log(
                LogLevel::Info,
                &format!(
                    "ground truth: human {} {} {} begins",
                    named.human, l.interaction, named.object
                ),
            );
            report.label_onsets.push((
                named.human.0,
                named.object.to_string(),
                l.interaction.clone(),
                now.as_secs_f64(),
            ));
        }
        for l in self.last_labels.iter().filter(|l| !current.contains(l)) {
            let named = to_label(l, scene.names);
            tree.log(
                LogLevel::Info,
                &format!(
                    "ground truth: human {} {} {} ends",
                    named.human, l.interaction, named.object
                ),
            );
        }
        self.last_labels = current;
        let Some(log) = &self.truth else {
            return;
        };
        let w = lock_robot(world);
        let labels: Vec<Label> = self
            .last_labels
            .iter()
            .map(|l| to_label(l, scene.names))
            .collect();
        let centre = nalgebra::Vector2::new(scene.centre[0], scene.centre[1]);
        let mut pairs = Vec::new();
        for h in w.humans() {
            if (h.position - centre).norm() > SCENE_RADIUS_M {
                continue;
            }
            for instance in scene.names.instances() {
                if let Ok(object) = instance.parse::<ObjectInstance>() {
                    pairs.push((TrackId(h.id), object));
                }
            }
        }
        drop(w);
        let mut log = lock_data(log);
        log.history.push_back((now, labels));
        let keep = Duration::from_secs_f64(HISTORY_S);
        while log
            .history
            .front()
            .is_some_and(|(t, _)| now.saturating_sub(*t) > keep)
        {
            log.history.pop_front();
        }
        log.pairs = pairs;
    }

    /// The humans' forecast from now, for the oracle's horizons.
    fn record_forecast(&mut self, world: &Mutex<SimWorld>, names: &SceneNames, now: Duration) {
        let Some(log) = &self.truth else {
            return;
        };
        if self.horizons_max_s <= 0.0 {
            return;
        }
        let w = lock_robot(world);
        let forecast = forecast_labels(&w, self.horizons_max_s + 0.2, FORECAST_SAMPLE_S);
        drop(w);
        let forecast = forecast
            .into_iter()
            .map(|(t, l)| {
                let at = now + Duration::from_secs_f64((t - now.as_secs_f64()).max(0.0));
                (at, l.iter().map(|l| to_label(l, names)).collect())
            })
            .collect();
        lock_data(log).forecast = forecast;
    }

    /// One perception step at `now`: the source's frame into `PerceptionState` (with the
    /// object-pose feed's estimates), a `prediction` event into the trace.
    pub(crate) fn perceive(
        &mut self,
        tree: &mut Tree,
        world: &Mutex<SimWorld>,
        scene: &SceneLayout<'_>,
        objects: &ObjectPoseFeed,
        report: &mut EpisodeReport,
        now: Duration,
    ) {
        self.record_truth(tree, world, scene, report, now);
        self.record_forecast(world, scene.names, now);
        if let Some(feed) = &mut self.camera {
            let captured = feed.capture(&lock_robot(world), now);
            if let Err(e) = captured {
                tree.log(LogLevel::Error, &e);
            }
        }
        let mut frame = self.source.step(now);
        if self.camera.is_some() {
            to_scene_names(&mut frame, scene.names);
        }
        let health = self.source.health(now);
        let name = self.source.name();
        for line in self.problems.lines(&self.source.stats(), &name, now) {
            tree.log(LogLevel::Warn, &line);
        }
        if health == Health::Fresh {
            self.ever_fresh = true;
        }
        let event = PredictionEvent {
            source: name.split(':').next().unwrap_or(&name).to_string(),
            health: health.as_str().to_string(),
            predictions: frame.predictions.iter().map(Prediction::from).collect(),
        };
        trace::emit(tree, &event);
        if let Some(state) = tree.resources_mut().get_mut::<PerceptionState>() {
            state.update(frame, health);
            objects.merge_into(state, now);
        }
    }
}

#[cfg(test)]
mod problem_log_tests {
    use super::*;

    fn stats(malformed: u64, problems: &[&str]) -> SourceStats {
        SourceStats {
            malformed,
            recent_problems: problems.iter().map(|p| p.to_string()).collect(),
            ..SourceStats::default()
        }
    }

    #[test]
    fn each_problem_is_said_and_a_flood_is_counted_not_repeated() {
        let mut log = ProblemLog::default();
        let t = Duration::from_millis;
        let one = log.lines(
            &stats(1, &["line 3: expected a JSON object"]),
            "stream:x",
            t(0),
        );
        assert_eq!(
            one,
            vec!["perception `stream:x`: line 3: expected a JSON object"]
        );
        // Within the same second: counted, not logged.
        assert!(
            log.lines(&stats(5, &["a", "b", "c", "d", "e"]), "s", t(100))
                .is_empty()
        );
        // The next burst says the newest three and how many more.
        let later = log.lines(&stats(9, &["f", "g", "h", "i"]), "s", t(1200));
        assert_eq!(later.len(), 4, "{later:?}");
        assert!(later[3].contains("5 more problems"), "{later:?}");
        assert!(log.lines(&stats(9, &[]), "s", t(3000)).is_empty());
    }
}

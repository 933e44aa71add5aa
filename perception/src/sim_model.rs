//! `sim-model`: the HOI4ABOT model fed by the simulator's camera observations (feature
//! `model`), the default source when weights are present.
//!
//! The run loop hands every camera frame to [`SimModelSource::observe`] (the simulator's
//! `Observation` converts through JSON: both have the same fields) together with the tracked
//! objects' poses. At each [`Perception::step`] with a frame newer than the last one predicted
//! from, the source builds a window of [`WINDOW_FRAMES`] key frames one second apart ending at
//! the newest frame (the recorded frame nearest to each key time; while less than five seconds
//! have been observed, the oldest frame stands in for the missing ones), scores every
//! (person, object) pair in view at the newest frame and reports, for each, the probability of
//! `next_to` and `hold` at τ = 0, 1, 3, 5 s, stamped with the newest frame's time. Health is
//! fresh while predictions keep coming (the [`HealthThresholds`] by the time of the last
//! prediction).
//!
//! Consecutive windows share most of their key frames, so the source keeps every frame's
//! encoder tokens while the frame is in its history (the frame cache): each frame is encoded
//! once, not once per window it is in. The encoder is a function of the observation, so the
//! predictions are the same with the cache as without it
//! ([`SimModelSource::without_frame_cache`]).

use std::collections::VecDeque;
use std::path::Path;
use std::time::{Duration, Instant};

use crate::health::{Health, HealthThresholds};
use crate::ids::TrackId;
use crate::model::dataset::{HORIZONS_S, SIM_PREDICATES, WINDOW_FRAMES, pairs_in_view};
use crate::model::predictor::Predictor;
use crate::model::record::Observation;
use crate::model::synthetic_encoder::{EncodedFrame, FrameEncoder};
use crate::model::weights::{WeightsError, load};
use crate::prediction::{HoiPrediction, PerceptionFrame, TrackedObject};
use crate::{Perception, SourceStats};

/// Where the application looks for the shipped weights (relative to the workspace root).
pub const DEFAULT_WEIGHTS_PATH: &str = "models/hoi4abot-sim.safetensors";

/// How far (s) a key time may be from the frame that stands for it.
const KEY_FRAME_TOLERANCE_S: f64 = 0.3;

/// The `sim-model` source ([module docs](self)).
pub struct SimModelSource {
    predictor: Predictor,
    health: HealthThresholds,
    history: VecDeque<Observation>,
    objects: Vec<TrackedObject>,
    predictions: Vec<HoiPrediction>,
    predicted_from: Option<f64>,
    last_update: Option<Duration>,
    stats: SourceStats,
    compute: ComputeStats,
    /// Encoded frames of the history by their time, oldest first; `None` without the cache.
    frame_cache: Option<Vec<(f64, EncodedFrame)>>,
    /// Where a person counts as in the scene (`None`: everyone in view).
    scene: Option<SceneRegion>,
}

/// The scene as the calibrated camera sees it: a person is in the scene while the floor point
/// under their box (the bottom centre of the box, cast onto the floor through the camera) lies
/// within `radius_m` of `centre`. The `sim-oracle` has pairs only for the humans within the
/// same radius of the table (`SCENE_RADIUS_M` of the episode), so with this region both
/// sources say the same thing about who is there: a person who walked away from the table but
/// is still in the camera's view gets no predictions. A box that reaches the image's bottom
/// edge (the feet out of view: close to the camera) counts as in the scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneRegion {
    /// The camera frame's pose in the world (x right, y down, z forward: OpenCV's convention).
    pub world_from_camera: nalgebra::Isometry3<f64>,
    /// Focal lengths and principal point (pixels): `fx`, `fy`, `cx`, `cy`.
    pub intrinsics: [f64; 4],
    /// The image height (pixels).
    pub image_height: f64,
    /// The scene's centre on the floor (m, world frame).
    pub centre: [f64; 2],
    /// The scene's radius (m).
    pub radius_m: f64,
}

impl SceneRegion {
    /// Whether a person whose box is `bbox` stands in the scene.
    pub fn contains(&self, bbox: &crate::model::record::PixelBox) -> bool {
        if bbox.y_max >= self.image_height - 1.0 {
            return true;
        }
        let [fx, fy, cx, cy] = self.intrinsics;
        let u = (bbox.x_min + bbox.x_max) / 2.0;
        let ray_camera = nalgebra::Vector3::new((u - cx) / fx, (bbox.y_max - cy) / fy, 1.0);
        let ray = self.world_from_camera.rotation * ray_camera;
        let eye = self.world_from_camera.translation.vector;
        if ray.z >= -1e-9 {
            // At or above the horizon: the floor point is at infinity.
            return false;
        }
        let t = -eye.z / ray.z;
        let floor = eye + ray * t;
        let (dx, dy) = (floor.x - self.centre[0], floor.y - self.centre[1]);
        (dx * dx + dy * dy).sqrt() <= self.radius_m
    }
}

/// Wall-clock time the model's calls took (for reports; nothing on the simulated clock reads it).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ComputeStats {
    /// Calls of the model (one per perception step with a new frame and a pair in view).
    pub calls: u64,
    /// Their total wall-clock time.
    pub total: Duration,
    /// The longest call.
    pub max: Duration,
    /// Frames put through the frame encoder by those calls (with the frame cache about one
    /// per new frame, without it every key frame of every window).
    pub frames_encoded: u64,
}

impl ComputeStats {
    /// Mean wall-clock milliseconds per call (0 without calls).
    pub fn mean_ms(&self) -> f64 {
        if self.calls == 0 {
            0.0
        } else {
            self.total.as_secs_f64() * 1000.0 / self.calls as f64
        }
    }
}

impl SimModelSource {
    /// A source over a loaded predictor.
    pub fn new(predictor: Predictor, health: HealthThresholds) -> Self {
        Self {
            predictor,
            health,
            history: VecDeque::new(),
            objects: Vec::new(),
            predictions: Vec::new(),
            predicted_from: None,
            last_update: None,
            stats: SourceStats::default(),
            compute: ComputeStats::default(),
            frame_cache: Some(Vec::new()),
            scene: None,
        }
    }

    /// Scores only the people inside `scene` (the frames the model sees are unchanged).
    pub fn with_scene(mut self, scene: SceneRegion) -> Self {
        self.scene = Some(scene);
        self
    }

    /// The same source encoding every key frame of every window again (no frame cache): the
    /// same predictions, more encoder work; for comparisons.
    pub fn without_frame_cache(mut self) -> Self {
        self.frame_cache = None;
        self
    }

    /// A source over the weights file at `path` (written by `hoi-bt train`).
    pub fn from_weights(path: &Path, health: HealthThresholds) -> Result<Self, WeightsError> {
        let loaded = load(path, &candle_core::Device::Cpu)?;
        Ok(Self::new(
            Predictor::new(loaded.model, loaded.setup)?,
            health,
        ))
    }

    /// The shipped weights ([`DEFAULT_WEIGHTS_PATH`] under `root`) when the file exists:
    /// `None` without it, so the caller falls back to another source.
    pub fn from_default_weights(
        root: &Path,
        health: HealthThresholds,
    ) -> Option<Result<Self, WeightsError>> {
        let path = root.join(DEFAULT_WEIGHTS_PATH);
        path.is_file().then(|| Self::from_weights(&path, health))
    }

    /// One camera frame (time on the simulated clock) and the objects' poses at that time.
    /// Frames must come in time order; an older or equal time replaces nothing and is ignored.
    pub fn observe(&mut self, observation: Observation, objects: Vec<TrackedObject>) {
        if self
            .history
            .back()
            .is_some_and(|last| observation.time_s <= last.time_s)
        {
            return;
        }
        let horizon = observation.time_s - (WINDOW_FRAMES as f64 - 1.0) - 1.0;
        self.history.push_back(observation);
        while self.history.len() > 2 && self.history[1].time_s <= horizon {
            self.history.pop_front();
        }
        self.objects = objects;
    }

    /// How long the model's calls took so far (wall clock).
    pub fn compute_stats(&self) -> ComputeStats {
        self.compute
    }

    fn predict(&mut self) {
        let Some(frames) = key_frames(&self.history) else {
            return;
        };
        let newest = frames[WINDOW_FRAMES - 1];
        let mut pairs = pairs_in_view(newest);
        if let Some(scene) = &self.scene {
            pairs.retain(|(h, _)| newest.entity(*h).is_some_and(|e| scene.contains(&e.bbox)));
        }
        let time = Duration::from_secs_f64(newest.time_s.max(0.0));
        let classes: Vec<String> = pairs
            .iter()
            .map(|(_, o)| newest.entity(*o).map_or(String::new(), |e| e.class.clone()))
            .collect();
        let newest_time = newest.time_s;
        let started = Instant::now();
        let clips = [(frames, pairs.clone())];
        let mut encoded = 0;
        let result = match &mut self.frame_cache {
            Some(cache) => {
                let encoder = self.predictor.encoder();
                let result = self
                    .predictor
                    .predict_clips_with(&clips, |frame, patches, cls| {
                        let at = match cache.iter().position(|(t, _)| *t == frame.time_s) {
                            Some(at) => at,
                            None => {
                                encoded += 1;
                                cache.push((frame.time_s, encoder.encode(frame)));
                                cache.len() - 1
                            }
                        };
                        patches.extend_from_slice(&cache[at].1.patches);
                        cls.extend_from_slice(&cache[at].1.cls);
                    });
                // Frames that left the history leave the cache.
                if let Some(oldest) = self.history.front().map(|f| f.time_s) {
                    cache.retain(|(t, _)| *t >= oldest);
                }
                result
            }
            None => {
                encoded = clips[0].0.len() as u64;
                self.predictor.predict_clips(&clips)
            }
        };
        self.compute.frames_encoded += encoded;
        if !pairs.is_empty() {
            let took = started.elapsed();
            self.compute.calls += 1;
            self.compute.total += took;
            self.compute.max = self.compute.max.max(took);
        }
        match result {
            Ok(out) => {
                let mut predictions = Vec::new();
                for (((human, object), class), by_horizon) in
                    pairs.iter().zip(&classes).zip(out.into_iter().flatten())
                {
                    for (tau, probs) in HORIZONS_S.iter().zip(by_horizon) {
                        for (interaction, p) in SIM_PREDICATES.iter().zip(probs) {
                            predictions.push(HoiPrediction {
                                time,
                                human: TrackId(*human),
                                object: TrackId(*object),
                                object_class: class.clone(),
                                interaction: interaction.clone(),
                                horizon_s: *tau,
                                confidence: f64::from(p),
                            });
                        }
                    }
                }
                self.stats.messages += 1;
                self.stats.predictions += predictions.len() as u64;
                self.predictions = predictions;
                self.last_update = Some(time);
            }
            Err(e) => {
                self.stats.malformed += 1;
                self.stats
                    .problem(format!("model at t = {newest_time:.3} s: {e}"));
            }
        }
        self.predicted_from = Some(newest_time);
    }
}

/// The key frames of the window ending at the newest frame of `history`, oldest first.
fn key_frames(history: &VecDeque<Observation>) -> Option<Vec<&Observation>> {
    let newest = history.back()?;
    let oldest = history.front()?;
    Some(
        (0..WINDOW_FRAMES)
            .map(|k| {
                let t = newest.time_s - (WINDOW_FRAMES - 1 - k) as f64;
                history
                    .iter()
                    .min_by(|a, b| (a.time_s - t).abs().total_cmp(&(b.time_s - t).abs()))
                    .filter(|f| (f.time_s - t).abs() <= KEY_FRAME_TOLERANCE_S)
                    .unwrap_or(oldest)
            })
            .collect(),
    )
}

impl Perception for SimModelSource {
    fn name(&self) -> String {
        "sim-model".into()
    }

    fn step(&mut self, now: Duration) -> PerceptionFrame {
        let newest = self.history.back().map(|f| f.time_s);
        if newest.is_some() && newest != self.predicted_from {
            self.predict();
        }
        PerceptionFrame {
            time: now,
            predictions: self.predictions.clone(),
            objects: self.objects.clone(),
        }
    }

    fn health(&self, now: Duration) -> Health {
        self.health.classify(self.last_update, now)
    }

    fn stats(&self) -> SourceStats {
        self.stats.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::record::PixelBox;
    use nalgebra::{Isometry3, Matrix3, Rotation3, UnitQuaternion, Vector3};

    /// A camera 2 m above the origin looking straight down (image x = world x, image y =
    /// world −y), f = 100 px, principal point (320, 240), 480 px high.
    fn overhead() -> SceneRegion {
        let rot = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
            Vector3::x(),
            -Vector3::y(),
            -Vector3::z(),
        ]));
        SceneRegion {
            world_from_camera: Isometry3::from_parts(
                Vector3::new(0.0, 0.0, 2.0).into(),
                UnitQuaternion::from_rotation_matrix(&rot),
            ),
            intrinsics: [100.0, 100.0, 320.0, 240.0],
            image_height: 480.0,
            centre: [0.0, 0.0],
            radius_m: 1.0,
        }
    }

    /// A box whose bottom centre is the image of floor point (x, y).
    fn standing_at(x: f64, y: f64) -> PixelBox {
        let (u, v) = (100.0 * x / 2.0 + 320.0, 100.0 * -y / 2.0 + 240.0);
        PixelBox {
            x_min: u - 5.0,
            y_min: v - 40.0,
            x_max: u + 5.0,
            y_max: v,
        }
    }

    #[test]
    fn a_person_is_in_the_scene_by_the_floor_point_under_their_box() {
        let scene = overhead();
        assert!(scene.contains(&standing_at(0.5, 0.5)));
        assert!(scene.contains(&standing_at(-0.9, 0.0)));
        assert!(!scene.contains(&standing_at(1.2, 0.0)));
        assert!(!scene.contains(&standing_at(0.8, -0.8)));
        // Feet below the image's bottom edge: close to the camera, in the scene.
        let mut clipped = standing_at(3.0, -3.0);
        clipped.y_max = 480.0;
        assert!(scene.contains(&clipped));
    }
}

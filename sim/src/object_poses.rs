//! A simulated object-pose source: the paper's object detector with a depth camera, reduced to
//! what a skill needs — each object's pose in the robot's base frame with seeded Gaussian
//! position noise (default σ = 5 mm per axis, independent per call). Orientations are the true
//! ones (upright objects; a depth fit of a cylinder's axis is far more precise than its centre).
//!
//! Objects are named by their scene instance ([`crate::names`]: the scenario's `cup#1` is
//! `cup#1`, an unsuffixed `bottle` is `bottle#1`), the instance `HoiCondition` reports for that
//! object; the run loop publishes its pose as `{cup#1_pose}`.

use hoi_robot::Pose;
use nalgebra::Vector3;

use crate::camera::class_of;
use crate::names::instance_names;
use crate::scenario::SplitMix64;
use crate::world::SimWorld;

/// The default position noise (m, standard deviation per axis).
pub const DEFAULT_POSE_NOISE_M: f64 = 0.005;

/// One detected object.
#[derive(Debug, Clone, PartialEq)]
pub struct DetectedObject {
    /// The scene instance, e.g. `cup#1` ([`crate::names`]).
    pub instance: String,
    /// The object's name in the world (e.g. `cup#1`, `bottle`).
    pub name: String,
    /// Track id (the order the object was added, from 1).
    pub track_id: u32,
    /// Measured pose of the object's centre (z along its axis).
    pub pose: Pose,
}

/// Seeded noisy object poses from a [`SimWorld`].
#[derive(Debug, Clone)]
pub struct NoisyPoseSource {
    sigma_m: f64,
    rng: SplitMix64,
}

impl NoisyPoseSource {
    /// A source with position noise `sigma_m` (m per axis; 0 gives the true poses), seeded.
    /// A negative or non-finite `sigma_m` is taken as 0.
    pub fn new(seed: u64, sigma_m: f64) -> Self {
        let sigma_m = if sigma_m.is_finite() && sigma_m > 0.0 {
            sigma_m
        } else {
            0.0
        };
        Self {
            sigma_m,
            rng: SplitMix64::new(seed),
        }
    }

    /// The noise's standard deviation (m).
    pub fn sigma_m(&self) -> f64 {
        self.sigma_m
    }

    /// One standard normal sample (Box–Muller).
    pub fn standard_normal(&mut self) -> f64 {
        let u1 = self.rng.uniform(f64::MIN_POSITIVE, 1.0);
        let u2 = self.rng.uniform(0.0, 1.0);
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// The measured pose of one true pose.
    pub fn measure(&mut self, truth: &Pose) -> Pose {
        let noise = Vector3::new(
            self.standard_normal(),
            self.standard_normal(),
            self.standard_normal(),
        ) * self.sigma_m;
        Pose::new(truth.position + noise, truth.orientation)
    }

    /// Every object's measured pose, by track id.
    pub fn observe(&mut self, world: &SimWorld) -> Vec<DetectedObject> {
        let mut out = Vec::new();
        let instances = instance_names(&world.object_names());
        for (i, name) in world.object_names().into_iter().enumerate() {
            let Some(truth) = world.object_pose(name) else {
                continue;
            };
            let track_id = i as u32 + 1;
            out.push(DetectedObject {
                instance: instances
                    .get(i)
                    .cloned()
                    .unwrap_or_else(|| format!("{}#{track_id}", class_of(name))),
                name: name.to_owned(),
                track_id,
                pose: self.measure(&truth),
            });
        }
        out
    }
}

/// A tracker's estimate of static objects: per instance, the mean of its measured positions
/// since it last moved. A measurement farther than `jump_m` from the mean restarts the mean
/// there (the object was moved, e.g. picked up). With per-frame noise σ the estimate's error
/// falls as σ/√n over n frames of a still object.
#[derive(Debug, Clone)]
pub struct StaticPoseAverager {
    jump_m: f64,
    /// Per instance: sum of positions, count, last orientation.
    tracks: Vec<(String, Vector3<f64>, u32, Pose)>,
}

impl StaticPoseAverager {
    /// An averager that restarts an instance's mean when a measurement lands `jump_m` (m) or
    /// farther from it.
    pub fn new(jump_m: f64) -> Self {
        Self {
            jump_m,
            tracks: Vec::new(),
        }
    }

    /// Adds one frame's measurements and returns the estimates of those instances (mean
    /// position, latest orientation), in the same order.
    pub fn update(&mut self, detections: &[DetectedObject]) -> Vec<DetectedObject> {
        detections
            .iter()
            .map(|d| {
                let p = d.pose.position;
                let track = match self.tracks.iter_mut().find(|t| t.0 == d.instance) {
                    Some(t) => t,
                    None => {
                        self.tracks
                            .push((d.instance.clone(), Vector3::zeros(), 0, d.pose));
                        let last = self.tracks.len() - 1;
                        &mut self.tracks[last]
                    }
                };
                if track.2 > 0 && (track.1 / f64::from(track.2) - p).norm() >= self.jump_m {
                    track.1 = Vector3::zeros();
                    track.2 = 0;
                }
                track.1 += p;
                track.2 += 1;
                track.3 = d.pose;
                DetectedObject {
                    pose: Pose::new(track.1 / f64::from(track.2), d.pose.orientation),
                    ..d.clone()
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::objects::CylinderSpec;
    use crate::world::SimConfig;

    #[test]
    fn poses_are_named_by_the_scene_instances_and_noisy_with_the_stated_sigma() {
        let mut world = SimWorld::new(SimConfig::default());
        world
            .add_cylinder(
                "bottle",
                Vector3::new(0.5, 0.1, 0.2),
                CylinderSpec::bottle(),
            )
            .unwrap();
        world
            .add_cylinder("cup#1", Vector3::new(0.5, -0.1, 0.2), CylinderSpec::cup())
            .unwrap();
        let mut source = NoisyPoseSource::new(7, DEFAULT_POSE_NOISE_M);
        let seen = source.observe(&world);
        let names: Vec<&str> = seen.iter().map(|d| d.instance.as_str()).collect();
        assert_eq!(names, ["bottle#1", "cup#1"]);
        let truth = world.object_pose("cup#1").unwrap();
        let n = 4000;
        let (mut sum, mut sum2) = (Vector3::zeros(), 0.0);
        for _ in 0..n {
            let e = source.measure(&truth).position - truth.position;
            sum += e;
            sum2 += e.norm_squared();
        }
        let sigma = (sum2 / (3.0 * f64::from(n))).sqrt();
        assert!((sigma - 0.005).abs() < 0.0003, "σ = {sigma}");
        assert!((sum / f64::from(n)).norm() < 0.0005);
        // Seeded: the same seed gives the same measurements.
        let again = NoisyPoseSource::new(7, DEFAULT_POSE_NOISE_M).observe(&world);
        assert_eq!(again, seen);
        assert_eq!(NoisyPoseSource::new(1, 0.0).measure(&truth), truth);
    }

    #[test]
    fn the_averager_shrinks_the_noise_of_a_still_object_and_restarts_when_it_moves() {
        let mut source = NoisyPoseSource::new(11, 0.005);
        let mut averager = StaticPoseAverager::new(0.03);
        let truth = Pose::new(
            Vector3::new(0.5, -0.2, 0.245),
            nalgebra::UnitQuaternion::identity(),
        );
        let detect = |source: &mut NoisyPoseSource, truth: &Pose| DetectedObject {
            instance: "cup#1".into(),
            name: "cup#1".into(),
            track_id: 2,
            pose: source.measure(truth),
        };
        let mut estimate = truth;
        for _ in 0..100 {
            let d = detect(&mut source, &truth);
            estimate = averager.update(&[d])[0].pose;
        }
        // σ/√100 = 0.5 mm per axis.
        assert!((estimate.position - truth.position).norm() < 0.002);
        // Moved 10 cm: the mean restarts at the new place instead of lagging between both.
        let moved = Pose::new(
            truth.position + Vector3::new(0.1, 0.0, 0.0),
            truth.orientation,
        );
        let d = detect(&mut source, &moved);
        let after = averager.update(&[d])[0].pose;
        assert!((after.position - moved.position).norm() < 0.025);
    }
}

//! The object-pose feed: before every tick the objects' poses are measured with seeded noise
//! ([`NoisyPoseSource`], σ 5 mm by default), still objects averaged over their frames
//! ([`StaticPoseAverager`]: one σ = 5 mm frame misses the gripper's capture range), and
//! published as `{<class>#<n>_pose}` blackboard entries and as [`PerceptionState`]'s tracked
//! objects.

use std::time::Duration;

use bt_engine::Tree;
use bt_engine::event::LogLevel;
use hoi_nodes::{PerceptionState, write_object_poses};
use hoi_perception::{ObjectInstance, ObjectPose, TrackedObject};
use hoi_sim::SimWorld;
use hoi_sim::object_poses::{DetectedObject, NoisyPoseSource, StaticPoseAverager};

/// A measurement this far (m) from an object's mean position restarts its mean (it moved).
pub const TRACK_JUMP_M: f64 = 0.03;

/// The seed of the pose noise for an episode's `seed`: the one derivation every episode uses.
pub fn pose_noise_seed(seed: u64) -> u64 {
    seed ^ 0x5eed
}

/// Measures, tracks and publishes the objects' poses.
pub struct ObjectPoseFeed {
    poses: NoisyPoseSource,
    tracker: StaticPoseAverager,
    detected: Vec<DetectedObject>,
}

impl std::fmt::Debug for ObjectPoseFeed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ObjectPoseFeed")
            .field("detected", &self.detected)
            .finish_non_exhaustive()
    }
}

impl ObjectPoseFeed {
    /// A feed for the episode of `seed`, with σ `noise_m` per axis (m).
    pub fn new(seed: u64, noise_m: f64) -> Self {
        ObjectPoseFeed {
            poses: NoisyPoseSource::new(pose_noise_seed(seed), noise_m),
            tracker: StaticPoseAverager::new(TRACK_JUMP_M),
            detected: Vec::new(),
        }
    }

    /// Measures the objects of `world` once and updates the tracks; returns the estimates.
    pub fn measure(&mut self, world: &SimWorld) -> &[DetectedObject] {
        let seen = self.poses.observe(world);
        self.detected = self.tracker.update(&seen);
        &self.detected
    }

    /// The latest estimates.
    pub fn detected(&self) -> &[DetectedObject] {
        &self.detected
    }

    /// Publishes the latest estimates into the tree: blackboard entries and tracked objects.
    pub fn publish(&self, tree: &mut Tree, now: Duration) {
        let write = write_object_poses(
            tree,
            self.detected.iter().map(|d| (d.instance.as_str(), d.pose)),
        );
        if let Err(e) = write {
            tree.log(
                LogLevel::Error,
                &format!("cannot publish object poses: {e}"),
            );
        }
        if let Some(state) = tree.resources_mut().get_mut::<PerceptionState>() {
            self.merge_into(state, now);
        }
    }

    /// Adds the estimates to the tracked objects the perception source did not report.
    pub fn merge_into(&self, state: &mut PerceptionState, now: Duration) {
        for d in &self.detected {
            let Ok(instance) = d.instance.parse::<ObjectInstance>() else {
                continue;
            };
            let tracked = TrackedObject {
                instance: instance.clone(),
                pose: ObjectPose::new(d.pose.position, d.pose.orientation),
                time: now,
            };
            match state.objects.iter_mut().find(|o| o.instance == instance) {
                Some(o) if o.time <= now => *o = tracked,
                Some(_) => {}
                None => state.objects.push(tracked),
            }
        }
    }
}

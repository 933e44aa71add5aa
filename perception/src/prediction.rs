//! What perception produces: HOI predictions, tracked object poses, and one step's frame.

use std::time::Duration;

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use crate::ids::{ObjectInstance, TrackId};
use crate::interaction::Interaction;

/// One prediction: "human `human` is (τ = 0) or will be (τ > 0) in `interaction` with object
/// `object` of class `object_class` at `time + horizon_s`, with probability `confidence`".
#[derive(Debug, Clone, PartialEq)]
pub struct HoiPrediction {
    /// When the observation the prediction rests on was made, on the local (simulated) clock.
    /// Ages (`max_age`) are measured from here.
    pub time: Duration,
    /// The human's track id.
    pub human: TrackId,
    /// The object's track id.
    pub object: TrackId,
    /// The object's class (`cup`).
    pub object_class: String,
    /// The predicate.
    pub interaction: Interaction,
    /// The anticipation horizon τ in seconds (0: detection of the present).
    pub horizon_s: f64,
    /// The probability in `[0, 1]`.
    pub confidence: f64,
}

impl HoiPrediction {
    /// The object as an instance (`cup#2`).
    pub fn instance(&self) -> ObjectInstance {
        ObjectInstance {
            class: self.object_class.clone(),
            track: self.object,
        }
    }

    /// Seconds from the prediction's observation to `now` (0 if it lies in the future).
    pub fn age_s(&self, now: Duration) -> f64 {
        now.saturating_sub(self.time).as_secs_f64()
    }

    /// Whether two predictions are about the same human, object, predicate and horizon.
    pub fn same_subject(&self, other: &HoiPrediction) -> bool {
        self.human == other.human
            && self.object == other.object
            && self.object_class == other.object_class
            && self.interaction == other.interaction
            && (self.horizon_s - other.horizon_s).abs() < HORIZON_TOLERANCE_S
    }
}

/// Horizons closer than this (in seconds) are the same horizon.
pub const HORIZON_TOLERANCE_S: f64 = 1e-3;

/// A rigid pose in the world frame (right-handed, Z up, origin at the robot base).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectPose {
    /// Position in metres.
    pub position: Vector3<f64>,
    /// Orientation of the object's frame relative to the world frame.
    pub orientation: UnitQuaternion<f64>,
}

impl ObjectPose {
    /// A pose from a position and an orientation.
    pub fn new(position: Vector3<f64>, orientation: UnitQuaternion<f64>) -> Self {
        ObjectPose {
            position,
            orientation,
        }
    }

    /// A pose at `position` with the world's orientation.
    pub fn at(x: f64, y: f64, z: f64) -> Self {
        Self::new(Vector3::new(x, y, z), UnitQuaternion::identity())
    }

    /// `[x, y, z, qw, qx, qy, qz]`, the order poses are written in trees.
    pub fn to_array(&self) -> [f64; 7] {
        let q = self.orientation.quaternion();
        let p = &self.position;
        [p.x, p.y, p.z, q.w, q.i, q.j, q.k]
    }

    /// A pose from `[x, y, z, qw, qx, qy, qz]`; the quaternion is normalised. `None` if a
    /// component is not finite or the quaternion is (near) zero.
    pub fn from_array(a: [f64; 7]) -> Option<Self> {
        if !a.iter().all(|v| v.is_finite()) {
            return None;
        }
        let q = Quaternion::new(a[3], a[4], a[5], a[6]);
        if q.norm() < 1e-9 {
            return None;
        }
        Some(Self::new(
            Vector3::new(a[0], a[1], a[2]),
            UnitQuaternion::from_quaternion(q),
        ))
    }
}

impl Default for ObjectPose {
    fn default() -> Self {
        Self::at(0.0, 0.0, 0.0)
    }
}

/// An object the tracker sees, with its pose.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackedObject {
    /// Which object (`cup#2`).
    pub instance: ObjectInstance,
    /// Where it is.
    pub pose: ObjectPose,
    /// When it was observed, on the local clock.
    pub time: Duration,
}

/// What one perception step yields: the latest prediction for every (human, object,
/// predicate, horizon) the source knows, and the latest pose of every tracked object.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PerceptionFrame {
    /// The step's time on the local clock.
    pub time: Duration,
    /// Latest predictions, one per (human, object, predicate, horizon).
    pub predictions: Vec<HoiPrediction>,
    /// Latest poses, one per object instance.
    pub objects: Vec<TrackedObject>,
}

impl PerceptionFrame {
    /// The latest pose of `instance`, if it is tracked.
    pub fn pose_of(&self, instance: &ObjectInstance) -> Option<&TrackedObject> {
        self.objects.iter().find(|o| &o.instance == instance)
    }
}

/// Keeps the latest prediction per subject and the latest pose per object, as sources that
/// receive partial updates (stream, replay) need.
#[derive(Debug, Clone, Default)]
pub(crate) struct LatestTable {
    predictions: Vec<HoiPrediction>,
    objects: Vec<TrackedObject>,
}

impl LatestTable {
    pub(crate) fn put_prediction(&mut self, p: HoiPrediction) {
        match self.predictions.iter_mut().find(|q| q.same_subject(&p)) {
            Some(q) => *q = p,
            None => self.predictions.push(p),
        }
    }

    pub(crate) fn put_object(&mut self, o: TrackedObject) {
        match self.objects.iter_mut().find(|q| q.instance == o.instance) {
            Some(q) => *q = o,
            None => self.objects.push(o),
        }
    }

    /// Drops entries observed before `cutoff` (they can no longer be evidence).
    pub(crate) fn prune_before(&mut self, cutoff: Duration) {
        self.predictions.retain(|p| p.time >= cutoff);
        self.objects.retain(|o| o.time >= cutoff);
    }

    pub(crate) fn frame(&self, time: Duration) -> PerceptionFrame {
        PerceptionFrame {
            time,
            predictions: self.predictions.clone(),
            objects: self.objects.clone(),
        }
    }
}

//! A rigid pose in the world frame (right-handed, Z up, origin at the robot base).

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// A position and an orientation, in metres and as a unit quaternion.
///
/// Written `x;y;z;qw;qx;qy;qz` in trees (BT.CPP's vector convention); see [`Pose::to_array`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Position in metres.
    pub position: Vector3<f64>,
    /// Orientation of the body frame relative to the world frame.
    pub orientation: UnitQuaternion<f64>,
}

impl Pose {
    /// A pose from its position and orientation.
    pub fn new(position: Vector3<f64>, orientation: UnitQuaternion<f64>) -> Self {
        Self {
            position,
            orientation,
        }
    }

    /// The identity pose (world origin, world axes).
    pub fn identity() -> Self {
        Self::new(Vector3::zeros(), UnitQuaternion::identity())
    }

    /// The same pose as an nalgebra isometry.
    pub fn to_isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.position), self.orientation)
    }

    /// A pose from an nalgebra isometry.
    pub fn from_isometry(iso: &Isometry3<f64>) -> Self {
        Self::new(iso.translation.vector, iso.rotation)
    }

    /// `[x, y, z, qw, qx, qy, qz]`, the order poses are written in trees.
    pub fn to_array(&self) -> [f64; 7] {
        let q = self.orientation.quaternion();
        [
            self.position.x,
            self.position.y,
            self.position.z,
            q.w,
            q.i,
            q.j,
            q.k,
        ]
    }

    /// Whether every component is finite (a NaN pose is never commanded).
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }

    /// Angle in radians between this orientation and `other`'s, in `[0, π]`.
    pub fn angle_to(&self, other: &Pose) -> f64 {
        self.orientation.angle_to(&other.orientation)
    }
}

impl Default for Pose {
    fn default() -> Self {
        Self::identity()
    }
}

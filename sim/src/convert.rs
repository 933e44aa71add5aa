//! Conversions between nalgebra `f64` (control maths) and rapier's glam `f32` types, in one place
//! so that the precision loss happens only at this boundary.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rapier3d::math::{Pose as RapierPose, Rotation, Vector};

/// nalgebra vector → glam vector.
pub fn to_glam(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

/// glam vector → nalgebra vector.
pub fn from_glam(v: Vector) -> Vector3<f64> {
    Vector3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
}

/// nalgebra quaternion → glam quaternion.
pub fn rotation_to_glam(q: &UnitQuaternion<f64>) -> Rotation {
    Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32).normalize()
}

/// glam quaternion → nalgebra unit quaternion.
pub fn rotation_from_glam(q: Rotation) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(
        f64::from(q.w),
        f64::from(q.x),
        f64::from(q.y),
        f64::from(q.z),
    ))
}

/// nalgebra isometry → rapier pose.
pub fn pose_to_rapier(iso: &Isometry3<f64>) -> RapierPose {
    RapierPose::from_parts(
        to_glam(&iso.translation.vector),
        rotation_to_glam(&iso.rotation),
    )
}

/// rapier pose → nalgebra isometry.
pub fn pose_from_rapier(pose: &RapierPose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(from_glam(pose.translation)),
        rotation_from_glam(pose.rotation),
    )
}

//! The parallel gripper: two fingers closing along the TCP's y axis at 0.1 m/s, finger stroke
//! 0–0.04 m each (width 0–0.08 m).
//!
//! The fingers are not collision bodies. Holding is decided by geometry: an object is *enclosed*
//! when, in the TCP frame, (1) its axis is within 20° of perpendicular to the finger direction y,
//! (2) the point of its axis nearest the TCP lies more than 5 mm inside both ends of the object,
//! (3) that point is within a quarter diameter of the TCP in the x–z plane, and (4) the object
//! fits between the fingers: `|y| + d/2 ≤ width/2 + 2 mm`. The world tests (4) at the full
//! opening while the closing fingers are still wider than the object (a finger that reaches an
//! off-centre object pushes it to the centre). Closing fingers stop at an enclosed
//! object's diameter and a fixed joint then attaches it to the hand (rapier impulse joint, contacts
//! between the two disabled); nothing else is ever held. Opening releases it.

use nalgebra::{Isometry3, Vector3};

use crate::objects::SimObject;

/// Finger speed (m/s of width change).
pub const GRIPPER_SPEED: f64 = 0.1;
/// Largest opening (m).
pub const GRIPPER_MAX_WIDTH: f64 = 0.08;
/// How far a `Grasp`'s expected width may be from the object's diameter (m).
pub const GRASP_WIDTH_TOLERANCE: f64 = 0.01;

/// Whether `object` at `object_pose` is enclosed by fingers `width` apart at `tcp`.
pub fn encloses(
    tcp: &Isometry3<f64>,
    width: f64,
    object: &SimObject,
    object_pose: &Isometry3<f64>,
) -> bool {
    let d = 2.0 * object.spec.radius;
    let rel = tcp.inverse() * object_pose;
    let c = rel.translation.vector;
    let axis = rel.rotation * Vector3::z();
    if axis.y.abs() > 20f64.to_radians().sin() {
        return false;
    }
    // Nearest point of the axis line to the TCP origin.
    let s = -c.dot(&axis);
    if s.abs() > object.spec.height / 2.0 - 0.005 {
        return false;
    }
    let p = c + axis * s;
    (p.x * p.x + p.z * p.z).sqrt() <= d / 4.0 && p.y.abs() + d / 2.0 <= width / 2.0 + 0.002
}

#[cfg(test)]
mod tests {
    use nalgebra::{Translation3, UnitQuaternion};
    use rapier3d::prelude::RigidBodyHandle;

    use super::*;
    use crate::objects::CylinderSpec;

    fn bottle() -> SimObject {
        SimObject {
            name: "bottle".into(),
            body: RigidBodyHandle::invalid(),
            spec: CylinderSpec::bottle(),
        }
    }

    /// A TCP pointing down (z toward −world z) at `p`.
    fn tcp_down(p: Vector3<f64>) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(p),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI),
        )
    }

    #[test]
    fn an_upright_bottle_between_open_fingers_is_enclosed() {
        let bottle_pose = Isometry3::translation(0.5, 0.0, 0.285);
        let tcp = tcp_down(Vector3::new(0.5, 0.005, 0.35));
        assert!(encloses(&tcp, 0.08, &bottle(), &bottle_pose));
    }

    #[test]
    fn a_bottle_beside_the_fingers_above_them_or_wider_than_the_opening_is_not() {
        let bottle_pose = Isometry3::translation(0.5, 0.0, 0.285);
        let b = bottle();
        // 3 cm to the side along the finger axis: it does not fit between them.
        assert!(!encloses(
            &tcp_down(Vector3::new(0.5, 0.03, 0.35)),
            0.08,
            &b,
            &bottle_pose
        ));
        // 2 cm off along x: fingers would only graze it.
        assert!(!encloses(
            &tcp_down(Vector3::new(0.52, 0.0, 0.35)),
            0.08,
            &b,
            &bottle_pose
        ));
        // Above its top.
        assert!(!encloses(
            &tcp_down(Vector3::new(0.5, 0.0, 0.40)),
            0.08,
            &b,
            &bottle_pose
        ));
        // Fingers already narrower than the bottle.
        assert!(!encloses(
            &tcp_down(Vector3::new(0.5, 0.0, 0.35)),
            0.05,
            &b,
            &bottle_pose
        ));
    }
}

//! The Panda as rapier bodies: one multibody (reduced coordinates) built from the DH table of
//! [`hoi_robot::kinematics`], with the identified link masses, centres of mass and inertia tensors
//! (Gaz et al. 2019, as in franka_description's `inertial.yaml` / MuJoCo Menagerie's `panda.xml`,
//! whose link frames are the DH frames) and capsule colliders.
//!
//! Each revolute joint frame on the parent is `RotX(α) TransX(a) TransZ(d)`, rotated so that
//! rapier's free axis (local x) is the DH z axis; on the child it is that same x→z rotation, so the
//! rapier joint coordinate is the DH angle θ. The hand (0.73 kg) and its fingers are merged into
//! link 7: the gripper is not articulated yet.

use std::f32::consts::FRAC_PI_2;

use hoi_robot::kinematics::{JointVector, PANDA_DOF, PandaKinematics};
use nalgebra::Isometry3;
use rapier3d::prelude::*;

use crate::convert::pose_to_rapier;

/// Inertial data of one link in its DH frame.
#[derive(Debug, Clone, Copy)]
pub struct LinkInertia {
    /// Mass (kg).
    pub mass: f32,
    /// Centre of mass (m).
    pub com: [f32; 3],
    /// `[ixx, iyy, izz, ixy, ixz, iyz]` about the centre of mass (kg m²).
    pub inertia: [f32; 6],
}

/// Links 1–7 (Menagerie `panda.xml`).
pub const PANDA_LINK_INERTIA: [LinkInertia; PANDA_DOF] = [
    LinkInertia {
        mass: 4.970684,
        com: [0.003875, 0.002081, -0.04762],
        inertia: [0.70337, 0.70661, 0.009117, -0.000139, 0.006772, 0.019169],
    },
    LinkInertia {
        mass: 0.646926,
        com: [-0.003141, -0.02872, 0.003495],
        inertia: [0.007962, 0.02811, 0.025995, -0.003925, 0.010254, 0.000704],
    },
    LinkInertia {
        mass: 3.228604,
        com: [0.027518, 0.039252, -0.066502],
        inertia: [0.037242, 0.036155, 0.01083, -0.004761, -0.011396, -0.012805],
    },
    LinkInertia {
        mass: 3.587895,
        com: [-0.05317, 0.104419, 0.027454],
        inertia: [0.025853, 0.019552, 0.028323, 0.007796, -0.001332, 0.008641],
    },
    LinkInertia {
        mass: 1.225946,
        com: [-0.011953, 0.041065, -0.038437],
        inertia: [0.035549, 0.029474, 0.008627, -0.002117, -0.004037, 0.000229],
    },
    LinkInertia {
        mass: 1.666555,
        com: [0.060149, -0.014117, -0.010517],
        inertia: [0.001964, 0.004354, 0.005433, 0.000109, -0.001158, 0.000341],
    },
    LinkInertia {
        mass: 0.735522,
        com: [0.010517, -0.004252, 0.061597],
        inertia: [
            0.012516, 0.010027, 0.004815, -0.000428, -0.001196, -0.000741,
        ],
    },
];

/// The hand in its own frame (flange, turned −π/4): mass, centre of mass, principal inertia.
pub const PANDA_HAND_INERTIA: LinkInertia = LinkInertia {
    mass: 0.73,
    com: [-0.01, 0.0, 0.03],
    inertia: [0.001, 0.0025, 0.0017, 0.0, 0.0, 0.0],
};

/// Each finger: 15 g at 5.84 cm along the hand's z axis.
pub const PANDA_FINGER_MASS: f32 = 0.015;

/// Capsule colliders `(a, b, radius)` in each link's DH frame, index 0 = the base (link 0).
/// Radii follow franka_description's `*_sc` capsules (0.04–0.06 m); the segments run along
/// each link's body between its joints.
pub const PANDA_CAPSULES: [([f32; 3], [f32; 3], f32); PANDA_DOF + 1] = [
    ([0.0, 0.0, 0.03], [0.0, 0.0, 0.14], 0.06),
    ([0.0, 0.0, -0.19], [0.0, 0.0, 0.0], 0.06),
    ([0.0, 0.0, 0.0], [0.0, -0.15, 0.0], 0.06),
    ([0.0, 0.0, -0.15], [0.0825, 0.0, 0.0], 0.06),
    ([0.0, 0.0, 0.0], [-0.0825, 0.12, 0.0], 0.055),
    ([0.0, 0.0, -0.26], [0.0, 0.0, -0.02], 0.05),
    ([0.0, 0.0, 0.0], [0.088, 0.0, 0.0], 0.05),
    ([0.0, 0.0, 0.0], [0.0, 0.0, 0.08], 0.04),
];

/// Hand capsule in the hand frame: across the palm (the fingers move along the hand's y axis).
/// The hand body ends where the fingers start, 5.84 cm along the hand's z axis (the fingertips,
/// 4.5 cm long, reach the TCP at 10.34 cm), so the capsule's surface stops there: a side grasp
/// of a 6.6 cm bottle with its axis at the TCP leaves 1.2 cm between palm and bottle, as on the
/// real hand.
pub const PANDA_HAND_CAPSULE: ([f32; 3], [f32; 3], f32) =
    ([0.0, -0.08, 0.0334], [0.0, 0.08, 0.0334], 0.025);

/// Handles of the arm's bodies in a rapier world.
#[derive(Debug, Clone)]
pub struct PandaHandles {
    /// Link 0 (the fixed base) and links 1–7; link 7 carries the hand.
    pub links: [RigidBodyHandle; PANDA_DOF + 1],
    /// The multibody joints 1–7.
    pub joints: [MultibodyJointHandle; PANDA_DOF],
}

impl PandaHandles {
    /// Handle of link 7 (with the hand), whose multibody link id is 7.
    pub fn tool_link(&self) -> RigidBodyHandle {
        self.links[PANDA_DOF]
    }
}

fn mass_properties(link: &LinkInertia) -> MassProperties {
    let [ixx, iyy, izz, ixy, ixz, iyz] = link.inertia;
    let inertia = Matrix::from_cols(
        Vector::new(ixx, ixy, ixz),
        Vector::new(ixy, iyy, iyz),
        Vector::new(ixz, iyz, izz),
    );
    MassProperties::with_inertia_matrix(Vector::from_array(link.com), link.mass, inertia)
}

fn link7_with_hand() -> MassProperties {
    let hand_pose = pose_to_rapier(&PandaKinematics::link7_to_hand());
    let hand = mass_properties(&PANDA_HAND_INERTIA).transform_by(&hand_pose);
    let fingers = MassProperties::new(
        Vector::new(0.0, 0.0, 0.0584),
        2.0 * PANDA_FINGER_MASS,
        Vector::splat(1e-6),
    )
    .transform_by(&hand_pose);
    mass_properties(&PANDA_LINK_INERTIA[PANDA_DOF - 1]) + hand + fingers
}

fn capsule(a: [f32; 3], b: [f32; 3], radius: f32) -> ColliderBuilder {
    // Density 0: the bodies' mass comes from the identified values alone.
    ColliderBuilder::capsule_from_endpoints(Vector::from_array(a), Vector::from_array(b), radius)
        .density(0.0)
}

/// Builds the arm into `world` with its base at `base` and the joints at `q`, arm links without
/// gravity (the Franka compensates gravity itself) and without self-contacts.
pub fn build_panda(
    world: &mut PhysicsWorld,
    kinematics: &PandaKinematics,
    base: &Isometry3<f64>,
    q: &JointVector,
) -> PandaHandles {
    let base_body = world.insert_body(RigidBodyBuilder::fixed().pose(pose_to_rapier(base)));
    let (a, b, r) = PANDA_CAPSULES[0];
    world.insert_collider(capsule(a, b, r), Some(base_body));
    let mut links = [base_body; PANDA_DOF + 1];
    let mut joints = Vec::with_capacity(PANDA_DOF);
    // Rapier's free revolute axis is local x; this rotation takes x to the DH z axis.
    let x_to_z = Rotation::from_axis_angle(Vector::Y, -FRAC_PI_2);
    let mut frame = *base;
    for i in 0..PANDA_DOF {
        frame *= kinematics.joints[i].transform(q[i]);
        let mprops = if i == PANDA_DOF - 1 {
            link7_with_hand()
        } else {
            mass_properties(&PANDA_LINK_INERTIA[i])
        };
        let body = world.insert_body(
            RigidBodyBuilder::dynamic()
                .pose(pose_to_rapier(&frame))
                .additional_mass_properties(mprops)
                .gravity_scale(0.0)
                .can_sleep(false),
        );
        let (a, b, r) = PANDA_CAPSULES[i + 1];
        world.insert_collider(capsule(a, b, r), Some(body));
        if i == PANDA_DOF - 1 {
            let (a, b, r) = PANDA_HAND_CAPSULE;
            let hand = pose_to_rapier(&PandaKinematics::link7_to_hand());
            let (a, b) = (hand * Vector::from_array(a), hand * Vector::from_array(b));
            world.insert_collider(capsule(a.to_array(), b.to_array(), r), Some(body));
        }
        let dh = &kinematics.joints[i];
        let fixed = pose_to_rapier(&dh.fixed_transform());
        let joint = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
            .local_frame1(Pose::from_parts(fixed.translation, fixed.rotation * x_to_z))
            .local_frame2(Pose::from_rotation(x_to_z))
            .limits(JointAxis::AngX, [dh.q_min as f32, dh.q_max as f32]);
        let handle = world
            .insert_multibody_joint(links[i], body, joint)
            .unwrap_or_else(|| unreachable!("a chain link has exactly one parent"));
        joints.push(handle);
        links[i + 1] = body;
    }
    let joints: [MultibodyJointHandle; PANDA_DOF] = joints
        .try_into()
        .unwrap_or_else(|_| unreachable!("seven joints were inserted"));
    let handles = PandaHandles { links, joints };
    if let Some((mb, _)) = world.multibody_joints.get_mut(handles.joints[0]) {
        mb.set_self_contacts_enabled(false);
        // The root is free until forward kinematics has run once (rapier 0.36).
        mb.forward_kinematics(&world.bodies, true);
        let disp: Vec<f32> = q.iter().map(|&v| v as f32).collect();
        mb.apply_displacements(&disp);
        mb.forward_kinematics(&world.bodies, true);
        mb.update_rigid_bodies(&mut world.bodies, true);
    }
    handles
}

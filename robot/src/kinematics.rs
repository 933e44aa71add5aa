//! Franka Emika Panda kinematics: modified (Craig) DH table, forward kinematics, the geometric
//! Jacobian and a damped-least-squares inverse kinematics used by reachability queries.
//!
//! Frame `i` is reached from frame `i − 1` by `RotX(α_{i−1}) TransX(a_{i−1}) RotZ(θ_i) TransZ(d_i)`
//! (Franka's documentation, franka_description). The flange is 0.107 m along joint 7's z axis; the
//! hand is turned by −π/4 about the flange's z axis and the tool centre point (TCP) is 0.1034 m
//! further along the hand's z axis.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{
    Isometry3, Matrix6, SMatrix, SVector, Translation3, UnitQuaternion, Vector3, Vector6,
};
use thiserror::Error;

use crate::pose::Pose;

/// Number of arm joints.
pub const PANDA_DOF: usize = 7;

/// A joint-space vector of the arm (positions, velocities or torques).
pub type JointVector = SVector<f64, PANDA_DOF>;

/// The 6×7 geometric Jacobian `[v; ω]` of the arm, and the shape of `(Jᵀ)^#`.
pub type Matrix6x7<T> = SMatrix<T, 6, PANDA_DOF>;

/// One row of the modified DH table with the joint's limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhJoint {
    /// `a_{i−1}`: offset along the previous frame's x axis (m).
    pub a: f64,
    /// `d_i`: offset along this joint's z axis (m).
    pub d: f64,
    /// `α_{i−1}`: twist about the previous frame's x axis (rad).
    pub alpha: f64,
    /// Lower position limit (rad).
    pub q_min: f64,
    /// Upper position limit (rad).
    pub q_max: f64,
    /// Velocity limit (rad/s).
    pub dq_max: f64,
    /// Torque limit (Nm).
    pub tau_max: f64,
}

impl DhJoint {
    /// The transform from the previous frame to this joint's frame at angle `theta`.
    pub fn transform(&self, theta: f64) -> Isometry3<f64> {
        self.fixed_transform() * rot_z(theta)
    }

    /// The part of [`DhJoint::transform`] that does not depend on the joint angle:
    /// `RotX(α) TransX(a) TransZ(d)` (RotZ and TransZ commute, so θ can be applied last).
    pub fn fixed_transform(&self) -> Isometry3<f64> {
        rot_x(self.alpha) * trans(self.a, 0.0, 0.0) * trans(0.0, 0.0, self.d)
    }
}

/// The Panda's DH table and joint limits (Franka documentation).
pub const PANDA_JOINTS: [DhJoint; PANDA_DOF] = [
    DhJoint {
        a: 0.0,
        d: 0.333,
        alpha: 0.0,
        q_min: -2.8973,
        q_max: 2.8973,
        dq_max: 2.1750,
        tau_max: 87.0,
    },
    DhJoint {
        a: 0.0,
        d: 0.0,
        alpha: -FRAC_PI_2,
        q_min: -1.7628,
        q_max: 1.7628,
        dq_max: 2.1750,
        tau_max: 87.0,
    },
    DhJoint {
        a: 0.0,
        d: 0.316,
        alpha: FRAC_PI_2,
        q_min: -2.8973,
        q_max: 2.8973,
        dq_max: 2.1750,
        tau_max: 87.0,
    },
    DhJoint {
        a: 0.0825,
        d: 0.0,
        alpha: FRAC_PI_2,
        q_min: -3.0718,
        q_max: -0.0698,
        dq_max: 2.1750,
        tau_max: 87.0,
    },
    DhJoint {
        a: -0.0825,
        d: 0.384,
        alpha: -FRAC_PI_2,
        q_min: -2.8973,
        q_max: 2.8973,
        dq_max: 2.6100,
        tau_max: 12.0,
    },
    DhJoint {
        a: 0.0,
        d: 0.0,
        alpha: FRAC_PI_2,
        q_min: -0.0175,
        q_max: 3.7525,
        dq_max: 2.6100,
        tau_max: 12.0,
    },
    DhJoint {
        a: 0.088,
        d: 0.0,
        alpha: FRAC_PI_2,
        q_min: -2.8973,
        q_max: 2.8973,
        dq_max: 2.6100,
        tau_max: 12.0,
    },
];

/// Flange offset along joint 7's z axis (m).
pub const PANDA_FLANGE_D: f64 = 0.107;
/// Hand rotation about the flange z axis (rad).
pub const PANDA_HAND_YAW: f64 = -std::f64::consts::FRAC_PI_4;
/// TCP offset along the hand's z axis (m).
pub const PANDA_TCP_D: f64 = 0.1034;

/// The home posture `[0, −π/4, 0, −3π/4, 0, π/2, π/4]`.
pub fn panda_home() -> JointVector {
    use std::f64::consts::PI;
    JointVector::from([
        0.0,
        -PI / 4.0,
        0.0,
        -3.0 * PI / 4.0,
        0.0,
        PI / 2.0,
        PI / 4.0,
    ])
}

/// Why an inverse-kinematics query found no posture.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum IkError {
    /// The iteration ended without reaching the pose within tolerance.
    #[error(
        "no joint posture within limits reaches the pose (residual {position_m:.4} m, {angle_rad:.4} rad)"
    )]
    NotConverged {
        /// Remaining position error (m).
        position_m: f64,
        /// Remaining orientation error (rad).
        angle_rad: f64,
    },
    /// The pose or the seed contains NaN or infinity.
    #[error("pose or seed is not finite")]
    NotFinite,
}

/// Kinematics of the Panda arm with its hand: FK to every joint frame and the TCP, and the
/// geometric Jacobian at the TCP.
#[derive(Debug, Clone, PartialEq)]
pub struct PandaKinematics {
    /// DH rows and limits of the seven joints.
    pub joints: [DhJoint; PANDA_DOF],
    /// Transform from joint 7's frame to the TCP.
    pub flange_to_tcp: Isometry3<f64>,
}

impl Default for PandaKinematics {
    fn default() -> Self {
        Self::new()
    }
}

impl PandaKinematics {
    /// The Panda with its hand (TCP between the fingertips).
    pub fn new() -> Self {
        Self {
            joints: PANDA_JOINTS,
            flange_to_tcp: Self::link7_to_hand() * trans(0.0, 0.0, PANDA_TCP_D),
        }
    }

    /// Transform from joint 7's frame to the hand frame (flange offset, then −π/4 about z).
    pub fn link7_to_hand() -> Isometry3<f64> {
        trans(0.0, 0.0, PANDA_FLANGE_D) * rot_z(PANDA_HAND_YAW)
    }

    /// World poses of the seven joint frames (frame `i` has joint `i`'s axis as its z axis).
    pub fn joint_frames(&self, q: &JointVector) -> [Isometry3<f64>; PANDA_DOF] {
        let mut frames = [Isometry3::identity(); PANDA_DOF];
        let mut t = Isometry3::identity();
        for (i, joint) in self.joints.iter().enumerate() {
            t *= joint.transform(q[i]);
            frames[i] = t;
        }
        frames
    }

    /// World pose of the TCP.
    pub fn tcp_isometry(&self, q: &JointVector) -> Isometry3<f64> {
        self.joint_frames(q)[PANDA_DOF - 1] * self.flange_to_tcp
    }

    /// World pose of the TCP as a [`Pose`].
    pub fn forward(&self, q: &JointVector) -> Pose {
        Pose::from_isometry(&self.tcp_isometry(q))
    }

    /// Geometric ("zero") Jacobian at the TCP in the world frame: rows `[v; ω]`.
    pub fn jacobian(&self, q: &JointVector) -> Matrix6x7<f64> {
        let frames = self.joint_frames(q);
        let p_tcp = (frames[PANDA_DOF - 1] * self.flange_to_tcp)
            .translation
            .vector;
        let mut jac = Matrix6x7::zeros();
        for (i, frame) in frames.iter().enumerate() {
            let z = frame.rotation * Vector3::z();
            let o = frame.translation.vector;
            let v = z.cross(&(p_tcp - o));
            jac.fixed_view_mut::<3, 1>(0, i).copy_from(&v);
            jac.fixed_view_mut::<3, 1>(3, i).copy_from(&z);
        }
        jac
    }

    /// Both the TCP pose and the Jacobian, sharing one pass over the chain.
    pub fn forward_with_jacobian(&self, q: &JointVector) -> (Pose, Matrix6x7<f64>) {
        (self.forward(q), self.jacobian(q))
    }

    /// Whether every joint is within its position limits.
    pub fn within_joint_limits(&self, q: &JointVector) -> bool {
        self.joints
            .iter()
            .zip(q.iter())
            .all(|(j, &v)| v >= j.q_min && v <= j.q_max)
    }

    /// Clamps every joint into its position limits.
    pub fn clamp_to_limits(&self, q: &JointVector) -> JointVector {
        JointVector::from_fn(|i, _| q[i].clamp(self.joints[i].q_min, self.joints[i].q_max))
    }

    /// Inverse kinematics by damped least squares, keeping every iterate within the joint
    /// limits: first from `seed` (the current posture: the nearest solution), then, since joint
    /// clamping can trap the iteration, from a few fixed postures spread over the workspace.
    /// Tolerances: 0.1 mm and 1 mrad.
    pub fn inverse(&self, target: &Pose, seed: &JointVector) -> Result<JointVector, IkError> {
        use std::f64::consts::FRAC_PI_2;
        if !target.is_finite() || seed.iter().any(|v| !v.is_finite()) {
            return Err(IkError::NotFinite);
        }
        let mut best = match self.inverse_from(target, seed) {
            Ok(q) => return Ok(q),
            Err(e) => e,
        };
        let home = panda_home();
        let restarts = [
            home,
            JointVector::from([0.0, 0.0, 0.0, -FRAC_PI_2, 0.0, FRAC_PI_2, 0.0]),
            JointVector::from([0.0, 0.3, 0.0, -2.2, 0.0, 2.5, 0.8]),
            JointVector::from([0.8, -0.3, 0.0, -2.0, 0.0, 1.7, 0.8]),
            JointVector::from([-0.8, -0.3, 0.0, -2.0, 0.0, 1.7, 0.8]),
            JointVector::from([0.0, -0.3, 0.0, -2.0, -FRAC_PI_2, 1.5, 0.0]),
            JointVector::from([0.0, -0.3, 0.0, -2.0, FRAC_PI_2, 1.5, 0.0]),
        ];
        for start in &restarts {
            match self.inverse_from(target, start) {
                Ok(q) => return Ok(q),
                Err(IkError::NotConverged {
                    position_m,
                    angle_rad,
                }) => {
                    if let IkError::NotConverged {
                        position_m: p,
                        angle_rad: a,
                    } = best
                    {
                        if position_m + angle_rad < p + a {
                            best = IkError::NotConverged {
                                position_m,
                                angle_rad,
                            };
                        }
                    }
                }
                Err(e) => return Err(e),
            }
        }
        Err(best)
    }

    fn inverse_from(&self, target: &Pose, seed: &JointVector) -> Result<JointVector, IkError> {
        const MAX_ITERATIONS: usize = 300;
        const POSITION_TOLERANCE_M: f64 = 1e-4;
        const ANGLE_TOLERANCE_RAD: f64 = 1e-3;
        // Damping keeps steps bounded near singularities (λ² on the 6×6 normal matrix).
        const LAMBDA_SQ: f64 = 1e-3;
        // Gain of the nullspace pull toward mid-range, which keeps joints off their limits.
        const MID_RANGE_GAIN: f64 = 0.05;
        let mid = JointVector::from_fn(|i, _| 0.5 * (self.joints[i].q_min + self.joints[i].q_max));
        let mut q = self.clamp_to_limits(seed);
        let mut residual = (f64::INFINITY, f64::INFINITY);
        for _ in 0..MAX_ITERATIONS {
            let current = self.forward(&q);
            let e_p = target.position - current.position;
            let e_o = (target.orientation * current.orientation.inverse()).scaled_axis();
            residual = (e_p.norm(), e_o.norm());
            if residual.0 < POSITION_TOLERANCE_M && residual.1 < ANGLE_TOLERANCE_RAD {
                return Ok(q);
            }
            let mut err = Vector6::zeros();
            err.fixed_rows_mut::<3>(0).copy_from(&e_p);
            err.fixed_rows_mut::<3>(3).copy_from(&e_o);
            let jac = self.jacobian(&q);
            let normal = jac * jac.transpose() + Matrix6::identity() * LAMBDA_SQ;
            let Some(chol) = normal.cholesky() else {
                break;
            };
            let jt_solve = jac.transpose() * chol.solve(&jac);
            let nullspace = SMatrix::<f64, PANDA_DOF, PANDA_DOF>::identity() - jt_solve;
            // Near the solution the damped projector's leak would bias it: pull only while far.
            let gain = if residual.0 > 0.01 || residual.1 > 0.05 {
                MID_RANGE_GAIN
            } else {
                0.0
            };
            let mut dq = jac.transpose() * chol.solve(&err) + nullspace * ((mid - q) * gain);
            // Bound the step so the linearisation stays valid.
            let step = dq.amax();
            if step > 0.2 {
                dq *= 0.2 / step;
            }
            q = self.clamp_to_limits(&(q + dq));
        }
        Err(IkError::NotConverged {
            position_m: residual.0,
            angle_rad: residual.1,
        })
    }
}

fn rot_x(angle: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), angle),
    )
}

fn rot_z(angle: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle),
    )
}

fn trans(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::translation(x, y, z)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_pose() -> JointVector {
        JointVector::from([0.3, -0.5, 0.2, -2.0, 0.1, 1.8, 0.5])
    }

    #[test]
    fn fk_at_home_matches_the_dh_reference() {
        let kin = PandaKinematics::new();
        let tcp = kin.forward(&panda_home());
        let expected = Vector3::new(0.306891, 0.0, 0.486882);
        assert!(
            (tcp.position - expected).amax() < 1e-6,
            "{:?}",
            tcp.position
        );
        // R = diag(1, −1, −1): quaternion (w, x, y, z) = (0, ±1, 0, 0).
        let r = tcp.orientation.to_rotation_matrix();
        let expected_r = nalgebra::Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0));
        assert!((r.matrix() - expected_r).amax() < 1e-9, "{r}");
    }

    #[test]
    fn fk_at_the_second_check_pose_matches_the_dh_reference() {
        let kin = PandaKinematics::new();
        let tcp = kin.forward(&check_pose());
        let expected = Vector3::new(0.377493, 0.241941, 0.578609);
        assert!(
            (tcp.position - expected).amax() < 1e-6,
            "{:?}",
            tcp.position
        );
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let kin = PandaKinematics::new();
        for q in [panda_home(), check_pose()] {
            let jac = kin.jacobian(&q);
            let h = 1e-7;
            for i in 0..PANDA_DOF {
                let mut qp = q;
                let mut qm = q;
                qp[i] += h;
                qm[i] -= h;
                let tp = kin.forward(&qp);
                let tm = kin.forward(&qm);
                let dv = (tp.position - tm.position) / (2.0 * h);
                let dw = (tp.orientation * tm.orientation.inverse()).scaled_axis() / (2.0 * h);
                for r in 0..3 {
                    assert!(
                        (jac[(r, i)] - dv[r]).abs() < 1e-6,
                        "v col {i}: {} vs {}",
                        jac[(r, i)],
                        dv[r]
                    );
                    assert!(
                        (jac[(r + 3, i)] - dw[r]).abs() < 1e-6,
                        "ω col {i}: {} vs {}",
                        jac[(r + 3, i)],
                        dw[r]
                    );
                }
            }
        }
    }

    #[test]
    fn ik_recovers_a_reachable_pose_within_limits() {
        let kin = PandaKinematics::new();
        let target = kin.forward(&check_pose());
        let q = kin.inverse(&target, &panda_home()).unwrap();
        assert!(kin.within_joint_limits(&q));
        let reached = kin.forward(&q);
        assert!((reached.position - target.position).norm() < 1e-4);
        assert!(reached.angle_to(&target) < 1e-3);
    }

    /// Poses of random postures within the limits (a fixed-seed LCG: deterministic).
    fn random_reachable_poses(n: usize) -> Vec<Pose> {
        let kin = PandaKinematics::new();
        let mut state: u64 = 0x2545_f491_4f6c_dd1d;
        let mut unit = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..n)
            .map(|_| {
                let q = JointVector::from_fn(|i, _| {
                    let j = &kin.joints[i];
                    // Stay 5 % inside the limits.
                    let span = j.q_max - j.q_min;
                    j.q_min + span * (0.05 + 0.9 * unit())
                });
                kin.forward(&q)
            })
            .collect()
    }

    #[test]
    fn ik_from_home_finds_nearly_every_reachable_pose() {
        let kin = PandaKinematics::new();
        let poses = random_reachable_poses(200);
        let single = poses
            .iter()
            .filter(|p| kin.inverse_from(p, &panda_home()).is_ok())
            .count();
        let with_restarts = poses
            .iter()
            .filter(|p| kin.inverse(p, &panda_home()).is_ok())
            .count();
        eprintln!("IK from home: {single}/200 from one seed, {with_restarts}/200 with restarts");
        assert!(with_restarts >= 190, "{with_restarts}");
        assert!(with_restarts >= single);
    }

    #[test]
    fn ik_refuses_a_pose_out_of_reach() {
        let kin = PandaKinematics::new();
        let mut target = kin.forward(&panda_home());
        target.position = Vector3::new(1.5, 0.0, 0.5);
        assert!(matches!(
            kin.inverse(&target, &panda_home()),
            Err(IkError::NotConverged { .. })
        ));
    }
}

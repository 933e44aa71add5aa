//! Safety limits that every [`Robot`](crate::Robot) implementation enforces, and the reports it
//! gives when it refuses or clamps a command.
//!
//! Refused: a target outside the workspace box, a pose no posture within the joint limits
//! reaches, a nullspace posture outside the joint limits, a non-finite value, a gripper width out
//! of the stroke. Clamped (and reported): desired TCP speeds above the Cartesian limits, stiffness
//! outside the controller's ranges; the controller itself clamps force, torque and torque rate.

use nalgebra::Vector3;
use thiserror::Error;

use crate::command::{CartesianStiffness, CommandHandle, ImpedanceTarget};
use crate::kinematics::{IkError, JointVector, PandaKinematics};
use crate::pose::Pose;

/// Largest inverse-kinematics position residual (m) with which a setpoint still counts as
/// reachable (see [`SafetyLimits::check_target`]).
pub const IK_NEAR_MISS_M: f64 = 5e-3;
/// Largest inverse-kinematics orientation residual (rad) with which a setpoint still counts
/// as reachable.
pub const IK_NEAR_MISS_RAD: f64 = 0.02;

/// An axis-aligned box the TCP target must lie in (world frame, metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkspaceBox {
    /// Lower corner.
    pub min: Vector3<f64>,
    /// Upper corner.
    pub max: Vector3<f64>,
}

impl WorkspaceBox {
    /// Whether `p` lies inside the box (boundary included).
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        (0..3).all(|i| p[i] >= self.min[i] && p[i] <= self.max[i])
    }
}

impl Default for WorkspaceBox {
    /// In front of and beside the base, above its mounting plane, within the Panda's 0.855 m reach.
    fn default() -> Self {
        Self {
            min: Vector3::new(-0.3, -0.8, 0.0),
            max: Vector3::new(0.9, 0.8, 1.2),
        }
    }
}

/// The limits an implementation enforces on every command and every control tick.
#[derive(Debug, Clone, PartialEq)]
pub struct SafetyLimits {
    /// Where TCP targets may lie.
    pub workspace: WorkspaceBox,
    /// Largest commanded TCP linear speed (m/s); Franka's limit is 1.7 m/s.
    pub max_tcp_speed: f64,
    /// Largest commanded TCP angular speed (rad/s); Franka's limit is 2.5 rad/s.
    pub max_tcp_angular_speed: f64,
    /// Largest torque change per second (Nm/s); Franka's limit is 1000 Nm/s.
    pub max_torque_rate: f64,
    /// Largest commanded task force at the TCP (N).
    pub max_force: f64,
    /// Largest commanded task moment at the TCP (Nm).
    pub max_moment: f64,
    /// Allowed translational stiffness range (N/m).
    pub translational_stiffness_range: (f64, f64),
    /// Allowed rotational stiffness range (Nm/rad).
    pub rotational_stiffness_range: (f64, f64),
    /// Gripper finger opening range (m, distance between the fingers).
    pub gripper_width_range: (f64, f64),
    /// Largest grasp force (N); the Franka hand's continuous force is 70 N.
    pub max_grasp_force: f64,
    /// Largest distance (m) of a direct setpoint from the desired pose it replaces.
    pub max_setpoint_jump_m: f64,
    /// Largest angle (rad) of a direct setpoint from the desired orientation it replaces.
    pub max_setpoint_jump_rad: f64,
}

impl Default for SafetyLimits {
    fn default() -> Self {
        Self {
            workspace: WorkspaceBox::default(),
            max_tcp_speed: 1.7,
            max_tcp_angular_speed: 2.5,
            max_torque_rate: 1000.0,
            max_force: 60.0,
            max_moment: 15.0,
            translational_stiffness_range: (0.0, 400.0),
            rotational_stiffness_range: (0.0, 30.0),
            gripper_width_range: (0.0, 0.08),
            max_grasp_force: 70.0,
            max_setpoint_jump_m: 0.02,
            max_setpoint_jump_rad: 0.1,
        }
    }
}

/// Why a command was refused. A refused command is never executed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CommandRefused {
    /// The target position is outside the workspace box.
    #[error("target ({:.3}, {:.3}, {:.3}) m is outside the workspace box", position.x, position.y, position.z)]
    OutsideWorkspace {
        /// The refused position.
        position: Vector3<f64>,
    },
    /// A joint value lies outside its limits.
    #[error("joint {} value {value:.4} rad is outside [{min:.4}, {max:.4}]", joint + 1)]
    JointLimit {
        /// Zero-based joint index.
        joint: usize,
        /// The refused value.
        value: f64,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
    /// No posture within the joint limits reaches the target.
    #[error("target unreachable: {0}")]
    Unreachable(#[from] IkError),
    /// A value in the command is NaN or infinite.
    #[error("command contains a non-finite value")]
    NotFinite,
    /// This robot has no such actuator or feature.
    #[error("not supported by this robot: {what}")]
    NotSupported {
        /// What is missing.
        what: &'static str,
    },
    /// A direct setpoint is too far from the desired pose it replaces.
    #[error(
        "direct setpoint jumps {distance_m:.4} m / {angle_rad:.4} rad from the current desired pose"
    )]
    SetpointJump {
        /// Position jump (m).
        distance_m: f64,
        /// Orientation jump (rad).
        angle_rad: f64,
    },
    /// The grasp force is not in `(0, max]`.
    #[error("grasp force {force:.1} N is outside (0, {max:.1}]")]
    GraspForce {
        /// The refused force.
        force: f64,
        /// Largest force.
        max: f64,
    },
    /// The gripper width is outside the finger stroke.
    #[error("gripper width {width:.4} m is outside [{min:.4}, {max:.4}]")]
    GripperWidth {
        /// The refused width.
        width: f64,
        /// Smallest width.
        min: f64,
        /// Largest width.
        max: f64,
    },
}

/// What was limited when a command or a control tick was clamped rather than refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClampedQuantity {
    /// Desired TCP linear speed (m/s).
    TcpSpeed,
    /// Desired TCP angular speed (rad/s).
    TcpAngularSpeed,
    /// Translational stiffness (N/m).
    TranslationalStiffness,
    /// Rotational stiffness (Nm/rad).
    RotationalStiffness,
    /// Commanded task force (N).
    Force,
    /// Commanded task moment (Nm).
    Moment,
    /// A joint torque beyond its limit (Nm).
    JointTorque,
}

/// A report of something the safety layer did.
#[derive(Debug, Clone, PartialEq)]
pub enum SafetyEvent {
    /// A command was refused.
    Refused(CommandRefused),
    /// A value was limited: `requested` became `applied`.
    Clamped {
        /// Which quantity.
        quantity: ClampedQuantity,
        /// The value asked for.
        requested: f64,
        /// The value used.
        applied: f64,
    },
    /// The robot stopped every active command by itself and holds its pose.
    SafetyStop {
        /// Why.
        reason: SafetyStopReason,
        /// The commands it stopped.
        stopped: Vec<CommandHandle>,
    },
}

/// Why a robot stopped by itself: measured motion beyond the limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SafetyStopReason {
    /// The TCP moved faster than [`SafetyLimits::max_tcp_speed`].
    TcpSpeed {
        /// Measured speed (m/s).
        speed: f64,
    },
    /// A joint moved faster than its velocity limit.
    JointSpeed {
        /// Zero-based joint index.
        joint: usize,
        /// Measured speed (rad/s).
        speed: f64,
    },
}

impl SafetyLimits {
    /// Checks an arm target before it is executed: refuses what must not run, clamps what may run
    /// limited (the clamps are returned as events). `seed` is the current posture, used for the
    /// reachability check.
    pub fn check_target(
        &self,
        kinematics: &PandaKinematics,
        target: &ImpedanceTarget,
        seed: &JointVector,
    ) -> Result<(ImpedanceTarget, Vec<SafetyEvent>), CommandRefused> {
        let mut checked = *target;
        let mut events = Vec::new();
        let finite = target.pose.is_finite()
            && target
                .velocity
                .is_none_or(|v| v.iter().all(|x| x.is_finite()))
            && target
                .stiffness
                .is_none_or(|s| s.translational.is_finite() && s.rotational.is_finite())
            && target
                .nullspace_posture
                .is_none_or(|q| q.iter().all(|x| x.is_finite()));
        if !finite {
            return Err(CommandRefused::NotFinite);
        }
        if !self.workspace.contains(&target.pose.position) {
            return Err(CommandRefused::OutsideWorkspace {
                position: target.pose.position,
            });
        }
        if let Some(q_ns) = &target.nullspace_posture {
            check_joint_limits(kinematics, q_ns)?;
        }
        match kinematics.inverse(&target.pose, seed) {
            Ok(_) => {}
            // The impedance controller needs no exact joint solution: a pose the iteration gets
            // within 5 mm and 0.02 rad of (it stops at 0.1 mm and 1 mrad; clamping at a joint
            // limit can leave it 2 mm short on grab_bottle paths) is reachable for a streamed
            // setpoint; the controller settles as close as the limits allow. (Paths to far
            // bottles, x ≈ 0.59 m, leave the joint-limited workspace for real: their residual
            // grows along the path, 5 mm to 11 mm; a larger tolerance only delays the refusal.)
            Err(IkError::NotConverged {
                position_m,
                angle_rad,
            }) if position_m <= IK_NEAR_MISS_M && angle_rad <= IK_NEAR_MISS_RAD => {}
            Err(e) => return Err(e.into()),
        }
        if let Some(v) = &mut checked.velocity {
            let lin = v.fixed_rows::<3>(0).norm();
            if lin > self.max_tcp_speed {
                let scale = self.max_tcp_speed / lin;
                v.fixed_rows_mut::<3>(0).scale_mut(scale);
                events.push(SafetyEvent::Clamped {
                    quantity: ClampedQuantity::TcpSpeed,
                    requested: lin,
                    applied: self.max_tcp_speed,
                });
            }
            let ang = v.fixed_rows::<3>(3).norm();
            if ang > self.max_tcp_angular_speed {
                let scale = self.max_tcp_angular_speed / ang;
                v.fixed_rows_mut::<3>(3).scale_mut(scale);
                events.push(SafetyEvent::Clamped {
                    quantity: ClampedQuantity::TcpAngularSpeed,
                    requested: ang,
                    applied: self.max_tcp_angular_speed,
                });
            }
        }
        if let Some(s) = &mut checked.stiffness {
            *s = self.clamp_stiffness(s, &mut events);
        }
        Ok((checked, events))
    }

    fn clamp_stiffness(
        &self,
        s: &CartesianStiffness,
        events: &mut Vec<SafetyEvent>,
    ) -> CartesianStiffness {
        let mut clamp = |value: f64, (lo, hi): (f64, f64), quantity| {
            let applied = value.clamp(lo, hi);
            if applied != value {
                events.push(SafetyEvent::Clamped {
                    quantity,
                    requested: value,
                    applied,
                });
            }
            applied
        };
        CartesianStiffness {
            translational: clamp(
                s.translational,
                self.translational_stiffness_range,
                ClampedQuantity::TranslationalStiffness,
            ),
            rotational: clamp(
                s.rotational,
                self.rotational_stiffness_range,
                ClampedQuantity::RotationalStiffness,
            ),
        }
    }

    /// Refuses a gripper width outside the finger stroke.
    pub fn check_gripper_width(&self, width: f64) -> Result<(), CommandRefused> {
        let (min, max) = self.gripper_width_range;
        if !width.is_finite() {
            return Err(CommandRefused::NotFinite);
        }
        if width < min || width > max {
            return Err(CommandRefused::GripperWidth { width, min, max });
        }
        Ok(())
    }
}

impl SafetyLimits {
    /// Checks measured motion: the first limit exceeded, if any (TCP speed, then joint speeds).
    pub fn check_motion(
        &self,
        kinematics: &PandaKinematics,
        q: &JointVector,
        dq: &JointVector,
    ) -> Option<SafetyStopReason> {
        let speed = (kinematics.jacobian(q) * dq).fixed_rows::<3>(0).norm();
        if speed > self.max_tcp_speed {
            return Some(SafetyStopReason::TcpSpeed { speed });
        }
        kinematics
            .joints
            .iter()
            .zip(dq.iter())
            .position(|(j, v)| v.abs() > j.dq_max)
            .map(|joint| SafetyStopReason::JointSpeed {
                joint,
                speed: dq[joint].abs(),
            })
    }

    /// Refuses a direct setpoint that lies too far from `desired`, the pose the controller acts
    /// on now (a filtered target is never refused for its distance: the filter smooths it).
    pub fn check_setpoint_jump(
        &self,
        desired: &Pose,
        target: &ImpedanceTarget,
    ) -> Result<(), CommandRefused> {
        if !target.direct {
            return Ok(());
        }
        let distance_m = (target.pose.position - desired.position).norm();
        let angle_rad = target.pose.angle_to(desired);
        if distance_m > self.max_setpoint_jump_m || angle_rad > self.max_setpoint_jump_rad {
            return Err(CommandRefused::SetpointJump {
                distance_m,
                angle_rad,
            });
        }
        Ok(())
    }

    /// Refuses a grasp force that is not positive or exceeds the limit.
    pub fn check_grasp_force(&self, force: f64) -> Result<(), CommandRefused> {
        if force > 0.0 && force <= self.max_grasp_force {
            Ok(())
        } else {
            Err(CommandRefused::GraspForce {
                force,
                max: self.max_grasp_force,
            })
        }
    }
}

/// Refuses a posture with any joint outside its limits, naming the first such joint.
pub fn check_joint_limits(
    kinematics: &PandaKinematics,
    q: &JointVector,
) -> Result<(), CommandRefused> {
    for (joint, (dh, &value)) in kinematics.joints.iter().zip(q.iter()).enumerate() {
        if !(value >= dh.q_min && value <= dh.q_max) {
            return Err(CommandRefused::JointLimit {
                joint,
                value,
                min: dh.q_min,
                max: dh.q_max,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector6;

    use super::*;
    use crate::kinematics::panda_home;

    fn home_target() -> ImpedanceTarget {
        ImpedanceTarget::pose(PandaKinematics::new().forward(&panda_home()))
    }

    #[test]
    fn a_target_outside_the_workspace_box_is_refused_with_its_position() {
        let kin = PandaKinematics::new();
        let mut target = home_target();
        target.pose.position.z = -0.2;
        let err = SafetyLimits::default()
            .check_target(&kin, &target, &panda_home())
            .unwrap_err();
        assert!(matches!(err, CommandRefused::OutsideWorkspace { position } if position.z == -0.2));
        assert!(err.to_string().contains("outside the workspace box"));
    }

    #[test]
    fn a_nullspace_posture_beyond_a_joint_limit_is_refused_naming_the_joint() {
        let kin = PandaKinematics::new();
        let mut q = panda_home();
        q[3] = 0.1; // joint 4 must stay below −0.0698 rad
        let target = home_target().with_nullspace_posture(q);
        let err = SafetyLimits::default()
            .check_target(&kin, &target, &panda_home())
            .unwrap_err();
        assert_eq!(
            err,
            CommandRefused::JointLimit {
                joint: 3,
                value: 0.1,
                min: -3.0718,
                max: -0.0698
            }
        );
        assert!(err.to_string().starts_with("joint 4"));
    }

    #[test]
    fn an_unreachable_target_inside_the_box_is_refused() {
        let kin = PandaKinematics::new();
        let mut target = home_target();
        target.pose.position = Vector3::new(0.88, 0.7, 1.1);
        let err = SafetyLimits::default()
            .check_target(&kin, &target, &panda_home())
            .unwrap_err();
        assert!(matches!(err, CommandRefused::Unreachable(_)), "{err}");
    }

    #[test]
    fn too_fast_a_desired_velocity_is_clamped_and_reported() {
        let kin = PandaKinematics::new();
        let target = home_target().with_velocity(Vector6::new(3.0, 0.0, 0.0, 0.0, 0.0, 0.1));
        let (checked, events) = SafetyLimits::default()
            .check_target(&kin, &target, &panda_home())
            .unwrap();
        let v = checked.velocity.unwrap();
        assert!((v[0] - 1.7).abs() < 1e-12);
        assert_eq!(v[5], 0.1);
        assert_eq!(
            events,
            vec![SafetyEvent::Clamped {
                quantity: ClampedQuantity::TcpSpeed,
                requested: 3.0,
                applied: 1.7
            }]
        );
    }

    #[test]
    fn stiffness_out_of_range_is_clamped_and_reported() {
        let kin = PandaKinematics::new();
        let target = home_target().with_stiffness(CartesianStiffness {
            translational: 1000.0,
            rotational: 10.0,
        });
        let (checked, events) = SafetyLimits::default()
            .check_target(&kin, &target, &panda_home())
            .unwrap();
        assert_eq!(checked.stiffness.unwrap().translational, 400.0);
        assert_eq!(events.len(), 1);
    }

    #[test]
    fn motion_beyond_the_speed_limits_is_detected() {
        let kin = PandaKinematics::new();
        let limits = SafetyLimits::default();
        let q = panda_home();
        assert_eq!(limits.check_motion(&kin, &q, &JointVector::zeros()), None);
        // Joint 7 spins the hand about the TCP axis: no TCP speed, but beyond 2.61 rad/s.
        let mut dq = JointVector::zeros();
        dq[6] = 3.0;
        assert_eq!(
            limits.check_motion(&kin, &q, &dq),
            Some(SafetyStopReason::JointSpeed {
                joint: 6,
                speed: 3.0
            })
        );
        // Joint 1 at 2 rad/s swings the TCP (0.307 m out) at ≈ 0.61 m/s: fine at 1.7 m/s …
        let mut dq = JointVector::zeros();
        dq[0] = 2.0;
        assert_eq!(limits.check_motion(&kin, &q, &dq), None);
        // … but not under a 0.5 m/s limit.
        let slow = SafetyLimits {
            max_tcp_speed: 0.5,
            ..SafetyLimits::default()
        };
        match slow.check_motion(&kin, &q, &dq) {
            Some(SafetyStopReason::TcpSpeed { speed }) => {
                assert!((speed - 0.6138).abs() < 1e-3, "{speed}")
            }
            other => panic!("expected a TCP speed stop, got {other:?}"),
        }
    }

    #[test]
    fn a_direct_setpoint_may_not_jump() {
        let limits = SafetyLimits::default();
        let desired = home_target().pose;
        let mut near = home_target().direct();
        near.pose.position.x += 0.005;
        assert!(limits.check_setpoint_jump(&desired, &near).is_ok());
        let mut far = near;
        far.pose.position.x += 0.1;
        assert!(matches!(
            limits.check_setpoint_jump(&desired, &far),
            Err(CommandRefused::SetpointJump { .. })
        ));
        // The same distance as a filtered equilibrium is fine.
        far.direct = false;
        assert!(limits.check_setpoint_jump(&desired, &far).is_ok());
    }

    #[test]
    fn non_finite_targets_and_bad_gripper_widths_are_refused() {
        let kin = PandaKinematics::new();
        let mut target = home_target();
        target.pose.position.x = f64::NAN;
        let limits = SafetyLimits::default();
        assert_eq!(
            limits
                .check_target(&kin, &target, &panda_home())
                .unwrap_err(),
            CommandRefused::NotFinite
        );
        assert!(matches!(
            limits.check_gripper_width(0.09),
            Err(CommandRefused::GripperWidth { .. })
        ));
        assert!(limits.check_gripper_width(0.04).is_ok());
        assert!(limits.check_grasp_force(20.0).is_ok());
        assert!(matches!(
            limits.check_grasp_force(0.0),
            Err(CommandRefused::GraspForce { .. })
        ));
        assert!(matches!(
            limits.check_grasp_force(f64::NAN),
            Err(CommandRefused::GraspForce { .. })
        ));
        assert!(matches!(
            limits.check_grasp_force(100.0),
            Err(CommandRefused::GraspForce { .. })
        ));
    }
}

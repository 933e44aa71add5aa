//! The [`Robot`] trait: what a skill may read from and ask of an arm with a gripper, whether
//! simulated or real.

use nalgebra::Vector6;

use crate::command::{
    CommandHandle, CommandOwner, CommandStatus, GripperCommand, ImpedanceTarget, StopOutcome,
};
use crate::kinematics::JointVector;
use crate::pose::Pose;
use crate::safety::{CommandRefused, SafetyEvent, SafetyLimits};

/// A snapshot of the robot.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotState {
    /// Robot clock (s); simulated time in the simulator.
    pub time_s: f64,
    /// Joint positions (rad).
    pub q: JointVector,
    /// Joint velocities (rad/s).
    pub dq: JointVector,
    /// Last commanded joint torques (Nm), gravity excluded.
    pub tau: JointVector,
    /// TCP pose.
    pub tcp: Pose,
    /// TCP twist `[v; ω]` (m/s, rad/s).
    pub tcp_twist: Vector6<f64>,
    /// Distance between the fingers (m).
    pub gripper_width: f64,
    /// Name of the object held by the gripper, if any.
    pub grasped: Option<String>,
    /// The active arm command, if any (none: the arm holds its pose).
    pub active_arm_command: Option<CommandHandle>,
}

/// Whether a pose can be commanded, and with which posture.
#[derive(Debug, Clone, PartialEq)]
pub enum Reachability {
    /// Reachable; a joint posture within limits that reaches it.
    Reachable(JointVector),
    /// Not reachable, with the reason a command to it would be refused.
    Unreachable(CommandRefused),
}

/// An arm with a gripper under Cartesian impedance control.
///
/// Implementations enforce [`SafetyLimits`]: a violating command is refused (an `Err`, never
/// executed) or clamped, and either way reported through [`Robot::drain_safety_events`]. A stopped
/// arm holds the pose it had when stopped.
pub trait Robot {
    /// The current state.
    fn state(&self) -> RobotState;

    /// The limits this robot enforces.
    fn limits(&self) -> &SafetyLimits;

    /// Makes `target` the arm's active command, replacing any other owner's.
    fn command_arm(
        &mut self,
        owner: CommandOwner,
        target: ImpedanceTarget,
    ) -> Result<CommandHandle, CommandRefused>;

    /// Streams a new setpoint through an active arm command (e.g. a DMP's next step). Refused like
    /// [`Robot::command_arm`]; `Ok(false)` if `handle` is no longer active (nothing changes).
    fn update_arm(
        &mut self,
        handle: CommandHandle,
        target: ImpedanceTarget,
    ) -> Result<bool, CommandRefused>;

    /// Makes `command` the gripper's active command.
    fn command_gripper(
        &mut self,
        owner: CommandOwner,
        command: GripperCommand,
    ) -> Result<CommandHandle, CommandRefused>;

    /// Stops `handle` if it is still active; a replaced command is left alone (its successor
    /// keeps running).
    fn stop(&mut self, handle: CommandHandle) -> StopOutcome;

    /// Stops every active command of `owner`, and only those.
    fn stop_owner(&mut self, owner: CommandOwner) -> Vec<CommandHandle>;

    /// What became of `handle`.
    fn command_status(&self, handle: CommandHandle) -> CommandStatus;

    /// Whether `pose` can be commanded from the current posture.
    fn reachability(&self, pose: &Pose) -> Reachability;

    /// Refusals and clamps since the last call, oldest first.
    fn drain_safety_events(&mut self) -> Vec<SafetyEvent>;
}

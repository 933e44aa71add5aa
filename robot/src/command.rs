//! Robot commands and their ownership.
//!
//! Every command is issued by an owner (a BT node, a CLI tool) and returns a [`CommandHandle`].
//! Stopping a handle cancels that command only while it is still the active one, so when a
//! reactive tree starts a new skill before halting the old one (as BehaviorTree.CPP does), the old
//! node's halt cannot stop the new skill's motion. [`CommandBook`] keeps that bookkeeping for
//! implementations of [`Robot`](crate::Robot).

use std::collections::VecDeque;

use nalgebra::Vector6;

use crate::kinematics::JointVector;
use crate::pose::Pose;

/// Who issued a command (e.g. a BT node's uid). Owners are compared, never interpreted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct CommandOwner(pub u64);

/// The actuator a command drives; each has at most one active command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CommandChannel {
    /// The arm (impedance targets).
    Arm,
    /// The gripper.
    Gripper,
}

/// Identifies one issued command and its owner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct CommandHandle {
    /// Who issued it.
    pub owner: CommandOwner,
    /// Which actuator it drives.
    pub channel: CommandChannel,
    /// Sequence number, unique per robot.
    pub id: u64,
}

/// Translational and rotational Cartesian stiffness; damping follows as `2√K` per axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartesianStiffness {
    /// N/m, the same on x, y and z.
    pub translational: f64,
    /// Nm/rad, the same about x, y and z.
    pub rotational: f64,
}

impl Default for CartesianStiffness {
    /// franka_ros's example defaults: 200 N/m and 10 Nm/rad.
    fn default() -> Self {
        Self {
            translational: 200.0,
            rotational: 10.0,
        }
    }
}

/// An impedance target for the arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpedanceTarget {
    /// Desired TCP pose.
    pub pose: Pose,
    /// Desired TCP twist `[v; ω]` (m/s, rad/s) fed forward through the damping term; `None` = 0.
    pub velocity: Option<Vector6<f64>>,
    /// Stiffness to move to; `None` keeps the current one.
    pub stiffness: Option<CartesianStiffness>,
    /// Joint posture the nullspace term pulls toward; `None` keeps the current one.
    pub nullspace_posture: Option<JointVector>,
    /// `false`: an equilibrium the controller's target filter moves to (≈ 0.2 s time constant),
    /// which smooths jumps. `true`: a point of a smooth trajectory (e.g. a DMP's next step, with
    /// its velocity) used as it is; robots refuse direct setpoints that jump (see
    /// [`SafetyLimits::check_setpoint_jump`](crate::SafetyLimits::check_setpoint_jump)).
    pub direct: bool,
}

impl ImpedanceTarget {
    /// A pose target at zero desired velocity, keeping stiffness and nullspace posture.
    pub fn pose(pose: Pose) -> Self {
        Self {
            pose,
            velocity: None,
            stiffness: None,
            nullspace_posture: None,
            direct: false,
        }
    }

    /// The same target as a direct trajectory setpoint, bypassing the target filter.
    pub fn direct(mut self) -> Self {
        self.direct = true;
        self
    }

    /// The same target with a desired TCP twist.
    pub fn with_velocity(mut self, velocity: Vector6<f64>) -> Self {
        self.velocity = Some(velocity);
        self
    }

    /// The same target with a stiffness.
    pub fn with_stiffness(mut self, stiffness: CartesianStiffness) -> Self {
        self.stiffness = Some(stiffness);
        self
    }

    /// The same target with a nullspace posture.
    pub fn with_nullspace_posture(mut self, q: JointVector) -> Self {
        self.nullspace_posture = Some(q);
        self
    }
}

/// A gripper command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GripperCommand {
    /// Open to the given width (m between the fingers).
    Open {
        /// Target width (m).
        width: f64,
    },
    /// Close until the fingers stop; holds whatever they enclose.
    Close,
    /// Close on an object expected to be about `width` wide, squeezing with `force` (N).
    Grasp {
        /// Expected object width (m).
        width: f64,
        /// Grip force (N).
        force: f64,
    },
}

/// What became of a command.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CommandStatus {
    /// It is what the actuator executes now.
    Active,
    /// A newer command on the same channel replaced it.
    Replaced,
    /// Its owner (or a safety stop) stopped it.
    Stopped,
    /// The robot does not know this handle (never issued here, or forgotten long ago).
    Unknown,
}

/// The result of asking to stop a command.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopOutcome {
    /// The command was active and is now stopped: the actuator holds.
    Stopped,
    /// The command was no longer active (replaced or already stopped); nothing changed.
    NotActive,
}

/// How many finished commands keep a known status.
const HISTORY: usize = 256;

/// Bookkeeping of active commands per channel with owner-checked stops.
#[derive(Debug, Clone, Default)]
pub struct CommandBook {
    next_id: u64,
    arm: Option<(CommandHandle, ImpedanceTarget)>,
    gripper: Option<(CommandHandle, GripperCommand)>,
    finished: VecDeque<(CommandHandle, CommandStatus)>,
}

impl CommandBook {
    /// An empty book.
    pub fn new() -> Self {
        Self::default()
    }

    fn next_handle(&mut self, owner: CommandOwner, channel: CommandChannel) -> CommandHandle {
        self.next_id += 1;
        CommandHandle {
            owner,
            channel,
            id: self.next_id,
        }
    }

    fn finish(&mut self, handle: CommandHandle, status: CommandStatus) {
        if self.finished.len() == HISTORY {
            self.finished.pop_front();
        }
        self.finished.push_back((handle, status));
    }

    /// Records an (already checked) arm target as the active arm command; the previous one, if
    /// any, becomes [`CommandStatus::Replaced`].
    pub fn issue_arm(&mut self, owner: CommandOwner, target: ImpedanceTarget) -> CommandHandle {
        let handle = self.next_handle(owner, CommandChannel::Arm);
        if let Some((old, _)) = self.arm.replace((handle, target)) {
            self.finish(old, CommandStatus::Replaced);
        }
        handle
    }

    /// Records an (already checked) gripper command as the active gripper command.
    pub fn issue_gripper(&mut self, owner: CommandOwner, command: GripperCommand) -> CommandHandle {
        let handle = self.next_handle(owner, CommandChannel::Gripper);
        if let Some((old, _)) = self.gripper.replace((handle, command)) {
            self.finish(old, CommandStatus::Replaced);
        }
        handle
    }

    /// Stops `handle` if it is still the active command of its channel; otherwise does nothing.
    pub fn stop(&mut self, handle: CommandHandle) -> StopOutcome {
        let active = match handle.channel {
            CommandChannel::Arm => self.arm.as_ref().map(|(h, _)| *h),
            CommandChannel::Gripper => self.gripper.as_ref().map(|(h, _)| *h),
        };
        if active != Some(handle) {
            return StopOutcome::NotActive;
        }
        match handle.channel {
            CommandChannel::Arm => self.arm = None,
            CommandChannel::Gripper => self.gripper = None,
        }
        self.finish(handle, CommandStatus::Stopped);
        StopOutcome::Stopped
    }

    /// Stops every active command of `owner`; returns the handles stopped.
    pub fn stop_owner(&mut self, owner: CommandOwner) -> Vec<CommandHandle> {
        let mine: Vec<CommandHandle> = [self.arm.map(|(h, _)| h), self.gripper.map(|(h, _)| h)]
            .into_iter()
            .flatten()
            .filter(|h| h.owner == owner)
            .collect();
        for &h in &mine {
            self.stop(h);
        }
        mine
    }

    /// Stops everything (a safety stop); returns the handles stopped.
    pub fn stop_all(&mut self) -> Vec<CommandHandle> {
        let all: Vec<CommandHandle> = [self.arm.map(|(h, _)| h), self.gripper.map(|(h, _)| h)]
            .into_iter()
            .flatten()
            .collect();
        for &h in &all {
            self.stop(h);
        }
        all
    }

    /// The active arm command.
    pub fn active_arm(&self) -> Option<&(CommandHandle, ImpedanceTarget)> {
        self.arm.as_ref()
    }

    /// Replaces the target of the active arm command in place (a skill streaming setpoints
    /// through the same handle); `false` if `handle` is not the active arm command.
    pub fn update_arm(&mut self, handle: CommandHandle, target: ImpedanceTarget) -> bool {
        match &mut self.arm {
            Some((h, t)) if *h == handle => {
                *t = target;
                true
            }
            _ => false,
        }
    }

    /// The active gripper command.
    pub fn active_gripper(&self) -> Option<&(CommandHandle, GripperCommand)> {
        self.gripper.as_ref()
    }

    /// What became of `handle`.
    pub fn status(&self, handle: CommandHandle) -> CommandStatus {
        let active = [self.arm.map(|(h, _)| h), self.gripper.map(|(h, _)| h)];
        if active.contains(&Some(handle)) {
            return CommandStatus::Active;
        }
        self.finished
            .iter()
            .rev()
            .find(|(h, _)| *h == handle)
            .map_or(CommandStatus::Unknown, |(_, s)| *s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const OLD_SKILL: CommandOwner = CommandOwner(1);
    const NEW_SKILL: CommandOwner = CommandOwner(2);

    fn target() -> ImpedanceTarget {
        ImpedanceTarget::pose(Pose::identity())
    }

    #[test]
    fn halting_the_replaced_skill_does_not_stop_its_successor() {
        let mut book = CommandBook::new();
        let old = book.issue_arm(OLD_SKILL, target());
        // BT.CPP's reactive nodes start the new child first …
        let new = book.issue_arm(NEW_SKILL, target());
        // … and then halt the old one, whose halt stops its own handle.
        assert_eq!(book.stop(old), StopOutcome::NotActive);
        assert_eq!(book.active_arm().map(|(h, _)| *h), Some(new));
        assert_eq!(book.status(new), CommandStatus::Active);
        assert_eq!(book.status(old), CommandStatus::Replaced);
        assert!(book.stop_owner(OLD_SKILL).is_empty());
        assert_eq!(book.active_arm().map(|(h, _)| *h), Some(new));
    }

    #[test]
    fn an_owner_stops_its_own_active_command() {
        let mut book = CommandBook::new();
        let arm = book.issue_arm(OLD_SKILL, target());
        let grip = book.issue_gripper(NEW_SKILL, GripperCommand::Close);
        assert_eq!(book.stop(arm), StopOutcome::Stopped);
        assert!(book.active_arm().is_none());
        assert_eq!(book.status(arm), CommandStatus::Stopped);
        // The other owner's gripper command is untouched.
        assert_eq!(book.status(grip), CommandStatus::Active);
        assert_eq!(book.stop(arm), StopOutcome::NotActive);
    }

    #[test]
    fn stop_owner_cancels_only_that_owners_commands() {
        let mut book = CommandBook::new();
        let arm = book.issue_arm(OLD_SKILL, target());
        let grip = book.issue_gripper(NEW_SKILL, GripperCommand::Close);
        assert_eq!(book.stop_owner(NEW_SKILL), vec![grip]);
        assert_eq!(book.status(arm), CommandStatus::Active);
        assert_eq!(book.status(grip), CommandStatus::Stopped);
        assert_eq!(book.stop_all(), vec![arm]);
        assert!(book.active_arm().is_none());
    }

    #[test]
    fn only_the_active_handle_may_stream_new_setpoints() {
        let mut book = CommandBook::new();
        let old = book.issue_arm(OLD_SKILL, target());
        let new = book.issue_arm(NEW_SKILL, target());
        let mut moved = target();
        moved.pose.position.x = 0.5;
        assert!(!book.update_arm(old, moved));
        assert!(book.update_arm(new, moved));
        assert_eq!(book.active_arm().map(|(_, t)| t.pose.position.x), Some(0.5));
    }

    #[test]
    fn handles_from_elsewhere_are_unknown() {
        let book = CommandBook::new();
        let foreign = CommandHandle {
            owner: OLD_SKILL,
            channel: CommandChannel::Arm,
            id: 99,
        };
        assert_eq!(book.status(foreign), CommandStatus::Unknown);
    }
}

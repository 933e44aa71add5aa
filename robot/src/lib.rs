//! # hoi-robot — the acting side
//!
//! Everything a robot skill needs, usable without behavior trees: the `Robot` trait
//! (state, commands with ownership, safety limits, reachability), Franka Panda
//! kinematics, the Cartesian `ImpedanceController`, and Dynamic Movement Primitives
//! learned from one demonstration.
//!
//! Control maths is nalgebra `f64`; simulators and drivers convert at their boundary.

pub mod command;
pub mod dmp;
pub mod impedance;
pub mod kinematics;
pub mod pose;
pub mod robot;
pub mod safety;

pub use command::{
    CartesianStiffness, CommandBook, CommandChannel, CommandHandle, CommandOwner, CommandStatus,
    GripperCommand, ImpedanceTarget, StopOutcome,
};
pub use impedance::{ImpedanceController, ImpedanceOutput, ImpedanceParams, Payload};
pub use kinematics::{JointVector, PANDA_DOF, PandaKinematics, panda_home};
pub use pose::Pose;
pub use robot::{Reachability, Robot, RobotState};
pub use safety::{CommandRefused, SafetyEvent, SafetyLimits, SafetyStopReason, WorkspaceBox};

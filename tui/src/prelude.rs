//! Everything a plugin author needs, in one `use hoi_bt::prelude::*;`: the engine's node
//! traits, manifests, ports and registry ([`bt_engine::prelude`]), the [`App`], the robot and
//! perception resources nodes reach the world through, and the robot's command types.

pub use bt_engine::prelude::*;

pub use crate::app::{App, PerceptionFactory, PluginError, RobotFactory};
pub use hoi_episode::EpisodeConfig;
pub use hoi_nodes::{PerceptionState, PoseValue, RobotResource, SharedRobot};
pub use hoi_perception::{
    Health, HoiPrediction, Interaction, Perception, PerceptionFrame, TrackId,
};
pub use hoi_robot::{
    CartesianStiffness, CommandHandle, CommandOwner, CommandRefused, CommandStatus, GripperCommand,
    ImpedanceTarget, Pose, Reachability, Robot, RobotState, SafetyEvent, SafetyLimits, StopOutcome,
};

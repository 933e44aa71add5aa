//! # hoi-nodes — behavior-tree nodes for human-aware robots
//!
//! The nodes that bind `hoi-perception` and `hoi-robot` to `bt-engine`:
//! [`HoiCondition`](hoi_condition::HoiCondition), which reads perception through the
//! [`PerceptionState`] resource; [`Holding`](holding::Holding), which reads the gripper's
//! state; [`NearPose`](near_pose::NearPose), which compares two poses; [`AppendInstance`](instance_list::AppendInstance), [`ForgetReleased`](forget_released::ForgetReleased) and the
//! [`InstanceList`] port type, the sets of instances (cups served) trees keep; the skill nodes [`DmpSkill`], [`ImpedanceMove`] and
//! [`Gripper`](gripper::Gripper), which command the robot through the [`RobotResource`]
//! (a shared handle the run loop also steps); [`write_object_poses`], which publishes
//! `{<class>#<n>_pose}` entries; and the one [`Pose`](pose::PoseValue) port type. Each node
//! reaches the robot and the perception source through the engine's typed resources,
//! never through globals. Register them with [`plugin`], a `NodePlugin` like any user's.

pub mod forget_released;
pub mod gripper;
pub mod hoi_condition;
pub mod holding;
pub mod instance_list;
pub mod motion;
pub mod near_pose;
pub mod object_poses;
pub mod perception_state;
pub mod pose;
pub mod robot_resource;
pub mod tree_test_steps;

use bt_engine::registry::{Registry, RegistryError};

pub use instance_list::InstanceList;
pub use motion::{DmpSkill, ImpedanceMove};
pub use object_poses::write_object_poses;
pub use perception_state::PerceptionState;
pub use pose::PoseValue;
pub use robot_resource::{RobotResource, SharedRobot, SkillLibrary, SkillLoadError, load_skill};

/// Registers this crate's nodes in `registry`.
pub fn plugin(registry: &mut Registry) -> Result<(), RegistryError> {
    registry.register(hoi_condition::manifest())?;
    registry.register(motion::dmp_skill_manifest())?;
    registry.register(motion::impedance_move_manifest())?;
    registry.register(gripper::manifest())?;
    registry.register(holding::manifest())?;
    registry.register(near_pose::manifest())?;
    registry.register(instance_list::append_instance_manifest())?;
    registry.register(forget_released::manifest())?;
    Ok(())
}

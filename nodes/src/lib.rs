//! # hoi-nodes — behavior-tree nodes for human-aware robots
//!
//! The nodes that bind `hoi-perception` and `hoi-robot` to `bt-engine`. Today:
//! [`HoiCondition`](hoi_condition::HoiCondition), which reads perception through the
//! [`PerceptionState`] resource, and the [`Pose`](pose::PoseValue) port type. Each node
//! reaches the robot and the perception source through the engine's typed resources,
//! never through globals. Register them with [`plugin`], a `NodePlugin` like any user's.

pub mod hoi_condition;
pub mod perception_state;
pub mod pose;
pub mod tree_test_steps;

use bt_engine::registry::{Registry, RegistryError};

pub use perception_state::PerceptionState;
pub use pose::PoseValue;

/// Registers this crate's nodes in `registry`.
pub fn plugin(registry: &mut Registry) -> Result<(), RegistryError> {
    registry.register(hoi_condition::manifest())?;
    Ok(())
}

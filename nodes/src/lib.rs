//! # hoi-nodes — behavior-tree nodes for human-aware robots
//!
//! The nodes that bind `hoi-perception` and `hoi-robot` to `bt-engine`: HOI conditions,
//! DMP skills, impedance moves and the gripper. Each node reaches the robot and the
//! perception source through the engine's typed resources, never through globals.
//!
//! Register them with [`plugin`], a `NodePlugin` like any user's.
//! Status: the robot and perception nodes arrive with their issues; today the plugin
//! registers nothing beyond the engine's built-ins.

use bt_engine::registry::{Registry, RegistryError};

/// Registers this crate's nodes in `registry`.
pub fn plugin(registry: &mut Registry) -> Result<(), RegistryError> {
    let _ = registry;
    Ok(())
}

//! # hoi-sim — the simulated world
//!
//! A deterministic rapier3d world stepped at 1 kHz: a torque-controlled 7-DOF Panda
//! with a parallel gripper, a table, a bottle with particle liquid, cups, scripted
//! humans, a pinhole camera and ground-truth HOI labels. It implements `hoi-robot`'s
//! `Robot` trait, so the same skills drive it and a real arm.
//!
//! Nothing here knows about behavior trees.

pub mod bench;
pub mod camera;
pub mod convert;
pub mod error;
pub mod families;
pub mod gripper;
pub mod human;
pub mod labels;
pub mod liquid;
pub mod names;
pub mod object_poses;
pub mod objects;
pub mod panda_model;
pub mod pour;
pub mod scenario;
pub mod world;

pub use error::SimError;
pub use liquid::LiquidSpec;
pub use objects::{CylinderSpec, HollowSpec, ObjectMotion};
pub use world::{SIM_DT, SimConfig, SimWorld};

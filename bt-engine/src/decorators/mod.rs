//! Decorators: one child, whose result they transform (BehaviorTree.CPP's `decorators/`).
//! `SubTree` is built into the engine (it owns a blackboard scope).

mod inverter;
mod precondition;
mod repeat;

pub use inverter::Inverter;
pub use precondition::Precondition;
pub use repeat::Repeat;

//! Built-in leaves that act (BehaviorTree.CPP's `actions/`), and the `TestAction` testing aid.

mod always;
mod script;
mod test_action;

pub use always::{AlwaysFailure, AlwaysSuccess};
pub use script::Script;
pub use test_action::{TestAction, TestCounters};

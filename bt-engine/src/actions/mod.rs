//! Built-in leaves that act (BehaviorTree.CPP's `actions/`), and the `TestAction` testing aid.

mod always;
mod script;
mod set_blackboard;
mod sleep;
mod test_action;
mod unset_blackboard;
mod was_entry_updated;

pub use always::{AlwaysFailure, AlwaysSuccess};
pub use script::Script;
pub use set_blackboard::SetBlackboard;
pub use sleep::Sleep;
pub use test_action::{TestAction, TestCounters};
pub use unset_blackboard::UnsetBlackboard;
pub use was_entry_updated::WasEntryUpdated;

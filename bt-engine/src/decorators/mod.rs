//! Decorators: one child, whose result they transform (BehaviorTree.CPP's `decorators/`).
//! `SubTree` is built into the engine (it owns a blackboard scope).

mod delay;
mod force_failure;
mod force_success;
mod inverter;
mod keep_running_until_failure;
mod loop_node;
mod precondition;
mod repeat;
mod retry_until_successful;
mod run_once;
mod skip_unless_updated;
mod timeout;
mod wait_value_update;

pub use delay::Delay;
pub use force_failure::ForceFailure;
pub use force_success::ForceSuccess;
pub use inverter::Inverter;
pub use keep_running_until_failure::KeepRunningUntilFailure;
pub(crate) use loop_node::check_loop;
pub use loop_node::{LoopKind, LoopNode};
pub use precondition::Precondition;
pub use repeat::Repeat;
pub use retry_until_successful::RetryUntilSuccessful;
pub use run_once::RunOnce;
pub use skip_unless_updated::EntryUpdated;
pub(crate) use skip_unless_updated::entry_key;
pub use timeout::Timeout;
pub use wait_value_update::WaitValueUpdate;

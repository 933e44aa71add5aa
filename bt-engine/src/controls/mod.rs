//! Control nodes: decide which children to tick (BehaviorTree.CPP's `controls/`).

mod chain;
mod fallback;
mod if_then_else;
mod parallel;
mod parallel_all;
mod reactive_fallback;
mod reactive_sequence;
mod sequence;
mod sequence_with_memory;
mod switch;
mod try_catch;
mod while_do_else;

pub use fallback::Fallback;
pub use if_then_else::IfThenElse;
pub use parallel::Parallel;
pub(crate) use parallel::{check_parallel, check_parallel_all};
pub use parallel_all::ParallelAll;
pub use reactive_fallback::ReactiveFallback;
pub use reactive_sequence::ReactiveSequence;
pub(crate) use reactive_sequence::check_reactive_sequence;
pub use sequence::Sequence;
pub use sequence_with_memory::SequenceWithMemory;
pub(crate) use switch::CASE_PORTS;
pub use switch::{Switch, check_string_equality};
pub use try_catch::TryCatch;
pub use while_do_else::WhileDoElse;

//! Control nodes: decide which children to tick (BehaviorTree.CPP's `controls/`).

mod fallback;
mod reactive_fallback;
mod reactive_sequence;
mod sequence;

pub use fallback::Fallback;
pub use reactive_fallback::ReactiveFallback;
pub use reactive_sequence::ReactiveSequence;
pub use sequence::Sequence;

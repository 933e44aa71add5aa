//! `Sequence` and `AsyncSequence`.

use super::chain::Chain;
use crate::node::{Control, NodeResult, ResumeState};
use crate::status::Status;
use crate::tree::Ctx;

/// Ticks children in order until one fails; remembers the running child, so children that
/// already succeeded are not ticked again while a later one runs. All children SKIPPED →
/// SKIPPED.
///
/// The async variant (`AsyncSequence`) returns RUNNING with a wake-up after each child that
/// completed synchronously from IDLE, which makes long synchronous chains interruptible.
#[derive(Debug, Default)]
pub struct Sequence {
    chain: Chain,
    asynch: bool,
}

impl Sequence {
    /// A `Sequence`.
    pub fn new() -> Self {
        Self::default()
    }

    /// An `AsyncSequence`.
    pub fn asynchronous() -> Self {
        Sequence {
            asynch: true,
            ..Self::default()
        }
    }
}

impl Control for Sequence {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        self.chain.tick(ctx, Status::Success, self.asynch)
    }

    fn halt(&mut self, ctx: &mut Ctx<'_>) {
        self.chain.halt(ctx);
    }

    fn resume(&mut self, running_child: usize) {
        self.chain.resume(running_child);
    }

    fn resume_from(&mut self, state: &ResumeState) {
        self.chain.resume_from(state);
    }
}

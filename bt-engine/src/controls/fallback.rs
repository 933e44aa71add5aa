//! `Fallback` and `AsyncFallback`.

use super::chain::Chain;
use crate::node::{Control, NodeResult, ResumeState};
use crate::status::Status;
use crate::tree::Ctx;

/// Ticks children in order until one succeeds; remembers the running child. All children
/// SKIPPED → SKIPPED.
///
/// The async variant (`AsyncFallback`) yields RUNNING with a wake-up after each child that
/// failed synchronously from IDLE.
#[derive(Debug, Default)]
pub struct Fallback {
    chain: Chain,
    asynch: bool,
}

impl Fallback {
    /// A `Fallback`.
    pub fn new() -> Self {
        Self::default()
    }

    /// An `AsyncFallback`.
    pub fn asynchronous() -> Self {
        Fallback {
            asynch: true,
            ..Self::default()
        }
    }
}

impl Control for Fallback {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        self.chain.tick(ctx, Status::Failure, self.asynch)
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

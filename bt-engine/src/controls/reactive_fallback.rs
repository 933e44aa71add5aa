//! `ReactiveFallback`.

use super::chain::ReactiveChain;
use crate::node::{Control, NodeResult, ResumeState};
use crate::status::Status;
use crate::tree::Ctx;

/// Re-ticks every child from the first on every tick until one succeeds; a higher-priority
/// child that starts running halts the lower-priority one after it has been ticked.
#[derive(Debug, Default)]
pub struct ReactiveFallback {
    chain: ReactiveChain,
}

impl Control for ReactiveFallback {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        self.chain.tick(ctx, Status::Success)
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

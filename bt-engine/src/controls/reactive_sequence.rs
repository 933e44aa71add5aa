//! `ReactiveSequence`.

use super::chain::ReactiveChain;
use crate::node::{Control, NodeResult, ResumeState};
use crate::status::Status;
use crate::tree::Ctx;

/// Re-ticks every child from the first on every tick: a condition that stops holding halts
/// the running action behind it. When a child returns RUNNING, every *other* child is
/// halted after it — the new child is ticked first ("new first", as BehaviorTree.CPP).
#[derive(Debug, Default)]
pub struct ReactiveSequence {
    chain: ReactiveChain,
}

impl Control for ReactiveSequence {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        self.chain.tick(ctx, Status::Failure)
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

/// BT.CPP rejects this while parsing: "A ReactiveSequence cannot have more than one async child".
pub(crate) fn check_reactive_sequence(
    def: &crate::def::NodeDef,
) -> Vec<crate::diagnostic::Diagnostic> {
    let asyncs: Vec<_> = def
        .children
        .iter()
        .filter(|c| c.type_name == "AsyncSequence")
        .collect();
    if asyncs.len() <= 1 {
        return Vec::new();
    }
    vec![
        crate::diagnostic::Diagnostic::at(
            asyncs[1].span,
            format!(
                "a `ReactiveSequence` may have at most one `AsyncSequence` child, found {}",
                asyncs.len()
            ),
            "second AsyncSequence",
        )
        .with_help("two asynchronous children of a ReactiveSequence would halt each other"),
    ]
}

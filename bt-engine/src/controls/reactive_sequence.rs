//! `ReactiveSequence`.

use crate::node::{Control, NodeError, NodeResult};
use crate::status::Status;
use crate::tree::Ctx;

/// Re-ticks every child from the first on every tick: a condition that stops holding halts
/// the running action behind it. When a child returns RUNNING, every *other* child is
/// halted after it — the new child is ticked first ("new first", as BehaviorTree.CPP).
#[derive(Debug, Default)]
pub struct ReactiveSequence {
    running_child: Option<usize>,
}

impl Control for ReactiveSequence {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let n = ctx.child_count();
        let mut all_skipped = true;
        if ctx.status() == Status::Idle {
            self.running_child = None;
        }
        ctx.set_running();
        for i in 0..n {
            let s = ctx.tick_child(i)?;
            all_skipped &= s == Status::Skipped;
            match s {
                Status::Running => {
                    for j in (0..n).filter(|j| *j != i) {
                        ctx.halt_child(j);
                    }
                    self.running_child.get_or_insert(i);
                    return Ok(Status::Running);
                }
                Status::Failure => {
                    ctx.reset_children();
                    return Ok(Status::Failure);
                }
                Status::Success => {}
                // Reset it so it is evaluated again next time.
                Status::Skipped => ctx.halt_child(i),
                Status::Idle => return Err(NodeError::new("a child returned IDLE")),
            }
        }
        ctx.reset_children();
        Ok(if all_skipped {
            Status::Skipped
        } else {
            Status::Success
        })
    }

    fn halt(&mut self, ctx: &mut Ctx<'_>) {
        self.running_child = None;
        ctx.reset_children();
    }

    fn resume(&mut self, running_child: usize) {
        self.running_child = Some(running_child);
    }
}

/// Load-time check: at most one `AsyncSequence` child (BehaviorTree.CPP checks this when
/// it parses the XML).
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

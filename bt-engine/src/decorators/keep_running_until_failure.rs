//! `KeepRunningUntilFailure`.

use crate::node::{Decorator, NodeError, NodeResult};
use crate::status::Status;
use crate::tree::Ctx;

/// Child SUCCESS → resets the child and returns RUNNING; child FAILURE → FAILURE; RUNNING
/// passes through (BehaviorTree.CPP's `KeepRunningUntilFailureNode`). No wake-up is emitted
/// after a success, so each restart of the child takes one root tick.
///
/// **Deliberate change:** BehaviorTree.CPP returns RUNNING, forever, over a SKIPPED child
/// (its `default:` branch returns the status it just set). Here a SKIPPED child makes the
/// decorator SKIPPED.
#[derive(Debug, Default)]
pub struct KeepRunningUntilFailure;

impl Decorator for KeepRunningUntilFailure {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        ctx.set_running();
        match ctx.tick_child(0)? {
            Status::Failure => {
                ctx.halt_child(0);
                Ok(Status::Failure)
            }
            Status::Success => {
                ctx.halt_child(0);
                Ok(Status::Running)
            }
            Status::Running => Ok(Status::Running),
            Status::Skipped => Ok(Status::Skipped),
            Status::Idle => Err(NodeError::new("the child returned IDLE")),
        }
    }
}

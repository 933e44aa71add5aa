//! `WhileDoElse`.

use crate::node::{Control, NodeError, NodeResult};
use crate::status::Status;
use crate::tree::Ctx;

/// `WhileDoElse` with 2 or 3 children (checked at load time): re-ticks the condition
/// (child 0) on *every* tick; SUCCESS → halts the "else" branch and ticks "do" (child 1);
/// FAILURE → halts "do" and ticks "else" (child 2), or FAILURE with two children. A
/// completed branch resets all children (BehaviorTree.CPP's `WhileDoElseNode`).
///
/// **Deliberate change:** in BehaviorTree.CPP a SKIPPED condition leaves the status IDLE and
/// the node throws. Here a SKIPPED condition halts and resets every child and makes the
/// node SKIPPED.
#[derive(Debug, Default)]
pub struct WhileDoElse;

impl Control for WhileDoElse {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let n = ctx.child_count();
        if n != 2 && n != 3 {
            return Err(NodeError::new(
                "WhileDoElseNode must have either 2 or 3 children",
            ));
        }
        ctx.set_running();
        let status = match ctx.tick_child(0)? {
            Status::Running => return Ok(Status::Running),
            Status::Success => {
                if n == 3 {
                    ctx.halt_child(2);
                }
                ctx.tick_child(1)?
            }
            Status::Failure if n == 3 => {
                ctx.halt_child(1);
                ctx.tick_child(2)?
            }
            Status::Failure => Status::Failure,
            Status::Skipped => Status::Skipped,
            Status::Idle => return Err(NodeError::new("a child returned IDLE")),
        };
        match status {
            Status::Running => Ok(Status::Running),
            Status::Idle => Err(NodeError::new("a child returned IDLE")),
            s => {
                ctx.reset_children();
                Ok(s)
            }
        }
    }
}

//! `Inverter`.

use crate::node::{Decorator, NodeError, NodeResult};
use crate::status::Status;
use crate::tree::Ctx;

/// Turns SUCCESS into FAILURE and back; RUNNING and SKIPPED pass through.
#[derive(Debug, Default)]
pub struct Inverter;

impl Decorator for Inverter {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        ctx.set_running();
        match ctx.tick_child(0)? {
            Status::Success => {
                ctx.halt_child(0);
                Ok(Status::Failure)
            }
            Status::Failure => {
                ctx.halt_child(0);
                Ok(Status::Success)
            }
            s @ (Status::Running | Status::Skipped) => Ok(s),
            Status::Idle => Err(NodeError::new("the child returned IDLE")),
        }
    }
}

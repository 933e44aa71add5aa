//! `Precondition`.

use crate::node::{Decorator, NodeResult};
use crate::script::CachedScript;
use crate::status::Status;
use crate::tree::Ctx;

/// Ticks the child only if the script in `if` holds, else returns `else` (default FAILURE).
/// The condition is checked once, before the child starts; while the child runs it is not
/// re-checked (BT.CPP's `PreconditionsDecorator.ChecksConditionOnce`).
///
/// Deliberate difference: BT.CPP keeps its "child running" flag across a halt, so after
/// `haltTree()` the child restarts without re-checking `if`. Here a halt clears it: the
/// condition is checked again, which is what a safety guard needs.
#[derive(Debug, Default)]
pub struct Precondition {
    cache: CachedScript,
    child_running: bool,
}

impl Decorator for Precondition {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let otherwise: Status = ctx.input("else")?;
        if !self.child_running && !self.cache.holds(ctx, "if")? {
            return Ok(otherwise);
        }
        self.child_running = true;
        let status = ctx.tick_child(0)?;
        if status.is_completed() {
            ctx.halt_child(0);
            self.child_running = false;
        }
        Ok(status)
    }

    fn halt(&mut self, ctx: &mut Ctx<'_>) {
        self.child_running = false;
        ctx.reset_children();
    }

    fn resume(&mut self) {
        self.child_running = true;
    }
}

//! `Precondition`.

use crate::node::{Decorator, NodeError, NodeResult};
use crate::script::{CachedScript, try_truthy};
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
        let code: String = ctx.input("if")?;
        let otherwise: Status = ctx.input("else")?;
        if !self.child_running {
            let script = self
                .cache
                .get(&code)
                .map_err(|e| NodeError::new(format!("script \"{code}\": {e}")))?
                .clone();
            let value = ctx.eval_script(&script)?.ok_or_else(|| {
                NodeError::new(format!("script \"{code}\": the script has no value"))
            })?;
            let holds = try_truthy(&value)
                .map_err(|e| NodeError::new(format!("script \"{code}\": {e}")))?;
            if !holds {
                return Ok(otherwise);
            }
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

//! `Script`.

use crate::node::{NodeError, NodeResult, SyncAction};
use crate::script::CachedScript;
use crate::status::Status;
use crate::tree::Ctx;

/// Runs the script in `code` on the blackboard; always SUCCESS (a script error is a node
/// error).
#[derive(Debug, Default)]
pub struct Script {
    cache: CachedScript,
}

impl SyncAction for Script {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let code: String = ctx.input("code")?;
        let script = self
            .cache
            .get(&code)
            .map_err(|e| NodeError::new(format!("script \"{code}\": {e}")))?
            .clone();
        ctx.eval_script(&script)?;
        Ok(Status::Success)
    }
}

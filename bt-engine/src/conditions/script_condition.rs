//! `ScriptCondition`.

use crate::node::{Condition, NodeError, NodeResult};
use crate::script::{CachedScript, try_truthy};
use crate::status::Status;
use crate::tree::Ctx;

/// SUCCESS if the script in `code` evaluates to true, else FAILURE.
#[derive(Debug, Default)]
pub struct ScriptCondition {
    cache: CachedScript,
}

impl Condition for ScriptCondition {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let code: String = ctx.input("code")?;
        let script = self
            .cache
            .get(&code)
            .map_err(|e| NodeError::new(format!("script \"{code}\": {e}")))?
            .clone();
        let value = ctx
            .eval_script(&script)?
            .ok_or_else(|| NodeError::new(format!("script \"{code}\": the script has no value")))?;
        let holds =
            try_truthy(&value).map_err(|e| NodeError::new(format!("script \"{code}\": {e}")))?;
        Ok(if holds {
            Status::Success
        } else {
            Status::Failure
        })
    }
}

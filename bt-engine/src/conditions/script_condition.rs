//! `ScriptCondition`.

use crate::node::{Condition, NodeResult};
use crate::script::CachedScript;
use crate::status::Status;
use crate::tree::Ctx;

/// SUCCESS if the script in `code` evaluates to true, else FAILURE.
#[derive(Debug, Default)]
pub struct ScriptCondition {
    cache: CachedScript,
}

impl Condition for ScriptCondition {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        Ok(if self.cache.holds(ctx, "code")? {
            Status::Success
        } else {
            Status::Failure
        })
    }
}

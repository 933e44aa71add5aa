//! `Script`.

use crate::node::{NodeResult, SyncAction};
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
        self.cache.run(ctx, "code")?;
        Ok(Status::Success)
    }
}

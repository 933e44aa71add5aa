//! `UnsetBlackboard`.

use crate::node::{NodeResult, SyncAction};
use crate::status::Status;
use crate::tree::Ctx;

/// Removes the entry `key` and returns SUCCESS (also when there was none; BehaviorTree.CPP's
/// `UnsetBlackboardNode`).
#[derive(Debug, Default)]
pub struct UnsetBlackboard;

impl SyncAction for UnsetBlackboard {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let key: String = ctx.input("key")?;
        ctx.remove(&key);
        Ok(Status::Success)
    }
}

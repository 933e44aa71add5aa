//! `SetBlackboard`.

use crate::node::{NodeError, NodeResult, SyncAction};
use crate::status::Status;
use crate::tree::Ctx;

/// Writes `value` into the entry named by `output_key` (a key name, written *without*
/// braces) and returns SUCCESS. A literal `value` is written as a string, which the
/// destination entry converts to its own type if it has one; `value="{src}"` copies the
/// source entry's value with its type. Every write bumps the entry's sequence number, so
/// `SkipUnlessUpdated`/`WasEntryUpdated` see it (BehaviorTree.CPP #955). A `{src}` that holds
/// no value yet gives FAILURE (BehaviorTree.CPP's `SetBlackboard`).
#[derive(Debug, Default)]
pub struct SetBlackboard;

impl SyncAction for SetBlackboard {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let key: String = ctx
            .try_input("output_key")?
            .ok_or_else(|| NodeError::new("missing port [output_key]"))?;
        let Some(value) = ctx.input_value("value")? else {
            return Ok(Status::Failure);
        };
        ctx.set(&key, value)?;
        Ok(Status::Success)
    }
}

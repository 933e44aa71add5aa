//! `WasEntryUpdated`.

use crate::decorators::entry_key;
use crate::node::{NodeResult, SyncAction};
use crate::status::Status;
use crate::tree::Ctx;

/// SUCCESS if the blackboard entry `entry` was written since this node last looked (its
/// sequence number changed; the first look at an entry that was ever written counts), else
/// FAILURE, also when the entry does not exist (BehaviorTree.CPP's `EntryUpdatedAction`).
#[derive(Debug, Default)]
pub struct WasEntryUpdated {
    sequence: u64,
}

impl SyncAction for WasEntryUpdated {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let key = entry_key(ctx)?;
        let Some(current) = ctx.entry(&key).map(|e| e.sequence()) else {
            return Ok(Status::Failure);
        };
        let previous = std::mem::replace(&mut self.sequence, current);
        Ok(if previous != current {
            Status::Success
        } else {
            Status::Failure
        })
    }
}

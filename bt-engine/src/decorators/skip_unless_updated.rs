//! `SkipUnlessUpdated` (and the logic `WaitValueUpdate` shares; BehaviorTree.CPP's
//! `EntryUpdatedDecorator`).

use crate::node::{Decorator, NodeError, NodeResult};
use crate::status::Status;
use crate::tree::Ctx;

/// The blackboard key an `entry` port names: `{key}` or the bare key.
pub(crate) fn entry_key(ctx: &Ctx<'_>) -> Result<String, NodeError> {
    if let Some(k) = ctx.port_key("entry") {
        return Ok(k.to_string());
    }
    match ctx.input_value("entry")? {
        Some(v) => Ok(v.to_literal()),
        None => Err(NodeError::new("missing port `entry`")),
    }
}

/// Ticks the child only if the blackboard entry `entry` was written since this node last
/// looked (its sequence number changed; the first look at an entry that was ever written
/// counts as updated), else returns `if_not_updated`: SKIPPED for `SkipUnlessUpdated`,
/// RUNNING for `WaitValueUpdate`. A missing entry is "not updated". A RUNNING child is
/// ticked on without looking at the entry (BehaviorTree.CPP's `EntryUpdatedDecorator`).
#[derive(Debug)]
pub struct EntryUpdated {
    if_not_updated: Status,
    sequence: u64,
    still_running: bool,
}

impl EntryUpdated {
    /// `SkipUnlessUpdated`.
    pub fn skip_unless_updated() -> Self {
        Self::new(Status::Skipped)
    }

    /// `WaitValueUpdate`.
    pub fn wait_value_update() -> Self {
        Self::new(Status::Running)
    }

    fn new(if_not_updated: Status) -> Self {
        EntryUpdated {
            if_not_updated,
            sequence: 0,
            still_running: false,
        }
    }
}

impl Decorator for EntryUpdated {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        if !self.still_running {
            let key = entry_key(ctx)?;
            let Some(current) = ctx.entry(&key).map(|e| e.sequence()) else {
                return Ok(self.if_not_updated);
            };
            let previous = std::mem::replace(&mut self.sequence, current);
            if previous == current {
                return Ok(self.if_not_updated);
            }
        }
        let s = ctx.tick_child(0)?;
        self.still_running = s == Status::Running;
        if s == Status::Idle {
            return Err(NodeError::new("the child returned IDLE"));
        }
        Ok(s)
    }

    fn resume(&mut self) {
        self.still_running = true;
    }

    fn halt(&mut self, ctx: &mut Ctx<'_>) {
        self.still_running = false;
        ctx.reset_children();
    }
}

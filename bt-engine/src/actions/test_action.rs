//! `TestAction`: a scripted stateful action for tree tests.

use std::collections::BTreeMap;

use crate::node::{NodeError, NodeResult, StatefulAction};
use crate::status::Status;
use crate::tree::Ctx;

/// Counters the test nodes increment (`<id>_ticks`, `<id>_starts`, `<id>_halts`), kept as a
/// resource beside the blackboard.
#[derive(Debug, Default, Clone, PartialEq, Eq)]
pub struct TestCounters(pub BTreeMap<String, i64>);

impl TestCounters {
    /// Adds one to `key`.
    pub fn bump(&mut self, key: String) {
        *self.0.entry(key).or_insert(0) += 1;
    }

    /// The value of `key` (0 if never incremented).
    pub fn get(&self, key: &str) -> i64 {
        self.0.get(key).copied().unwrap_or(0)
    }
}

/// A stateful action driven by its ports: from IDLE it counts a start and returns RUNNING
/// on exactly `running` ticks (the starting tick included; -1 forever), then `result`
/// (read when it completes). Halted while RUNNING it counts a halt.
#[derive(Debug)]
pub struct TestAction {
    id: String,
    running_left: i64,
}

impl TestAction {
    /// A test action counting under `id`.
    pub fn new(id: impl Into<String>) -> Self {
        TestAction {
            id: id.into(),
            running_left: 0,
        }
    }

    fn bump(&self, ctx: &mut Ctx<'_>, what: &str) -> Result<(), NodeError> {
        ctx.require_mut::<TestCounters>()?
            .bump(format!("{}_{what}", self.id));
        Ok(())
    }

    fn result(&self, ctx: &Ctx<'_>) -> NodeResult {
        match ctx.input::<Status>("result")? {
            s @ (Status::Success | Status::Failure) => Ok(s),
            other => Err(NodeError::new(format!(
                "port `result`: expected SUCCESS or FAILURE, found {other}"
            ))),
        }
    }
}

impl StatefulAction for TestAction {
    fn on_start(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        self.bump(ctx, "ticks")?;
        self.bump(ctx, "starts")?;
        let n: i64 = ctx.input("running")?;
        if n == 0 {
            return self.result(ctx);
        }
        self.running_left = if n < 0 { -1 } else { n - 1 };
        Ok(Status::Running)
    }

    fn on_running(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        self.bump(ctx, "ticks")?;
        if self.running_left < 0 {
            return Ok(Status::Running);
        }
        if self.running_left > 0 {
            self.running_left -= 1;
            return Ok(Status::Running);
        }
        self.result(ctx)
    }

    fn on_halted(&mut self, ctx: &mut Ctx<'_>) {
        // Counting cannot fail here: the counters resource is inserted with every tree.
        let _ = self.bump(ctx, "halts");
    }
}

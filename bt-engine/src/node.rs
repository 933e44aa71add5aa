//! The node traits plugin authors implement, one per kind of node.
//!
//! - [`SyncAction`] and [`Condition`]: one `tick`, never RUNNING.
//! - [`StatefulAction`]: long-running work with `on_start` / `on_running` / `on_halted`
//!   (BehaviorTree.CPP's `StatefulActionNode`). Halting is a contract: `on_halted` has issued
//!   the stop of the node's effect before it returns.
//! - [`Control`] and [`Decorator`]: tick their children through the [`Ctx`].

pub use crate::reload::{ChildState, ResumeState};
use crate::status::Status;
use crate::tree::Ctx;

/// An error raised while ticking a node (a script error, a port that does not convert, …).
/// It stops the tick; `hoi-bt run` exits 1 and tree tests see `ERROR`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct NodeError {
    /// What went wrong.
    pub message: String,
    /// The uid of the node that raised it (filled in by the engine).
    pub uid: Option<u32>,
}

impl NodeError {
    /// An error with this message.
    pub fn new(message: impl Into<String>) -> Self {
        NodeError {
            message: message.into(),
            uid: None,
        }
    }
}

/// What a tick returns.
pub type NodeResult = Result<Status, NodeError>;

/// A synchronous action: does its work within one tick and returns SUCCESS or FAILURE.
pub trait SyncAction: Send {
    /// Does the work.
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult;
}

/// A condition: checks something and returns SUCCESS or FAILURE, without side effects.
pub trait Condition: Send {
    /// Checks.
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult;
}

/// A long-running action.
pub trait StatefulAction: Send {
    /// Called when ticked from IDLE: start the work; RUNNING, or a result at once.
    fn on_start(&mut self, ctx: &mut Ctx<'_>) -> NodeResult;
    /// Called on every later tick while RUNNING.
    fn on_running(&mut self, ctx: &mut Ctx<'_>) -> NodeResult;
    /// Called when halted while RUNNING: stop the effect before returning.
    fn on_halted(&mut self, ctx: &mut Ctx<'_>);
}

/// A control node: decides which children to tick.
pub trait Control: Send {
    /// Ticks children through `ctx` and returns this node's status.
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult;
    /// Called when halted while RUNNING; the default halts and resets every child.
    /// Override to reset internal state, and call `ctx.reset_children()`.
    fn halt(&mut self, ctx: &mut Ctx<'_>) {
        ctx.reset_children();
    }
    /// After a hot reload kept child `running_child` running under a rebuilt instance of
    /// this node: set the internal state so the next tick continues with that child.
    fn resume(&mut self, running_child: usize) {
        let _ = running_child;
    }
    /// After a hot reload rebuilt this node (a fresh instance) in the middle of a pass:
    /// `state` says, per new child, which are running and which already completed in the
    /// current pass. Set the internal state so that the next tick continues the pass and
    /// never ticks a completed child again. The default calls
    /// [`resume`](Control::resume) with [`ResumeState::at`].
    fn resume_from(&mut self, state: &ResumeState) {
        self.resume(state.at());
    }
}

/// A decorator: one child, whose result it transforms.
pub trait Decorator: Send {
    /// Ticks the child (index 0) through `ctx` and returns this node's status.
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult;
    /// Called when halted while RUNNING; the default halts and resets the child.
    fn halt(&mut self, ctx: &mut Ctx<'_>) {
        ctx.reset_children();
    }
    /// See [`Control::resume`].
    fn resume(&mut self) {}
}

/// A built node instance, as the engine stores it.
pub(crate) enum Behavior {
    Sync(Box<dyn SyncAction>),
    Condition(Box<dyn Condition>),
    Stateful(Box<dyn StatefulAction>),
    Control(Box<dyn Control>),
    Decorator(Box<dyn Decorator>),
    /// The built-in SubTree wrapper: transparent around the subtree's root.
    SubTree,
    /// A stateless built-in the tree ticks itself (no context, virtual call or unwind guard
    /// per visit): the same behavior as its `SyncAction`/`Decorator` struct.
    Inline(InlineNode),
}

/// The built-in nodes [`Behavior::Inline`] ticks without a trait object.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum InlineNode {
    /// [`crate::actions::AlwaysSuccess`].
    AlwaysSuccess,
    /// [`crate::actions::AlwaysFailure`].
    AlwaysFailure,
    /// [`crate::decorators::Inverter`].
    Inverter,
    /// [`crate::decorators::ForceSuccess`].
    ForceSuccess,
    /// [`crate::decorators::ForceFailure`].
    ForceFailure,
}

impl Behavior {
    /// Decorators and SubTrees reset a completed child right after their own tick
    /// (BehaviorTree.CPP's `DecoratorNode::executeTick`).
    pub(crate) fn resets_completed_child(&self) -> bool {
        match self {
            Behavior::Decorator(_) | Behavior::SubTree => true,
            Behavior::Inline(n) => {
                !matches!(n, InlineNode::AlwaysSuccess | InlineNode::AlwaysFailure)
            }
            _ => false,
        }
    }
}

//! # bt-engine — a behavior-tree runtime
//!
//! Parses BehaviorTree.CPP v4 XML and hoi-bt/1 YAML trees into a [`TreeDef`] that keeps source spans, validates
//! them against a [`Registry`] of node types (every problem at once, `file:line:column`),
//! builds a [`Tree`] and ticks it with BehaviorTree.CPP 4.10's semantics in both tick modes.
//! Nodes read a typed, SubTree-scoped [`Blackboard`] through declared ports, reach the world
//! through typed [`Resources`], and see time only through an injected [`Clock`]. Every status
//! change and write is an [`Event`] (a lossless JSON-lines trace); hooks give breakpoints
//! and fault injection; [`Tree::replace`] hot-reloads a running tree.
//!
//! The engine knows nothing of robots, physics or neural networks.

pub mod actions;
mod authoring;
pub mod blackboard;
mod build;
mod builtins;
pub mod clock;
pub mod conditions;
pub mod controls;
pub mod decorators;
pub mod def;
pub mod diagnostic;
pub mod event;
pub mod export;
pub mod format;
pub mod hooks;
pub mod node;
pub mod port;
pub mod registry;
mod reload;
pub mod resources;
pub mod script;
mod script_env;
pub mod status;
pub mod substitute;
pub mod tree;
pub mod tree_test;
pub mod value;

pub use blackboard::{Blackboard, BlackboardError, Entry, ScopeId};
pub use build::{DEFAULT_MAX_NODES, validate, validate_with};
pub use clock::{Clock, SimClock, Speed};
pub use def::{NodeDef, SourceMap, Span, TreeDef, TreeSet};
pub use diagnostic::{Diagnostic, Diagnostics};
pub use event::{Event, EventSink, NodeInfo, TraceWriter, TreeSnapshot};
pub use node::{
    ChildState, Condition, Control, Decorator, NodeError, NodeResult, ResumeState, StatefulAction,
    SyncAction,
};
pub use port::{PortDirection, PortSpec, PortType, PortValue};
pub use registry::{NodeManifest, NodePlugin, Registry, RegistryError};
pub use resources::Resources;
pub use status::Status;
pub use tree::{Ctx, TickError, TickMode, Tree, TreeBuilder};
pub use value::Value;

/// The names most node authors need: the node traits, the manifest and its ports, the
/// registry and its errors, and the closure constructors
/// ([`NodeManifest::action_fn`], [`NodeManifest::condition_fn`]).
pub mod prelude {
    pub use crate::event::LogLevel;
    pub use crate::port::{PortType, PortValue};
    pub use crate::registry::{ChildRule, NodeConfig};
    pub use crate::{
        Condition, Control, Ctx, Decorator, NodeError, NodeManifest, NodePlugin, NodeResult,
        PortSpec, Registry, RegistryError, Resources, StatefulAction, Status, SyncAction, Value,
    };
}

//! Leaf-authoring helpers: a synchronous action or a condition written as a closure.
//!
//! A closure leaf reads its typed ports through [`Ctx::input`] and reaches the world through
//! [`Ctx::resource`] / [`Ctx::require_mut`]; its ports are declared on the manifest as for any
//! node, so their parsers travel with the declaration and validation checks every literal.
//! A long-running action implements [`StatefulAction`](crate::StatefulAction) and registers
//! with [`NodeManifest::stateful_action`].
//!
//! ```
//! use bt_engine::prelude::*;
//!
//! let mut registry = Registry::with_builtins();
//! registry.register(
//!     NodeManifest::condition_fn("IsPositive", |ctx| {
//!         Ok(Status::from_bool(ctx.input::<f64>("value")? > 0.0))
//!     })
//!     .port(PortSpec::input::<f64>("value").required()),
//! )?;
//! registry.register(
//!     NodeManifest::action_fn("Double", |ctx| {
//!         let v: f64 = ctx.input("value")?;
//!         ctx.set_output("result", 2.0 * v)?;
//!         Ok(Status::Success)
//!     })
//!     .port(PortSpec::input::<f64>("value").default("1"))
//!     .port(PortSpec::output::<f64>("result")),
//! )?;
//! assert!(registry.get("IsPositive").is_some());
//! # Ok::<(), RegistryError>(())
//! ```

use std::sync::Arc;

use crate::node::{Condition, NodeResult, SyncAction};
use crate::registry::NodeManifest;
use crate::tree::Ctx;

type LeafFn = dyn Fn(&mut Ctx<'_>) -> NodeResult + Send + Sync;

/// A synchronous action or condition backed by a shared closure (one per node type).
struct FnLeaf(Arc<LeafFn>);

impl SyncAction for FnLeaf {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        (self.0)(ctx)
    }
}

impl Condition for FnLeaf {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        (self.0)(ctx)
    }
}

impl NodeManifest {
    /// A synchronous action whose tick is `tick` (SUCCESS or FAILURE within one tick).
    pub fn action_fn<F>(type_name: &str, tick: F) -> Self
    where
        F: Fn(&mut Ctx<'_>) -> NodeResult + Send + Sync + 'static,
    {
        let tick: Arc<LeafFn> = Arc::new(tick);
        NodeManifest::sync_action(type_name, move |_| {
            Ok::<_, String>(FnLeaf(Arc::clone(&tick)))
        })
    }

    /// A condition whose check is `check` (SUCCESS or FAILURE, no side effects).
    pub fn condition_fn<F>(type_name: &str, check: F) -> Self
    where
        F: Fn(&mut Ctx<'_>) -> NodeResult + Send + Sync + 'static,
    {
        let check: Arc<LeafFn> = Arc::new(check);
        NodeManifest::condition(type_name, move |_| {
            Ok::<_, String>(FnLeaf(Arc::clone(&check)))
        })
    }

    /// A stateful action built with `T::default()` for every use in a tree.
    pub fn stateful_default<T>(type_name: &str) -> Self
    where
        T: crate::node::StatefulAction + Default + 'static,
    {
        NodeManifest::stateful_action(type_name, |_| Ok::<_, String>(T::default()))
    }
}

//! The node registry: every node type a tree may use, with its ports and how to build it.
//!
//! Nodes are added by [`NodePlugin`]s — plain functions over a `&mut Registry`, as bevy's
//! plugins — so the engine's built-ins, `hoi-nodes` and a user's crate register the same way.

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::def::{NodeDef, NodeKind};
use crate::node::{Behavior, Condition, Control, Decorator, StatefulAction, SyncAction};
use crate::port::{PortSpec, PortValue, check_port_name};
use crate::resources::{ResourceRequirement, Resources};

/// How many children a node type takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChildRule {
    /// A leaf.
    None,
    /// Exactly this many.
    Exactly(usize),
    /// At least this many.
    AtLeast(usize),
    /// Between `min` and `max`, inclusive.
    Between(usize, usize),
}

impl ChildRule {
    /// Whether `n` children are allowed.
    pub fn allows(self, n: usize) -> bool {
        match self {
            ChildRule::None => n == 0,
            ChildRule::Exactly(k) => n == k,
            ChildRule::AtLeast(k) => n >= k,
            ChildRule::Between(a, b) => (a..=b).contains(&n),
        }
    }

    /// "no children", "exactly 1 child", … for diagnostics.
    pub fn describe(self) -> String {
        let plural = |k: usize| if k == 1 { "child" } else { "children" };
        match self {
            ChildRule::None => "no children".into(),
            ChildRule::Exactly(k) => format!("exactly {k} {}", plural(k)),
            ChildRule::AtLeast(k) => format!("at least {k} {}", plural(k)),
            ChildRule::Between(a, b) => format!("{a} to {b} children"),
        }
    }
}

/// What a node builder sees: the node's definition, the resources, and its path.
pub struct NodeConfig<'a> {
    /// The node as written.
    pub def: &'a NodeDef,
    /// The run's resources.
    pub resources: &'a Resources,
    /// The node's path (`Main/Sequence[0]/pour`).
    pub path: &'a str,
}

impl NodeConfig<'_> {
    /// The literal written for `port`, if the attribute is present and not a `{key}`.
    pub fn literal(&self, port: &str) -> Option<&str> {
        let a = self.def.attr(port)?;
        let v = a.value.trim();
        (!is_blackboard_ref(v)).then_some(a.value.as_str())
    }

    /// Parses the literal written for `port` as `T`.
    pub fn parse_literal<T: PortValue>(&self, port: &str) -> Option<Result<T, String>> {
        self.literal(port).map(T::parse)
    }
}

/// Whether a port value is a blackboard reference (`{key}`, `{=}` or `=`).
pub fn is_blackboard_ref(v: &str) -> bool {
    let t = v.trim();
    t == "=" || (t.len() >= 3 && t.starts_with('{') && t.ends_with('}'))
}

/// The key a blackboard reference names (`{key}` → `key`, `{=}`/`=` → the port's name).
pub fn blackboard_key<'a>(port: &'a str, v: &'a str) -> Option<&'a str> {
    let t = v.trim();
    if t == "=" || t == "{=}" {
        return Some(port);
    }
    if t.len() >= 3 && t.starts_with('{') && t.ends_with('}') {
        return Some(t[1..t.len() - 1].trim());
    }
    None
}

type BuildFn = dyn Fn(&NodeConfig) -> Result<Behavior, String> + Send + Sync;

/// A node-specific load-time check (child counts that depend on ports, thresholds that
/// cannot be met, …): returns the problems found in one use of the node.
pub type CheckFn = fn(&NodeDef) -> Vec<crate::diagnostic::Diagnostic>;

/// Everything the registry knows about one node type.
#[derive(Clone)]
pub struct NodeManifest {
    /// The XML tag / YAML key.
    pub type_name: String,
    /// Action, condition, control, decorator or subtree.
    pub kind: NodeKind,
    /// Declared ports.
    pub ports: Vec<PortSpec>,
    /// Allowed child count.
    pub children: ChildRule,
    /// One line on what the node does.
    pub description: String,
    /// Resources the node needs.
    pub resources: Vec<ResourceRequirement>,
    /// Whether it is one of the engine's built-ins.
    pub builtin: bool,
    /// Extra load-time checks of one use of the node.
    pub check: Option<CheckFn>,
    pub(crate) build: Arc<BuildFn>,
}

impl std::fmt::Debug for NodeManifest {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NodeManifest")
            .field("type_name", &self.type_name)
            .field("kind", &self.kind)
            .field("ports", &self.ports)
            .field("children", &self.children)
            .finish_non_exhaustive()
    }
}

impl NodeManifest {
    fn new(type_name: &str, kind: NodeKind, children: ChildRule, build: Arc<BuildFn>) -> Self {
        NodeManifest {
            type_name: type_name.to_string(),
            kind,
            ports: Vec::new(),
            children,
            description: String::new(),
            resources: Vec::new(),
            builtin: false,
            check: None,
            build,
        }
    }

    /// A synchronous action built by `make`.
    pub fn sync_action<T, F>(type_name: &str, make: F) -> Self
    where
        T: SyncAction + 'static,
        F: Fn(&NodeConfig) -> Result<T, String> + Send + Sync + 'static,
    {
        Self::new(
            type_name,
            NodeKind::Action,
            ChildRule::None,
            Arc::new(move |c| make(c).map(|n| Behavior::Sync(Box::new(n)))),
        )
    }

    /// A condition built by `make`.
    pub fn condition<T, F>(type_name: &str, make: F) -> Self
    where
        T: Condition + 'static,
        F: Fn(&NodeConfig) -> Result<T, String> + Send + Sync + 'static,
    {
        Self::new(
            type_name,
            NodeKind::Condition,
            ChildRule::None,
            Arc::new(move |c| make(c).map(|n| Behavior::Condition(Box::new(n)))),
        )
    }

    /// A stateful action built by `make`.
    pub fn stateful_action<T, F>(type_name: &str, make: F) -> Self
    where
        T: StatefulAction + 'static,
        F: Fn(&NodeConfig) -> Result<T, String> + Send + Sync + 'static,
    {
        Self::new(
            type_name,
            NodeKind::Action,
            ChildRule::None,
            Arc::new(move |c| make(c).map(|n| Behavior::Stateful(Box::new(n)))),
        )
    }

    /// A control node (at least one child unless changed with [`NodeManifest::with_children`]).
    pub fn control<T, F>(type_name: &str, make: F) -> Self
    where
        T: Control + 'static,
        F: Fn(&NodeConfig) -> Result<T, String> + Send + Sync + 'static,
    {
        Self::new(
            type_name,
            NodeKind::Control,
            ChildRule::AtLeast(1),
            Arc::new(move |c| make(c).map(|n| Behavior::Control(Box::new(n)))),
        )
    }

    /// A decorator (exactly one child).
    pub fn decorator<T, F>(type_name: &str, make: F) -> Self
    where
        T: Decorator + 'static,
        F: Fn(&NodeConfig) -> Result<T, String> + Send + Sync + 'static,
    {
        Self::new(
            type_name,
            NodeKind::Decorator,
            ChildRule::Exactly(1),
            Arc::new(move |c| make(c).map(|n| Behavior::Decorator(Box::new(n)))),
        )
    }

    /// Builds this (built-in) node as `node`, which the tree ticks without a trait object.
    pub(crate) fn inline(mut self, node: crate::node::InlineNode) -> Self {
        self.build = Arc::new(move |_| Ok(Behavior::Inline(node)));
        self
    }

    pub(crate) fn subtree() -> Self {
        let mut m = Self::new(
            "SubTree",
            NodeKind::SubTree,
            ChildRule::None,
            Arc::new(|_| Ok(Behavior::SubTree)),
        );
        m.description = "Runs the tree named by `ID` in its own blackboard scope; other \
                         attributes remap its ports (`inner=\"{outer}\"`) or set literals"
            .into();
        m.builtin = true;
        m
    }

    /// Adds a port (builder style).
    pub fn port(mut self, port: PortSpec) -> Self {
        self.ports.push(port);
        self
    }

    /// Sets the ports.
    pub fn with_ports(mut self, ports: impl IntoIterator<Item = PortSpec>) -> Self {
        self.ports = ports.into_iter().collect();
        self
    }

    /// Sets the child-count rule.
    pub fn with_children(mut self, rule: ChildRule) -> Self {
        self.children = rule;
        self
    }

    /// Sets the description.
    pub fn describe(mut self, text: impl Into<String>) -> Self {
        self.description = text.into();
        self
    }

    /// Adds a load-time check run on every use of the node.
    pub fn with_check(mut self, check: CheckFn) -> Self {
        self.check = Some(check);
        self
    }

    /// Declares a needed resource of type `T`.
    pub fn needs<T: std::any::Any + Send>(mut self) -> Self {
        self.resources.push(ResourceRequirement::of::<T>());
        self
    }

    /// The port called `name`.
    pub fn port_spec(&self, name: &str) -> Option<&PortSpec> {
        self.ports.iter().find(|p| p.name == name)
    }
}

/// A registration that cannot be accepted.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RegistryError {
    /// Two registrations of one name.
    #[error("a node called `{0}` is already registered")]
    Duplicate(String),
    /// A node name that breaks the naming rules.
    #[error("`{name}` is not a valid node name: {reason}")]
    InvalidName {
        /// The name.
        name: String,
        /// Why.
        reason: String,
    },
    /// A port declaration that breaks the rules.
    #[error("node `{node}` declares an invalid port `{port}`: {reason}")]
    InvalidPort {
        /// The node.
        node: String,
        /// The port.
        port: String,
        /// Why.
        reason: String,
    },
}

/// Adds node types to a [`Registry`]. Any `Fn(&mut Registry) -> Result<(), RegistryError>`
/// is a plugin.
pub trait NodePlugin {
    /// Registers this plugin's nodes.
    fn register(&self, registry: &mut Registry) -> Result<(), RegistryError>;
}

impl<F> NodePlugin for F
where
    F: Fn(&mut Registry) -> Result<(), RegistryError>,
{
    fn register(&self, registry: &mut Registry) -> Result<(), RegistryError> {
        self(registry)
    }
}

/// The node types a tree may use.
#[derive(Debug, Clone, Default)]
pub struct Registry {
    nodes: BTreeMap<String, NodeManifest>,
    enums: BTreeMap<String, i64>,
}

fn check_node_name(name: &str) -> Result<(), String> {
    if name.is_empty() {
        return Err("it is empty".into());
    }
    if name == "Root" || name == "root" {
        return Err("`Root` and `root` are reserved".into());
    }
    if let Some(c) = name
        .chars()
        .find(|c| c.is_whitespace() || c.is_control() || "<>&\"'/\\:*?|.".contains(*c))
    {
        return Err(format!("it contains the forbidden character {c:?}"));
    }
    Ok(())
}

impl Registry {
    /// An empty registry (not even the built-ins).
    pub fn empty() -> Self {
        Self::default()
    }

    /// A registry with the engine's built-in nodes and the test nodes.
    pub fn with_builtins() -> Self {
        let mut r = Self::default();
        r.nodes
            .insert("SubTree".to_string(), NodeManifest::subtree());
        // The built-ins are ours: their names and ports are valid by construction.
        if let Err(e) = crate::builtins::register(&mut r) {
            unreachable!("built-in registration failed: {e}");
        }
        for m in r.nodes.values_mut() {
            m.builtin = true;
        }
        r
    }

    /// Runs a plugin.
    pub fn add_plugin(&mut self, plugin: impl NodePlugin) -> Result<(), RegistryError> {
        plugin.register(self)
    }

    /// Registers one node type. Names and ports are checked; a name is registered once.
    pub fn register(&mut self, manifest: NodeManifest) -> Result<(), RegistryError> {
        check_node_name(&manifest.type_name).map_err(|reason| RegistryError::InvalidName {
            name: manifest.type_name.clone(),
            reason,
        })?;
        if self.nodes.contains_key(&manifest.type_name) {
            return Err(RegistryError::Duplicate(manifest.type_name));
        }
        let mut seen = std::collections::HashSet::new();
        for p in &manifest.ports {
            let bad = |reason: String| RegistryError::InvalidPort {
                node: manifest.type_name.clone(),
                port: p.name.to_string(),
                reason,
            };
            check_port_name(&p.name).map_err(bad)?;
            if !seen.insert(p.name.as_ref()) {
                return Err(bad("declared twice".into()));
            }
            if let Some(d) = &p.default {
                if !is_blackboard_ref(d) && p.direction.reads() {
                    p.ty.parse(d)
                        .map_err(|e| bad(format!("default `{d}` does not parse: {e}")))?;
                }
            }
        }
        self.nodes.insert(manifest.type_name.clone(), manifest);
        Ok(())
    }

    /// Registers a scripting enum name (BT.CPP's `registerScriptingEnum`): scripts read the
    /// bare name as its number, and `Switch` cases and typed ports accept it.
    pub fn register_enum(&mut self, name: &str, value: i64) -> Result<(), RegistryError> {
        check_node_name(name).map_err(|reason| RegistryError::InvalidName {
            name: name.to_string(),
            reason,
        })?;
        if self
            .enums
            .insert(name.to_string(), value)
            .is_some_and(|v| v != value)
        {
            return Err(RegistryError::Duplicate(name.to_string()));
        }
        Ok(())
    }

    /// The scripting enums.
    pub fn enums(&self) -> &BTreeMap<String, i64> {
        &self.enums
    }

    /// The manifest of `type_name`.
    pub fn get(&self, type_name: &str) -> Option<&NodeManifest> {
        self.nodes.get(type_name)
    }

    /// Every registered type name, sorted.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.nodes.keys().map(String::as_str)
    }

    /// Every manifest, sorted by name.
    pub fn manifests(&self) -> impl Iterator<Item = &NodeManifest> {
        self.nodes.values()
    }

    /// The number of registered types.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether nothing is registered.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actions::AlwaysSuccess;

    #[test]
    fn duplicate_and_invalid_registrations_are_errors() {
        let mut r = Registry::with_builtins();
        let m = NodeManifest::sync_action("AlwaysSuccess", |_| Ok(AlwaysSuccess));
        assert_eq!(
            r.register(m),
            Err(RegistryError::Duplicate("AlwaysSuccess".into()))
        );
        let bad = NodeManifest::sync_action("My Node", |_| Ok(AlwaysSuccess));
        assert!(matches!(
            r.register(bad),
            Err(RegistryError::InvalidName { .. })
        ));
        let bad_port = NodeManifest::sync_action("Mine", |_| Ok(AlwaysSuccess))
            .port(PortSpec::input::<i64>("n").default("three"));
        assert!(matches!(
            r.register(bad_port),
            Err(RegistryError::InvalidPort { .. })
        ));
    }

    #[test]
    fn invalid_port_declarations_name_the_node_and_the_port() {
        let mut r = Registry::with_builtins();
        let twice = NodeManifest::action_fn("Twice", |_| Ok(crate::Status::Success))
            .port(PortSpec::input::<f64>("x"))
            .port(PortSpec::output::<f64>("x"));
        let e = r.register(twice).unwrap_err();
        assert_eq!(
            e,
            RegistryError::InvalidPort {
                node: "Twice".into(),
                port: "x".into(),
                reason: "declared twice".into()
            }
        );
        assert_eq!(
            e.to_string(),
            "node `Twice` declares an invalid port `x`: declared twice"
        );
        let bad_name = NodeManifest::condition_fn("BadPort", |_| Ok(crate::Status::Success))
            .port(PortSpec::input::<f64>("my port"));
        assert!(matches!(
            r.register(bad_name),
            Err(RegistryError::InvalidPort { port, .. }) if port == "my port"
        ));
        let reserved = NodeManifest::condition_fn("Reserved", |_| Ok(crate::Status::Success))
            .port(PortSpec::input::<String>("name"));
        assert!(matches!(
            r.register(reserved),
            Err(RegistryError::InvalidPort { .. })
        ));
        // A failed registration leaves nothing behind; a valid one then succeeds.
        assert!(r.get("Twice").is_none());
        let ok = NodeManifest::condition_fn("Twice", |_| Ok(crate::Status::Success))
            .port(PortSpec::input::<f64>("x").default("0.5"));
        assert_eq!(r.register(ok), Ok(()));
    }

    #[test]
    fn blackboard_refs() {
        assert_eq!(blackboard_key("msg", "{ key }"), Some("key"));
        assert_eq!(blackboard_key("msg", "{=}"), Some("msg"));
        assert_eq!(blackboard_key("msg", "="), Some("msg"));
        assert_eq!(blackboard_key("msg", "hello"), None);
    }
}

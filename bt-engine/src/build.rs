//! From a [`TreeSet`] to a built tree: validation against the registry (every problem
//! reported at once, each with its span), then the pre-order node layout.

use std::collections::hash_map::DefaultHasher;
use std::collections::{HashMap, HashSet};
use std::hash::{Hash, Hasher};

use crate::blackboard::{Blackboard, ScopeId, ScopeSpec, WriteStamp};
use crate::def::{Attribute, BehaviorTreeDef, ModelDef, NodeDef, NodeKind, Span, TreeSet};
use crate::diagnostic::{Diagnostic, Diagnostics, closest};
use crate::event::NodeInfo;
use crate::node::Behavior;
use crate::port::{PortDirection, PortType, RESERVED_ATTRIBUTES, parse_double, parse_int};
use crate::registry::{NodeConfig, Registry, blackboard_key};
use crate::resources::Resources;
use crate::script::{Script, ScriptError};
use crate::tree::{Conditions, POST_CONDITIONS, PRE_CONDITIONS, PortBinding, PortSource, Slot};
use crate::value::Value;

/// A built but not yet installed tree.
pub(crate) struct Layout {
    pub slots: Vec<Slot>,
    pub infos: Vec<NodeInfo>,
    pub scopes: Vec<ScopeSpec>,
    pub declarations: Vec<(ScopeId, String, PortType, Span)>,
    pub literals: Vec<(ScopeId, String, Value)>,
    pub main: String,
}

struct Index<'a> {
    trees: HashMap<&'a str, &'a BehaviorTreeDef>,
    models: HashMap<&'a str, &'a ModelDef>,
}

fn index(set: &TreeSet) -> Index<'_> {
    let mut trees = HashMap::new();
    for (_, t) in set.all_trees() {
        trees.entry(t.id.as_str()).or_insert(t);
    }
    let models = set
        .models()
        .filter(|m| m.kind == NodeKind::SubTree)
        .map(|m| (m.id.as_str(), m))
        .collect();
    Index { trees, models }
}

fn file_start(set: &TreeSet) -> Span {
    let file = set.main_doc().map(|d| d.file).unwrap_or_default();
    set.sources.span(file, 0, 0)
}

/// The most nodes a tree may expand to by default, SubTree instances included.
pub const DEFAULT_MAX_NODES: u64 = 1_000_000;

/// Checks `set` against `registry` without building it. Returns the main tree's ID, or
/// every problem found. The main tree may expand to at most [`DEFAULT_MAX_NODES`] nodes.
pub fn validate(
    registry: &Registry,
    set: &TreeSet,
    main_override: Option<&str>,
    resources: Option<&Resources>,
) -> Result<String, Diagnostics> {
    validate_with(registry, set, main_override, resources, DEFAULT_MAX_NODES)
}

/// [`validate`] with another limit on the number of nodes the main tree expands to (every
/// SubTree is one copy of its tree): counted before anything is allocated, so a tree of
/// SubTrees that fan out exponentially is a diagnostic, not an out-of-memory abort.
pub fn validate_with(
    registry: &Registry,
    set: &TreeSet,
    main_override: Option<&str>,
    resources: Option<&Resources>,
    max_nodes: u64,
) -> Result<String, Diagnostics> {
    let mut diags = Vec::new();
    let main = check(registry, set, main_override, resources, &mut diags);
    if let Some(m) = &main {
        // Only when there is no recursion: a cycle is reported on its own.
        if !diags
            .iter()
            .any(|d| d.message.starts_with("recursive SubTree"))
        {
            check_expansion(set, &index(set), m, max_nodes, &mut diags);
        }
    }
    match main {
        Some(m) if diags.is_empty() => Ok(m),
        _ => Err(Diagnostics {
            items: diags,
            sources: set.sources.clone(),
        }),
    }
}

fn check(
    registry: &Registry,
    set: &TreeSet,
    main_override: Option<&str>,
    resources: Option<&Resources>,
    diags: &mut Vec<Diagnostic>,
) -> Option<String> {
    let idx = index(set);
    // Duplicate tree IDs and trees named like nodes.
    let mut seen: HashMap<&str, Span> = HashMap::new();
    for (_, t) in set.all_trees() {
        if let Some(first) = seen.get(t.id.as_str()) {
            let where_ = set
                .sources
                .get(first.file)
                .map(|f| format!("{}:{}:{}", f.name, first.line, first.col))
                .unwrap_or_default();
            diags.push(
                Diagnostic::at(
                    t.span,
                    format!("tree ID `{}` is defined twice (first at {where_})", t.id),
                    "second definition",
                )
                .with_help("rename one of the trees; tree IDs are global across includes"),
            );
        } else {
            seen.insert(&t.id, t.span);
        }
        if registry.get(&t.id).is_some() {
            diags.push(Diagnostic::at(
                t.span,
                format!("tree ID `{}` is also the name of a registered node", t.id),
                "clashes with a node type",
            ));
        }
    }
    // The main tree.
    let requested = main_override
        .map(str::to_string)
        .or_else(|| set.main_doc().and_then(|d| d.main_tree.clone()));
    let main = match requested {
        Some(id) if idx.trees.contains_key(id.as_str()) => Some(id),
        Some(id) => {
            diags.push(
                Diagnostic::at(
                    file_start(set),
                    format!("the main tree `{id}` is not defined"),
                    "main_tree_to_execute",
                )
                .suggest(&id, idx.trees.keys().copied()),
            );
            None
        }
        None if idx.trees.len() == 1 => idx.trees.keys().next().map(|s| s.to_string()),
        None if idx.trees.is_empty() => {
            diags.push(Diagnostic::at(
                file_start(set),
                "the file defines no <BehaviorTree>",
                "no tree",
            ));
            None
        }
        None => {
            let mut ids: Vec<_> = idx.trees.keys().copied().collect();
            ids.sort_unstable();
            diags.push(
                Diagnostic::at(
                    file_start(set),
                    "the file has several trees but no main_tree_to_execute",
                    "which tree runs?",
                )
                .with_help(format!(
                    "add main_tree_to_execute=\"{}\" to <root> (trees: {})",
                    ids[0],
                    ids.join(", ")
                )),
            );
            None
        }
    };
    for (_, t) in set.all_trees() {
        check_node(registry, &idx, &t.root, resources, diags);
    }
    check_recursion(set, &idx, diags);
    main
}

fn check_node(
    registry: &Registry,
    idx: &Index,
    def: &NodeDef,
    resources: Option<&Resources>,
    diags: &mut Vec<Diagnostic>,
) {
    for c in &def.children {
        check_node(registry, idx, c, resources, diags);
    }
    let Some(m) = registry.get(&def.type_name) else {
        let mut d = Diagnostic::at(
            def.span,
            format!("unknown node `{}`", def.type_name),
            "not a registered node type",
        );
        if idx.trees.contains_key(def.type_name.as_str()) {
            d = d.with_help(format!(
                "`{0}` is a tree: write <SubTree ID=\"{0}\"/>",
                def.type_name
            ));
        } else {
            d = d.suggest(&def.type_name, registry.names());
        }
        diags.push(d);
        return;
    };
    if !m.children.allows(def.children.len()) {
        diags.push(Diagnostic::at(
            def.span,
            format!(
                "`{}` takes {}, found {}",
                def.type_name,
                m.children.describe(),
                def.children.len()
            ),
            "wrong number of children",
        ));
    }
    if let Some(res) = resources {
        for r in &m.resources {
            if !res.contains_id(r.id) {
                diags.push(Diagnostic::at(
                    def.span,
                    format!(
                        "`{}` needs the resource `{}`, which this run does not provide",
                        def.type_name, r.name
                    ),
                    "missing resource",
                ));
            }
        }
    }
    if let Some(check) = m.check {
        diags.extend(check(def));
    }
    for a in &def.attributes {
        let is_condition =
            PRE_CONDITIONS.contains(&a.name.as_str()) || POST_CONDITIONS.contains(&a.name.as_str());
        let is_script_port = m.port_spec(&a.name).is_some_and(|p| {
            p.ty.name() == SCRIPT_TYPE && blackboard_key(&a.name, &a.value).is_none()
        });
        if is_condition || is_script_port {
            if let Err(e) = Script::parse(&a.value) {
                diags.push(script_error_at(a, &e));
            }
        }
    }
    if m.kind == NodeKind::SubTree {
        check_subtree(idx, def, diags);
        return;
    }
    for a in &def.attributes {
        if RESERVED_ATTRIBUTES.contains(&a.name.as_str()) {
            continue;
        }
        let Some(spec) = m.port_spec(&a.name) else {
            let d = Diagnostic::at(
                a.span,
                format!("unknown port `{}` on `{}`", a.name, def.type_name),
                "not a port of this node",
            );
            let d = match closest(&a.name, m.ports.iter().map(|p| p.name.as_ref())) {
                Some(c) => d.with_help(format!("did you mean `{c}`?")),
                None if m.ports.is_empty() => {
                    d.with_help(format!("`{}` has no ports", def.type_name))
                }
                None => d.with_help(format!(
                    "ports of `{}`: {}",
                    def.type_name,
                    m.ports
                        .iter()
                        .map(|p| p.name.as_ref())
                        .collect::<Vec<_>>()
                        .join(", ")
                )),
            };
            diags.push(d);
            continue;
        };
        if let Some(key) = blackboard_key(&a.name, &a.value) {
            if key.is_empty() || key == "@" {
                diags.push(Diagnostic::at(
                    a.value_span,
                    format!("port `{}` names an empty blackboard key", a.name),
                    "empty key",
                ));
            }
            continue;
        }
        if spec.direction == PortDirection::Output {
            diags.push(
                Diagnostic::at(
                    a.value_span,
                    format!(
                        "output port `{}` must name a blackboard entry, not the literal `{}`",
                        a.name, a.value
                    ),
                    "expected `{key}`",
                )
                .with_help(format!("write {}=\"{{{}}}\"", a.name, a.value.trim())),
            );
            continue;
        }
        if let Err(e) = spec.ty.parse(&a.value) {
            diags.push(Diagnostic::at(
                a.value_span,
                format!(
                    "the value `{}` of port `{}` is not a valid `{}`: {e}",
                    a.value,
                    a.name,
                    spec.ty.name()
                ),
                format!("expected {}", spec.ty.name()),
            ));
        }
    }
    for spec in &m.ports {
        if spec.required && spec.default.is_none() && def.attr(&spec.name).is_none() {
            diags.push(
                Diagnostic::at(
                    def.span,
                    format!(
                        "`{}` is missing its required port `{}`",
                        def.type_name, spec.name
                    ),
                    "required port not set",
                )
                .with_help(format!(
                    "add {}=\"…\" ({}{})",
                    spec.name,
                    spec.ty.name(),
                    if spec.description.is_empty() {
                        String::new()
                    } else {
                        format!(": {}", spec.description)
                    }
                )),
            );
        }
    }
}

fn check_subtree(idx: &Index, def: &NodeDef, diags: &mut Vec<Diagnostic>) {
    let Some(id) = def.attr("ID") else {
        diags.push(Diagnostic::at(
            def.span,
            "<SubTree> needs an `ID` naming the tree to run",
            "no ID",
        ));
        return;
    };
    if !idx.trees.contains_key(id.value.as_str()) {
        diags.push(
            Diagnostic::at(
                id.value_span,
                format!("SubTree `{}` is not defined", id.value),
                "no tree with this ID",
            )
            .suggest(&id.value, idx.trees.keys().copied()),
        );
        return;
    }
    let autoremap = def
        .attr("_autoremap")
        .is_some_and(|a| crate::port::parse_bool(&a.value).unwrap_or(false));
    if let Some(a) = def.attr("_autoremap") {
        if crate::port::parse_bool(&a.value).is_err() {
            diags.push(Diagnostic::at(
                a.value_span,
                format!("`_autoremap` must be true or false, found `{}`", a.value),
                "expected a boolean",
            ));
        }
    }
    if let Some(model) = idx.models.get(id.value.as_str()) {
        for p in &model.ports {
            if p.default.is_none() && def.attr(&p.name).is_none() && !autoremap {
                diags.push(
                    Diagnostic::at(
                        def.span,
                        format!(
                            "SubTree `{}` defines the mandatory port `{}`, but it is not remapped",
                            id.value, p.name
                        ),
                        "port not remapped",
                    )
                    .with_help(format!("add {}=\"{{…}}\" or _autoremap=\"true\"", p.name)),
                );
            }
        }
    }
}

fn check_recursion(set: &TreeSet, idx: &Index, diags: &mut Vec<Diagnostic>) {
    fn refs<'a>(n: &'a NodeDef, out: &mut Vec<&'a NodeDef>) {
        if n.type_name == "SubTree" {
            out.push(n);
        }
        for c in &n.children {
            refs(c, out);
        }
    }
    fn visit<'a>(
        id: &'a str,
        idx: &Index<'a>,
        stack: &mut Vec<&'a str>,
        done: &mut HashSet<&'a str>,
        reported: &mut HashSet<(u32, u32)>,
        diags: &mut Vec<Diagnostic>,
    ) {
        // Deeper chains are reported by the expansion check; stopping keeps the stack small.
        if done.contains(id) || stack.len() > MAX_NESTING as usize {
            return;
        }
        let Some(t) = idx.trees.get(id) else { return };
        stack.push(id);
        let mut subs = Vec::new();
        refs(&t.root, &mut subs);
        for s in subs {
            let Some(target) = s.attr("ID").map(|a| a.value.as_str()) else {
                continue;
            };
            if let Some(pos) = stack.iter().position(|x| *x == target) {
                if reported.insert((s.span.file.0, s.span.start)) {
                    let mut cycle: Vec<&str> = stack[pos..].to_vec();
                    cycle.push(target);
                    diags.push(
                        Diagnostic::at(
                            s.span,
                            format!("recursive SubTree: {}", cycle.join(" → ")),
                            "this SubTree closes the cycle",
                        )
                        .with_help("a tree may not contain itself, directly or through others"),
                    );
                }
                continue;
            }
            visit(target, idx, stack, done, reported, diags);
        }
        stack.pop();
        done.insert(id);
    }
    let mut done = HashSet::new();
    let mut reported = HashSet::new();
    for (_, t) in set.all_trees() {
        let mut stack = Vec::new();
        visit(&t.id, idx, &mut stack, &mut done, &mut reported, diags);
    }
}

/// The deepest nesting a tree may expand to, SubTrees included (BehaviorTree.CPP allows 256
/// per file; a chain of SubTrees multiplies that). Beyond it building would recurse too deep.
pub const MAX_NESTING: u32 = 512;

struct Expansion<'a> {
    /// Per tree ID: the nodes one copy expands to (saturating) and its nesting depth.
    memo: HashMap<&'a str, (u64, u32)>,
    /// Whether some path nests deeper than [`MAX_NESTING`] (counting stopped there).
    too_deep: bool,
}

/// How many instance nodes each tree expands to (SubTrees counted with their trees) and how
/// deep, memoised per tree ID; a tree on a cycle counts nothing below itself, and counting
/// stops at [`MAX_NESTING`] levels (so it cannot overflow the stack either).
fn expansion_counts<'a>(idx: &Index<'a>, main: &'a str) -> Expansion<'a> {
    fn node<'a>(n: &'a NodeDef, idx: &Index<'a>, e: &mut Expansion<'a>, level: u32) -> (u64, u32) {
        if level > MAX_NESTING {
            e.too_deep = true;
            return (1, 1);
        }
        let (mut count, mut height): (u64, u32) = (1, 1);
        if n.type_name == "SubTree" {
            if let Some(target) = n.attr("ID").map(|a| a.value.as_str()) {
                let (c, h) = tree(target, idx, e, level + 1);
                count = count.saturating_add(c);
                height = height.max(h.saturating_add(1));
            }
        }
        for c in &n.children {
            let (c, h) = node(c, idx, e, level + 1);
            count = count.saturating_add(c);
            height = height.max(h.saturating_add(1));
        }
        (count, height)
    }
    fn tree<'a>(id: &'a str, idx: &Index<'a>, e: &mut Expansion<'a>, level: u32) -> (u64, u32) {
        if let Some(c) = e.memo.get(id) {
            return *c;
        }
        let Some(t) = idx.trees.get(id) else {
            return (0, 0);
        };
        e.memo.insert(id, (0, 0)); // in progress: a cycle counts nothing more
        let c = node(&t.root, idx, e, level);
        e.memo.insert(id, c);
        c
    }
    let mut e = Expansion {
        memo: HashMap::new(),
        too_deep: false,
    };
    tree(main, idx, &mut e, 1);
    e
}

/// The diagnostic for a main tree that expands to more than `max_nodes` nodes: where it
/// explodes, following at each tree the SubTree whose expansion is largest.
fn check_expansion(
    set: &TreeSet,
    idx: &Index,
    main: &str,
    max_nodes: u64,
    diags: &mut Vec<Diagnostic>,
) {
    let expansion = expansion_counts(idx, main);
    let counts: HashMap<&str, u64> = expansion.memo.iter().map(|(k, v)| (*k, v.0)).collect();
    let total = counts.get(main).copied().unwrap_or(0);
    if expansion.too_deep {
        diags.push(
            Diagnostic::at(
                idx.trees
                    .get(main)
                    .map_or_else(|| file_start(set), |t| t.span),
                format!(
                    "the main tree `{main}` nests more than {MAX_NESTING} levels deep through \
                     its SubTrees"
                ),
                "this tree",
            )
            .with_help("a chain of SubTrees nests each tree inside the one before; flatten it"),
        );
        return;
    }
    if total <= max_nodes {
        return;
    }
    fn subtrees<'a>(n: &'a NodeDef, out: &mut Vec<&'a NodeDef>) {
        if n.type_name == "SubTree" {
            out.push(n);
        }
        for c in &n.children {
            subtrees(c, out);
        }
    }
    let at = |s: Span| {
        set.sources
            .get(s.file)
            .map(|f| format!("{}:{}:{}", f.name, s.line, s.col))
            .unwrap_or_default()
    };
    let mut links = Vec::new();
    let mut first_span = None;
    let mut cur = main;
    let mut visited = HashSet::new();
    while visited.insert(cur) {
        let Some(t) = idx.trees.get(cur) else { break };
        let mut subs = Vec::new();
        subtrees(&t.root, &mut subs);
        // The target whose copies weigh most in this tree.
        let mut by_target: HashMap<&str, (u64, &NodeDef)> = HashMap::new();
        for s in subs {
            if let Some(target) = s.attr("ID").map(|a| a.value.as_str()) {
                by_target.entry(target).or_insert((0, s)).0 += 1;
            }
        }
        let Some((target, (times, node))) = by_target.into_iter().max_by_key(|(t, (k, _))| {
            (
                counts.get(t).copied().unwrap_or(0).saturating_mul(*k),
                std::cmp::Reverse(*t),
            )
        }) else {
            break;
        };
        if first_span.is_none() {
            first_span = Some(node.span);
        }
        links.push(format!(
            "`{cur}` runs `{target}` ×{times} ({})",
            at(node.span)
        ));
        cur = target;
    }
    let span = first_span.unwrap_or_else(|| file_start(set));
    let shown = 12;
    let mut chain = links
        .iter()
        .take(shown)
        .cloned()
        .collect::<Vec<_>>()
        .join(", ");
    if links.len() > shown {
        chain.push_str(&format!(", … ({} more)", links.len() - shown));
    }
    let total_text = if total == u64::MAX {
        "more than 18446744073709551615".to_string()
    } else {
        total.to_string()
    };
    diags.push(
        Diagnostic::at(
            span,
            format!(
                "the main tree `{main}` expands to {total_text} nodes through its SubTrees,                  more than the limit of {max_nodes}"
            ),
            "the expansion starts here",
        )
        .with_help(format!(
            "every SubTree is a copy of its tree: {chain}; share less, or raise the limit              (--max-nodes, TreeBuilder::max_nodes) if the tree is meant to be this large"
        )),
    );
}

/// Validates and lays out the main tree.
pub(crate) fn build_layout(
    registry: &Registry,
    set: &TreeSet,
    main_override: Option<&str>,
    resources: &Resources,
    max_nodes: u64,
) -> Result<Layout, Diagnostics> {
    let main = validate_with(registry, set, main_override, Some(resources), max_nodes)?;
    let idx = index(set);
    let mut b = LayoutBuilder {
        registry,
        idx: &idx,
        resources,
        layout: Layout {
            slots: Vec::new(),
            infos: Vec::new(),
            scopes: Vec::new(),
            declarations: Vec::new(),
            literals: Vec::new(),
            main: main.clone(),
        },
        diags: Vec::new(),
    };
    if let Some(tree) = idx.trees.get(main.as_str()) {
        let path = format!("{}/{}", main, component(&tree.root, 0, &HashMap::new()));
        b.node(&tree.root, path, None, ScopeId::ROOT);
    }
    if !b.diags.is_empty() {
        return Err(Diagnostics {
            items: b.diags,
            sources: set.sources.clone(),
        });
    }
    Ok(b.layout)
}

/// How many siblings carry each name (one pass over the children, so that building a node
/// with many children stays linear).
fn name_counts(siblings: &[NodeDef]) -> HashMap<&str, usize> {
    let mut counts: HashMap<&str, usize> = HashMap::new();
    for s in siblings {
        if let Some(n) = &s.name {
            *counts.entry(n.as_str()).or_insert(0) += 1;
        }
    }
    counts
}

/// A node's path component: its name when unique among its siblings (`counts`, from
/// [`name_counts`]), else `Type[index]` (or `name[index]` for a repeated name).
fn component(def: &NodeDef, index: usize, counts: &HashMap<&str, usize>) -> String {
    match &def.name {
        Some(n) => {
            if counts.get(n.as_str()).copied().unwrap_or(0) > 1 {
                format!("{n}[{index}]")
            } else {
                n.clone()
            }
        }
        None => format!("{}[{index}]", def.type_name),
    }
}

/// Numeric literals keep their type (BehaviorTree.CPP 4.10 stores SubTree literals as
/// int/double so scripts can do arithmetic).
fn literal_value(s: &str, ty: Option<&str>) -> Value {
    match ty {
        Some("int" | "unsigned") => parse_int(s).map(Value::Int).unwrap_or(Value::str(s)),
        Some("double" | "float") => parse_double(s).map(Value::Double).unwrap_or(Value::str(s)),
        Some("bool") => crate::port::parse_bool(s)
            .map(Value::Bool)
            .unwrap_or(Value::str(s)),
        Some("string") => Value::str(s),
        _ => {
            let t = s.trim();
            let numeric = !t.is_empty()
                && t.chars()
                    .all(|c| c.is_ascii_digit() || "+-.eExX".contains(c) || c.is_ascii_hexdigit())
                && t.chars().any(|c| c.is_ascii_digit());
            if numeric {
                if let Ok(i) = parse_int(t) {
                    return Value::Int(i);
                }
                if let Ok(d) = t.parse::<f64>() {
                    return Value::Double(d);
                }
            }
            Value::str(s)
        }
    }
}

struct LayoutBuilder<'a> {
    registry: &'a Registry,
    idx: &'a Index<'a>,
    resources: &'a Resources,
    layout: Layout,
    diags: Vec<Diagnostic>,
}

impl LayoutBuilder<'_> {
    fn node(&mut self, def: &NodeDef, path: String, parent: Option<u32>, scope: ScopeId) -> u64 {
        let uid = self.layout.slots.len() as u32;
        let Some(m) = self.registry.get(&def.type_name) else {
            return 0; // validated before; unreachable in practice
        };
        self.layout.slots.push(Slot {
            behavior: Behavior::SubTree,
            status: crate::status::Status::Idle,
            uid,
            scope,
            hooked: false,
            children: Box::new([]),
            size: 1,
            ports: Box::new([]),
            conditions: conditions_of(def),
            reload: crate::reload::ReloadKeys::default(),
        });
        self.layout.infos.push(NodeInfo {
            uid,
            path: path.clone(),
            type_name: def.type_name.clone(),
            name: def.display_name().to_string(),
            parent,
            children: Vec::new(),
            kind: m.kind,
            span: def.span,
            def_hash: 0,
        });
        let mut h = DefaultHasher::new();
        def.type_name.hash(&mut h);
        def.name.hash(&mut h);
        let mut attrs: Vec<_> = def
            .attributes
            .iter()
            .map(|a| (a.name.as_str(), a.value.as_str()))
            .collect();
        attrs.sort_unstable();
        attrs.hash(&mut h);
        let reload = {
            let hash_of = |f: &dyn Fn(&mut DefaultHasher)| {
                let mut k = DefaultHasher::new();
                def.type_name.hash(&mut k);
                f(&mut k);
                k.finish()
            };
            crate::reload::ReloadKeys {
                named: hash_of(&|k| def.name.hash(k)),
                kind: hash_of(&|k| {
                    if m.kind == NodeKind::SubTree {
                        def.attr("ID").map(|a| a.value.as_str()).hash(k);
                    }
                }),
                shallow: hash_of(&|k| {
                    attrs
                        .iter()
                        .filter(|(n, _)| *n != "name")
                        .for_each(|a| a.hash(k))
                }),
            }
        };

        let mut child_uids = Vec::new();
        if m.kind == NodeKind::SubTree {
            let child_scope = self.subtree_scope(def, &path, scope);
            let target = def.attr("ID").map(|a| a.value.as_str()).unwrap_or("");
            if let Some(t) = self.idx.trees.get(target) {
                child_uids.push(self.layout.slots.len() as u32);
                let cpath = format!("{path}/{}", component(&t.root, 0, &HashMap::new()));
                let ch = self.node(&t.root, cpath, Some(uid), child_scope);
                ch.hash(&mut h);
            }
        } else {
            let counts = name_counts(&def.children);
            for (i, c) in def.children.iter().enumerate() {
                child_uids.push(self.layout.slots.len() as u32);
                let cpath = format!("{path}/{}", component(c, i, &counts));
                let ch = self.node(c, cpath, Some(uid), scope);
                ch.hash(&mut h);
            }
        }
        let hash = h.finish();

        let ports: Vec<PortBinding> = m
            .ports
            .iter()
            .map(|spec| {
                let written = def.attr(&spec.name).map(|a| (a.value.as_str(), a.span));
                let raw = written
                    .map(|(v, _)| v.to_string())
                    .or_else(|| spec.default.as_ref().map(|d| d.to_string()));
                let span = written.map(|(_, s)| s).unwrap_or(def.span);
                let source = match raw {
                    None => PortSource::Missing,
                    Some(v) => match blackboard_key(&spec.name, &v) {
                        Some(k) => {
                            self.layout.declarations.push((
                                scope,
                                k.to_string(),
                                spec.ty.clone(),
                                span,
                            ));
                            PortSource::Entry(k.to_string())
                        }
                        None => match spec.ty.parse(&v) {
                            Ok(val) => PortSource::Literal(val),
                            Err(e) => {
                                self.diags.push(Diagnostic::at(
                                    span,
                                    format!("port `{}`: {e}", spec.name),
                                    "bad value",
                                ));
                                PortSource::Missing
                            }
                        },
                    },
                };
                PortBinding {
                    spec: spec.clone(),
                    source,
                }
            })
            .collect();
        let behavior = {
            let cfg = NodeConfig {
                def,
                resources: self.resources,
                path: &path,
            };
            match (m.build)(&cfg) {
                Ok(b) => b,
                Err(e) => {
                    self.diags.push(Diagnostic::at(
                        def.span,
                        format!("cannot build `{}`: {e}", def.type_name),
                        "here",
                    ));
                    Behavior::SubTree
                }
            }
        };
        let size = self.layout.slots.len() as u32 - uid;
        let slot = &mut self.layout.slots[uid as usize];
        slot.behavior = behavior;
        slot.children = child_uids.iter().map(|c| c - uid).collect();
        slot.size = size;
        slot.ports = ports.into();
        slot.reload = reload;
        let info = &mut self.layout.infos[uid as usize];
        info.children = child_uids;
        info.def_hash = hash;
        hash
    }

    fn subtree_scope(&mut self, def: &NodeDef, path: &str, parent: ScopeId) -> ScopeId {
        let id = ScopeId(self.layout.scopes.len() as u32 + 1);
        let autoremap = def
            .attr("_autoremap")
            .is_some_and(|a| crate::port::parse_bool(&a.value).unwrap_or(false));
        let mut spec = ScopeSpec {
            path: path.to_string(),
            parent: Some(parent),
            remap: HashMap::new(),
            autoremap,
        };
        let target = def.attr("ID").map(|a| a.value.as_str()).unwrap_or("");
        let model = self.idx.models.get(target);
        let model_type = |name: &str| {
            model
                .and_then(|m| m.ports.iter().find(|p| p.name == name))
                .and_then(|p| p.type_name.as_deref())
        };
        for a in &def.attributes {
            if RESERVED_ATTRIBUTES.contains(&a.name.as_str()) {
                continue;
            }
            match blackboard_key(&a.name, &a.value) {
                Some(k) => {
                    spec.remap.insert(a.name.clone(), k.to_string());
                }
                None => self.layout.literals.push((
                    id,
                    a.name.clone(),
                    literal_value(&a.value, model_type(&a.name)),
                )),
            }
        }
        // With _autoremap the model's defaults are not used: the keys map to the caller's.
        if let Some(m) = model.filter(|_| !autoremap) {
            for p in &m.ports {
                if def.attr(&p.name).is_some() {
                    continue;
                }
                let Some(d) = &p.default else { continue };
                match blackboard_key(&p.name, d) {
                    Some(k) => {
                        spec.remap.insert(p.name.clone(), k.to_string());
                    }
                    None => self.layout.literals.push((
                        id,
                        p.name.clone(),
                        literal_value(d, p.type_name.as_deref()),
                    )),
                }
            }
        }
        self.layout.scopes.push(spec);
        id
    }
}

/// Parses a node's `_skipIf`-style attributes (validated before, so errors cannot occur).
fn conditions_of(def: &NodeDef) -> Option<Box<Conditions>> {
    let mut c = Conditions::default();
    let mut any = false;
    for (i, name) in PRE_CONDITIONS.iter().enumerate() {
        if let Some(script) = def.attr(name).and_then(|a| Script::parse(&a.value).ok()) {
            c.pre[i] = Some(script);
            any = true;
        }
    }
    for (i, name) in POST_CONDITIONS.iter().enumerate() {
        if let Some(script) = def.attr(name).and_then(|a| Script::parse(&a.value).ok()) {
            c.post[i] = Some(script);
            any = true;
        }
    }
    any.then(|| Box::new(c))
}

/// A script syntax error located inside the attribute value that holds the script.
pub(crate) fn script_error_at(a: &Attribute, e: &ScriptError) -> Diagnostic {
    let offset = e.offset.min(a.value.len());
    let before = a.value.get(..offset).unwrap_or("");
    let lines = before.matches('\n').count() as u32;
    let col = match before.rfind('\n') {
        Some(nl) => before[nl + 1..].chars().count() as u32 + 1,
        None => a.value_span.col + before.chars().count() as u32,
    };
    let start = (a.value_span.start as usize + offset).min(a.value_span.end as usize);
    let end = (start + e.len.max(1)).min(a.value_span.end.max(a.value_span.start + 1) as usize);
    let span = Span {
        file: a.value_span.file,
        start: start as u32,
        end: end as u32,
        line: a.value_span.line + lines,
        col,
    };
    Diagnostic::at(
        span,
        format!("bad script in `{}`: {}", a.name, e.message),
        "here",
    )
    .with_help("scripts use BehaviorTree.CPP's syntax: `x := 1; x > 0 && y == 'text'`")
}

/// Whether a port takes a script (its syntax is checked at load time).
pub(crate) const SCRIPT_TYPE: &str = "script";

/// Script-valued ports are read and parsed when the tree is built, as BT.CPP's script nodes
/// do in their constructors (`loadExecutor`): a missing script, a `{key}` that holds nothing
/// yet, or one that holds a bad script fails the load.
fn check_script_ports(layout: &Layout, bb: &Blackboard) -> Vec<Diagnostic> {
    let mut diags = Vec::new();
    for (slot, info) in layout.slots.iter().zip(&layout.infos) {
        for p in slot
            .ports
            .iter()
            .filter(|p| p.spec.ty.name() == SCRIPT_TYPE)
        {
            let problem = match &p.source {
                PortSource::Literal(_) => None,
                PortSource::Missing => Some(format!(
                    "Missing port [{}] in {}: the script is not set",
                    p.spec.name, info.type_name
                )),
                PortSource::Entry(key) => match bb.get(slot.scope, key) {
                    None => Some(format!(
                        "Missing port [{}] in {}: blackboard entry `{key}` holds no script when \
                         the tree is built",
                        p.spec.name, info.type_name
                    )),
                    Some(v) => Script::parse(&v.to_literal()).err().map(|e| {
                        format!(
                            "bad script in `{}` (from blackboard entry `{key}`): {}",
                            p.spec.name, e.message
                        )
                    }),
                },
            };
            if let Some(message) = problem {
                diags.push(Diagnostic::at(info.span, message, "here"));
            }
        }
    }
    diags
}

/// Installs a layout's scopes, literals and entry declarations on `bb`; type conflicts are
/// reported with the span of the port that declared the entry.
pub(crate) fn install(layout: &Layout, bb: &mut Blackboard) -> Result<(), Vec<Diagnostic>> {
    bb.install_scopes(&layout.scopes);
    let mut diags = Vec::new();
    for (scope, key, value) in &layout.literals {
        bb.set_local(*scope, key, value.clone(), WriteStamp::default());
    }
    for (scope, key, ty, span) in &layout.declarations {
        if let Err(e) = bb.declare(*scope, key, ty) {
            diags.push(
                Diagnostic::at(*span, e.to_string(), "declared here")
                    .with_help("ports sharing an entry must agree on its type"),
            );
        }
    }
    diags.extend(check_script_ports(layout, bb));
    if diags.is_empty() { Ok(()) } else { Err(diags) }
}

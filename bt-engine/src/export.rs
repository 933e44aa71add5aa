//! What `hoi-bt nodes` prints: the registry as text, as a `<TreeNodesModel>` Groot2 can
//! import, as a JSON Schema for the hoi-bt/1 YAML form, and as the Markdown node reference.

use std::fmt::Write as _;

use serde_json::{Map, Value as Json, json};

use crate::def::{ModelDef, NodeKind, PortModelDef, Span};
use crate::port::{PortSpec, RESERVED_ATTRIBUTES};
use crate::registry::{ChildRule, NodeManifest, Registry};

/// BehaviorTree.CPP 4.10's built-in node names: Groot2 knows them, so the
/// `<TreeNodesModel>` leaves them out (as `writeTreeNodesModelXML(factory, false)` does).
pub const BTCPP_BUILTINS: &[&str] = &[
    "AlwaysFailure",
    "AlwaysSuccess",
    "AsyncFallback",
    "AsyncSequence",
    "Delay",
    "EntryUpdated",
    "Fallback",
    "ForceFailure",
    "ForceSuccess",
    "IfThenElse",
    "Inverter",
    "KeepRunningUntilFailure",
    "LoopBool",
    "LoopDouble",
    "LoopInt",
    "LoopString",
    "Parallel",
    "ParallelAll",
    "Precondition",
    "ReactiveFallback",
    "ReactiveSequence",
    "Repeat",
    "RetryUntilSuccessful",
    "RunOnce",
    "Script",
    "ScriptCondition",
    "Sequence",
    "SequenceWithMemory",
    "SetBlackboard",
    "SkipUnlessUpdated",
    "Sleep",
    "SubTree",
    "Switch2",
    "Switch3",
    "Switch4",
    "Switch5",
    "Switch6",
    "Timeout",
    "TryCatch",
    "UnsetBlackboard",
    "WaitValueUpdate",
    "WasEntryUpdated",
    "WhileDoElse",
];

fn kind_word(kind: NodeKind) -> &'static str {
    match kind {
        NodeKind::Action => "action",
        NodeKind::Condition => "condition",
        NodeKind::Control => "control",
        NodeKind::Decorator => "decorator",
        NodeKind::SubTree => "subtree",
    }
}

/// A port's description with its unit, as editors show it.
fn port_help(p: &PortSpec) -> String {
    match (&p.unit, p.description.is_empty()) {
        (Some(u), true) => format!("[{u}]"),
        (Some(u), false) => format!("{} [{u}]", p.description),
        (None, _) => p.description.to_string(),
    }
}

/// The model entry of one manifest.
pub fn model_of(m: &NodeManifest) -> ModelDef {
    ModelDef {
        kind: m.kind,
        id: m.type_name.clone(),
        ports: m
            .ports
            .iter()
            .map(|p| PortModelDef {
                name: p.name.to_string(),
                direction: p.direction,
                type_name: Some(p.ty.name().to_string()),
                default: p.default.as_ref().map(|d| d.to_string()),
                description: Some(port_help(p)).filter(|d| !d.is_empty()),
                span: Span::default(),
            })
            .collect(),
        span: Span::default(),
    }
}

/// The registry as a BehaviorTree.CPP v4 file holding one `<TreeNodesModel>`: every node
/// except BehaviorTree.CPP's own built-ins unless `include_btcpp_builtins`. Our XML loader
/// reads it back ([`crate::format::xml::parse`]); Groot2 imports it.
pub fn tree_nodes_model(registry: &Registry, include_btcpp_builtins: bool) -> String {
    let models: Vec<ModelDef> = registry
        .manifests()
        .filter(|m| m.kind != NodeKind::SubTree)
        .filter(|m| include_btcpp_builtins || !BTCPP_BUILTINS.contains(&m.type_name.as_str()))
        .map(model_of)
        .collect();
    let mut out = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<root BTCPP_format=\"4\">\n  <TreeNodesModel>\n",
    );
    crate::format::xml::write_models(&mut out, &models, 4);
    out.push_str("  </TreeNodesModel>\n</root>\n");
    out
}

fn children_text(rule: ChildRule) -> String {
    match rule {
        ChildRule::None => "leaf".into(),
        other => other.describe(),
    }
}

/// The registry as plain text: one line per node, then one per port.
pub fn text(registry: &Registry) -> String {
    let mut out = String::new();
    for m in registry.manifests() {
        let _ = writeln!(
            out,
            "{} ({}, {}){}",
            m.type_name,
            kind_word(m.kind),
            children_text(m.children),
            if m.description.is_empty() {
                String::new()
            } else {
                format!(" — {}", m.description)
            }
        );
        for p in &m.ports {
            let mut line = format!("    {} {} {}", p.name, p.direction.as_str(), p.ty.name());
            if p.required {
                line.push_str(" required");
            }
            if let Some(d) = &p.default {
                let _ = write!(line, " default={d}");
            }
            if let Some(u) = &p.unit {
                let _ = write!(line, " unit={u}");
            }
            if !p.description.is_empty() {
                let _ = write!(line, " — {}", p.description);
            }
            out.push_str(&line);
            out.push('\n');
        }
    }
    out
}

fn md_cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

/// The Markdown node reference (`docs/nodes.md`).
pub fn markdown(registry: &Registry) -> String {
    let mut out = String::from(
        "# Node reference\n\n\
         Generated by `hoi-bt nodes --format markdown`; do not edit by hand (a test checks \
         that this file is current).\n\n\
         Every node also takes the attributes `name`, `_skipIf`, `_successIf`, `_failureIf`, \
         `_while`, `_onSuccess`, `_onFailure`, `_onHalted` and `_post`.\n\n\
         | node | kind | children |\n|---|---|---|\n",
    );
    for m in registry.manifests() {
        let _ = writeln!(
            out,
            "| [`{0}`](#{1}) | {2} | {3} |",
            m.type_name,
            m.type_name.to_lowercase(),
            kind_word(m.kind),
            children_text(m.children)
        );
    }
    for m in registry.manifests() {
        let _ = write!(
            out,
            "\n## {}\n\n{} · {}\n",
            m.type_name,
            kind_word(m.kind),
            children_text(m.children)
        );
        if !m.description.is_empty() {
            let _ = write!(out, "\n{}\n", m.description);
        }
        if m.ports.is_empty() {
            continue;
        }
        out.push_str(
            "\n| port | direction | type | default | unit | description |\n|---|---|---|---|---|---|\n",
        );
        for p in &m.ports {
            let default = match (&p.default, p.required) {
                (Some(d), _) => format!("`{}`", md_cell(d)),
                (None, true) => "required".into(),
                (None, false) => "—".into(),
            };
            let _ = writeln!(
                out,
                "| `{}` | {} | `{}` | {} | {} | {} |",
                p.name,
                p.direction.as_str(),
                p.ty.name(),
                default,
                p.unit.as_deref().unwrap_or("—"),
                md_cell(&p.description)
            );
        }
    }
    out
}

fn scalar_schema(description: Option<String>) -> Json {
    let mut s = json!({ "type": ["string", "number", "boolean"] });
    if let Some(d) = description.filter(|d| !d.is_empty()) {
        s["description"] = Json::String(d);
    }
    s
}

fn body_schema(m: &NodeManifest) -> Json {
    let mut props = Map::new();
    props.insert(
        "name".into(),
        json!({ "type": "string", "description": "Instance name (shown in paths and traces)" }),
    );
    for r in RESERVED_ATTRIBUTES {
        if r.starts_with('_') && !r.starts_with("__") && *r != "_uid" && *r != "_fullpath" {
            props.insert((*r).into(), scalar_schema(None));
        }
    }
    let mut required = Vec::new();
    for p in &m.ports {
        let mut s = scalar_schema(Some(format!(
            "{} ({}, {})",
            port_help(p),
            p.direction.as_str(),
            p.ty.name()
        )));
        if let Some(d) = &p.default {
            s["default"] = Json::String(d.to_string());
        }
        props.insert(p.name.to_string(), s);
        if p.required && p.default.is_none() {
            required.push(Json::String(p.name.to_string()));
        }
    }
    if m.kind == NodeKind::SubTree {
        props.insert(
            "ID".into(),
            json!({ "type": "string", "description": "The tree to run" }),
        );
        required.push(Json::String("ID".into()));
    }
    let (min, max) = match m.children {
        ChildRule::None => (None, Some(0)),
        ChildRule::Exactly(k) => (Some(k), Some(k)),
        ChildRule::AtLeast(k) => (Some(k), None),
        ChildRule::Between(a, b) => (Some(a), Some(b)),
    };
    if max != Some(0) {
        let mut c = json!({ "type": "array", "items": { "$ref": "#/$defs/node" } });
        if let Some(k) = min {
            c["minItems"] = json!(k);
        }
        if let Some(k) = max {
            c["maxItems"] = json!(k);
        }
        props.insert("children".into(), c);
        if min.is_some_and(|k| k > 0) {
            required.push(Json::String("children".into()));
        }
    }
    let mut s = json!({
        "type": "object",
        "properties": Json::Object(props),
    });
    if m.kind == NodeKind::SubTree {
        // Every other key remaps a port of the called tree or sets a literal.
        s["additionalProperties"] = scalar_schema(None);
    } else {
        s["additionalProperties"] = Json::Bool(false);
    }
    if !required.is_empty() {
        s["required"] = Json::Array(required);
    }
    if !m.description.is_empty() {
        s["description"] = Json::String(m.description.clone());
    }
    let empty_ok = m.ports.iter().all(|p| !p.required || p.default.is_some())
        && min.is_none_or(|k| k == 0)
        && m.kind != NodeKind::SubTree;
    if empty_ok {
        json!({ "anyOf": [s, { "type": "null" }] })
    } else {
        s
    }
}

/// A JSON Schema (draft 2020-12) for the hoi-bt/1 YAML form over this registry: node
/// types, their ports and children rules. Editors use it to complete and check trees.
pub fn json_schema(registry: &Registry) -> Json {
    let mut node_props = Map::new();
    let mut bare = Vec::new();
    let mut defs = Map::new();
    for m in registry.manifests() {
        let key = format!("node_{}", m.type_name);
        node_props.insert(
            m.type_name.clone(),
            json!({ "$ref": format!("#/$defs/{key}") }),
        );
        defs.insert(key, body_schema(m));
        let bare_ok = m.children == ChildRule::None
            && m.kind != NodeKind::SubTree
            && m.ports.iter().all(|p| !p.required || p.default.is_some());
        if bare_ok {
            bare.push(Json::String(m.type_name.clone()));
        }
    }
    defs.insert(
        "node".into(),
        json!({
            "description": "A node: `Type: body`, or the bare name of a leaf without required ports",
            "anyOf": [
                { "enum": bare },
                {
                    "type": "object",
                    "minProperties": 1,
                    "maxProperties": 1,
                    "properties": Json::Object(node_props),
                    "additionalProperties": false
                }
            ]
        }),
    );
    defs.insert(
        "port_model".into(),
        json!({
            "type": "object",
            "properties": {
                "name": { "type": "string" },
                "direction": { "enum": ["input", "output", "inout"] },
                "type": { "type": "string" },
                "default": { "type": ["string", "number", "boolean"] },
                "description": { "type": "string" }
            },
            "required": ["name"],
            "additionalProperties": false
        }),
    );
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "hoi-bt/1 behavior tree",
        "description": "The YAML form of a hoi-bt tree file (DESIGN.md §3)",
        "type": "object",
        "properties": {
            "format": { "const": crate::format::yaml::FORMAT_NAME },
            "main_tree": { "type": "string", "description": "The tree that runs (main_tree_to_execute)" },
            "include": {
                "description": "Tree files to load too, relative to this file (.xml or .yaml)",
                "anyOf": [
                    { "type": "string" },
                    { "type": "array", "items": { "type": "string" } }
                ]
            },
            "trees": {
                "type": "object",
                "description": "Tree ID → its root node",
                "additionalProperties": { "$ref": "#/$defs/node" }
            },
            "models": {
                "type": "object",
                "description": "Node type or tree ID → its model (<TreeNodesModel>)",
                "additionalProperties": {
                    "anyOf": [
                        { "type": "null" },
                        {
                            "type": "object",
                            "properties": {
                                "kind": { "enum": ["Action", "Condition", "Control", "Decorator", "SubTree"] },
                                "ports": { "type": "array", "items": { "$ref": "#/$defs/port_model" } }
                            },
                            "additionalProperties": false
                        }
                    ]
                }
            }
        },
        "additionalProperties": false,
        "$defs": Json::Object(defs)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tree_nodes_model_reads_back_through_our_loader() {
        let r = Registry::with_builtins();
        let text = tree_nodes_model(&r, true);
        let mut sm = crate::def::SourceMap::new();
        let f = sm.add_text("nodes.xml", None, text.as_str());
        let def = crate::format::xml::parse(&text, f, &sm).unwrap();
        let expected: Vec<ModelDef> = r
            .manifests()
            .filter(|m| m.kind != NodeKind::SubTree)
            .map(model_of)
            .collect();
        assert_eq!(def.models, expected);
        // Without BT.CPP's built-ins only our own test nodes remain.
        let text = tree_nodes_model(&r, false);
        assert!(text.contains("<Action ID=\"TestAction\">"));
        assert!(!text.contains("ID=\"Sequence\""));
    }

    #[test]
    fn text_and_markdown_list_every_node() {
        let r = Registry::with_builtins();
        let t = text(&r);
        let md = markdown(&r);
        for name in r.names() {
            assert!(t.contains(name) && md.contains(&format!("## {name}")));
        }
        assert!(t.contains("id input string required"), "{t}");
    }
}

//! What BehaviorTree.CPP knows about a built tree, derived from a bt-engine [`Tree`]: the
//! uids, the SubTree instances (`Tree::subtrees`) with their names and nodes, and the XML of
//! `WriteTreeToXML(tree, true, true)`.
//!
//! bt-engine lays nodes out in pre-order, a SubTree's nodes right after its `SubTree` node;
//! BehaviorTree.CPP numbers nodes in the same order (creation order, a SubTree built when its
//! `SubTree` node is), but from 1 where bt-engine's uids (array indices) start at 0. So the
//! protocol uid is the engine uid + 1; [`TreeModel::build`] checks the order node by node.

use std::fmt::Write as _;

use bt_engine::def::NodeKind;
use bt_engine::export::model_of;
use bt_engine::registry::blackboard_key;
use bt_engine::{NodeDef, PortDirection, Tree};

use crate::Groot2Error;

/// One SubTree instance (BehaviorTree.CPP's `Tree::Subtree`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SubtreeInstance {
    /// The tree's ID (`<BehaviorTree ID>`).
    pub tree_id: String,
    /// The instance name: empty for the main tree, else the caller's instance name, `/`, and
    /// the SubTree node's `name` (or `ID::uid` when it has none).
    pub instance_name: String,
    /// The engine path of the SubTree node (the blackboard scope's path); empty for the main
    /// tree.
    pub scope_path: String,
    /// Its nodes' protocol uids, in creation order (its own `SubTree` nodes included, the
    /// nodes inside them not).
    pub uids: Vec<u16>,
}

impl SubtreeInstance {
    /// The name the blackboard is requested by: the instance name, or the tree ID for the
    /// main tree (`Groot2Publisher`'s rule).
    pub fn blackboard_name(&self) -> &str {
        if self.instance_name.is_empty() {
            &self.tree_id
        } else {
            &self.instance_name
        }
    }
}

/// The protocol's view of one tree.
#[derive(Debug, Clone)]
pub struct TreeModel {
    /// SubTree instances in creation order (the main tree first).
    pub subtrees: Vec<SubtreeInstance>,
    /// `WriteTreeToXML(tree, true, true)`.
    pub xml: String,
    /// The number of nodes.
    pub node_count: usize,
}

/// The protocol uid of an engine uid.
pub fn protocol_uid(engine_uid: u32) -> Option<u16> {
    u16::try_from(engine_uid + 1).ok()
}

/// The engine uid of a protocol uid.
pub fn engine_uid(protocol_uid: u16) -> Option<u32> {
    u32::from(protocol_uid).checked_sub(1)
}

const PRE_CONDITIONS: [&str; 4] = ["_failureIf", "_successIf", "_skipIf", "_while"];
const POST_CONDITIONS: [&str; 4] = ["_onHalted", "_onFailure", "_onSuccess", "_post"];

/// BehaviorTree.CPP's `IsAllowedPortName`: a letter first, not `name`/`ID`.
fn is_allowed_port_name(name: &str) -> bool {
    name.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) && name != "name" && name != "ID"
}

struct Walker<'a> {
    tree: &'a Tree,
    next: u32,
    subtrees: Vec<SubtreeInstance>,
    /// One `<BehaviorTree>` element per instance, in instance order.
    bodies: Vec<String>,
}

impl TreeModel {
    /// Derives the model of `tree`.
    pub fn build(tree: &Tree) -> Result<TreeModel, Groot2Error> {
        let set = tree.definition();
        let main = tree.main_tree();
        let def = set
            .tree(main)
            .ok_or_else(|| Groot2Error::Model(format!("the main tree `{main}` is not defined")))?;
        if tree.nodes().len() > usize::from(u16::MAX) {
            return Err(Groot2Error::Model(format!(
                "{} nodes: the protocol's uids are 16-bit",
                tree.nodes().len()
            )));
        }
        let mut w = Walker {
            tree,
            next: 0,
            subtrees: Vec::new(),
            bodies: Vec::new(),
        };
        w.instance(main, String::new(), String::new(), &def.root)?;
        if w.next as usize != tree.nodes().len() {
            return Err(Groot2Error::Model(format!(
                "the definition has {} nodes, the built tree {}",
                w.next,
                tree.nodes().len()
            )));
        }
        let mut xml = String::from("<root BTCPP_format=\"4\">\n");
        for (inst, body) in w.subtrees.iter().zip(&w.bodies) {
            let _ = writeln!(
                xml,
                "    <BehaviorTree ID=\"{}\" _fullpath=\"{}\">",
                esc(&inst.tree_id),
                esc(&inst.instance_name)
            );
            xml.push_str(body);
            xml.push_str("    </BehaviorTree>\n");
        }
        write_models(&mut xml, tree);
        xml.push_str("</root>\n");
        Ok(TreeModel {
            subtrees: w.subtrees,
            xml,
            node_count: tree.nodes().len(),
        })
    }

    /// The instance whose blackboard is requested as `name`.
    pub fn subtree_by_blackboard_name(&self, name: &str) -> Option<&SubtreeInstance> {
        self.subtrees.iter().find(|s| s.blackboard_name() == name)
    }
}

impl Walker<'_> {
    /// Walks one SubTree instance (recursively creating the ones it calls).
    fn instance(
        &mut self,
        tree_id: &str,
        instance_name: String,
        scope_path: String,
        root: &NodeDef,
    ) -> Result<(), Groot2Error> {
        let index = self.subtrees.len();
        self.subtrees.push(SubtreeInstance {
            tree_id: tree_id.to_string(),
            instance_name,
            scope_path,
            uids: Vec::new(),
        });
        self.bodies.push(String::new());
        let mut body = String::new();
        self.node(root, index, 2, &mut body)?;
        self.bodies[index] = body;
        Ok(())
    }

    fn node(
        &mut self,
        def: &NodeDef,
        instance: usize,
        depth: usize,
        out: &mut String,
    ) -> Result<(), Groot2Error> {
        let engine_uid = self.next;
        self.next += 1;
        let info = self.tree.nodes().get(engine_uid as usize).ok_or_else(|| {
            Groot2Error::Model(format!("node {engine_uid} is missing from the built tree"))
        })?;
        if info.type_name != def.type_name {
            return Err(Groot2Error::Model(format!(
                "node {engine_uid}: the built tree has `{}` where the definition has `{}` \
                 (the engine's numbering is not BehaviorTree.CPP's)",
                info.type_name, def.type_name
            )));
        }
        let uid = protocol_uid(engine_uid)
            .ok_or_else(|| Groot2Error::Model("more than 65535 nodes".to_string()))?;
        self.subtrees[instance].uids.push(uid);
        let indent = " ".repeat(4 * depth);
        let mut attrs: Vec<(String, String)> = Vec::new();
        let is_subtree = info.kind == NodeKind::SubTree;
        if is_subtree {
            let id = def.attr("ID").map(|a| a.value.clone()).unwrap_or_default();
            let parent = &self.subtrees[instance].instance_name;
            let prefix = if parent.is_empty() {
                String::new()
            } else {
                format!("{parent}/")
            };
            // BehaviorTree.CPP names the instance by `name` (else `ID::uid`), and the SubTree
            // node's own path gets `::uid` whenever its instance name equals its type ID.
            let path = match &def.name {
                Some(n) => format!("{prefix}{n}"),
                None => format!("{prefix}{id}::{uid}"),
            };
            let node_path = match &def.name {
                Some(n) if *n != id => path.clone(),
                _ => format!("{prefix}{id}::{uid}"),
            };
            attrs.push(("ID".into(), id.clone()));
            attrs.push(("_fullpath".into(), node_path));
            attrs.push(("_uid".into(), uid.to_string()));
            for a in &def.attributes {
                if is_allowed_port_name(&a.name) {
                    attrs.push((a.name.clone(), a.value.clone()));
                }
            }
            push_conditions(&mut attrs, def);
            let _ = writeln!(out, "{indent}<SubTree{}/>", attr_text(&attrs));
            let target = self
                .tree
                .definition()
                .tree(&id)
                .ok_or_else(|| Groot2Error::Model(format!("SubTree `{id}` is not defined")))?;
            return self.instance(&id, path, info.path.clone(), &target.root);
        }
        attrs.push(("name".into(), def.display_name().to_string()));
        attrs.push(("_uid".into(), uid.to_string()));
        if let Some(m) = self.tree.registry().get(&def.type_name) {
            for p in &m.ports {
                let written = def.attr(&p.name).map(|a| a.value.clone());
                let value = written.or_else(|| {
                    let d = p.default.as_ref()?.to_string();
                    // Defaults fill inputs, and outputs only when they name an entry.
                    let usable = p.direction != PortDirection::Output
                        || blackboard_key(&p.name, &d).is_some();
                    usable.then_some(d)
                });
                if let Some(v) = value {
                    attrs.push((p.name.to_string(), v));
                }
            }
        }
        push_conditions(&mut attrs, def);
        if def.children.is_empty() {
            let _ = writeln!(out, "{indent}<{}{}/>", def.type_name, attr_text(&attrs));
        } else {
            let _ = writeln!(out, "{indent}<{}{}>", def.type_name, attr_text(&attrs));
            for c in &def.children {
                self.node(c, instance, depth + 1, out)?;
            }
            let _ = writeln!(out, "{indent}</{}>", def.type_name);
        }
        Ok(())
    }
}

fn push_conditions(attrs: &mut Vec<(String, String)>, def: &NodeDef) {
    for name in PRE_CONDITIONS.iter().chain(POST_CONDITIONS.iter()) {
        if let Some(a) = def.attr(name) {
            attrs.push((a.name.clone(), a.value.clone()));
        }
    }
}

fn attr_text(attrs: &[(String, String)]) -> String {
    let mut s = String::new();
    for (k, v) in attrs {
        let _ = write!(s, " {k}=\"{}\"", esc(v));
    }
    s
}

/// `<TreeNodesModel>`: every registered node type, built-ins included, sorted by ID
/// (BehaviorTree.CPP's `addTreeToXML` with `add_builtin_models`).
fn write_models(xml: &mut String, tree: &Tree) {
    let mut manifests: Vec<_> = tree.registry().manifests().collect();
    manifests.sort_by(|a, b| a.type_name.cmp(&b.type_name));
    xml.push_str("    <TreeNodesModel>\n");
    for m in manifests {
        let model = model_of(m);
        let kind = model.kind.as_str();
        if model.ports.is_empty() {
            let _ = writeln!(xml, "        <{kind} ID=\"{}\"/>", esc(&model.id));
            continue;
        }
        let _ = writeln!(xml, "        <{kind} ID=\"{}\">", esc(&model.id));
        for p in &model.ports {
            let tag = match p.direction {
                PortDirection::Input => "input_port",
                PortDirection::Output => "output_port",
                PortDirection::InOut => "inout_port",
            };
            let mut attrs = vec![("name".to_string(), p.name.clone())];
            if let Some(t) = &p.type_name {
                attrs.push(("type".into(), t.clone()));
            }
            if let Some(d) = &p.default {
                attrs.push(("default".into(), d.clone()));
            }
            match &p.description {
                Some(text) => {
                    let _ = writeln!(
                        xml,
                        "            <{tag}{}>{}</{tag}>",
                        attr_text(&attrs),
                        esc_text(text)
                    );
                }
                None => {
                    let _ = writeln!(xml, "            <{tag}{}/>", attr_text(&attrs));
                }
            }
        }
        let _ = writeln!(xml, "        </{kind}>");
    }
    xml.push_str("    </TreeNodesModel>\n");
}

fn esc(s: &str) -> String {
    esc_text(s).replace('"', "&quot;")
}

fn esc_text(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
pub(crate) mod tests {
    use std::sync::Arc;

    use bt_engine::{Registry, Tree, format};

    use super::*;

    /// A main tree calling one SubTree twice (also the client's test tree).
    pub(crate) const XML: &str = r#"<root BTCPP_format="4" main_tree_to_execute="MainTree">
      <BehaviorTree ID="MainTree">
        <Sequence name="main">
          <Script code="counter := 5567"/>
          <SubTree ID="Grasp" name="grasp" target="{target}"/>
          <Fallback>
            <SubTree ID="Grasp"/>
            <AlwaysSuccess name="done" _skipIf="counter == 0"/>
          </Fallback>
        </Sequence>
      </BehaviorTree>
      <BehaviorTree ID="Grasp">
        <Sequence>
          <Sleep msec="10"/>
          <AlwaysSuccess/>
        </Sequence>
      </BehaviorTree>
    </root>"#;

    fn tree() -> Tree {
        let set = format::load_text("main.xml", None, XML).unwrap();
        Tree::builder(Arc::new(Registry::with_builtins()))
            .build(set)
            .unwrap()
    }

    #[test]
    fn uids_follow_btcpp_creation_order_and_subtrees_are_listed_in_order() {
        let t = tree();
        let m = TreeModel::build(&t).unwrap();
        let names: Vec<&str> = m
            .subtrees
            .iter()
            .map(|s| s.instance_name.as_str())
            .collect();
        // The second Grasp has no name: `ID::uid` of its SubTree node (uid 8).
        assert_eq!(names, ["", "grasp", "Grasp::8"]);
        assert_eq!(m.subtrees[0].blackboard_name(), "MainTree");
        assert_eq!(m.subtrees[0].uids, [1, 2, 3, 7, 8, 12]);
        assert_eq!(m.subtrees[1].uids, [4, 5, 6]);
        assert_eq!(m.subtrees[2].uids, [9, 10, 11]);
        // The engine agrees: uid 3 (engine 2) is the named SubTree.
        assert_eq!(t.nodes()[2].type_name, "SubTree");
        assert_eq!(m.subtrees[1].scope_path, t.nodes()[2].path);
    }

    #[test]
    fn the_xml_has_uids_fullpaths_ports_and_every_model() {
        let m = TreeModel::build(&tree()).unwrap();
        let x = &m.xml;
        assert!(
            x.starts_with(
                "<root BTCPP_format=\"4\">\n    <BehaviorTree ID=\"MainTree\" _fullpath=\"\">\n"
            ),
            "{x}"
        );
        assert!(
            x.contains(r#"<BehaviorTree ID="Grasp" _fullpath="grasp">"#),
            "{x}"
        );
        assert!(
            x.contains(r#"<BehaviorTree ID="Grasp" _fullpath="Grasp::8">"#),
            "{x}"
        );
        assert!(
            x.contains(r#"<SubTree ID="Grasp" _fullpath="grasp" _uid="3" target="{target}"/>"#),
            "{x}"
        );
        assert!(x.contains(r#"<Sequence name="main" _uid="1">"#), "{x}");
        assert!(
            x.contains(r#"<Script name="Script" _uid="2" code="counter := 5567"/>"#),
            "{x}"
        );
        assert!(
            x.contains(r#"<AlwaysSuccess name="done" _uid="12" _skipIf="counter == 0"/>"#),
            "{x}"
        );
        assert!(
            x.contains(r#"<Sleep name="Sleep" _uid="5" msec="10"/>"#),
            "{x}"
        );
        // Every node appears once with its uid.
        for uid in 1..=m.node_count {
            assert_eq!(
                x.matches(&format!(" _uid=\"{uid}\"")).count(),
                1,
                "uid {uid}"
            );
        }
        // The models: built-ins included, sorted by ID.
        let models = &x[x.find("<TreeNodesModel>").unwrap()..];
        for id in [
            "AlwaysSuccess",
            "Sequence",
            "Fallback",
            "Sleep",
            "Script",
            "SubTree",
        ] {
            assert!(models.contains(&format!(" ID=\"{id}\"")), "{id}: {models}");
        }
        assert!(models.find("\"AlwaysFailure\"") < models.find("\"Sequence\""));
        assert!(models.contains("<input_port name=\"msec\""), "{models}");
        assert!(x.ends_with("    </TreeNodesModel>\n</root>\n"));
        assert!(
            x.contains(r#"<SubTree ID="Grasp" _fullpath="Grasp::8" _uid="8"/>"#),
            "{x}"
        );
        assert_eq!(x.matches("<BehaviorTree ").count(), 3);
    }

    #[test]
    fn protocol_uids_are_engine_uids_plus_one() {
        assert_eq!(protocol_uid(0), Some(1));
        assert_eq!(engine_uid(1), Some(0));
        assert_eq!(engine_uid(0), None);
        assert_eq!(protocol_uid(65_535), None);
    }
}

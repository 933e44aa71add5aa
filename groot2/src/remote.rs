//! A tree watched over the protocol: [`RemoteTree::parse`] reads a publisher's FULLTREE XML
//! (one `<BehaviorTree _fullpath>` per SubTree instance, `_uid` on every node, a
//! `<TreeNodesModel>`) into the engine's [`NodeInfo`] list, SubTree instances grafted under
//! their `SubTree` nodes, so the inspector draws it as it draws a local tree;
//! [`RemoteTree::apply_statuses`] folds STATUS records into per-node state and reports what
//! changed; [`RemoteTree::snapshot`] is the inspector's [`TreeSnapshot`].
//!
//! What the XML does not say is reported, not guessed silently: a node type without a model
//! gets its kind from hoi-bt's built-ins or from its child count and is listed in
//! [`RemoteTree::unmodelled`]; a node without `_uid` never gets a status.

use std::collections::HashMap;
use std::time::Duration;

use bt_engine::def::{NodeKind, Span};
use bt_engine::event::{EntrySnapshot, NodeStats};
use bt_engine::{NodeInfo, Registry, Status, TreeSnapshot, Value};
use roxmltree::{Document, Node};

use crate::Groot2Error;

/// The tree of a remote publisher and the state its STATUS replies gave it.
#[derive(Debug, Clone)]
pub struct RemoteTree {
    /// The main tree's ID (the root blackboard's name, `MainTree` in BehaviorTree.CPP's demos).
    pub main_tree: String,
    /// The nodes, pre-order, SubTree instances under their SubTree nodes.
    pub nodes: Vec<NodeInfo>,
    /// Per-node state, by index.
    pub stats: Vec<NodeStats>,
    /// Each node's protocol uid (`_uid`), by index.
    pub uids: Vec<Option<u16>>,
    /// The blackboard names a BLACKBOARD request can ask for: the main tree's ID, then every
    /// SubTree instance's name.
    pub blackboards: Vec<String>,
    /// Node types the XML's `<TreeNodesModel>` does not describe (their kind was inferred).
    pub unmodelled: Vec<String>,
    /// Nodes the XML gives no `_uid` (they never get a status).
    pub without_uid: usize,
    /// STATUS records whose uid no node has, over all replies.
    pub unknown_uids: u64,
    /// STATUS replies applied.
    pub polls: u64,
    by_uid: HashMap<u16, u32>,
}

/// One status change between two STATUS replies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StatusChange {
    /// The node's index in [`RemoteTree::nodes`].
    pub index: u32,
    /// The status before.
    pub prev: Status,
    /// The status now.
    pub status: Status,
}

/// A STATUS byte as a status and, for `10 + X`, the status the node had before going idle.
pub fn decode_status(code: u8) -> Option<(Status, Option<Status>)> {
    let plain = |c: u8| match c {
        0 => Some(Status::Idle),
        1 => Some(Status::Running),
        2 => Some(Status::Success),
        3 => Some(Status::Failure),
        4 => Some(Status::Skipped),
        _ => None,
    };
    match code {
        0..=4 => plain(code).map(|s| (s, None)),
        11..=14 => plain(code - 10).map(|was| (Status::Idle, Some(was))),
        _ => None,
    }
}

/// A `<BehaviorTree>` element of the XML: one SubTree instance.
struct Instance<'a, 'input> {
    id: String,
    fullpath: String,
    root: Option<Node<'a, 'input>>,
    used: bool,
}

struct Reader<'a, 'input> {
    instances: Vec<Instance<'a, 'input>>,
    models: HashMap<String, NodeKind>,
    builtins: Registry,
    tree: RemoteTree,
}

fn elements<'a, 'input>(n: Node<'a, 'input>) -> impl Iterator<Item = Node<'a, 'input>> {
    n.children().filter(Node::is_element)
}

impl RemoteTree {
    /// Reads a FULLTREE XML.
    pub fn parse(xml: &str) -> Result<RemoteTree, Groot2Error> {
        let doc = Document::parse(xml).map_err(|e| Groot2Error::TreeXml(e.to_string()))?;
        let root = doc.root_element();
        if root.tag_name().name() != "root" {
            return Err(Groot2Error::TreeXml(format!(
                "the document element is <{}>, not <root>",
                root.tag_name().name()
            )));
        }
        let mut instances = Vec::new();
        let mut models = HashMap::new();
        for el in elements(root) {
            match el.tag_name().name() {
                "BehaviorTree" => instances.push(Instance {
                    id: el.attribute("ID").unwrap_or_default().to_string(),
                    fullpath: el.attribute("_fullpath").unwrap_or_default().to_string(),
                    root: elements(el).next(),
                    used: false,
                }),
                "TreeNodesModel" => {
                    for m in elements(el) {
                        if let (Some(kind), Some(id)) = (
                            NodeKind::from_element(m.tag_name().name()),
                            m.attribute("ID"),
                        ) {
                            models.insert(id.to_string(), kind);
                        }
                    }
                }
                _ => {}
            }
        }
        // The main tree: the instance with the empty path (BehaviorTree.CPP writes it first).
        let main = instances
            .iter()
            .position(|i| i.fullpath.is_empty())
            .or(if instances.is_empty() { None } else { Some(0) })
            .ok_or_else(|| Groot2Error::TreeXml("no <BehaviorTree> element".to_string()))?;
        let main_id = instances[main].id.clone();
        let mut blackboards = vec![main_id.clone()];
        blackboards.extend(
            instances
                .iter()
                .filter(|i| !i.fullpath.is_empty())
                .map(|i| i.fullpath.clone()),
        );
        let mut r = Reader {
            instances,
            models,
            builtins: Registry::with_builtins(),
            tree: RemoteTree {
                main_tree: main_id.clone(),
                nodes: Vec::new(),
                stats: Vec::new(),
                uids: Vec::new(),
                blackboards,
                unmodelled: Vec::new(),
                without_uid: 0,
                unknown_uids: 0,
                polls: 0,
                by_uid: HashMap::new(),
            },
        };
        r.instances[main].used = true;
        let root_node = r.instances[main]
            .root
            .ok_or_else(|| Groot2Error::TreeXml(format!("the tree `{main_id}` is empty")))?;
        r.node(root_node, None, &main_id, 0)?;
        r.tree.stats = vec![NodeStats::default(); r.tree.nodes.len()];
        r.tree.unmodelled.sort();
        r.tree.unmodelled.dedup();
        Ok(r.tree)
    }

    /// Folds one STATUS reply in; the changes it made, in node order.
    pub fn apply_statuses(&mut self, records: &[(u16, u8)]) -> Vec<StatusChange> {
        self.polls += 1;
        let mut changes = Vec::new();
        for &(uid, code) in records {
            let (Some(&index), Some((status, was))) = (self.by_uid.get(&uid), decode_status(code))
            else {
                self.unknown_uids += 1;
                continue;
            };
            let Some(stats) = self.stats.get_mut(index as usize) else {
                continue;
            };
            if let Some(was) = was {
                stats.last_status = was;
            }
            if stats.status != status {
                changes.push(StatusChange {
                    index,
                    prev: stats.status,
                    status,
                });
                stats.status = status;
                stats.changed_at = self.polls;
                if status != Status::Idle {
                    stats.last_status = status;
                }
            }
        }
        changes.sort_by_key(|c| c.index);
        changes
    }

    /// The inspector's snapshot: the structure, the statuses, `blackboard` (see
    /// [`RemoteTree::entries`]); the poll count stands in for the tick.
    pub fn snapshot(&self, elapsed: Duration, blackboard: Vec<EntrySnapshot>) -> TreeSnapshot {
        TreeSnapshot {
            tick: self.polls,
            time: elapsed,
            nodes: self.nodes.clone(),
            stats: self.stats.clone(),
            blackboard,
        }
    }

    /// A BLACKBOARD reply (`{name: {key: value}}`) as snapshot entries, scoped by instance name
    /// (the root blackboard's scope is empty).
    pub fn entries(&self, reply: &serde_json::Value) -> Vec<EntrySnapshot> {
        let mut out = Vec::new();
        let Some(map) = reply.as_object() else {
            return out;
        };
        for (name, entries) in map {
            let scope = if *name == self.main_tree || name == "ROOT" {
                String::new()
            } else {
                name.clone()
            };
            let Some(entries) = entries.as_object() else {
                continue;
            };
            for (key, value) in entries {
                let value = Value::from_json(value);
                out.push(EntrySnapshot {
                    scope: scope.clone(),
                    key: key.clone(),
                    type_name: value.type_name().to_string(),
                    value: Some(value),
                    writer: None,
                    tick: 0,
                });
            }
        }
        out.sort_by(|a, b| (&a.scope, &a.key).cmp(&(&b.scope, &b.key)));
        out.dedup_by(|a, b| a.scope == b.scope && a.key == b.key);
        out
    }
}

impl<'a, 'input> Reader<'a, 'input> {
    fn kind(&mut self, type_name: &str, el: Node<'_, '_>) -> NodeKind {
        if let Some(k) = self.models.get(type_name) {
            return *k;
        }
        if type_name == "SubTree" {
            return NodeKind::SubTree;
        }
        self.tree.unmodelled.push(type_name.to_string());
        if let Some(m) = self.builtins.get(type_name) {
            return m.kind;
        }
        match elements(el).count() {
            0 => NodeKind::Action,
            1 => NodeKind::Decorator,
            _ => NodeKind::Control,
        }
    }

    fn node(
        &mut self,
        el: Node<'a, 'input>,
        parent: Option<u32>,
        parent_path: &str,
        depth: usize,
    ) -> Result<(), Groot2Error> {
        if depth > 512 {
            return Err(Groot2Error::TreeXml(
                "the tree is nested deeper than 512 levels".to_string(),
            ));
        }
        let tag = el.tag_name().name();
        // BehaviorTree.CPP 3's generic tags (`<Action ID="…">`) name the type in `ID`.
        let type_name = match (NodeKind::from_element(tag), el.attribute("ID")) {
            (Some(k), Some(id)) if k != NodeKind::SubTree => id.to_string(),
            _ => tag.to_string(),
        };
        let kind = self.kind(&type_name, el);
        // A SubTree is shown by its instance name: BehaviorTree.CPP writes it in `_fullpath`.
        let instance = (kind == NodeKind::SubTree)
            .then(|| el.attribute("_fullpath"))
            .flatten()
            .and_then(|p| p.rsplit('/').next())
            .filter(|n| !n.is_empty());
        let name = el
            .attribute("name")
            .filter(|n| !n.is_empty())
            .or(instance)
            .or(el.attribute("ID").filter(|_| kind == NodeKind::SubTree))
            .unwrap_or(&type_name)
            .to_string();
        let index = u32::try_from(self.tree.nodes.len())
            .map_err(|_| Groot2Error::TreeXml("too many nodes".to_string()))?;
        let path = format!("{parent_path}/{name}");
        let uid = el.attribute("_uid").and_then(|u| u.parse::<u16>().ok());
        match uid {
            Some(uid) => {
                self.tree.by_uid.insert(uid, index);
            }
            None => self.tree.without_uid += 1,
        }
        self.tree.uids.push(uid);
        if let Some(p) = parent
            && let Some(info) = self.tree.nodes.get_mut(p as usize)
        {
            info.children.push(index);
        }
        self.tree.nodes.push(NodeInfo {
            uid: index,
            path: path.clone(),
            type_name,
            name,
            parent,
            children: Vec::new(),
            kind,
            span: Span::default(),
            def_hash: 0,
        });
        if kind == NodeKind::SubTree {
            if let Some(root) = self.instance_of(el) {
                self.node(root, Some(index), &path, depth + 1)?;
            }
            return Ok(());
        }
        for child in elements(el) {
            self.node(child, Some(index), &path, depth + 1)?;
        }
        Ok(())
    }

    /// The `<BehaviorTree>` instance a `<SubTree>` element stands for: the one with its
    /// `_fullpath` (BehaviorTree.CPP appends `::uid` to a SubTree node's path when its name is
    /// its ID, not to the instance's), else the next unused one of its ID.
    fn instance_of(&mut self, el: Node<'_, '_>) -> Option<Node<'a, 'input>> {
        let id = el.attribute("ID").unwrap_or_default();
        let path = el.attribute("_fullpath").unwrap_or_default();
        let stripped = path.rsplit_once("::").map_or(path, |(p, _)| p);
        let unused = |i: &Instance<'_, '_>| !i.used && i.id == id;
        let at = self
            .instances
            .iter()
            .position(|i| unused(i) && !path.is_empty() && i.fullpath == path)
            .or_else(|| {
                self.instances
                    .iter()
                    .position(|i| unused(i) && !stripped.is_empty() && i.fullpath == stripped)
            })
            .or_else(|| self.instances.iter().position(unused))?;
        self.instances[at].used = true;
        self.instances[at].root
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use bt_engine::{Registry, Tree, format};

    use super::*;
    use crate::model::TreeModel;

    fn tree() -> Tree {
        let set = format::load_text("main.xml", None, crate::model::tests::XML).unwrap();
        Tree::builder(Arc::new(Registry::with_builtins()))
            .build(set)
            .unwrap()
    }

    /// The server's own XML read back gives the engine's structure: same types, names,
    /// parents, in the same pre-order.
    #[test]
    fn the_servers_xml_reads_back_as_the_engine_tree() {
        let t = tree();
        let xml = TreeModel::build(&t).unwrap().xml;
        let r = RemoteTree::parse(&xml).unwrap();
        assert_eq!(r.nodes.len(), t.nodes().len());
        for (a, b) in r.nodes.iter().zip(t.nodes()) {
            assert_eq!(
                (&a.type_name, a.parent, a.kind, &a.children),
                (&b.type_name, b.parent, b.kind, &b.children),
                "{}",
                b.path
            );
            if a.kind != NodeKind::SubTree {
                assert_eq!(a.name, b.name, "{}", b.path);
            }
        }
        // SubTrees by their instance names.
        assert_eq!(r.nodes[2].name, "grasp");
        assert_eq!(r.nodes[7].name, "Grasp::8");
        assert_eq!(r.main_tree, "MainTree");
        assert_eq!(r.blackboards, ["MainTree", "grasp", "Grasp::8"]);
        assert!(r.unmodelled.is_empty(), "{:?}", r.unmodelled);
        assert_eq!(r.without_uid, 0);
    }

    /// The reference's STATUS fixture over its 10-node tree (MainTree 1–3 and 7–10, Grasp 4–6).
    #[test]
    fn statuses_fold_in_with_idle_from_x() {
        let xml = r#"<root BTCPP_format="4">
          <BehaviorTree ID="MainTree" _fullpath="">
            <Sequence name="main" _uid="1">
              <Script name="s" _uid="2" code="x := 1"/>
              <SubTree ID="Grasp" _fullpath="grasp" _uid="3"/>
              <Sequence name="rest" _uid="7">
                <Sequence name="inner" _uid="8">
                  <AlwaysSuccess name="a" _uid="9"/>
                  <MyAction name="b" _uid="10"/>
                </Sequence>
              </Sequence>
            </Sequence>
          </BehaviorTree>
          <BehaviorTree ID="Grasp" _fullpath="grasp">
            <Sequence name="g" _uid="4">
              <AlwaysSuccess name="g1" _uid="5"/>
              <AlwaysSuccess name="g2" _uid="6"/>
            </Sequence>
          </BehaviorTree>
          <TreeNodesModel><Action ID="MyAction"/></TreeNodesModel>
        </root>"#;
        let mut r = RemoteTree::parse(xml).unwrap();
        let names: Vec<&str> = r.nodes.iter().map(|n| n.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "main", "s", "grasp", "g", "g1", "g2", "rest", "inner", "a", "b"
            ]
        );
        assert_eq!(r.nodes[3].parent, Some(2));
        // Sequence etc. are not in this model: they are named as unmodelled, kinds from the
        // built-ins; MyAction has its model.
        assert!(r.unmodelled.contains(&"Sequence".to_string()));
        assert_eq!(r.nodes[9].kind, NodeKind::Action);
        let records = [
            (1, 1),
            (2, 2),
            (3, 2),
            (7, 1),
            (8, 1),
            (9, 2),
            (10, 1),
            (4, 12),
            (5, 12),
            (6, 12),
            (99, 1),
        ];
        let changes = r.apply_statuses(&records);
        assert_eq!(changes.len(), 7);
        assert_eq!(r.stats[0].status, Status::Running);
        assert_eq!(r.stats[3].status, Status::Idle);
        assert_eq!(r.stats[3].last_status, Status::Success);
        assert_eq!(r.unknown_uids, 1);
        // Nothing changed: no changes reported.
        assert!(r.apply_statuses(&records).is_empty());
        let changes = r.apply_statuses(&[(10, 2)]);
        assert_eq!(
            changes,
            [StatusChange {
                index: 9,
                prev: Status::Running,
                status: Status::Success
            }]
        );
    }

    #[test]
    fn blackboard_replies_become_scoped_entries() {
        let r = RemoteTree::parse(&TreeModel::build(&tree()).unwrap().xml).unwrap();
        let reply = serde_json::json!({
            "MainTree": {"counter": 5567, "target": "mug"},
            "grasp": {"target": "mug"},
            "Grasp::8": null
        });
        let e = r.entries(&reply);
        let keys: Vec<(&str, &str)> = e
            .iter()
            .map(|e| (e.scope.as_str(), e.key.as_str()))
            .collect();
        assert_eq!(keys, [("", "counter"), ("", "target"), ("grasp", "target")]);
        assert_eq!(e[0].value, Some(Value::Int(5567)));
    }

    #[test]
    fn bad_xml_is_an_error_not_a_panic() {
        for bad in [
            "",
            "<root>",
            "<tree/>",
            "<root/>",
            "<root><BehaviorTree ID=\"M\"/></root>",
        ] {
            assert!(RemoteTree::parse(bad).is_err(), "{bad}");
        }
        // A SubTree whose instance is missing is a leaf, not an error.
        let r = RemoteTree::parse(
            r#"<root><BehaviorTree ID="M"><SubTree ID="Gone" _uid="1"/></BehaviorTree></root>"#,
        )
        .unwrap();
        assert_eq!(r.nodes.len(), 1);
    }
}

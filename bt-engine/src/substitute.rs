//! Test substitution: replacing nodes of a tree by stand-ins before it is built, so a tree
//! that drives a robot can be tested without one (tree tests' `substitute:`).
//!
//! A rule's pattern is a node type (`DmpSkill`, globs allowed: `Gripper*`) or, when it
//! contains a `/`, a path pattern matched against the node's path in its tree definition
//! (`Main/**/Gripper*`; `*` within a segment, `**` across segments). The stand-in keeps the
//! node's `name`; a `TestAction`/`TestCondition` stand-in without an `id` counts under the
//! node's name, or its path when it has none. Children of a replaced node are dropped.

use crate::def::{NodeDef, TreeSet};
use crate::hooks::path_matches;

/// One substitution rule.
#[derive(Debug, Clone, PartialEq)]
pub struct Substitution {
    /// A node type (glob) or a path pattern (contains `/`).
    pub pattern: String,
    /// The stand-in: its type and attributes.
    pub replacement: NodeDef,
}

fn matches(rule: &Substitution, def: &NodeDef, path: &str) -> bool {
    if rule.pattern.contains('/') {
        path_matches(&rule.pattern, path)
    } else {
        path_matches(&rule.pattern, &def.type_name)
    }
}

fn component(def: &NodeDef, index: usize, siblings: &[NodeDef]) -> String {
    match &def.name {
        Some(n)
            if siblings
                .iter()
                .filter(|s| s.name.as_deref() == Some(n))
                .count()
                == 1 =>
        {
            n.clone()
        }
        Some(n) => format!("{n}[{index}]"),
        None => format!("{}[{index}]", def.type_name),
    }
}

fn walk(def: &mut NodeDef, path: &str, rules: &[Substitution], replaced: &mut usize) {
    if let Some(rule) = rules.iter().find(|r| matches(r, def, path)) {
        let mut stand_in = rule.replacement.clone();
        stand_in.name = def.name.clone();
        stand_in.span = def.span;
        let counts = matches!(stand_in.type_name.as_str(), "TestAction" | "TestCondition");
        if counts && stand_in.attr("id").is_none() {
            let id = def.name.clone().unwrap_or_else(|| path.to_string());
            stand_in = stand_in.with_attr("id", id);
        }
        *def = stand_in;
        *replaced += 1;
        return;
    }
    let siblings = def.children.clone();
    for (i, c) in def.children.iter_mut().enumerate() {
        let p = format!("{path}/{}", component(c, i, &siblings));
        walk(c, &p, rules, replaced);
    }
}

/// Applies `rules` to every tree of `set`; returns how many nodes were replaced.
pub fn substitute(set: &mut TreeSet, rules: &[Substitution]) -> usize {
    let mut replaced = 0;
    for doc in &mut set.docs {
        for tree in &mut doc.trees {
            let path = format!("{}/{}", tree.id, component(&tree.root, 0, &[]));
            walk(&mut tree.root, &path, rules, &mut replaced);
        }
    }
    replaced
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::format::load_text;

    #[test]
    fn types_and_paths_are_replaced_and_counters_use_the_name() {
        let mut set = load_text(
            "t.xml",
            None,
            r#"<root BTCPP_format="4"><BehaviorTree ID="Main"><Sequence>
                 <Inverter name="grip"><AlwaysFailure/></Inverter>
                 <Repeat num_cycles="2"><AlwaysSuccess/></Repeat>
               </Sequence></BehaviorTree></root>"#,
        )
        .unwrap();
        let rules = vec![
            Substitution {
                pattern: "Inverter".into(),
                replacement: NodeDef::new("TestAction").with_attr("running", "2"),
            },
            Substitution {
                pattern: "Main/**/Repeat[1]".into(),
                replacement: NodeDef::new("AlwaysSuccess"),
            },
        ];
        assert_eq!(substitute(&mut set, &rules), 2);
        let root = &set.docs[0].trees[0].root;
        assert_eq!(root.children[0].type_name, "TestAction");
        assert_eq!(root.children[0].attr("id").unwrap().value, "grip");
        assert!(root.children[0].children.is_empty());
        assert_eq!(root.children[1].type_name, "AlwaysSuccess");
    }
}

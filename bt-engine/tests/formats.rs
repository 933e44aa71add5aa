//! The two tree formats: demo.yaml equals demo.xml, random definitions survive
//! XML → YAML → XML and YAML → XML → YAML, and random input never panics a loader.

#![allow(clippy::unwrap_used)] // test helpers; clippy.toml allows it inside #[test] fns only

use std::path::Path;

use bt_engine::def::{
    Attribute, BehaviorTreeDef, IncludeDef, ModelDef, NodeDef, NodeKind, PortModelDef, SourceMap,
    Span, TreeDef,
};
use bt_engine::format::{self, Format};
use bt_engine::{PortDirection, Registry};
use proptest::prelude::*;

fn parse(format: Format, text: &str) -> TreeDef {
    let mut sm = SourceMap::new();
    let f = sm.add_text("t", None, text);
    match format.parse(text, f, &sm) {
        Ok(d) => d,
        Err(e) => panic!("{format:?} did not read back:\n{text}\n{e:?}"),
    }
}

#[test]
fn demo_yaml_is_demo_xml() {
    let xml = format::load_file(Path::new("../trees/demo.xml")).unwrap();
    let yaml = format::load_file(Path::new("../trees/demo.yaml")).unwrap();
    assert_eq!(xml.docs, yaml.docs);
    let r = Registry::with_builtins();
    assert_eq!(bt_engine::validate(&r, &yaml, None, None).unwrap(), "Main");
    // Converting either way gives the same definition again.
    let doc = &xml.docs[0];
    assert_eq!(&parse(Format::Yaml, &format::yaml::print(doc)), doc);
    assert_eq!(&parse(Format::Xml, &format::xml::print(doc)), doc);
}

/// Every YAML tree in `trees/` loads (tree-test files, `*.test.yaml`, are not trees); the ones
/// of built-in nodes only also validate here (the application's tests validate the rest with
/// the robot and perception nodes registered).
#[test]
fn every_yaml_tree_in_trees_loads() {
    let r = Registry::with_builtins();
    let mut validated = 0;
    for e in std::fs::read_dir("../trees").unwrap() {
        let p = e.unwrap().path();
        let is_test = p.to_string_lossy().ends_with(".test.yaml");
        if Format::from_path(&p) == Some(Format::Yaml) && !is_test {
            let set = format::load_file(&p).unwrap_or_else(|d| panic!("{}", d.to_plain()));
            if p.file_name().is_some_and(|n| n == "demo.yaml") {
                bt_engine::validate(&r, &set, None, None)
                    .unwrap_or_else(|d| panic!("{}", d.to_plain()));
                validated += 1;
            }
        }
    }
    assert_eq!(validated, 1, "trees/demo.yaml is missing");
}

// ---------------------------------------------------------------------------------------
// Random definitions

fn ident() -> impl Strategy<Value = String> {
    "[A-Za-z_][A-Za-z0-9_]{0,7}"
}

/// Text with the characters that need escaping in either format (no control characters
/// other than tab and newline: XML 1.0 cannot carry them).
fn text() -> impl Strategy<Value = String> {
    prop_oneof![
        "[a-z0-9 ]{0,6}",
        "[ -~]{0,12}",
        "[ -~\t\n\u{e9}\u{4e2d}\u{1f600}]{0,10}",
        Just("{key}".to_string()),
        Just("true".to_string()),
        Just("~".to_string()),
        Just("- x".to_string()),
        Just("a: b # c".to_string()),
    ]
}

fn attributes(subtree: bool) -> impl Strategy<Value = Vec<Attribute>> {
    proptest::collection::btree_map(ident(), text(), 0..4).prop_map(move |m| {
        m.into_iter()
            .filter(|(k, _)| {
                k != "name" && k != "children" && (subtree || k != "ID") && !k.starts_with("xml")
            })
            .map(|(name, value)| Attribute {
                name,
                value,
                span: Span::default(),
                value_span: Span::default(),
            })
            .collect()
    })
}

fn type_name() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => ident(),
        1 => Just("Action".to_string()),
        1 => Just("SubTree".to_string()),
        1 => "[A-Za-z][A-Za-z :.-]{0,6}",
    ]
}

fn leaf() -> impl Strategy<Value = NodeDef> {
    (type_name(), proptest::option::of(text()))
        .prop_flat_map(|(t, name)| {
            let subtree = t == "SubTree";
            (Just(t), Just(name), attributes(subtree))
        })
        .prop_map(|(type_name, name, attributes)| NodeDef {
            type_name,
            name,
            attributes,
            children: Vec::new(),
            span: Span::default(),
        })
}

fn node() -> impl Strategy<Value = NodeDef> {
    leaf().prop_recursive(4, 40, 5, |inner| {
        (leaf(), proptest::collection::vec(inner, 1..5)).prop_map(|(mut n, children)| {
            n.children = children;
            n
        })
    })
}

fn port() -> impl Strategy<Value = PortModelDef> {
    (
        ident(),
        prop_oneof![
            Just(PortDirection::Input),
            Just(PortDirection::Output),
            Just(PortDirection::InOut)
        ],
        proptest::option::of(ident()),
        proptest::option::of(text()),
        proptest::option::of(text()),
    )
        .prop_map(
            |(name, direction, type_name, default, description)| PortModelDef {
                name,
                direction,
                type_name,
                default,
                description,
                span: Span::default(),
            },
        )
}

fn kind() -> impl Strategy<Value = NodeKind> {
    prop_oneof![
        Just(NodeKind::Action),
        Just(NodeKind::Condition),
        Just(NodeKind::Control),
        Just(NodeKind::Decorator),
        Just(NodeKind::SubTree),
    ]
}

fn tree_def() -> impl Strategy<Value = TreeDef> {
    (
        proptest::option::of(text()),
        proptest::collection::vec(text(), 0..3),
        proptest::collection::btree_map(text(), node(), 0..4),
        proptest::collection::btree_map(
            ident(),
            (kind(), proptest::collection::vec(port(), 0..3)),
            0..3,
        ),
    )
        .prop_map(|(main_tree, includes, trees, models)| TreeDef {
            main_tree,
            format: None,
            includes: includes
                .into_iter()
                .map(|path| IncludeDef {
                    path,
                    span: Span::default(),
                })
                .collect(),
            trees: trees
                .into_iter()
                .map(|(id, root)| BehaviorTreeDef {
                    id,
                    root,
                    span: Span::default(),
                })
                .collect(),
            models: models
                .into_iter()
                .map(|(id, (kind, ports))| ModelDef {
                    kind,
                    id,
                    ports,
                    span: Span::default(),
                })
                .collect(),
            file: Default::default(),
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn xml_yaml_xml_round_trips(def in tree_def()) {
        let x1 = parse(Format::Xml, &format::xml::print(&def));
        prop_assert_eq!(&x1, &def);
        let y = parse(Format::Yaml, &format::yaml::print(&x1));
        prop_assert_eq!(&y, &def);
        let x2 = parse(Format::Xml, &format::xml::print(&y));
        prop_assert_eq!(&x2, &def);
    }

    #[test]
    fn yaml_xml_yaml_round_trips(def in tree_def()) {
        let y1 = parse(Format::Yaml, &format::yaml::print(&def));
        prop_assert_eq!(&y1, &def);
        let x = parse(Format::Xml, &format::xml::print(&y1));
        prop_assert_eq!(&x, &def);
        let y2 = parse(Format::Yaml, &format::yaml::print(&x));
        prop_assert_eq!(&y2, &def);
    }

    #[test]
    fn random_text_never_panics_a_loader(s in "\\PC{0,200}") {
        let mut sm = SourceMap::new();
        let f = sm.add_text("t", None, s.as_str());
        let _ = format::xml::parse(&s, f, &sm);
        let _ = format::yaml::parse(&s, f, &sm);
    }

    #[test]
    fn mutated_trees_never_panic_a_loader(
        def in tree_def(),
        cut in 0usize..2000,
        insert in "[\\PC\t\n]{0,8}",
    ) {
        for text in [format::xml::print(&def), format::yaml::print(&def)] {
            let mut at = cut.min(text.len());
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            let mutated = format!("{}{}{}", &text[..at], insert, &text[at..]);
            let mut sm = SourceMap::new();
            let f = sm.add_text("t", None, mutated.as_str());
            let _ = format::xml::parse(&mutated, f, &sm);
            let _ = format::yaml::parse(&mutated, f, &sm);
        }
    }
}

/// Every node's and attribute's line and column agree with its byte offset (the loaders
/// compute them incrementally or from the parser's marks).
#[test]
fn spans_agree_with_their_offsets() {
    fn check(n: &NodeDef, f: &bt_engine::def::SourceFile, count: &mut usize) {
        let spans =
            std::iter::once(n.span).chain(n.attributes.iter().flat_map(|a| [a.span, a.value_span]));
        for s in spans {
            assert_eq!(f.line_col(s.start as usize), (s.line, s.col), "{n:?}");
            *count += 1;
        }
        for c in &n.children {
            check(c, f, count);
        }
    }
    for name in [
        "../trees/demo.xml",
        "../trees/demo.yaml",
        "tests/data/diagnostics/bad_literal.yaml",
    ] {
        let set = format::load_file(Path::new(name)).unwrap();
        let mut count = 0;
        for (doc, t) in set.all_trees() {
            let f = set.sources.get(doc.file).unwrap();
            check(&t.root, f, &mut count);
        }
        assert!(count > 3, "{name}");
    }
    // Non-ASCII text before the nodes.
    let text =
        "# é ü —\ntrees:\n  Main:\n    Repeat: { num_cycles: \"ä\", children: [AlwaysSuccess] }\n";
    let set = format::load_text_as(Format::Yaml, "t.yaml", None, text).unwrap();
    let f = set.sources.get(set.docs[0].file).unwrap();
    let mut count = 0;
    check(&set.docs[0].trees[0].root, f, &mut count);
    let xml = "<!-- é ü — --><root>\n <BehaviorTree ID=\"ä\"><Repeat num_cycles=\"ö\">\n<AlwaysSuccess/></Repeat></BehaviorTree></root>";
    let set = format::load_text("t.xml", None, xml).unwrap();
    let f = set.sources.get(set.docs[0].file).unwrap();
    check(&set.docs[0].trees[0].root, f, &mut count);
}

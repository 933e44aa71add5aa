//! Every diagnostic class that exists today, each asserting file, line and column of its
//! first line (`file:line:column: message`) and, where a name is close, the "did you mean".
//! Later classes: unmeetable Parallel thresholds, child counts of IfThenElse/SwitchN and bad
//! scripts (in `code` and in a pre-condition attribute, pointing inside the value).

#![allow(clippy::unwrap_used)] // test helpers; clippy.toml allows it inside #[test] fns only

use std::path::Path;

use bt_engine::format;
use bt_engine::{Diagnostics, Registry};

/// Loads and validates a fixture; returns the diagnostics' headers and helps.
fn problems(name: &str) -> (Vec<String>, Vec<Option<String>>, Diagnostics) {
    let path = Path::new("tests/data/diagnostics").join(name);
    let registry = Registry::with_builtins();
    let diags = match format::load_file(&path) {
        Ok(set) => match bt_engine::validate(&registry, &set, None, None) {
            Ok(main) => panic!("{name} validated (main tree {main})"),
            Err(d) => d,
        },
        Err(d) => d,
    };
    let headers = diags.items.iter().map(|d| diags.header(d)).collect();
    let helps = diags.items.iter().map(|d| d.help.clone()).collect();
    (headers, helps, diags)
}

fn at(name: &str, line_col: &str, message: &str) -> String {
    format!("tests/data/diagnostics/{name}:{line_col}: {message}")
}

/// Asserts the single diagnostic of `name`; returns its help and the text its label
/// underlines (what miette's snippet marks).
fn assert_one(name: &str, line_col: &str, message: &str) -> Option<String> {
    let (headers, helps, diags) = problems(name);
    assert_eq!(headers, vec![at(name, line_col, message)]);
    let d = &diags.items[0];
    assert!(!d.label.is_empty(), "every diagnostic has a label");
    assert_eq!(diags.reports().len(), 1);
    helps[0].clone()
}

/// The source text under the first diagnostic's span.
fn underlined(name: &str) -> String {
    let (_, _, diags) = problems(name);
    let span = diags.items[0].span.unwrap();
    let file = diags.sources.get(span.file).unwrap();
    file.text[span.start as usize..span.end as usize].to_string()
}

#[test]
fn unknown_node_suggests_the_close_name() {
    let help = assert_one("unknown_node.xml", "4:7", "unknown node `Sequenc`");
    assert_eq!(help.as_deref(), Some("did you mean `Sequence`?"));
    assert_eq!(underlined("unknown_node.xml"), "<Sequenc");
}

#[test]
fn unknown_port_and_missing_required_port_are_both_reported() {
    let (headers, helps, _) = problems("unknown_port.xml");
    assert_eq!(
        headers,
        vec![
            at(
                "unknown_port.xml",
                "3:17",
                "unknown port `iid` on `TestAction`"
            ),
            at(
                "unknown_port.xml",
                "3:5",
                "`TestAction` is missing its required port `id`"
            ),
        ]
    );
    assert_eq!(helps[0].as_deref(), Some("did you mean `id`?"));
}

#[test]
fn missing_required_port() {
    assert_one(
        "missing_port.xml",
        "5:7",
        "`TestAction` is missing its required port `id`",
    );
}

#[test]
fn bad_literal_for_the_port_type() {
    assert_one(
        "bad_literal.xml",
        "3:25",
        "the value `three` of port `num_cycles` is not a valid `int`: `three` is not an integer",
    );
}

#[test]
fn undefined_subtree_suggests_the_close_tree() {
    let help = assert_one(
        "undefined_subtree.xml",
        "3:18",
        "SubTree `Grap` is not defined",
    );
    assert_eq!(help.as_deref(), Some("did you mean `Grasp`?"));
}

#[test]
fn recursive_subtree() {
    assert_one(
        "recursive_subtree.xml",
        "7:7",
        "recursive SubTree: A → B → A",
    );
}

#[test]
fn duplicate_tree_id() {
    assert_one(
        "duplicate_tree.xml",
        "5:3",
        "tree ID `Main` is defined twice (first at tests/data/diagnostics/duplicate_tree.xml:2:3)",
    );
}

#[test]
fn wrong_child_count() {
    assert_one(
        "child_count.xml",
        "3:5",
        "`Inverter` takes exactly 1 child, found 2",
    );
}

#[test]
fn missing_main_tree() {
    let help = assert_one(
        "missing_main.xml",
        "1:1",
        "the main tree `Mian` is not defined",
    );
    assert_eq!(help.as_deref(), Some("did you mean `Main`?"));
}

#[test]
fn wrong_root_element() {
    assert_one(
        "wrong_root.xml",
        "2:1",
        "the XML must have a root element called <root>, found <BehaviorTree>",
    );
}

#[test]
fn content_after_root() {
    let (headers, _, _) = problems("after_root.xml");
    assert_eq!(headers.len(), 1, "{headers:?}");
    assert!(
        headers[0].starts_with(&at("after_root.xml", "6:1", "malformed XML: ")),
        "{headers:?}"
    );
}

#[test]
fn malformed_xml_has_the_parser_position() {
    let (headers, _, _) = problems("malformed.xml");
    assert_eq!(headers.len(), 1, "{headers:?}");
    assert!(
        headers[0].starts_with(&at("malformed.xml", "5:3", "malformed XML: ")),
        "{headers:?}"
    );
}

#[test]
fn malformed_yaml_has_the_parser_position() {
    let (headers, _, _) = problems("malformed.yaml");
    assert_eq!(headers.len(), 1, "{headers:?}");
    assert!(
        headers[0].starts_with(&at("malformed.yaml", "6:8", "malformed YAML: ")),
        "{headers:?}"
    );
}

#[test]
fn unknown_node_in_yaml() {
    let help = assert_one("unknown_node.yaml", "7:11", "unknown node `Fallbak`");
    assert_eq!(help.as_deref(), Some("did you mean `Fallback`?"));
    assert_eq!(underlined("unknown_node.yaml"), "Fallbak");
}

#[test]
fn unknown_port_in_yaml() {
    let (headers, _, _) = problems("unknown_port.yaml");
    assert_eq!(
        headers[0],
        at(
            "unknown_port.yaml",
            "4:7",
            "unknown port `num_cycle` on `Repeat`"
        )
    );
}

#[test]
fn bad_literal_in_yaml_points_inside_the_quotes() {
    assert_one(
        "bad_literal.yaml",
        "3:28",
        "the value `three` of port `num_cycles` is not a valid `int`: `three` is not an integer",
    );
    assert_eq!(underlined("bad_literal.yaml"), "three");
}

#[test]
fn yaml_includes_xml_and_reports_in_the_included_file() {
    let (headers, _, _) = problems("mixed_include.yaml");
    assert_eq!(
        headers,
        vec!["tests/data/diagnostics/included.xml:3:5: unknown node `Sequenc`".to_string()]
    );
}

#[test]
fn unmeetable_parallel_threshold_points_at_the_value() {
    let help = assert_one(
        "parallel_threshold.xml",
        "3:30",
        "`Parallel` with 2 children can never succeed: success_count=3 needs 3",
    );
    assert_eq!(
        help.as_deref(),
        Some("use a success_count between -3 and 2")
    );
    assert_eq!(underlined("parallel_threshold.xml"), "3");
}

#[test]
fn wrong_child_count_of_if_then_else() {
    assert_one(
        "if_then_else_children.xml",
        "4:7",
        "`IfThenElse` takes 2 to 3 children, found 1",
    );
    assert_eq!(underlined("if_then_else_children.xml"), "<IfThenElse");
}

#[test]
fn wrong_child_count_of_switch_n() {
    assert_one(
        "switch_children.xml",
        "3:5",
        "`Switch2` takes exactly 3 children, found 2",
    );
}

#[test]
fn bad_script_in_code_points_at_the_offending_character() {
    assert_one(
        "bad_script.xml",
        "4:29",
        "bad script in `code`: Expected operand at position 8 (got '*')",
    );
    assert_eq!(underlined("bad_script.xml"), "*");
}

#[test]
fn bad_script_in_a_skip_if_attribute_points_inside_the_value() {
    assert_one(
        "bad_skip_if.xml",
        "4:36",
        "bad script in `_skipIf`: Expected operand at position 5 (got ')')",
    );
    assert_eq!(underlined("bad_skip_if.xml"), ")");
}

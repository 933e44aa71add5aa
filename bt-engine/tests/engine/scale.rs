//! Trees far larger than any hand-written one load, validate and build in time linear in
//! their size (no timing is asserted; the `siblings` bench measures it). Before, every
//! child's path component counted its name among all siblings, and a column was found by
//! scanning its line from the start: 200k siblings did not finish.

use std::sync::Arc;

use bt_engine::{Registry, Tree, format};

fn siblings(n: usize, name: impl Fn(usize) -> String, sep: &str) -> String {
    let mut xml =
        String::from(r#"<root BTCPP_format="4"><BehaviorTree ID="Main"><Sequence name="root">"#);
    for i in 0..n {
        xml.push_str(sep);
        xml.push_str(&format!(r#"<AlwaysSuccess name="{}"/>"#, name(i)));
    }
    xml.push_str("</Sequence></BehaviorTree></root>");
    xml
}

fn build(xml: &str) -> Tree {
    let set = format::load_text("big.xml", None, xml).unwrap();
    Tree::builder(Arc::new(Registry::with_builtins()))
        .build(set)
        .unwrap()
}

#[test]
fn a_tree_of_200k_named_siblings_builds() {
    let tree = build(&siblings(200_000, |i| format!("leaf_{i}"), "\n"));
    let snapshot = tree.snapshot();
    assert_eq!(snapshot.nodes.len(), 200_001);
    assert_eq!(snapshot.nodes[200_000].path, "Main/root/leaf_199999");
}

#[test]
fn a_one_line_tree_of_200k_siblings_with_repeated_non_ascii_names_builds() {
    // Every name twice (so paths carry indices), and multi-byte characters on one line.
    let tree = build(&siblings(200_000, |i| format!("bräu_{}", i / 2), ""));
    let snapshot = tree.snapshot();
    assert_eq!(snapshot.nodes.len(), 200_001);
    assert_eq!(snapshot.nodes[200_000].path, "Main/root/bräu_99999[199999]");
    let last = &snapshot.nodes[200_000].span;
    assert_eq!(last.line, 1);
    // `<root …><BehaviorTree …><Sequence …>` then 199,999 elements of 35 characters.
    let prefix = r#"<root BTCPP_format="4"><BehaviorTree ID="Main"><Sequence name="root">"#;
    let before: usize = prefix.chars().count()
        + (0..199_999)
            .map(|i| {
                format!(r#"<AlwaysSuccess name="bräu_{}"/>"#, i / 2)
                    .chars()
                    .count()
            })
            .sum::<usize>();
    assert_eq!(last.col as usize, before + 1);
}

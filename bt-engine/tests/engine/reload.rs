//! `Tree::replace`: unchanged running nodes keep running, changed ones are halted once.

use bt_engine::{Status, TickMode, format};

use crate::support::{builtin, counter, events};

fn doc(body: &str) -> String {
    format!(r#"<root BTCPP_format="4"><BehaviorTree ID="Main">{body}</BehaviorTree></root>"#)
}

#[test]
fn a_running_action_in_an_unchanged_subtree_keeps_running_across_a_swap() {
    let v1 = doc(r#"<Sequence>
             <TestAction id="pre"/>
             <Sequence name="arm"><TestAction id="a" running="4"/></Sequence>
           </Sequence>"#);
    let v2 = doc(r#"<Sequence>
             <TestAction id="pre"/>
             <Sequence name="arm"><TestAction id="a" running="4"/></Sequence>
             <TestAction id="added"/>
           </Sequence>"#);
    let (mut tree, _clock, log) = builtin(&v1);
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Running);
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Running);
    assert_eq!(counter(&tree, "a_ticks"), 2);

    tree.replace(format::load_text("v2.xml", None, &v2).unwrap())
        .unwrap();
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Running);
    assert_eq!(counter(&tree, "a_halts"), 0, "not halted");
    assert_eq!(counter(&tree, "a_starts"), 1, "not restarted");
    assert_eq!(counter(&tree, "a_ticks"), 3, "its counters continue");
    assert_eq!(
        counter(&tree, "pre_ticks"),
        1,
        "the done sibling is not re-run"
    );
    // running="4": RUNNING on ticks 1–4, SUCCESS on the 5th; then the added action runs.
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Running);
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Success);
    assert_eq!(counter(&tree, "added_ticks"), 1);
    let reloads = events(&log, "reload");
    assert_eq!(reloads.len(), 1);
    assert_eq!(reloads[0]["ok"], true);
    assert_eq!(
        events(&log, "tree").len(),
        2,
        "a new tree event follows the reload"
    );
}

#[test]
fn a_running_action_whose_definition_changed_is_halted_once_and_restarted() {
    let v1 = doc(r#"<Sequence><TestAction id="a" running="4"/></Sequence>"#);
    let v2 = doc(r#"<Sequence><TestAction id="a" running="1"/></Sequence>"#);
    let (mut tree, _clock, _log) = builtin(&v1);
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Running);
    tree.replace(format::load_text("v2.xml", None, &v2).unwrap())
        .unwrap();
    assert_eq!(
        counter(&tree, "a_halts"),
        0,
        "nothing happens before the tick boundary"
    );
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Running);
    assert_eq!(counter(&tree, "a_halts"), 1);
    assert_eq!(counter(&tree, "a_starts"), 2);
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Success);
    assert_eq!(counter(&tree, "a_halts"), 1, "halted exactly once");
}

#[test]
fn a_removed_running_action_is_halted_and_the_blackboard_is_kept() {
    let v1 = doc(r#"<Sequence><TestAction id="a" running="-1"/></Sequence>"#);
    let v2 = doc(r#"<TestCondition id="c" value="{flag}"/>"#);
    let (mut tree, _clock, _log) = builtin(&v1);
    tree.set_entry("flag", true.into()).unwrap();
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Running);
    tree.replace(format::load_text("v2.xml", None, &v2).unwrap())
        .unwrap();
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Success);
    assert_eq!(counter(&tree, "a_halts"), 1);
}

#[test]
fn an_invalid_replacement_leaves_the_running_tree_alone() {
    let v1 = doc(r#"<Sequence><TestAction id="a" running="-1"/></Sequence>"#);
    let (mut tree, _clock, _log) = builtin(&v1);
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Running);
    let bad = format::load_text("bad.xml", None, &doc("<Sequenc/>")).unwrap();
    let err = tree.replace(bad).unwrap_err();
    assert!(err.to_string().contains("unknown node `Sequenc`"));
    assert!(!tree.has_pending_replace());
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Running);
    assert_eq!(counter(&tree, "a_halts"), 0);
    assert_eq!(counter(&tree, "a_ticks"), 2);
}

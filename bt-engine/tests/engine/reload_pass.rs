//! A hot reload never re-runs nodes that already completed in the running ancestors'
//! current pass: every control resumes at the child the running path goes through, whatever
//! changed elsewhere. Each case runs a tree twice — once straight, once with a reload of an
//! edited copy in the middle — and requires the same statuses and the same node counters:
//! the edit changed nothing that had run.

use std::collections::BTreeMap;

use bt_engine::actions::TestCounters;
use bt_engine::{Status, TickMode, Tree, format};

use crate::support::{builtin, events};

fn doc(body: &str) -> String {
    format!(
        r#"<root BTCPP_format="4" main_tree_to_execute="Main"><BehaviorTree ID="Main">{body}</BehaviorTree><BehaviorTree ID="Sub"><Sequence name="sub_seq">{D1}{R}</Sequence></BehaviorTree></root>"#
    )
}

/// A completed sibling (succeeds at once), its failing twin, and the running leaf.
const D1: &str = r#"<TestAction name="d1" id="d1" running="0"/>"#;
const D2: &str = r#"<TestAction name="d2" id="d2" running="0"/>"#;
const F1: &str = r#"<TestAction name="d1" id="d1" running="0" result="FAILURE"/>"#;
const F2: &str = r#"<TestAction name="d2" id="d2" running="0" result="FAILURE"/>"#;
const R: &str = r#"<TestAction name="r" id="r" running="-1"/>"#;
const E: &str = r#"<TestAction name="e" id="e" running="0"/>"#;

fn counters(tree: &Tree) -> BTreeMap<String, i64> {
    tree.resources().get::<TestCounters>().unwrap().0.clone()
}

/// Ticks `before` times, reloads `edited` (when given), ticks `after` times; returns the
/// statuses and the final counters.
fn run(
    v1: &str,
    edited: Option<&str>,
    before: usize,
    after: usize,
) -> (
    Vec<Status>,
    BTreeMap<String, i64>,
    Tree,
    bt_engine::event::EventLog,
) {
    let (mut tree, _clock, log) = builtin(v1);
    let mut statuses = Vec::new();
    for _ in 0..before {
        statuses.push(tree.tick(TickMode::Once).unwrap());
    }
    if let Some(v2) = edited {
        tree.replace(format::load_text("v2.xml", None, v2).unwrap())
            .unwrap_or_else(|e| panic!("{e}\n{v2}"));
    }
    for _ in 0..after {
        statuses.push(tree.tick(TickMode::Once).unwrap());
    }
    let c = counters(&tree);
    (statuses, c, tree, log)
}

/// Edits that change nothing that runs; `neutral` is a node that does not change the
/// control's outcome where it is inserted (`None`: the control has a fixed child count).
fn edits(v1: &str, neutral: Option<&str>) -> Vec<(&'static str, String)> {
    let mut out = vec![
        (
            "rename a completed sibling",
            v1.replace(r#"name="d1""#, r#"name="d1_0""#),
        ),
        (
            "add a comment",
            v1.replace(
                r#"<root BTCPP_format="4" main_tree_to_execute="Main">"#,
                r#"<root BTCPP_format="4" main_tree_to_execute="Main"><!-- edited -->"#,
            ),
        ),
        (
            "edit an attribute of a completed sibling",
            v1.replace(r#"id="d1" running="0""#, r#"id="d1" running="00""#),
        ),
        (
            "rename the running control",
            v1.replace(r#"name="ctl""#, r#"name="ctl_0""#),
        ),
        (
            "rename the running leaf",
            v1.replace(r#"name="r""#, r#"name="r_0""#),
        ),
        (
            "rename a node in another tree",
            v1.replace(r#"name="sub_seq""#, r#"name="sub_seq_0""#),
        ),
    ];
    if let Some(n) = neutral {
        out.push((
            "add a sibling before",
            v1.replacen(
                r#"<TestAction name="d1""#,
                &format!(r#"<{n} name="added_before"/><TestAction name="d1""#),
                1,
            ),
        ));
        out.push((
            "add a sibling after",
            v1.replacen(R, &format!(r#"{R}<{n} name="added_after"/>"#), 1),
        ));
    }
    out.into_iter().filter(|(_, v)| v != v1).collect()
}

fn check(body: &str, neutral: Option<&str>, before: usize, after: usize) {
    let v1 = doc(body);
    let (base_statuses, base_counters, _, _) = run(&v1, None, before, after);
    assert!(
        base_counters.get("r_starts").is_some_and(|n| *n >= 1),
        "the case must reach the running leaf: {base_counters:?}\n{v1}"
    );
    for (what, v2) in edits(&v1, neutral) {
        let (statuses, counters, _, log) = run(&v1, Some(&v2), before, after);
        assert_eq!(statuses, base_statuses, "{what}: statuses\n{v2}");
        assert_eq!(counters, base_counters, "{what}: counters\n{v2}");
        let nodes = events(&log, "reload_nodes");
        assert_eq!(nodes.len(), 1, "{what}");
        assert!(
            nodes[0]["halted"].as_array().is_some_and(Vec::is_empty),
            "{what}: {}",
            nodes[0]
        );
    }
}

#[test]
fn sequence_resumes_at_its_running_child() {
    check(
        &format!(r#"<Sequence name="ctl">{D1}{D2}{R}</Sequence>"#),
        Some("AlwaysSuccess"),
        2,
        3,
    );
}

#[test]
fn async_sequence_resumes_at_its_running_child() {
    check(
        &format!(r#"<AsyncSequence name="ctl">{D1}{D2}{R}</AsyncSequence>"#),
        Some("AlwaysSuccess"),
        4,
        3,
    );
}

#[test]
fn fallback_resumes_at_its_running_child() {
    check(
        &format!(r#"<Fallback name="ctl">{F1}{F2}{R}</Fallback>"#),
        Some("AlwaysFailure"),
        2,
        3,
    );
}

#[test]
fn reactive_sequence_keeps_its_running_child() {
    check(
        &format!(r#"<ReactiveSequence name="ctl">{D1}{D2}{R}</ReactiveSequence>"#),
        Some("AlwaysSuccess"),
        2,
        3,
    );
}

#[test]
fn reactive_fallback_keeps_its_running_child() {
    check(
        &format!(r#"<ReactiveFallback name="ctl">{F1}{F2}{R}</ReactiveFallback>"#),
        Some("AlwaysFailure"),
        2,
        3,
    );
}

#[test]
fn sequence_with_memory_resumes_at_its_running_child() {
    check(
        &format!(r#"<SequenceWithMemory name="ctl">{D1}{D2}{R}</SequenceWithMemory>"#),
        Some("AlwaysSuccess"),
        4,
        3,
    );
}

#[test]
fn parallel_keeps_each_childs_result() {
    // `r` finishes after 3 ticks; the Parallel then succeeds — with d1's SUCCESS carried
    // over, not by running d1 again.
    let r3 = R.replace(r#"running="-1""#, r#"running="3""#);
    check(
        &format!(
            r#"<Parallel name="ctl" success_count="-1" failure_count="1">{D1}{r3}</Parallel>"#
        ),
        Some("AlwaysSuccess"),
        1,
        4,
    );
    check(
        &format!(
            r#"<Parallel name="ctl" success_count="2" failure_count="2">{D1}{F2}{r3}</Parallel>"#
        ),
        None,
        1,
        4,
    );
}

#[test]
fn parallel_all_keeps_each_childs_result() {
    let r3 = R.replace(r#"running="-1""#, r#"running="3""#);
    check(
        &format!(r#"<ParallelAll name="ctl" max_failures="1">{D1}{r3}</ParallelAll>"#),
        Some("AlwaysSuccess"),
        1,
        4,
    );
    check(
        &format!(r#"<ParallelAll name="ctl" max_failures="2">{F1}{D2}{r3}</ParallelAll>"#),
        None,
        1,
        4,
    );
}

#[test]
fn if_then_else_keeps_its_branch() {
    check(
        &format!(r#"<IfThenElse name="ctl">{D1}{R}{E}</IfThenElse>"#),
        None,
        2,
        3,
    );
    check(
        &format!(r#"<IfThenElse name="ctl">{F1}{E}{R}</IfThenElse>"#),
        None,
        2,
        3,
    );
}

#[test]
fn while_do_else_keeps_its_running_branch() {
    check(
        &format!(r#"<WhileDoElse name="ctl">{D1}{R}{E}</WhileDoElse>"#),
        None,
        2,
        3,
    );
}

#[test]
fn switch_keeps_its_running_case() {
    check(
        &format!(r#"<Switch2 name="ctl" variable="1" case_1="1" case_2="2">{R}{D1}{E}</Switch2>"#),
        None,
        2,
        3,
    );
}

#[test]
fn try_catch_resumes_in_its_try_block_and_in_its_catch() {
    check(
        &format!(r#"<TryCatch name="ctl">{D1}{D2}{R}{E}</TryCatch>"#),
        Some("AlwaysSuccess"),
        2,
        3,
    );
    check(
        &format!(r#"<TryCatch name="ctl">{D1}{F2}{R}</TryCatch>"#),
        None,
        2,
        3,
    );
}

#[test]
fn decorators_keep_their_counters() {
    let r1 = R.replace(r#"running="-1""#, r#"running="1""#);
    // Repeat: 3 cycles of d1 then r (one RUNNING tick each).
    check(
        &format!(
            r#"<Repeat name="ctl" num_cycles="3"><Sequence name="body">{D1}{r1}</Sequence></Repeat>"#
        ),
        None,
        3,
        6,
    );
    let r1f = r1.replace("/>", r#" result="FAILURE"/>"#);
    check(
        &format!(
            r#"<RetryUntilSuccessful name="ctl" num_attempts="3"><Sequence name="body">{D1}{r1f}</Sequence></RetryUntilSuccessful>"#
        ),
        None,
        3,
        6,
    );
    check(
        &format!(r#"<Sequence name="top">{D2}<Inverter name="ctl">{R}</Inverter></Sequence>"#),
        None,
        2,
        3,
    );
}

#[test]
fn a_subtree_resumes_inside() {
    check(
        &format!(r#"<Sequence name="ctl">{D2}<SubTree ID="Sub" name="sub"/></Sequence>"#),
        Some("AlwaysSuccess"),
        2,
        3,
    );
}

/// The shape of trees/pour.xml: one-time initialisation, then a loop that runs one cycle per
/// tick and has nothing RUNNING below it between ticks.
#[test]
fn a_cosmetic_edit_inside_a_looping_branch_does_not_rerun_the_initialisation() {
    let body = r#"<Sequence name="bartender">
        <Script name="init_flags" code="grabbed := false"/>
        <Script name="grab" code="grabbed := true"/>
        <KeepRunningUntilFailure name="repeat_forever">
          <Fallback name="cycle">
            <ScriptCondition name="done" code="grabbed == false"/>
            <AlwaysSuccess name="idle"/>
          </Fallback>
        </KeepRunningUntilFailure>
      </Sequence>"#;
    let v1 = doc(body);
    let (mut tree, _clock, log) = builtin(&v1);
    for _ in 0..3 {
        assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Running);
    }
    let v2 = v1.replace(r#"name="idle""#, r#"name="idle_0""#);
    tree.replace(format::load_text("v2.xml", None, &v2).unwrap())
        .unwrap();
    for _ in 0..3 {
        assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Running);
    }
    let writes: Vec<_> = events(&log, "blackboard")
        .into_iter()
        .filter(|e| e["key"] == "grabbed")
        .collect();
    assert_eq!(
        writes.len(),
        2,
        "init_flags and grab ran once each: {writes:?}"
    );
    assert_eq!(
        tree.blackboard().get(bt_engine::ScopeId::ROOT, "grabbed"),
        Some(&bt_engine::Value::Double(1.0)),
        "grabbed stays true"
    );
    let nodes = &events(&log, "reload_nodes")[0];
    let kept: Vec<&str> = nodes["kept"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|v| v.as_str())
        .collect();
    assert_eq!(
        kept,
        ["Main/bartender", "Main/bartender/repeat_forever"],
        "{nodes}"
    );
}

#[test]
fn a_removed_running_child_hands_over_to_the_next_one_not_to_the_first() {
    let v1 = doc(&format!(
        r#"<Sequence name="ctl">{D1}{R}<TestAction name="next" id="next" running="-1"/></Sequence>"#
    ));
    let v2 = v1.replace(R, "");
    let (statuses, counters, _, log) = run(&v1, Some(&v2), 2, 2);
    assert!(statuses.iter().all(|s| *s == Status::Running));
    assert_eq!(counters.get("d1_starts"), Some(&1), "{counters:?}");
    assert_eq!(counters.get("r_halts"), Some(&1));
    assert_eq!(counters.get("next_starts"), Some(&1));
    let nodes = &events(&log, "reload_nodes")[0];
    assert_eq!(
        nodes["halted"],
        serde_json::json!(["Main/ctl/r"]),
        "{nodes}"
    );
}

#[test]
fn a_changed_running_leaf_restarts_without_rerunning_its_done_siblings() {
    let v1 = doc(&format!(r#"<Sequence name="ctl">{D1}{R}</Sequence>"#));
    let v2 = v1.replace(
        r#"id="r" running="-1""#,
        r#"id="r" running="-1" result="FAILURE""#,
    );
    let (_, counters, _, log) = run(&v1, Some(&v2), 2, 2);
    assert_eq!(counters.get("d1_starts"), Some(&1), "{counters:?}");
    assert_eq!(counters.get("r_halts"), Some(&1));
    assert_eq!(counters.get("r_starts"), Some(&2));
    let nodes = &events(&log, "reload_nodes")[0];
    assert_eq!(
        nodes["restarted"],
        serde_json::json!(["Main/ctl/r"]),
        "{nodes}"
    );
    assert_eq!(nodes["kept"], serde_json::json!(["Main/ctl"]), "{nodes}");
}

#[test]
fn a_control_whose_type_changed_is_halted_and_started_again() {
    let v1 = doc(&format!(r#"<Sequence name="ctl">{D1}{R}</Sequence>"#));
    let v2 = v1
        .replace(
            r#"<Sequence name="ctl">"#,
            r#"<SequenceWithMemory name="ctl">"#,
        )
        .replacen("</Sequence>", "</SequenceWithMemory>", 1);
    let (_, counters, _, log) = run(&v1, Some(&v2), 2, 1);
    assert_eq!(counters.get("r_halts"), Some(&1), "{counters:?}");
    let nodes = &events(&log, "reload_nodes")[0];
    assert_eq!(
        nodes["halted"],
        serde_json::json!(["Main/ctl", "Main/ctl/r"]),
        "{nodes}"
    );
}

//! BehaviorTree.CPP 4.x files that use only built-in nodes validate and run unchanged.
//!
//! The fixtures under `tests/data/btcpp_compat/` are our own, written to exercise the
//! constructs BT.CPP's examples and test trees use (each fixture names the BT.CPP files it
//! follows); BT.CPP's custom nodes are replaced by built-ins. Each test loads the file from
//! disk, validates it, builds it with a `SimClock`, ticks it to completion and checks the
//! root status and the blackboard values BT.CPP's semantics give.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

use bt_engine::{Diagnostics, Registry, ScopeId, SimClock, Status, TickMode, Tree, Value, format};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data/btcpp_compat")
        .join(name)
}

/// Loads, validates and builds `name`, then ticks it (10 ms of simulated time between
/// ticks) until the root is not RUNNING; returns the tree and the final status.
fn run(name: &str) -> (Tree, Status) {
    let path = fixture(name);
    let registry = Arc::new(Registry::with_builtins());
    let set = format::load_file(&path)
        .unwrap_or_else(|d| panic!("{name} did not load:\n{}", headers(&d)));
    if let Err(d) = bt_engine::validate(&registry, &set, None, None) {
        panic!("{name} did not validate:\n{}", headers(&d));
    }
    let clock = SimClock::new();
    let mut tree = Tree::builder(registry)
        .clock(Arc::new(clock.clone()))
        .build(set)
        .unwrap_or_else(|d| panic!("{name} did not build:\n{}", headers(&d)));
    for _ in 0..1000 {
        let status = tree
            .tick(TickMode::Once)
            .unwrap_or_else(|e| panic!("{name}: tick error {e:?}"));
        if status != Status::Running {
            return (tree, status);
        }
        clock.advance(Duration::from_millis(10));
    }
    panic!("{name} still RUNNING after 1000 ticks");
}

fn headers(d: &Diagnostics) -> String {
    d.items
        .iter()
        .map(|x| d.header(x))
        .collect::<Vec<_>>()
        .join("\n")
}

fn root(tree: &Tree, key: &str) -> Option<Value> {
    tree.blackboard().get(ScopeId::ROOT, key).cloned()
}

/// A script's `true` (and a comparison's result): the double 1.0, as in BT.CPP.
fn yes() -> Option<Value> {
    Some(Value::Double(1.0))
}

fn s(v: &str) -> Option<Value> {
    Some(Value::str(v))
}

#[test]
fn explicit_and_compact_forms_with_one_unnamed_main_tree() {
    let (tree, status) = run("explicit_and_compact.xml");
    assert_eq!(status, Status::Success);
    assert_eq!(root(&tree, "step"), Some(Value::Int(2)));
    assert_eq!(root(&tree, "message"), s("hello"));
    assert_eq!(root(&tree, "copy"), s("hello"));
}

#[test]
fn scripts_with_escaped_operators_and_condition_attributes() {
    let (tree, status) = run("scripts_and_conditions.xml");
    assert_eq!(status, Status::Success);
    assert_eq!(root(&tree, "msg"), s("hello world"));
    assert_eq!(root(&tree, "A"), Some(Value::Int(3)));
    assert_eq!(root(&tree, "B"), Some(Value::Double(3.5)));
    assert_eq!(root(&tree, "both"), yes());
    assert_eq!(root(&tree, "less"), yes());
    assert_eq!(root(&tree, "ge"), yes());
    assert_eq!(root(&tree, "tern"), s("big"));
    // _skipIf false: the node runs and its _onSuccess too; _skipIf true: SKIPPED, no post.
    assert_eq!(root(&tree, "ran_a"), yes());
    assert_eq!(root(&tree, "ran_b"), None);
    // _failureIf true fails the node without ticking it; the Inverter succeeds.
    assert_eq!(root(&tree, "not_reached"), None);
    // _onFailure and _post both run after a FAILURE.
    assert_eq!(root(&tree, "failed_seen"), yes());
    assert_eq!(root(&tree, "post_count"), Some(Value::Int(1)));
    // _while false on an idle node skips it.
    assert_eq!(root(&tree, "while_ran"), None);
    assert_eq!(root(&tree, "precondition_passed"), yes());
}

#[test]
fn subtree_remapping_autoremap_and_root_blackboard() {
    let (tree, status) = run("subtree_remapping.xml");
    assert_eq!(status, Status::Success);
    // result="{move_result}" writes through to the parent.
    assert_eq!(root(&tree, "move_result"), s("arrived"));
    // {=} and _autoremap share `counter`; Isolated's `counter := 100` stays local; the
    // nested Deep writes the root's entries through `@`: 0 + 1 + 10 + 1000.
    assert_eq!(root(&tree, "counter"), Some(Value::Int(1011)));
    assert_eq!(root(&tree, "auto_written"), s("yes"));
    assert_eq!(root(&tree, "from_deep"), s("root"));
    // A port remapped to {@cycles} reads the root entry from two SubTree levels down.
    assert_eq!(root(&tree, "reps"), Some(Value::Int(2)));
}

#[test]
fn nested_includes_resolve_relative_to_the_including_file() {
    let (tree, status) = run("parent.xml");
    assert_eq!(status, Status::Success);
    assert_eq!(root(&tree, "parent_done"), yes());
    assert_eq!(root(&tree, "child_done"), yes());
    assert_eq!(root(&tree, "grandchild_done"), s("true"));
}

#[test]
fn tree_nodes_model_metadata_and_descriptions() {
    let (tree, status) = run("models_and_metadata.xml");
    assert_eq!(status, Status::Success);
    assert_eq!(root(&tree, "out"), s("done"));
    assert_eq!(root(&tree, "after"), s("done"));
    // A SubTree port left unremapped takes its model's default.
    assert_eq!(root(&tree, "where"), s("home"));
}

#[test]
fn reactive_sleep_delay_timeout_retry_with_a_sim_clock() {
    let (tree, status) = run("timing.xml");
    assert_eq!(status, Status::Success);
    assert_eq!(root(&tree, "after_delay"), yes());
    assert_eq!(root(&tree, "timed_out"), yes());
    assert_eq!(root(&tree, "tries"), Some(Value::Int(33)));
    assert!(tree.clock().now() >= Duration::from_millis(400));
}

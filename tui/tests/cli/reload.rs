//! End-to-end hot reload with the real binary: `hoi-bt run --headless --watch` on a temp copy
//! of a tree with a long-running `TestAction`. After a valid edit the trace's tick numbers stay
//! contiguous and the running action in the unchanged subtree is not halted; an invalid edit
//! gives a `reload` event with `ok:false` while ticks continue.

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

use super::util::{self, save};

/// The toy tree with its `check` leaf replaced by `check` (e.g. `AlwaysSuccess name="check_a"`).
fn tree(check: &str) -> String {
    util::toy_tree().replace(r#"AlwaysSuccess name="check""#, check)
}

/// The complete lines of the trace so far.
fn events(trace: &Path) -> Vec<Value> {
    let text = std::fs::read_to_string(trace).unwrap_or_default();
    let complete = match text.rfind('\n') {
        Some(i) => &text[..i],
        None => "",
    };
    complete
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

fn kind(e: &Value) -> &str {
    e["event"].as_str().unwrap_or("")
}

/// Waits (up to a generous limit, never asserting on speed) until `done` holds for the trace.
fn wait_for(trace: &Path, child: &mut Child, what: &str, done: impl Fn(&[Value]) -> bool) {
    let start = Instant::now();
    loop {
        if done(&events(trace)) {
            return;
        }
        if let Ok(Some(status)) = child.try_wait() {
            panic!("hoi-bt exited ({status}) while waiting for {what}");
        }
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("timed out waiting for {what}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Tick ends after the last event matching `pred`.
fn ticks_after(evs: &[Value], pred: impl Fn(&Value) -> bool) -> usize {
    match evs.iter().rposition(pred) {
        Some(i) => evs[i..].iter().filter(|e| kind(e) == "tick_end").count(),
        None => 0,
    }
}

#[test]
fn watch_swaps_valid_edits_and_keeps_running_on_invalid_ones() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("tree.xml");
    let trace = dir.path().join("trace.jsonl");
    save(&file, &tree(r#"AlwaysSuccess name="check_a""#));
    let mut child = Command::new(super::util::BIN)
        .args([
            "run",
            "--headless",
            "--watch",
            "--tick-ms",
            "20",
            "--ticks",
            "1000000",
        ])
        .arg(&file)
        .arg("--trace")
        .arg(&trace)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();

    wait_for(&trace, &mut child, "the action to run", |evs| {
        evs.iter().filter(|e| kind(e) == "tick_end").count() >= 5
    });
    // The watcher may start a moment after the first ticks; give it time to be in place.
    std::thread::sleep(Duration::from_millis(300));
    save(&file, &tree(r#"AlwaysSuccess name="check_b""#));
    wait_for(
        &trace,
        &mut child,
        "the valid edit to be swapped in",
        |evs| ticks_after(evs, |e| kind(e) == "reload" && e["ok"] == true) >= 5,
    );
    save(&file, &tree(r#"AlwaysSucces name="check_c""#));
    wait_for(
        &trace,
        &mut child,
        "the invalid edit to be reported",
        |evs| ticks_after(evs, |e| kind(e) == "reload" && e["ok"] == false) >= 5,
    );
    child.kill().unwrap();
    let _ = child.wait();

    let evs = events(&trace);
    // Tick numbers are contiguous: 1, 2, 3, … with none lost or doubled.
    let ticks: Vec<u64> = evs
        .iter()
        .filter(|e| kind(e) == "tick_end")
        .map(|e| e["tick"].as_u64().unwrap())
        .collect();
    let expected: Vec<u64> = (1..=ticks.len() as u64).collect();
    assert_eq!(ticks, expected, "tick numbers are contiguous");

    // The valid edit: reload ok, followed by the new structure with the renamed node.
    let ok = evs
        .iter()
        .position(|e| kind(e) == "reload" && e["ok"] == true)
        .unwrap();
    assert_eq!(kind(&evs[ok + 1]), "tree");
    assert!(evs[ok + 1].to_string().contains("check_b"));

    // The running action in the unchanged subtree was never halted (never RUNNING → IDLE).
    let work: Vec<&Value> = evs
        .iter()
        .filter(|e| {
            kind(e) == "status"
                && e["path"]
                    .as_str()
                    .is_some_and(|p| p.ends_with("/job/TestAction[0]") || p.ends_with("work"))
        })
        .collect();
    assert!(!work.is_empty(), "the trace shows the action");
    assert!(
        !work
            .iter()
            .any(|e| e["status"] == "IDLE" && e["prev"] == "RUNNING"),
        "the running action was halted: {work:?}"
    );
    let halts = evs
        .iter()
        .any(|e| kind(e) == "log" && e["message"].as_str().is_some_and(|m| m.contains("halt")));
    assert!(!halts, "nothing was halted");

    // The invalid edit: reported with its diagnostic; the ticks went on.
    let bad = evs
        .iter()
        .find(|e| kind(e) == "reload" && e["ok"] == false)
        .unwrap();
    let diag = bad["diagnostic"].as_str().unwrap();
    assert!(diag.contains("AlwaysSucces"), "{diag}");
    assert!(diag.contains("tree.xml:4:"), "{diag}");
    assert!(ticks_after(&evs, |e| kind(e) == "reload" && e["ok"] == false) >= 5);
}

//! `hoi-bt replay TRACE --dump-at SECONDS` with the real binary: a trace recorded by
//! `hoi-bt run --headless --trace` replays to the same tree state; `robot`, `scene` and
//! `prediction` events (written per the run loop's schema) rebuild the world panels; a bad
//! trace line is an error naming its line, with exit status 2 and no panic.

use std::process::Output;

use super::util::{data_text, hoi_bt, root};

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn demo() -> String {
    root().join("trees/demo.xml").display().to_string()
}

#[test]
fn a_recorded_trace_replays_to_the_same_tree_state() {
    let dir = tempfile::tempdir().unwrap();
    let trace = dir.path().join("demo.jsonl");
    let run = hoi_bt(&[
        "run",
        &demo(),
        "--headless",
        "--ticks",
        "12",
        "--bb",
        "human_present=true",
        "--trace",
        trace.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", text(&run));
    let t = trace.to_str().unwrap();
    // After 5 ticks of 20 ms (0.08 s: tick 5 ends at 0.08 s).
    let at = hoi_bt(&["replay", t, "--dump-at", "0.08"]);
    assert!(at.status.success(), "{}", text(&at));
    let screen = String::from_utf8_lossy(&at.stdout).into_owned();
    let header = screen.lines().next().unwrap();
    assert!(header.contains("tick 5"), "{screen}");
    assert!(header.contains("REPLAY"), "{screen}");
    for view in [
        "Tree",
        "Blackboard",
        "Events",
        "Robot",
        "HOI predictions",
        "Scene",
    ] {
        assert!(screen.contains(view), "{view}:\n{screen}");
    }
    assert!(screen.contains("RUNNING"), "{screen}");
    // `--bb` entries, written before the run, are in the trace too.
    assert!(screen.contains("human_pre"), "{screen}");
    // The end of the trace: the tick limit was reached and the tree was halted.
    let end = hoi_bt(&["replay", t, "--dump-at", "1000"]);
    let end = String::from_utf8_lossy(&end.stdout).into_owned();
    assert!(end.lines().next().unwrap().contains("tick 12"), "{end}");
    // Small terminals: tabs beside the tree.
    let small = hoi_bt(&[
        "replay",
        t,
        "--dump-at",
        "0.08",
        "--size",
        "80x24",
        "--tab",
        "events",
    ]);
    let small = String::from_utf8_lossy(&small.stdout).into_owned();
    assert_eq!(small.lines().count(), 24);
    assert!(small.contains("RUNNING"), "{small}");
    assert!(small.lines().all(|l| l.chars().count() <= 80), "{small}");
}

#[test]
fn world_events_in_a_trace_rebuild_the_robot_hoi_and_scene_views() {
    let dir = tempfile::tempdir().unwrap();
    let trace = dir.path().join("world.jsonl");
    std::fs::write(&trace, data_text("world_trace.jsonl")).unwrap();
    let t = trace.to_str().unwrap();
    let first = hoi_bt(&["replay", t, "--dump-at", "0.0"]);
    assert!(first.status.success(), "{}", text(&first));
    let first = String::from_utf8_lossy(&first.stdout).into_owned();
    assert!(first.contains("grasped bottle#1"), "{first}");
    assert!(first.contains(" 25%"), "{first}");
    assert!(first.contains("threshold 0.60"), "{first}");
    assert!(first.contains("next_to"), "{first}");
    assert!(first.contains("c1") && first.contains("H1"), "{first}");
    let later = hoi_bt(&["replay", t, "--dump-at", "0.02"]);
    let later = String::from_utf8_lossy(&later.stdout).into_owned();
    assert!(later.contains(" 50%"), "{later}");
    for tab in ["robot", "hoi", "scene"] {
        let o = hoi_bt(&[
            "replay",
            t,
            "--dump-at",
            "0.02",
            "--size",
            "80x24",
            "--tab",
            tab,
        ]);
        assert!(o.status.success(), "{}", text(&o));
    }
}

#[test]
fn a_bad_trace_line_is_an_error_with_its_line_number() {
    let dir = tempfile::tempdir().unwrap();
    let trace = dir.path().join("bad.jsonl");
    let world = data_text("world_trace.jsonl");
    let mut lines: Vec<&str> = world.lines().collect();
    lines[2] = r#"{"event":"status","tick":1,"uid":9,"status":"RUNNING"}"#;
    std::fs::write(&trace, lines.join("\n")).unwrap();
    let o = hoi_bt(&["replay", trace.to_str().unwrap(), "--dump-at", "0"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let err = text(&o);
    assert!(err.contains("bad.jsonl:3:"), "{err}");
    assert!(err.contains("node 9"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    lines[2] = "{\"event\":";
    std::fs::write(&trace, lines.join("\n")).unwrap();
    let o = hoi_bt(&["replay", trace.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains(":3: not JSON"), "{}", text(&o));
}

//! `hoi-bt soak`, short and seeded (the 2-hour run's result is in docs/soak.md): the `stream`
//! scene for 130 simulated seconds (two turns, two different cups at seed 1) under a reload
//! every 30 s and a 5 s perception dropout every 60 s: it ends at its time limit, every reload
//! is applied, every dropout loses perception and holds the robot, every person who held a cup
//! is served, memory is reported, the trace replays to its end, and the tree's one-time setup
//! is not run again when a dropout restarts the tree from its root.

use std::process::Command;

use serde_json::Value;

use crate::util::{BIN, root, scratch};

#[test]
fn a_short_seeded_soak_serves_every_turn_through_reloads_and_dropouts() {
    let dir = scratch("soak", "short");
    let trace = dir.join("trace.jsonl");
    let summary = dir.join("soak.json");
    let out = Command::new(BIN)
        .current_dir(root())
        .args(["soak", "--seconds", "130", "--seed", "1"])
        .arg("--trace")
        .arg(&trace)
        .arg("--summary-json")
        .arg(&summary)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stdout}\n{stderr}");
    let r: Value = serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert_eq!(r["end"], "reached the time limit", "{r}");
    assert_eq!(r["ok"], true, "{r}");
    // Reloads at 30, 60, 90 and 120 s, each applied (the file is valid).
    assert_eq!(r["reloads"]["reloads_ok"], 4, "{r}");
    assert_eq!(r["reloads"]["reloads_rejected"], 0, "{r}");
    // Dropouts at 60 and 120 s: each one loses perception (5 s > the 2 s of `lost`).
    assert_eq!(r["dropouts"], 2, "{r}");
    assert_eq!(r["perception_losses"], 2, "{r}");
    assert!(r["reloads"]["safe_holds"].as_u64().unwrap() >= 2, "{r}");
    assert_eq!(r["people_who_held_a_cup"], 2, "{r}");
    assert_eq!(r["served"], 2, "{r}");
    assert!(r["rss_kb_start"].as_u64().unwrap() > 0, "{r}");
    assert!(r["rss_kb_end"].as_u64().unwrap() > 0, "{r}");
    assert_eq!(r["replay"]["ok"], true, "{r}");
    // Played in pieces cut at the `tree` events: the first line and one per applied reload.
    assert_eq!(r["replay"]["pieces"], 5, "{r}");
    let end_s = r["replay"]["end_s"].as_f64().unwrap();
    assert!(end_s >= 129.9, "replayed to the end: {r}");
    // The tree's setup (its defaults and `init_flags`) ran once, in the first tick: a
    // dropout halts the tree and it starts again from its root, but keeps `serve_forever`
    // and the `served` list (it used to write them again at 65 s).
    let trace_text = std::fs::read_to_string(&trace).unwrap();
    let setup_writes: Vec<(u64, String)> = trace_text
        .lines()
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .filter(|e| e["event"] == "blackboard")
        .filter_map(|e| {
            let writer = e["writer"].as_str()?.to_string();
            let setup = writer.ends_with("/init_flags") || writer.contains("/default_");
            setup.then(|| (e["tick"].as_u64().unwrap_or(u64::MAX), writer))
        })
        .collect();
    assert!(!setup_writes.is_empty(), "the setup writes its flags");
    assert!(
        setup_writes.iter().all(|(tick, _)| *tick <= 1),
        "the setup ran again: {:?}",
        setup_writes
            .iter()
            .filter(|(t, _)| *t > 1)
            .take(5)
            .collect::<Vec<_>>()
    );
}

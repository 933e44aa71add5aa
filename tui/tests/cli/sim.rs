//! End-to-end tests of `hoi-bt sim` and `hoi-bt bench sim` (issue 5). Simulated durations stay
//! short: the scenarios here put the human next to the cup at the start, so `next_to` and `hold`
//! appear within 3 simulated seconds.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use super::util::{self, BIN, hoi_bt, root};

/// A human 0.8 m from the cup walks up to it, reaches and grabs it (no liquid: quick to build).
const QUICK_GRAB: &str = r#"name: quick-grab
duration_s: 3
objects:
  - { name: bottle, kind: solid_bottle, at: [0.45, 0.15], jitter: [0.02, 0.02] }
  - { name: "cup#1", kind: cup, at: [0.6, -0.15], jitter: [0.03, 0.03] }
humans:
  - id: 1
    start: [1.4, -0.15]
    script:
      - approach: { object: "cup#1", distance: 0.5, speed: 0.5 }
      - reach: { object: "cup#1" }
      - grab: { object: "cup#1" }
"#;

/// A fresh scratch directory per test.
fn scratch(test: &str) -> PathBuf {
    util::scratch("cli_sim", test)
}

fn stdout_json(output: &Output) -> serde_json::Value {
    serde_json::from_slice(&output.stdout).unwrap()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Runs `sim` on `scenario` for `seconds` with `seed`; returns the summary and the record's text.
fn sim(dir: &Path, scenario: &Path, seconds: &str, seed: &str) -> (serde_json::Value, String) {
    let record = dir.join(format!("record-{seed}.jsonl"));
    let output = hoi_bt(&[
        "sim",
        "--scenario",
        scenario.to_str().unwrap(),
        "--seconds",
        seconds,
        "--seed",
        seed,
        "--record",
        record.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    (
        stdout_json(&output),
        std::fs::read_to_string(&record).unwrap(),
    )
}

fn write_scenario(dir: &Path, text: &str) -> PathBuf {
    let path = dir.join("scenario.yaml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn the_record_is_json_lines_of_observations_and_labels() {
    let dir = scratch("record");
    let scenario = write_scenario(&dir, QUICK_GRAB);
    let (summary, text) = sim(&dir, &scenario, "3", "1");
    let frames: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    // 10 frames per second, the first at t = 0, the last at t = 3 s.
    assert_eq!(frames.len(), 31);
    assert_eq!(summary["frames"], 31);
    assert_eq!(summary["scenario"], "quick-grab");
    for (i, f) in frames.iter().enumerate() {
        assert_eq!(f["frame"], i);
        let t = f["observation"]["time_s"].as_f64().unwrap();
        assert!((t - i as f64 * 0.1).abs() < 1e-9, "{t}");
        assert!(f["labels"].is_array());
    }
    // Everything on the table and the person are in view, by ascending track id.
    let first = &frames[0]["observation"]["entities"];
    let ids: Vec<u64> = first
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["track_id"].as_u64().unwrap())
        .collect();
    assert_eq!(ids, [1, 2, 101]);
    assert_eq!(first[2]["class"], "person");
    assert!(first[2]["pose"]["hand_height_m"].is_number());
    assert!(
        first[0]["bbox"]["x_max"].as_f64().unwrap() > first[0]["bbox"]["x_min"].as_f64().unwrap()
    );
    // The human ends next to and holding the cup (track 2), never the bottle.
    let last = frames.last().unwrap()["labels"].as_array().unwrap();
    let has = |interaction: &str| {
        last.iter().any(|l| {
            l["human"] == 101
                && l["object"] == 2
                && l["object_class"] == "cup"
                && l["interaction"] == interaction
        })
    };
    assert!(has("next_to") && has("hold"), "{last:?}");
    // Contact predicates only ever name the cup (the bottle may be watched or be behind).
    assert!(
        frames
            .iter()
            .flat_map(|f| f["labels"].as_array().unwrap())
            .filter(|l| l["interaction"] == "next_to" || l["interaction"] == "hold")
            .all(|l| l["object"] == 2)
    );
    assert!(summary["label_counts"]["hold"].as_u64().unwrap() >= 1);
    // Activity intervals cover the episode.
    for intervals in [
        &summary["humans"][0]["intervals"],
        &summary["robot"]["intervals"],
    ] {
        let total: f64 = intervals
            .as_array()
            .unwrap()
            .iter()
            .map(|i| i["end_s"].as_f64().unwrap() - i["start_s"].as_f64().unwrap())
            .sum();
        assert!((total - 3.0).abs() < 1e-9, "{total}");
    }
}

#[test]
fn the_same_seed_gives_a_byte_identical_record_and_another_seed_other_placements() {
    let dir = scratch("seeds");
    let scenario = write_scenario(&dir, QUICK_GRAB);
    let (summary_a, a) = sim(&dir, &scenario, "1", "7");
    let (summary_b, b) = sim(&dir, &scenario, "1", "7");
    assert_eq!(a, b);
    assert_eq!(summary_a["objects"], summary_b["objects"]);
    let (summary_c, c) = sim(&dir, &scenario, "1", "8");
    assert_ne!(a, c);
    for i in 0..2 {
        let (pa, pc) = (&summary_a["objects"][i], &summary_c["objects"][i]);
        assert_eq!(pa["name"], pc["name"]);
        assert_ne!((&pa["x"], &pa["y"]), (&pc["x"], &pc["y"]), "{pa} vs {pc}");
    }
}

#[test]
fn without_a_scenario_the_default_runs() {
    let dir = scratch("default");
    let record = dir.join("record.jsonl");
    let output = Command::new(BIN)
        .current_dir(root())
        .args(["sim", "--seconds", "0.2", "--record"])
        .arg(&record)
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", stderr(&output));
    let summary = stdout_json(&output);
    assert_eq!(summary["scenario"], "approach-grab");
    assert_eq!(summary["file"], "scenarios/approach-grab.yaml");
    assert_eq!(summary["frames"], 3);
}

#[test]
fn a_malformed_scenario_exits_2_with_its_position() {
    let dir = scratch("malformed");
    let record = dir.join("record.jsonl");
    let run = |text: &str| {
        let scenario = write_scenario(&dir, text);
        hoi_bt(&[
            "sim",
            "--scenario",
            scenario.to_str().unwrap(),
            "--seconds",
            "1",
            "--record",
            record.to_str().unwrap(),
        ])
    };
    // An unknown object kind on line 4, column 24.
    let output =
        run("name: x\nduration_s: 5\nobjects:\n  - { name: cup, kind: mug, at: [0.5, 0.0] }\n");
    assert_eq!(output.status.code(), Some(2));
    let err = stderr(&output);
    let first = err.lines().next().unwrap();
    assert!(
        first.ends_with("scenario.yaml:4:24: invalid scenario: objects[0].kind: unknown variant `mug`, expected one of `liquid_bottle`, `solid_bottle`, `cup`"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    // A misspelt field.
    let output = run("name: x\nduration_s: 5\nobject: []\n");
    assert_eq!(output.status.code(), Some(2));
    assert!(
        stderr(&output)
            .lines()
            .next()
            .unwrap()
            .contains("scenario.yaml:3:1: invalid scenario: unknown field `object`"),
        "{}",
        stderr(&output)
    );
    // Broken YAML.
    let output = run("name: x\nduration_s: [5\n");
    assert_eq!(output.status.code(), Some(2));
    assert!(
        stderr(&output).contains("scenario.yaml:"),
        "{}",
        stderr(&output)
    );
    // Well-formed but inconsistent: a script naming an object that is not placed.
    let output = run(
        "name: x\nduration_s: 5\nobjects: []\nhumans:\n  - id: 1\n    start: [1, 1]\n    script:\n      - reach: { object: cup }\n",
    );
    assert_eq!(output.status.code(), Some(2));
    assert!(
        stderr(&output).lines().next().unwrap().ends_with(
            "scenario.yaml:8:26: invalid scenario: human 1 refers to unknown object `cup`"
        ),
        "{}",
        stderr(&output)
    );
    // The same object placed twice: the second placement.
    let output = run(
        "name: cup\nduration_s: 5\nobjects:\n  - { name: cup, kind: cup, at: [0.5, 0.0] }\n  - name: \"cup\"\n    kind: cup\n    at: [0.6, 0.0]\n",
    );
    assert_eq!(output.status.code(), Some(2));
    assert!(
        stderr(&output)
            .lines()
            .next()
            .unwrap()
            .ends_with("scenario.yaml:5:11: invalid scenario: object `cup` is placed twice"),
        "{}",
        stderr(&output)
    );
    // A human id used twice, and a duration that is not positive.
    let output = run(
        "name: x\nduration_s: 5\nobjects: []\nhumans:\n  - { id: 1, start: [1, 1], script: [] }\n  - { id: 1, start: [2, 1], script: [] }\n",
    );
    assert!(
        stderr(&output)
            .lines()
            .next()
            .unwrap()
            .ends_with("scenario.yaml:6:11: invalid scenario: human id 1 is used twice"),
        "{}",
        stderr(&output)
    );
    let output = run("name: x\nduration_s: -1\nobjects: []\n");
    assert_eq!(output.status.code(), Some(2));
    assert!(
        stderr(&output)
            .lines()
            .next()
            .unwrap()
            .ends_with("scenario.yaml:2:13: invalid scenario: duration_s must be positive"),
        "{}",
        stderr(&output)
    );
    // A number that is not finite.
    let output =
        run("name: x\nduration_s: 5\nobjects:\n  - { name: cup, kind: cup, at: [.nan, 0.0] }\n");
    assert_eq!(output.status.code(), Some(2));
    assert!(
        stderr(&output).contains("`objects[0].at[0]` is not a finite number"),
        "{}",
        stderr(&output)
    );
    // An object off the floor.
    let output = run(
        "name: x\nduration_s: 5\nobjects:\n  - { name: cup, kind: cup, at: [0.5, 0.0] }\n  - { name: b, kind: cup, at: [1e300, 0.0] }\n",
    );
    assert_eq!(output.status.code(), Some(2));
    assert!(
        stderr(&output).lines().next().unwrap().ends_with("scenario.yaml:5:31: invalid scenario: object `b` may be placed off the floor (|x|, |y| ≤ 5 m)"),
        "{}",
        stderr(&output)
    );
    // A file that does not exist.
    let missing = dir.join("missing.yaml");
    let output = hoi_bt(&[
        "sim",
        "--scenario",
        missing.to_str().unwrap(),
        "--record",
        record.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr(&output).contains("cannot read the scenario"));
    assert!(!record.exists(), "nothing is recorded from a bad scenario");
}

#[test]
fn bench_sim_prints_one_json_line() {
    let output = hoi_bt(&[
        "bench",
        "sim",
        "--arm-seconds",
        "0.2",
        "--scene-seconds",
        "0.2",
        "--no-pour",
        "--no-episode",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let line = stdout_json(&output);
    assert!(line["arm_rtf"].as_f64().unwrap() > 0.0, "{line}");
    assert!(line["scene_rtf_idle_arm"].as_f64().unwrap() > 0.0, "{line}");
    // Left out on request: reported as null, not faked.
    assert!(line["scene_rtf"].is_null());
    assert!(line["pour_s"].is_null());
    assert_eq!(line["scene_liquid_asleep"], true);
}

#[test]
fn every_shipped_scenario_loads_and_records_its_first_frame() {
    let dir = scratch("shipped");
    let mut names = Vec::new();
    for entry in std::fs::read_dir(root().join("scenarios")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "yaml") {
            continue;
        }
        let (summary, text) = sim(&dir, &path, "0", "3");
        let stem = path.file_stem().unwrap().to_str().unwrap().to_owned();
        assert_eq!(summary["scenario"], stem.as_str(), "the name is the file's");
        assert_eq!(text.lines().count(), 1);
        names.push(stem);
    }
    names.sort();
    assert_eq!(
        names,
        [
            "approach-grab",
            "approach-then-leave",
            "pass-by",
            "two-cups",
            "two-humans",
            "two-humans-in-turn"
        ]
    );
}

#[test]
fn record_dash_writes_the_frames_to_stdout_and_the_summary_to_stderr() {
    let dir = scratch("stdout");
    let scenario = write_scenario(&dir, QUICK_GRAB);
    let output = hoi_bt(&[
        "sim",
        "--scenario",
        scenario.to_str().unwrap(),
        "--seconds",
        "0.5",
        "--fps",
        "4",
        "--record",
        "-",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = String::from_utf8(output.stdout.clone()).unwrap();
    let frames: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    // 4 fps: t = 0, 0.25, 0.5.
    assert_eq!(frames.len(), 3);
    let summary: serde_json::Value =
        serde_json::from_str(stderr(&output).lines().last().unwrap()).unwrap();
    assert_eq!(summary["frames"], 3);
}

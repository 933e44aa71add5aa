//! End-to-end tests of `hoi-bt scenario` (scene families, issue 18) and of scenario validation
//! (issue 23, defect 9: non-finite and out-of-range numbers, unknown names, overlapping bodies
//! are rejected with `file:line:column`, what was expected and a suggestion).

// Helpers outside test functions are test code too.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_hoi-bt");

/// A fresh scratch directory per test.
fn scratch(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("scenario")
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn hoi_bt(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn list_prints_one_family_a_line() {
    let output = hoi_bt(&["scenario", "list"]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let text = stdout(&output);
    let names: Vec<&str> = text
        .lines()
        .map(|l| {
            let (name, description) = l.split_once(char::is_whitespace).unwrap();
            assert!(description.trim().len() > 20, "{l}");
            name
        })
        .collect();
    for family in [
        "take-one",
        "cups",
        "two-in-turn",
        "two-at-once",
        "hesitate-return",
        "put-back",
        "approach-leave",
        "pass-by",
        "carry-away",
        "watch",
        "stream",
    ] {
        assert!(names.contains(&family), "{family} missing from\n{text}");
    }
}

#[test]
fn generate_writes_a_scene_that_loads_back_with_its_expectation() {
    let dir = scratch("generate");
    let out = dir.join("cups-3.yaml");
    let out_str = out.to_str().unwrap();
    let output = hoi_bt(&[
        "scenario", "generate", "--family", "cups", "--seed", "3", "--out", out_str,
    ]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("family: cups"), "{text}");
    assert!(
        text.contains("expect:") && text.contains("pours: 1"),
        "{text}"
    );
    // Seeded: the same seed gives the same file.
    let again = dir.join("again.yaml");
    hoi_bt(&[
        "scenario",
        "generate",
        "--family",
        "cups",
        "--seed",
        "3",
        "--out",
        again.to_str().unwrap(),
    ]);
    assert_eq!(std::fs::read_to_string(&again).unwrap(), text);
    let output = hoi_bt(&["scenario", "check", out_str]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert!(stdout(&output).contains("pours 1"), "{}", stdout(&output));
    // The stream takes a duration; the others refuse one.
    let soak = dir.join("soak.yaml");
    let output = hoi_bt(&[
        "scenario",
        "generate",
        "--family",
        "stream",
        "--seed",
        "1",
        "--duration",
        "600",
        "--out",
        soak.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert!(
        std::fs::read_to_string(&soak)
            .unwrap()
            .contains("duration_s: 600")
    );
    let output = hoi_bt(&[
        "scenario",
        "generate",
        "--family",
        "take-one",
        "--duration",
        "60",
        "--out",
        out_str,
    ]);
    assert_eq!(output.status.code(), Some(2));
    let output = hoi_bt(&["scenario", "generate", "--family", "cup", "--out", out_str]);
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr(&output).contains("unknown scene family `cup`"));
}

#[test]
fn every_shipped_scenario_checks_and_names_its_family() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let mut files: Vec<String> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path().to_str().unwrap().to_owned())
        .filter(|p| p.ends_with(".yaml"))
        .collect();
    files.sort();
    let mut args = vec!["scenario", "check"];
    args.extend(files.iter().map(String::as_str));
    let output = hoi_bt(&args);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert_eq!(stdout(&output).lines().count(), files.len());
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        assert!(text.contains("\nfamily: "), "{f}");
    }
}

/// One bad scenario: the YAML, the `line:column` the error must point at, a part of the
/// message, and a part of what was expected.
struct Bad {
    yaml: &'static str,
    at: &'static str,
    message: &'static str,
    expected: &'static str,
}

fn bad_scenarios() -> Vec<Bad> {
    vec![
        // A position that is not a number.
        Bad {
            yaml: "name: x\nduration_s: 5\nobjects:\n  - { name: \"cup#1\", kind: cup, at: [.nan, -0.15] }\n",
            at: "4:38",
            message: "`objects[0].at[0]` is not a finite number",
            expected: "a finite number",
        },
        Bad {
            yaml: "name: x\nduration_s: 5\nobjects:\n  - { name: \"cup#1\", kind: cup, at: [0.6, -.inf] }\n",
            at: "4:43",
            message: "`objects[0].at[1]` is not a finite number",
            expected: "a finite number",
        },
        // A human start that is infinite.
        Bad {
            yaml: "name: x\nduration_s: 5\nobjects: []\nhumans:\n  - id: 1\n    start: [.inf, 1]\n    script: []\n",
            at: "6:13",
            message: "`humans[0].start[0]` is not a finite number",
            expected: "a finite number",
        },
        // A negative walking speed.
        Bad {
            yaml: "name: x\nduration_s: 5\nobjects:\n  - { name: \"cup#1\", kind: cup, at: [0.6, -0.15] }\nhumans:\n  - id: 1\n    start: [3, 1]\n    script:\n      - approach: { object: \"cup#1\", distance: 0.5, speed: -0.3 }\n",
            at: "9:60",
            message: "walking speed -0.3 m/s",
            expected: "a speed in (0, 3] m/s",
        },
        // A negative wait, and a NaN wait.
        Bad {
            yaml: "name: x\nduration_s: 5\nobjects: []\nhumans:\n  - id: 1\n    start: [3, 1]\n    script:\n      - wait: { seconds: -2 }\n",
            at: "8:26",
            message: "a wait of -2 s",
            expected: "a time in [0, 86400] s",
        },
        Bad {
            yaml: "name: x\nduration_s: 5\nobjects: []\nhumans:\n  - id: 1\n    start: [3, 1]\n    script:\n      - wait: { seconds: .NaN }\n",
            at: "8:26",
            message: "`humans[0].script[0].wait.seconds` is not a finite number",
            expected: "a finite number",
        },
        // A negative timeout.
        Bad {
            yaml: "name: x\nduration_s: 5\nobjects:\n  - { name: \"cup#1\", kind: cup, at: [0.6, -0.15] }\nhumans:\n  - id: 1\n    start: [3, 1]\n    script:\n      - wait_until_filled: { object: \"cup#1\", particles: 4, timeout_s: -1 }\n",
            at: "9:72",
            message: "a timeout of -1 s",
            expected: "a time in [0, 86400] s",
        },
        // A walk off the floor.
        Bad {
            yaml: "name: x\nduration_s: 5\nobjects: []\nhumans:\n  - id: 1\n    start: [3, 1]\n    script:\n      - walk_to: { x: 1e9, y: 0, speed: 0.5 }\n",
            at: "8:23",
            message: "human 1 walks off the floor (x = 1000000000 m)",
            expected: "a floor point",
        },
        // An object named by a script but never placed, with the nearest name suggested.
        Bad {
            yaml: "name: x\nduration_s: 5\nobjects:\n  - { name: \"cup#1\", kind: cup, at: [0.6, -0.15] }\nhumans:\n  - id: 1\n    start: [3, 1]\n    script:\n      - grab: { object: \"cup#2\" }\n",
            at: "9:25",
            message: "human 1 refers to unknown object `cup#2`",
            expected: "one of the placed objects: `cup#1`",
        },
        // An unknown family.
        Bad {
            yaml: "name: x\nfamily: take_one\nduration_s: 5\nobjects: []\n",
            at: "2:9",
            message: "unknown scene family `take_one`",
            expected: "one of `take-one`",
        },
        // Two cups in the same place.
        Bad {
            yaml: "name: x\nduration_s: 5\nobjects:\n  - { name: \"cup#1\", kind: cup, at: [0.6, -0.15] }\n  - { name: \"cup#2\", kind: cup, at: [0.62, -0.16], jitter: [0.01, 0.01] }\n",
            at: "5:37",
            message: "objects `cup#1` and `cup#2` may overlap",
            expected: "axes at least 0.086 m apart",
        },
        // A cup standing off the table top.
        Bad {
            yaml: "name: x\nduration_s: 5\nobjects:\n  - { name: \"cup#1\", kind: cup, at: [1.5, -0.15] }\n",
            at: "4:37",
            message: "object `cup#1` may stand off the table top",
            expected: "its whole footprint",
        },
        // A human starting inside the table.
        Bad {
            yaml: "name: x\nduration_s: 5\nobjects: []\nhumans:\n  - { id: 1, start: [0.6, 0.0], script: [] }\n",
            at: "5:21",
            message: "human 1 starts inside the table",
            expected: "a start at least 0.18 m",
        },
        // An expectation that disagrees with the scripts.
        Bad {
            yaml: "name: x\nduration_s: 5\nobjects:\n  - { name: \"cup#1\", kind: cup, at: [0.6, -0.15] }\nexpect: { pours: 1, served: [\"cup#1\"], unserved: [] }\n",
            at: "5:18",
            message: "`expect.pours` disagrees with the scripts",
            expected: "`pours: 0`",
        },
    ]
}

#[test]
fn bad_scenarios_are_rejected_with_file_line_column_expectation_and_help() {
    let dir = scratch("bad");
    for (i, bad) in bad_scenarios().iter().enumerate() {
        let file = dir.join(format!("bad-{i}.yaml"));
        std::fs::write(&file, bad.yaml).unwrap();
        let path = file.to_str().unwrap();
        let record = dir.join("record.jsonl");
        let sim = [
            "sim",
            "--seconds",
            "0.1",
            "--record",
            record.to_str().unwrap(),
            "--scenario",
        ];
        for command in [&["scenario", "check"][..], &sim[..]] {
            let mut args = command.to_vec();
            args.push(path);
            let output = hoi_bt(&args);
            let err = stderr(&output);
            assert_eq!(output.status.code(), Some(2), "{command:?} {path}: {err}");
            let first = err.lines().next().unwrap_or_default();
            let header = format!("{path}:{}: invalid scenario: ", bad.at);
            assert!(
                first.starts_with(&header) && first.contains(bad.message),
                "{command:?}: wanted `{header}…{}…`, got\n{err}",
                bad.message
            );
            assert!(err.contains(bad.expected), "{command:?}: {err}");
            assert!(err.contains("help"), "{command:?}: {err}");
            assert!(!err.contains("panicked"), "{err}");
        }
    }
}

#[test]
fn run_rejects_a_bad_scenario_with_its_line_and_column() {
    let dir = scratch("run");
    let file = dir.join("nan.yaml");
    std::fs::write(&file, bad_scenarios()[0].yaml).unwrap();
    let tree = Path::new(env!("CARGO_MANIFEST_DIR")).join("../trees/pour.xml");
    let output = hoi_bt(&[
        "run",
        tree.to_str().unwrap(),
        "--headless",
        "--ticks",
        "1",
        "--scenario",
        file.to_str().unwrap(),
    ]);
    let err = stderr(&output);
    assert_eq!(output.status.code(), Some(2), "{err}");
    assert!(err.contains("nan.yaml:4:38: invalid scenario"), "{err}");
    assert!(err.contains("not a finite number"), "{err}");
    assert!(err.contains("help:"), "{err}");
}

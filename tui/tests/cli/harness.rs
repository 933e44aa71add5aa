//! The episode harness end to end: one seeded episode through `hoi-bt run` (the binary) and
//! through `hoi-bt experiment --liquid on`'s trial (the same `EpisodeBuilder`) gives the same
//! serving time and the same particle counts. A short scene with 120 balls (the fewest that still pour some) keeps it cheap.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Arc;

use hoi_bt::commands::experiment::trial::{DEFAULT_GRAB_NODE, TrialSetup, TrialSpec, run_trial};
use hoi_episode::perception::DEFAULT_WEIGHTS_PATH;
use hoi_episode::scenario::with_liquid;
use hoi_episode::{PerceptionSpec, ServeNodes};
use hoi_perception::OracleConfig;
use hoi_sim::scenario::Scenario;

/// The default scene with the human starting nearer the table.
const SCENE: &str = r#"name: near-grab
duration_s: 30
objects:
  - { name: bottle, kind: liquid_bottle, at: [0.45, 0.15], jitter: [0.02, 0.02], liquid: 400 }
  - { name: "cup#1", kind: cup, at: [0.6, -0.15], jitter: [0.03, 0.03] }
humans:
  - id: 1
    start: [2.2, -1.2]
    script:
      - approach: { object: "cup#1", distance: 0.5, speed: 0.3 }
      - reach: { object: "cup#1" }
      - grab: { object: "cup#1" }
      - wait_until_filled: { object: "cup#1", particles: 40, timeout_s: 25.0 }
      - wait: { seconds: 6.0 }
      - retract
      - walk_to: { x: 3.6, y: 1.5, speed: 0.5 }
"#;

const PARTICLES: usize = 120;
const SEED: u64 = 3;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// `hoi-bt run trees/pour.xml --headless` in the checkout, with the default perception (the
/// shipped model).
fn run_pour_tree() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_hoi-bt"));
    c.current_dir(root())
        .args(["run", "trees/pour.xml", "--headless"]);
    c
}

#[test]
fn run_and_experiment_give_the_same_episode() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("near-grab.yaml");
    std::fs::write(&scene, SCENE).unwrap();
    let summary = dir.path().join("summary.json");
    let out = run_pour_tree()
        .args(["--bb", "horizon=3", "--bb", "threshold=0.5"])
        .args([
            "--seed",
            &SEED.to_string(),
            "--particles",
            &PARTICLES.to_string(),
        ])
        .arg("--scenario")
        .arg(&scene)
        .arg("--summary-json")
        .arg(&summary)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    // The summary splits the tree's end from the settling after the halt.
    assert!(run["settle_s"].as_f64().unwrap() > 0.9, "{run}");
    assert!(run["sim_s"].as_f64().unwrap() > 5.0, "{run}");

    let scenario = with_liquid(Scenario::from_yaml(SCENE).unwrap(), PARTICLES);
    let registry = hoi_bt::App::new().registry().unwrap();
    let tree = bt_engine::format::load_file(&root().join("trees/pour.xml")).unwrap();
    let setup = TrialSetup {
        registry: Arc::clone(&registry),
        tree,
        scenarios: vec![scenario],
        // The shipped model, as `run` picks it by default.
        perception: PerceptionSpec::SimModel(Some(root().join(DEFAULT_WEIGHTS_PATH))),
        horizons_s: OracleConfig::default().horizons_s,
        skills: root().join("skills"),
        liquid: true,
        serve_nodes: ServeNodes::default(),
        grab_node: DEFAULT_GRAB_NODE.to_string(),
    };
    let spec = TrialSpec {
        tau_s: 3.0,
        threshold: 0.5,
        scenario: 0,
        seed: SEED,
    };
    let trial = run_trial(&setup, &spec).unwrap();

    let served = run["serving_time_s"]
        .as_f64()
        .expect("run served the drink");
    assert_eq!(trial.serving_time_s, Some(served));
    let pour = trial.pour.expect("the trial poured");
    let run_pour = &run["episode"]["pour"];
    assert_eq!(run_pour["total"].as_u64(), Some(pour.total as u64));
    let after = pour.in_cup_after_pour.expect("the bottle was tilted back");
    assert!(after > 0, "{pour:?}");
    assert_eq!(run_pour["in_cup_after_pour"].as_u64(), Some(after as u64));
    assert_eq!(run_pour["poured"].as_u64(), Some(pour.poured as u64));
}

/// `replay` of a trace written by `run` rebuilds every inspector view from the typed events.
#[test]
fn replay_of_a_run_trace_rebuilds_every_view() {
    let dir = tempfile::tempdir().unwrap();
    let trace = dir.path().join("trace.jsonl");
    let out = run_pour_tree()
        .args(["--seconds", "8", "--particles", "20", "--trace"])
        .arg(&trace)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // In the trace's folder, so the views name it the same on every machine. At 120 × 40 the
    // inspector lays out every view at once: tree, blackboard, robot, HOI, scene, events.
    let out = Command::new(env!("CARGO_BIN_EXE_hoi-bt"))
        .current_dir(dir.path())
        .args([
            "replay",
            "trace.jsonl",
            "--dump-at",
            "7.5",
            "--size",
            "120x40",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    for view in [
        "Tree",
        "Blackboard",
        "Robot",
        "HOI predictions",
        "Scene",
        "Events",
    ] {
        assert!(text.contains(view), "no {view} view:\n{text}");
    }
    insta::with_settings!({
        snapshot_path => "../../src/inspector/snapshots",
        prepend_module_to_snapshot => false,
    }, {
        insta::assert_snapshot!("replay_of_a_run_trace", text);
    });
}

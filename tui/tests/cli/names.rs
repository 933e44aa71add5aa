//! Names that match the scene (issue 18): a scenario with `cup#1`, `cup#2` and an unsuffixed
//! `bottle` sees those names — `bottle` as `bottle#1` — and its human by the scenario's id in
//! the summary, the blackboard and the trace.

use crate::util::{hoi_bt, root, scratch};

/// Two cups and an unsuffixed bottle; human 1 takes `cup#2` and waits to be served.
const SCENE: &str = r#"name: names
duration_s: 40
objects:
  - { name: bottle, kind: liquid_bottle, at: [0.45, 0.15], jitter: [0.01, 0.01], liquid: 400 }
  - { name: "cup#1", kind: cup, at: [0.42, -0.3], jitter: [0.01, 0.01] }
  - { name: "cup#2", kind: cup, at: [0.58, -0.12], jitter: [0.01, 0.01] }
humans:
  - id: 1
    start: [3.4, -1.6]
    script:
      - approach: { object: "cup#2", distance: 0.5, speed: 0.4 }
      - reach: { object: "cup#2" }
      - grab: { object: "cup#2" }
      - wait_until_filled: { object: "cup#2", particles: 40, timeout_s: 25.0 }
      - wait: { seconds: 6.0 }
      - retract
      - walk_to: { x: 3.6, y: 1.5, speed: 0.5 }
"#;

#[test]
fn a_scenes_own_names_are_in_the_summary_the_blackboard_and_the_trace() {
    let dir = scratch("names", "scene_names");
    let scene = dir.join("names.yaml");
    std::fs::write(&scene, SCENE).unwrap();
    let trace = dir.join("trace.jsonl");
    let tree = root().join("trees/pour.xml");
    let skills = root().join("skills");
    let output = hoi_bt(&[
        "run",
        tree.to_str().unwrap(),
        "--headless",
        "--scenario",
        scene.to_str().unwrap(),
        "--particles",
        "100",
        "--skills",
        skills.to_str().unwrap(),
        "--trace",
        trace.to_str().unwrap(),
    ]);
    let summary = String::from_utf8_lossy(&output.stdout).into_owned();
    let errors = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(output.status.code(), Some(0), "{summary}\n{errors}");
    // The summary: the human by their id, the cup by its scene name.
    assert!(
        summary.contains("human 1: served (cup#2: "),
        "the summary names human 1 and cup#2: {summary}"
    );
    assert!(
        summary.contains("cup#1: 0") && summary.contains("cup#2: "),
        "{summary}"
    );
    assert!(
        !summary.contains("human 101") && !summary.contains("cup#3"),
        "{summary}"
    );

    let events: Vec<serde_json::Value> = std::fs::read_to_string(&trace)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    fn of<'a>(
        events: &'a [serde_json::Value],
        kind: &'a str,
    ) -> impl Iterator<Item = &'a serde_json::Value> {
        events.iter().filter(move |e| e["event"] == kind)
    }
    let of = |kind: &'static str| of(&events, kind);
    // The blackboard: the poses under the scene's names, the matched cup and the served list.
    let keys: Vec<&str> = of("blackboard").filter_map(|e| e["key"].as_str()).collect();
    for key in ["bottle#1_pose", "cup#1_pose", "cup#2_pose"] {
        assert!(keys.contains(&key), "{key} is written: {keys:?}");
    }
    assert!(!keys.iter().any(|k| k.starts_with("cup#3")), "{keys:?}");
    let cups: Vec<&serde_json::Value> = of("blackboard")
        .filter(|e| e["key"] == "cup")
        .map(|e| &e["value"])
        .collect();
    assert!(
        !cups.is_empty() && cups.iter().all(|v| *v == "cup#2"),
        "the tree acts on cup#2: {cups:?}"
    );
    let served = of("blackboard")
        .filter(|e| e["key"] == "served")
        .last()
        .map(|e| e["value"].to_string())
        .unwrap_or_default();
    assert!(served.contains("cup#2"), "served list: {served}");
    // The trace: predictions, the scene, the robot's grasp and the ground-truth log.
    let predictions: Vec<&serde_json::Value> = of("prediction")
        .flat_map(|e| e["predictions"].as_array().unwrap().iter())
        .collect();
    assert!(
        predictions
            .iter()
            .any(|p| p["human"] == 1 && p["object"] == "cup#2" && p["interaction"] == "hold"),
        "a prediction: human 1 holds cup#2"
    );
    assert!(predictions.iter().all(|p| p["human"] == 1), "only human 1");
    let scene = of("scene").last().unwrap();
    let mut objects: Vec<&str> = scene["objects"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|o| o["name"].as_str())
        .collect();
    objects.sort_unstable();
    assert_eq!(objects, ["bottle#1", "cup#1", "cup#2"]);
    assert_eq!(scene["humans"][0]["id"], 1);
    assert!(
        of("robot").any(|e| e["grasped"] == "bottle#1"),
        "the robot grasps bottle#1"
    );
    assert!(
        of("log").any(|e| e["message"] == "ground truth: human 1 hold cup#2 begins"),
        "the ground truth's log names human 1 and cup#2"
    );
}

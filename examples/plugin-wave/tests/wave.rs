//! The example plugin end to end (issue 12's acceptance), through its own binary: its tree
//! runs headless over the simulated world and the trace shows `Wave` RUNNING then SUCCESS
//! with the TCP moving at least 5 cm; `nodes --format xml` lists the plugin's nodes with
//! their ports; docs/plugins.md shows the example's tree as it is.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn workspace_file(rel: &str) -> PathBuf {
    crate_dir().join("../..").join(rel)
}

fn plugin_wave(args: &[&str]) -> std::process::Output {
    plugin_wave_in(&crate_dir(), args)
}

fn plugin_wave_in(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_plugin-wave"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the plugin-wave binary runs")
}

fn position(robot_event: &Value) -> [f64; 3] {
    let tcp = robot_event["tcp"].as_array().expect("a tcp array");
    let c = |i: usize| tcp[i].as_f64().expect("a number");
    [c(0), c(1), c(2)]
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// With the default perception: run from the workspace root, where the shipped model
/// (`models/hoi4abot-sim.safetensors`) is found.
#[test]
fn the_wave_tree_waves_at_a_human_who_leaves_without_a_drink() {
    let out = plugin_wave_in(
        &workspace_file(""),
        &[
            "run",
            "examples/plugin-wave/trees/wave.xml",
            "--headless",
            "--scenario",
            "scenarios/approach-then-leave.yaml",
            "--seed",
            "3",
            "--particles",
            "10",
            "--trace",
            "-",
        ],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("perception: sim-model (weights models/hoi4abot-sim.safetensors)"),
        "the default perception is the shipped model: {stderr}"
    );
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(stderr.contains("SUCCESS"), "{stderr}");
    let events: Vec<Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("a JSON trace line"))
        .collect();
    let wave_status = |status: &str| {
        events
            .iter()
            .position(|e| e["event"] == "status" && e["name"] == "wave" && e["status"] == status)
    };
    let left = events.iter().position(|e| {
        e["event"] == "status" && e["name"] == "left_without_drink" && e["status"] == "SUCCESS"
    });
    let running = wave_status("RUNNING").expect("Wave went RUNNING");
    let success = wave_status("SUCCESS").expect("Wave succeeded");
    assert!(
        left.is_some_and(|l| l < running),
        "the wave waits for the human to leave"
    );
    assert!(running < success);
    assert!(
        events[running]["time_s"].as_f64() > Some(5.0),
        "the human leaves only after approaching: {}",
        events[running]
    );
    let tcp: Vec<[f64; 3]> = events[running..success]
        .iter()
        .filter(|e| e["event"] == "robot")
        .map(position)
        .collect();
    assert!(tcp.len() > 10, "robot events while waving: {}", tcp.len());
    let start = tcp[0];
    let farthest = tcp.iter().map(|p| distance(*p, start)).fold(0.0, f64::max);
    assert!(
        farthest >= 0.05,
        "the TCP moved only {farthest:.3} m while waving"
    );
    // The wave's arm command is owned by the Wave node.
    let owned = events[running..success].iter().any(|e| {
        e["event"] == "robot"
            && e["command"]["node"]
                .as_str()
                .is_some_and(|n| n.ends_with("wave"))
    });
    assert!(owned, "the robot's active command belongs to the Wave node");
}

#[test]
fn nodes_xml_lists_the_plugin_nodes_with_their_ports() {
    let out = plugin_wave(&["nodes", "--format", "xml"]);
    assert_eq!(out.status.code(), Some(0));
    let xml = String::from_utf8_lossy(&out.stdout);
    let wave = xml
        .lines()
        .skip_while(|l| !l.contains(r#"<Action ID="Wave""#))
        .take_while(|l| !l.contains("</Action>"))
        .collect::<Vec<_>>()
        .join("\n");
    for port in ["amplitude", "period", "cycles", "stiffness"] {
        assert!(
            wave.contains(&format!(r#"<input_port name="{port}""#)),
            "Wave's port {port} in:\n{wave}"
        );
    }
    assert!(
        xml.contains(r#"<Condition ID="HumanLeftWithoutDrink""#),
        "{xml}"
    );
    assert!(xml.contains(r#"<input_port name="threshold""#), "{xml}");
    // The built-in robot nodes are still there.
    assert!(xml.contains(r#"ID="DmpSkill""#));
}

#[test]
fn validate_accepts_the_tree_and_rejects_a_bad_port_literal() {
    let out = plugin_wave(&["validate", "trees/wave.xml"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let dir = std::env::temp_dir().join(format!("plugin-wave-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let bad = dir.join("bad.xml");
    let tree = std::fs::read_to_string(crate_dir().join("trees/wave.xml"))
        .expect("the tree")
        .replace(r#"cycles="2""#, r#"cycles="two""#);
    std::fs::write(&bad, tree).expect("write the tree");
    let out = plugin_wave(&["validate", bad.to_str().expect("a UTF-8 path")]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("cycles"), "{stderr}");
}

#[test]
fn the_guide_shows_the_example_tree_verbatim() {
    let guide = std::fs::read_to_string(workspace_file("docs/plugins.md")).expect("the guide");
    let tree =
        std::fs::read_to_string(Path::new(&crate_dir()).join("trees/wave.xml")).expect("the tree");
    assert!(
        guide.contains(&format!("```xml\n{tree}```")),
        "docs/plugins.md must show examples/plugin-wave/trees/wave.xml as it is"
    );
}

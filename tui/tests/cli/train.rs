//! `hoi-bt train --generate DIR --families …`: closed-loop episodes drawn from the scene
//! families, recorded in `hoi-bt sim --record`'s format.

use std::process::Command;

use serde_json::Value;

use crate::util::{BIN, root, scratch};

fn generate(dir: &std::path::Path, families: &str, episodes: &str) -> std::process::Output {
    Command::new(BIN)
        .args([
            "train",
            "--generate",
            dir.to_str().unwrap(),
            "--families",
            families,
            "--episodes",
            episodes,
            "--seed",
            "0",
        ])
        .current_dir(root())
        .output()
        .unwrap()
}

/// The bottle's box centre (pixels) in every frame where it is seen.
fn bottle_centres(record: &str) -> Vec<(f64, f64)> {
    record
        .lines()
        .filter_map(|l| {
            let frame: Value = serde_json::from_str(l).unwrap();
            let entities = frame["observation"]["entities"].as_array()?.clone();
            entities.iter().find(|e| e["class"] == "bottle").map(|e| {
                let b = &e["bbox"];
                let c =
                    |lo: &str, hi: &str| (b[lo].as_f64().unwrap() + b[hi].as_f64().unwrap()) / 2.0;
                (c("x_min", "x_max"), c("y_min", "y_max"))
            })
        })
        .collect()
}

#[test]
fn a_closed_loop_episode_records_the_robot_serving_and_lists_its_family() {
    let dir = scratch("train", "closed_loop");
    let out = generate(&dir, "take-one", "1");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    let listed: Vec<Value> =
        serde_json::from_str(&std::fs::read_to_string(dir.join("episodes.json")).unwrap()).unwrap();
    assert_eq!(listed.len(), 1);
    let episode = &listed[0];
    assert_eq!(episode["family"], "take-one");
    assert_eq!(episode["kind"], "closed-loop");
    assert_eq!(
        episode["pours"], 1,
        "the oracle-driven tree served: {episode}"
    );
    assert_eq!(episode["target_track"], 2, "cup#1 is the second object");
    let record = std::fs::read_to_string(dir.join(episode["file"].as_str().unwrap())).unwrap();
    let frames: Vec<Value> = record
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(frames.len() as u64, episode["frames"].as_u64().unwrap());
    for (i, f) in frames.iter().enumerate() {
        assert_eq!(f["frame"], i as u64);
        let t = f["observation"]["time_s"].as_f64().unwrap();
        assert!((t - 0.5 * i as f64).abs() < 1e-6, "frame {i} at {t} s");
    }
    assert!(
        frames.iter().any(|f| f["labels"]
            .as_array()
            .unwrap()
            .iter()
            .any(|l| l["interaction"] == "hold")),
        "the person's hold is labelled"
    );
    // Closed loop: the arm carried the bottle to the cup, so its box moved in the image.
    let centres = bottle_centres(&record);
    let (x0, y0) = centres[0];
    let moved = centres
        .iter()
        .map(|(x, y)| ((x - x0).powi(2) + (y - y0).powi(2)).sqrt())
        .fold(0.0, f64::max);
    assert!(moved > 20.0, "the bottle moved {moved:.1} px");
}

#[test]
fn an_unknown_family_is_an_error_naming_the_families() {
    let dir = scratch("train", "unknown_family");
    let out = generate(&dir, "take-one,nosuch", "1");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("unknown scene family `nosuch`"), "{stderr}");
    assert!(stderr.contains("scenario list"), "{stderr}");
}

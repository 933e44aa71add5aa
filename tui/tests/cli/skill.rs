//! End-to-end tests of `hoi-bt skill fit` and `hoi-bt skill rollout`.

use std::path::{Path, PathBuf};
use std::process::Output;

use super::util::{self, hoi_bt, root};

fn data(name: &str) -> PathBuf {
    root().join("robot/tests/data/dmp").join(name)
}

/// A fresh scratch directory per test.
fn scratch(test: &str) -> PathBuf {
    util::scratch("cli_skill", test)
}

fn stdout_json(output: &Output) -> serde_json::Value {
    serde_json::from_slice(&output.stdout).expect("stdout is one JSON object")
}

/// Rows of a `t,x,y,z,qw,qx,qy,qz,…` CSV; asserts the header starts with those columns.
fn read_rows(path: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).expect("CSV readable");
    let mut lines = text.lines();
    assert!(
        lines
            .next()
            .expect("a header")
            .starts_with("t,x,y,z,qw,qx,qy,qz")
    );
    lines
        .map(|l| {
            l.split(',')
                .map(|f| f.parse().expect("numeric field"))
                .collect()
        })
        .collect()
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn fit_reach(dir: &Path) -> PathBuf {
    let skill = dir.join("reach.json");
    let output = hoi_bt(&[
        "skill",
        "fit",
        data("reach.csv").to_str().expect("UTF-8 path"),
        "--out",
        skill.to_str().expect("UTF-8 path"),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let summary = stdout_json(&output);
    assert_eq!(summary["samples"], 1001);
    assert_eq!(summary["weights_per_dim"], 20);
    // Measured 0.0064 mm.
    assert!(
        summary["reproduction_rmse_m"].as_f64().expect("a number") < 0.05e-3,
        "{summary}"
    );
    skill
}

#[test]
fn fit_then_default_rollout_reproduces_the_demo_and_movement_primitives() {
    let dir = scratch("default_rollout");
    let skill = fit_reach(&dir);
    let trajectory = dir.join("traj.csv");
    let output = hoi_bt(&[
        "skill",
        "rollout",
        skill.to_str().expect("UTF-8 path"),
        "--out",
        trajectory.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert_eq!(stdout_json(&output)["rows"], 1001);

    let rows = read_rows(&trajectory);
    let demo = read_rows(&data("reach.csv"));
    let theirs = read_rows(&data("reach.reproduce.mp.csv"));
    assert_eq!(rows.len(), 1001);
    let mut worst_vs_mp: f64 = 0.0;
    let mut sum_sq = 0.0;
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), 14);
        assert!((row[0] - i as f64 * 0.001).abs() < 1e-12);
        sum_sq += distance(&row[1..4], &demo[i][1..4]).powi(2);
        worst_vs_mp = worst_vs_mp.max(distance(&row[1..4], &theirs[i][1..4]));
    }
    assert_eq!(rows[1000][0], 1.0);
    assert_eq!(&rows[0][1..8], &demo[0][1..8]);
    let rmse = (sum_sq / rows.len() as f64).sqrt();
    // Measured: RMSE 0.0064 mm; 0.67 mm from movement_primitives (its RK4's look-ahead).
    assert!(rmse < 0.05e-3, "{rmse}");
    assert!(worst_vs_mp < 1.5e-3, "{worst_vs_mp}");
}

#[test]
fn rollout_honours_start_goal_duration_and_dt() {
    let dir = scratch("options");
    let skill = fit_reach(&dir);
    let trajectory = dir.join("traj.csv");
    let half = std::f64::consts::FRAC_1_SQRT_2.to_string();
    let start = format!("-0.1,0.35,0.4,0,{half},{half},0");
    // The start comma-separated, the goal in the trees' form: both are accepted.
    let goal = "-0.25;-0.2;0.15;0;1;0;0";
    let output = hoi_bt(&[
        "skill",
        "rollout",
        skill.to_str().unwrap(),
        "--start",
        &start,
        "--goal",
        goal,
        "--duration",
        "1.5",
        "--dt",
        "0.002",
        "--out",
        trajectory.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let rows = read_rows(&trajectory);
    assert_eq!(rows.len(), 751);
    assert_eq!(rows[750][0], 1.5);
    assert!(
        (rows[0][1] + 0.1).abs() < 1e-15
            && (rows[0][4]).abs() < 1e-15
            && (rows[0][5] - 0.5f64.sqrt()).abs() < 1e-15
    );
    let end = &rows[750];
    let goal_values: Vec<f64> = goal.split(';').map(|f| f.parse().unwrap()).collect();
    let position_error = distance(&end[1..4], &goal_values[..3]);
    // Quaternion distance up to sign; the rotation angle is 2 acos(|q·g|).
    let dot: f64 = end[4..8]
        .iter()
        .zip(&goal_values[3..])
        .map(|(a, b)| a * b)
        .sum();
    let angle_error = 2.0 * dot.abs().min(1.0).acos();
    // Measured 0.069 mm and 0.066° (start turned 90° from the demo's, goal 0.28 m from
    // it): the shifted-goal bound of 0.1 mm, and about 1.5× the measured angle.
    assert!(position_error < 0.1e-3, "{position_error}");
    assert!(
        angle_error.to_degrees() < 0.1,
        "{}",
        angle_error.to_degrees()
    );
    for row in &rows {
        assert!((row[4..8].iter().map(|v| v * v).sum::<f64>().sqrt() - 1.0).abs() < 1e-12);
    }
}

/// stderr with miette's frame characters removed and its line wrapping undone.
fn plain_stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr)
        .replace(['│', '×', '╰', '─', '▶'], " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

fn assert_invalid_input(output: &Output, expected: &[&str]) {
    let stderr = plain_stderr(output);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for part in expected {
        assert!(stderr.contains(part), "expected `{part}` in:\n{stderr}");
    }
}

#[test]
fn bad_demonstrations_are_reported_with_file_and_line() {
    let dir = scratch("bad_demo");
    let out = dir.join("skill.json");
    let cases: [(&str, &str, &[&str]); 4] = [
        (
            "short.csv",
            "t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n0.1,0,0,1,0,0,0\n",
            &["short.csv:3:", "expected 8"],
        ),
        (
            "word.csv",
            "t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n0.1,0,abc,0,1,0,0,0\n",
            &["word.csv:3:", "column `y`", "finite number"],
        ),
        (
            "header.csv",
            "time,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n",
            &["header.csv:1:", "expected the header"],
        ),
        (
            "quat.csv",
            "t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n0.1,0,0,0,1,1,0,0\n",
            &["quat.csv:3:", "unit quaternion"],
        ),
    ];
    for (name, text, expected) in cases {
        let demo = dir.join(name);
        std::fs::write(&demo, text).unwrap();
        let output = hoi_bt(&[
            "skill",
            "fit",
            demo.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_invalid_input(&output, expected);
        assert!(!out.exists());
    }
    let missing = hoi_bt(&[
        "skill",
        "fit",
        dir.join("missing.csv").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_invalid_input(&missing, &["cannot read", "missing.csv"]);
}

#[test]
fn bad_rollout_inputs_are_invalid_input() {
    let dir = scratch("bad_rollout");
    let skill = fit_reach(&dir);
    let out = dir.join("traj.csv");
    let skill = skill.to_str().unwrap();
    let out = out.to_str().unwrap();
    assert_invalid_input(
        &hoi_bt(&["skill", "rollout", skill, "--goal", "1,2,3", "--out", out]),
        &["x;y;z;qw;qx;qy;qz"],
    );
    assert_invalid_input(
        &hoi_bt(&[
            "skill",
            "rollout",
            skill,
            "--start",
            "0,0,0,3,0,0,0",
            "--out",
            out,
        ]),
        &["unit quaternion"],
    );
    assert_invalid_input(
        &hoi_bt(&["skill", "rollout", skill, "--duration", "-1", "--out", out]),
        &["seconds > 0"],
    );
    assert_invalid_input(
        &hoi_bt(&["skill", "rollout", skill, "--dt", "nan", "--out", out]),
        &["seconds > 0"],
    );

    let not_json = dir.join("demo_as_skill.json");
    std::fs::copy(data("reach.csv"), &not_json).unwrap();
    assert_invalid_input(
        &hoi_bt(&["skill", "rollout", not_json.to_str().unwrap(), "--out", out]),
        &["demo_as_skill.json:1:", "not a skill file"],
    );
    let inconsistent = dir.join("inconsistent.json");
    let text = std::fs::read_to_string(skill).unwrap().replacen(
        "\"n_weights_per_dim\": 20",
        "\"n_weights_per_dim\": 21",
        1,
    );
    std::fs::write(&inconsistent, text).unwrap();
    assert_invalid_input(
        &hoi_bt(&[
            "skill",
            "rollout",
            inconsistent.to_str().unwrap(),
            "--out",
            out,
        ]),
        &["inconsistent.json", "invalid skill file", "has 20 weights"],
    );
}

//! End-to-end tests of `hoi-bt eval` and `hoi-bt fluency`: the binary, its JSON output and its
//! exit status on malformed input.

use std::path::PathBuf;
use std::process::Output;

use serde_json::Value;

use super::util::{hoi_bt, root};

fn data_dir() -> PathBuf {
    root().join("metrics/tests/data")
}

fn data_file(name: &str) -> String {
    data_dir().join(name).to_string_lossy().into_owned()
}

/// A file under the system temp directory, unique per test, holding `contents`.
fn temp_file(test: &str, contents: &str) -> PathBuf {
    let path = std::env::temp_dir().join(format!(
        "hoi-bt-cli-metrics-{}-{test}.json",
        std::process::id()
    ));
    std::fs::write(&path, contents).unwrap();
    path
}

/// stdout as the one JSON object it must be.
fn json_stdout(output: &Output) -> Value {
    assert!(
        output.status.success(),
        "exit {:?}, stderr: {}",
        output.status.code(),
        String::from_utf8_lossy(&output.stderr)
    );
    let stdout = String::from_utf8(output.stdout.clone()).unwrap();
    assert_eq!(stdout.lines().count(), 1, "exactly one line: {stdout}");
    let value: Value = serde_json::from_str(&stdout).unwrap();
    assert!(value.is_object());
    value
}

fn assert_near(actual: &Value, expected: &Value, what: &str) {
    match (actual, expected) {
        (Value::Null, Value::Null) => {}
        (Value::Number(a), Value::Number(e)) => {
            let (a, e) = (a.as_f64().unwrap(), e.as_f64().unwrap());
            assert!((a - e).abs() <= 1e-9, "{what}: {a} vs {e}");
        }
        _ => panic!("{what}: {actual} vs {expected}"),
    }
}

fn expected(set: &str) -> Value {
    serde_json::from_str(
        &std::fs::read_to_string(data_dir().join(format!("{set}.expected.json"))).unwrap(),
    )
    .unwrap()
}

fn keys(value: &Value) -> Vec<&str> {
    value
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect()
}

/// The printed text has these keys in this order (a parsed `Value` sorts its keys).
fn assert_printed_in_order(output: &Output, keys: &[&str]) {
    let stdout = String::from_utf8_lossy(&output.stdout);
    let positions: Vec<usize> = keys
        .iter()
        .map(|key| {
            stdout
                .find(&format!("\"{key}\":"))
                .unwrap_or_else(|| panic!("no key {key} in {stdout}"))
        })
        .collect();
    assert!(
        positions.is_sorted(),
        "keys {keys:?} out of order in {stdout}"
    );
}

#[test]
fn eval_prints_map_and_top_k_of_a_result_file() {
    let output = hoi_bt(&["eval", "--results", &data_file("synthetic_detection.json")]);
    let report = json_stdout(&output);
    let reference = expected("synthetic_detection");
    let mut names = keys(&report);
    names.sort_unstable();
    assert_eq!(
        names,
        [
            "map_full",
            "map_non_rare",
            "map_rare",
            "num_classes",
            "top5",
            "top_k"
        ]
    );
    for key in ["map_full", "map_rare", "map_non_rare"] {
        assert_near(&report[key], &reference[key], key);
    }
    assert_eq!(report["num_classes"], reference["num_classes"]);
    let mut ks = keys(&report["top_k"]);
    ks.sort_unstable_by_key(|k| k.parse::<usize>().unwrap());
    assert_eq!(ks, ["1", "3", "5", "10", "20"]);
    // As printed: the issue's key order, k increasing.
    assert_printed_in_order(
        &output,
        &[
            "map_full",
            "map_rare",
            "map_non_rare",
            "num_classes",
            "top5",
            "top_k",
            "1",
            "3",
            "5",
            "10",
            "20",
        ],
    );
    let at_half = &reference["top_k"]["0.5"];
    for k in ["1", "3", "5", "10", "20"] {
        for metric in ["recall", "precision", "accuracy", "f1"] {
            assert_near(
                &report["top_k"][k][metric],
                &at_half[k][metric],
                &format!("top-{k} {metric}"),
            );
        }
    }
    assert_eq!(report["top5"], report["top_k"]["5"]);
    let mut metrics = keys(&report["top5"]);
    metrics.sort_unstable();
    assert_eq!(metrics, ["accuracy", "f1", "precision", "recall"]);
}

#[test]
fn eval_threshold_and_per_class() {
    let output = hoi_bt(&[
        "eval",
        "--results",
        &data_file("synthetic_anticipation.json"),
        "--threshold",
        "0.3",
        "--per-class",
    ]);
    let report = json_stdout(&output);
    let reference = expected("synthetic_anticipation");
    let at_03 = &reference["top_k"]["0.3"];
    for metric in ["recall", "precision", "accuracy", "f1"] {
        assert_near(&report["top5"][metric], &at_03["5"][metric], metric);
    }
    let classes = report["per_class"].as_array().unwrap();
    let reference_classes = reference["per_class"].as_array().unwrap();
    assert_eq!(
        classes.len() as u64,
        report["num_classes"].as_u64().unwrap()
    );
    assert_eq!(classes.len(), reference_classes.len());
    for (class, reference) in classes.iter().zip(reference_classes) {
        for field in ["subject", "predicate", "object", "gt_count", "rare"] {
            assert_eq!(class[field], reference[field], "{field} of {class}");
        }
        assert_near(&class["ap"], &reference["ap"], "per-class AP");
    }
}

#[test]
fn eval_reports_malformed_input_with_its_json_path_and_exit_2() {
    let good = r#"{"video_name":"v","frame_id":"000001","bboxes":[[0,0,10,10],[20,0,30,10]],
        "pred_labels":[0,24],"confidences":[1.0,1.0],"pair_idxes":[[0,1]],
        "interaction_distribution":[[0.9,0.1]],"bboxes_gt":[[0,0,10,10],[20,0,30,10]],
        "labels_gt":[0,24],"pair_idxes_gt":[[0,1]],"interactions_gt":[[1,0]]}"#;
    let out_of_range = good.replace(r#""pair_idxes":[[0,1]]"#, r#""pair_idxes":[[0,7]]"#);
    let wrong_type = good.replace(
        r#""confidences":[1.0,1.0]"#,
        r#""confidences":[1.0,"high"]"#,
    );
    let cases = [
        (
            "index",
            format!("[{good},{out_of_range}]"),
            "[1].pair_idxes[0][1]",
        ),
        (
            "type",
            format!("[{good},{good},{wrong_type}]"),
            "[2].confidences[1]",
        ),
        ("syntax", format!("[{good},"), "line"),
        ("shape", good.to_string(), "expected a sequence"),
        ("empty", "[]".to_string(), "no frame"),
    ];
    for (name, contents, needle) in cases {
        let path = temp_file(&format!("eval-{name}"), &contents);
        let output = hoi_bt(&["eval", "--results", &path.to_string_lossy()]);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{name}: {stderr}");
        assert!(output.stdout.is_empty(), "{name}: nothing on stdout");
        assert!(
            stderr.contains(needle),
            "{name}: `{needle}` not in {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{name}: {stderr}");
        std::fs::remove_file(path).unwrap();
    }
    let output = hoi_bt(&["eval", "--results", "/nonexistent/all_results.json"]);
    assert_eq!(output.status.code(), Some(2));
    let output = hoi_bt(&[
        "eval",
        "--results",
        &data_file("synthetic_oracle.json"),
        "--threshold",
        "1.5",
    ]);
    assert_eq!(output.status.code(), Some(2));
}

#[test]
fn fluency_prints_the_worked_example() {
    let path = temp_file(
        "fluency-example",
        r#"{"task":[0,20],"human":[[0,4],[9,14],[15,18]],"robot":[[3,8],[16,20]]}"#,
    );
    let output = hoi_bt(&["fluency", &path.to_string_lossy()]);
    let report = json_stdout(&output);
    assert_eq!(keys(&report).len(), 4);
    assert_printed_in_order(&output, &["h_idle", "r_idle", "c_act", "f_del"]);
    for (key, value) in [
        ("h_idle", 40.0),
        ("r_idle", 55.0),
        ("c_act", 15.0),
        ("f_del", -10.0),
    ] {
        assert_near(&report[key], &Value::from(value), key);
    }
    std::fs::remove_file(path).unwrap();
}

#[test]
fn fluency_reports_malformed_logs_with_exit_2() {
    let cases = [
        (
            "reversed",
            r#"{"task":[0,20],"human":[[0,4],[9,3]],"robot":[]}"#,
            "human[1]",
        ),
        ("window", r#"{"task":[5,5],"human":[],"robot":[]}"#, "task"),
        (
            "type",
            r#"{"task":[0,20],"human":[],"robot":[[1,"x"]]}"#,
            "robot[0][1]",
        ),
        ("missing", r#"{"task":[0,20],"human":[]}"#, "robot"),
    ];
    for (name, contents, needle) in cases {
        let path = temp_file(&format!("fluency-{name}"), contents);
        let output = hoi_bt(&["fluency", &path.to_string_lossy()]);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{name}: {stderr}");
        assert!(output.stdout.is_empty());
        assert!(
            stderr.contains(needle),
            "{name}: `{needle}` not in {stderr}"
        );
        std::fs::remove_file(path).unwrap();
    }
}

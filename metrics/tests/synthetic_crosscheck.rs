//! Cross-check against the independent numpy implementation in `metrics/reference/`.
//!
//! `make_synthetic.py` generated the result sets in `tests/data/` (oracle, detection,
//! anticipation; 220 frames each) and `check_metrics.py` computed `*.expected.json` from them
//! with its own implementation of ST-Gaze's definitions. Every number must agree to 1e-9.

#![allow(clippy::unwrap_used)] // helpers outside #[test] fns; clippy.toml allows it in those only

use std::path::PathBuf;

use hoi_metrics::{DEFAULT_KS, MapOptions, ResultSet, TopKOptions, person_wise_top_k, triplet_map};
use serde_json::Value;

const TOLERANCE: f64 = 1e-9;

fn data(name: &str) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A JSON number, or NaN for the `null` that stands for an undefined mean.
fn number(value: &Value, what: &str) -> f64 {
    match value {
        Value::Null => f64::NAN,
        Value::Number(n) => n.as_f64().unwrap(),
        other => panic!("{what}: expected a number or null, got {other}"),
    }
}

fn assert_agrees(actual: f64, expected: &Value, what: &str) {
    let expected = number(expected, what);
    let agree = (actual.is_nan() && expected.is_nan()) || (actual - expected).abs() <= TOLERANCE;
    assert!(agree, "{what}: hoi_metrics {actual}, reference {expected}");
}

fn cross_check(set_name: &str) {
    let results = ResultSet::from_json(&data(&format!("{set_name}.json"))).unwrap();
    let expected: Value =
        serde_json::from_str(&data(&format!("{set_name}.expected.json"))).unwrap();
    assert!(results.frames().len() >= 200);
    assert_eq!(
        results.frames().len() as u64,
        expected["frames"].as_u64().unwrap()
    );

    let map = triplet_map(&results, &MapOptions::default());
    let classes = expected["per_class"].as_array().unwrap();
    assert_eq!(
        map.classes.len(),
        classes.len(),
        "{set_name}: number of classes"
    );
    assert_eq!(
        map.classes.len() as u64,
        expected["num_classes"].as_u64().unwrap()
    );
    for (actual, reference) in map.classes.iter().zip(classes) {
        let what = format!("{set_name}: class {:?}", actual.class);
        assert_eq!(
            u64::from(actual.class.subject),
            reference["subject"].as_u64().unwrap(),
            "{what}"
        );
        assert_eq!(
            actual.class.predicate as u64,
            reference["predicate"].as_u64().unwrap(),
            "{what}"
        );
        assert_eq!(
            u64::from(actual.class.object),
            reference["object"].as_u64().unwrap(),
            "{what}"
        );
        assert_eq!(
            actual.gt_count as u64,
            reference["gt_count"].as_u64().unwrap(),
            "{what}"
        );
        assert_eq!(actual.rare, reference["rare"].as_bool().unwrap(), "{what}");
        assert_agrees(actual.ap, &reference["ap"], &format!("{what} AP"));
    }
    assert_agrees(
        map.map_full,
        &expected["map_full"],
        &format!("{set_name}: mAP Full"),
    );
    assert_agrees(
        map.map_rare,
        &expected["map_rare"],
        &format!("{set_name}: mAP Rare"),
    );
    assert_agrees(
        map.map_non_rare,
        &expected["map_non_rare"],
        &format!("{set_name}: mAP Non-Rare"),
    );
    // The data are meant to exercise both groups and non-trivial APs.
    assert!(map.classes.iter().any(|c| c.rare) && map.classes.iter().any(|c| !c.rare));
    assert!(map.map_full > 0.0 && map.map_full < 1.0);

    let thresholds = expected["top_k"].as_object().unwrap();
    assert_eq!(thresholds.len(), 2);
    for (threshold, by_k) in thresholds {
        let options = TopKOptions {
            ks: DEFAULT_KS.to_vec(),
            threshold: threshold.parse().unwrap(),
            ..TopKOptions::default()
        };
        let metrics = person_wise_top_k(&results, &options);
        for (k, m) in DEFAULT_KS.iter().zip(metrics) {
            let reference = &by_k[k.to_string()];
            let what = format!("{set_name}: threshold {threshold}, k {k}");
            assert_agrees(m.recall, &reference["recall"], &format!("{what} recall"));
            assert_agrees(
                m.precision,
                &reference["precision"],
                &format!("{what} precision"),
            );
            assert_agrees(
                m.accuracy,
                &reference["accuracy"],
                &format!("{what} accuracy"),
            );
            assert_agrees(m.f1, &reference["f1"], &format!("{what} F1"));
        }
    }
}

#[test]
fn oracle_mode_agrees_with_the_reference() {
    cross_check("synthetic_oracle");
}

#[test]
fn detection_mode_agrees_with_the_reference() {
    cross_check("synthetic_detection");
}

#[test]
fn anticipation_with_exist_mask_agrees_with_the_reference() {
    cross_check("synthetic_anticipation");
}

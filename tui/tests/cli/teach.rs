//! `hoi-bt teach`: the shipped taught demonstration is reproduced byte for byte, and the
//! simulated teacher brings the hand to the last waypoint.

use std::path::PathBuf;

use hoi_bt::commands::teach::{Waypoints, record};

use super::util::root;

fn skills() -> PathBuf {
    root().join("skills")
}

#[test]
fn re_recording_the_pour_gives_the_committed_csv_byte_for_byte() {
    let text = std::fs::read_to_string(skills().join("pour.waypoints.yaml")).unwrap();
    let file: Waypoints = serde_yaml::from_str(&text).unwrap();
    let csv = record(&file, 0).unwrap();
    let committed = std::fs::read_to_string(skills().join("taught/pour.csv")).unwrap();
    assert!(
        csv == committed,
        "the re-recorded skills/taught/pour.csv differs"
    );
    // 1 kHz rows from 0 to the segments plus the settle time, the header first.
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows[0], "t,x,y,z,qw,qx,qy,qz");
    assert_eq!(rows.len(), 1 + 2301);
    assert!(rows[1].starts_with("0.000,") && rows[2].starts_with("0.001,"));
    // The guided hand ends at rest within 2 mm of the last waypoint.
    let last: Vec<f64> = rows[rows.len() - 1]
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let goal = file.segments.last().unwrap().to;
    let d =
        ((last[1] - goal[0]).powi(2) + (last[2] - goal[1]).powi(2) + (last[3] - goal[2]).powi(2))
            .sqrt();
    assert!(d < 0.002, "ends {d} m from the last waypoint");
}

#[test]
fn via_points_out_of_order_are_refused() {
    let text = "start: [0.4, 0.0, 0.4, 0.0, 1.0, 0.0, 0.0]\nsegments:\n  - to: [0.45, 0.0, 0.4, 0.0, 1.0, 0.0, 0.0]\n    duration: 1.0\n    via:\n      - { at: 0.6, pose: [0.43, 0.0, 0.4, 0.0, 1.0, 0.0, 0.0] }\n      - { at: 0.5, pose: [0.42, 0.0, 0.4, 0.0, 1.0, 0.0, 0.0] }\n";
    let file: Waypoints = serde_yaml::from_str(text).unwrap();
    let err = record(&file, 0).unwrap_err();
    assert!(err.contains("via `at`"), "{err}");
}

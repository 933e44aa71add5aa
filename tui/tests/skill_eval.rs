//! `hoi-bt skill eval` on 3 seeded arrangements (small liquid, for CI time): every grasp holds
//! and every pour meets the robotics-notes §5 rule (≥ 10 % of the 100 balls leave the bottle,
//! ≥ 90 % of those land in the cup, no bottle–cup collision: no contact between them at all).
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use hoi_bt::commands::skill_eval::{EvalArgs, evaluate};

#[test]
fn three_seeded_arrangements_grasp_the_bottle_and_pour_into_the_cup() {
    let args = EvalArgs {
        arrangements: 3,
        seed: 7,
        noise: 0.005,
        particles: 100,
        skills: PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../skills"),
        trees: PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../trees"),
        jobs: 2,
        pour_only: false,
        progress: None,
        trace_dir: None,
    };
    let summary = evaluate(&args).unwrap();
    assert_eq!(summary.results.len(), 3);
    assert_eq!(summary.grasp_successes, 3, "{summary:#?}");
    for r in &summary.results {
        assert!((0.40..=0.60).contains(&r.bottle_xy[0]) && (0.10..=0.30).contains(&r.bottle_xy[1]));
        assert!((0.40..=0.60).contains(&r.cup_xy[0]) && (-0.30..=-0.10).contains(&r.cup_xy[1]));
        assert_eq!(r.total, 100);
        assert!(r.in_cup <= r.poured || r.poured == 0);
        assert!(r.pour_success, "{r:#?}");
        // Neither the arm's links nor the bottle ever touch the cup (the pour path keeps the
        // bottle 1.9 cm clear of it, docs/skills.md).
        assert_eq!(r.cup_impulse_arm, 0.0, "{r:#?}");
        assert!(!r.cup_hit && !r.bottle_touched_cup, "{r:#?}");
        assert_eq!(r.cup_impulse_bottle, 0.0, "{r:#?}");
    }
    assert_eq!(summary.pour_successes, 3);
    // Seeded: the same arguments give the same outcome.
    let again = evaluate(&args).unwrap();
    let key = |s: &hoi_bt::commands::skill_eval::EvalSummary| {
        s.results
            .iter()
            .map(|r| (r.poured, r.in_cup, r.grasped))
            .collect::<Vec<_>>()
    };
    assert_eq!(key(&summary), key(&again));
}

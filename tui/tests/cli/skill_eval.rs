//! `hoi-bt skill eval` on 3 seeded arrangements with the notes' 400 balls (`--pour-only`, for CI
//! time): every grasp holds, the bottle never touches the cup (no contact impulse at all, as the
//! §5 rule's collision clause is counted), every pour reaches its goal pose and passes the §5
//! rule.

use hoi_bt::commands::skill_eval::{EvalArgs, evaluate};

use super::util::root;

/// CI's evaluation: seed 7, the notes' 400 balls, `--pour-only`, 2 jobs; `arrangements`
/// from `first`, with `distractor_cups` more cups.
fn eval_args(arrangements: u32, distractor_cups: usize) -> EvalArgs {
    EvalArgs {
        arrangements,
        first: 0,
        seed: 7,
        noise: 0.005,
        particles: 400,
        distractor_cups,
        skills: root().join("skills"),
        trees: root().join("trees"),
        jobs: 2,
        pour_only: true,
        progress: None,
        trace_dir: None,
    }
}

#[test]
fn three_seeded_arrangements_grasp_the_bottle_and_pour_into_the_cup() {
    let args = eval_args(3, 0);
    let summary = evaluate(&args).unwrap();
    assert_eq!(summary.results.len(), 3);
    assert_eq!(summary.grasp_successes, 3, "{summary:#?}");
    for r in &summary.results {
        assert!((0.40..=0.60).contains(&r.bottle_xy[0]) && (0.10..=0.30).contains(&r.bottle_xy[1]));
        assert!((0.40..=0.60).contains(&r.cup_xy[0]) && (-0.30..=-0.10).contains(&r.cup_xy[1]));
        assert_eq!(r.total, 400);
        assert!(r.in_cup <= r.poured || r.poured == 0);
        // Neither the arm's links nor the bottle ever touch the cup (the pour path keeps the
        // bottle 1.9 cm clear of it, docs/skills.md).
        assert_eq!(r.cup_impulse_arm, 0.0, "{r:#?}");
        assert!(!r.cup_hit && !r.bottle_touched_cup, "{r:#?}");
        assert_eq!(r.cup_impulse_bottle, 0.0, "{r:#?}");
        // The pour reaches its goal: the bottle at 120° (±2°), the mouth 3 cm upstream of the
        // cup axis and 4.8 cm above the rim (±5 mm), and the §5 rule holds: at least 10 % of
        // the balls leave the bottle and at least 90 % of those land in the cup.
        let tilt = r.bottle_tilt_rad.unwrap().to_degrees();
        assert!((118.0..=122.0).contains(&tilt), "{r:#?}");
        let mouth = r.mouth_from_rim_m.unwrap();
        assert!(mouth[0].abs() <= 0.005, "{r:#?}");
        assert!((0.025..=0.035).contains(&mouth[1]), "{r:#?}");
        assert!((0.043..=0.053).contains(&mouth[2]), "{r:#?}");
        assert!(r.poured >= 40, "{r:#?}");
        assert!(r.in_cup as f64 >= 0.9 * r.poured as f64, "{r:#?}");
        assert!(r.pour_success, "{r:#?}");
    }
    assert_eq!(summary.pour_successes, 3, "{summary:#?}");
    // Seeded: an arrangement depends only on `seed` and its index, so arrangement 2 run
    // alone (`--first 2 --arrangements 1`) gives the same outcome.
    let again = evaluate(&EvalArgs {
        arrangements: 1,
        first: 2,
        ..args
    })
    .unwrap();
    let key = |r: &hoi_bt::commands::skill_eval::ArrangementResult| {
        (
            r.index,
            r.poured,
            r.in_cup,
            r.grasped,
            r.bottle_xy,
            r.cup_xy,
        )
    };
    let third = summary.results.iter().find(|r| r.index == 2).unwrap();
    assert_eq!(key(third), key(&again.results[0]));
}

/// `--distractor-cups 2` on 2 seeded arrangements (seed 7, the notes' 400 balls,
/// `--pour-only`): the distractors stand on the table apart from every cup and the bottle, the
/// skills keep clear of them — no contact the physics reports between a distractor and the
/// arm, the bottle or the target cup, and at least 2 cm between the arm's and the bottle's
/// shapes and any distractor — and every pour still passes the §5 rule.
#[test]
fn with_two_distractor_cups_the_pours_keep_clear_of_them() {
    let args = eval_args(2, 2);
    let summary = evaluate(&args).unwrap();
    assert_eq!(summary.results.len(), 2);
    assert_eq!(summary.distractor_cups, 2);
    for r in &summary.results {
        assert_eq!(r.distractors_xy.len(), 2, "{r:#?}");
        let dist = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
        for (i, d) in r.distractors_xy.iter().enumerate() {
            assert!(
                (0.35..=0.70).contains(&d[0]) && (-0.45..=0.45).contains(&d[1]),
                "{r:#?}"
            );
            assert!(
                dist(*d, r.cup_xy) >= 0.12 && dist(*d, r.bottle_xy) >= 0.11,
                "{r:#?}"
            );
            for e in &r.distractors_xy[i + 1..] {
                assert!(dist(*d, *e) >= 0.12, "{r:#?}");
            }
        }
        assert!(r.grasped, "{r:#?}");
        assert!(!r.distractor_contact, "{r:#?}");
        assert_eq!(r.distractor_impulse_arm, 0.0, "{r:#?}");
        assert_eq!(r.distractor_impulse_objects, 0.0, "{r:#?}");
        let clearance = r.min_clearance_m.unwrap();
        assert!(clearance >= 0.02, "{r:#?}");
        assert!(!r.cup_hit && !r.bottle_touched_cup, "{r:#?}");
        assert!(r.pour_success, "{r:#?}");
    }
    assert_eq!(summary.distractor_contacts, 0);
    assert_eq!(summary.grasp_successes, 2);
    assert_eq!(summary.pour_successes, 2);
}

/// The whole skill set, return included (not `--pour-only`), on seed 1's arrangement 13 (the
/// straight way back to the bottle's place passes 8 cm from the cup's axis; 100 balls: what
/// is poured does not matter here): the return keeps clear of the cup it just filled. It used to except the
/// target from `avoid` as the way to the cup does, and the bottle's bottom, 15 cm below the
/// grasp, brushed the cup's rim (0.33 N·s) on the way back.
#[test]
fn the_return_keeps_clear_of_the_cup_just_filled() {
    let summary = evaluate(&EvalArgs {
        arrangements: 1,
        first: 13,
        seed: 1,
        particles: 100,
        jobs: 1,
        pour_only: false,
        ..eval_args(1, 0)
    })
    .unwrap();
    let r = &summary.results[0];
    assert_eq!(r.index, 13);
    assert!(r.grasped, "{r:#?}");
    assert!(!r.bottle_touched_cup && !r.cup_hit, "{r:#?}");
    assert_eq!(r.cup_impulse_bottle, 0.0, "{r:#?}");
    assert_eq!(r.cup_impulse_arm, 0.0, "{r:#?}");
    assert_eq!(
        r.tree_status, "Success",
        "placed, released and home: {r:#?}"
    );
}

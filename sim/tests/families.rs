//! Scene families (issue 18): every family draws valid scenes, within the stated ranges, that
//! read back through the scenario loader unchanged; the areas they place objects in are
//! within the arm's reach for the grasp and the pour.

// Helpers outside test functions are test code too.
#![allow(clippy::unwrap_used)]

use hoi_robot::kinematics::IkError;
use hoi_robot::{PandaKinematics, Pose, panda_home};
use hoi_sim::families::{
    BOTTLE_AREA, CUP_AREA, FAMILIES, MAX_GENERATED_S, PLACEMENT_JITTER_M, SPEED_RANGE, generate,
};
use hoi_sim::human::HumanAction;
use hoi_sim::scenario::{ObjectKind, Scenario};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};

const SEEDS: u64 = 50;

fn within(v: f64, range: [f64; 2]) -> bool {
    v >= range[0] - 1e-9 && v <= range[1] + 1e-9
}

#[test]
fn every_family_generates_valid_scenes_for_50_seeds() {
    for family in &FAMILIES {
        for seed in 0..SEEDS {
            let scenario = generate(family.name, seed, None)
                .unwrap_or_else(|e| panic!("{} seed {seed}: {e}", family.name));
            let what = format!("{} seed {seed}", family.name);
            // Through the loader, as `hoi-bt run --scenario` reads it.
            let text = scenario.to_yaml().unwrap();
            let back = Scenario::from_yaml(&text).unwrap_or_else(|e| panic!("{what}: {e}"));
            assert_eq!(back, scenario, "{what}");
            assert_eq!(back.family.as_deref(), Some(family.name), "{what}");
            assert_eq!(back.expect, Some(back.expectation()), "{what}");
            assert!(
                scenario.duration_s > 0.0 && scenario.duration_s <= MAX_GENERATED_S,
                "{what}: {} s",
                scenario.duration_s
            );
            for o in &scenario.objects {
                let area = match o.kind {
                    ObjectKind::Cup => CUP_AREA,
                    _ => BOTTLE_AREA,
                };
                assert!(
                    within(o.at[0], area.0) && within(o.at[1], area.1),
                    "{what}: {} at {:?}",
                    o.name,
                    o.at
                );
                assert_eq!(o.jitter, [PLACEMENT_JITTER_M; 2], "{what}");
            }
            assert!(!scenario.humans.is_empty(), "{what}");
            for h in &scenario.humans {
                for a in &h.script {
                    if let HumanAction::WalkTo { speed, .. } | HumanAction::Approach { speed, .. } =
                        a
                    {
                        assert!(within(*speed, SPEED_RANGE), "{what}: speed {speed}");
                    }
                }
                // Starts around the table, not at it.
                let start = nalgebra::Vector2::new(h.start[0], h.start[1]);
                assert!(start.norm() >= 1.5, "{what}: start {:?}", h.start);
            }
        }
    }
}

#[test]
fn the_expectation_of_each_family_is_what_docs_scenarios_md_says() {
    for seed in 0..SEEDS {
        let pours = |name: &str| {
            let s = generate(name, seed, None).unwrap();
            let e = s.expectation();
            assert_eq!(
                e.served.len() + e.unserved.len(),
                s.objects
                    .iter()
                    .filter(|o| o.kind == ObjectKind::Cup)
                    .count()
            );
            e.pours
        };
        for name in ["take-one", "cups", "hesitate-return"] {
            assert_eq!(pours(name), 1, "{name} {seed}");
        }
        for name in ["two-in-turn", "two-at-once"] {
            assert_eq!(pours(name), 2, "{name} {seed}");
        }
        for name in [
            "put-back",
            "approach-leave",
            "pass-by",
            "carry-away",
            "watch",
        ] {
            assert_eq!(pours(name), 0, "{name} {seed}");
        }
        let cups = generate("cups", seed, None).unwrap();
        let n = cups.objects.len() - 1;
        assert!((2..=3).contains(&n), "{n}");
    }
}

#[test]
fn the_stream_keeps_people_arriving_for_its_duration() {
    for (seed, duration) in [(0, 120.0), (1, 600.0), (2, 3600.0)] {
        let s = generate("stream", seed, Some(duration)).unwrap();
        assert_eq!(s.duration_s, duration);
        let back = Scenario::from_yaml(&s.to_yaml().unwrap()).unwrap();
        assert_eq!(back, s);
        let pours = s.expectation().pours;
        // A turn takes about 40–60 s.
        let least = (duration / 80.0).floor() as usize;
        assert!(pours >= least.max(1), "{duration} s: {pours} turns");
        assert!(s.humans.len() <= 3);
    }
}

/// `offset` composed onto an upright object at `at` on the 0.2 m table (centre height `half`).
fn target(at: [f64; 2], half: f64, offset: [f64; 7]) -> Pose {
    let goal = Isometry3::translation(at[0], at[1], 0.2 + half);
    let q = UnitQuaternion::from_quaternion(Quaternion::new(
        offset[3], offset[4], offset[5], offset[6],
    ));
    let offset = Isometry3::from_parts(Translation3::new(offset[0], offset[1], offset[2]), q);
    Pose::from_isometry(&(goal * offset))
}

fn reachable(kinematics: &PandaKinematics, pose: &Pose) -> bool {
    match kinematics.inverse(pose, &panda_home()) {
        Ok(_) => true,
        // As `SafetyLimits::check_target` counts it.
        Err(IkError::NotConverged {
            position_m,
            angle_rad,
        }) => {
            position_m <= hoi_robot::safety::IK_NEAR_MISS_M
                && angle_rad <= hoi_robot::safety::IK_NEAR_MISS_RAD
        }
        Err(_) => false,
    }
}

#[test]
fn the_placement_areas_are_within_reach_of_the_grasp_and_the_pour() {
    // The offsets of trees/pour-skills.xml: grab_bottle, move_to_cup and pour.
    const GRAB: [f64; 7] = [0.0, 0.0, 0.065, 0.353553, 0.612372, 0.612372, -0.353553];
    const OVER_CUP: [f64; 7] = [0.0, 0.11, 0.1305, 0.353553, 0.612372, 0.612372, -0.353553];
    const POUR: [f64; 7] = [
        0.0, 0.0469, 0.1027, 0.353553, -0.612372, -0.612372, -0.353553,
    ];
    let kinematics = PandaKinematics::new();
    let j = PLACEMENT_JITTER_M;
    let grid = |area: ([f64; 2], [f64; 2])| {
        let mut out = Vec::new();
        for i in 0..=2 {
            for k in 0..=2 {
                let x = area.0[0] - j + (area.0[1] - area.0[0] + 2.0 * j) * f64::from(i) / 2.0;
                let y = area.1[0] - j + (area.1[1] - area.1[0] + 2.0 * j) * f64::from(k) / 2.0;
                out.push([x, y]);
            }
        }
        out
    };
    let bottle_half = hoi_sim::CylinderSpec::liquid_bottle().height / 2.0;
    let cup_half = hoi_sim::CylinderSpec::cup().height / 2.0;
    let mut unreachable = Vec::new();
    for at in grid(BOTTLE_AREA) {
        if !reachable(&kinematics, &target(at, bottle_half, GRAB)) {
            unreachable.push(format!("grasp at {at:?}"));
        }
    }
    for at in grid(CUP_AREA) {
        for (name, offset) in [("over the cup", OVER_CUP), ("pour", POUR)] {
            let pose = target(at, cup_half, offset);
            let inside = hoi_robot::WorkspaceBox::default().contains(&pose.position);
            if !inside || !reachable(&kinematics, &pose) {
                unreachable.push(format!("{name} at {at:?}"));
            }
        }
    }
    assert!(unreachable.is_empty(), "{unreachable:#?}");
}

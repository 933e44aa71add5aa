//! Scripted humans, ground-truth labels, activity intervals and seeded trials (issue 5).

// Helpers outside test functions are test code too.
#![allow(clippy::unwrap_used)]

use hoi_sim::camera::PinholeCamera;
use hoi_sim::human::{HAND_RADIUS, HAND_REST_FORWARD, HAND_SPEED, HumanAction, TURN_RATE};
use hoi_sim::labels::{FrameRecord, NEXT_TO_DISTANCE};
use hoi_sim::scenario::Scenario;
use hoi_sim::{CylinderSpec, SimConfig, SimWorld};
use nalgebra::{Vector2, Vector3};

fn world(name: &str, seed: u64) -> (Scenario, SimWorld) {
    let scenario = Scenario::builtin(name).unwrap().unwrap();
    let world = SimWorld::from_scenario(
        &scenario,
        SimConfig {
            seed,
            ..SimConfig::default()
        },
    )
    .unwrap();
    (scenario, world)
}

/// First time (s) each (human track id, object track id, predicate) holds, stepping until `until_s`.
fn onsets(world: &mut SimWorld, until_s: f64) -> Vec<(u32, u32, String, f64)> {
    let mut seen: Vec<(u32, u32, String, f64)> = Vec::new();
    while world.time_s() < until_s {
        world.step();
        for l in world.labels() {
            if !seen
                .iter()
                .any(|(h, o, i, _)| *h == l.human && *o == l.object && *i == l.interaction)
            {
                seen.push((l.human, l.object, l.interaction, world.time_s()));
            }
        }
    }
    seen
}

fn onset(
    onsets: &[(u32, u32, String, f64)],
    human: u32,
    object: u32,
    interaction: &str,
) -> Option<f64> {
    onsets
        .iter()
        .find(|(h, o, i, _)| *h == human && *o == object && i == interaction)
        .map(|x| x.3)
}

/// When walking straight from `start` toward `target` at `speed` first comes within `radius` of `c`.
fn first_within(
    start: Vector2<f64>,
    target: Vector2<f64>,
    speed: f64,
    c: Vector2<f64>,
    radius: f64,
) -> f64 {
    let d = (target - start).normalize();
    let w = start - c;
    // |w + d s|² = r²  →  s² + 2 (w·d) s + |w|² − r² = 0
    let b = w.dot(&d);
    let s = -b - (b * b - (w.norm_squared() - radius * radius)).sqrt();
    s / speed
}

/// Expected (next_to, hold) onsets for a human whose script is `[wait?], approach, reach, grab`.
fn expected_onsets(
    scenario: &Scenario,
    world: &SimWorld,
    human: usize,
    cup_index: usize,
) -> (f64, f64) {
    let script = &scenario.humans[human];
    let start = Vector2::new(script.start[0], script.start[1]);
    let cup = world
        .object_pose(&scenario.objects[cup_index].name)
        .unwrap()
        .position;
    let c = Vector2::new(cup.x, cup.y);
    let mut delay = 0.0;
    let mut approach = None;
    for a in &script.script {
        match a {
            HumanAction::Wait { seconds } if approach.is_none() => delay += seconds,
            HumanAction::Approach {
                distance, speed, ..
            } if approach.is_none() => approach = Some((*distance, *speed)),
            _ => {}
        }
    }
    let (distance, speed) = approach.unwrap();
    let target = Vector2::new(c.x + distance, c.y);
    let next_to = delay + first_within(start, target, speed, c, NEXT_TO_DISTANCE);
    let walk = (target - start).norm() / speed;
    // The hand rests 0.25 m in front (−x at the start, facing the table) and is carried along.
    let hand = Vector3::new(target.x - HAND_REST_FORWARD, target.y, 1.0);
    let grasp = Vector3::new(c.x + CylinderSpec::cup().radius + HAND_RADIUS, c.y, cup.z);
    // Arrived, the human turns from the walking direction to face the cup at TURN_RATE.
    let walking = (target - start).y.atan2((target - start).x);
    let facing = (c.y - target.y).atan2(c.x - target.x);
    let turn = (facing - walking + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
        - std::f64::consts::PI;
    let hold = delay + walk + turn.abs() / TURN_RATE + (grasp - hand).norm() / HAND_SPEED;
    (next_to, hold)
}

#[test]
fn approach_grab_labels_next_to_and_hold_at_the_scripted_times() {
    let (scenario, mut world) = world("approach-grab", 1);
    let (next_to, hold) = expected_onsets(&scenario, &world, 0, 1);
    let seen = onsets(&mut world, hold + 0.5);
    let got_next_to = onset(&seen, 101, 2, "next_to").unwrap();
    let got_hold = onset(&seen, 101, 2, "hold").unwrap();
    eprintln!(
        "next_to {got_next_to:.3} (expected {next_to:.3}), hold {got_hold:.3} (expected {hold:.3})"
    );
    assert!((got_next_to - next_to).abs() <= 0.1);
    assert!((got_hold - hold).abs() <= 0.1);
    assert!(
        got_next_to >= 8.0,
        "a 6-frame, 1 fps model needs 8 s before the cup"
    );
    assert_eq!(
        onset(&seen, 101, 1, "hold"),
        None,
        "the bottle is never held by the human"
    );
}

#[test]
fn two_humans_each_take_their_own_cup_at_their_scripted_times() {
    let (scenario, mut world) = world("two-humans", 2);
    let e1 = expected_onsets(&scenario, &world, 0, 1);
    let e2 = expected_onsets(&scenario, &world, 1, 2);
    let seen = onsets(&mut world, e1.1.max(e2.1) + 0.5);
    for (human, cup, (next_to, hold)) in [(101, 2, e1), (102, 3, e2)] {
        let n = onset(&seen, human, cup, "next_to").unwrap();
        let h = onset(&seen, human, cup, "hold").unwrap();
        eprintln!("human {human}: next_to {n:.3}/{next_to:.3}, hold {h:.3}/{hold:.3}");
        assert!((n - next_to).abs() <= 0.1 && (h - hold).abs() <= 0.1);
        assert!(n >= 8.0);
    }
    assert_eq!(onset(&seen, 101, 3, "hold"), None);
    assert_eq!(onset(&seen, 102, 2, "hold"), None);
}

#[test]
fn a_passer_by_is_never_next_to_the_cup_and_a_leaver_holds_nothing() {
    let (_, mut pass) = world("pass-by", 3);
    let seen = onsets(&mut pass, 12.0);
    // Walking past, they may watch the cup or walk towards it for a while; never next to it.
    assert!(
        seen.iter()
            .all(|(_, _, i, _)| i != "next_to" && i != "hold"),
        "{seen:?}"
    );
    let (scenario, mut leave) = world("approach-then-leave", 3);
    let (next_to, _) = expected_onsets(&scenario, &leave, 0, 1);
    let seen = onsets(&mut leave, 20.0);
    let n = onset(&seen, 101, 2, "next_to").unwrap();
    assert!((n - next_to).abs() <= 0.1 && n >= 8.0);
    assert!(seen.iter().all(|(_, _, i, _)| i != "hold"));
    // Walked off again: no longer next to the cup at the end.
    assert!(
        leave
            .labels()
            .iter()
            .all(|l| !matches!(l.interaction.as_str(), "next_to" | "hold" | "towards")),
        "{:?}",
        leave.labels()
    );
}

#[test]
fn activity_intervals_add_up_to_the_episode_length() {
    let (_, mut world) = world("approach-grab", 4);
    world.run_for(12.0);
    let (humans, robot) = world.activity_intervals();
    for intervals in humans
        .iter()
        .map(|(_, iv)| iv)
        .chain(std::iter::once(&robot))
    {
        assert_eq!(intervals.first().unwrap().start_s, 0.0);
        for pair in intervals.windows(2) {
            assert_eq!(pair[0].end_s, pair[1].start_s);
        }
        let total: f64 = intervals.iter().map(|i| i.end_s - i.start_s).sum();
        assert!(
            (total - world.time_s()).abs() < 1e-9,
            "{total} vs {}",
            world.time_s()
        );
    }
    let kinds: Vec<_> = humans[0].1.iter().map(|i| i.activity).collect();
    assert_eq!(kinds[0], hoi_sim::human::Activity::Walking);
    assert!(kinds.contains(&hoi_sim::human::Activity::Reaching));
}

fn records(seed: u64) -> (Vec<String>, Vec<f64>) {
    let (scenario, mut world) = world("approach-grab", seed);
    let camera = PinholeCamera::default_view();
    let xs = scenario
        .objects
        .iter()
        .map(|o| world.object_pose(&o.name).unwrap().position.x)
        .collect();
    let mut lines = Vec::new();
    for frame in 0..30 {
        world.run_for(0.1);
        let record = FrameRecord {
            frame,
            observation: world.observe(&camera),
            labels: world.labels(),
        };
        lines.push(record.to_json_line().unwrap());
    }
    (lines, xs)
}

#[test]
fn the_same_seed_gives_identical_records_and_other_seeds_other_placements() {
    let (a, xa) = records(11);
    let (b, xb) = records(11);
    assert_eq!(a, b);
    let (_, xc) = records(12);
    assert_ne!(xa, xc);
    assert_eq!(xa, xb);
    assert!(a[0].contains("\"class\":\"person\""), "{}", a[0]);
    assert!(a[0].contains("\"hand_height_m\":1.0"), "{}", a[0]);
}

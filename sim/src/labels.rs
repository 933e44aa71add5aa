//! Ground-truth human–object interaction labels, computed every frame for every human–object
//! pair by these rules (VidHOI predicate names):
//!
//! - `next_to`: the horizontal distance between the human's torso axis and the object's axis is
//!   at most [`NEXT_TO_DISTANCE`] (0.6 m: standing at the table in front of it);
//! - `hold`: the object is attached to the human's hand (from the scripted `grab` until
//!   `release`);
//! - `carry`: `hold` while the human walks (a `walk_to`/`approach` step is running);
//! - `towards` / `away`: the human walks (as above) and the object lies within
//!   [`MOTION_CONE_RAD`] (45°) of the walking direction (`towards`) or of its opposite (`away`),
//!   farther than [`NEXT_TO_DISTANCE`] (once next to it, walking on is not "towards" it);
//! - `watch`: the object is within [`WATCH_DISTANCE`] (3 m) and within [`WATCH_CONE_RAD`] (30°)
//!   of the human's heading (people face where they walk and what they reach for);
//! - `in_front_of` / `behind`: as seen from the robot's base (where its camera is), the human's
//!   torso axis is within [`OCCLUSION_LATERAL`] (0.35 m) of the line from the base to the object,
//!   and nearer to the base than the object by at least [`DEPTH_MARGIN`] (0.1 m)
//!   (`in_front_of`) or farther by at least that much (`behind`).
//!
//! VidHOI's other spatial predicates never hold for a human subject and an object on the
//! table in this world (`above`, `beneath`, `inside`: nobody stands on, under or in a table
//! object), and its action predicates other than `hold`, `carry` and `watch` are not produced.

use nalgebra::{Isometry3, Vector2, Vector3};
use serde::Serialize;

use crate::camera::{Observation, class_of};
use crate::human::{GRAB_REACH, HAND_RADIUS, Human, HumanAction};
use crate::world::{SimWorld, human_track_id};

/// Largest torso–object horizontal distance for `next_to` (m).
pub const NEXT_TO_DISTANCE: f64 = 0.6;
/// Half-angle of the cone around the walking direction for `towards` / `away` (rad).
pub const MOTION_CONE_RAD: f64 = std::f64::consts::FRAC_PI_4;
/// Largest torso–object horizontal distance for `watch` (m).
pub const WATCH_DISTANCE: f64 = 3.0;
/// Half-angle of the cone around the heading for `watch` (rad).
pub const WATCH_CONE_RAD: f64 = std::f64::consts::PI / 6.0;
/// Largest distance of the torso axis from the base–object line for `in_front_of` / `behind` (m).
pub const OCCLUSION_LATERAL: f64 = 0.35;
/// Smallest depth difference (along the base–object line) for `in_front_of` / `behind` (m).
pub const DEPTH_MARGIN: f64 = 0.1;

/// One ground-truth interaction.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct HoiLabel {
    /// Track id of the human.
    pub human: u32,
    /// Track id of the object.
    pub object: u32,
    /// Class of the object.
    pub object_class: String,
    /// The predicate (`next_to`, `hold`).
    pub interaction: String,
}

/// Pose features of a person, as the camera reports them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PoseFeatures {
    /// Hand height above the floor (m).
    pub hand_height_m: f64,
    /// Horizontal distance from the torso axis to the hand (m).
    pub reach_m: f64,
}

/// One line of a `hoi-bt sim --record` file: a frame's observation and its labels.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameRecord {
    /// Frame number.
    pub frame: u64,
    /// The camera's observation.
    pub observation: Observation,
    /// Ground-truth labels of the frame.
    pub labels: Vec<HoiLabel>,
}

impl FrameRecord {
    /// The record as one JSON line (no trailing newline).
    pub fn to_json_line(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string(self)
    }
}

/// Ground-truth labels of a world state given by its humans and object poses (the rules
/// above; object track ids are the index in `objects` plus one).
pub fn labels_of(humans: &[Human], objects: &[ForecastObject]) -> Vec<HoiLabel> {
    let mut out = Vec::new();
    for human in humans {
        for (i, object) in objects.iter().enumerate() {
            let c = object.pose.translation.vector;
            let distance = (Vector2::new(c.x, c.y) - human.position).norm();
            let label = |interaction: &str| HoiLabel {
                human: human_track_id(human.id),
                object: i as u32 + 1,
                object_class: class_of(&object.name).to_owned(),
                interaction: interaction.to_owned(),
            };
            let object_xy = Vector2::new(c.x, c.y);
            let walking = matches!(
                human.action(),
                Some(HumanAction::WalkTo { .. } | HumanAction::Approach { .. })
            );
            let held = human.held.is_some_and(|(held, _)| held == i);
            let heading = Vector2::new(human.heading.cos(), human.heading.sin());
            let bearing = angle_between(&heading, &(object_xy - human.position));
            if distance <= NEXT_TO_DISTANCE {
                out.push(label("next_to"));
            }
            if held {
                out.push(label("hold"));
                if walking {
                    out.push(label("carry"));
                }
            }
            if walking && !held && distance > NEXT_TO_DISTANCE {
                if bearing <= MOTION_CONE_RAD {
                    out.push(label("towards"));
                } else if bearing >= std::f64::consts::PI - MOTION_CONE_RAD {
                    out.push(label("away"));
                }
            }
            if !held && distance <= WATCH_DISTANCE && bearing <= WATCH_CONE_RAD {
                out.push(label("watch"));
            }
            if let Some(depth) = depth_from_base(&human.position, &object_xy) {
                if depth <= -DEPTH_MARGIN {
                    out.push(label("in_front_of"));
                } else if depth >= DEPTH_MARGIN {
                    out.push(label("behind"));
                }
            }
        }
    }
    out
}

/// The angle between two horizontal directions (rad, 0..π); π when one of them is zero.
fn angle_between(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    let n = a.norm() * b.norm();
    if n < 1e-12 {
        return std::f64::consts::PI;
    }
    (a.dot(b) / n).clamp(-1.0, 1.0).acos()
}

/// How much farther from the robot's base (the origin) the human stands than the object, along
/// the base–object line (m), when the human is within [`OCCLUSION_LATERAL`] of that line;
/// `None` when the human is off the line of sight.
fn depth_from_base(human: &Vector2<f64>, object: &Vector2<f64>) -> Option<f64> {
    let d = object.norm();
    if d < 1e-9 {
        return None;
    }
    let axis = object / d;
    let along = human.dot(&axis);
    let lateral = (human - axis * along).norm();
    (along > 0.0 && lateral <= OCCLUSION_LATERAL).then_some(along - d)
}

/// An object as the forecast moves it: its name, pose and radius.
#[derive(Debug, Clone)]
pub struct ForecastObject {
    /// The world's name of the object (`cup#1`, `bottle`).
    pub name: String,
    /// Its centre pose.
    pub pose: Isometry3<f64>,
    /// Its radius (m), for the hand's grasp point.
    pub radius: f64,
    /// Liquid balls inside it now (a forecast keeps this count).
    pub particles: usize,
}

/// Step of the forecast's kinematic integration (s).
pub const FORECAST_DT: f64 = 0.005;

/// The ground truth of the next `horizon_s` seconds, as the humans' scripts will make it:
/// labels sampled every `sample_s` seconds after `world.time_s()` (the first sample at
/// `now + sample_s`), as `(time_s, labels)`.
///
/// The humans' scripts are replayed kinematically — the same rules as the world's own
/// stepping (walking, reaching, grabbing within [`GRAB_REACH`], carrying what is held) with a
/// [`FORECAST_DT`] step — over objects that stay where they are unless a human carries them.
/// What the robot will do is not forecast: containers keep their current fill, so a
/// `wait_until_filled` ends only by its timeout (or at once when already filled). This is
/// what the `sim-oracle` perception source needs for its horizons τ > 0: the state at t + τ.
pub fn forecast_labels(
    world: &SimWorld,
    horizon_s: f64,
    sample_s: f64,
) -> Vec<(f64, Vec<HoiLabel>)> {
    let mut humans: Vec<Human> = world.humans().to_vec();
    let mut objects: Vec<ForecastObject> = world
        .object_names()
        .into_iter()
        .filter_map(|name| {
            Some(ForecastObject {
                name: name.to_owned(),
                pose: world.object_pose(name)?.to_isometry(),
                radius: world.object_spec(name)?.radius,
                particles: world.particles_inside(name).unwrap_or(0),
            })
        })
        .collect();
    let start = world.time_s();
    let mut out = Vec::new();
    if !(horizon_s.is_finite() && sample_s.is_finite() && sample_s > 0.0) {
        return out;
    }
    let steps_per_sample = (sample_s / FORECAST_DT).round().max(1.0) as usize;
    let samples = (horizon_s / sample_s).ceil().max(0.0) as usize;
    let mut t = start;
    for _ in 0..samples {
        for _ in 0..steps_per_sample {
            for h in &mut humans {
                step_human(h, &mut objects, t, FORECAST_DT);
            }
            t += FORECAST_DT;
        }
        out.push((t, labels_of(&humans, &objects)));
    }
    out
}

fn grasp_point(object: &ForecastObject, human: &Human) -> Vector3<f64> {
    let c = object.pose.translation.vector;
    let toward = Vector2::new(human.position.x - c.x, human.position.y - c.y);
    let dir = if toward.norm() > 1e-9 {
        toward.normalize()
    } else {
        Vector2::x()
    };
    let r = object.radius + HAND_RADIUS;
    Vector3::new(c.x + dir.x * r, c.y + dir.y * r, c.z)
}

/// One kinematic step of a human's script (the world's `step_humans`, without physics).
fn step_human(h: &mut Human, objects: &mut [ForecastObject], now: f64, dt: f64) {
    let index =
        |objects: &[ForecastObject], name: &str| objects.iter().position(|o| o.name == name);
    for _ in 0..8 {
        let Some(action) = h.action().cloned() else {
            break;
        };
        let elapsed = now - h.step_started_s;
        let (done, instant) = match &action {
            HumanAction::WalkTo { x, y, speed } => {
                (h.walk_toward(&Vector2::new(*x, *y), *speed, dt), false)
            }
            HumanAction::Approach {
                object,
                distance,
                speed,
                side,
            } => match index(objects, object) {
                Some(i) => {
                    let c = objects[i].pose.translation.vector;
                    let target = side.stand_point(Vector2::new(c.x, c.y), *distance);
                    // Arrived: turn to face the object, as the world's human does.
                    let done = h.walk_toward(&target, *speed, dt)
                        && h.turn_toward((c.y - h.position.y).atan2(c.x - h.position.x), dt);
                    (done, false)
                }
                None => (true, false),
            },
            HumanAction::Wait { seconds } => (elapsed + dt > *seconds, false),
            HumanAction::Reach { object } => match index(objects, object) {
                Some(i) => {
                    let target = grasp_point(&objects[i], h);
                    (h.move_hand_toward(&target, dt), false)
                }
                None => (true, false),
            },
            HumanAction::Grab { object } => {
                if let Some(i) = index(objects, object) {
                    let within = (grasp_point(&objects[i], h) - h.hand).norm() <= GRAB_REACH;
                    if within && h.held.is_none() {
                        h.take_hold(i, h.hand_pose().inverse() * objects[i].pose);
                    }
                }
                (true, true)
            }
            HumanAction::Release => {
                h.let_go();
                (true, true)
            }
            HumanAction::PutBack => match h.put_back_target() {
                Some(target) => {
                    let there = h.move_hand_toward(&target, dt);
                    if there {
                        h.let_go();
                    }
                    (there, false)
                }
                None => (true, false),
            },
            HumanAction::Retract => {
                let rest = h.hand_rest();
                (h.move_hand_toward(&rest, dt), false)
            }
            HumanAction::WaitUntilFilled {
                object,
                particles,
                timeout_s,
            } => {
                let filled =
                    index(objects, object).is_some_and(|i| objects[i].particles >= *particles);
                (filled || elapsed + dt > *timeout_s, false)
            }
        };
        if !done {
            break;
        }
        h.step += 1;
        h.step_started_s = now;
        if !instant {
            break;
        }
    }
    if let Some((i, in_hand)) = h.held {
        if let Some(o) = objects.get_mut(i) {
            o.pose = h.hand_pose() * in_hand;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;
    use crate::world::SimConfig;

    fn cup_at(x: f64, y: f64) -> ForecastObject {
        ForecastObject {
            name: "cup#1".to_owned(),
            pose: Isometry3::translation(x, y, 0.25),
            radius: 0.04,
            particles: 0,
        }
    }

    fn predicates(human: &Human, object: &ForecastObject) -> Vec<String> {
        labels_of(std::slice::from_ref(human), std::slice::from_ref(object))
            .into_iter()
            .map(|l| l.interaction)
            .collect()
    }

    #[test]
    fn spatial_predicates_follow_their_rules() {
        let cup = cup_at(0.6, 0.0);
        let walk = |x: f64, y: f64| HumanAction::WalkTo { x, y, speed: 0.5 };
        // Walking straight at the cup from 3 m: towards it, watching it, behind it (from the base).
        let h = Human::new(
            1,
            Vector2::new(3.6, 0.0),
            std::f64::consts::PI,
            vec![walk(1.1, 0.0)],
        );
        assert_eq!(predicates(&h, &cup), ["towards", "watch", "behind"]);
        // Walking away from it: away, and no longer watching.
        let h = Human::new(1, Vector2::new(1.6, 0.0), 0.0, vec![walk(3.6, 0.0)]);
        assert_eq!(predicates(&h, &cup), ["away", "behind"]);
        // Standing at the table facing the cup: next_to, watch, behind; not towards (not walking).
        let h = Human::new(1, Vector2::new(1.1, 0.0), std::f64::consts::PI, vec![]);
        assert_eq!(predicates(&h, &cup), ["next_to", "watch", "behind"]);
        // Between the robot and the cup: in front of it; off the line of sight: neither.
        let h = Human::new(1, Vector2::new(0.3, 0.05), 0.0, vec![]);
        assert_eq!(predicates(&h, &cup), ["next_to", "watch", "in_front_of"]);
        let h = Human::new(
            1,
            Vector2::new(1.6, 1.5),
            std::f64::consts::FRAC_PI_2,
            vec![],
        );
        assert!(predicates(&h, &cup).is_empty());
        // Walking past, the cup abeam: neither towards nor away.
        let h = Human::new(1, Vector2::new(0.6, 1.5), 0.0, vec![walk(3.0, 1.5)]);
        assert!(predicates(&h, &cup).is_empty());
    }

    #[test]
    fn a_carried_cup_is_held_and_carried_not_approached() {
        let cup = cup_at(1.3, 0.0);
        let mut h = Human::new(
            1,
            Vector2::new(1.1, 0.0),
            0.0,
            vec![HumanAction::WalkTo {
                x: 3.6,
                y: 0.0,
                speed: 0.5,
            }],
        );
        h.held = Some((0, Isometry3::identity()));
        assert_eq!(
            predicates(&h, &cup),
            ["next_to", "hold", "carry", "in_front_of"]
        );
    }

    /// The forecast made at 4 s of approach-grab says what the world's labels are 1, 3 and
    /// 5 s later (the arm idles, so the humans' scripts alone decide).
    #[test]
    fn the_forecast_matches_the_world_later() {
        let scenario = Scenario::approach_grab().unwrap();
        let mut world = SimWorld::from_scenario(
            &scenario,
            SimConfig {
                seed: 3,
                ..SimConfig::default()
            },
        )
        .unwrap();
        world.run_for(7.0);
        let forecast = forecast_labels(&world, 5.0, 0.1);
        assert_eq!(forecast.len(), 50);
        let mut checked = 0;
        let mut positives = 0;
        for k in [9usize, 19, 29, 39, 49] {
            let (t, predicted) = &forecast[k];
            world.run_for(t - world.time_s());
            assert!((world.time_s() - t).abs() < 1e-6);
            let actual = world.labels();
            // Timing may differ by the forecast's coarser step: compare away from changes.
            let near_change = forecast[k.saturating_sub(1)].1 != *predicted
                || forecast.get(k + 1).is_some_and(|(_, l)| l != predicted);
            if !near_change {
                assert_eq!(&actual, predicted, "at {t} s");
                checked += 1;
                positives += actual.len();
            }
        }
        assert!(
            checked >= 3 && positives >= 2,
            "{checked} checked, {positives} labels"
        );
    }
}

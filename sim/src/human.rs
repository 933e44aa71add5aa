//! Scripted humans: a kinematic torso (capsule, solid: the arm can bump into it) and a kinematic
//! hand (a sensor ball: it never pushes objects), following a list of [`HumanAction`]s one after
//! the other.
//!
//! The torso walks at the scripted speed, turning to face where it goes at most [`TURN_RATE`]
//! (it keeps walking while it turns, so the walk takes as long as without turning); the hand
//! rests 0.25 m in front of the torso at 1.0 m height and moves at 0.5 m/s when reaching. A grabbed object becomes
//! kinematic and follows the hand rigidly until released (or put back where it was taken).

use nalgebra::{Isometry3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

/// Torso capsule radius (m).
pub const TORSO_RADIUS: f64 = 0.18;
/// Torso height (m), from the floor.
pub const TORSO_HEIGHT: f64 = 1.7;
/// Hand ball radius (m).
pub const HAND_RADIUS: f64 = 0.04;
/// Hand speed when reaching or retracting (m/s).
pub const HAND_SPEED: f64 = 0.5;
/// Hand rest position: this far in front of the torso axis (m) …
pub const HAND_REST_FORWARD: f64 = 0.25;
/// … at this height (m).
pub const HAND_REST_HEIGHT: f64 = 1.0;
/// A hand farther than this from an object's grasp point cannot grab it (m).
pub const GRAB_REACH: f64 = 0.03;
/// Fastest turn of the torso about the vertical (rad/s): 120°/s, a brisk turn (people walking
/// turn at about 90–180°/s). A held object turns with the hand frame, so this also bounds how
/// fast it swings: a 180° turn takes 1.5 s, not one step.
pub const TURN_RATE: f64 = 2.0 * std::f64::consts::PI / 3.0;

/// `angle` wrapped into (−π, π].
fn wrap_angle(angle: f64) -> f64 {
    let wrapped =
        (angle + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    if wrapped <= -std::f64::consts::PI {
        wrapped + std::f64::consts::TAU
    } else {
        wrapped
    }
}

/// One step of a human's script.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum HumanAction {
    /// Walk straight to a floor point (m) at `speed` (m/s).
    WalkTo {
        /// Target x (m).
        x: f64,
        /// Target y (m).
        y: f64,
        /// Walking speed (m/s).
        speed: f64,
    },
    /// Walk to `distance` m from an object's axis on one `side` of it (default `front`: +x,
    /// the human side of the table), then face it.
    Approach {
        /// Object name.
        object: String,
        /// Stand-off from the object's axis (m).
        distance: f64,
        /// Walking speed (m/s).
        speed: f64,
        /// Which side of the object to stand on.
        #[serde(default, skip_serializing_if = "ApproachSide::is_front")]
        side: ApproachSide,
    },
    /// Stand still for `seconds`.
    Wait {
        /// Duration (s).
        seconds: f64,
    },
    /// Move the hand to an object's grasp point (its centre, on the side facing the human).
    Reach {
        /// Object name.
        object: String,
    },
    /// Take hold of an object the hand has reached (no effect when it is out of reach).
    Grab {
        /// Object name.
        object: String,
    },
    /// Let go of the held object where it is.
    Release,
    /// Bring the held object back to where it was taken (the hand to where it grabbed it, at
    /// [`HAND_SPEED`]) and let go of it there; no effect without a held object.
    PutBack,
    /// Bring the hand back to its rest position.
    Retract,
    /// Stand still until `particles` liquid balls are in `object`, or `timeout_s` passed.
    WaitUntilFilled {
        /// The container.
        object: String,
        /// Balls needed.
        particles: usize,
        /// Longest wait (s).
        timeout_s: f64,
    },
}

/// The side of an object a human stands on after [`HumanAction::Approach`], in the robot's
/// base frame (the robot faces +x, across the table to the human side).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ApproachSide {
    /// +x of the object: across the table from the robot.
    #[default]
    Front,
    /// −y of the object: the robot's right.
    Right,
    /// +y of the object: the robot's left.
    Left,
}

impl ApproachSide {
    /// Whether this is the default side (so that scenario files leave it out).
    pub fn is_front(&self) -> bool {
        *self == Self::Front
    }

    /// The floor point `distance` m from an object's axis at `object` on this side.
    pub fn stand_point(self, object: Vector2<f64>, distance: f64) -> Vector2<f64> {
        let direction = match self {
            Self::Front => Vector2::x(),
            Self::Right => -Vector2::y(),
            Self::Left => Vector2::y(),
        };
        object + direction * distance
    }
}

/// What a human is doing, for the fluency metrics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Activity {
    /// Standing still, hands at rest or holding still.
    Idle,
    /// Walking.
    Walking,
    /// Moving the hand.
    Reaching,
    /// Waiting to be served.
    Waiting,
    /// The script is over.
    Done,
    /// The robot is moving (used for the robot's own intervals).
    Moving,
}

/// A time interval of one activity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ActivityInterval {
    /// Start (s).
    pub start_s: f64,
    /// End (s).
    pub end_s: f64,
    /// What was done.
    pub activity: Activity,
}

/// Intervals of one agent, kept gap-free: each new activity closes the previous interval.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ActivityLog {
    intervals: Vec<ActivityInterval>,
}

impl ActivityLog {
    /// Records `activity` from `time_s` on (merging with an equal running activity).
    pub fn record(&mut self, time_s: f64, activity: Activity) {
        match self.intervals.last_mut() {
            Some(last) if last.activity == activity => last.end_s = time_s,
            Some(last) => {
                last.end_s = time_s;
                self.intervals.push(ActivityInterval {
                    start_s: time_s,
                    end_s: time_s,
                    activity,
                });
            }
            None => self.intervals.push(ActivityInterval {
                start_s: 0.0,
                end_s: time_s,
                activity,
            }),
        }
    }

    /// The intervals so far, the last one ending at `now_s`.
    pub fn intervals(&self, now_s: f64) -> Vec<ActivityInterval> {
        let mut out = self.intervals.clone();
        if let Some(last) = out.last_mut() {
            last.end_s = now_s;
        }
        out
    }
}

/// The state of one scripted human.
#[derive(Debug, Clone)]
pub struct Human {
    /// Id from the scenario (track id `100 + id`).
    pub id: u32,
    /// Floor position of the torso axis (m).
    pub position: Vector2<f64>,
    /// Facing direction (rad about +z, 0 = +x).
    pub heading: f64,
    /// Hand centre in the world (m).
    pub hand: Vector3<f64>,
    /// The script.
    pub script: Vec<HumanAction>,
    /// Index of the running action.
    pub step: usize,
    /// When the running action began (s).
    pub step_started_s: f64,
    /// Index of the held object and its pose in the hand frame (hand position, heading).
    pub held: Option<(usize, Isometry3<f64>)>,
    /// Where the hand was when it took hold of the held object ([`HumanAction::PutBack`]
    /// brings it back there).
    pub grabbed_at: Option<Vector3<f64>>,
    /// Activity history.
    pub log: ActivityLog,
}

impl Human {
    /// A human standing at `position` facing `heading`, hand at rest.
    pub fn new(id: u32, position: Vector2<f64>, heading: f64, script: Vec<HumanAction>) -> Self {
        let mut h = Self {
            id,
            position,
            heading,
            hand: Vector3::zeros(),
            script,
            step: 0,
            step_started_s: 0.0,
            held: None,
            grabbed_at: None,
            log: ActivityLog::default(),
        };
        h.hand = h.hand_rest();
        h
    }

    /// Where the hand rests now.
    pub fn hand_rest(&self) -> Vector3<f64> {
        let f = Vector2::new(self.heading.cos(), self.heading.sin()) * HAND_REST_FORWARD;
        Vector3::new(
            self.position.x + f.x,
            self.position.y + f.y,
            HAND_REST_HEIGHT,
        )
    }

    /// Pose of the torso body (centre of the capsule).
    pub fn torso_pose(&self) -> Isometry3<f64> {
        Isometry3::new(
            Vector3::new(self.position.x, self.position.y, TORSO_HEIGHT / 2.0),
            Vector3::z() * self.heading,
        )
    }

    /// The hand frame: at the hand, turned with the torso.
    pub fn hand_pose(&self) -> Isometry3<f64> {
        Isometry3::new(self.hand, Vector3::z() * self.heading)
    }

    /// The running action, if the script is not over.
    pub fn action(&self) -> Option<&HumanAction> {
        self.script.get(self.step)
    }

    /// Turns toward `heading` (rad) by at most [`TURN_RATE`] × `dt`, the shorter way; true
    /// once facing it.
    pub fn turn_toward(&mut self, heading: f64, dt: f64) -> bool {
        let error = wrap_angle(heading - self.heading);
        let most = TURN_RATE * dt.max(0.0);
        if error.abs() <= most {
            self.heading = wrap_angle(heading);
            true
        } else {
            self.heading = wrap_angle(self.heading + most.copysign(error));
            false
        }
    }

    /// Walks toward `target`, turning toward it at most [`TURN_RATE`]; true once there.
    pub fn walk_toward(&mut self, target: &Vector2<f64>, speed: f64, dt: f64) -> bool {
        let d = target - self.position;
        let dist = d.norm();
        let step = speed.max(0.0) * dt;
        let before = self.position;
        let arrived = dist <= step || dist < 1e-9;
        if arrived {
            self.position = *target;
        } else {
            self.turn_toward(d.y.atan2(d.x), dt);
            self.position += d / dist * step;
        }
        // Walking carries the hand (and what it holds) along with the torso.
        let moved = self.position - before;
        self.hand += Vector3::new(moved.x, moved.y, 0.0);
        arrived
    }

    /// Takes hold of object `index`, whose pose in the hand frame is `in_hand`.
    pub fn take_hold(&mut self, index: usize, in_hand: Isometry3<f64>) {
        self.held = Some((index, in_hand));
        self.grabbed_at = Some(self.hand);
    }

    /// Lets go of the held object; returns its index.
    pub fn let_go(&mut self) -> Option<usize> {
        self.grabbed_at = None;
        self.held.take().map(|(index, _)| index)
    }

    /// Where [`HumanAction::PutBack`] moves the hand: where it took the held object.
    pub fn put_back_target(&self) -> Option<Vector3<f64>> {
        self.held.and(self.grabbed_at)
    }

    /// Moves the hand toward `target`; true once there.
    pub fn move_hand_toward(&mut self, target: &Vector3<f64>, dt: f64) -> bool {
        let d = target - self.hand;
        let dist = d.norm();
        let step = HAND_SPEED * dt;
        if dist <= step {
            self.hand = *target;
            return true;
        }
        self.hand += d / dist * step;
        false
    }

    /// Hand height above the floor and horizontal reach from the torso axis (m): the pose
    /// features the camera reports.
    pub fn pose_features(&self) -> (f64, f64) {
        let reach = (Vector2::new(self.hand.x, self.hand.y) - self.position).norm();
        (self.hand.z, reach)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn activity_intervals_cover_the_whole_time_without_gaps() {
        let mut log = ActivityLog::default();
        for tick in 0..=3000 {
            let t = f64::from(tick) * 1e-3;
            let a = if t < 1.0 {
                Activity::Walking
            } else if t < 2.0 {
                Activity::Reaching
            } else {
                Activity::Idle
            };
            log.record(t, a);
        }
        let iv = log.intervals(3.0);
        assert_eq!(iv.len(), 3);
        assert_eq!(iv[0].start_s, 0.0);
        for pair in iv.windows(2) {
            assert_eq!(pair[0].end_s, pair[1].start_s);
        }
        let total: f64 = iv.iter().map(|i| i.end_s - i.start_s).sum();
        assert!((total - 3.0).abs() < 1e-12);
        assert!((iv[1].start_s - 1.0).abs() < 1e-9);
    }

    #[test]
    fn walking_keeps_speed_and_faces_the_goal() {
        let mut h = Human::new(1, Vector2::new(3.0, 0.0), 0.0, vec![]);
        let mut ticks = 0;
        while !h.walk_toward(&Vector2::new(1.0, 0.0), 0.5, 1e-3) {
            ticks += 1;
        }
        // 2 m at 0.5 m/s: 4 s.
        assert!((ticks as f64 * 1e-3 - 4.0).abs() < 2e-3, "{ticks}");
        assert!((h.heading - std::f64::consts::PI).abs() < 1e-12);
        // The hand, at rest in front (+x) at the start, was carried along by the 2 m walk.
        assert!(
            (h.hand - Vector3::new(1.25, 0.0, 1.0)).norm() < 1e-9,
            "{}",
            h.hand
        );
    }

    #[test]
    fn turning_to_walk_back_takes_its_time_and_a_held_object_swings_gently() {
        // Facing +x with a cup held 10 cm in front of the hand, the human turns to walk to −x.
        let mut h = Human::new(1, Vector2::new(1.0, 0.0), 0.0, vec![]);
        let in_hand = Isometry3::translation(0.10, 0.0, 0.0);
        h.take_hold(0, in_hand);
        let dt = 1e-3;
        let frame_ticks = 100; // 0.1 s camera frames
        let mut cup = (h.hand_pose() * in_hand).translation.vector;
        let mut heading = h.heading;
        let mut turned_after = None;
        for tick in 1..=4000 {
            h.walk_toward(&Vector2::new(-1.0, 0.0), 0.5, dt);
            if turned_after.is_none() && (h.heading.abs() - std::f64::consts::PI).abs() < 1e-12 {
                turned_after = Some(f64::from(tick) * dt);
            }
            if tick % frame_ticks == 0 {
                let now = (h.hand_pose() * in_hand).translation.vector;
                let turned = wrap_angle(h.heading - heading).abs();
                assert!(
                    turned <= TURN_RATE * 0.1 + 1e-9,
                    "{:.1}° in one frame at tick {tick}",
                    turned.to_degrees()
                );
                // The walk carries it 5 cm per frame; the turn adds at most ω·r·Δt = 2.1 cm.
                let swing = (now - cup).norm();
                assert!(swing <= 0.05 + TURN_RATE * 0.1 * 0.10 + 1e-9, "{swing} m");
                cup = now;
                heading = h.heading;
            }
        }
        // 180° at 120°/s: 1.5 s, while walking on.
        let t = turned_after.unwrap();
        assert!((t - 1.5).abs() < 2e-3, "{t}");
    }

    #[test]
    fn a_turn_goes_the_shorter_way_across_the_wrap() {
        let mut h = Human::new(1, Vector2::zeros(), 170f64.to_radians(), vec![]);
        assert!(!h.turn_toward(-170f64.to_radians(), 0.01));
        // 1.2° on toward 180° (20° to go), not back the long way (340°).
        assert!(
            (h.heading - 171.2f64.to_radians()).abs() < 1e-9,
            "{}",
            h.heading
        );
        // 20° at 1.2° a step: 17 steps in all, the first made above.
        let mut steps = 2;
        while !h.turn_toward(-170f64.to_radians(), 0.01) {
            steps += 1;
        }
        assert_eq!(steps, 17);
        assert!((h.heading - (-170f64).to_radians()).abs() < 1e-12);
        assert!(
            (wrap_angle(3.0 * std::f64::consts::PI).abs() - std::f64::consts::PI).abs() < 1e-12
        );
    }
}

//! Scene families: named kinds of scenes, each drawn from a seed into a [`Scenario`]
//! (`hoi-bt scenario generate --family NAME --seed S`). docs/scenarios.md describes every
//! family and what the robot should do in it; the generated scene carries that as its
//! `expect:` block ([`Scenario::expectation`]).
//!
//! What every family draws from:
//! - walking speeds uniform in [`SPEED_RANGE`] (0.2–0.6 m/s);
//! - the bottle in [`BOTTLE_AREA`] and the cups in [`CUP_AREA`], within the table areas over
//!   which `hoi-bt skill eval` measured the grasp and the pour (docs/skills.md; the arm reaches
//!   every grasp, carry and pour pose there: `sim/tests/families.rs`), with gaps between
//!   objects for a hand and for the bottle held over a cup;
//! - starts and exits around the table: in front (across the table from the robot) and to
//!   either side, each path checked to keep the torso clear of the objects;
//! - people stand at a cup in front of it (+x) or at its side (−y, the robot's right);
//! - at most [`MAX_GENERATED_S`] of scene, except the `stream` family, which takes a duration.

use nalgebra::Vector2;
use thiserror::Error;

use crate::human::{ApproachSide, HumanAction, TORSO_RADIUS};
use crate::objects::CylinderSpec;
use crate::scenario::{
    HumanScript, MAX_DURATION_S, ObjectKind, ObjectPlacement, Scenario, SplitMix64,
};

/// Walking speeds (m/s).
pub const SPEED_RANGE: [f64; 2] = [0.2, 0.6];
/// Where the bottle stands: x range, y range (m, base frame).
pub const BOTTLE_AREA: ([f64; 2], [f64; 2]) = ([0.40, 0.56], [0.10, 0.28]);
/// Where cups stand: x range, y range (m, base frame).
pub const CUP_AREA: ([f64; 2], [f64; 2]) = ([0.40, 0.60], [-0.30, -0.10]);
/// Longest generated scene (s), the `stream` family excepted.
pub const MAX_GENERATED_S: f64 = 120.0;
/// Per-trial jitter of every generated placement (m, half-range).
pub const PLACEMENT_JITTER_M: f64 = 0.01;
/// Balls in the generated bottle.
pub const BOTTLE_BALLS: usize = 400;
/// Balls a served human waits for (`wait_until_filled`; 10 % of the bottle).
pub const SERVED_BALLS: usize = 40;
/// Where a person stands from the axis of the cup they take (m).
pub const STAND_OFF_M: f64 = 0.5;
/// Closest a passer-by comes to a cup's axis in `pass-by` (m; `next_to` is 0.6 m).
pub const PASS_BY_CLOSEST_M: [f64; 2] = [0.7, 1.0];
/// Gap kept between two objects' walls (m): room for a hand.
const OBJECT_GAP_M: f64 = 0.04;
/// Where the bottle is held over a cup while pouring: this far in +y of the cup's axis (m;
/// trees/pour-skills.xml `move_to_cup`).
const POUR_OFFSET_Y_M: f64 = 0.11;
/// Clearance of another object from the held bottle's axis while pouring (m).
const POUR_CLEARANCE_M: f64 = 0.13;
/// Clearance of a walking torso from an object's wall (m).
const TORSO_CLEARANCE_M: f64 = 0.05;
/// Upper bound of a hand motion (reach, retract, put back: at most 0.85 m at 0.5 m/s) (s).
const HAND_MOTION_S: f64 = 2.0;
/// How long a served human keeps standing after being filled, until the bottle is tilted
/// back (s).
const AFTER_FILL_WAIT_S: f64 = 6.0;

/// One scene family.
#[derive(Debug, Clone, Copy)]
pub struct Family {
    /// Its name (`--family NAME`).
    pub name: &'static str,
    /// One line: what happens in it.
    pub description: &'static str,
    /// Whether the tree must run with `--bb serve_forever=true` (several people to serve).
    pub serve_forever: bool,
    /// The shipped `scenarios/*.yaml` that are fixed members of the family.
    pub members: &'static [&'static str],
    /// Whether it takes `--duration` (otherwise the scene's length follows from its scripts).
    pub takes_duration: bool,
    draw: fn(&mut Draw, f64) -> Option<Scene>,
}

/// Every family.
pub const FAMILIES: [Family; 11] = [
    Family {
        name: "take-one",
        description: "one person comes from the front or either side, takes the cup, waits to be served, leaves with it",
        serve_forever: false,
        members: &["approach-grab"],
        takes_duration: false,
        draw: take_one,
    },
    Family {
        name: "cups",
        description: "two or three cups; one person takes any one of them and waits to be served",
        serve_forever: false,
        members: &["two-cups"],
        takes_duration: false,
        draw: cups,
    },
    Family {
        name: "two-in-turn",
        description: "two people one after the other, each takes a cup and waits to be served",
        serve_forever: true,
        members: &["two-humans-in-turn"],
        takes_duration: false,
        draw: two_in_turn,
    },
    Family {
        name: "two-at-once",
        description: "two people hold their cups at the same time, both wait to be served",
        serve_forever: true,
        members: &["two-humans"],
        takes_duration: false,
        draw: two_at_once,
    },
    Family {
        name: "hesitate-return",
        description: "a person walks up, hesitates, walks off, comes back, takes the cup and waits",
        serve_forever: false,
        members: &[],
        takes_duration: false,
        draw: hesitate_return,
    },
    Family {
        name: "put-back",
        description: "a person takes a cup, lifts it, puts it back where it was and leaves",
        serve_forever: false,
        members: &[],
        takes_duration: false,
        draw: put_back,
    },
    Family {
        name: "approach-leave",
        description: "a person walks up to the cup, stands a moment and leaves without it",
        serve_forever: false,
        members: &["approach-then-leave"],
        takes_duration: false,
        draw: approach_leave,
    },
    Family {
        name: "pass-by",
        description: "a person walks past the table 0.7-1.0 m from the nearest cup without stopping",
        serve_forever: false,
        members: &["pass-by"],
        takes_duration: false,
        draw: pass_by,
    },
    Family {
        name: "carry-away",
        description: "a person takes a cup and carries it away at once, without waiting",
        serve_forever: false,
        members: &[],
        takes_duration: false,
        draw: carry_away,
    },
    Family {
        name: "watch",
        description: "a person stands 0.8 m or more from every cup, facing the robot, and leaves",
        serve_forever: false,
        members: &[],
        takes_duration: false,
        draw: watch,
    },
    Family {
        name: "stream",
        description: "people keep arriving for --duration S, each takes a cup, is served and puts it back",
        serve_forever: true,
        members: &[],
        takes_duration: true,
        draw: stream,
    },
];

/// The family called `name`.
pub fn family(name: &str) -> Option<&'static Family> {
    FAMILIES.iter().find(|f| f.name == name)
}

/// Why no scene could be generated.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FamilyError {
    /// No family has this name.
    #[error("unknown scene family `{name}` (the families: {known})")]
    Unknown {
        /// The name asked for.
        name: String,
        /// The families, comma-separated.
        known: String,
    },
    /// A duration was given to a family whose length follows from its scripts.
    #[error(
        "the `{0}` family takes no duration (its length follows from its scripts; only `stream` takes one)"
    )]
    NoDuration(String),
    /// The duration is not a number of seconds the family can fill.
    #[error("duration {0} s: expected a number of seconds in [60, {MAX_DURATION_S}]")]
    Duration(f64),
    /// The draws kept violating the family's constraints (a bug of the family).
    #[error("the `{0}` family found no valid scene for this seed")]
    Exhausted(String),
}

/// Draws a scene of family `name` from `seed`; `duration_s` only for families that take one
/// (default [`MAX_GENERATED_S`]).
pub fn generate(name: &str, seed: u64, duration_s: Option<f64>) -> Result<Scenario, FamilyError> {
    let family = family(name).ok_or_else(|| FamilyError::Unknown {
        name: name.to_owned(),
        known: FAMILIES
            .iter()
            .map(|f| f.name)
            .collect::<Vec<_>>()
            .join(", "),
    })?;
    if duration_s.is_some() && !family.takes_duration {
        return Err(FamilyError::NoDuration(name.to_owned()));
    }
    let duration = duration_s.unwrap_or(MAX_GENERATED_S);
    if !(60.0..=MAX_DURATION_S).contains(&duration) {
        return Err(FamilyError::Duration(duration));
    }
    let mut draw = Draw {
        rng: SplitMix64::new(seed ^ 0xfa31_17e5_5ce7_e5ed),
    };
    // A draw that breaks a constraint (a path through an object, a scene too long) is
    // redrawn; every family finds one within a few tries.
    for _ in 0..1000 {
        let Some(scene) = (family.draw)(&mut draw, duration) else {
            continue;
        };
        let length = if family.takes_duration {
            duration
        } else {
            (scene.end_s + 3.0).ceil()
        };
        if length > MAX_GENERATED_S && !family.takes_duration {
            continue;
        }
        let mut scenario = Scenario {
            name: format!("{name}-{seed}"),
            family: Some(name.to_owned()),
            duration_s: length,
            table_top_z: 0.2,
            objects: scene.objects,
            humans: scene.humans,
            expect: None,
        };
        scenario.expect = Some(scenario.expectation());
        if scenario.validate().is_ok() {
            return Ok(scenario);
        }
    }
    Err(FamilyError::Exhausted(name.to_owned()))
}

/// The seeded draws of one generation.
struct Draw {
    rng: SplitMix64,
}

impl Draw {
    fn uniform(&mut self, range: [f64; 2]) -> f64 {
        // Three decimals: the YAML stays readable and reads back to the same numbers.
        round3(self.rng.uniform(range[0], range[1]))
    }

    fn chance(&mut self, p: f64) -> bool {
        self.rng.uniform(0.0, 1.0) < p
    }

    fn index(&mut self, n: usize) -> usize {
        ((self.rng.uniform(0.0, n as f64)) as usize).min(n.saturating_sub(1))
    }

    fn speed(&mut self) -> f64 {
        self.uniform(SPEED_RANGE)
    }

    fn point(&mut self, area: ([f64; 2], [f64; 2])) -> Vector2<f64> {
        Vector2::new(self.uniform(area.0), self.uniform(area.1))
    }

    /// A start or exit point around the table in `region`.
    fn around(&mut self, region: Region) -> Vector2<f64> {
        self.point(region.area())
    }
}

fn round3(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

/// Where people come from and go to.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Region {
    /// Across the table from the robot.
    Front,
    /// The robot's left (+y).
    Left,
    /// The robot's right (−y).
    Right,
}

impl Region {
    fn area(self) -> ([f64; 2], [f64; 2]) {
        match self {
            Self::Front => ([2.8, 4.2], [-0.8, 0.8]),
            Self::Left => ([1.5, 3.5], [1.5, 2.8]),
            Self::Right => ([1.5, 3.5], [-2.8, -1.5]),
        }
    }

    const ALL: [Region; 3] = [Region::Front, Region::Left, Region::Right];
}

/// A drawn scene before it becomes a [`Scenario`].
struct Scene {
    objects: Vec<ObjectPlacement>,
    humans: Vec<HumanScript>,
    /// When the last script ends at the latest (s).
    end_s: f64,
}

/// The layout: the bottle, then the cups `cup#1`, `cup#2`, ….
struct Layout {
    bottle: Vector2<f64>,
    cups: Vec<Vector2<f64>>,
}

impl Layout {
    fn cup_name(i: usize) -> String {
        format!("cup#{}", i + 1)
    }

    fn objects(&self) -> Vec<ObjectPlacement> {
        let mut objects = vec![ObjectPlacement {
            name: "bottle".to_owned(),
            kind: ObjectKind::LiquidBottle,
            at: [self.bottle.x, self.bottle.y],
            jitter: [PLACEMENT_JITTER_M; 2],
            liquid: BOTTLE_BALLS,
        }];
        objects.extend(self.cups.iter().enumerate().map(|(i, c)| ObjectPlacement {
            name: Self::cup_name(i),
            kind: ObjectKind::Cup,
            at: [c.x, c.y],
            jitter: [PLACEMENT_JITTER_M; 2],
            liquid: 0,
        }));
        objects
    }

    /// Every object's axis and radius.
    fn bodies(&self) -> Vec<(Vector2<f64>, f64)> {
        let mut out = vec![(self.bottle, CylinderSpec::liquid_bottle().radius)];
        out.extend(self.cups.iter().map(|c| (*c, CylinderSpec::cup().radius)));
        out
    }

    /// Whether a torso walking the segment `a`–`b` keeps clear of every object.
    fn path_clear(&self, a: Vector2<f64>, b: Vector2<f64>) -> bool {
        self.bodies().iter().all(|(c, r)| {
            segment_distance(a, b, *c) >= TORSO_RADIUS + r + TORSO_CLEARANCE_M + PLACEMENT_JITTER_M
        })
    }

    /// The closest any cup's axis comes to the segment `a`–`b`.
    fn closest_cup(&self, a: Vector2<f64>, b: Vector2<f64>) -> f64 {
        self.cups
            .iter()
            .map(|c| segment_distance(a, b, *c))
            .fold(f64::INFINITY, f64::min)
    }
}

/// Draws the bottle and `n` cups with room between them for a hand, and for the bottle held
/// over each cup.
fn layout(d: &mut Draw, n: usize) -> Option<Layout> {
    let cup_r = CylinderSpec::cup().radius;
    let bottle_r = CylinderSpec::liquid_bottle().radius;
    for _ in 0..200 {
        let bottle = d.point(BOTTLE_AREA);
        let mut cups: Vec<Vector2<f64>> = Vec::new();
        for _ in 0..50 {
            if cups.len() == n {
                break;
            }
            let c = d.point(CUP_AREA);
            let slack = 2.0 * PLACEMENT_JITTER_M * std::f64::consts::SQRT_2;
            let apart_from_bottle = (c - bottle).norm() >= cup_r + bottle_r + OBJECT_GAP_M + slack;
            let apart = cups.iter().all(|o| {
                let pour_at = |x: &Vector2<f64>| x + Vector2::new(0.0, POUR_OFFSET_Y_M);
                (c - o).norm() >= 2.0 * cup_r + OBJECT_GAP_M + slack
                    && (pour_at(&c) - o).norm() >= POUR_CLEARANCE_M
                    && (pour_at(o) - c).norm() >= POUR_CLEARANCE_M
            });
            if apart_from_bottle && apart {
                cups.push(c);
            }
        }
        if cups.len() == n {
            return Some(Layout { bottle, cups });
        }
    }
    None
}

fn segment_distance(a: Vector2<f64>, b: Vector2<f64>, p: Vector2<f64>) -> f64 {
    let ab = b - a;
    let t = if ab.norm_squared() > 1e-12 {
        ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + ab * t - p).norm()
}

/// One human's script with a running upper bound of its time.
#[derive(Clone)]
struct Script {
    id: u32,
    start: Vector2<f64>,
    at: Vector2<f64>,
    t: f64,
    actions: Vec<HumanAction>,
}

impl Script {
    fn new(id: u32, start: Vector2<f64>) -> Self {
        Self {
            id,
            start,
            at: start,
            t: 0.0,
            actions: Vec::new(),
        }
    }

    fn wait(&mut self, seconds: f64) {
        let seconds = round3(seconds.max(0.0));
        self.actions.push(HumanAction::Wait { seconds });
        self.t += seconds;
    }

    fn walk_to(&mut self, to: Vector2<f64>, speed: f64) {
        self.t += (to - self.at).norm() / speed;
        self.at = to;
        self.actions.push(HumanAction::WalkTo {
            x: to.x,
            y: to.y,
            speed,
        });
    }

    /// Walks to `cup` (index `i` of `layout`) on `side`; returns when `next_to` begins at the
    /// latest.
    fn approach(&mut self, layout: &Layout, i: usize, side: ApproachSide, speed: f64) -> f64 {
        let cup = layout.cups[i];
        let stand = side.stand_point(cup, STAND_OFF_M);
        let jitter = PLACEMENT_JITTER_M * std::f64::consts::SQRT_2;
        let length = (stand - self.at).norm() + jitter;
        // `next_to` (0.6 m) begins at the latest when the walk is this far from its end.
        let next_to = self.t + (length - (0.6 - STAND_OFF_M - jitter)).max(0.0) / speed;
        self.t += length / speed;
        self.at = stand;
        self.actions.push(HumanAction::Approach {
            object: Layout::cup_name(i),
            distance: STAND_OFF_M,
            speed,
            side,
        });
        next_to
    }

    fn hand(&mut self, action: HumanAction) {
        if !matches!(action, HumanAction::Grab { .. } | HumanAction::Release) {
            self.t += HAND_MOTION_S;
        }
        self.actions.push(action);
    }

    /// Reach for cup `i` and take hold of it.
    fn take(&mut self, i: usize) {
        self.hand(HumanAction::Reach {
            object: Layout::cup_name(i),
        });
        self.hand(HumanAction::Grab {
            object: Layout::cup_name(i),
        });
    }

    /// Wait to be served into cup `i` (at most `timeout_s`), then until the bottle is back
    /// upright.
    fn be_served(&mut self, i: usize, particles: usize, timeout_s: f64) {
        self.actions.push(HumanAction::WaitUntilFilled {
            object: Layout::cup_name(i),
            particles,
            timeout_s,
        });
        self.t += timeout_s;
        self.wait(AFTER_FILL_WAIT_S);
    }

    fn finish(self) -> HumanScript {
        HumanScript {
            id: self.id,
            start: [self.start.x, self.start.y],
            script: self.actions,
        }
    }
}

/// A start (or exit) in one of `regions` whose straight path to `to` keeps clear of the
/// objects.
fn around_clear(
    d: &mut Draw,
    layout: &Layout,
    regions: &[Region],
    to: Vector2<f64>,
) -> Option<Vector2<f64>> {
    for _ in 0..50 {
        let region = regions[d.index(regions.len())];
        let p = d.around(region);
        if layout.path_clear(p, to) {
            return Some(p);
        }
    }
    None
}

/// Which side a person stands on to take a cup, and the regions they may come from and go to
/// (a person at the robot's right side comes and goes on that side: other paths cross the
/// table).
fn draw_side(d: &mut Draw, allow_right: bool) -> (ApproachSide, &'static [Region]) {
    if allow_right && d.chance(1.0 / 3.0) {
        (ApproachSide::Right, &[Region::Right])
    } else {
        (ApproachSide::Front, &Region::ALL)
    }
}

/// Whether a person standing at cup `i` on `side` keeps clear of every other object.
fn stand_clear(layout: &Layout, i: usize, side: ApproachSide) -> bool {
    let stand = side.stand_point(layout.cups[i], STAND_OFF_M);
    layout
        .bodies()
        .iter()
        .all(|(c, r)| (stand - c).norm() >= TORSO_RADIUS + r + TORSO_CLEARANCE_M)
}

/// One served person's turn: who, which cup, from which side and regions, after how long,
/// waiting how long at most.
struct Turn<'a> {
    id: u32,
    cup: usize,
    side: ApproachSide,
    regions: &'a [Region],
    delay_s: f64,
    timeout_s: f64,
}

/// One person who comes to a cup, takes it and waits to be served, then leaves with it.
/// Returns the script and the time its exit walk starts at the latest.
fn served_person(d: &mut Draw, layout: &Layout, turn: &Turn) -> Option<(Script, f64)> {
    let stand = turn.side.stand_point(layout.cups[turn.cup], STAND_OFF_M);
    if !stand_clear(layout, turn.cup, turn.side) {
        return None;
    }
    let start = around_clear(d, layout, turn.regions, stand)?;
    let exit = around_clear(d, layout, turn.regions, stand)?;
    let mut s = Script::new(turn.id, start);
    if turn.delay_s > 0.0 {
        s.wait(turn.delay_s);
    }
    let speed = d.speed();
    s.approach(layout, turn.cup, turn.side, speed);
    s.take(turn.cup);
    s.be_served(turn.cup, SERVED_BALLS, turn.timeout_s);
    s.hand(HumanAction::Retract);
    let leaving = s.t;
    let speed = d.speed();
    s.walk_to(exit, speed);
    Some((s, leaving))
}

fn scene(layout: &Layout, scripts: Vec<Script>) -> Scene {
    let end_s = scripts.iter().map(|s| s.t).fold(0.0, f64::max);
    Scene {
        objects: layout.objects(),
        humans: scripts.into_iter().map(Script::finish).collect(),
        end_s,
    }
}

fn take_one(d: &mut Draw, _: f64) -> Option<Scene> {
    let layout = layout(d, 1)?;
    let (side, regions) = draw_side(d, true);
    let timeout = d.uniform([20.0, 30.0]);
    let turn = Turn {
        id: 1,
        cup: 0,
        side,
        regions,
        delay_s: 0.0,
        timeout_s: timeout,
    };
    let (s, _) = served_person(d, &layout, &turn)?;
    Some(scene(&layout, vec![s]))
}

fn cups(d: &mut Draw, _: f64) -> Option<Scene> {
    let n = if d.chance(0.5) { 2 } else { 3 };
    let layout = layout(d, n)?;
    let i = d.index(n);
    let (side, regions) = draw_side(d, true);
    let timeout = d.uniform([20.0, 30.0]);
    let turn = Turn {
        id: 1,
        cup: i,
        side,
        regions,
        delay_s: 0.0,
        timeout_s: timeout,
    };
    let (s, _) = served_person(d, &layout, &turn)?;
    Some(scene(&layout, vec![s]))
}

fn two_in_turn(d: &mut Draw, _: f64) -> Option<Scene> {
    let layout = layout(d, 2)?;
    let first = d.index(2);
    let (side, regions) = draw_side(d, true);
    let turn = Turn {
        id: 1,
        cup: first,
        side,
        regions,
        delay_s: 0.0,
        timeout_s: 12.0,
    };
    let (one, leaving) = served_person(d, &layout, &turn)?;
    // The second person is next to their cup only once the first has left and the robot has
    // put the bottle back (about 10 s after the first left): they start walking 4 s after
    // the first leaves at the latest, from at least 2.5 m away.
    let (side, regions) = draw_side(d, true);
    let turn = Turn {
        id: 2,
        cup: 1 - first,
        side,
        regions,
        delay_s: leaving + 4.0,
        timeout_s: 12.0,
    };
    let (two, _) = served_person(d, &layout, &turn)?;
    Some(scene(&layout, vec![one, two]))
}

fn two_at_once(d: &mut Draw, _: f64) -> Option<Scene> {
    let layout = layout(d, 2)?;
    // Side by side at two cups a few centimetres apart, two people would stand in each other:
    // the one at the cup nearer the robot's right stands at its side.
    let right = if layout.cups[0].y < layout.cups[1].y {
        0
    } else {
        1
    };
    let front = 1 - right;
    let stand_front = ApproachSide::Front.stand_point(layout.cups[front], STAND_OFF_M);
    let stand_right = ApproachSide::Right.stand_point(layout.cups[right], STAND_OFF_M);
    if (stand_front - stand_right).norm() < 2.0 * TORSO_RADIUS + 0.15 {
        return None;
    }
    let regions_front = [Region::Front, Region::Left];
    let turn = Turn {
        id: 1,
        cup: front,
        side: ApproachSide::Front,
        regions: &regions_front,
        delay_s: 0.0,
        timeout_s: 45.0,
    };
    let (one, _) = served_person(d, &layout, &turn)?;
    let delay = d.uniform([0.0, 4.0]);
    let turn = Turn {
        id: 2,
        cup: right,
        side: ApproachSide::Right,
        regions: &[Region::Right],
        delay_s: delay,
        timeout_s: 45.0,
    };
    let (two, _) = served_person(d, &layout, &turn)?;
    Some(scene(&layout, vec![one, two]))
}

fn hesitate_return(d: &mut Draw, _: f64) -> Option<Scene> {
    let layout = layout(d, 1)?;
    let stand = ApproachSide::Front.stand_point(layout.cups[0], STAND_OFF_M);
    let start = around_clear(d, &layout, &Region::ALL, stand)?;
    let exit = around_clear(d, &layout, &Region::ALL, stand)?;
    // Walking off 1.2-2.0 m, well out of `next_to`, and coming back.
    let angle = d.uniform([-1.2, 1.2]);
    let off = stand + Vector2::new(angle.cos(), angle.sin()) * d.uniform([1.2, 2.0]);
    if !layout.path_clear(stand, off) {
        return None;
    }
    let mut s = Script::new(1, start);
    let speed = d.speed();
    s.approach(&layout, 0, ApproachSide::Front, speed);
    s.wait(d.uniform([1.0, 4.0]));
    let speed = d.speed();
    s.walk_to(off, speed);
    s.wait(d.uniform([2.0, 6.0]));
    let speed = d.speed();
    s.approach(&layout, 0, ApproachSide::Front, speed);
    s.take(0);
    s.be_served(0, SERVED_BALLS, 25.0);
    s.hand(HumanAction::Retract);
    let speed = d.speed();
    s.walk_to(exit, speed);
    Some(scene(&layout, vec![s]))
}

/// A person who takes cup `i` of `n`; `after_grab` says what they do with it before leaving.
fn unserved_taker(
    d: &mut Draw,
    n: usize,
    after_grab: fn(&mut Draw, &mut Script, usize),
) -> Option<Scene> {
    let layout = layout(d, n)?;
    let i = d.index(n);
    let (side, regions) = draw_side(d, true);
    if !stand_clear(&layout, i, side) {
        return None;
    }
    let stand = side.stand_point(layout.cups[i], STAND_OFF_M);
    let start = around_clear(d, &layout, regions, stand)?;
    let exit = around_clear(d, &layout, regions, stand)?;
    let mut s = Script::new(1, start);
    let speed = d.speed();
    s.approach(&layout, i, side, speed);
    s.take(i);
    after_grab(d, &mut s, i);
    let speed = d.speed();
    s.walk_to(exit, speed);
    Some(scene(&layout, vec![s]))
}

fn put_back(d: &mut Draw, _: f64) -> Option<Scene> {
    let n = if d.chance(0.5) { 1 } else { 2 };
    unserved_taker(d, n, |d, s, _| {
        // Lift it to the chest, look at it, put it back where it was.
        s.hand(HumanAction::Retract);
        s.wait(d.uniform([1.0, 3.0]));
        s.hand(HumanAction::PutBack);
        s.hand(HumanAction::Retract);
    })
}

fn carry_away(d: &mut Draw, _: f64) -> Option<Scene> {
    let n = if d.chance(0.5) { 1 } else { 2 };
    unserved_taker(d, n, |_, s, _| s.hand(HumanAction::Retract))
}

fn approach_leave(d: &mut Draw, _: f64) -> Option<Scene> {
    let layout = layout(d, 1)?;
    let (side, regions) = draw_side(d, true);
    if !stand_clear(&layout, 0, side) {
        return None;
    }
    let stand = side.stand_point(layout.cups[0], STAND_OFF_M);
    let start = around_clear(d, &layout, regions, stand)?;
    let exit = around_clear(d, &layout, regions, stand)?;
    let mut s = Script::new(1, start);
    let speed = d.speed();
    s.approach(&layout, 0, side, speed);
    s.wait(d.uniform([1.0, 4.0]));
    let speed = d.speed();
    s.walk_to(exit, speed);
    Some(scene(&layout, vec![s]))
}

fn pass_by(d: &mut Draw, _: f64) -> Option<Scene> {
    let n = if d.chance(0.5) { 1 } else { 2 };
    let layout = layout(d, n)?;
    // Across the front of the table, from one side to the other.
    let sign = if d.chance(0.5) { 1.0 } else { -1.0 };
    let from = Vector2::new(d.uniform([0.9, 1.8]), sign * d.uniform([2.5, 3.2]));
    let to = Vector2::new(d.uniform([0.9, 1.8]), -sign * d.uniform([2.5, 3.2]));
    let closest = layout.closest_cup(from, to);
    let [lo, hi] = PASS_BY_CLOSEST_M;
    if !(lo + PLACEMENT_JITTER_M..=hi).contains(&closest) || !layout.path_clear(from, to) {
        return None;
    }
    let mut s = Script::new(1, from);
    let speed = d.speed();
    s.walk_to(to, speed);
    Some(scene(&layout, vec![s]))
}

fn watch(d: &mut Draw, _: f64) -> Option<Scene> {
    let n = if d.chance(0.5) { 1 } else { 2 };
    let layout = layout(d, n)?;
    // A spot in front of the robot, out of `next_to` of every cup; coming in along the line
    // from the robot's base through the spot, the person ends facing the robot.
    let spot = Vector2::new(d.uniform([1.2, 1.8]), d.uniform([-1.0, 1.0]));
    if layout
        .cups
        .iter()
        .any(|c| (spot - c).norm() < 0.8 + PLACEMENT_JITTER_M)
    {
        return None;
    }
    let start = spot * (d.uniform([3.0, 4.0]) / spot.norm());
    let exit = around_clear(d, &layout, &Region::ALL, spot)?;
    if !layout.path_clear(start, spot) {
        return None;
    }
    let mut s = Script::new(1, start);
    let speed = d.speed();
    s.walk_to(spot, speed);
    s.wait(d.uniform([8.0, 25.0]));
    let speed = d.speed();
    s.walk_to(exit, speed);
    Some(scene(&layout, vec![s]))
}

fn stream(d: &mut Draw, duration_s: f64) -> Option<Scene> {
    let layout = layout(d, 2)?;
    // Three people take turns; each turn: come to a cup, take it, wait a fixed 20 s to be
    // served (the particle count is never reached, so every turn lasts the same and the next
    // one can be timed), put it back, leave and wait out of the scene. A turn starts 4 s after
    // the previous one left, like `two-in-turn`.
    const PEOPLE: u32 = 3;
    const SERVE_S: f64 = 20.0;
    let mut scripts: Vec<Script> = Vec::new();
    let mut previous_left = 0.0_f64;
    let mut turn = 0u32;
    loop {
        let who = turn % PEOPLE;
        let i = d.index(2);
        let (side, regions) = draw_side(d, true);
        if !stand_clear(&layout, i, side) {
            continue;
        }
        let stand = side.stand_point(layout.cups[i], STAND_OFF_M);
        let exit = around_clear(d, &layout, regions, stand)?;
        let mut s = match scripts.iter().position(|s| s.id == who + 1) {
            Some(k) => scripts.remove(k),
            None => Script::new(who + 1, around_clear(d, &layout, regions, stand)?),
        };
        // A returning person first walks from where they left to this turn's start.
        if turn >= PEOPLE {
            let start = around_clear(d, &layout, regions, stand)?;
            let speed = d.speed();
            if !layout.path_clear(s.at, start) {
                return None;
            }
            s.walk_to(start, speed);
        }
        let mut attempt = s.clone();
        let begin = if turn == 0 { 0.0 } else { previous_left + 4.0 };
        attempt.wait(begin - attempt.t);
        let speed = d.speed();
        attempt.approach(&layout, i, side, speed);
        attempt.take(i);
        attempt.be_served(i, BOTTLE_BALLS + 1, SERVE_S);
        attempt.hand(HumanAction::PutBack);
        attempt.hand(HumanAction::Retract);
        let leaving = attempt.t;
        let speed = d.speed();
        attempt.walk_to(exit, speed);
        if attempt.t + 3.0 > duration_s {
            scripts.push(s);
            break;
        }
        previous_left = leaving;
        scripts.push(attempt);
        turn += 1;
    }
    scripts.sort_by_key(|s| s.id);
    if turn == 0 {
        return None;
    }
    Some(scene(&layout, scripts))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shipped_member_names_its_family() {
        for f in &FAMILIES {
            for member in f.members {
                let s = Scenario::builtin(member).unwrap().unwrap();
                assert_eq!(s.family.as_deref(), Some(f.name), "{member}");
            }
        }
    }

    #[test]
    fn generation_is_seeded() {
        for f in &FAMILIES {
            let a = generate(f.name, 7, None).unwrap();
            assert_eq!(a, generate(f.name, 7, None).unwrap(), "{}", f.name);
            assert_ne!(a, generate(f.name, 8, None).unwrap(), "{}", f.name);
        }
    }

    #[test]
    fn durations_only_for_the_stream() {
        assert_eq!(
            generate("take-one", 1, Some(200.0)),
            Err(FamilyError::NoDuration("take-one".into()))
        );
        assert!(matches!(
            generate("stream", 1, Some(f64::NAN)),
            Err(FamilyError::Duration(_))
        ));
        assert!(matches!(
            generate("take_one", 1, None),
            Err(FamilyError::Unknown { .. })
        ));
        let s = generate("stream", 3, Some(7200.0)).unwrap();
        assert_eq!(s.duration_s, 7200.0);
        assert!(s.expectation().pours > 100, "{}", s.expectation().pours);
    }
}

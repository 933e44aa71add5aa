//! Scenario files (YAML): the layout of the scene and the scripts of its humans, with seeded
//! per-trial jitter of the object placements.
//!
//! ```yaml
//! name: approach-grab
//! duration_s: 30
//! objects:
//!   - { name: bottle, kind: liquid_bottle, at: [0.45, 0.15], jitter: [0.02, 0.02], liquid: 400 }
//!   - { name: "cup#1", kind: cup, at: [0.6, -0.15], jitter: [0.03, 0.03] }
//! humans:
//!   - id: 1
//!     start: [3.2, -1.6]
//!     script:
//!       - approach: { object: "cup#1", distance: 0.5, speed: 0.35 }
//!       - reach: { object: "cup#1" }
//!       - grab: { object: "cup#1" }
//! ```
//!
//! Objects stand on the table (top at `table_top_z`); `at` is the nominal floor-plane position
//! (m) and each trial draws an offset uniformly in `±jitter` from the seed.
//!
//! Optional keys: `family` (the scene family the scene belongs to, [`crate::families`]) and
//! `expect` (what the robot must do, [`Expectation`]; checked against the scripts).
//!
//! [`Scenario::from_yaml`] rejects what the world cannot run — a number that is not finite or
//! out of range (a negative speed or wait, a place off the floor or the table), a name that
//! refers to nothing, a name or id used twice, objects that may overlap — with a
//! [`ScenarioError`] that gives the position of the value in the text, what was expected there
//! and a suggestion.

use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::human::{HumanAction, TORSO_RADIUS};
use crate::objects::CylinderSpec;

/// The kinds of objects a scenario may place.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObjectKind {
    /// The hollow pouring bottle of [`CylinderSpec::liquid_bottle`].
    LiquidBottle,
    /// A solid 0.6 kg bottle ([`CylinderSpec::bottle`]).
    SolidBottle,
    /// The cup of [`CylinderSpec::cup`].
    Cup,
}

impl ObjectKind {
    /// Shape and mass.
    pub fn spec(self) -> CylinderSpec {
        match self {
            Self::LiquidBottle => CylinderSpec::liquid_bottle(),
            Self::SolidBottle => CylinderSpec::bottle(),
            Self::Cup => CylinderSpec::cup(),
        }
    }
}

/// One object of the layout.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectPlacement {
    /// Unique name; the class is the part before `#`.
    pub name: String,
    /// What it is.
    pub kind: ObjectKind,
    /// Nominal position on the table `[x, y]` (m).
    pub at: [f64; 2],
    /// Half-range of the uniform per-trial offset `[x, y]` (m).
    #[serde(default)]
    pub jitter: [f64; 2],
    /// Number of liquid balls to fill it with (containers only).
    #[serde(default)]
    pub liquid: usize,
}

/// One scripted human.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HumanScript {
    /// Id (unique in the scenario).
    pub id: u32,
    /// Start position on the floor `[x, y]` (m).
    pub start: [f64; 2],
    /// The actions, run one after the other; each written as a one-key map (`- wait: {…}`) or,
    /// without parameters, a bare name (`- retract`).
    #[serde(with = "serde_yaml::with::singleton_map_recursive")]
    pub script: Vec<HumanAction>,
}

/// What a scene expects of the robot, by the rule of docs/scenarios.md: a cup that a human
/// `grab`s and then waits on (`wait_until_filled`) before any `release` or `put_back` must get
/// a pour (judged by the robotics notes' §5 rule); every other cup gets no particle; a scene
/// where nobody does that gets no pour.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expectation {
    /// Pours the robot must make: one per human who grabs a cup and waits on it.
    pub pours: usize,
    /// The cups that must be served (in the order they are first waited on).
    pub served: Vec<String>,
    /// The cups that must get no particle.
    pub unserved: Vec<String>,
}

/// A scenario: layout and human scripts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name.
    pub name: String,
    /// The scene family this scene belongs to (see [`crate::families`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub family: Option<String>,
    /// Episode length (s).
    pub duration_s: f64,
    /// Height of the table top (m); the table spans x 0.3–0.9 m, y ±0.5 m.
    #[serde(default = "default_table_top")]
    pub table_top_z: f64,
    /// Objects on the table.
    pub objects: Vec<ObjectPlacement>,
    /// Humans.
    #[serde(default)]
    pub humans: Vec<HumanScript>,
    /// What the robot must do; when given, it must agree with the scripts
    /// ([`Scenario::expectation`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expect: Option<Expectation>,
}

fn default_table_top() -> f64 {
    0.2
}

/// The table top's extent on the floor plane: x range and y range (m).
pub const TABLE_AREA: ([f64; 2], [f64; 2]) = ([0.3, 0.9], [-0.5, 0.5]);
/// Half extent of the simulated floor (m): objects, humans and walking targets stay on it.
pub const FLOOR_HALF_EXTENT_M: f64 = 5.0;
/// Longest scenario (s): a day.
pub const MAX_DURATION_S: f64 = 86_400.0;
/// Fastest scripted walk (m/s).
pub const MAX_WALK_SPEED: f64 = 3.0;
/// Largest placement jitter half-range (m).
pub const MAX_JITTER_M: f64 = 0.25;
/// Table-top heights a scenario may use (m).
pub const TABLE_TOP_RANGE_M: [f64; 2] = [0.05, 1.2];
/// Farthest stand-off of an `approach` (m).
pub const MAX_APPROACH_DISTANCE_M: f64 = 3.0;

/// A position in a scenario's text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TextPosition {
    /// Byte offset.
    pub offset: usize,
    /// Line, from 1.
    pub line: usize,
    /// Column in characters, from 1.
    pub column: usize,
}

impl TextPosition {
    /// The position of byte `offset` in `text` (clamped to it).
    pub fn of(text: &str, offset: usize) -> Self {
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &text[..offset];
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        Self {
            offset,
            line: before.matches('\n').count() + 1,
            column: before[line_start..].chars().count() + 1,
        }
    }
}

/// The class of a [`ScenarioError`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScenarioErrorKind {
    /// The text is not YAML, or not a scenario (a wrong type, an unknown or missing field).
    Syntax,
    /// A number is NaN or infinite (YAML's `.nan`, `.inf`).
    NotFinite,
    /// A number is outside what it may be (a negative speed or wait, a place off the floor).
    OutOfRange,
    /// A name or id refers to nothing (an unplaced object, an unknown family).
    UnknownName,
    /// A name or id is used twice.
    Duplicate,
    /// Two bodies may overlap (objects, a human starting inside the table).
    Overlap,
    /// The `expect:` block disagrees with the scripts.
    Expectation,
}

/// A scenario that cannot be used: what is wrong, where (when the text is known), what was
/// expected there and a suggestion (the fields are those of [`ScenarioErrorDetail`], boxed to
/// keep `Result`s small).
#[derive(Debug, Clone, PartialEq, Error)]
pub struct ScenarioError(Box<ScenarioErrorDetail>);

impl std::ops::Deref for ScenarioError {
    type Target = ScenarioErrorDetail;

    fn deref(&self) -> &ScenarioErrorDetail {
        &self.0
    }
}

impl std::ops::DerefMut for ScenarioError {
    fn deref_mut(&mut self) -> &mut ScenarioErrorDetail {
        &mut self.0
    }
}

/// The fields of a [`ScenarioError`].
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioErrorDetail {
    /// The class of the problem.
    pub kind: ScenarioErrorKind,
    /// What is wrong (one line).
    pub message: String,
    /// The value's path in the file, e.g. `humans[0].script[1].approach.speed`.
    pub path: Option<String>,
    /// Where the value is in the text.
    pub position: Option<TextPosition>,
    /// What was expected there.
    pub expected: String,
    /// What to do about it.
    pub help: String,
}

impl std::fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "invalid scenario: {}", self.message)?;
        if let Some(p) = self.position {
            write!(f, " at line {} column {}", p.line, p.column)?;
        }
        write!(f, " (expected {})", self.expected)
    }
}

impl ScenarioError {
    fn new(
        kind: ScenarioErrorKind,
        message: impl Into<String>,
        expected: impl Into<String>,
        help: impl Into<String>,
    ) -> Self {
        Self(Box::new(ScenarioErrorDetail {
            kind,
            message: message.into(),
            path: None,
            position: None,
            expected: expected.into(),
            help: help.into(),
        }))
    }

    /// The error as a compiler would print it for the file `source`:
    /// `source:line:column: invalid scenario: message`, then `expected:` and `help:` lines.
    pub fn located(&self, source: &str) -> String {
        let at = self
            .position
            .map_or(String::new(), |p| format!(":{}:{}", p.line, p.column));
        format!(
            "{source}{at}: invalid scenario: {}\n  expected: {}\n  help: {}",
            self.message, self.expected, self.help
        )
    }

    fn from_yaml_error(text: &str, e: &serde_yaml::Error) -> Self {
        let message = e.to_string();
        let position = e.location().map(|l| TextPosition::of(text, l.index()));
        // serde_yaml ends its message with the position given separately here.
        let message = match e.location() {
            Some(l) => {
                let suffix = format!(" at line {} column {}", l.line(), l.column());
                message.strip_suffix(&suffix).unwrap_or(&message).to_owned()
            }
            None => message,
        };
        let mut error = Self::new(
            ScenarioErrorKind::Syntax,
            message,
            "a scenario: `name`, `duration_s`, `objects` and optionally `family`, \
             `table_top_z`, `humans`, `expect`",
            "compare with scenarios/approach-grab.yaml and docs/scenarios.md",
        );
        error.position = position;
        error
    }
}

/// The built-in scenarios, by name: the files of the workspace's `scenarios/` folder
/// (`scenarios/NAME.yaml`), compiled in so the crate works from any directory.
pub const BUILTIN_SCENARIOS: [(&str, &str); 6] = [
    (
        "approach-grab",
        include_str!("../../scenarios/approach-grab.yaml"),
    ),
    (
        "approach-then-leave",
        include_str!("../../scenarios/approach-then-leave.yaml"),
    ),
    ("pass-by", include_str!("../../scenarios/pass-by.yaml")),
    (
        "two-humans",
        include_str!("../../scenarios/two-humans.yaml"),
    ),
    (
        "two-humans-in-turn",
        include_str!("../../scenarios/two-humans-in-turn.yaml"),
    ),
    ("two-cups", include_str!("../../scenarios/two-cups.yaml")),
];

/// The default scenario's path, relative to the workspace root (DESIGN.md §6: the default
/// everywhere a scenario is optional).
pub const DEFAULT_SCENARIO_PATH: &str = "scenarios/approach-grab.yaml";

impl Scenario {
    /// Parses and checks a scenario. Every error carries the position of the offending value
    /// in `text` (when the YAML can be read with positions).
    pub fn from_yaml(text: &str) -> Result<Self, ScenarioError> {
        let scenario: Scenario =
            serde_yaml::from_str(text).map_err(|e| ScenarioError::from_yaml_error(text, &e))?;
        if let Err(mut error) = scenario.validate() {
            let positions = Positions::of(text);
            error.position = error
                .path
                .as_deref()
                .and_then(|p| positions.offset(p))
                .map(|o| TextPosition::of(text, o));
            return Err(error);
        }
        Ok(scenario)
    }

    /// The scenario as YAML ([`Scenario::from_yaml`] reads it back unchanged).
    pub fn to_yaml(&self) -> Result<String, serde_yaml::Error> {
        serde_yaml::to_string(self)
    }

    /// A built-in scenario by name.
    pub fn builtin(name: &str) -> Option<Result<Self, ScenarioError>> {
        BUILTIN_SCENARIOS
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, text)| Self::from_yaml(text))
    }

    /// The default scenario, `approach-grab`.
    pub fn approach_grab() -> Result<Self, ScenarioError> {
        Self::from_yaml(BUILTIN_SCENARIOS[0].1)
    }

    /// What the robot must do in this scene, from the scripts (see [`Expectation`]).
    pub fn expectation(&self) -> Expectation {
        let mut pours = 0;
        let mut served: Vec<String> = Vec::new();
        for human in &self.humans {
            let mut held: Option<&str> = None;
            for action in &human.script {
                match action {
                    HumanAction::Grab { object } if held.is_none() => held = Some(object),
                    HumanAction::Release | HumanAction::PutBack => held = None,
                    HumanAction::WaitUntilFilled { object, .. } if held == Some(object) => {
                        pours += 1;
                        if !served.iter().any(|s| s == object) {
                            served.push(object.clone());
                        }
                        // Waiting on it again is the same request.
                        held = None;
                    }
                    _ => {}
                }
            }
        }
        let unserved = self
            .objects
            .iter()
            .filter(|o| o.kind == ObjectKind::Cup && !served.contains(&o.name))
            .map(|o| o.name.clone())
            .collect();
        Expectation {
            pours,
            served,
            unserved,
        }
    }

    /// Checks what serde cannot: finite numbers in range, known names, no duplicates, no
    /// overlapping bodies, an `expect:` that agrees with the scripts. The error's `path` names
    /// the value; [`Scenario::from_yaml`] turns it into a position.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.validate_numbers()?;
        self.validate_names()?;
        self.validate_layout()?;
        self.validate_scripts()?;
        self.validate_family_and_expectation()
    }

    fn validate_numbers(&self) -> Result<(), ScenarioError> {
        finite(self.duration_s, "duration_s")?;
        if self.duration_s <= 0.0 || self.duration_s > MAX_DURATION_S {
            let message = if self.duration_s <= 0.0 {
                "duration_s must be positive".to_owned()
            } else {
                format!("duration_s is {} s, longer than a day", self.duration_s)
            };
            return Err(at(
                ScenarioError::new(
                    ScenarioErrorKind::OutOfRange,
                    message,
                    format!("a duration in (0, {MAX_DURATION_S}] s"),
                    "give the episode length in seconds, e.g. `duration_s: 45`",
                ),
                "duration_s",
            ));
        }
        finite(self.table_top_z, "table_top_z")?;
        let [lo, hi] = TABLE_TOP_RANGE_M;
        if !(lo..=hi).contains(&self.table_top_z) {
            return Err(at(
                ScenarioError::new(
                    ScenarioErrorKind::OutOfRange,
                    format!("table_top_z is {} m", self.table_top_z),
                    format!("a table-top height in [{lo}, {hi}] m"),
                    "leave it out for the default 0.2 m",
                ),
                "table_top_z",
            ));
        }
        for (i, o) in self.objects.iter().enumerate() {
            for k in 0..2 {
                finite(o.at[k], &format!("objects[{i}].at[{k}]"))?;
                finite(o.jitter[k], &format!("objects[{i}].jitter[{k}]"))?;
            }
        }
        for (j, h) in self.humans.iter().enumerate() {
            for k in 0..2 {
                finite(h.start[k], &format!("humans[{j}].start[{k}]"))?;
            }
            for (n, action) in h.script.iter().enumerate() {
                let path = format!("humans[{j}].script[{n}]");
                match action {
                    HumanAction::WalkTo { x, y, speed } => {
                        finite(*x, &format!("{path}.walk_to.x"))?;
                        finite(*y, &format!("{path}.walk_to.y"))?;
                        finite(*speed, &format!("{path}.walk_to.speed"))?;
                    }
                    HumanAction::Approach {
                        distance, speed, ..
                    } => {
                        finite(*distance, &format!("{path}.approach.distance"))?;
                        finite(*speed, &format!("{path}.approach.speed"))?;
                    }
                    HumanAction::Wait { seconds } => {
                        finite(*seconds, &format!("{path}.wait.seconds"))?;
                    }
                    HumanAction::WaitUntilFilled { timeout_s, .. } => {
                        finite(*timeout_s, &format!("{path}.wait_until_filled.timeout_s"))?;
                    }
                    _ => {}
                }
            }
        }
        Ok(())
    }

    fn validate_names(&self) -> Result<(), ScenarioError> {
        for (i, o) in self.objects.iter().enumerate() {
            if self.objects[..i].iter().any(|p| p.name == o.name) {
                return Err(at(
                    ScenarioError::new(
                        ScenarioErrorKind::Duplicate,
                        format!("object `{}` is placed twice", o.name),
                        "a name used by one object only",
                        format!(
                            "number the instances, e.g. `{}#2`",
                            crate::camera::class_of(&o.name)
                        ),
                    ),
                    format!("objects[{i}].name"),
                ));
            }
        }
        for (j, h) in self.humans.iter().enumerate() {
            if self.humans[..j].iter().any(|p| p.id == h.id) {
                let free = (1..).find(|id| self.humans.iter().all(|p| p.id != *id));
                return Err(at(
                    ScenarioError::new(
                        ScenarioErrorKind::Duplicate,
                        format!("human id {} is used twice", h.id),
                        "an id used by one human only",
                        format!("give this human another id, e.g. {}", free.unwrap_or(0)),
                    ),
                    format!("humans[{j}].id"),
                ));
            }
        }
        let names: Vec<&str> = self.objects.iter().map(|o| o.name.as_str()).collect();
        for (j, h) in self.humans.iter().enumerate() {
            for (n, action) in h.script.iter().enumerate() {
                let Some((verb, object)) = action_object(action) else {
                    continue;
                };
                if !names.contains(&object) {
                    let help = match closest(object, &names) {
                        Some(near) => format!("did you mean `{near}`?"),
                        None => "place the object under `objects:` first".to_owned(),
                    };
                    return Err(at(
                        ScenarioError::new(
                            ScenarioErrorKind::UnknownName,
                            format!("human {} refers to unknown object `{object}`", h.id),
                            format!("one of the placed objects: {}", list(&names)),
                            help,
                        ),
                        format!("humans[{j}].script[{n}].{verb}.object"),
                    ));
                }
            }
        }
        Ok(())
    }

    fn validate_layout(&self) -> Result<(), ScenarioError> {
        let on_floor = |p: [f64; 2]| p.iter().all(|v| v.abs() <= FLOOR_HALF_EXTENT_M);
        for (i, o) in self.objects.iter().enumerate() {
            if o.jitter.iter().any(|j| *j < 0.0 || *j > MAX_JITTER_M) {
                let k = usize::from(!(0.0..=MAX_JITTER_M).contains(&o.jitter[0]));
                let message = if o.jitter[k] < 0.0 {
                    format!("object `{}` has a negative jitter", o.name)
                } else {
                    format!("object `{}` has a jitter of {} m", o.name, o.jitter[k])
                };
                return Err(at(
                    ScenarioError::new(
                        ScenarioErrorKind::OutOfRange,
                        message,
                        format!("half-ranges in [0, {MAX_JITTER_M}] m"),
                        "the jitter is the half-range of the per-trial offset, e.g. `[0.02, 0.02]`",
                    ),
                    format!("objects[{i}].jitter[{k}]"),
                ));
            }
            let extent = [o.at[0].abs() + o.jitter[0], o.at[1].abs() + o.jitter[1]];
            if !on_floor(extent) {
                return Err(at(
                    ScenarioError::new(
                        ScenarioErrorKind::OutOfRange,
                        format!(
                            "object `{}` may be placed off the floor (|x|, |y| ≤ {FLOOR_HALF_EXTENT_M} m)",
                            o.name
                        ),
                        format!(
                            "a table position, x in {:?} m, y in {:?} m",
                            TABLE_AREA.0, TABLE_AREA.1
                        ),
                        "objects stand on the table; e.g. `at: [0.6, -0.15]`",
                    ),
                    format!("objects[{i}].at"),
                ));
            }
        }
        for (i, o) in self.objects.iter().enumerate() {
            let r = o.kind.spec().radius;
            let (xs, ys) = TABLE_AREA;
            let on_table = o.at[0] - o.jitter[0] - r >= xs[0]
                && o.at[0] + o.jitter[0] + r <= xs[1]
                && o.at[1] - o.jitter[1] - r >= ys[0]
                && o.at[1] + o.jitter[1] + r <= ys[1];
            if !on_table {
                return Err(at(
                    ScenarioError::new(
                        ScenarioErrorKind::OutOfRange,
                        format!(
                            "object `{}` may stand off the table top (x {}–{} m, y {}–{} m)",
                            o.name, xs[0], xs[1], ys[0], ys[1]
                        ),
                        format!(
                            "its whole footprint (radius {r:.3} m, plus the jitter) on the table"
                        ),
                        format!(
                            "move it to x in [{:.3}, {:.3}], y in [{:.3}, {:.3}]",
                            xs[0] + r + o.jitter[0],
                            xs[1] - r - o.jitter[0],
                            ys[0] + r + o.jitter[1],
                            ys[1] - r - o.jitter[1]
                        ),
                    ),
                    format!("objects[{i}].at"),
                ));
            }
            for p in &self.objects[..i] {
                let gap_needed = r + p.kind.spec().radius;
                let centres = Vector2::new(o.at[0] - p.at[0], o.at[1] - p.at[1]).norm();
                let slack = Vector2::new(o.jitter[0], o.jitter[1]).norm()
                    + Vector2::new(p.jitter[0], p.jitter[1]).norm();
                if centres - slack < gap_needed {
                    return Err(at(
                        ScenarioError::new(
                            ScenarioErrorKind::Overlap,
                            format!(
                                "objects `{}` and `{}` may overlap: their axes can come {:.3} m apart",
                                p.name,
                                o.name,
                                (centres - slack).max(0.0)
                            ),
                            format!(
                                "axes at least {gap_needed:.3} m apart (the radii) after the jitter"
                            ),
                            format!(
                                "move `{}` away from `{}` or reduce the jitter",
                                o.name, p.name
                            ),
                        ),
                        format!("objects[{i}].at"),
                    ));
                }
            }
        }
        for (j, h) in self.humans.iter().enumerate() {
            if !on_floor(h.start) {
                return Err(at(
                    ScenarioError::new(
                        ScenarioErrorKind::OutOfRange,
                        format!(
                            "human {} starts off the floor (|x|, |y| ≤ {FLOOR_HALF_EXTENT_M} m)",
                            h.id
                        ),
                        format!("a floor point with |x|, |y| ≤ {FLOOR_HALF_EXTENT_M} m"),
                        "start around the table, e.g. `start: [3.6, -1.8]`",
                    ),
                    format!("humans[{j}].start"),
                ));
            }
            let (xs, ys) = TABLE_AREA;
            let nearest = Vector2::new(
                h.start[0].clamp(xs[0], xs[1]),
                h.start[1].clamp(ys[0], ys[1]),
            );
            if (nearest - Vector2::new(h.start[0], h.start[1])).norm() < TORSO_RADIUS {
                return Err(at(
                    ScenarioError::new(
                        ScenarioErrorKind::Overlap,
                        format!("human {} starts inside the table", h.id),
                        format!(
                            "a start at least {TORSO_RADIUS} m (the torso radius) outside the table \
                             (x {}–{} m, y {}–{} m)",
                            xs[0], xs[1], ys[0], ys[1]
                        ),
                        "start around the table, e.g. `start: [3.6, -1.8]`",
                    ),
                    format!("humans[{j}].start"),
                ));
            }
        }
        Ok(())
    }

    fn validate_scripts(&self) -> Result<(), ScenarioError> {
        let speed_range = |speed: f64, path: String| {
            if speed > 0.0 && speed <= MAX_WALK_SPEED {
                return Ok(());
            }
            Err(at(
                ScenarioError::new(
                    ScenarioErrorKind::OutOfRange,
                    format!("walking speed {speed} m/s"),
                    format!("a speed in (0, {MAX_WALK_SPEED}] m/s"),
                    "people walk at about 0.2–1.5 m/s; use `wait` to stand still",
                ),
                path,
            ))
        };
        let seconds_range = |seconds: f64, what: &str, path: String| {
            if (0.0..=MAX_DURATION_S).contains(&seconds) {
                return Ok(());
            }
            Err(at(
                ScenarioError::new(
                    ScenarioErrorKind::OutOfRange,
                    format!("{what} of {seconds} s"),
                    format!("a time in [0, {MAX_DURATION_S}] s"),
                    "leave the step out instead of a negative time",
                ),
                path,
            ))
        };
        for (j, h) in self.humans.iter().enumerate() {
            for (n, action) in h.script.iter().enumerate() {
                let path = format!("humans[{j}].script[{n}]");
                match action {
                    HumanAction::WalkTo { x, y, speed } => {
                        speed_range(*speed, format!("{path}.walk_to.speed"))?;
                        for (value, key) in [(x, "x"), (y, "y")] {
                            if value.abs() > FLOOR_HALF_EXTENT_M {
                                return Err(at(
                                    ScenarioError::new(
                                        ScenarioErrorKind::OutOfRange,
                                        format!(
                                            "human {} walks off the floor ({key} = {value} m)",
                                            h.id
                                        ),
                                        format!(
                                            "a floor point with |x|, |y| ≤ {FLOOR_HALF_EXTENT_M} m"
                                        ),
                                        "walk to a point around the table, e.g. `{ x: 3.6, y: 1.5, speed: 0.5 }`",
                                    ),
                                    format!("{path}.walk_to.{key}"),
                                ));
                            }
                        }
                    }
                    HumanAction::Approach {
                        object,
                        distance,
                        speed,
                        ..
                    } => {
                        speed_range(*speed, format!("{path}.approach.speed"))?;
                        let radius = self
                            .objects
                            .iter()
                            .find(|o| &o.name == object)
                            .map_or(0.0, |o| o.kind.spec().radius);
                        let least = TORSO_RADIUS + radius;
                        if *distance < least || *distance > MAX_APPROACH_DISTANCE_M {
                            return Err(at(
                                ScenarioError::new(
                                    ScenarioErrorKind::OutOfRange,
                                    format!("approach distance {distance} m to `{object}`"),
                                    format!(
                                        "a stand-off in [{least:.3}, {MAX_APPROACH_DISTANCE_M}] m \
                                         (the torso must not touch the object)"
                                    ),
                                    "standing at the table is about `distance: 0.5`",
                                ),
                                format!("{path}.approach.distance"),
                            ));
                        }
                    }
                    HumanAction::Wait { seconds } => {
                        seconds_range(*seconds, "a wait", format!("{path}.wait.seconds"))?;
                    }
                    HumanAction::WaitUntilFilled { timeout_s, .. } => seconds_range(
                        *timeout_s,
                        "a timeout",
                        format!("{path}.wait_until_filled.timeout_s"),
                    )?,
                    _ => {}
                }
            }
        }
        Ok(())
    }

    fn validate_family_and_expectation(&self) -> Result<(), ScenarioError> {
        if let Some(family) = &self.family {
            let names: Vec<&str> = crate::families::FAMILIES.iter().map(|f| f.name).collect();
            if !names.contains(&family.as_str()) {
                let help = match closest(family, &names) {
                    Some(near) => format!("did you mean `{near}`? (`hoi-bt scenario list`)"),
                    None => "`hoi-bt scenario list` prints the families".to_owned(),
                };
                return Err(at(
                    ScenarioError::new(
                        ScenarioErrorKind::UnknownName,
                        format!("unknown scene family `{family}`"),
                        format!("one of {}", list(&names)),
                        help,
                    ),
                    "family",
                ));
            }
        }
        if let Some(expect) = &self.expect {
            let derived = self.expectation();
            let wrong = if expect.pours != derived.pours {
                Some(("pours", format!("{}", derived.pours)))
            } else if expect.served != derived.served {
                Some(("served", format!("{:?}", derived.served)))
            } else if expect.unserved != derived.unserved {
                Some(("unserved", format!("{:?}", derived.unserved)))
            } else {
                None
            };
            if let Some((key, value)) = wrong {
                return Err(at(
                    ScenarioError::new(
                        ScenarioErrorKind::Expectation,
                        format!("`expect.{key}` disagrees with the scripts"),
                        format!(
                            "`{key}: {value}` (a cup is served when a human grabs it and waits on \
                             it with `wait_until_filled` before letting go)"
                        ),
                        format!("write `{key}: {value}`, or leave `expect` out"),
                    ),
                    format!("expect.{key}"),
                ));
            }
        }
        Ok(())
    }

    /// Bottom-centre positions of the objects for one trial: nominal plus a seeded offset.
    pub fn placements(&self, seed: u64) -> Vec<Vector3<f64>> {
        let mut rng = SplitMix64::new(seed);
        self.objects
            .iter()
            .map(|o| {
                let dx = rng.uniform(-o.jitter[0], o.jitter[0]);
                let dy = rng.uniform(-o.jitter[1], o.jitter[1]);
                Vector3::new(o.at[0] + dx, o.at[1] + dy, self.table_top_z)
            })
            .collect()
    }

    /// Start positions of the humans.
    pub fn human_starts(&self) -> Vec<Vector2<f64>> {
        self.humans
            .iter()
            .map(|h| Vector2::new(h.start[0], h.start[1]))
            .collect()
    }
}

/// The verb and object of an action that names an object.
fn action_object(action: &HumanAction) -> Option<(&'static str, &str)> {
    match action {
        HumanAction::Approach { object, .. } => Some(("approach", object)),
        HumanAction::Reach { object } => Some(("reach", object)),
        HumanAction::Grab { object } => Some(("grab", object)),
        HumanAction::WaitUntilFilled { object, .. } => Some(("wait_until_filled", object)),
        _ => None,
    }
}

fn at(mut error: ScenarioError, path: impl Into<String>) -> ScenarioError {
    error.path = Some(path.into());
    error
}

fn finite(value: f64, path: &str) -> Result<(), ScenarioError> {
    if value.is_finite() {
        return Ok(());
    }
    Err(at(
        ScenarioError::new(
            ScenarioErrorKind::NotFinite,
            format!("`{path}` is not a finite number"),
            "a finite number",
            "YAML's `.nan` and `.inf` are not positions, speeds or times; write a number",
        ),
        path,
    ))
}

fn list(names: &[&str]) -> String {
    if names.is_empty() {
        return "(none)".to_owned();
    }
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The candidate nearest to `name` by edit distance, if it is near enough to be a typo.
fn closest<'a>(name: &str, candidates: &[&'a str]) -> Option<&'a str> {
    fn distance(a: &str, b: &str) -> usize {
        let b: Vec<char> = b.chars().collect();
        let mut row: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.chars().enumerate() {
            let mut previous = row[0];
            row[0] = i + 1;
            for (j, cb) in b.iter().enumerate() {
                let here = row[j + 1];
                row[j + 1] = (previous + usize::from(ca != *cb))
                    .min(row[j] + 1)
                    .min(here + 1);
                previous = here;
            }
        }
        row[b.len()]
    }
    candidates
        .iter()
        .map(|c| (distance(name, c), *c))
        .filter(|(d, c)| *d <= (c.chars().count() / 2).max(2))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// Byte offsets of the values of a YAML text by their path (`objects[0].at[1]`), read with
/// marked-yaml, which keeps a position for every node (serde gives none once the text parsed).
#[derive(Debug, Default)]
struct Positions {
    offsets: std::collections::HashMap<String, usize>,
}

impl Positions {
    /// The positions of `text`; none when marked-yaml cannot read it (e.g. anchors, which
    /// serde_yaml accepts).
    fn of(text: &str) -> Self {
        let options = marked_yaml::LoaderOptions::default();
        // marked-yaml has internal assertions; a bug there must not take the caller down.
        let parsed =
            std::panic::catch_unwind(|| marked_yaml::parse_yaml_with_options(0, text, options));
        let mut positions = Self::default();
        let Ok(Ok(root)) = parsed else {
            return positions;
        };
        // marked-yaml counts characters; the rest of the code counts bytes.
        let bytes: Option<Vec<usize>> =
            (!text.is_ascii()).then(|| text.char_indices().map(|(b, _)| b).collect());
        let to_byte = |character: usize| match &bytes {
            Some(b) => b.get(character).copied().unwrap_or(text.len()),
            None => character,
        };
        positions.walk(&root, String::new(), &to_byte);
        positions
    }

    fn walk(&mut self, node: &marked_yaml::Node, path: String, to_byte: &dyn Fn(usize) -> usize) {
        if let Some(start) = node.span().start() {
            self.offsets
                .insert(path.clone(), to_byte(start.character()));
        }
        match node {
            marked_yaml::Node::Mapping(map) => {
                for (key, value) in map.iter() {
                    let child = if path.is_empty() {
                        key.as_str().to_owned()
                    } else {
                        format!("{path}.{}", key.as_str())
                    };
                    self.walk(value, child, to_byte);
                }
            }
            marked_yaml::Node::Sequence(items) => {
                for (i, item) in items.iter().enumerate() {
                    self.walk(item, format!("{path}[{i}]"), to_byte);
                }
            }
            marked_yaml::Node::Scalar(_) => {}
        }
    }

    /// The offset of `path`, or of its nearest ancestor that has one.
    fn offset(&self, path: &str) -> Option<usize> {
        let mut path = path;
        loop {
            if let Some(o) = self.offsets.get(path) {
                return Some(*o);
            }
            let cut = path.rfind(['.', '['])?;
            path = &path[..cut];
        }
    }
}

/// SplitMix64 (Steele et al. 2014): a tiny, seedable, platform-independent generator, enough for
/// placements.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator for `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[lo, hi)` (`lo` when the range is empty).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo).max(0.0) * unit
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_scenario_parses() {
        for (name, _) in BUILTIN_SCENARIOS {
            let s = Scenario::builtin(name).unwrap().unwrap();
            assert_eq!(s.name, name);
        }
    }

    #[test]
    fn unknown_objects_and_fields_are_rejected_with_positions() {
        let bad = "name: x\nduration_s: 5\nobjects: []\nhumans:\n  - id: 1\n    start: [1, 1]\n    script:\n      - reach: { object: cup }\n";
        let e = Scenario::from_yaml(bad).unwrap_err();
        assert_eq!(e.kind, ScenarioErrorKind::UnknownName);
        assert!(e.message.contains("unknown object `cup`"), "{e}");
        assert_eq!(e.position.map(|p| (p.line, p.column)), Some((8, 26)));
        let typo = "name: x\nduration_s: 5\nobject: []\n";
        let e = Scenario::from_yaml(typo).unwrap_err();
        assert_eq!(e.kind, ScenarioErrorKind::Syntax);
        assert_eq!(e.position.map(|p| (p.line, p.column)), Some((3, 1)));
    }

    #[test]
    fn placements_are_seeded() {
        let s = Scenario::approach_grab().unwrap();
        assert_eq!(s.placements(3), s.placements(3));
        assert_ne!(s.placements(3), s.placements(4));
        for (p, o) in s.placements(5).iter().zip(&s.objects) {
            assert!((p.x - o.at[0]).abs() <= o.jitter[0] && (p.y - o.at[1]).abs() <= o.jitter[1]);
        }
    }

    #[test]
    fn the_expectation_follows_grab_then_wait() {
        let s = Scenario::builtin("two-humans-in-turn").unwrap().unwrap();
        let e = s.expectation();
        assert_eq!(e.pours, 2);
        assert_eq!(e.served, ["cup#1", "cup#2"]);
        assert!(e.unserved.is_empty());
        let s = Scenario::builtin("two-cups").unwrap().unwrap();
        assert_eq!(s.expectation().served, ["cup#2"]);
        assert_eq!(s.expectation().unserved, ["cup#1"]);
        for name in ["pass-by", "approach-then-leave"] {
            let e = Scenario::builtin(name).unwrap().unwrap().expectation();
            assert_eq!((e.pours, e.served.len()), (0, 0), "{name}");
        }
    }

    #[test]
    fn positions_follow_paths_through_flow_and_block_style() {
        let text =
            "name: x\nobjects:\n  - { name: a, at: [1, 2] }\n  - name: \"é\"\n    at: [3, 4]\n";
        let p = Positions::of(text);
        let pos = |path: &str| p.offset(path).map(|o| TextPosition::of(text, o));
        assert_eq!(
            pos("objects[0].at[1]").map(|p| (p.line, p.column)),
            Some((3, 24))
        );
        assert_eq!(
            pos("objects[1].at").map(|p| (p.line, p.column)),
            Some((5, 9))
        );
        // A path below a value falls back to the value.
        assert_eq!(
            pos("objects[1].at[0].x").map(|p| (p.line, p.column)),
            Some((5, 10))
        );
    }
}

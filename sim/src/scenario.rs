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

use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::human::HumanAction;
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

/// A scenario: layout and human scripts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name.
    pub name: String,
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
}

fn default_table_top() -> f64 {
    0.2
}

/// A scenario that cannot be used.
#[derive(Debug, Error)]
pub enum ScenarioError {
    /// The YAML does not parse into a scenario (the message carries line and column).
    #[error("invalid scenario: {0}")]
    Parse(#[from] serde_yaml::Error),
    /// The file is consistent YAML but names something that does not exist, or repeats a name.
    #[error("invalid scenario: {0}")]
    Invalid(String),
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
    /// Parses and checks a scenario.
    pub fn from_yaml(text: &str) -> Result<Self, ScenarioError> {
        let scenario: Scenario = serde_yaml::from_str(text)?;
        scenario.validate()?;
        Ok(scenario)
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

    fn validate(&self) -> Result<(), ScenarioError> {
        let names: Vec<&str> = self.objects.iter().map(|o| o.name.as_str()).collect();
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                return Err(ScenarioError::Invalid(format!(
                    "object `{n}` is placed twice"
                )));
            }
        }
        let mut ids: Vec<u32> = Vec::new();
        for h in &self.humans {
            if ids.contains(&h.id) {
                return Err(ScenarioError::Invalid(format!(
                    "human id {} is used twice",
                    h.id
                )));
            }
            ids.push(h.id);
            for action in &h.script {
                let object = match action {
                    HumanAction::Approach { object, .. }
                    | HumanAction::Reach { object }
                    | HumanAction::Grab { object }
                    | HumanAction::WaitUntilFilled { object, .. } => Some(object),
                    _ => None,
                };
                if let Some(object) = object {
                    if !names.contains(&object.as_str()) {
                        return Err(ScenarioError::Invalid(format!(
                            "human {} refers to unknown object `{object}`",
                            h.id
                        )));
                    }
                }
            }
        }
        if self.duration_s.is_nan() || self.duration_s <= 0.0 {
            return Err(ScenarioError::Invalid("duration_s must be positive".into()));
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
        assert!(
            matches!(Scenario::from_yaml(bad), Err(ScenarioError::Invalid(m)) if m.contains("unknown object `cup`"))
        );
        let typo = "name: x\nduration_s: 5\nobject: []\n";
        let err = Scenario::from_yaml(typo).unwrap_err().to_string();
        assert!(err.contains("line"), "{err}");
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
}

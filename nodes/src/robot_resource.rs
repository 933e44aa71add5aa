//! [`RobotResource`]: the typed resource through which skill nodes reach the robot, and
//! [`SkillLibrary`], where they find their skills.
//!
//! The robot is a *shared handle*, `Arc<Mutex<dyn Robot + Send>>`: the run loop keeps its own
//! clone of the concrete robot (e.g. `Arc<Mutex<SimWorld>>`) and steps the simulator at 1 kHz
//! between ticks, while the nodes, at each tick, lock it for the few calls they make (read the
//! state, stream a setpoint). Nothing holds the lock across ticks.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, MutexGuard};

use bt_engine::NodeError;
use hoi_robot::Robot;
use hoi_robot::dmp::{CartesianDmp, Demonstration, DmpParams};

/// A robot shared between the run loop (which steps it) and the nodes (which command it).
pub type SharedRobot = Arc<Mutex<dyn Robot + Send>>;

/// The robot the skill nodes command (`DmpSkill`, `ImpedanceMove`, `Gripper`).
#[derive(Clone)]
pub struct RobotResource {
    robot: SharedRobot,
}

impl std::fmt::Debug for RobotResource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RobotResource").finish_non_exhaustive()
    }
}

impl RobotResource {
    /// Wraps a shared robot; keep a clone of the `Arc` to step a simulator between ticks.
    pub fn new(robot: SharedRobot) -> Self {
        Self { robot }
    }

    /// The shared handle.
    pub fn handle(&self) -> SharedRobot {
        Arc::clone(&self.robot)
    }

    /// Locks the robot; a poisoned lock (a panic elsewhere while it was held) is a node error.
    pub fn lock(&self) -> Result<MutexGuard<'_, dyn Robot + Send + 'static>, NodeError> {
        self.robot
            .lock()
            .map_err(|_| NodeError::new("the robot's lock is poisoned (a panic while held)"))
    }
}

/// Where skills live: `DIR/NAME.json` (a fitted skill) or `DIR/NAME.csv` (a demonstration,
/// fitted with the default DMP parameters when the tree is built). Without this resource
/// nodes use `skills/` relative to the working directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SkillLibrary {
    /// The skills directory.
    pub dir: PathBuf,
}

impl Default for SkillLibrary {
    fn default() -> Self {
        Self {
            dir: PathBuf::from("skills"),
        }
    }
}

/// Why a skill could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum SkillLoadError {
    /// The name has characters other than letters, digits, `_` and `-`.
    #[error("`{0}` is not a skill name (letters, digits, `_` and `-` only)")]
    BadName(String),
    /// Neither `NAME.json` nor `NAME.csv` exists.
    #[error("skill `{name}`: neither {json} nor {csv} exists")]
    Missing {
        /// The skill name.
        name: String,
        /// The JSON path tried.
        json: String,
        /// The CSV path tried.
        csv: String,
    },
    /// A file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// What went wrong.
        source: std::io::Error,
    },
    /// The skill file is invalid.
    #[error("{path}: {message}")]
    Invalid {
        /// The file.
        path: String,
        /// What is wrong.
        message: String,
    },
}

impl SkillLibrary {
    /// A library in `dir`.
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        Self { dir: dir.into() }
    }

    /// Loads `NAME.json`, or fits `NAME.csv` when there is no JSON.
    pub fn load(&self, name: &str) -> Result<CartesianDmp, SkillLoadError> {
        load_skill(&self.dir, name)
    }
}

/// Loads the skill `name` from `dir` (see [`SkillLibrary`]).
pub fn load_skill(dir: &Path, name: &str) -> Result<CartesianDmp, SkillLoadError> {
    let valid = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if !valid {
        return Err(SkillLoadError::BadName(name.to_owned()));
    }
    let json = dir.join(format!("{name}.json"));
    let csv = dir.join(format!("{name}.csv"));
    let read = |p: &Path| {
        std::fs::read_to_string(p).map_err(|source| SkillLoadError::Io {
            path: p.display().to_string(),
            source,
        })
    };
    let invalid = |p: &Path, message: String| SkillLoadError::Invalid {
        path: p.display().to_string(),
        message,
    };
    if json.is_file() {
        let text = read(&json)?;
        return CartesianDmp::from_json(&text).map_err(|e| invalid(&json, e.to_string()));
    }
    if csv.is_file() {
        let text = read(&csv)?;
        let demo = Demonstration::from_csv(&text).map_err(|e| invalid(&csv, e.to_string()))?;
        return CartesianDmp::fit(&demo, DmpParams::default())
            .map_err(|e| invalid(&csv, e.to_string()));
    }
    Err(SkillLoadError::Missing {
        name: name.to_owned(),
        json: json.display().to_string(),
        csv: csv.display().to_string(),
    })
}

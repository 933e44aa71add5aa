//! The Cartesian DMP: a position DMP and an orientation DMP on one phase, fitted to one
//! demonstration, rolled out to a new start, goal and duration, stored as JSON.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::demo::{Demonstration, unit_quaternion_wxyz};
use super::forcing::Basis;
use super::obstacle::ObstacleAvoidance;
use super::orientation::{OrientationState, OrientationSystem, fit_orientation_weights};
use super::position::{PositionState, PositionSystem, fit_position_weights};
use super::{DmpError, DmpParams, Integrator};

/// The most samples one [`CartesianDmp::rollout`] returns (2.8 h at 1 kHz).
pub const MAX_ROLLOUT_SAMPLES: usize = 10_000_000;

/// A skill: position and orientation DMPs learned from one demonstration.
///
/// Serialises (serde) to the skill-file layout; deserialising validates it. The layout
/// (JSON, [`SKILL_FORMAT`] version [`SKILL_FORMAT_VERSION`]):
/// `{"format", "version", "params": DmpParams, "duration": s, "start"/"goal":
/// {"position": [x, y, z], "orientation_wxyz": [w, x, y, z]}, "weights_position": [[…n],
/// […n], […n]], "weights_orientation": [[…n], […n], […n]]}` with n =
/// `params.n_weights_per_dim`; positions in m in the robot's base frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SkillFile", into = "SkillFile")]
pub struct CartesianDmp {
    params: DmpParams,
    /// The demonstration's duration (s).
    duration: f64,
    start: Isometry3<f64>,
    goal: Isometry3<f64>,
    weights_position: [Vec<f64>; 3],
    weights_orientation: [Vec<f64>; 3],
}

/// One sample of a rollout.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartesianSample {
    /// Time since the rollout's start (s).
    pub time: f64,
    /// TCP position (m).
    pub position: Vector3<f64>,
    /// TCP orientation.
    pub orientation: UnitQuaternion<f64>,
    /// TCP linear velocity (m/s): the controller's feed-forward.
    pub velocity: Vector3<f64>,
    /// TCP angular velocity in the base frame (rad/s): the controller's feed-forward.
    pub angular_velocity: Vector3<f64>,
}

impl CartesianSample {
    /// The sample's pose.
    pub fn pose(&self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.position), self.orientation)
    }
}

impl CartesianDmp {
    /// Fits both DMPs to `demo` as movement_primitives' `CartesianDMP.imitate` does: start
    /// and goal are the first and last samples, the duration the demo's.
    pub fn fit(demo: &Demonstration, params: DmpParams) -> Result<Self, DmpError> {
        params.validate()?;
        let times = demo.times();
        if demo.len() < 2 {
            return Err(DmpError::InvalidDemonstration(
                "fewer than two samples".to_owned(),
            ));
        }
        let positions = demo.positions();
        let orientations = demo.orientations();
        if positions.iter().any(|p| !p.iter().all(|v| v.is_finite())) {
            return Err(DmpError::InvalidDemonstration(
                "a position is not finite".to_owned(),
            ));
        }
        let basis = Basis::new(&params);
        let weights_position = fit_position_weights(times, positions, &params, &basis)?;
        let weights_orientation = fit_orientation_weights(times, orientations, &params, &basis)?;
        let pose =
            |i: usize| Isometry3::from_parts(Translation3::from(positions[i]), orientations[i]);
        Ok(Self {
            duration: demo.duration(),
            start: pose(0),
            goal: pose(demo.len() - 1),
            params,
            weights_position,
            weights_orientation,
        })
    }

    /// The metaparameters.
    pub fn params(&self) -> &DmpParams {
        &self.params
    }

    /// The demonstration's duration (s): a rollout's default.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The demonstration's first pose: a rollout's default start.
    pub fn start_pose(&self) -> Isometry3<f64> {
        self.start
    }

    /// The demonstration's last pose: a rollout's default goal.
    pub fn goal_pose(&self) -> Isometry3<f64> {
        self.goal
    }

    /// Position forcing-term weights, `[dimension x, y, z][basis function]`.
    pub fn weights_position(&self) -> &[Vec<f64>; 3] {
        &self.weights_position
    }

    /// Orientation forcing-term weights, `[rotation-vector component][basis function]`.
    pub fn weights_orientation(&self) -> &[Vec<f64>; 3] {
        &self.weights_orientation
    }

    /// Starts a rollout from `start` (at rest) toward `goal` taking `duration` seconds,
    /// to be advanced with [`CartesianRollout::step`] (e.g. once per control tick).
    pub fn execute(
        &self,
        start: &Isometry3<f64>,
        goal: &Isometry3<f64>,
        duration: f64,
    ) -> Result<CartesianRollout, DmpError> {
        if !(duration > 0.0 && duration.is_finite()) {
            return Err(DmpError::InvalidRollout(format!(
                "duration {duration} s; expected a finite value > 0"
            )));
        }
        for (name, pose) in [("start", start), ("goal", goal)] {
            let finite = pose.translation.vector.iter().all(|v| v.is_finite())
                && pose.rotation.coords.iter().all(|v| v.is_finite());
            if !finite {
                return Err(DmpError::InvalidRollout(format!(
                    "the {name} pose is not finite"
                )));
            }
        }
        let p = &self.params;
        Ok(CartesianRollout {
            basis: Basis::new(p),
            integrator: p.integrator,
            position: PositionSystem {
                alpha_y: p.alpha_y,
                beta_y: p.beta_y,
                scaling: p.scaling,
                weights: self.weights_position.clone(),
                start: start.translation.vector,
                goal: goal.translation.vector,
                tau: duration,
                avoidance: None,
            },
            orientation: OrientationSystem {
                alpha_y: p.alpha_y,
                beta_y: p.beta_y,
                scaling: p.scaling,
                weights: self.weights_orientation.clone(),
                start: start.rotation,
                goal: goal.rotation,
                tau: duration,
            },
            time: 0.0,
            position_state: PositionState {
                position: start.translation.vector,
                velocity: Vector3::zeros(),
            },
            orientation_state: OrientationState {
                orientation: start.rotation,
                angular_velocity: Vector3::zeros(),
            },
        })
    }

    /// The whole rollout from `start` to `goal` in `duration` seconds, one sample every
    /// `dt` seconds from 0 to `duration` inclusive (the last step shortened when `dt` does
    /// not divide the duration).
    pub fn rollout(
        &self,
        start: &Isometry3<f64>,
        goal: &Isometry3<f64>,
        duration: f64,
        dt: f64,
    ) -> Result<Vec<CartesianSample>, DmpError> {
        let mut execution = self.execute(start, goal, duration)?;
        let times = rollout_times(duration, dt)?;
        let mut samples = Vec::with_capacity(times.len());
        samples.push(execution.sample());
        for pair in times.windows(2) {
            samples.push(execution.advance_to(pair[1])?);
        }
        Ok(samples)
    }

    /// The rollout with the demonstration's start, goal and duration.
    pub fn reproduce(&self, dt: f64) -> Result<Vec<CartesianSample>, DmpError> {
        self.rollout(&self.start, &self.goal, self.duration, dt)
    }

    /// The skill file: pretty JSON of [`CartesianDmp`]'s serde form.
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string_pretty(&SkillFile::from(self.clone()))
    }

    /// Reads and validates a skill file.
    pub fn from_json(text: &str) -> Result<Self, SkillFileError> {
        let file: SkillFile = serde_json::from_str(text).map_err(|e| SkillFileError::Json {
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })?;
        Self::try_from(file)
    }
}

/// The sample times of [`CartesianDmp::rollout`]: `0, dt, 2 dt, …, duration`, the last
/// step shortened if `dt` does not divide the duration (a remainder below 1e-9 steps
/// counts as none); at most [`MAX_ROLLOUT_SAMPLES`].
pub fn rollout_times(duration: f64, dt: f64) -> Result<Vec<f64>, DmpError> {
    if !(duration > 0.0 && duration.is_finite()) {
        return Err(DmpError::InvalidRollout(format!(
            "duration {duration} s; expected a finite value > 0"
        )));
    }
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(DmpError::InvalidRollout(format!(
            "time step {dt} s; expected a finite value > 0"
        )));
    }
    let ratio = duration / dt;
    let steps = if (ratio - ratio.round()).abs() <= 1e-9 * ratio.max(1.0) {
        ratio.round()
    } else {
        ratio.ceil()
    };
    // `steps` is finite or +∞ (duration and dt were checked).
    if steps >= MAX_ROLLOUT_SAMPLES as f64 {
        return Err(DmpError::InvalidRollout(format!(
            "{duration} s at dt {dt} s is more than {MAX_ROLLOUT_SAMPLES} samples"
        )));
    }
    let steps = (steps as usize).max(1);
    let mut times: Vec<f64> = (0..steps).map(|k| k as f64 * dt).collect();
    times.push(duration);
    Ok(times)
}

/// A rollout in progress: the DMP's state, advanced step by step.
#[derive(Debug, Clone, PartialEq)]
pub struct CartesianRollout {
    basis: Basis,
    integrator: Integrator,
    position: PositionSystem,
    orientation: OrientationSystem,
    time: f64,
    position_state: PositionState,
    orientation_state: OrientationState,
}

impl CartesianRollout {
    /// The current sample.
    pub fn sample(&self) -> CartesianSample {
        CartesianSample {
            time: self.time,
            position: self.position_state.position,
            orientation: self.orientation_state.orientation,
            velocity: self.position_state.velocity,
            angular_velocity: self.orientation_state.angular_velocity,
        }
    }

    /// Advances by `h` seconds (finite, > 0) and returns the new sample. Past the
    /// duration the DMP keeps converging to the goal.
    pub fn step(&mut self, h: f64) -> Result<CartesianSample, DmpError> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(DmpError::InvalidRollout(format!(
                "time step {h} s; expected a finite value > 0"
            )));
        }
        let orientation = self.orientation_state.orientation;
        self.position.step(
            &self.basis,
            self.integrator,
            self.time,
            h,
            &mut self.position_state,
            &orientation,
        );
        self.orientation.step(
            &self.basis,
            self.integrator,
            self.time,
            h,
            &mut self.orientation_state,
        );
        self.time += h;
        Ok(self.sample())
    }

    /// Advances to `time` (s since the start, later than [`Self::time`]) and returns the
    /// new sample, whose time is exactly `time` (no accumulated rounding from step sizes).
    pub fn advance_to(&mut self, time: f64) -> Result<CartesianSample, DmpError> {
        let sample = self.step(time - self.time)?;
        self.time = time;
        Ok(CartesianSample { time, ..sample })
    }

    /// Adds the obstacle coupling term to the position DMP (see
    /// [`ObstacleAvoidance`]), fitted to this rollout's goal ([`ObstacleAvoidance::goal`]);
    /// an empty obstacle list changes nothing.
    pub fn with_avoidance(mut self, mut avoidance: ObstacleAvoidance) -> Self {
        avoidance.goal = Some(self.position.goal);
        avoidance.goal_orientation = Some(self.orientation.goal);
        self.position.avoidance = avoidance.is_active().then_some(avoidance);
        self
    }

    /// Time since the start (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The planned duration (s).
    pub fn duration(&self) -> f64 {
        self.position.tau
    }

    /// The goal pose.
    pub fn goal(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(self.position.goal),
            self.orientation.goal,
        )
    }
}

/// Why a skill file could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SkillFileError {
    /// Not JSON of the skill layout.
    #[error("line {line}, column {column}: {message}")]
    Json {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// serde_json's message.
        message: String,
    },
    /// Well-formed but inconsistent.
    #[error("{0}")]
    Invalid(String),
}

/// The identifier in every skill file's `format` field.
pub const SKILL_FORMAT: &str = "hoi-bt/cartesian-dmp";
/// The skill-file layout version this crate writes and reads.
pub const SKILL_FORMAT_VERSION: u32 = 1;

/// A pose in a skill file: position (m) and quaternion with w first.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseFile {
    position: [f64; 3],
    orientation_wxyz: [f64; 4],
}

/// The skill file's layout.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SkillFile {
    format: String,
    version: u32,
    params: DmpParams,
    duration: f64,
    start: PoseFile,
    goal: PoseFile,
    weights_position: [Vec<f64>; 3],
    weights_orientation: [Vec<f64>; 3],
}

impl From<&Isometry3<f64>> for PoseFile {
    fn from(pose: &Isometry3<f64>) -> Self {
        let v = pose.translation.vector;
        let q = pose.rotation.quaternion();
        Self {
            position: [v.x, v.y, v.z],
            orientation_wxyz: [q.w, q.i, q.j, q.k],
        }
    }
}

impl PoseFile {
    fn to_pose(&self, name: &str) -> Result<Isometry3<f64>, SkillFileError> {
        let [w, x, y, z] = self.orientation_wxyz;
        let rotation = unit_quaternion_wxyz(w, x, y, z)
            .map_err(|e| SkillFileError::Invalid(format!("`{name}.orientation_wxyz`: {e}")))?;
        if !self.position.iter().all(|v| v.is_finite()) {
            return Err(SkillFileError::Invalid(format!(
                "`{name}.position` is not finite"
            )));
        }
        Ok(Isometry3::from_parts(
            Translation3::new(self.position[0], self.position[1], self.position[2]),
            rotation,
        ))
    }
}

impl From<CartesianDmp> for SkillFile {
    fn from(dmp: CartesianDmp) -> Self {
        Self {
            format: SKILL_FORMAT.to_owned(),
            version: SKILL_FORMAT_VERSION,
            duration: dmp.duration,
            start: PoseFile::from(&dmp.start),
            goal: PoseFile::from(&dmp.goal),
            params: dmp.params,
            weights_position: dmp.weights_position,
            weights_orientation: dmp.weights_orientation,
        }
    }
}

impl TryFrom<SkillFile> for CartesianDmp {
    type Error = SkillFileError;

    fn try_from(file: SkillFile) -> Result<Self, Self::Error> {
        if file.format != SKILL_FORMAT || file.version != SKILL_FORMAT_VERSION {
            return Err(SkillFileError::Invalid(format!(
                "format `{}` version {}; expected `{SKILL_FORMAT}` version {SKILL_FORMAT_VERSION}",
                file.format, file.version
            )));
        }
        file.params
            .validate()
            .map_err(|e| SkillFileError::Invalid(e.to_string()))?;
        if !(file.duration > 0.0 && file.duration.is_finite()) {
            return Err(SkillFileError::Invalid(format!(
                "duration {}; expected a finite value > 0",
                file.duration
            )));
        }
        let n = file.params.n_weights_per_dim;
        for (name, weights) in [
            ("weights_position", &file.weights_position),
            ("weights_orientation", &file.weights_orientation),
        ] {
            for (dim, row) in weights.iter().enumerate() {
                if row.len() != n {
                    return Err(SkillFileError::Invalid(format!(
                        "`{name}[{dim}]` has {} weights; `params.n_weights_per_dim` is {n}",
                        row.len()
                    )));
                }
                if !row.iter().all(|w| w.is_finite()) {
                    return Err(SkillFileError::Invalid(format!(
                        "`{name}[{dim}]` holds a non-finite weight"
                    )));
                }
            }
        }
        Ok(Self {
            start: file.start.to_pose("start")?,
            goal: file.goal.to_pose("goal")?,
            params: file.params,
            duration: file.duration,
            weights_position: file.weights_position,
            weights_orientation: file.weights_orientation,
        })
    }
}

/// A pose from `[x, y, z, qw, qx, qy, qz]`, the quaternion normalised if within
/// [`super::demo::UNIT_NORM_TOLERANCE`] of unit norm.
pub fn pose_from_xyz_wxyz(values: [f64; 7]) -> Result<Isometry3<f64>, DmpError> {
    let [x, y, z, qw, qx, qy, qz] = values;
    if !values.iter().all(|v| v.is_finite()) {
        return Err(DmpError::InvalidRollout(
            "a pose value is not finite".to_owned(),
        ));
    }
    let rotation = unit_quaternion_wxyz(qw, qx, qy, qz)
        .map_err(|e| DmpError::InvalidRollout(e.to_string()))?;
    Ok(Isometry3::from_parts(Translation3::new(x, y, z), rotation))
}

/// `[x, y, z, qw, qx, qy, qz]` of a pose.
pub fn pose_to_xyz_wxyz(pose: &Isometry3<f64>) -> [f64; 7] {
    let v = pose.translation.vector;
    let q: &Quaternion<f64> = pose.rotation.quaternion();
    [v.x, v.y, v.z, q.w, q.i, q.j, q.k]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_times_cover_the_duration_inclusive() {
        let times = rollout_times(1.0, 0.001).unwrap();
        assert_eq!(times.len(), 1001);
        assert_eq!(times[1000], 1.0);
        let uneven = rollout_times(0.25, 0.1).unwrap();
        assert_eq!(uneven.len(), 4);
        assert_eq!(uneven[3], 0.25);
        assert!((uneven[2] - 0.2).abs() < 1e-15);
        assert_eq!(rollout_times(0.05, 0.1).unwrap(), vec![0.0, 0.05]);
        assert!(rollout_times(1.0, 0.0).is_err());
        assert!(rollout_times(1.0, f64::NAN).is_err());
        assert!(rollout_times(1e9, 1e-3).is_err());
        assert!(rollout_times(-1.0, 1e-3).is_err());
    }

    fn line_demo() -> Demonstration {
        let times: Vec<f64> = (0..=100).map(|k| k as f64 * 0.01).collect();
        let positions = times
            .iter()
            .map(|t| Vector3::new(t * t, 0.5 * t, -t))
            .collect();
        let orientations = times
            .iter()
            .map(|t| UnitQuaternion::from_euler_angles(0.5 * t, 0.0, -t))
            .collect();
        Demonstration::new(times, positions, orientations).unwrap()
    }

    #[test]
    fn skill_file_round_trips_and_rejects_inconsistency() {
        let dmp = CartesianDmp::fit(&line_demo(), DmpParams::default()).unwrap();
        let json = dmp.to_json().unwrap();
        assert_eq!(CartesianDmp::from_json(&json).unwrap(), dmp);

        let truncated = json.replacen(
            "\"weights_position\": [\n    [",
            "\"weights_position\": [\n    [1.0, ",
            1,
        );
        let error = CartesianDmp::from_json(&truncated).unwrap_err();
        assert!(
            error
                .to_string()
                .contains("`weights_position[0]` has 21 weights"),
            "{error}"
        );

        let broken = CartesianDmp::from_json("{\n  \"format\": 3\n}").unwrap_err();
        assert!(
            matches!(broken, SkillFileError::Json { line: 2, .. }),
            "{broken}"
        );
    }

    #[test]
    fn step_rejects_a_bad_time_step() {
        let dmp = CartesianDmp::fit(&line_demo(), DmpParams::default()).unwrap();
        let mut execution = dmp
            .execute(&dmp.start_pose(), &dmp.goal_pose(), 1.0)
            .unwrap();
        assert!(execution.step(0.0).is_err());
        assert!(execution.step(-1.0).is_err());
        assert!(
            dmp.execute(&dmp.start_pose(), &dmp.goal_pose(), 0.0)
                .is_err()
        );
    }
}

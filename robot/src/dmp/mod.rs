//! Dynamic Movement Primitives learned from one demonstration.
//!
//! A [`CartesianDmp`] is a discrete position DMP (three independent dimensions) and a
//! quaternion orientation DMP (Ude et al., ICRA 2014) sharing one phase. It is fitted to
//! one demonstration (`t,x,y,z,qw,qx,qy,qz`, see [`Demonstration`]) and rolled out to a
//! new start, goal and duration; every sample carries the linear and angular velocity the
//! impedance controller feeds forward.
//!
//! The formulation is movement_primitives 0.9.1's (dfki-ric; `dmp/_dmp.py`,
//! `dmp/_cartesian_dmp.py`):
//!
//! - transformation system `τ² ÿ = α_y (β_y (g − y) − τ ẏ) + f(z)` with **no** `(g − y0)`
//!   factor in the forcing term, so a demonstration whose start and goal nearly coincide
//!   in a dimension keeps its shape when sent to a new goal (Ijspeert's factor would
//!   amplify it without bound);
//! - orientation `τ² ω̇ = α_y (β_y Log(g ⊗ q̄) − τ ω) + f_o(z)` with `Log` the rotation
//!   vector, `q̇ = ½ ω ⊗ q` (ω in the base frame);
//! - phase `z = exp(−α t/τ)` with `α = −ln 0.01` (0.01 at the demo's duration);
//! - `f(z) = z Σψ_i w_i / Σψ_i`, Gaussian `ψ_i` centred at the phase of equally spaced
//!   times, neighbours overlapping at 0.8, weights by least squares over all samples;
//! - defaults α_y = 25, β_y = 6.25, 20 weights per dimension (movement_primitives' own
//!   default is 10), no regularisation ([`DmpParams::default`]).
//!
//! It integrates with textbook RK4 (orientation: RK4 in the rotation-vector chart around
//! the current orientation, i.e. Runge–Kutta–Munthe-Kaas, so quaternions stay unit-norm).
//! movement_primitives' own integrators (position RK4 whose forcing term is evaluated one
//! step ahead; orientation semi-implicit Euler) are available as
//! [`Integrator::MovementPrimitives`] to compare against it sample by sample; Pastor et
//! al.'s smooth goal scaling as [`GoalScaling::Smooth`].
//!
//! A rollout can keep clear of obstacles ([`CartesianRollout::with_avoidance`]): a coupling
//! term on the position system's acceleration ([`ObstacleAvoidance`], Park et al. 2008,
//! Hoffmann et al. 2009) that is exactly zero away from every obstacle.

mod cartesian;
mod demo;
mod forcing;
mod obstacle;
mod orientation;
mod position;

pub use cartesian::{
    CartesianDmp, CartesianRollout, CartesianSample, MAX_ROLLOUT_SAMPLES, SKILL_FORMAT,
    SKILL_FORMAT_VERSION, SkillFileError, pose_from_xyz_wxyz, pose_to_xyz_wxyz, rollout_times,
};
pub use demo::{
    DEMO_CSV_HEADER, DemoError, DemoErrorKind, Demonstration, UNIT_NORM_TOLERANCE,
    unit_quaternion_wxyz,
};
pub use obstacle::{Obstacle, ObstacleAvoidance};
pub use orientation::{quaternion_exp, quaternion_log, rotation_angle_between};

use serde::{Deserialize, Serialize};

/// How a new goal changes the forcing term.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GoalScaling {
    /// movement_primitives' default: the forcing term ignores the goal; a new goal only
    /// moves the attractor.
    #[default]
    None,
    /// Pastor et al. (ICRA 2009), movement_primitives' `smooth_scaling=True`: the term
    /// `−β_y (g − y0) z` inside the transformation system blends from the demonstrated
    /// to the new scaling as the phase decays, avoiding a jump at the start.
    Smooth,
}

/// The numerical integrator of a rollout.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Classical fourth-order Runge–Kutta with every stage at its own time; orientation
    /// in the rotation-vector chart (Runge–Kutta–Munthe-Kaas).
    #[default]
    Rk4,
    /// movement_primitives 0.9.1 exactly: position RK4 whose stages evaluate the forcing
    /// term at `t + dt`, `t + 1.5 dt`, `t + 2 dt` (one step ahead), orientation
    /// semi-implicit Euler with the forcing term at `t + dt` (movement_primitives
    /// sub-steps its orientation at `int_dt`; this equals it for `dt = int_dt`, the
    /// 1 ms of the references). For comparisons only: on
    /// the test demonstrations it reproduces them 50–65× less accurately (position RMSE
    /// 0.41 mm against 0.0064 mm for a 1 s reach).
    MovementPrimitives,
}

/// Metaparameters of a DMP. [`Default`] is the formulation this crate commits to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DmpParams {
    /// Basis functions (weights) per dimension, ≥ 2.
    pub n_weights_per_dim: usize,
    /// Value of a basis function at its neighbour's centre, in (0, 1).
    pub overlap: f64,
    /// Phase at the end of the movement, in (0, 1).
    pub final_phase: f64,
    /// α_y of the transformation system (1/s² after division by τ²), > 0.
    pub alpha_y: f64,
    /// β_y of the transformation system, > 0 (α_y/4 is critically damped).
    pub beta_y: f64,
    /// Ridge coefficient of the weight regression, ≥ 0.
    pub regularization: f64,
    /// How a new goal changes the forcing term.
    pub scaling: GoalScaling,
    /// The integrator of rollouts.
    pub integrator: Integrator,
}

impl Default for DmpParams {
    fn default() -> Self {
        Self {
            n_weights_per_dim: 20,
            overlap: 0.8,
            final_phase: 0.01,
            alpha_y: 25.0,
            beta_y: 6.25,
            regularization: 0.0,
            scaling: GoalScaling::None,
            integrator: Integrator::Rk4,
        }
    }
}

/// The most basis functions per dimension accepted (far beyond any useful number; it
/// bounds the regression's cost for an untrusted skill file).
pub const MAX_WEIGHTS_PER_DIM: usize = 1000;

impl DmpParams {
    /// Checks every parameter's range.
    pub fn validate(&self) -> Result<(), DmpError> {
        let invalid = |name: &'static str, value: f64, expected: &'static str| {
            Err(DmpError::InvalidParameter {
                name,
                value,
                expected,
            })
        };
        if !(2..=MAX_WEIGHTS_PER_DIM).contains(&self.n_weights_per_dim) {
            return invalid(
                "n_weights_per_dim",
                self.n_weights_per_dim as f64,
                "an integer in 2..=1000",
            );
        }
        if !(self.overlap > 0.0 && self.overlap < 1.0) {
            return invalid("overlap", self.overlap, "a value in (0, 1)");
        }
        if !(self.final_phase > 0.0 && self.final_phase < 1.0) {
            return invalid("final_phase", self.final_phase, "a value in (0, 1)");
        }
        if !(self.alpha_y > 0.0 && self.alpha_y.is_finite()) {
            return invalid("alpha_y", self.alpha_y, "a finite value > 0");
        }
        if !(self.beta_y > 0.0 && self.beta_y.is_finite()) {
            return invalid("beta_y", self.beta_y, "a finite value > 0");
        }
        if !(self.regularization >= 0.0 && self.regularization.is_finite()) {
            return invalid("regularization", self.regularization, "a finite value ≥ 0");
        }
        Ok(())
    }
}

/// Why a DMP could not be fitted or rolled out.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DmpError {
    /// A metaparameter is out of range.
    #[error("DMP parameter `{name}` is {value}, expected {expected}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it should be.
        expected: &'static str,
    },
    /// The demonstration cannot be learned from.
    #[error("invalid demonstration: {0}")]
    InvalidDemonstration(String),
    /// The weight regression failed.
    #[error("the weight regression failed: {0}")]
    Regression(String),
    /// A rollout's start, goal, duration or time step is unusable.
    #[error("invalid rollout: {0}")]
    InvalidRollout(String),
}

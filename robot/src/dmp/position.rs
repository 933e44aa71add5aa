//! The discrete position DMP: three independent transformation systems sharing a phase.

use nalgebra::{UnitQuaternion, Vector3};

use super::forcing::{Basis, gradient3, unit_gradient};
use super::obstacle::ObstacleAvoidance;
use super::{DmpError, DmpParams, GoalScaling, Integrator};

/// Forcing-term weights (`[dimension][basis function]`) fitted to demonstrated positions
/// with movement_primitives' `determine_forces` and `ridge_regression`.
///
/// `times` start at 0 and increase strictly; `positions` has one entry per time.
pub(crate) fn fit_position_weights(
    times: &[f64],
    positions: &[Vector3<f64>],
    params: &DmpParams,
    basis: &Basis,
) -> Result<[Vec<f64>; 3], DmpError> {
    let n = times.len();
    let tau = times[n - 1] - times[0];
    let spacing = unit_gradient(times);
    let mut velocities = gradient3(positions, &spacing);
    // A demonstration ends at rest: its final velocity and acceleration are forced to 0.
    velocities[n - 1] = Vector3::zeros();
    let mut accelerations = gradient3(&velocities, &spacing);
    accelerations[n - 1] = Vector3::zeros();

    let start = positions[0];
    let goal = positions[n - 1];
    let phase = basis.phase();
    let forces: Vec<Vector3<f64>> = (0..n)
        .map(|i| {
            let smoothing = match params.scaling {
                GoalScaling::None => Vector3::zeros(),
                GoalScaling::Smooth => params.beta_y * (goal - start) * phase.at(times[i], tau),
            };
            tau * tau * accelerations[i]
                - params.alpha_y
                    * (params.beta_y * (goal - positions[i]) - velocities[i] * tau - smoothing)
        })
        .collect();
    basis.fit_weights(times, tau, &forces, params.regularization)
}

/// Position and velocity of a position DMP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PositionState {
    /// Position (m).
    pub(crate) position: Vector3<f64>,
    /// Velocity (m/s).
    pub(crate) velocity: Vector3<f64>,
}

/// A position DMP configured for one rollout: weights, start, goal, duration.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PositionSystem {
    pub(crate) alpha_y: f64,
    pub(crate) beta_y: f64,
    pub(crate) scaling: GoalScaling,
    pub(crate) weights: [Vec<f64>; 3],
    pub(crate) start: Vector3<f64>,
    pub(crate) goal: Vector3<f64>,
    /// Duration τ (s).
    pub(crate) tau: f64,
    /// The obstacle coupling term, if any.
    pub(crate) avoidance: Option<ObstacleAvoidance>,
}

impl PositionSystem {
    /// `ÿ = (α_y (β_y (g − y) − τ ẏ − s) + f(z)) / τ²` at time `t`, `s` the smooth-scaling
    /// term when enabled.
    fn acceleration(
        &self,
        basis: &Basis,
        t: f64,
        y: &Vector3<f64>,
        v: &Vector3<f64>,
        orientation: &UnitQuaternion<f64>,
    ) -> Vector3<f64> {
        let z = basis.phase().at(t, self.tau);
        let smoothing = match self.scaling {
            GoalScaling::None => Vector3::zeros(),
            GoalScaling::Smooth => self.beta_y * (self.goal - self.start) * z,
        };
        let dmp = (self.alpha_y * (self.beta_y * (self.goal - y) - self.tau * v - smoothing)
            + basis.forcing(z, &self.weights))
            / (self.tau * self.tau);
        match &self.avoidance {
            Some(a) => dmp + a.acceleration(y, v, orientation),
            None => dmp,
        }
    }

    /// Advances `state` from time `t` by `h` seconds; `orientation` (the rollout's at `t`)
    /// places the obstacle term's body points.
    pub(crate) fn step(
        &self,
        basis: &Basis,
        integrator: Integrator,
        t: f64,
        h: f64,
        state: &mut PositionState,
        orientation: &UnitQuaternion<f64>,
    ) {
        // movement_primitives evaluates the stages at the step's end time instead of its
        // start (`T = [t, t + dt/2, t + dt]` with t the new time).
        let t0 = match integrator {
            Integrator::Rk4 => t,
            Integrator::MovementPrimitives => t + h,
        };
        let y = state.position;
        let v = state.velocity;
        let half = 0.5 * h;
        let k0 = self.acceleration(basis, t0, &y, &v, orientation);
        let c1 = v + half * k0;
        let k1 = self.acceleration(basis, t0 + half, &(y + half * v), &c1, orientation);
        let c2 = v + half * k1;
        let k2 = self.acceleration(basis, t0 + half, &(y + half * c1), &c2, orientation);
        let c3 = v + h * k2;
        let k3 = self.acceleration(basis, t0 + h, &(y + h * c2), &c3, orientation);
        // RK4 of the first-order system (y, v); the position update folds the four
        // velocity stages v, c1, c2, c3 into v + h/6 (k0 + k1 + k2).
        state.position = y + h * (v + h / 6.0 * (k0 + k1 + k2));
        state.velocity = v + h / 6.0 * (k0 + 2.0 * k1 + 2.0 * k2 + k3);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With zero weights the system is a critically damped spring (β = α/4): from rest at
    /// y0 its solution is `g + (y0 − g)(1 + λt) e^{−λt}`, λ = α/(2τ). RK4 must follow it
    /// with a global error of order h⁴.
    #[test]
    fn zero_weights_give_the_critically_damped_spring() {
        let params = DmpParams::default();
        let basis = Basis::new(&params);
        let system = PositionSystem {
            alpha_y: params.alpha_y,
            beta_y: params.beta_y,
            scaling: GoalScaling::None,
            weights: [vec![0.0; 20], vec![0.0; 20], vec![0.0; 20]],
            start: Vector3::new(0.1, 0.2, 0.3),
            goal: Vector3::new(0.4, -0.2, 0.35),
            tau: 1.0,
            avoidance: None,
        };
        let lambda = params.alpha_y / 2.0;
        let exact = |t: f64| {
            system.goal + (system.start - system.goal) * (1.0 + lambda * t) * (-lambda * t).exp()
        };
        let mut state = PositionState {
            position: system.start,
            velocity: Vector3::zeros(),
        };
        let h = 0.001;
        let mut worst: f64 = 0.0;
        for k in 0..1000 {
            system.step(
                &basis,
                Integrator::Rk4,
                k as f64 * h,
                h,
                &mut state,
                &UnitQuaternion::identity(),
            );
            worst = worst.max((state.position - exact((k + 1) as f64 * h)).norm());
        }
        // Measured 1.2e-10 m over the 0.5 m move; an O(h²) error would be ~(λh)² ≈ 1.6e-4
        // of the amplitude, six orders of magnitude above the bound.
        assert!(worst < 1e-9, "worst error {worst} m");
    }
}

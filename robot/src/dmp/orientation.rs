//! The quaternion orientation DMP (Ude et al., ICRA 2014, in movement_primitives' form).

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

use super::forcing::{Basis, unit_gradient};
use super::{DmpError, DmpParams, GoalScaling, Integrator};

/// The rotation vector (angle × axis, angle in [0, π]) of the rotation `q`: the
/// logarithmic map as pytransform3d's `compact_axis_angle_from_quaternion`, the shorter
/// of the two rotations `q` and `−q` describe. Uses `atan2`, accurate near 0 and π, and is
/// insensitive to `q`'s norm.
pub fn quaternion_log(q: &Quaternion<f64>) -> Vector3<f64> {
    let (w, v) = if q.w < 0.0 {
        (-q.w, -q.imag())
    } else {
        (q.w, q.imag())
    };
    let norm = q.norm();
    let v_norm = v.norm();
    if norm == 0.0 || v_norm / norm < f64::EPSILON {
        return Vector3::zeros();
    }
    v * (2.0 * v_norm.atan2(w) / v_norm)
}

/// The unit quaternion rotating by the rotation vector `rotation` (exponential map).
pub fn quaternion_exp(rotation: &Vector3<f64>) -> UnitQuaternion<f64> {
    let angle = rotation.norm();
    if angle == 0.0 {
        return UnitQuaternion::identity();
    }
    let half = 0.5 * angle;
    let v = rotation * (half.sin() / angle);
    UnitQuaternion::new_unchecked(Quaternion::new(half.cos(), v.x, v.y, v.z))
}

/// The angle (rad, in [0, π]) of the rotation between `a` and `b`, accurate down to
/// rounding (nalgebra's `angle_to` goes through `acos` and cannot resolve below ~1e-8).
pub fn rotation_angle_between(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    quaternion_log((a * b.conjugate()).quaternion()).norm()
}

/// Base-frame angular velocities of a quaternion sequence as pytransform3d's
/// `quaternion_gradient` (`Log(q_{i+1} q̄_{i−1}) / 2` inside, one-sided at the ends) divided
/// by `np.gradient` of the times.
fn angular_velocities(times: &[f64], orientations: &[UnitQuaternion<f64>]) -> Vec<Vector3<f64>> {
    let n = orientations.len();
    let spacing = unit_gradient(times);
    let difference = |later: usize, earlier: usize| {
        quaternion_log((orientations[later] * orientations[earlier].conjugate()).quaternion())
    };
    (0..n)
        .map(|i| {
            let unit_spacing_rate = if i == 0 {
                difference(1, 0)
            } else if i == n - 1 {
                difference(n - 1, n - 2)
            } else {
                difference(i + 1, i - 1) / 2.0
            };
            unit_spacing_rate / spacing[i]
        })
        .collect()
}

/// Forcing-term weights of the orientation DMP fitted to demonstrated orientations with
/// movement_primitives' `determine_forces_quaternion` and `ridge_regression`.
pub(crate) fn fit_orientation_weights(
    times: &[f64],
    orientations: &[UnitQuaternion<f64>],
    params: &DmpParams,
    basis: &Basis,
) -> Result<[Vec<f64>; 3], DmpError> {
    let n = times.len();
    let tau = times[n - 1] - times[0];
    let spacing = unit_gradient(times);
    let mut velocities = angular_velocities(times, orientations);
    velocities[n - 1] = Vector3::zeros();
    let mut accelerations = super::forcing::gradient3(&velocities, &spacing);
    accelerations[n - 1] = Vector3::zeros();

    let start = orientations[0];
    let goal = orientations[n - 1];
    let goal_minus_start = quaternion_log((goal * start.conjugate()).quaternion());
    let phase = basis.phase();
    let forces: Vec<Vector3<f64>> = (0..n)
        .map(|i| {
            let smoothing = match params.scaling {
                GoalScaling::None => Vector3::zeros(),
                GoalScaling::Smooth => params.beta_y * phase.at(times[i], tau) * goal_minus_start,
            };
            let error = quaternion_log((goal * orientations[i].conjugate()).quaternion());
            tau * tau * accelerations[i]
                - params.alpha_y * (params.beta_y * error - tau * velocities[i] - smoothing)
        })
        .collect();
    basis.fit_weights(times, tau, &forces, params.regularization)
}

/// The inverse of SO(3)'s left Jacobian: the rotation vector θ of `q = exp(θ) q0` moves
/// as `θ̇ = J_l⁻¹(θ) ω` under a base-frame angular velocity ω.
fn inverse_left_jacobian(theta: &Vector3<f64>) -> Matrix3<f64> {
    let angle = theta.norm();
    let skew = theta.cross_matrix();
    // 1/θ² − (1 + cos θ)/(2θ sin θ), whose closed form cancels badly for small θ.
    let coefficient = if angle < 1e-3 {
        1.0 / 12.0 + angle * angle / 720.0
    } else {
        1.0 / (angle * angle) - (1.0 + angle.cos()) / (2.0 * angle * angle.sin())
    };
    Matrix3::identity() - 0.5 * skew + coefficient * skew * skew
}

/// Orientation and base-frame angular velocity of an orientation DMP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct OrientationState {
    /// Orientation.
    pub(crate) orientation: UnitQuaternion<f64>,
    /// Angular velocity in the base frame (rad/s).
    pub(crate) angular_velocity: Vector3<f64>,
}

/// An orientation DMP configured for one rollout.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct OrientationSystem {
    pub(crate) alpha_y: f64,
    pub(crate) beta_y: f64,
    pub(crate) scaling: GoalScaling,
    pub(crate) weights: [Vec<f64>; 3],
    pub(crate) start: UnitQuaternion<f64>,
    pub(crate) goal: UnitQuaternion<f64>,
    /// Duration τ (s).
    pub(crate) tau: f64,
}

impl OrientationSystem {
    /// `ω̇ = (α_y (β_y Log(g ⊗ q̄) − τ ω − s) + f(z)) / τ²` at time `t`.
    fn acceleration(
        &self,
        basis: &Basis,
        t: f64,
        q: &UnitQuaternion<f64>,
        omega: &Vector3<f64>,
    ) -> Vector3<f64> {
        let z = basis.phase().at(t, self.tau);
        let smoothing = match self.scaling {
            GoalScaling::None => Vector3::zeros(),
            GoalScaling::Smooth => {
                self.beta_y * z * quaternion_log((self.goal * self.start.conjugate()).quaternion())
            }
        };
        let error = quaternion_log((self.goal * q.conjugate()).quaternion());
        (self.alpha_y * (self.beta_y * error - self.tau * omega - smoothing)
            + basis.forcing(z, &self.weights))
            / (self.tau * self.tau)
    }

    /// Advances `state` from time `t` by `h` seconds.
    pub(crate) fn step(
        &self,
        basis: &Basis,
        integrator: Integrator,
        t: f64,
        h: f64,
        state: &mut OrientationState,
    ) {
        let q0 = state.orientation;
        let w0 = state.angular_velocity;
        match integrator {
            Integrator::Rk4 => {
                // Classical RK4 on (θ, ω) with q = exp(θ) q0 and θ(t) = 0.
                let half = 0.5 * h;
                let k1_theta = w0;
                let k1_omega = self.acceleration(basis, t, &q0, &w0);

                let theta2 = half * k1_theta;
                let w2 = w0 + half * k1_omega;
                let k2_theta = inverse_left_jacobian(&theta2) * w2;
                let k2_omega =
                    self.acceleration(basis, t + half, &(quaternion_exp(&theta2) * q0), &w2);

                let theta3 = half * k2_theta;
                let w3 = w0 + half * k2_omega;
                let k3_theta = inverse_left_jacobian(&theta3) * w3;
                let k3_omega =
                    self.acceleration(basis, t + half, &(quaternion_exp(&theta3) * q0), &w3);

                let theta4 = h * k3_theta;
                let w4 = w0 + h * k3_omega;
                let k4_theta = inverse_left_jacobian(&theta4) * w4;
                let k4_omega =
                    self.acceleration(basis, t + h, &(quaternion_exp(&theta4) * q0), &w4);

                let theta = h / 6.0 * (k1_theta + 2.0 * k2_theta + 2.0 * k3_theta + k4_theta);
                state.angular_velocity =
                    w0 + h / 6.0 * (k1_omega + 2.0 * k2_omega + 2.0 * k3_omega + k4_omega);
                state.orientation =
                    UnitQuaternion::new_normalize((quaternion_exp(&theta) * q0).into_inner());
            }
            Integrator::MovementPrimitives => {
                // `dmp_step_quaternion`: ω += h ω̇(t + h, q, ω); q ← exp(h ω) q.
                state.angular_velocity = w0 + h * self.acceleration(basis, t + h, &q0, &w0);
                state.orientation = UnitQuaternion::new_normalize(
                    (quaternion_exp(&(h * state.angular_velocity)) * q0).into_inner(),
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;

    #[test]
    fn log_inverts_exp_and_takes_the_shorter_rotation() {
        let rotation = Vector3::new(0.3, -1.1, 0.7);
        let q = quaternion_exp(&rotation);
        assert!((quaternion_log(q.quaternion()) - rotation).norm() < 1e-15);
        // −q is the same rotation.
        assert!((quaternion_log(&-q.into_inner()) - rotation).norm() < 1e-15);
        // A rotation by 1.5π about z is a rotation by 0.5π about −z.
        let long = quaternion_exp(&Vector3::new(0.0, 0.0, 1.5 * PI));
        assert!(
            (quaternion_log(long.quaternion()) - Vector3::new(0.0, 0.0, -0.5 * PI)).norm() < 1e-14
        );
        assert_eq!(
            quaternion_log(UnitQuaternion::identity().quaternion()),
            Vector3::zeros()
        );
        // Scale does not matter.
        assert!((quaternion_log(&(q.into_inner() * 3.0)) - rotation).norm() < 1e-15);
    }

    #[test]
    fn inverse_left_jacobian_inverts_the_left_jacobian() {
        for theta in [
            Vector3::<f64>::new(0.2, -0.4, 0.9),
            Vector3::new(1e-4, 2e-4, -3e-4),
        ] {
            let a = theta.norm();
            let skew = theta.cross_matrix();
            let left = Matrix3::identity()
                + (1.0 - a.cos()) / (a * a) * skew
                + (a - a.sin()) / (a * a * a) * skew * skew;
            let product = left * inverse_left_jacobian(&theta);
            assert!((product - Matrix3::identity()).norm() < 1e-12, "{product}");
        }
    }

    /// With zero weights and ω = 0 at the start, the orientation rotates about the fixed
    /// axis of Log(g q̄0) along the critically damped spring's angle, so the RK4 rollout
    /// must match `exp((1 − (1 + λt) e^{−λt}) e0) q0` and stay unit-norm.
    #[test]
    fn zero_weights_follow_the_geodesic_spring() {
        let params = DmpParams::default();
        let basis = Basis::new(&params);
        let start = UnitQuaternion::from_euler_angles(0.2, -0.3, 1.0);
        let goal = UnitQuaternion::from_euler_angles(-0.5, 0.6, -0.4);
        let system = OrientationSystem {
            alpha_y: params.alpha_y,
            beta_y: params.beta_y,
            scaling: GoalScaling::None,
            weights: [vec![0.0; 20], vec![0.0; 20], vec![0.0; 20]],
            start,
            goal,
            tau: 2.0,
        };
        let lambda = params.alpha_y / (2.0 * system.tau);
        let e0 = quaternion_log((goal * start.conjugate()).quaternion());
        let exact = |t: f64| {
            quaternion_exp(&((1.0 - (1.0 + lambda * t) * (-lambda * t).exp()) * e0)) * start
        };
        let mut state = OrientationState {
            orientation: start,
            angular_velocity: Vector3::zeros(),
        };
        let h = 0.001;
        let mut worst: f64 = 0.0;
        for k in 0..2000 {
            system.step(&basis, Integrator::Rk4, k as f64 * h, h, &mut state);
            worst = worst.max(rotation_angle_between(
                &state.orientation,
                &exact((k + 1) as f64 * h),
            ));
            assert!((state.orientation.quaternion().norm() - 1.0).abs() < 1e-14);
        }
        // Measured 2.4e-11 rad.
        assert!(worst < 1e-10, "worst error {worst} rad");
    }
}

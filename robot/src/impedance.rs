//! The Cartesian impedance controller of franka_ros (`cartesian_impedance_example_controller`),
//! extended by desired-velocity and payload feed-forward terms.
//!
//! Per 1 kHz tick, with `J` the zero Jacobian `[v; ω]` at the TCP:
//! - `e_p = p − p_d`; `e_q = q⁻¹ ⊗ q_d` (with `q` flipped into `q_d`'s hemisphere),
//!   `e_o = −R vec(e_q)` — so the rotational stiffness acts as `K_r/2` per radian for small angles;
//! - `F = −K e − D (J q̇ − ẋ_d)`, each of its force and moment bounded in norm;
//! - `τ_ns = (I − Jᵀ (Jᵀ)^#)(k_ns (q_ns − q) − 2√k_ns q̇)` with the damped pseudo-inverse
//!   `(Jᵀ)^# = (J Jᵀ + λ² I)⁻¹ J` (λ = 0.2, the same matrix franka_ros forms from an SVD);
//! - `τ = Jᵀ F + τ_ns + Jᵀ W_payload + coriolis`, then the torque rate is saturated against the
//!   previous command (`±Δτ_max` per tick) and each torque clamped to its limit.
//!
//! Afterwards the stiffness, damping, nullspace stiffness and target pose move toward their
//! targets by the filter factor (0.005 per tick: a time constant of ≈ 0.2 s), the orientation by
//! slerp. Stiffness starts at zero and ramps up, as on the real arm. Gravity is not compensated
//! here: the Franka compensates it itself, and the simulator gives its links `gravity_scale(0)`.

use nalgebra::{Matrix6, SMatrix, UnitQuaternion, Vector3, Vector6};

use crate::command::{CartesianStiffness, ImpedanceTarget};
use crate::kinematics::{JointVector, Matrix6x7, PANDA_DOF, PandaKinematics};
use crate::pose::Pose;
use crate::safety::{ClampedQuantity, SafetyEvent};

/// Tuning of the [`ImpedanceController`]; the defaults are franka_ros's.
#[derive(Debug, Clone, PartialEq)]
pub struct ImpedanceParams {
    /// Target stiffness (damping follows as `2√K`).
    pub stiffness: CartesianStiffness,
    /// Nullspace stiffness `k_ns` (Nm/rad); damping `2√k_ns`.
    pub nullspace_stiffness: f64,
    /// Per-tick first-order filter factor for target pose and gains; `1.0` disables the filter.
    pub filter_factor: f64,
    /// Largest torque change per tick (Nm); 1 Nm at 1 kHz is Franka's 1000 Nm/s.
    pub delta_tau_max: f64,
    /// Damping λ of the pseudo-inverse used by the nullspace projector.
    pub pinv_damping: f64,
    /// Bound on the norm of the commanded task force (N).
    pub max_force: f64,
    /// Bound on the norm of the commanded task moment (Nm).
    pub max_moment: f64,
    /// Gravity in the world frame (m/s²), used by the payload feed-forward.
    pub gravity: Vector3<f64>,
    /// Whether the stiffness ramps up from zero after start (franka_ros) or starts at its target.
    pub stiffness_from_zero: bool,
}

impl Default for ImpedanceParams {
    fn default() -> Self {
        Self {
            stiffness: CartesianStiffness::default(),
            nullspace_stiffness: 0.5,
            filter_factor: 0.005,
            delta_tau_max: 1.0,
            pinv_damping: 0.2,
            max_force: 60.0,
            max_moment: 15.0,
            gravity: Vector3::new(0.0, 0.0, -9.81),
            stiffness_from_zero: true,
        }
    }
}

/// A load carried by the hand whose weight is fed forward.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Payload {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the TCP frame (m).
    pub com_in_tcp: Vector3<f64>,
}

/// One tick's result.
#[derive(Debug, Clone, PartialEq)]
pub struct ImpedanceOutput {
    /// Joint torques to apply (Nm), gravity excluded.
    pub tau: JointVector,
    /// The pose error `[e_p; e_o]` the tick acted on (before the filter moved the target).
    pub error: Vector6<f64>,
    /// Number of joints whose torque change was saturated this tick.
    pub rate_saturated_joints: usize,
    /// Clamps of force, moment or joint torque this tick.
    pub events: Vec<SafetyEvent>,
}

/// The franka_ros Cartesian impedance law with filtered targets and gains.
#[derive(Debug, Clone)]
pub struct ImpedanceController {
    kinematics: PandaKinematics,
    params: ImpedanceParams,
    tau_max: JointVector,
    // Filtered quantities (what the law uses) …
    position_d: Vector3<f64>,
    orientation_d: UnitQuaternion<f64>,
    stiffness: CartesianStiffness,
    damping: CartesianStiffness,
    nullspace_stiffness: f64,
    // … and what they move toward.
    position_target: Vector3<f64>,
    orientation_target: UnitQuaternion<f64>,
    stiffness_target: CartesianStiffness,
    nullspace_stiffness_target: f64,
    velocity_d: Vector6<f64>,
    q_nullspace: JointVector,
    payload: Option<Payload>,
    tau_prev: JointVector,
}

fn sqrt_gains(k: &CartesianStiffness) -> CartesianStiffness {
    CartesianStiffness {
        translational: 2.0 * k.translational.max(0.0).sqrt(),
        rotational: 2.0 * k.rotational.max(0.0).sqrt(),
    }
}

fn blend(alpha: f64, target: f64, current: f64) -> f64 {
    alpha * target + (1.0 - alpha) * current
}

impl ImpedanceController {
    /// Starts the controller at posture `q`: the target is the current TCP pose and the nullspace
    /// posture is `q` (franka_ros's `starting`).
    pub fn new(kinematics: PandaKinematics, params: ImpedanceParams, q: &JointVector) -> Self {
        let tcp = kinematics.forward(q);
        let tau_max = JointVector::from_fn(|i, _| kinematics.joints[i].tau_max);
        let (stiffness, nullspace_stiffness) = if params.stiffness_from_zero {
            (
                CartesianStiffness {
                    translational: 0.0,
                    rotational: 0.0,
                },
                0.0,
            )
        } else {
            (params.stiffness, params.nullspace_stiffness)
        };
        Self {
            kinematics,
            tau_max,
            position_d: tcp.position,
            orientation_d: tcp.orientation,
            damping: sqrt_gains(&stiffness),
            stiffness,
            nullspace_stiffness,
            position_target: tcp.position,
            orientation_target: tcp.orientation,
            stiffness_target: params.stiffness,
            nullspace_stiffness_target: params.nullspace_stiffness,
            velocity_d: Vector6::zeros(),
            q_nullspace: *q,
            payload: None,
            tau_prev: JointVector::zeros(),
            params,
        }
    }

    /// The kinematics the controller uses.
    pub fn kinematics(&self) -> &PandaKinematics {
        &self.kinematics
    }

    /// The tuning.
    pub fn params(&self) -> &ImpedanceParams {
        &self.params
    }

    /// Sets the target the filter moves toward (or, for a direct setpoint, the desired pose
    /// itself); stiffness and nullspace posture change only when given. The desired velocity is
    /// used unfiltered.
    pub fn set_target(&mut self, target: &ImpedanceTarget) {
        self.position_target = target.pose.position;
        // Keep the target in the hemisphere of the previous one so slerp takes the short way.
        let mut q = target.pose.orientation;
        if q.coords.dot(&self.orientation_target.coords) < 0.0 {
            q = UnitQuaternion::new_unchecked(-q.into_inner());
        }
        self.orientation_target = q;
        self.velocity_d = target.velocity.unwrap_or_else(Vector6::zeros);
        if let Some(k) = target.stiffness {
            self.stiffness_target = k;
        }
        if let Some(q_ns) = target.nullspace_posture {
            self.q_nullspace = q_ns;
        }
        if target.direct {
            self.position_d = self.position_target;
            self.orientation_d = self.orientation_target;
        }
    }

    /// Holds `pose` with zero desired velocity, also resetting the filtered target to it (used
    /// when a command is stopped: the arm must not drift on toward the old target).
    pub fn hold(&mut self, pose: &Pose) {
        self.set_target(&ImpedanceTarget::pose(*pose).direct());
    }

    /// Sets or clears the payload whose weight is fed forward.
    pub fn set_payload(&mut self, payload: Option<Payload>) {
        self.payload = payload;
    }

    /// The filtered target pose the law currently acts on.
    pub fn filtered_target(&self) -> Pose {
        Pose::new(self.position_d, self.orientation_d)
    }

    /// The filtered stiffness the law currently acts on.
    pub fn filtered_stiffness(&self) -> CartesianStiffness {
        self.stiffness
    }

    /// The previous tick's commanded torques.
    pub fn last_torque(&self) -> &JointVector {
        &self.tau_prev
    }

    /// `(Jᵀ)^#`, the damped pseudo-inverse of `Jᵀ` (6×7): `(J Jᵀ + λ² I)⁻¹ J`.
    pub fn damped_pinv_of_transpose(jac: &Matrix6x7<f64>, lambda: f64) -> Matrix6x7<f64> {
        let normal = jac * jac.transpose() + Matrix6::identity() * (lambda * lambda);
        match normal.cholesky() {
            Some(chol) => chol.solve(jac),
            // J Jᵀ + λ²I is positive definite for λ > 0; only λ = 0 at a singularity lands here.
            None => Matrix6x7::zeros(),
        }
    }

    /// Computes this tick's torques from the measured posture `q`, velocities `dq` and the
    /// Coriolis torques the robot model gives (zeros where the robot has none to offer), then
    /// advances the filters.
    pub fn update(
        &mut self,
        q: &JointVector,
        dq: &JointVector,
        coriolis: &JointVector,
    ) -> ImpedanceOutput {
        let (tcp, jac) = self.kinematics.forward_with_jacobian(q);
        let mut events = Vec::new();

        let mut error = Vector6::zeros();
        error
            .fixed_rows_mut::<3>(0)
            .copy_from(&(tcp.position - self.position_d));
        let mut orientation = tcp.orientation.into_inner();
        if self.orientation_d.coords.dot(&orientation.coords) < 0.0 {
            orientation = -orientation;
        }
        let e_q = orientation.conjugate() * self.orientation_d.into_inner();
        let e_o = -(tcp.orientation * e_q.vector().into_owned());
        error.fixed_rows_mut::<3>(3).copy_from(&e_o);

        let twist = jac * dq;
        let k = &self.stiffness;
        let d = &self.damping;
        let mut wrench = Vector6::zeros();
        for i in 0..6 {
            let (ki, di) = if i < 3 {
                (k.translational, d.translational)
            } else {
                (k.rotational, d.rotational)
            };
            wrench[i] = -ki * error[i] - di * (twist[i] - self.velocity_d[i]);
        }
        bound_norm(
            &mut wrench,
            0,
            self.params.max_force,
            ClampedQuantity::Force,
            &mut events,
        );
        bound_norm(
            &mut wrench,
            3,
            self.params.max_moment,
            ClampedQuantity::Moment,
            &mut events,
        );
        let tau_task = jac.transpose() * wrench;

        let pinv = Self::damped_pinv_of_transpose(&jac, self.params.pinv_damping);
        let projector = SMatrix::<f64, 7, 7>::identity() - jac.transpose() * pinv;
        let k_ns = self.nullspace_stiffness.max(0.0);
        let tau_ns = projector * ((self.q_nullspace - q) * k_ns - dq * (2.0 * k_ns.sqrt()));

        let tau_payload = match &self.payload {
            Some(p) => {
                let force = -p.mass * self.params.gravity;
                let r = tcp.orientation * p.com_in_tcp;
                let mut w = Vector6::zeros();
                w.fixed_rows_mut::<3>(0).copy_from(&force);
                w.fixed_rows_mut::<3>(3).copy_from(&r.cross(&force));
                jac.transpose() * w
            }
            None => JointVector::zeros(),
        };

        let tau_d = tau_task + tau_ns + tau_payload + coriolis;
        let mut tau = JointVector::zeros();
        let mut rate_saturated_joints = 0;
        for i in 0..PANDA_DOF {
            let step = tau_d[i] - self.tau_prev[i];
            let limited = step.clamp(-self.params.delta_tau_max, self.params.delta_tau_max);
            if limited != step {
                rate_saturated_joints += 1;
            }
            let wanted = self.tau_prev[i] + limited;
            tau[i] = wanted.clamp(-self.tau_max[i], self.tau_max[i]);
            if tau[i] != wanted {
                events.push(SafetyEvent::Clamped {
                    quantity: ClampedQuantity::JointTorque,
                    requested: wanted,
                    applied: tau[i],
                });
            }
        }
        self.tau_prev = tau;
        self.advance_filters();

        ImpedanceOutput {
            tau,
            error,
            rate_saturated_joints,
            events,
        }
    }

    fn advance_filters(&mut self) {
        let a = self.params.filter_factor.clamp(0.0, 1.0);
        let k_t = &self.stiffness_target;
        let d_t = sqrt_gains(k_t);
        self.stiffness = CartesianStiffness {
            translational: blend(a, k_t.translational, self.stiffness.translational),
            rotational: blend(a, k_t.rotational, self.stiffness.rotational),
        };
        self.damping = CartesianStiffness {
            translational: blend(a, d_t.translational, self.damping.translational),
            rotational: blend(a, d_t.rotational, self.damping.rotational),
        };
        self.nullspace_stiffness =
            blend(a, self.nullspace_stiffness_target, self.nullspace_stiffness);
        self.position_d = self.position_target * a + self.position_d * (1.0 - a);
        self.orientation_d = self
            .orientation_d
            .try_slerp(&self.orientation_target, a, 1e-9)
            .unwrap_or(self.orientation_target);
    }
}

fn bound_norm(
    wrench: &mut Vector6<f64>,
    start: usize,
    bound: f64,
    quantity: ClampedQuantity,
    events: &mut Vec<SafetyEvent>,
) {
    let norm = wrench.fixed_rows::<3>(start).norm();
    if norm > bound {
        wrench.fixed_rows_mut::<3>(start).scale_mut(bound / norm);
        events.push(SafetyEvent::Clamped {
            quantity,
            requested: norm,
            applied: bound,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::panda_home;

    fn settled(params: ImpedanceParams) -> ImpedanceController {
        ImpedanceController::new(
            PandaKinematics::new(),
            ImpedanceParams {
                stiffness_from_zero: false,
                ..params
            },
            &panda_home(),
        )
    }

    fn zeros() -> JointVector {
        JointVector::zeros()
    }

    #[test]
    fn zero_error_at_rest_gives_zero_torque() {
        let mut ctrl = settled(ImpedanceParams::default());
        for _ in 0..10 {
            let out = ctrl.update(&panda_home(), &zeros(), &zeros());
            assert!(out.tau.amax() < 1e-12, "{}", out.tau);
            assert!(out.error.amax() < 1e-12);
        }
    }

    #[test]
    fn at_rest_only_the_feed_forward_terms_remain() {
        let mut ctrl = settled(ImpedanceParams::default());
        let payload = Payload {
            mass: 0.6,
            com_in_tcp: Vector3::new(0.0, 0.0, 0.05),
        };
        ctrl.set_payload(Some(payload));
        let coriolis = JointVector::from([0.1, -0.2, 0.0, 0.05, 0.0, 0.0, 0.01]);
        let kin = PandaKinematics::new();
        let (tcp, jac) = kin.forward_with_jacobian(&panda_home());
        let force = Vector3::new(0.0, 0.0, 0.6 * 9.81);
        let r = tcp.orientation * payload.com_in_tcp;
        let mut w = Vector6::zeros();
        w.fixed_rows_mut::<3>(0).copy_from(&force);
        w.fixed_rows_mut::<3>(3).copy_from(&r.cross(&force));
        let expected = jac.transpose() * w + coriolis;
        // The rate limit lets the feed-forward in over a few ticks; then it stays.
        let mut out = ctrl.update(&panda_home(), &zeros(), &coriolis);
        for _ in 0..20 {
            out = ctrl.update(&panda_home(), &zeros(), &coriolis);
        }
        assert!(
            (out.tau - expected).amax() < 1e-12,
            "{} vs {}",
            out.tau,
            expected
        );
        // The payload's weight maps to an upward TCP force of m g through (Jᵀ)^#.
        let pinv = ImpedanceController::damped_pinv_of_transpose(&jac, 0.0);
        let wrench = pinv * (out.tau - coriolis);
        assert!((wrench[2] - 0.6 * 9.81).abs() < 1e-9, "{wrench}");
    }

    #[test]
    fn torque_rate_is_saturated_at_one_newton_metre_per_tick() {
        let mut ctrl = settled(ImpedanceParams::default());
        let kin = PandaKinematics::new();
        let mut pose = kin.forward(&panda_home());
        pose.position.x += 0.1;
        ctrl.hold(&pose); // a jump with no filter: a 20 N demand at once
        let mut prev = zeros();
        let mut saturated_ticks = 0;
        for _ in 0..50 {
            let out = ctrl.update(&panda_home(), &zeros(), &zeros());
            assert!((out.tau - prev).amax() <= 1.0 + 1e-12);
            if out.rate_saturated_joints > 0 {
                saturated_ticks += 1;
            }
            prev = out.tau;
        }
        assert!(saturated_ticks > 0, "the step must have hit the rate limit");
        // Once through the ramp the full demand is applied: F = −K e in +x becomes −20 N.
        let (_, jac) = kin.forward_with_jacobian(&panda_home());
        let wrench = ImpedanceController::damped_pinv_of_transpose(&jac, 0.0) * prev;
        assert!((wrench[0] - 20.0).abs() < 1e-6, "{wrench}");
    }

    #[test]
    fn the_target_filter_has_a_time_constant_of_about_0_2_s() {
        let mut ctrl = settled(ImpedanceParams::default());
        let start = ctrl.filtered_target().position;
        let mut goal = ctrl.kinematics().forward(&panda_home());
        goal.position.x += 0.1;
        ctrl.set_target(&ImpedanceTarget::pose(goal));
        ctrl.update(&panda_home(), &zeros(), &zeros());
        let moved = ctrl.filtered_target().position.x - start.x;
        assert!((moved - 0.1 * 0.005).abs() < 1e-12);
        for _ in 1..200 {
            ctrl.update(&panda_home(), &zeros(), &zeros());
        }
        // After 200 ticks (0.2 s) the filter covers 1 − 0.995^200 ≈ 63 %.
        let frac = (ctrl.filtered_target().position.x - start.x) / 0.1;
        assert!((frac - (1.0 - 0.995f64.powi(200))).abs() < 1e-9);
        assert!((frac - 0.633).abs() < 0.01, "{frac}");
    }

    #[test]
    fn a_direct_setpoint_bypasses_the_target_filter() {
        let mut ctrl = settled(ImpedanceParams::default());
        let mut goal = ctrl.kinematics().forward(&panda_home());
        goal.position.x += 0.01;
        ctrl.set_target(&ImpedanceTarget::pose(goal).direct());
        assert_eq!(ctrl.filtered_target().position, goal.position);
        ctrl.update(&panda_home(), &zeros(), &zeros());
        assert!((ctrl.filtered_target().position - goal.position).norm() < 1e-15);
    }

    #[test]
    fn stiffness_ramps_up_from_zero_after_start() {
        let mut ctrl = ImpedanceController::new(
            PandaKinematics::new(),
            ImpedanceParams::default(),
            &panda_home(),
        );
        assert_eq!(ctrl.filtered_stiffness().translational, 0.0);
        ctrl.update(&panda_home(), &zeros(), &zeros());
        assert!((ctrl.filtered_stiffness().translational - 1.0).abs() < 1e-12);
        for _ in 0..2000 {
            ctrl.update(&panda_home(), &zeros(), &zeros());
        }
        assert!((ctrl.filtered_stiffness().translational - 200.0).abs() < 0.01);
    }

    #[test]
    fn the_damped_pseudo_inverse_equals_franka_ros_svd_form() {
        let kin = PandaKinematics::new();
        let q = JointVector::from([0.3, -0.5, 0.2, -2.0, 0.1, 1.8, 0.5]);
        let jac = kin.jacobian(&q);
        let lambda = 0.2;
        let ours = ImpedanceController::damped_pinv_of_transpose(&jac, lambda);
        // franka_ros: SVD of Jᵀ, singular values σ → σ / (σ² + λ²), V S Uᵀ.
        let jt = nalgebra::DMatrix::from_column_slice(7, 6, jac.transpose().as_slice());
        let svd = jt.clone().svd(true, true);
        let u = svd.u.unwrap();
        let v_t = svd.v_t.unwrap();
        let s = svd.singular_values.map(|s| s / (s * s + lambda * lambda));
        let reference = v_t.transpose() * nalgebra::DMatrix::from_diagonal(&s) * u.transpose();
        for r in 0..6 {
            for c in 0..7 {
                assert!((ours[(r, c)] - reference[(r, c)]).abs() < 1e-10);
            }
        }
    }

    #[test]
    fn the_exact_nullspace_term_exerts_no_task_wrench() {
        let mut ctrl = settled(ImpedanceParams {
            pinv_damping: 0.0,
            nullspace_stiffness: 10.0,
            ..ImpedanceParams::default()
        });
        let kin = PandaKinematics::new();
        // A posture away from q_ns but commanding its own TCP pose: only the nullspace term acts.
        let q = JointVector::from([0.1, -0.7, 0.1, -2.3, 0.05, 1.6, 0.8]);
        ctrl.hold(&kin.forward(&q));
        let out = ctrl.update(&q, &zeros(), &zeros());
        assert!(
            out.tau.amax() > 0.1,
            "the nullspace term must act: {}",
            out.tau
        );
        let wrench =
            ImpedanceController::damped_pinv_of_transpose(&kin.jacobian(&q), 0.0) * out.tau;
        assert!(wrench.amax() < 1e-9, "{wrench}");
    }

    #[test]
    fn moving_with_the_desired_velocity_is_not_damped() {
        let mut ctrl = settled(ImpedanceParams {
            nullspace_stiffness: 0.0,
            ..ImpedanceParams::default()
        });
        let kin = PandaKinematics::new();
        let dq = JointVector::from([0.1, 0.05, 0.0, -0.1, 0.0, 0.1, 0.0]);
        let twist = kin.jacobian(&panda_home()) * dq;
        let pose = kin.forward(&panda_home());
        ctrl.hold(&pose);
        ctrl.set_target(&ImpedanceTarget::pose(pose).with_velocity(twist));
        let out = ctrl.update(&panda_home(), &dq, &zeros());
        assert!(out.tau.amax() < 1e-12, "{}", out.tau);
        // Without the feed-forward the same motion is damped.
        ctrl.set_target(&ImpedanceTarget::pose(pose));
        let out = ctrl.update(&panda_home(), &dq, &zeros());
        assert!(out.tau.amax() > 0.01);
    }

    #[test]
    fn orientation_error_pulls_toward_the_target_at_half_the_rotational_stiffness() {
        let mut ctrl = settled(ImpedanceParams {
            nullspace_stiffness: 0.0,
            delta_tau_max: 1e9,
            ..ImpedanceParams::default()
        });
        let kin = PandaKinematics::new();
        let mut goal = kin.forward(&panda_home());
        let angle = 0.01;
        goal.orientation =
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle) * goal.orientation;
        ctrl.hold(&goal);
        let out = ctrl.update(&panda_home(), &zeros(), &zeros());
        let wrench =
            ImpedanceController::damped_pinv_of_transpose(&kin.jacobian(&panda_home()), 0.0)
                * out.tau;
        // K_r · sin(θ/2) about +z, nothing else.
        let expected = 10.0 * (angle / 2.0).sin();
        assert!((wrench[5] - expected).abs() < 1e-9, "{wrench}");
        assert!(wrench.fixed_rows::<5>(0).amax() < 1e-9);
    }

    #[test]
    fn force_and_torque_bounds_clamp_and_report() {
        let mut ctrl = settled(ImpedanceParams {
            max_force: 5.0,
            delta_tau_max: 1e9,
            ..ImpedanceParams::default()
        });
        let kin = PandaKinematics::new();
        let mut goal = kin.forward(&panda_home());
        goal.position.z -= 0.1;
        ctrl.hold(&goal);
        let out = ctrl.update(&panda_home(), &zeros(), &zeros());
        assert!(out.events.iter().any(|e| matches!(
            e,
            SafetyEvent::Clamped { quantity: ClampedQuantity::Force, requested, applied }
                if (*requested - 20.0).abs() < 1e-9 && *applied == 5.0
        )));
        let wrench =
            ImpedanceController::damped_pinv_of_transpose(&kin.jacobian(&panda_home()), 0.0)
                * out.tau;
        assert!((wrench[2] + 5.0).abs() < 1e-9, "{wrench}");
        for (i, t) in out.tau.iter().enumerate() {
            assert!(t.abs() <= kin.joints[i].tau_max);
        }
    }
}

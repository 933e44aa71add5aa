//! Acceptance tests of the simulated Panda under the impedance controller (issue 5).

// Helpers outside `#[test]` functions are test code too.
#![allow(clippy::unwrap_used)]

use hoi_robot::kinematics::{JointVector, panda_home};
use hoi_robot::{CommandOwner, ImpedanceParams, ImpedanceTarget, Robot};
use hoi_sim::{SimConfig, SimWorld};
use nalgebra::Vector3;

const OWNER: CommandOwner = CommandOwner(1);

/// Time for the stiffness to ramp up from zero before a test's motion (10 filter time constants).
const RAMP_S: f64 = 2.0;

struct StepResponse {
    overshoot_m: f64,
    max_error_after_3s_m: f64,
    final_error_m: f64,
    max_dtau: f64,
    max_tau_ratio: f64,
}

fn step_response(params: ImpedanceParams, seconds: f64) -> StepResponse {
    let mut world = SimWorld::new(SimConfig {
        controller: params,
        ..SimConfig::default()
    });
    world.run_for(RAMP_S);
    let start = world.tcp_pose();
    let mut goal = start;
    goal.position.x += 0.1;
    world
        .command_arm(OWNER, ImpedanceTarget::pose(goal))
        .unwrap();
    let kin = world.kinematics().clone();
    let mut prev_tau = *world.controller().last_torque();
    let mut r = StepResponse {
        overshoot_m: f64::MIN,
        max_error_after_3s_m: 0.0,
        final_error_m: 0.0,
        max_dtau: 0.0,
        max_tau_ratio: 0.0,
    };
    let ticks = (seconds * 1000.0) as usize;
    for tick in 1..=ticks {
        world.step();
        let tau = world.controller().last_torque();
        r.max_dtau = r.max_dtau.max((tau - prev_tau).amax());
        for i in 0..7 {
            r.max_tau_ratio = r.max_tau_ratio.max(tau[i].abs() / kin.joints[i].tau_max);
        }
        prev_tau = *tau;
        let p = world.tcp_pose().position;
        r.overshoot_m = r.overshoot_m.max(p.x - goal.position.x);
        let err = (p - goal.position).norm();
        if tick >= 3000 {
            r.max_error_after_3s_m = r.max_error_after_3s_m.max(err);
        }
        r.final_error_m = err;
    }
    r
}

#[test]
fn step_of_10_cm_at_franka_defaults_settles_with_bounded_overshoot() {
    let r = step_response(ImpedanceParams::default(), 4.0);
    eprintln!(
        "defaults: overshoot {:.2} mm, max err after 3 s {:.2} mm, final {:.2} mm, max dtau {:.3}, max tau ratio {:.3}",
        r.overshoot_m * 1e3,
        r.max_error_after_3s_m * 1e3,
        r.final_error_m * 1e3,
        r.max_dtau,
        r.max_tau_ratio
    );
    assert!(r.max_error_after_3s_m <= 2.5e-3);
    assert!(r.overshoot_m <= 12e-3);
    assert!(r.max_dtau <= 1.0 + 1e-9);
    assert!(r.max_tau_ratio <= 1.0);
}

#[test]
fn step_without_nullspace_stiffness_ends_within_half_a_millimetre() {
    let r = step_response(
        ImpedanceParams {
            nullspace_stiffness: 0.0,
            ..ImpedanceParams::default()
        },
        4.0,
    );
    eprintln!(
        "k_ns=0: overshoot {:.2} mm, final {:.3} mm",
        r.overshoot_m * 1e3,
        r.final_error_m * 1e3
    );
    assert!(r.final_error_m <= 0.5e-3);
}

#[test]
fn step_without_the_filter_overshoots_10_to_20_mm() {
    let r = step_response(
        ImpedanceParams {
            filter_factor: 1.0,
            ..ImpedanceParams::default()
        },
        3.0,
    );
    eprintln!(
        "no filter: overshoot {:.2} mm, max dtau {:.3}",
        r.overshoot_m * 1e3,
        r.max_dtau
    );
    assert!((10e-3..=20e-3).contains(&r.overshoot_m));
}

#[test]
fn rapier_jacobian_matches_the_analytic_one() {
    for q in [
        panda_home(),
        JointVector::from([0.3, -0.5, 0.2, -2.0, 0.1, 1.8, 0.5]),
    ] {
        let world = SimWorld::new(SimConfig {
            initial_q: q,
            ..SimConfig::default()
        });
        let (q_sim, _) = world.joint_state();
        let analytic = world.kinematics().jacobian(&q_sim);
        let rapier = world.rapier_tcp_jacobian().unwrap();
        let diff = (rapier - analytic).amax();
        eprintln!("jacobian diff {diff:e}; q diff {:e}", (q_sim - q).amax());
        assert!(diff < 1e-5);
        let fk = world.kinematics().forward(&q);
        assert!((world.tcp_pose().position - fk.position).amax() < 1e-5);
    }
}

#[test]
fn push_of_10_newtons_displaces_the_tcp_by_f_over_k() {
    let mut world = SimWorld::new(SimConfig::default());
    world.run_for(RAMP_S);
    let start = world.tcp_pose().position;
    world.set_external_tcp_force(Vector3::new(0.0, 10.0, 0.0));
    world.run_for(3.0);
    let d = world.tcp_pose().position - start;
    eprintln!("push displacement {:?} mm", d * 1e3);
    assert!((d.y - 0.05).abs() <= 0.005);
}

fn trajectory_bits(seed: u64) -> Vec<u64> {
    let mut world = SimWorld::new(SimConfig {
        seed,
        ..SimConfig::default()
    });
    world.run_for(0.5);
    let mut goal = world.tcp_pose();
    goal.position += Vector3::new(0.05, -0.05, 0.03);
    world
        .command_arm(OWNER, ImpedanceTarget::pose(goal))
        .unwrap();
    world.set_external_tcp_force(Vector3::new(0.0, 0.0, -3.0));
    let mut bits = Vec::new();
    for _ in 0..1500 {
        world.step();
        let (q, dq) = world.joint_state();
        bits.extend(q.iter().chain(dq.iter()).map(|v| v.to_bits()));
        bits.extend(world.tcp_pose().to_array().iter().map(|v| v.to_bits()));
    }
    bits
}

#[test]
fn the_same_seed_gives_a_bit_identical_trajectory() {
    let a = trajectory_bits(7);
    let b = trajectory_bits(7);
    assert_eq!(a.len(), b.len());
    assert!(a == b, "trajectories differ");
    // The arm did move: the recorded states are not all equal.
    assert_ne!(a[..21], a[a.len() - 21..]);
}

#[test]
fn halting_a_replaced_command_leaves_its_successor_running() {
    let mut world = SimWorld::new(SimConfig::default());
    world.run_for(RAMP_S);
    let start = world.tcp_pose();
    let (mut first, mut second) = (start, start);
    first.position.y += 0.1;
    second.position.x += 0.1;
    let old = world
        .command_arm(CommandOwner(1), ImpedanceTarget::pose(first))
        .unwrap();
    world.run_for(0.2);
    // A reactive tree starts the new skill first, then halts the old one.
    let new = world
        .command_arm(CommandOwner(2), ImpedanceTarget::pose(second))
        .unwrap();
    assert_eq!(world.stop(old), hoi_robot::StopOutcome::NotActive);
    assert!(world.stop_owner(CommandOwner(1)).is_empty());
    world.run_for(3.0);
    assert_eq!(world.command_status(new), hoi_robot::CommandStatus::Active);
    let err = (world.tcp_pose().position - second.position).norm();
    assert!(err < 3e-3, "successor's goal not reached: {err}");
}

#[test]
fn a_stopped_command_holds_the_arm_where_it_was() {
    let mut world = SimWorld::new(SimConfig::default());
    world.run_for(RAMP_S);
    let mut goal = world.tcp_pose();
    goal.position.x += 0.1;
    let handle = world
        .command_arm(OWNER, ImpedanceTarget::pose(goal))
        .unwrap();
    world.run_for(0.4);
    let at_stop = world.tcp_pose().position;
    assert_eq!(world.stop(handle), hoi_robot::StopOutcome::Stopped);
    world.run_for(2.0);
    let end = world.tcp_pose().position;
    // It halts near where it was stopped (what momentum carries it) and never goes on to the goal.
    assert!((end - at_stop).norm() < 0.02, "drifted {:?}", end - at_stop);
    assert!(goal.position.x - end.x > 0.03);
    assert!(world.state().active_arm_command.is_none());
}

#[test]
fn a_refused_command_is_reported_and_never_executed() {
    let mut world = SimWorld::new(SimConfig::default());
    world.run_for(0.5);
    let start = world.tcp_pose();
    let mut outside = start;
    outside.position.z = -0.1;
    let err = world
        .command_arm(OWNER, ImpedanceTarget::pose(outside))
        .unwrap_err();
    assert!(matches!(
        err,
        hoi_robot::CommandRefused::OutsideWorkspace { .. }
    ));
    let mut q_bad = panda_home();
    q_bad[5] = 4.0;
    let err = world
        .command_arm(
            OWNER,
            ImpedanceTarget::pose(start).with_nullspace_posture(q_bad),
        )
        .unwrap_err();
    assert!(matches!(
        err,
        hoi_robot::CommandRefused::JointLimit { joint: 5, .. }
    ));
    let events = world.drain_safety_events();
    assert_eq!(
        events
            .iter()
            .filter(|e| matches!(e, hoi_robot::SafetyEvent::Refused(_)))
            .count(),
        2
    );
    world.run_for(1.0);
    assert!((world.tcp_pose().position - start.position).norm() < 1e-4);
    assert!(world.state().active_arm_command.is_none());
}

#[test]
fn a_jumping_direct_setpoint_is_refused_and_the_arm_keeps_its_command() {
    let mut world = SimWorld::new(SimConfig::default());
    world.run_for(0.5);
    let start = world.tcp_pose();
    let handle = world
        .command_arm(OWNER, ImpedanceTarget::pose(start).direct())
        .unwrap();
    let mut far = start;
    far.position.x += 0.1;
    let err = world
        .update_arm(handle, ImpedanceTarget::pose(far).direct())
        .unwrap_err();
    assert!(
        matches!(err, hoi_robot::CommandRefused::SetpointJump { .. }),
        "{err}"
    );
    assert_eq!(
        world.command_status(handle),
        hoi_robot::CommandStatus::Active
    );
    world.run_for(0.5);
    assert!((world.tcp_pose().position - start.position).norm() < 1e-4);
}

#[test]
fn moving_faster_than_the_tcp_speed_limit_stops_the_arm() {
    let limits = hoi_robot::SafetyLimits {
        max_tcp_speed: 0.1,
        ..hoi_robot::SafetyLimits::default()
    };
    // Without the target filter a 10 cm step moves the TCP at well over 0.1 m/s.
    let controller = ImpedanceParams {
        filter_factor: 1.0,
        ..ImpedanceParams::default()
    };
    let mut world = SimWorld::new(SimConfig {
        limits,
        controller,
        ..SimConfig::default()
    });
    world.run_for(RAMP_S);
    let mut goal = world.tcp_pose();
    goal.position.x += 0.1;
    let handle = world
        .command_arm(OWNER, ImpedanceTarget::pose(goal))
        .unwrap();
    world.run_for(1.0);
    let events = world.drain_safety_events();
    let stops: Vec<_> = events
        .iter()
        .filter_map(|e| match e {
            hoi_robot::SafetyEvent::SafetyStop { reason, stopped } => {
                Some((*reason, stopped.clone()))
            }
            _ => None,
        })
        .collect();
    assert!(!stops.is_empty(), "no safety stop");
    let (reason, stopped) = &stops[0];
    assert!(
        matches!(reason, hoi_robot::SafetyStopReason::TcpSpeed { speed } if *speed > 0.1),
        "{reason:?}"
    );
    assert_eq!(stopped, &vec![handle]);
    assert_eq!(
        world.command_status(handle),
        hoi_robot::CommandStatus::Stopped
    );
    // Held where it was stopped, short of the goal.
    assert!(goal.position.x - world.tcp_pose().position.x > 0.05);
}

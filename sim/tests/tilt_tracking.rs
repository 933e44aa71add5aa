//! Following a 100° tilt in 2 s needs the desired-velocity feed-forward (issue 5; notes §2).

// Helpers outside test functions are test code too.
#![allow(clippy::unwrap_used)]

use hoi_robot::{CartesianStiffness, CommandOwner, ImpedanceParams, ImpedanceTarget, Robot};
use hoi_sim::{SimConfig, SimWorld};
use nalgebra::{Unit, UnitQuaternion, Vector3, Vector6};

const OWNER: CommandOwner = CommandOwner(1);

/// Minimum-jerk profile: angle fraction and its rate (per unit of `s`) at `s = t / T`.
fn min_jerk(s: f64) -> (f64, f64) {
    let s = s.clamp(0.0, 1.0);
    (
        10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5),
        30.0 * s.powi(2) - 60.0 * s.powi(3) + 30.0 * s.powi(4),
    )
}

struct Tracking {
    max_lag_deg: f64,
    final_error_deg: f64,
}

/// Streams a 100° tilt about `axis` (world frame) over 2 s as direct setpoints, then holds 1.5 s.
fn tilt(rotational_stiffness: f64, feed_forward: bool, axis: Vector3<f64>) -> Tracking {
    let params = ImpedanceParams {
        stiffness: CartesianStiffness {
            translational: 200.0,
            rotational: rotational_stiffness,
        },
        ..ImpedanceParams::default()
    };
    let mut world = SimWorld::new(SimConfig {
        controller: params,
        ..SimConfig::default()
    });
    world.run_for(2.0);
    let start = world.controller().filtered_target();
    let axis = Unit::new_normalize(axis);
    let total = 100f64.to_radians();
    let duration = 2.0;
    let handle = world
        .command_arm(OWNER, ImpedanceTarget::pose(start).direct())
        .unwrap();
    let mut r = Tracking {
        max_lag_deg: 0.0,
        final_error_deg: 0.0,
    };
    // 2 s of tilt, then 1.5 s holding the final orientation.
    let ticks = 3500;
    for tick in 1..=ticks {
        let t = tick as f64 * 1e-3;
        let (frac, rate) = min_jerk(t / duration);
        let mut setpoint = start;
        setpoint.orientation =
            UnitQuaternion::from_axis_angle(&axis, total * frac) * start.orientation;
        let mut target = ImpedanceTarget::pose(setpoint).direct();
        if feed_forward {
            let w = axis.into_inner() * (total * rate / duration);
            target = target.with_velocity(Vector6::new(0.0, 0.0, 0.0, w.x, w.y, w.z));
        }
        assert!(world.update_arm(handle, target).unwrap());
        world.step();
        let err = world.tcp_pose().angle_to(&setpoint).to_degrees();
        r.max_lag_deg = r.max_lag_deg.max(err);
        r.final_error_deg = err;
    }
    r
}

#[test]
fn a_100_degree_tilt_is_followed_within_6_degrees_with_velocity_feed_forward() {
    // About world y: the pouring tilt from the home pose.
    let r = tilt(30.0, true, Vector3::y());
    eprintln!(
        "K_r 30 with feed-forward: max lag {:.2}°, final {:.3}°",
        r.max_lag_deg, r.final_error_deg
    );
    assert!(r.max_lag_deg <= 6.0);
    assert!(r.final_error_deg <= 0.5);
}

#[test]
fn without_velocity_feed_forward_the_tilt_lags_far_behind() {
    let r = tilt(30.0, false, Vector3::y());
    eprintln!("K_r 30 without feed-forward: max lag {:.2}°", r.max_lag_deg);
    assert!(r.max_lag_deg > 30.0);
}

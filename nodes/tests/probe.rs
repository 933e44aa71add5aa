#![allow(clippy::unwrap_used)]
use hoi_robot::{ImpedanceTarget, CommandOwner, Pose, Robot, CartesianStiffness};
use hoi_sim::{SimConfig, SimWorld};
use nalgebra::{UnitQuaternion, Vector3};
#[test]
fn probe() {
    let down = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    for (name, axis, deg) in [("y-", Vector3::y_axis(), -120.0f64), ("y+", Vector3::y_axis(), 120.0), ("x+", Vector3::x_axis(), 120.0), ("x-", Vector3::x_axis(), -120.0)] {
        let mut w = SimWorld::new(SimConfig::default());
        let pre = Pose::new(Vector3::new(0.55, -0.2, 0.35), down);
        let k = CartesianStiffness { translational: 400.0, rotational: 20.0 };
        w.command_arm(CommandOwner(1), ImpedanceTarget::pose(pre).with_stiffness(k)).unwrap();
        w.run_for(2.0);
        for frac in [0.25, 0.5, 0.75, 1.0] {
            let q = UnitQuaternion::from_axis_angle(&axis, (deg * frac).to_radians()) * down;
            let goal = Pose::new(Vector3::new(0.55, -0.2, 0.33), q);
            let r = w.command_arm(CommandOwner(1), ImpedanceTarget::pose(goal).with_stiffness(k));
            w.run_for(1.5);
            let s = w.state();
            println!("{name} {frac}: ok {} pos err {:.4} ang err {:.3}", r.is_ok(), (s.tcp.position - goal.position).norm(), s.tcp.angle_to(&goal));
        }
    }
}

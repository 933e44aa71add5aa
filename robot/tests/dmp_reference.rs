//! The Cartesian DMP against movement_primitives 0.9.1's fits and rollouts of the same
//! demonstrations (`tests/data/dmp/`, made by `reference/mp_reference.py`), and the
//! issue's accuracy bounds. Every figure is printed (`--nocapture`) so the numbers in
//! reports can be re-measured.

use std::path::PathBuf;

use hoi_robot::dmp::{
    CartesianDmp, CartesianSample, Demonstration, DmpParams, GoalScaling, Integrator,
    pose_from_xyz_wxyz, rotation_angle_between,
};
use nalgebra::Isometry3;
use serde::Deserialize;

const DT: f64 = 0.001;

fn data_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/dmp")
        .join(name)
}

fn read_csv(name: &str) -> Demonstration {
    let text = std::fs::read_to_string(data_path(name)).expect("reference CSV readable");
    Demonstration::from_csv(&text).expect("reference CSV parses")
}

#[derive(Deserialize)]
struct Case {
    start: [f64; 7],
    goal: [f64; 7],
    duration: f64,
    /// Fitted and rolled out with Pastor et al.'s smooth scaling.
    smooth_scaling: bool,
    /// The weights of that fit, where they differ from the default fit's.
    weights_position: Option<[Vec<f64>; 3]>,
    weights_orientation: Option<[Vec<f64>; 3]>,
    rollout: String,
}

impl Case {
    fn scaling(&self) -> GoalScaling {
        if self.smooth_scaling {
            GoalScaling::Smooth
        } else {
            GoalScaling::None
        }
    }
}

#[derive(Deserialize)]
struct Reference {
    n_weights_per_dim: usize,
    dt: f64,
    weights_position: [Vec<f64>; 3],
    weights_orientation: [Vec<f64>; 3],
    cases: std::collections::BTreeMap<String, Case>,
}

fn reference(demo: &str) -> Reference {
    let text = std::fs::read_to_string(data_path(&format!("{demo}.mp.json")))
        .expect("reference JSON readable");
    serde_json::from_str(&text).expect("reference JSON parses")
}

fn fit_with(demo: &str, integrator: Integrator, scaling: GoalScaling) -> CartesianDmp {
    let params = DmpParams {
        integrator,
        scaling,
        ..DmpParams::default()
    };
    CartesianDmp::fit(&read_csv(&format!("{demo}.csv")), params).expect("demo fits")
}

fn fit(demo: &str, integrator: Integrator) -> CartesianDmp {
    fit_with(demo, integrator, GoalScaling::None)
}

fn pose(values: [f64; 7]) -> Isometry3<f64> {
    pose_from_xyz_wxyz(values).expect("reference pose valid")
}

fn run_case(dmp: &CartesianDmp, case: &Case) -> Vec<CartesianSample> {
    dmp.rollout(&pose(case.start), &pose(case.goal), case.duration, DT)
        .expect("rollout runs")
}

const DEMOS: [&str; 3] = ["reach", "flat_bump", "pour_tilt"];

/// Largest position distance (m) and rotation angle (rad) between our rollout and
/// movement_primitives' at the same times. Its `np.arange` grid may hold one sample past
/// the duration; only common samples are compared.
fn distance_to_reference(ours: &[CartesianSample], theirs: &Demonstration) -> (f64, f64) {
    assert!(theirs.len() >= ours.len());
    let mut position: f64 = 0.0;
    let mut angle: f64 = 0.0;
    for (i, sample) in ours.iter().enumerate() {
        assert!((theirs.times()[i] - sample.time).abs() < 1e-9);
        position = position.max((sample.position - theirs.positions()[i]).norm());
        angle = angle.max(rotation_angle_between(
            &sample.orientation,
            &theirs.orientations()[i],
        ));
    }
    (position, angle)
}

/// Position RMSE (m), orientation RMSE (rad) and final orientation error (rad) of
/// samples against demo samples taken every `stride` samples.
fn errors_against_demo(
    samples: &[CartesianSample],
    demo: &Demonstration,
    stride: usize,
) -> (f64, f64, f64) {
    assert_eq!(samples.len(), (demo.len() - 1) * stride + 1);
    let n = demo.len() as f64;
    let mut position_sq = 0.0;
    let mut angle_sq = 0.0;
    for i in 0..demo.len() {
        let sample = &samples[i * stride];
        position_sq += (sample.position - demo.positions()[i]).norm_squared();
        angle_sq += rotation_angle_between(&sample.orientation, &demo.orientations()[i]).powi(2);
    }
    let last = rotation_angle_between(
        &samples[samples.len() - 1].orientation,
        &demo.orientations()[demo.len() - 1],
    );
    ((position_sq / n).sqrt(), (angle_sq / n).sqrt(), last)
}

/// Asserts `ours` equals `theirs` to 1e-8 relative, element by element and relative to
/// the largest weight, and prints both figures.
fn assert_weights_equal(label: &str, ours: &[Vec<f64>; 3], theirs: &[Vec<f64>; 3]) {
    let scale = theirs.iter().flatten().fold(0.0_f64, |m, w| m.max(w.abs()));
    let mut worst_relative_to_scale: f64 = 0.0;
    let mut worst_elementwise: f64 = 0.0;
    for (our_row, their_row) in ours.iter().zip(theirs) {
        assert_eq!(our_row.len(), their_row.len());
        for (a, b) in our_row.iter().zip(their_row) {
            if scale == 0.0 {
                // No motion in these dimensions: both fits are exactly zero.
                assert_eq!(*a, 0.0);
                continue;
            }
            worst_relative_to_scale = worst_relative_to_scale.max((a - b).abs() / scale);
            if *b != 0.0 {
                worst_elementwise = worst_elementwise.max((a - b).abs() / b.abs());
            }
        }
    }
    eprintln!(
        "{label} weights: max|Δw|/max|w| = {worst_relative_to_scale:.2e}, \
         max elementwise |Δw/w| = {worst_elementwise:.2e} (max|w| = {scale:.1})"
    );
    assert!(worst_relative_to_scale < 1e-8);
    assert!(worst_elementwise < 1e-8);
}

#[test]
fn weights_equal_movement_primitives() {
    for demo in DEMOS {
        let reference = reference(demo);
        assert_eq!(reference.n_weights_per_dim, 20);
        assert_eq!(reference.dt, DT);
        let dmp = fit(demo, Integrator::Rk4);
        assert_weights_equal(
            &format!("{demo} position"),
            dmp.weights_position(),
            &reference.weights_position,
        );
        assert_weights_equal(
            &format!("{demo} orientation"),
            dmp.weights_orientation(),
            &reference.weights_orientation,
        );
        for (case_name, case) in &reference.cases {
            if let (Some(position), Some(orientation)) =
                (&case.weights_position, &case.weights_orientation)
            {
                let dmp = fit_with(demo, Integrator::Rk4, case.scaling());
                assert_weights_equal(
                    &format!("{demo}.{case_name} position"),
                    dmp.weights_position(),
                    position,
                );
                assert_weights_equal(
                    &format!("{demo}.{case_name} orientation"),
                    dmp.weights_orientation(),
                    orientation,
                );
            }
        }
    }
}

#[test]
fn reproduction_matches_the_demonstration() {
    for demo_name in DEMOS {
        let demo = read_csv(&format!("{demo_name}.csv"));
        let dmp = fit(demo_name, Integrator::Rk4);
        let samples = dmp.reproduce(DT).unwrap();
        let (position_rmse, angle_rmse, last_angle) = errors_against_demo(&samples, &demo, 1);
        let end = &samples[samples.len() - 1];
        eprintln!(
            "{demo_name} reproduction: position RMSE {:.4} mm, orientation RMSE {:.4}°, \
             final orientation error {:.4}°, final position error {:.4} mm",
            position_rmse * 1e3,
            angle_rmse.to_degrees(),
            last_angle.to_degrees(),
            (end.position - demo.positions()[demo.len() - 1]).norm() * 1e3
        );
        assert!(position_rmse < 0.05e-3);
        assert!(angle_rmse.to_degrees() < 0.2);
        assert!(last_angle.to_degrees() < 0.05);
    }
}

#[test]
fn rollouts_stay_close_to_movement_primitives() {
    for demo in DEMOS {
        let reference = reference(demo);
        for (case_name, case) in &reference.cases {
            let ours = fit_with(demo, Integrator::Rk4, case.scaling());
            let quirk_for_quirk = fit_with(demo, Integrator::MovementPrimitives, case.scaling());
            let theirs = read_csv(&case.rollout);
            let (position, angle) = distance_to_reference(&run_case(&ours, case), &theirs);
            let (same_position, same_angle) =
                distance_to_reference(&run_case(&quirk_for_quirk, case), &theirs);
            eprintln!(
                "{demo}.{case_name}: RK4 vs movement_primitives max {:.4} mm, {:.4}°; \
                 with its integrators max {:.2e} mm, {:.2e}°",
                position * 1e3,
                angle.to_degrees(),
                same_position * 1e3,
                same_angle.to_degrees()
            );
            assert!(position < 1.5e-3);
            // Same formulation and integrators: only rounding and the reference files'
            // 12 significant digits remain.
            assert!(same_position < 1e-8);
            assert!(same_angle < 1e-8);
        }
    }
}

#[test]
fn a_shifted_goal_is_reached() {
    for demo in ["reach", "pour_tilt"] {
        let reference = reference(demo);
        let case = &reference.cases["new_goal"];
        let samples = run_case(&fit(demo, Integrator::Rk4), case);
        let end = &samples[samples.len() - 1];
        let goal = pose(case.goal);
        let position_error = (end.position - goal.translation.vector).norm();
        let angle_error = rotation_angle_between(&end.orientation, &goal.rotation);
        eprintln!(
            "{demo} goal shifted by {:.1} mm: endpoint error {:.4} mm, {:.4}°",
            (goal.translation.vector - fit(demo, Integrator::Rk4).goal_pose().translation.vector)
                .norm()
                * 1e3,
            position_error * 1e3,
            angle_error.to_degrees()
        );
        assert!(position_error < 0.1e-3);
        // Not one of the bounds (its 0.05° is for reproduction): a guard at
        // about 1.5× the measured 0.035° (reach) and 0.064° (pour_tilt, goal turned 30°).
        assert!(angle_error.to_degrees() < 0.1);
    }
}

#[test]
fn twice_the_duration_follows_the_time_scaled_demo() {
    for demo_name in ["reach", "pour_tilt"] {
        let demo = read_csv(&format!("{demo_name}.csv"));
        let dmp = fit(demo_name, Integrator::Rk4);
        let samples = dmp
            .rollout(
                &dmp.start_pose(),
                &dmp.goal_pose(),
                2.0 * dmp.duration(),
                DT,
            )
            .unwrap();
        let (position_rmse, angle_rmse, last_angle) = errors_against_demo(&samples, &demo, 2);
        eprintln!(
            "{demo_name} ×2 duration vs time-scaled demo: position RMSE {:.4} mm, orientation RMSE {:.4}°, \
             final {:.4}°",
            position_rmse * 1e3,
            angle_rmse.to_degrees(),
            last_angle.to_degrees()
        );
        assert!(position_rmse < 0.5e-3);
    }
}

#[test]
fn quaternions_stay_unit_norm() {
    let mut worst: f64 = 0.0;
    for demo in DEMOS {
        for case in reference(demo).cases.values() {
            let dmp = fit_with(demo, Integrator::Rk4, case.scaling());
            for sample in run_case(&dmp, case) {
                worst = worst.max((sample.orientation.quaternion().norm() - 1.0).abs());
            }
        }
    }
    eprintln!("largest | |q| − 1 | over all rollouts: {worst:.2e}");
    assert!(worst < 1e-12);
}

/// The g − y0 ≈ 0 demonstration (net +1 mm, 80 mm bump in z) sent to a goal 50 mm up:
/// without Ijspeert's (g − y0) factor the bump keeps its size.
#[test]
fn a_flat_demo_sent_far_keeps_its_bump() {
    let reference = reference("flat_bump");
    let case = &reference.cases["goal_50mm"];
    let samples = run_case(&fit("flat_bump", Integrator::Rk4), case);
    let z0 = samples[0].position.z;
    let peak = samples
        .iter()
        .map(|s| s.position.z - z0)
        .fold(f64::MIN, f64::max);
    let largest_excursion = samples
        .iter()
        .map(|s| (s.position - samples[0].position).norm())
        .fold(0.0, f64::max);
    let theirs = read_csv(&case.rollout);
    let their_peak = theirs
        .positions()
        .iter()
        .map(|p| p.z - z0)
        .fold(f64::MIN, f64::max);
    eprintln!(
        "flat_bump to +50 mm: peak {:.2} mm above the start (movement_primitives {:.2} mm), largest excursion {:.2} mm",
        peak * 1e3,
        their_peak * 1e3,
        largest_excursion * 1e3
    );
    assert!(largest_excursion < 0.15);
    // The bump still happens: the peak exceeds the goal's height.
    assert!(peak > 0.05 + 0.001);
}

/// The velocity a rollout reports is the derivative of its positions (what the
/// controller's feed-forward needs), checked by central differences.
#[test]
fn reported_velocities_are_the_trajectorys_derivative() {
    let dmp = fit("pour_tilt", Integrator::Rk4);
    let samples = dmp.reproduce(DT).unwrap();
    let mut worst_linear: f64 = 0.0;
    let mut worst_angular: f64 = 0.0;
    let mut peak_angular: f64 = 0.0;
    for window in samples.windows(3) {
        let linear = (window[2].position - window[0].position) / (2.0 * DT);
        worst_linear = worst_linear.max((linear - window[1].velocity).norm());
        let rotation = window[2].orientation * window[0].orientation.conjugate();
        let angular = hoi_robot::dmp::quaternion_log(rotation.quaternion()) / (2.0 * DT);
        worst_angular = worst_angular.max((angular - window[1].angular_velocity).norm());
        peak_angular = peak_angular.max(window[1].angular_velocity.norm());
    }
    eprintln!(
        "velocity vs central differences: linear {worst_linear:.2e} m/s, angular {worst_angular:.2e} rad/s \
         (peak {peak_angular:.2} rad/s)"
    );
    assert!(worst_linear < 1e-4);
    assert!(worst_angular < 1e-3 * peak_angular);
}

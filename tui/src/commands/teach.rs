//! `hoi-bt teach WAYPOINTS.yaml --seed S --out skills/NAME.csv`: kinesthetic teaching in the
//! simulator (issue 6).
//!
//! The simulated Panda is put in its teaching mode — Cartesian stiffness and damping zero, the
//! links gravity-compensated (as the real arm's hand-guiding mode), only the controller's
//! nullspace posture term left — and a simulated teacher guides it by the hand: at every 1 kHz
//! tick an external force at the TCP and an external torque about it, a PD "hand" pulling
//! toward a reference that moves through the waypoints,
//!
//! `F = k_t (p_ref − p) + d_t (v_ref − v)`, `M = k_r log(q_ref q⁻¹) + d_r (ω_ref − ω)`,
//!
//! with `k_t` = 600 N/m, `d_t` = 60 N·s/m, `k_r` = 30 Nm/rad, `d_r` = 3 Nm·s/rad (the teacher's hand
//! is stiffer than the arm, so it leads; the arm's dynamics decide the recorded motion). The
//! reference rests at every waypoint of the file and follows a minimum-jerk timing between
//! them; `via` poses inside a segment are passed without stopping (at the given fraction of
//! the segment's minimum-jerk progress). After the last waypoint the teacher holds the hand
//! there for `settle` seconds. The arm starts at rest at the first pose (the inverse kinematics
//! from the home posture). The TCP is recorded at 1 kHz as `t,x,y,z,qw,qx,qy,qz` (s, m, unit
//! quaternion w first, quaternions kept in one hemisphere), the demonstration CSV that
//! `hoi-bt skill fit` reads. The world holds only a floor: the teacher shows the motion, not
//! the liquid.
//!
//! Deterministic: the same file and seed give byte-identical CSVs. The seed sets the teacher's
//! hand tremor (a seeded, low-pass filtered force noise of `tremor` N, default 0: none).
//!
//! Waypoint file:
//!
//! ```yaml
//! start: [0.5, -0.08, 0.3705, 0.0, 1.0, 0.0, 0.0]   # x, y, z (m), qw, qx, qy, qz
//! segments:
//!   - to: [0.5, -0.1169, 0.2945, 0.5, 0.866025, 0.0, 0.0]
//!     duration: 2.0            # s
//!     via:                     # optional
//!       - { at: 0.5, pose: [0.5, -0.16, 0.31, 0.866, 0.5, 0.0, 0.0] }
//! settle: 0.3                  # s, optional (default 0.3)
//! tremor: 0.0                  # N, optional
//! ```

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use hoi_robot::kinematics::panda_home;
use hoi_robot::{CartesianStiffness, CommandOwner, ImpedanceTarget, Pose, Robot};
use hoi_sim::scenario::SplitMix64;
use hoi_sim::{SIM_DT, SimConfig, SimWorld};
use miette::{IntoDiagnostic, WrapErr, miette};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde::Deserialize;

/// Translational stiffness of the teacher's hand (N/m).
pub const TEACHER_STIFFNESS: f64 = 600.0;
/// Translational damping of the teacher's hand (N·s/m).
pub const TEACHER_DAMPING: f64 = 60.0;
/// Rotational stiffness of the teacher's hand (Nm/rad).
pub const TEACHER_ROTATIONAL_STIFFNESS: f64 = 30.0;
/// Rotational damping of the teacher's hand (Nm·s/rad).
pub const TEACHER_ROTATIONAL_DAMPING: f64 = 3.0;

/// `hoi-bt teach`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// The waypoint file (YAML; see `skills/*.waypoints.yaml`).
    pub waypoints: PathBuf,
    /// Seed of the simulated world and the teacher's tremor.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Where to write the recorded demonstration (`t,x,y,z,qw,qx,qy,qz` CSV at 1 kHz).
    #[arg(long, value_name = "NAME.csv")]
    pub out: PathBuf,
}

/// A pose in a waypoint file: `[x, y, z, qw, qx, qy, qz]` (m; a unit quaternion).
type PoseArray = [f64; 7];

/// A pose passed without stopping inside a segment.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViaPoint {
    /// Fraction of the segment's minimum-jerk progress (0–1, increasing) where it is passed.
    pub at: f64,
    /// The pose.
    pub pose: PoseArray,
}

/// One segment: from the previous rest pose to `to`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Segment {
    /// Where the hand comes to rest.
    pub to: PoseArray,
    /// How long the segment takes (s).
    pub duration: f64,
    /// Poses passed on the way.
    #[serde(default)]
    pub via: Vec<ViaPoint>,
}

/// A waypoint file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Waypoints {
    /// Where the hand starts (at rest).
    pub start: PoseArray,
    /// The segments, in order.
    pub segments: Vec<Segment>,
    /// How long the hand is held at the last pose after the last segment (s).
    #[serde(default = "default_settle")]
    pub settle: f64,
    /// Standard deviation of the teacher's hand tremor (N), low-pass filtered at ≈ 5 Hz.
    #[serde(default)]
    pub tremor: f64,
}

fn default_settle() -> f64 {
    0.3
}

fn pose_of(a: &PoseArray) -> Result<Pose, String> {
    if a.iter().any(|v| !v.is_finite()) {
        return Err(format!("pose {a:?}: not finite"));
    }
    let q = Quaternion::new(a[3], a[4], a[5], a[6]);
    let n = q.norm();
    if (n - 1.0).abs() > 1e-3 {
        return Err(format!("pose {a:?}: quaternion norm {n}, expected 1"));
    }
    Ok(Pose::new(
        Vector3::new(a[0], a[1], a[2]),
        UnitQuaternion::from_quaternion(q),
    ))
}

/// One segment of the reference: start time (s), duration (s), knots `(progress, pose)`
/// from 0 to 1.
type ReferenceSegment = (f64, f64, Vec<(f64, Pose)>);

/// The teacher's reference: poses at rest at the segments' ends, min-jerk timing between.
struct Reference {
    segments: Vec<ReferenceSegment>,
    end: f64,
    last: Pose,
}

fn interpolate(a: &Pose, b: &Pose, s: f64) -> (Pose, Vector3<f64>, Vector3<f64>) {
    let dp = b.position - a.position;
    let mut qb = b.orientation;
    if qb.coords.dot(&a.orientation.coords) < 0.0 {
        qb = UnitQuaternion::new_unchecked(-qb.into_inner());
    }
    let rotvec = (qb * a.orientation.inverse()).scaled_axis();
    (
        Pose::new(
            a.position + dp * s,
            UnitQuaternion::from_scaled_axis(rotvec * s) * a.orientation,
        ),
        dp,
        rotvec,
    )
}

impl Reference {
    fn new(file: &Waypoints) -> Result<Self, String> {
        let mut t = 0.0;
        let mut from = pose_of(&file.start)?;
        let mut segments = Vec::new();
        for (i, seg) in file.segments.iter().enumerate() {
            if !(seg.duration.is_finite() && seg.duration > 0.0) {
                return Err(format!(
                    "segment {i}: duration {} must be > 0",
                    seg.duration
                ));
            }
            let mut knots = vec![(0.0, from)];
            for v in &seg.via {
                let last = knots.last().map_or(0.0, |k| k.0);
                if !(v.at > last && v.at < 1.0) {
                    return Err(format!(
                        "segment {i}: via `at` {} must increase within (0, 1)",
                        v.at
                    ));
                }
                knots.push((v.at, pose_of(&v.pose)?));
            }
            let to = pose_of(&seg.to)?;
            knots.push((1.0, to));
            segments.push((t, seg.duration, knots));
            t += seg.duration;
            from = to;
        }
        Ok(Self {
            segments,
            end: t,
            last: from,
        })
    }

    /// Pose, linear and angular velocity at time `t`.
    fn at(&self, t: f64) -> (Pose, Vector3<f64>, Vector3<f64>) {
        for (t0, duration, knots) in &self.segments {
            if t > t0 + duration {
                continue;
            }
            let u = ((t - t0) / duration).clamp(0.0, 1.0);
            let s = 10.0 * u.powi(3) - 15.0 * u.powi(4) + 6.0 * u.powi(5);
            let ds = (30.0 * u.powi(2) - 60.0 * u.powi(3) + 30.0 * u.powi(4)) / duration;
            let k = knots
                .windows(2)
                .position(|w| s <= w[1].0)
                .unwrap_or(knots.len() - 2);
            let (sa, a) = knots[k];
            let (sb, b) = knots[k + 1];
            let local = (s - sa) / (sb - sa);
            let (pose, dp, rotvec) = interpolate(&a, &b, local);
            let rate = ds / (sb - sa);
            return (pose, dp * rate, rotvec * rate);
        }
        (self.last, Vector3::zeros(), Vector3::zeros())
    }
}

/// A standard normal sample (Box–Muller).
fn gaussian(rng: &mut SplitMix64) -> f64 {
    let u1 = rng.uniform(f64::MIN_POSITIVE, 1.0);
    let u2 = rng.uniform(0.0, 1.0);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Records a demonstration: the CSV text (header and one row per 1 ms tick).
pub fn record(file: &Waypoints, seed: u64) -> Result<String, String> {
    let reference = Reference::new(file)?;
    let start = pose_of(&file.start)?;
    let kinematics = hoi_robot::PandaKinematics::new();
    let q0 = kinematics
        .inverse(&start, &panda_home())
        .map_err(|e| format!("start pose unreachable: {e}"))?;
    if !(file.settle.is_finite() && file.settle >= 0.0) {
        return Err(format!("settle {} must be ≥ 0", file.settle));
    }
    if !(file.tremor.is_finite() && file.tremor >= 0.0) {
        return Err(format!("tremor {} must be ≥ 0", file.tremor));
    }
    let mut world = SimWorld::new(SimConfig {
        seed,
        initial_q: q0,
        ..SimConfig::default()
    });
    world.add_table(Vector3::new(0.0, 0.0, -0.05), Vector3::new(3.0, 3.0, 0.05));
    // Teaching mode: no Cartesian stiffness (nor damping, which follows it).
    let tcp = world.state().tcp;
    world
        .command_arm(
            CommandOwner(0),
            ImpedanceTarget::pose(tcp)
                .with_stiffness(CartesianStiffness {
                    translational: 0.0,
                    rotational: 0.0,
                })
                .direct(),
        )
        .map_err(|e| format!("teaching mode refused: {e}"))?;
    let mut rng = SplitMix64::new(seed);
    let mut tremor = Vector3::zeros();
    // ≈ 5 Hz first-order low pass at 1 kHz, scaled so the filtered noise has σ = `tremor`.
    let alpha = 1.0 - (-std::f64::consts::TAU * 5.0 * SIM_DT).exp();
    let gain = file.tremor * ((2.0 - alpha) / alpha).sqrt();
    let ticks = ((reference.end + file.settle) / SIM_DT).round() as u64;
    let mut out = String::from("t,x,y,z,qw,qx,qy,qz\n");
    let mut previous: Option<UnitQuaternion<f64>> = None;
    for tick in 0..=ticks {
        let t = tick as f64 * SIM_DT;
        let state = world.state();
        let mut q = state.tcp.orientation;
        if let Some(p) = previous
            && q.coords.dot(&p.coords) < 0.0
        {
            q = UnitQuaternion::new_unchecked(-q.into_inner());
        }
        previous = Some(q);
        let p = state.tcp.position;
        let _ = writeln!(
            out,
            "{t:.3},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}",
            p.x, p.y, p.z, q.w, q.i, q.j, q.k
        );
        if tick == ticks {
            break;
        }
        let (target, v_ref, w_ref) = reference.at(t);
        let v: Vector3<f64> = state.tcp_twist.fixed_rows::<3>(0).into();
        let w: Vector3<f64> = state.tcp_twist.fixed_rows::<3>(3).into();
        if file.tremor > 0.0 {
            let noise =
                Vector3::new(gaussian(&mut rng), gaussian(&mut rng), gaussian(&mut rng)) * gain;
            tremor += (noise - tremor) * alpha;
        }
        let force =
            (target.position - p) * TEACHER_STIFFNESS + (v_ref - v) * TEACHER_DAMPING + tremor;
        let mut qt = target.orientation;
        if qt.coords.dot(&state.tcp.orientation.coords) < 0.0 {
            qt = UnitQuaternion::new_unchecked(-qt.into_inner());
        }
        let rot_err = (qt * state.tcp.orientation.inverse()).scaled_axis();
        let torque =
            rot_err * TEACHER_ROTATIONAL_STIFFNESS + (w_ref - w) * TEACHER_ROTATIONAL_DAMPING;
        world.set_external_tcp_wrench(force, torque);
        world.step();
    }
    Ok(out)
}

/// Runs `hoi-bt teach`: writes the CSV and prints one JSON object (rows, duration, end pose).
pub fn run(args: &Args) -> miette::Result<ExitCode> {
    let text = std::fs::read_to_string(&args.waypoints)
        .into_diagnostic()
        .wrap_err_with(|| format!("cannot read {}", args.waypoints.display()))?;
    let file: Waypoints =
        serde_yaml::from_str(&text).map_err(|e| miette!("{}: {e}", args.waypoints.display()))?;
    let csv = record(&file, args.seed).map_err(|e| miette!("{}: {e}", args.waypoints.display()))?;
    std::fs::write(&args.out, &csv)
        .into_diagnostic()
        .wrap_err_with(|| format!("cannot write {}", args.out.display()))?;
    let rows = csv.lines().count().saturating_sub(1);
    println!(
        "{}",
        serde_json::json!({
            "out": args.out.display().to_string(),
            "rows": rows,
            "duration_s": (rows.saturating_sub(1)) as f64 * SIM_DT,
            "seed": args.seed,
        })
    );
    Ok(ExitCode::SUCCESS)
}

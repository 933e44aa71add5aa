//! `hoi-bt skill`: learn a DMP skill from one demonstration and roll it out.
//!
//! `skill fit DEMO.csv --out SKILL.json` fits a Cartesian DMP (hoi-robot's default
//! formulation, movement_primitives 0.9.1's with 20 weights per dimension);
//! `skill rollout SKILL.json [--start POSE] [--goal POSE] [--duration S] [--dt S] --out
//! TRAJ.csv` integrates it. Both print one JSON object describing what they wrote.
//! `skill eval` (in `skill_eval.rs`) runs the pouring skill set in random arrangements.

use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use hoi_robot::dmp::{
    CartesianDmp, CartesianSample, Demonstration, DmpParams, SkillFileError, pose_from_xyz_wxyz,
    rollout_times, rotation_angle_between,
};
use miette::{IntoDiagnostic, WrapErr, miette};

/// The columns of a rollout CSV: the demonstration columns, then the linear (m/s) and
/// base-frame angular (rad/s) velocity the controller feeds forward.
pub const TRAJECTORY_HEADER: &str = "t,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz";

/// `hoi-bt skill`: DMP skills learned from one demonstration.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// What to do with a skill.
    #[command(subcommand)]
    pub command: SkillCommand,
}

/// The `skill` subcommands.
#[derive(Debug, clap::Subcommand)]
pub enum SkillCommand {
    /// Fit a Cartesian DMP to one demonstration (`t,x,y,z,qw,qx,qy,qz` CSV) and write it as JSON.
    Fit(FitArgs),
    /// Roll a skill out to a start, goal and duration; write `t,x,y,z,qw,qx,qy,qz,…` CSV.
    Rollout(RolloutArgs),
    /// Grasp and pour success of the pouring skill set over random arrangements (JSON).
    Eval(super::skill_eval::EvalArgs),
}

/// `hoi-bt skill fit`.
#[derive(Debug, clap::Args)]
pub struct FitArgs {
    /// The demonstration: header `t,x,y,z,qw,qx,qy,qz` (extra columns ignored), times in s
    /// increasing, positions in m, unit quaternions w first.
    pub demo: PathBuf,
    /// Where to write the skill (JSON).
    #[arg(long, value_name = "SKILL.json")]
    pub out: PathBuf,
    /// How a new goal changes the forcing term: `none` (movement_primitives' default: only
    /// the attractor moves) or `smooth` (Pastor et al. 2009: the start's pull toward the goal
    /// is cancelled and released as the phase decays, so a goal nearer than the demo's does
    /// not make the path first move away from it).
    #[arg(long, value_enum, default_value_t = FitScaling::None)]
    pub scaling: FitScaling,
}

/// The goal scaling `skill fit` writes into the skill (`hoi_robot::dmp::GoalScaling`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FitScaling {
    /// No scaling (the default formulation).
    None,
    /// Pastor et al.'s smooth goal scaling.
    Smooth,
}

/// `hoi-bt skill rollout`.
#[derive(Debug, clap::Args)]
pub struct RolloutArgs {
    /// The skill file written by `skill fit`.
    pub skill: PathBuf,
    /// Start pose `x;y;z;qw;qx;qy;qz` as trees write it, or comma-separated (m; unit
    /// quaternion). Default: the demonstration's start.
    #[arg(long, value_name = "POSE", value_parser = parse_pose, allow_hyphen_values = true)]
    pub start: Option<[f64; 7]>,
    /// Goal pose `x;y;z;qw;qx;qy;qz` as trees write it, or comma-separated (m; unit
    /// quaternion). Default: the demonstration's goal.
    #[arg(long, value_name = "POSE", value_parser = parse_pose, allow_hyphen_values = true)]
    pub goal: Option<[f64; 7]>,
    /// Duration (s). Default: the demonstration's.
    #[arg(long, value_name = "S", value_parser = parse_seconds, allow_hyphen_values = true)]
    pub duration: Option<f64>,
    /// Time step between rows (s).
    #[arg(long, value_name = "S", default_value_t = 0.001, value_parser = parse_seconds, allow_hyphen_values = true)]
    pub dt: f64,
    /// Where to write the trajectory (CSV, one row per dt from 0 to the duration inclusive).
    #[arg(long, value_name = "TRAJ.csv")]
    pub out: PathBuf,
}

/// Parses a pose `x;y;z;qw;qx;qy;qz` (the trees' form) or `x,y,z,qw,qx,qy,qz`: seven finite
/// numbers, the quaternion of unit norm, one separator throughout.
fn parse_pose(text: &str) -> Result<[f64; 7], String> {
    let separator = match (text.contains(';'), text.contains(',')) {
        (true, true) => {
            return Err(format!(
                "`{text}` mixes `;` and `,`: expected x;y;z;qw;qx;qy;qz (or all commas)"
            ));
        }
        (false, true) => ',',
        _ => ';',
    };
    let fields: Vec<&str> = text.split(separator).map(str::trim).collect();
    if fields.len() != 7 {
        return Err(format!(
            "expected 7 numbers x;y;z;qw;qx;qy;qz (or comma-separated), found {} field{}",
            fields.len(),
            if fields.len() == 1 { "" } else { "s" }
        ));
    }
    let mut values = [0.0; 7];
    for (slot, field) in values.iter_mut().zip(&fields) {
        *slot = field
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("expected a finite number, found `{field}`"))?;
    }
    pose_from_xyz_wxyz(values).map_err(|e| e.to_string())?;
    Ok(values)
}

/// Parses a positive, finite number of seconds.
fn parse_seconds(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(seconds) if seconds > 0.0 && seconds.is_finite() => Ok(seconds),
        _ => Err(format!(
            "expected a finite number of seconds > 0, found `{text}`"
        )),
    }
}

/// Runs `hoi-bt skill`. `Err` is invalid input (exit 2).
pub fn run(args: Args) -> miette::Result<ExitCode> {
    match args.command {
        SkillCommand::Fit(fit) => run_fit(&fit),
        SkillCommand::Rollout(rollout) => run_rollout(&rollout),
        SkillCommand::Eval(eval) => super::skill_eval::run_eval(&eval),
    }
}

fn read_text(path: &Path) -> miette::Result<String> {
    fs::read_to_string(path)
        .into_diagnostic()
        .wrap_err_with(|| format!("cannot read {}", path.display()))
}

fn run_fit(args: &FitArgs) -> miette::Result<ExitCode> {
    let text = read_text(&args.demo)?;
    let demo = Demonstration::from_csv(&text).map_err(|e| match e.line {
        Some(line) => miette!("{}:{line}: {}", args.demo.display(), e.kind),
        None => miette!("{}: {}", args.demo.display(), e.kind),
    })?;
    let params = DmpParams {
        scaling: match args.scaling {
            FitScaling::None => hoi_robot::dmp::GoalScaling::None,
            FitScaling::Smooth => hoi_robot::dmp::GoalScaling::Smooth,
        },
        ..DmpParams::default()
    };
    let dmp = CartesianDmp::fit(&demo, params)
        .map_err(|e| miette!("{}: cannot fit a DMP: {e}", args.demo.display()))?;
    let (position_rmse, orientation_rmse) = reproduction_errors(&dmp, &demo).map_err(|e| {
        miette!(
            "{}: cannot reproduce the fitted DMP: {e}",
            args.demo.display()
        )
    })?;
    let json = dmp
        .to_json()
        .map_err(|e| miette!("cannot serialise the skill: {e}"))?;
    fs::write(&args.out, json + "\n")
        .into_diagnostic()
        .wrap_err_with(|| format!("cannot write {}", args.out.display()))?;
    let summary = serde_json::json!({
        "skill": args.out.display().to_string(),
        "demo": args.demo.display().to_string(),
        "samples": demo.len(),
        "duration_s": dmp.duration(),
        "weights_per_dim": dmp.params().n_weights_per_dim,
        "reproduction_rmse_m": position_rmse,
        "reproduction_orientation_rmse_deg": orientation_rmse.to_degrees(),
    });
    println!("{summary}");
    Ok(ExitCode::SUCCESS)
}

/// Position RMSE (m) and orientation RMSE (rad) of the DMP's reproduction against the
/// demonstration, integrated at the demonstration's own sample times.
fn reproduction_errors(
    dmp: &CartesianDmp,
    demo: &Demonstration,
) -> Result<(f64, f64), hoi_robot::dmp::DmpError> {
    let mut execution = dmp.execute(&dmp.start_pose(), &dmp.goal_pose(), dmp.duration())?;
    let mut position_sq = 0.0;
    let mut angle_sq = 0.0;
    let mut sample = execution.sample();
    for i in 0..demo.len() {
        if i > 0 {
            sample = execution.step(demo.times()[i] - demo.times()[i - 1])?;
        }
        position_sq += (sample.position - demo.positions()[i]).norm_squared();
        angle_sq += rotation_angle_between(&sample.orientation, &demo.orientations()[i]).powi(2);
    }
    let n = demo.len() as f64;
    Ok(((position_sq / n).sqrt(), (angle_sq / n).sqrt()))
}

fn read_skill(path: &Path) -> miette::Result<CartesianDmp> {
    let text = read_text(path)?;
    CartesianDmp::from_json(&text).map_err(|e| match e {
        SkillFileError::Json {
            line,
            column,
            message,
        } => {
            miette!(
                "{}:{line}:{column}: not a skill file: {message}",
                path.display()
            )
        }
        SkillFileError::Invalid(message) => {
            miette!("{}: invalid skill file: {message}", path.display())
        }
    })
}

fn write_row(out: &mut impl Write, s: &CartesianSample) -> std::io::Result<()> {
    let q = s.orientation.quaternion();
    writeln!(
        out,
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
        s.time,
        s.position.x,
        s.position.y,
        s.position.z,
        q.w,
        q.i,
        q.j,
        q.k,
        s.velocity.x,
        s.velocity.y,
        s.velocity.z,
        s.angular_velocity.x,
        s.angular_velocity.y,
        s.angular_velocity.z
    )
}

fn run_rollout(args: &RolloutArgs) -> miette::Result<ExitCode> {
    let dmp = read_skill(&args.skill)?;
    let start = match args.start {
        Some(values) => pose_from_xyz_wxyz(values).map_err(|e| miette!("--start: {e}"))?,
        None => dmp.start_pose(),
    };
    let goal = match args.goal {
        Some(values) => pose_from_xyz_wxyz(values).map_err(|e| miette!("--goal: {e}"))?,
        None => dmp.goal_pose(),
    };
    let duration = args.duration.unwrap_or(dmp.duration());
    let times = rollout_times(duration, args.dt).map_err(|e| miette!("{e}"))?;
    let mut execution = dmp
        .execute(&start, &goal, duration)
        .map_err(|e| miette!("{e}"))?;

    let file = fs::File::create(&args.out)
        .into_diagnostic()
        .wrap_err_with(|| format!("cannot write {}", args.out.display()))?;
    let mut out = BufWriter::new(file);
    let mut last = execution.sample();
    let write_error = |e: std::io::Error| miette!("cannot write {}: {e}", args.out.display());
    writeln!(out, "{TRAJECTORY_HEADER}").map_err(write_error)?;
    write_row(&mut out, &last).map_err(write_error)?;
    for &time in &times[1..] {
        last = execution.advance_to(time).map_err(|e| miette!("{e}"))?;
        write_row(&mut out, &last).map_err(write_error)?;
    }
    out.flush().map_err(write_error)?;

    let summary = serde_json::json!({
        "trajectory": args.out.display().to_string(),
        "skill": args.skill.display().to_string(),
        "rows": times.len(),
        "duration_s": duration,
        "dt_s": args.dt,
        "final_position_error_m": (last.position - goal.translation.vector).norm(),
        "final_orientation_error_deg": rotation_angle_between(&last.orientation, &goal.rotation).to_degrees(),
    });
    println!("{summary}");
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poses_parse_or_say_what_was_expected() {
        let pose = [0.1, -0.2, 0.3, 1.0, 0.0, 0.0, 0.0];
        assert_eq!(parse_pose("0.1, -0.2,0.3,1,0,0,0").unwrap(), pose);
        // The trees' form.
        assert_eq!(parse_pose("0.1;-0.2;0.3;1;0;0;0").unwrap(), pose);
        assert_eq!(parse_pose(" 0.1; -0.2; 0.3; 1; 0; 0; 0 ").unwrap(), pose);
        assert!(
            parse_pose("0.1,0.2,0.3,1,0,0")
                .unwrap_err()
                .contains("expected 7 numbers x;y;z;qw;qx;qy;qz (or comma-separated), found 6")
        );
        assert!(
            parse_pose("0.1;0.2;0.3;1;0;0")
                .unwrap_err()
                .contains("found 6 fields")
        );
        assert!(
            parse_pose("0.1 0.2 0.3 1 0 0 0")
                .unwrap_err()
                .contains("found 1 field")
        );
        assert!(
            parse_pose("0.1;0.2;0.3,1,0,0,0")
                .unwrap_err()
                .contains("mixes")
        );
        assert!(
            parse_pose("0.1,0.2,x,1,0,0,0")
                .unwrap_err()
                .contains("found `x`")
        );
        assert!(
            parse_pose("0.1;0.2;0.3;2;0;0;0")
                .unwrap_err()
                .contains("unit quaternion")
        );
        assert!(parse_pose("0.1,0.2,inf,1,0,0,0").is_err());
    }

    #[test]
    fn seconds_must_be_positive_and_finite() {
        assert_eq!(parse_seconds("0.002").unwrap(), 0.002);
        for bad in ["0", "-1", "nan", "inf", "1s"] {
            assert!(parse_seconds(bad).is_err(), "{bad}");
        }
    }
}

//! `hoi-bt bench sim`: speed of the simulated world, one JSON line
//! `{"arm_rtf":…,"scene_rtf":…,"scene_rtf_idle_arm":…,"pour_s":…,…}`.
//!
//! - `arm_rtf`: simulated seconds per wall second of the bare arm under the impedance controller,
//!   stepping 10 cm back and forth every second (`hoi_sim::bench::arm_rtf`);
//! - `scene_rtf`: the same for one whole default-scenario episode *with the robot's pour*. That
//!   episode needs the serving tree and its skills driving the arm, which the simulator alone does
//!   not have, so it is `null` until the run loop drives the sim;
//! - `scene_rtf_idle_arm`: the default scenario's whole episode (world construction and liquid
//!   settling included) with the arm holding its home pose: humans walking, reaching, grabbing and
//!   waiting, the 400-ball liquid asleep because nobody moves the bottle;
//! - `pour_s`: wall seconds of the 120° pour of 400 balls alone (`hoi_sim::bench::pour_s`), with
//!   its outcome (`poured`, `in_cup`).
//!
//! Progress goes to stderr. The wall clock is read only here and in `hoi_sim::bench`.

use std::process::ExitCode;
use std::time::Instant;

use hoi_sim::SimWorld;
use hoi_sim::scenario::Scenario;
use hoi_sim::world::SimConfig;
use miette::miette;
use serde_json::json;

/// Arguments of `hoi-bt bench sim`.
#[derive(Debug, clap::Args)]
pub struct SimArgs {
    /// Simulated seconds of the bare-arm measurement.
    #[arg(long, default_value_t = 20.0)]
    pub arm_seconds: f64,
    /// Simulated seconds of the idle-arm scenario measurement. Default: the default scenario's
    /// whole episode (`duration_s`, 45 s).
    #[arg(long)]
    pub scene_seconds: Option<f64>,
    /// Seed of the scenario's placements.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Leave the pour out (`pour_s` is then `null`), e.g. for a quick check.
    #[arg(long)]
    pub no_pour: bool,
}

/// Runs the benchmark and prints one JSON line.
pub fn run(args: SimArgs) -> miette::Result<ExitCode> {
    if !(args.arm_seconds.is_finite() && args.arm_seconds > 0.0) {
        return Err(miette!(
            "--arm-seconds must be a positive number of seconds"
        ));
    }
    if args
        .scene_seconds
        .is_some_and(|s| !(s.is_finite() && s > 0.0))
    {
        return Err(miette!(
            "--scene-seconds must be a positive number of seconds"
        ));
    }
    eprintln!(
        "bench sim: bare arm, {} simulated s …",
        args.arm_seconds.ceil()
    );
    let arm = hoi_sim::bench::arm_rtf(args.arm_seconds);

    let scenario =
        Scenario::approach_grab().map_err(|e| miette!("the built-in default scenario: {e}"))?;
    let scene_seconds = args.scene_seconds.unwrap_or(scenario.duration_s);
    eprintln!(
        "bench sim: default scenario `{}` with the arm idle, {scene_seconds} simulated s …",
        scenario.name
    );
    let start = Instant::now();
    let mut world = SimWorld::from_scenario(
        &scenario,
        SimConfig {
            seed: args.seed,
            ..SimConfig::default()
        },
    )
    .map_err(|e| miette!("cannot build the default scenario: {e}"))?;
    world.run_for(scene_seconds);
    let scene_wall = start.elapsed().as_secs_f64();
    let scene_sim = world.time_s();
    let liquid_asleep = world.liquid_asleep();

    let pour = if args.no_pour {
        None
    } else {
        eprintln!("bench sim: 120° pour of 400 balls …");
        let (seconds, outcome) =
            hoi_sim::bench::pour_s().map_err(|e| miette!("the pour failed: {e}"))?;
        Some((seconds, outcome.poured(), outcome.in_cup))
    };

    let line = json!({
        "arm_rtf": arm.rtf(),
        "scene_rtf": null,
        "scene_rtf_idle_arm": if scene_wall > 0.0 { scene_sim / scene_wall } else { f64::MAX },
        "pour_s": pour.map(|p| p.0),
        "arm_sim_s": arm.sim_s,
        "scene_sim_s": scene_sim,
        "scene_liquid_asleep": liquid_asleep,
        "poured": pour.map(|p| p.1),
        "in_cup": pour.map(|p| p.2),
    });
    println!("{line}");
    Ok(ExitCode::SUCCESS)
}

//! `hoi-bt bench sim`: speed of the simulated world, one JSON line
//! `{"arm_rtf":…,"scene_rtf":…,"scene_rtf_idle_arm":…,"pour_s":…,…}`.
//!
//! - `arm_rtf`: simulated seconds per wall second of the bare arm under the impedance controller,
//!   stepping 10 cm back and forth every second (`hoi_sim::bench::arm_rtf`);
//! - `scene_rtf`: the same for one whole default-scenario episode *with the robot's pour*:
//!   `hoi-bt run trees/pour.xml --headless` (the serving tree and its skills driving the arm, the
//!   oracle's perception, 400 balls asleep — frozen in their container's frame — until the
//!   bottle tilts past 30°, and again once at rest in an upright container), simulated over
//!   wall seconds of the whole run (world construction included); `--no-episode` leaves it out;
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
    /// Leave the served episode out (`scene_rtf` is then `null`).
    #[arg(long)]
    pub no_episode: bool,
    /// The serving tree of the `scene_rtf` episode.
    #[arg(long, default_value = "trees/pour.xml")]
    pub tree: std::path::PathBuf,
}

/// `hoi-bt run`'s arguments for the served episode of `scene_rtf`.
#[derive(Debug, clap::Parser)]
struct EpisodeCli {
    #[command(flatten)]
    run: super::run::Args,
}

/// `scene_rtf`: one served default-scenario episode, `(simulated s, wall s, summary)`.
fn served_episode(
    tree: &std::path::Path,
    seed: u64,
    app: &crate::app::App,
) -> miette::Result<(f64, f64, serde_json::Value)> {
    use clap::Parser;
    let seed = seed.to_string();
    let cli = EpisodeCli::try_parse_from([
        std::ffi::OsStr::new("run"),
        tree.as_os_str(),
        "--headless".as_ref(),
        "--summary-stderr".as_ref(),
        "--perception".as_ref(),
        "sim-oracle".as_ref(),
        "--seed".as_ref(),
        seed.as_ref(),
    ])
    .map_err(|e| miette!("{e}"))?;
    let start = Instant::now();
    let outcome = super::run::execute(cli.run, app)?;
    let wall = start.elapsed().as_secs_f64();
    if outcome.exit_code == 2 {
        return Err(miette!("`{}` is not a valid tree", tree.display()));
    }
    // The whole run's simulated time: the tree's end and the settling after the halt.
    let sim = outcome.summary["sim_s"].as_f64().unwrap_or(0.0)
        + outcome.summary["settle_s"].as_f64().unwrap_or(0.0);
    Ok((sim, wall, outcome.summary))
}

/// Runs the benchmark and prints one JSON line.
pub fn run(args: SimArgs, app: &crate::app::App) -> miette::Result<ExitCode> {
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

    let episode = if args.no_episode {
        None
    } else {
        eprintln!(
            "bench sim: served episode `{}` on the default scenario …",
            args.tree.display()
        );
        Some(served_episode(&args.tree, args.seed, app)?)
    };

    let line = json!({
        "arm_rtf": arm.rtf(),
        "scene_rtf": episode.as_ref().map(|(sim, wall, _)| if *wall > 0.0 { sim / wall } else { f64::MAX }),
        "episode_sim_s": episode.as_ref().map(|e| e.0),
        "episode_wall_s": episode.as_ref().map(|e| e.1),
        "episode_end": episode.as_ref().map(|e| e.2["end"].clone()),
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

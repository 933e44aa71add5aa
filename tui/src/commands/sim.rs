//! `hoi-bt sim --scenario FILE --seconds S [--seed N] [--fps F] --record FILE`: runs a scenario
//! in the simulated world — the arm idle at home under the impedance controller, the humans
//! following their scripts, the robot's camera looking over the table — and writes one JSON line
//! per camera frame: the frame's observation (boxes, track ids, classes, appearance ids, pose
//! features) and its ground-truth HOI labels (`hoi_sim::labels::FrameRecord`). Prints a one-line
//! JSON summary: the scenario, the seed, the objects' placements, the frames and labels written,
//! and every activity interval of the humans and the robot.
//!
//! SIGINT or SIGTERM stops the recording at the next frame: the frames written so far are
//! flushed (complete lines only), the summary says `"partial": true` and `"stopped_by"`, and the
//! exit status is 130 or 143.
//!
//! A scenario file that cannot be read or used is invalid input: the first line of the message
//! is `file:line:column: message` (serde_yaml's position) and the exit status is 2.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use hoi_episode::run_loop::StopSignal;
use hoi_sim::SimWorld;
use hoi_sim::camera::PinholeCamera;
use hoi_sim::labels::FrameRecord;
use hoi_sim::scenario::{DEFAULT_SCENARIO_PATH, Scenario, ScenarioError};
use hoi_sim::world::{SIM_DT, SimConfig, human_track_id};
use miette::miette;
use serde_json::json;

use crate::signals::{SecondSignal, StopSignals};

/// Arguments of `hoi-bt sim`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The scenario (YAML: layout and human scripts). Default: `scenarios/approach-grab.yaml`,
    /// or its built-in copy when that file is not in the current directory.
    #[arg(long, value_name = "FILE")]
    pub scenario: Option<PathBuf>,
    /// Simulated seconds to run. Default: the scenario's `duration_s`.
    #[arg(long, value_name = "S")]
    pub seconds: Option<f64>,
    /// Seed of the per-trial placements; equal seeds give byte-identical records.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub seed: u64,
    /// Camera frames per simulated second (the first frame is at t = 0).
    #[arg(long, value_name = "F", default_value_t = 10.0)]
    pub fps: f64,
    /// Where to write the frames (JSON lines); `-` for stdout, the summary then goes to stderr.
    #[arg(long, value_name = "FILE")]
    pub record: PathBuf,
}

/// A scenario that cannot be used, with where the problem is.
#[derive(Debug)]
struct BadScenario {
    /// `file:line:column: message` (or `file: message` when there is no position).
    header: String,
    /// miette's snippet with the position labelled, when there is one.
    report: Option<miette::Report>,
}

/// Runs `hoi-bt sim`.
pub fn run(args: Args) -> miette::Result<ExitCode> {
    let seconds_ok = args.seconds.is_none_or(|s| s.is_finite() && s >= 0.0);
    if !seconds_ok {
        return Err(miette!(
            "--seconds must be a non-negative number of seconds"
        ));
    }
    if !(args.fps.is_finite() && args.fps > 0.0 && args.fps <= 1.0 / SIM_DT) {
        return Err(miette!(
            "--fps must be a positive number of frames per second, at most {}",
            1.0 / SIM_DT
        ));
    }
    let (scenario, source) = match load(args.scenario.as_deref()) {
        Ok(loaded) => loaded,
        Err(bad) => {
            eprintln!("{}", bad.header);
            if let Some(report) = bad.report {
                eprintln!("{report:?}");
            }
            return Ok(ExitCode::from(2));
        }
    };
    let seconds = args.seconds.unwrap_or(scenario.duration_s);
    let mut world = SimWorld::from_scenario(
        &scenario,
        SimConfig {
            seed: args.seed,
            ..SimConfig::default()
        },
    )
    .map_err(|e| miette!("{source}: cannot build the scene: {e}"))?;
    let objects: Vec<serde_json::Value> = scenario
        .objects
        .iter()
        .enumerate()
        .filter_map(|(i, o)| {
            let pose = world.object_pose(&o.name)?;
            Some(json!({
                "name": o.name,
                "track_id": i + 1,
                "x": pose.position.x,
                "y": pose.position.y,
                "z": pose.position.z,
            }))
        })
        .collect();

    let to_stdout = args.record.as_os_str() == "-";
    let mut out: Box<dyn Write> = if to_stdout {
        Box::new(BufWriter::new(std::io::stdout().lock()))
    } else {
        let file = File::create(&args.record)
            .map_err(|e| miette!("cannot create `{}`: {e}", args.record.display()))?;
        Box::new(BufWriter::new(file))
    };
    let write_error = |e: std::io::Error| miette!("cannot write `{}`: {e}", args.record.display());
    // A stop signal ends the recording at the next frame, with what was written flushed.
    let signals = StopSignals::listen(SecondSignal::Hurry)
        .map_err(|e| miette!("cannot listen for SIGINT/SIGTERM: {e}"))?;

    let recorded = record_frames(&mut world, seconds, args.fps, &mut out).map_err(|e| match e {
        RecordError::Encode(frame, e) => miette!("cannot encode frame {frame}: {e}"),
        RecordError::Write(e) => write_error(e),
    })?;
    let (frames, labels, interactions) = (recorded.frames, recorded.labels, recorded.interactions);
    out.flush().map_err(write_error)?;
    drop(out);
    drop(signals);

    let (humans, robot) = world.activity_intervals();
    let humans: Vec<serde_json::Value> = humans
        .into_iter()
        .map(|(id, intervals)| {
            json!({ "id": id, "track_id": human_track_id(id), "intervals": intervals })
        })
        .collect();
    let label_counts: serde_json::Map<String, serde_json::Value> = interactions
        .into_iter()
        .map(|(i, n)| (i, json!(n)))
        .collect();
    let summary = json!({
        "scenario": scenario.name,
        "file": source,
        "seed": args.seed,
        "seconds": world.time_s(),
        "fps": args.fps,
        "frames": frames,
        "labels": labels,
        "label_counts": label_counts,
        "record": args.record.display().to_string(),
        "objects": objects,
        "humans": humans,
        "robot": { "intervals": robot },
        "partial": recorded.stopped.is_some(),
        "stopped_by": recorded.stopped.map(StopSignal::name),
    });
    if to_stdout {
        eprintln!("{summary}");
    } else {
        println!("{summary}");
    }
    if let Some(signal) = recorded.stopped {
        crate::signals::eprint_stopped(
            signal,
            &format!("{frames} frames recorded (a partial record)"),
        );
        return Ok(ExitCode::from(signal.exit_code()));
    }
    Ok(ExitCode::SUCCESS)
}

/// What [`record_frames`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Recorded {
    /// Frames written.
    pub frames: u64,
    /// Labels written, over all frames.
    pub labels: usize,
    /// Labels per predicate, in order of first appearance.
    pub interactions: Vec<(String, usize)>,
    /// The stop signal that ended the recording early (`None`: it ran for all its seconds).
    pub stopped: Option<StopSignal>,
}

/// Why [`record_frames`] stopped.
#[derive(Debug)]
pub enum RecordError {
    /// A frame (by number) could not be encoded as JSON.
    Encode(u64, serde_json::Error),
    /// The output could not be written.
    Write(std::io::Error),
}

/// Runs `world` for `seconds` simulated seconds with the robot's default camera and writes one
/// JSON line ([`FrameRecord`]) per camera frame, `fps` frames per second, the first at the
/// world's current tick when it falls on a frame. `hoi-bt sim --record` and the data generator
/// of `hoi-bt train --generate` both record through this. A stop signal
/// ([`crate::signals::received`]) ends it after the frame being written.
pub fn record_frames(
    world: &mut SimWorld,
    seconds: f64,
    fps: f64,
    out: &mut dyn Write,
) -> Result<Recorded, RecordError> {
    let camera = PinholeCamera::default_view();
    let total_ticks = (seconds / SIM_DT).round() as u64;
    let ticks_per_frame = ((1.0 / fps) / SIM_DT).round().max(1.0) as u64;
    let mut frames = 0u64;
    let mut labels = 0usize;
    let mut interactions: Vec<(String, usize)> = Vec::new();
    let mut stopped = None;
    loop {
        if world.tick() % ticks_per_frame == 0 {
            let record = FrameRecord {
                frame: frames,
                observation: world.observe(&camera),
                labels: world.labels(),
            };
            labels += record.labels.len();
            for l in &record.labels {
                match interactions.iter_mut().find(|(i, _)| *i == l.interaction) {
                    Some((_, n)) => *n += 1,
                    None => interactions.push((l.interaction.clone(), 1)),
                }
            }
            let line = record
                .to_json_line()
                .map_err(|e| RecordError::Encode(frames, e))?;
            writeln!(out, "{line}").map_err(RecordError::Write)?;
            frames += 1;
            stopped = crate::signals::received();
            if stopped.is_some() {
                break;
            }
        }
        if world.tick() >= total_ticks {
            break;
        }
        world.step();
    }
    Ok(Recorded {
        frames,
        labels,
        interactions,
        stopped,
    })
}

/// Reads and checks the scenario; returns it and the name of where it came from.
fn load(path: Option<&Path>) -> Result<(Scenario, String), BadScenario> {
    let (text, source) = match path {
        Some(p) => (read(p)?, p.display().to_string()),
        None => {
            let default = Path::new(DEFAULT_SCENARIO_PATH);
            if default.is_file() {
                (read(default)?, DEFAULT_SCENARIO_PATH.to_owned())
            } else {
                let builtin = hoi_sim::scenario::BUILTIN_SCENARIOS[0].1.to_owned();
                (builtin, "built-in approach-grab".to_owned())
            }
        }
    };
    let scenario = Scenario::from_yaml(&text).map_err(|e| bad(&source, &text, &e))?;
    Ok((scenario, source))
}

fn read(path: &Path) -> Result<String, BadScenario> {
    std::fs::read_to_string(path).map_err(|e| BadScenario {
        header: format!("{}: cannot read the scenario: {e}", path.display()),
        report: None,
    })
}

/// The message for a scenario error: `file:line:column: invalid scenario: …` first, then
/// miette's snippet with what was expected and a suggestion.
fn bad(source: &str, text: &str, error: &ScenarioError) -> BadScenario {
    BadScenario {
        header: crate::commands::scenario::header(source, error),
        report: Some(crate::commands::scenario::report(source, text, error)),
    }
}

//! `hoi-bt sim --scenario FILE --seconds S [--seed N] [--fps F] --record FILE`: runs a scenario
//! in the simulated world — the arm idle at home under the impedance controller, the humans
//! following their scripts, the robot's camera looking over the table — and writes one JSON line
//! per camera frame: the frame's observation (boxes, track ids, classes, appearance ids, pose
//! features) and its ground-truth HOI labels (`hoi_sim::labels::FrameRecord`). Prints a one-line
//! JSON summary: the scenario, the seed, the objects' placements, the frames and labels written,
//! and every activity interval of the humans and the robot.
//!
//! A scenario file that cannot be read or used is invalid input: the first line of the message
//! is `file:line:column: message` (serde_yaml's position) and the exit status is 2.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use hoi_sim::SimWorld;
use hoi_sim::camera::PinholeCamera;
use hoi_sim::labels::FrameRecord;
use hoi_sim::scenario::{DEFAULT_SCENARIO_PATH, Scenario, ScenarioError};
use hoi_sim::world::{SIM_DT, SimConfig, human_track_id};
use miette::miette;
use serde_json::json;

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

    let recorded = record_frames(&mut world, seconds, args.fps, &mut out).map_err(|e| match e {
        RecordError::Encode(frame, e) => miette!("cannot encode frame {frame}: {e}"),
        RecordError::Write(e) => write_error(e),
    })?;
    let (frames, labels, interactions) = (recorded.frames, recorded.labels, recorded.interactions);
    out.flush().map_err(write_error)?;
    drop(out);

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
    });
    if to_stdout {
        eprintln!("{summary}");
    } else {
        println!("{summary}");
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
/// of `hoi-bt train --generate` both record through this.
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
    if let Some(field) = first_non_finite(&scenario) {
        return Err(BadScenario {
            header: format!("{source}: invalid scenario: `{field}` is not a finite number"),
            report: None,
        });
    }
    if let Some((message, key, nth)) = off_the_floor(&scenario) {
        let offset = values_of_key(&text, key).get(nth).copied();
        let at = offset.map_or(String::new(), |o| {
            let (line, column) = line_column(&text, o);
            format!(":{line}:{column}")
        });
        return Err(BadScenario {
            header: format!("{source}{at}: invalid scenario: {message}"),
            report: None,
        });
    }
    Ok((scenario, source))
}

fn read(path: &Path) -> Result<String, BadScenario> {
    std::fs::read_to_string(path).map_err(|e| BadScenario {
        header: format!("{}: cannot read the scenario: {e}", path.display()),
        report: None,
    })
}

/// The message for a scenario error: `file:line:column:` first when serde_yaml knows where.
fn bad(source: &str, text: &str, error: &ScenarioError) -> BadScenario {
    let (message, offset) = match error {
        ScenarioError::Parse(e) => match e.location() {
            Some(location) => {
                // serde_yaml ends its message with the position it already gave us.
                let message = e.to_string();
                let suffix = format!(" at line {} column {}", location.line(), location.column());
                let message = message.strip_suffix(&suffix).unwrap_or(&message).to_owned();
                (message, location.index())
            }
            None => (e.to_string(), usize::MAX),
        },
        ScenarioError::Invalid(message) => (
            message.clone(),
            locate_invalid(text, message).unwrap_or(usize::MAX),
        ),
    };
    if offset > text.len() {
        return BadScenario {
            header: format!("{source}: invalid scenario: {message}"),
            report: None,
        };
    }
    let (line, column) = line_column(text, offset);
    let header = format!("{source}:{line}:{column}: invalid scenario: {message}");
    let diagnostic = miette::MietteDiagnostic::new(format!("invalid scenario: {message}"))
        .with_label(miette::LabeledSpan::at_offset(offset, "here"));
    let report = miette::Report::new(diagnostic)
        .with_source_code(miette::NamedSource::new(source, text.to_owned()));
    BadScenario {
        header,
        report: Some(report),
    }
}

/// Half extent of the simulated floor (m): objects and humans start on it.
const FLOOR_HALF_EXTENT_M: f64 = 5.0;

/// An object placement or human start off the floor, or a negative jitter: the message, the key
/// it is written under and which occurrence of that key.
fn off_the_floor(scenario: &Scenario) -> Option<(String, &'static str, usize)> {
    let on_floor = |p: [f64; 2]| p.iter().all(|v| v.abs() <= FLOOR_HALF_EXTENT_M);
    for (i, o) in scenario.objects.iter().enumerate() {
        let reach = [
            o.at[0].abs() + o.jitter[0].abs(),
            o.at[1].abs() + o.jitter[1].abs(),
        ];
        if !on_floor(reach) {
            return Some((
                format!(
                    "object `{}` may be placed off the floor (|x|, |y| ≤ {FLOOR_HALF_EXTENT_M} m)",
                    o.name
                ),
                "at",
                i,
            ));
        }
        if o.jitter.iter().any(|j| *j < 0.0) {
            return Some((
                format!("object `{}` has a negative jitter", o.name),
                "jitter",
                scenario.objects[..i]
                    .iter()
                    .filter(|p| p.jitter != [0.0, 0.0])
                    .count(),
            ));
        }
    }
    for (i, h) in scenario.humans.iter().enumerate() {
        if !on_floor(h.start) {
            return Some((
                format!(
                    "human {} starts off the floor (|x|, |y| ≤ {FLOOR_HALF_EXTENT_M} m)",
                    h.id
                ),
                "start",
                i,
            ));
        }
    }
    None
}

/// 1-based line and column (in characters) of a byte offset.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

/// Where in the text a consistency error of [`Scenario::from_yaml`] is, found from its message
/// (serde gives no positions once the YAML has parsed): the value that is wrong.
fn locate_invalid(text: &str, message: &str) -> Option<usize> {
    let quoted = message.split('`').nth(1);
    if message.contains("refers to unknown object") {
        return values_of(text, "object", quoted?).first().copied();
    }
    if message.contains("is placed twice") {
        // The second object of that name (`name:` keys of the objects are indented).
        return values_of(text, "name", quoted?)
            .into_iter()
            .filter(|&o| {
                let line_start = text[..o].rfind('\n').map_or(0, |i| i + 1);
                text[line_start..].starts_with([' ', '\t', '-'])
            })
            .nth(1);
    }
    if let Some(rest) = message.strip_prefix("human id ") {
        let id = rest.split(' ').next()?;
        return values_of(text, "id", id).get(1).copied();
    }
    if message.starts_with("duration_s") {
        return values_of_key(text, "duration_s").first().copied();
    }
    None
}

/// Byte offsets of the values of every `key:` in the text.
fn values_of_key(text: &str, key: &str) -> Vec<usize> {
    let pattern = format!("{key}:");
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(i) = text[from..].find(&pattern) {
        let at = from + i;
        from = at + pattern.len();
        let before = text[..at].chars().next_back();
        if before.is_some_and(|c| !(c.is_whitespace() || c == '{' || c == ',' || c == '-')) {
            continue;
        }
        let value = from + (text[from..].len() - text[from..].trim_start_matches(' ').len());
        out.push(value);
    }
    out
}

/// Byte offsets of the values of `key:` that are `value` (plain or quoted).
fn values_of(text: &str, key: &str, value: &str) -> Vec<usize> {
    values_of_key(text, key)
        .into_iter()
        .filter(|&o| {
            let v = text[o..].trim_start_matches(['"', '\'']);
            v.strip_prefix(value).is_some_and(|rest| {
                rest.chars()
                    .next()
                    .is_none_or(|c| c.is_whitespace() || matches!(c, '"' | '\'' | ',' | '}' | ']'))
            })
        })
        .collect()
}

/// The first number of the scenario that is NaN or infinite (YAML's `.nan`, `.inf`), by its
/// path, e.g. `humans[0].script[1].wait.seconds`.
fn first_non_finite(scenario: &Scenario) -> Option<String> {
    fn walk(value: &serde_yaml::Value, path: &str) -> Option<String> {
        match value {
            serde_yaml::Value::Number(n) => n
                .as_f64()
                .filter(|x| !x.is_finite())
                .map(|_| path.to_owned()),
            serde_yaml::Value::Sequence(items) => items
                .iter()
                .enumerate()
                .find_map(|(i, v)| walk(v, &format!("{path}[{i}]"))),
            serde_yaml::Value::Mapping(map) => map.iter().find_map(|(k, v)| {
                let key = k.as_str().map_or_else(|| format!("{k:?}"), str::to_owned);
                let child = if path.is_empty() {
                    key
                } else {
                    format!("{path}.{key}")
                };
                walk(v, &child)
            }),
            serde_yaml::Value::Tagged(t) => walk(&t.value, path),
            _ => None,
        }
    }
    // A scenario that cannot be turned back into YAML has nothing left to check.
    let value = serde_yaml::to_value(scenario).ok()?;
    walk(&value, "")
}

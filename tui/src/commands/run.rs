//! `hoi-bt run TREE`: tick a tree on the simulated clock until it finishes or a limit is hit
//! (`--headless`), or open the terminal inspector over it. `--watch` hot-reloads the tree when
//! it or one of its includes is saved.
//!
//! A tree that uses a node needing a resource (the robot, perception: `DmpSkill`,
//! `ImpedanceMove`, `Gripper`, `HoiCondition`, or a plugin's), or any run given `--scenario`,
//! runs over the simulated world ([`crate::episode`]): the scenario (default
//! `scenarios/approach-grab.yaml`, or its built-in copy), stepped at 1 kHz between ticks, with
//! the perception source of `--perception` at `--perception-hz` (default: `sim-model` over
//! `models/hoi4abot-sim.safetensors` when that file is present, else `sim-oracle`, with a line
//! on stderr saying so; an `App`'s own source replaces the default). A tree
//! of built-in nodes only runs on the bare clock, as before. The run ends at the tree's end,
//! a limit, or after the scenario's `duration_s` when no `--seconds`/`--ticks` is given; the
//! summary then says the serving time, the pour's result and the particles in the cups
//! (`--summary-json FILE` writes them as one JSON object).

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::time::{Duration, Instant};

use bt_engine::{SimClock, Speed, TraceWriter, Tree, Value};
use hoi_sim::scenario::{DEFAULT_SCENARIO_PATH, Scenario};
use serde_json::json;

use crate::app::App;
use crate::diagnostics::eprint_diagnostics;
use crate::episode::{
    Episode, EpisodeConfig, EpisodeError, EpisodeReport, PerceptionSpec, with_liquid,
};
use crate::run_loop::{End, RunConfig, RunLoop};

/// Arguments of `hoi-bt run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The tree file.
    pub file: PathBuf,
    /// Run without the terminal inspector.
    #[arg(long)]
    pub headless: bool,
    /// Stop after this many ticks (exit 0).
    #[arg(long)]
    pub ticks: Option<u64>,
    /// Stop after this much simulated time, in seconds (exit 0).
    #[arg(long)]
    pub seconds: Option<f64>,
    /// Simulated milliseconds between ticks.
    #[arg(long, default_value_t = 20.0)]
    pub tick_ms: f64,
    /// Simulated seconds per wall second, or `max`; the default is `max` headless, `1.0` in
    /// the inspector and with `--watch`.
    #[arg(long)]
    pub speed: Option<Speed>,
    /// A root blackboard entry, `KEY=VALUE`; values parse as JSON when they can, else as strings.
    #[arg(long = "bb", value_name = "KEY=VALUE")]
    pub bb: Vec<String>,
    /// Write the JSON-lines trace to this file, or `-` for stdout (the summary then goes to stderr).
    #[arg(long)]
    pub trace: Option<PathBuf>,
    /// Print the end-of-run summary on stderr, keeping stdout for machine-readable output.
    #[arg(long)]
    pub summary_stderr: bool,
    /// Run this tree instead of `main_tree_to_execute`.
    #[arg(long)]
    pub main_tree: Option<String>,
    /// Hot-reload: re-load the tree when it or an include is saved (always on in the inspector).
    #[arg(long)]
    pub watch: bool,
    /// The inspector's log file (it owns the terminal meanwhile); default
    /// `hoi-bt-inspector.log` in the system's temporary directory.
    #[arg(long, value_name = "FILE")]
    pub log: Option<PathBuf>,
    /// The simulated scene (YAML). Default for trees using robot or perception nodes:
    /// `scenarios/approach-grab.yaml`, or its built-in copy when that file is not here.
    #[arg(long, value_name = "FILE")]
    pub scenario: Option<PathBuf>,
    /// Seed of the scene's placements, the oracle's noise and the pose noise.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub seed: u64,
    /// The perception source: `sim-model[:WEIGHTS]` (the HOI4ABOT model on the simulated
    /// camera; default weights models/hoi4abot-sim.safetensors), `sim-oracle`, `stream:ADDR`
    /// (tcp:HOST:PORT, HOST:PORT, unix:PATH, stdin; docs/perception-stream.md) or
    /// `replay:FILE`. Default: `sim-model` when models/hoi4abot-sim.safetensors is present,
    /// else `sim-oracle`.
    #[arg(long, value_name = "SOURCE")]
    pub perception: Option<PerceptionSpec>,
    /// Perception steps per simulated second.
    #[arg(long, value_name = "HZ", default_value_t = 10.0)]
    pub perception_hz: f64,
    /// `scene` trace events per simulated second.
    #[arg(long, value_name = "HZ", default_value_t = 10.0)]
    pub scene_hz: f64,
    /// Liquid balls in the bottle instead of the scenario's (fewer for quick runs; the
    /// humans' `wait_until_filled` counts scale with it).
    #[arg(long, value_name = "N")]
    pub particles: Option<usize>,
    /// The oracle's latency in seconds (default 0.1).
    #[arg(long, value_name = "S")]
    pub oracle_latency: Option<f64>,
    /// The `sim-model`'s latency in seconds: a camera frame's predictions are published this
    /// long after it, on the simulated clock (default 0.1).
    #[arg(long, value_name = "S")]
    pub model_latency: Option<f64>,
    /// Directory of the skills.
    #[arg(long, value_name = "DIR", default_value = "skills")]
    pub skills: PathBuf,
    /// Write the run's summary as one JSON object to this file.
    #[arg(long, value_name = "FILE")]
    pub summary_json: Option<PathBuf>,
}

/// What a run gave: its exit status and, over the simulated world, the episode's report.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    /// The exit status (0, 1 or 2).
    pub exit_code: u8,
    /// Why the run ended (`None` for invalid input).
    pub end: Option<End>,
    /// The summary as JSON (`--summary-json`'s content).
    pub summary: serde_json::Value,
    /// The episode's report, when the run was over the simulated world.
    pub episode: Option<EpisodeReport>,
}

impl RunOutcome {
    fn invalid() -> Self {
        RunOutcome {
            exit_code: 2,
            end: None,
            summary: serde_json::Value::Null,
            episode: None,
        }
    }
}

/// Reads the scenario of `--scenario` (or the default); `Err` is the message for stderr.
fn load_scenario(path: Option<&Path>) -> Result<(Scenario, String), String> {
    let (text, source) = match path {
        Some(p) => (
            std::fs::read_to_string(p)
                .map_err(|e| format!("{}: cannot read the scenario: {e}", p.display()))?,
            p.display().to_string(),
        ),
        None if Path::new(DEFAULT_SCENARIO_PATH).is_file() => (
            std::fs::read_to_string(DEFAULT_SCENARIO_PATH)
                .map_err(|e| format!("{DEFAULT_SCENARIO_PATH}: cannot read the scenario: {e}"))?,
            DEFAULT_SCENARIO_PATH.to_owned(),
        ),
        None => (
            hoi_sim::scenario::BUILTIN_SCENARIOS[0].1.to_owned(),
            "built-in approach-grab".to_owned(),
        ),
    };
    let scenario = Scenario::from_yaml(&text).map_err(|e| format!("{source}: {e}"))?;
    Ok((scenario, source))
}

fn parse_bb(item: &str) -> miette::Result<(String, Value)> {
    match item.split_once('=') {
        Some((k, v)) if !k.trim().is_empty() => Ok((k.trim().to_string(), Value::from_cli(v))),
        _ => Err(miette::miette!(
            help = "write --bb threshold=0.5 or --bb name='\"text\"'",
            "`--bb {item}` is not KEY=VALUE"
        )),
    }
}

/// Runs the tree, headless or in the inspector, and prints a summary. Exit 0 on SUCCESS, a
/// limit or quit, 1 on FAILURE or a node error, 2 on invalid input.
pub fn run(args: Args, app: &App) -> miette::Result<ExitCode> {
    execute(args, app).map(|o| ExitCode::from(o.exit_code))
}

/// [`run`], returning the outcome instead of an exit code (the integration tests use it).
pub fn execute(args: Args, app: &App) -> miette::Result<RunOutcome> {
    if !(args.tick_ms.is_finite() && args.tick_ms > 0.0) {
        return Err(miette::miette!(
            "--tick-ms must be a positive number of milliseconds"
        ));
    }
    if let Some(s) = args.seconds {
        if !(s.is_finite() && s >= 0.0) {
            return Err(miette::miette!("--seconds must be a non-negative number"));
        }
    }
    for (flag, value) in [
        ("--oracle-latency", args.oracle_latency),
        ("--model-latency", args.model_latency),
    ] {
        if value.is_some_and(|l| !(l.is_finite() && l >= 0.0)) {
            return Err(miette::miette!(
                "{flag} must be a non-negative number of seconds"
            ));
        }
    }
    let entries = args
        .bb
        .iter()
        .map(|b| parse_bb(b))
        .collect::<miette::Result<Vec<_>>>()?;
    let registry = app.registry().map_err(|e| miette::miette!("{e}"))?;
    let set = match bt_engine::format::load_file(&args.file) {
        Ok(s) => s,
        Err(d) => {
            eprint_diagnostics(&d);
            return Ok(RunOutcome::invalid());
        }
    };
    let needs_world = args.scenario.is_some()
        || set.all_trees().any(|(_, t)| {
            let mut stack = vec![&t.root];
            while let Some(n) = stack.pop() {
                if registry
                    .get(&n.type_name)
                    .is_some_and(|m| !m.resources.is_empty())
                {
                    return true;
                }
                stack.extend(n.children.iter());
            }
            false
        });
    let mut episode = None;
    let mut scenario_duration = None;
    if needs_world {
        let (scenario, source) = match load_scenario(args.scenario.as_deref()) {
            Ok(s) => s,
            Err(message) => {
                eprintln!("{message}");
                return Ok(RunOutcome::invalid());
            }
        };
        let scenario = match args.particles {
            Some(n) => with_liquid(scenario, n),
            None => scenario,
        };
        scenario_duration = Some(scenario.duration_s);
        let mut config = EpisodeConfig::new(scenario);
        config.seed = args.seed;
        config.perception = match &args.perception {
            Some(p) => p.clone(),
            // The `App`'s own source replaces the default (App::customize_episode).
            None if app.has_perception() => PerceptionSpec::SimOracle,
            None => {
                let (spec, line) = PerceptionSpec::default_source();
                eprintln!("hoi-bt: {line}");
                spec
            }
        };
        config.perception_hz = args.perception_hz;
        config.scene_hz = args.scene_hz;
        config.skills = args.skills.clone();
        if let Some(l) = args.oracle_latency {
            config.oracle.latency_s = l;
        }
        if let Some(l) = args.model_latency {
            config.model_latency_s = l;
        }
        let e = Episode::new(&config).map_err(|e| match e {
            EpisodeError::Weights { path, source } => miette::miette!(
                help = "train weights with `hoi-bt train`, give another file with \
                        --perception sim-model:FILE, or run with --perception sim-oracle",
                "{}: cannot load the sim-model weights: {source}",
                path.display()
            ),
            e => miette::miette!("{source}: {e}"),
        })?;
        // The `App`'s perception source and robot driver, when it has them.
        let e = app
            .customize_episode(e, &config)
            .map_err(|e| miette::miette!("{e}"))?;
        episode = Some((e, config));
    }
    let clock = SimClock::new();
    let mut builder = Tree::builder(registry).clock(Arc::new(clock.clone()));
    if let Some((e, config)) = &episode {
        builder = builder.resources(e.resources(&config.skills));
    }
    if let Some(m) = &args.main_tree {
        builder = builder.main_tree(m);
    }
    for (k, v) in entries {
        builder = builder.entry(&k, v);
    }
    let mut tree = match builder.build(set) {
        Ok(t) => t,
        Err(d) => {
            eprint_diagnostics(&d);
            return Ok(RunOutcome::invalid());
        }
    };
    let trace_to_stdout = args.trace.as_deref() == Some(std::path::Path::new("-"));
    if trace_to_stdout && !args.headless {
        return Err(miette::miette!(
            help = "write the trace to a file, or add --headless",
            "`--trace -` needs --headless: the inspector owns the terminal"
        ));
    }
    match &args.trace {
        Some(_) if trace_to_stdout => {
            tree.add_sink(Box::new(TraceWriter::new(
                BufWriter::new(std::io::stdout()),
            )));
        }
        Some(p) => {
            let f = std::fs::File::create(p).map_err(|e| {
                miette::miette!("cannot create the trace file `{}`: {e}", p.display())
            })?;
            tree.add_sink(Box::new(TraceWriter::new(BufWriter::new(f))));
        }
        None => {}
    }
    let paced = args.watch || !args.headless;
    let max_time = args.seconds.or(if args.ticks.is_none() {
        scenario_duration
    } else {
        None
    });
    let config = RunConfig {
        tick: Duration::from_secs_f64(args.tick_ms / 1000.0),
        speed: args.speed.unwrap_or(if paced {
            Speed::Factor(1.0)
        } else {
            Speed::Max
        }),
        max_ticks: args.ticks,
        max_time: max_time.map(Duration::from_secs_f64),
        start_paused: false,
        stay_after_finish: !args.headless,
    };
    let mut run_loop = RunLoop::new(tree, clock, config)
        .with_reload(args.file.clone(), args.watch || !args.headless)
        .map_err(|e| miette::miette!("{e}"))?;
    if let Some((e, _)) = episode {
        run_loop = run_loop.with_world(Box::new(e));
    }

    let wall = Instant::now();
    let (end, mut run_loop) = if args.headless {
        let mut run_loop = run_loop;
        let end = run_loop.run(&mut |_, _| {});
        (end, run_loop)
    } else {
        let log = args
            .log
            .clone()
            .unwrap_or_else(|| std::env::temp_dir().join("hoi-bt-inspector.log"));
        crate::inspector::run(run_loop, &log).map_err(|e| miette::miette!("{e}"))?
    };
    let wall_s = wall.elapsed().as_secs_f64();
    let report = run_loop
        .take_world()
        .and_then(|w| w.into_any().downcast::<Episode>().ok())
        .map(|e| e.report());
    let tree = run_loop.tree_mut();
    let errors = tree.finish_sinks();
    let ticks = tree.tick_number();
    let sim = run_loop.clock().now_duration().as_secs_f64();
    let mut lines = vec![format!(
        "hoi-bt: tree `{}` {} after {ticks} ticks ({sim:.3} s simulated)",
        run_loop.tree().main_tree(),
        end.describe()
    )];
    if let Some(r) = &report {
        lines.extend(episode_lines(r));
    }
    let summary_text = lines.join("\n");
    if trace_to_stdout || args.summary_stderr {
        eprintln!("{summary_text}");
    } else {
        println!("{summary_text}");
        let _ = std::io::stdout().flush();
    }
    for e in errors {
        eprintln!("hoi-bt: {e}");
    }
    let summary = json!({
        "tree": run_loop.tree().main_tree(),
        "end": end.describe(),
        "exit_code": end.exit_code(),
        "ticks": ticks,
        "sim_s": sim,
        "wall_s": wall_s,
        "serving_time_s": report.as_ref().and_then(|r| r.serving_times_s.first().copied()),
        "episode": report,
    });
    if let Some(p) = &args.summary_json {
        let text = serde_json::to_string_pretty(&summary).map_err(|e| miette::miette!("{e}"))?;
        std::fs::write(p, text + "\n")
            .map_err(|e| miette::miette!("cannot write `{}`: {e}", p.display()))?;
    }
    Ok(RunOutcome {
        exit_code: end.exit_code(),
        end: Some(end),
        summary,
        episode: report,
    })
}

/// The summary lines of an episode: perception source, serving time, pour result, particles
/// in the cups.
fn episode_lines(r: &EpisodeReport) -> Vec<String> {
    let mut out = vec![match (&r.perception_weights, r.model_latency_s) {
        (Some(w), Some(l)) => format!(
            "perception: {} ({w}; latency {l:.2} s simulated; {} calls, {:.1} ms mean, {:.1} ms max wall-clock)",
            r.perception, r.model_calls, r.model_compute_ms_mean, r.model_compute_ms_max
        ),
        _ => format!("perception: {}", r.perception),
    }];
    match r.serving_times_s.as_slice() {
        [] => out.push("serving time: n/a (the `pour` node never started after a hold)".into()),
        [t] => out.push(format!("serving time: {t:.2} s")),
        ts => out.push(format!(
            "serving time: {:.2} s (each pour: {})",
            ts[0],
            ts.iter()
                .map(|t| format!("{t:.2} s"))
                .collect::<Vec<_>>()
                .join(", ")
        )),
    }
    let p = &r.pour;
    let verdict = if r.pour_starts_s.is_empty() {
        "not poured".to_string()
    } else if p.success {
        "success".to_string()
    } else {
        "failed".to_string()
    };
    out.push(format!(
        "pour result: {verdict} ({} of {} particles left the bottle{})",
        p.poured,
        p.total,
        if p.cup_hit {
            "; the bottle hit a cup"
        } else {
            ""
        }
    ));
    out.push(format!(
        "particles in the cup: {} ({})",
        p.in_cup,
        p.in_cups
            .iter()
            .map(|(c, n)| format!("{c}: {n}"))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    if let Some(n) = p.in_cup_after_pour {
        out.push(format!(
            "particles in the cup after the pour (bottle tilted back): {n}"
        ));
    }
    if r.malformed > 0 || r.disconnects > 0 || r.perception_losses > 0 {
        out.push(format!(
            "perception `{}`: {} messages, {} malformed, {} disconnects, lost {} times",
            r.perception, r.messages, r.malformed, r.disconnects, r.perception_losses
        ));
    }
    out
}

//! `hoi-bt run TREE`: tick a tree on the simulated clock until it finishes or a limit is hit
//! (`--headless`), or open the terminal inspector over it. `--watch` hot-reloads the tree when
//! it or one of its includes is saved.
//!
//! A tree that uses a node needing a resource (the robot, perception: `DmpSkill`,
//! `ImpedanceMove`, `Gripper`, `HoiCondition`, or a plugin's), or any run given `--scenario`,
//! runs over the simulated world ([`hoi_episode::SimEpisode`]): the scenario (default
//! `scenarios/approach-grab.yaml`, or its built-in copy), stepped at 1 kHz between ticks, with
//! the perception source of `--perception` at `--perception-hz` (default: `sim-model` over
//! `models/hoi4abot-sim.safetensors` when that file is present, else `sim-oracle`, with a line
//! on stderr saying so; an `App`'s own source replaces the default). A tree
//! of built-in nodes only runs on the bare clock, as before. The run ends at the tree's end,
//! a limit, or after the scenario's `duration_s` when no `--seconds`/`--ticks` is given; the
//! summary then says the serving time (until the `--serve-node` starts), the pour's result and
//! the particles in the cups (`--summary-json FILE` writes them as one JSON object).
//!
//! The command reads parse → build ([`EpisodeBuilder`]) → run → print.

use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use bt_engine::{Speed, TickMode, TraceWriter, Value};
use hoi_episode::builder::take_sim_report;
use hoi_episode::scenario::{ScenarioSource, load_scenario, with_liquid};
use hoi_episode::sim::summary_lines;
use hoi_episode::{
    EpisodeBuilder, EpisodeConfig, EpisodeError, EpisodeReport, PerceptionSpec, RunConfig,
    ServeNodes, SimEpisode,
};
use serde_json::json;

use crate::app::App;
use crate::diagnostics::eprint_diagnostics;
use crate::flags;
use crate::run_loop::{Control, End};
use crate::signals::StopSignals;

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
    /// A trace that can no longer be written stops the run (the robot held, exit 2).
    #[arg(long)]
    pub trace: Option<PathBuf>,
    /// Keep running when the trace can no longer be written (the run's record is then
    /// incomplete; the summary says so).
    #[arg(long)]
    pub trace_best_effort: bool,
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
    /// Serving time ends when the node of this name goes RUNNING.
    #[arg(long, value_name = "NAME", default_value = "pour")]
    pub serve_node: String,
    /// The balls in the cups after the pour are counted when the node of this name first
    /// succeeds (the bottle upright again).
    #[arg(long, value_name = "NAME", default_value = "tilt_back")]
    pub upright_node: String,
    /// Serve the running tree over Groot2's monitor protocol (Groot2, btview): REP on PORT,
    /// PUB on PORT+1, on 127.0.0.1 unless a host is written (`0.0.0.0:1667` for all
    /// interfaces). docs/groot2.md.
    #[cfg(feature = "groot2")]
    #[arg(long, value_name = "[HOST:]PORT")]
    pub groot: Option<String>,
    /// Let Groot2 clients force node results (fault injection); off by default, since the
    /// protocol has no authentication. Every hook change is a `log` event in the trace.
    #[cfg(feature = "groot2")]
    #[arg(long, requires = "groot")]
    pub groot_hooks: bool,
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
/// limit or quit, 1 on FAILURE or a node error, 2 on invalid input or a lost trace, 130/143
/// after SIGINT/SIGTERM (the robot held, trace and summary flushed first).
pub fn run(args: Args, app: &App) -> miette::Result<ExitCode> {
    execute(args, app).map(|o| ExitCode::from(o.exit_code))
}

/// [`run`], returning the outcome instead of an exit code (the integration tests use it).
pub fn execute(args: Args, app: &App) -> miette::Result<RunOutcome> {
    // Every number a user gives is checked before anything is built (no panic in Duration).
    let tick = flags::positive_seconds("--tick-ms", args.tick_ms, 1e-3)?;
    let seconds = args
        .seconds
        .map(|s| flags::seconds("--seconds", s))
        .transpose()?;
    for (flag, value) in [
        ("--oracle-latency", args.oracle_latency),
        ("--model-latency", args.model_latency),
    ] {
        if let Some(l) = value {
            flags::seconds(flag, l)?;
        }
    }
    flags::rate_hz("--perception-hz", args.perception_hz)?;
    flags::rate_hz("--scene-hz", args.scene_hz)?;
    // Outputs are checked writable before the run, not found unwritable after it.
    let summary_file = match &args.summary_json {
        Some(p) => Some(std::fs::File::create(p).map_err(|e| {
            miette::miette!(
                help = "give a path in an existing, writable directory",
                "cannot write the summary `{}`: {e}",
                p.display()
            )
        })?),
        None => None,
    };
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
    let trace_to_stdout = args.trace.as_deref() == Some(std::path::Path::new("-"));
    if trace_to_stdout && !args.headless {
        return Err(miette::miette!(
            help = "write the trace to a file, or add --headless",
            "`--trace -` needs --headless: the inspector owns the terminal"
        ));
    }
    let world = if args.scenario.is_some() || EpisodeBuilder::needs_world(&registry, &set) {
        match sim_episode(&args, app)? {
            Some(w) => Some(w),
            None => return Ok(RunOutcome::invalid()),
        }
    } else {
        None
    };
    let paced = args.watch || !args.headless;
    let max_time = match seconds {
        Some(s) => Some(s),
        None if args.ticks.is_none() => world
            .as_ref()
            .map(|(_, duration)| flags::seconds("the scenario's duration_s", *duration))
            .transpose()?,
        None => None,
    };
    let has_world = world.is_some();
    let config = RunConfig {
        tick,
        speed: args.speed.unwrap_or(if paced {
            Speed::Factor(1.0)
        } else {
            Speed::Max
        }),
        max_ticks: args.ticks,
        max_time,
        start_paused: false,
        stay_after_finish: !args.headless,
        tick_mode: TickMode::Once,
    };
    let mut builder = EpisodeBuilder::new(registry, set, config);
    if let Some((episode, _)) = world {
        builder = builder.sim(episode, args.skills.clone());
    }
    if let Some(m) = &args.main_tree {
        builder = builder.main_tree(m);
    }
    for (k, v) in entries {
        builder = builder.entry(&k, v);
    }
    let mut run_loop = match builder.build() {
        Ok(r) => r,
        Err(d) => {
            eprint_diagnostics(&d);
            return Ok(RunOutcome::invalid());
        }
    };
    // A trace that cannot be written stops the run (its record would be lost) unless the
    // user said it may be incomplete.
    let stop_on_lost_trace =
        |w: Box<dyn Write + Send>, controls: std::sync::mpsc::Sender<Control>| {
            let writer = TraceWriter::new(w);
            if args.trace_best_effort {
                writer
            } else {
                writer.on_error(move |e| {
                    let _ = controls.send(Control::OutputLost(format!(
                        "writing the trace failed: {e}"
                    )));
                })
            }
        };
    match &args.trace {
        Some(_) if trace_to_stdout => {
            let sink = stop_on_lost_trace(
                Box::new(BufWriter::new(std::io::stdout())),
                run_loop.controls(),
            );
            run_loop.tree_mut().add_sink(Box::new(sink));
        }
        Some(p) => {
            let f = std::fs::File::create(p).map_err(|e| {
                miette::miette!("cannot create the trace file `{}`: {e}", p.display())
            })?;
            let sink = stop_on_lost_trace(Box::new(BufWriter::new(f)), run_loop.controls());
            run_loop.tree_mut().add_sink(Box::new(sink));
        }
        None => {}
    }
    if args.headless {
        // Perception problems (malformed stream lines, rate-limited by the feed) on stderr too.
        run_loop
            .tree_mut()
            .add_sink(Box::new(PerceptionProblemsOnStderr));
    }
    let run_loop = run_loop
        .with_reload(args.file.clone(), args.watch || !args.headless)
        .map_err(|e| miette::miette!("{e}"))?;

    #[cfg(feature = "groot2")]
    let run_loop = serve_groot2(&args, run_loop)?;
    // SIGINT/SIGTERM halt the tree and hold the robot through the loop's control channel.
    let signals = StopSignals::forward_to(run_loop.controls())
        .map_err(|e| miette::miette!("cannot listen for SIGINT/SIGTERM: {e}"))?;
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
    drop(signals);
    if let End::Signal(s) = &end {
        if has_world {
            eprintln!("hoi-bt: robot brought to a safe hold: {}", s.name());
        } else {
            eprintln!("hoi-bt: tree halted: {}", s.name());
        }
    }
    let report = take_sim_report(&mut run_loop);
    let tree = run_loop.tree_mut();
    let errors = tree.finish_sinks();
    let ticks = tree.tick_number();
    let total_s = run_loop.clock().now_duration().as_secs_f64();
    let settle_s = report.as_ref().map_or(0.0, |r| r.settle_s);
    // The tree's end: the clock less the safe hold's settling after it.
    let sim_s = total_s - settle_s;
    let timing = if settle_s > 0.0 {
        format!("{sim_s:.3} s simulated, then {settle_s:.3} s settling after the halt")
    } else {
        format!("{sim_s:.3} s simulated")
    };
    let mut lines = vec![format!(
        "hoi-bt: tree `{}` {} after {ticks} ticks ({timing})",
        run_loop.tree().main_tree(),
        end.describe()
    )];
    if let Some(r) = &report {
        lines.extend(summary_lines(r));
    }
    let summary_text = lines.join("\n");
    let printed = if trace_to_stdout || args.summary_stderr {
        writeln!(std::io::stderr(), "{summary_text}")
    } else {
        let mut out = std::io::stdout().lock();
        writeln!(out, "{summary_text}").and_then(|_| out.flush())
    };
    let trace_lost = !errors.is_empty() && !args.trace_best_effort;
    // A trace whose last lines were lost at the final flush is still a lost trace.
    let exit_code = match &end {
        End::Signal(_) | End::OutputLost(_) => end.exit_code(),
        _ if trace_lost => 2,
        _ => end.exit_code(),
    };
    for e in &errors {
        eprintln!("hoi-bt: {e}");
    }
    let summary = json!({
        "tree": run_loop.tree().main_tree(),
        "end": end.describe(),
        "exit_code": exit_code,
        "ticks": ticks,
        "sim_s": sim_s,
        "settle_s": settle_s,
        "wall_s": wall_s,
        "serving_time_s": report.as_ref().and_then(|r| r.serving_times_s.first().copied()),
        "episode": report,
    });
    if let (Some(p), Some(mut f)) = (&args.summary_json, summary_file) {
        let text = serde_json::to_string_pretty(&summary).map_err(|e| miette::miette!("{e}"))?;
        f.write_all((text + "\n").as_bytes())
            .map_err(|e| miette::miette!("cannot write `{}`: {e}", p.display()))?;
    }
    // The summary is the run's result: an unwritable stdout is an error, not a panic.
    printed.map_err(|e| miette::miette!("cannot print the run's summary: {e}"))?;
    Ok(RunOutcome {
        exit_code,
        end: Some(end),
        summary,
        episode: report,
    })
}

/// The simulated world of a run: the scenario, the perception source and the `App`'s own
/// source and driver; with the scenario's `duration_s`. `None`: invalid input (reported).
fn sim_episode(args: &Args, app: &App) -> miette::Result<Option<(SimEpisode, f64)>> {
    let source = match &args.scenario {
        Some(p) => ScenarioSource::File(p.clone()),
        None => ScenarioSource::Default,
    };
    let (scenario, origin) = match load_scenario(&source) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            return Ok(None);
        }
    };
    let scenario = match args.particles {
        Some(n) => with_liquid(scenario, n),
        None => scenario,
    };
    let duration = scenario.duration_s;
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
    config.serve_nodes = ServeNodes {
        serve: args.serve_node.clone(),
        upright: args.upright_node.clone(),
    };
    if let Some(l) = args.oracle_latency {
        config.oracle.latency_s = l;
    }
    if let Some(l) = args.model_latency {
        config.model_latency_s = l;
    }
    let episode = SimEpisode::new(&config).map_err(|e| match e {
        EpisodeError::Weights { path, source } => miette::miette!(
            help = "train weights with `hoi-bt train`, give another file with \
                    --perception sim-model:FILE, or run with --perception sim-oracle",
            "{}: cannot load the sim-model weights: {source}",
            path.display()
        ),
        e => miette::miette!("{origin}: {e}"),
    })?;
    // The `App`'s perception source and robot driver, when it has them.
    let episode = app
        .customize_episode(episode, &config)
        .map_err(|e| miette::miette!("{e}"))?;
    Ok(Some((episode, duration)))
}

/// `--groot`: serves the tree over the Groot2 monitor protocol, publishing after every tick.
#[cfg(feature = "groot2")]
fn serve_groot2(
    args: &Args,
    run_loop: hoi_episode::RunLoop,
) -> miette::Result<hoi_episode::RunLoop> {
    let Some(addr) = &args.groot else {
        return Ok(run_loop);
    };
    let mut run_loop = run_loop;
    let options = hoi_groot2::ServerOptions {
        allow_result_hooks: args.groot_hooks,
        ..Default::default()
    };
    let mut handle = hoi_groot2::Groot2Server::start(addr, options).map_err(|e| {
        miette::miette!(
            help = "give a free port, e.g. --groot 1667 (the server also takes PORT+1)",
            "--groot {addr}: {e}"
        )
    })?;
    handle
        .attach(run_loop.tree_mut())
        .map_err(|e| miette::miette!("--groot: {e}"))?;
    eprintln!(
        "hoi-bt: Groot2 monitor on {}:{} (publisher on {}){}",
        handle.host(),
        handle.port(),
        u32::from(handle.port()) + 1,
        if args.groot_hooks {
            "; result-changing hooks allowed"
        } else {
            ""
        }
    );
    Ok(run_loop.with_after_tick(move |tree| {
        // The hook changes are written to the trace by `publish` itself.
        let _ = handle.publish(tree);
    }))
}

/// Prints the perception feed's `log` events about its source's problems on stderr.
struct PerceptionProblemsOnStderr;

impl bt_engine::EventSink for PerceptionProblemsOnStderr {
    fn event(&mut self, event: &bt_engine::Event<'_>) {
        if let bt_engine::Event::Log { message, time, .. } = event
            && message.starts_with(hoi_episode::sim::perception_feed::PROBLEM_LOG_PREFIX)
        {
            eprintln!("hoi-bt: {:.2} s: {message}", time.as_secs_f64());
        }
    }
}

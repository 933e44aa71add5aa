//! `hoi-bt run TREE`: tick a tree on the simulated clock until it finishes or a limit is hit.

use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::{Duration, Instant};

use bt_engine::event::LogLevel;
use bt_engine::{SimClock, Speed, Status, TickMode, TraceWriter, Tree, Value};

use crate::app::App;
use crate::diagnostics::eprint_diagnostics;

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
    /// Simulated seconds per wall second, or `max` (the default headless).
    #[arg(long, default_value = "max")]
    pub speed: Speed,
    /// A root blackboard entry, `KEY=VALUE`; values parse as JSON when they can, else as strings.
    #[arg(long = "bb", value_name = "KEY=VALUE")]
    pub bb: Vec<String>,
    /// Write the JSON-lines trace to this file, or `-` for stdout (the summary then goes to stderr).
    #[arg(long)]
    pub trace: Option<PathBuf>,
    /// Run this tree instead of `main_tree_to_execute`.
    #[arg(long)]
    pub main_tree: Option<String>,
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

/// Why the run stopped.
enum End {
    Finished(Status),
    TickLimit,
    TimeLimit,
    NodeError(String),
}

/// Runs the tree headless and prints a summary. Exit 0 on SUCCESS or a limit, 1 on FAILURE
/// or a node error, 2 on invalid input.
pub fn run(args: Args, app: &App) -> miette::Result<ExitCode> {
    if !args.headless {
        return Err(miette::miette!(
            help = "pass --headless; the inspector arrives with the terminal-inspector issue",
            "the terminal inspector is not built yet"
        ));
    }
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
            return Ok(ExitCode::from(2));
        }
    };
    let clock = SimClock::new();
    let mut builder = Tree::builder(registry).clock(Arc::new(clock.clone()));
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
            return Ok(ExitCode::from(2));
        }
    };
    let trace_to_stdout = args.trace.as_deref() == Some(std::path::Path::new("-"));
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

    let dt = Duration::from_secs_f64(args.tick_ms / 1000.0);
    let limit = args.seconds.map(Duration::from_secs_f64);
    let wall_start = Instant::now();
    let end = loop {
        if let Some(max) = args.ticks {
            if tree.tick_number() >= max {
                break End::TickLimit;
            }
        }
        if let Some(l) = limit {
            if clock.now_duration() >= l {
                break End::TimeLimit;
            }
        }
        match tree.tick(TickMode::Once) {
            Ok(s) if s.is_completed() => break End::Finished(s),
            Ok(_) => {}
            Err(e) => break End::NodeError(e.to_string()),
        }
        clock.advance(dt);
        if let Some(wall) = args.speed.wall_time_for(clock.now_duration()) {
            let elapsed = wall_start.elapsed();
            if wall > elapsed {
                std::thread::sleep(wall - elapsed);
            }
        }
    };
    // Whatever ended the run, nothing is left running.
    if tree.root_status() == Status::Running {
        tree.log(LogLevel::Info, "run ended; halting the tree");
        tree.halt();
    }
    let errors = tree.finish_sinks();
    let ticks = tree.tick_number();
    let sim = clock.now_duration().as_secs_f64();
    let (what, code) = match &end {
        End::Finished(Status::Success) => ("returned SUCCESS".to_string(), ExitCode::SUCCESS),
        End::Finished(s) => (format!("returned {s}"), ExitCode::FAILURE),
        End::TickLimit => ("reached the tick limit".to_string(), ExitCode::SUCCESS),
        End::TimeLimit => ("reached the time limit".to_string(), ExitCode::SUCCESS),
        End::NodeError(e) => (format!("stopped on a node error: {e}"), ExitCode::FAILURE),
    };
    let summary = format!(
        "hoi-bt: tree `{}` {what} after {ticks} ticks ({sim:.3} s simulated)",
        tree.main_tree()
    );
    if trace_to_stdout {
        eprintln!("{summary}");
    } else {
        println!("{summary}");
        let _ = std::io::stdout().flush();
    }
    for e in errors {
        eprintln!("hoi-bt: {e}");
    }
    Ok(code)
}

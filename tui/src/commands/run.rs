//! `hoi-bt run TREE`: tick a tree on the simulated clock until it finishes or a limit is hit
//! (`--headless`), or open the terminal inspector over it. `--watch` hot-reloads the tree when
//! it or one of its includes is saved.

use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Duration;

use bt_engine::{SimClock, Speed, TraceWriter, Tree, Value};

use crate::app::App;
use crate::diagnostics::eprint_diagnostics;
use crate::run_loop::{RunConfig, RunLoop};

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
    let config = RunConfig {
        tick: Duration::from_secs_f64(args.tick_ms / 1000.0),
        speed: args.speed.unwrap_or(if paced {
            Speed::Factor(1.0)
        } else {
            Speed::Max
        }),
        max_ticks: args.ticks,
        max_time: args.seconds.map(Duration::from_secs_f64),
        start_paused: false,
        stay_after_finish: !args.headless,
    };
    let run_loop = RunLoop::new(tree, clock, config)
        .with_reload(args.file.clone(), args.watch || !args.headless)
        .map_err(|e| miette::miette!("{e}"))?;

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
    let tree = run_loop.tree_mut();
    let errors = tree.finish_sinks();
    let ticks = tree.tick_number();
    let sim = run_loop.clock().now_duration().as_secs_f64();
    let summary = format!(
        "hoi-bt: tree `{}` {} after {ticks} ticks ({sim:.3} s simulated)",
        run_loop.tree().main_tree(),
        end.describe()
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
    Ok(ExitCode::from(end.exit_code()))
}

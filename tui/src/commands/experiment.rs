//! `hoi-bt experiment`: the HOI4ABOT paper's pouring study in simulation (issue 11).
//!
//! Every (τ, θ) cell of `--taus` × `--thresholds` runs the same `--trials` seeded trials: trial
//! `k` is scenario `k mod n` of `--scenarios` (default approach-grab, approach-then-leave and
//! pass-by, in equal parts) with seed `--seed + k`, so the cells differ only in τ and θ (common
//! random numbers: the same placements and the same perception noise draws). Each trial runs
//! `--tree` (default `trees/pour.xml`, `horizon` = τ, `threshold` = θ) headless over the
//! episode's simulated world ([`trial`]); trials run `--jobs` at a time on threads, a progress
//! bar on stderr.
//!
//! `--out DIR` gets `trials.csv` (one row per trial, appended as each finishes), `summary.csv`
//! (one row per cell: means and 95 % confidence half-widths, numbers only), `summary.md` (the
//! same as a table, plus one table per scenario) and an SVG plot per metric against τ, a line per
//! θ (`serving_time.svg`, `h_idle.svg`, `r_idle.svg`, `c_act.svg`, `f_del.svg`,
//! `unneeded_grabs.svg`). A second run into the same directory skips the trials `trials.csv`
//! already has (resume, or extend with more trials or cells); `experiment.json` records the
//! settings that change a trial's result, and a run with other settings is refused.
//!
//! SIGINT or SIGTERM stops the sweep: no new trial starts, the running ones are halted (each
//! robot brought to a safe hold) and left out, `trials.csv` keeps every finished trial (whole
//! rows, sorted), no summary is written, and the exit status is 130 or 143; the same command
//! resumes. A second signal ends the robots' settling at once.
//!
//! `--liquid off` (the default) empties the bottle: the run measures fluency and serving time,
//! not the pour (`hoi-bt skill eval` does); since an empty cup never fills, each human's
//! `wait_until_filled` becomes a wait of its timeout. `--liquid on` keeps the scenarios' liquid
//! and judges each pour.

mod plot;
mod table;
pub mod trial;

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

use hoi_perception::OracleConfig;
use hoi_perception::model::dataset::HORIZONS_S;
use hoi_perception::sim_model::SimModelSource;
use hoi_sim::scenario::Scenario;
use miette::miette;
use serde_json::json;

use crate::app::App;
use crate::diagnostics::eprint_diagnostics;
use hoi_episode::PerceptionSpec;
use hoi_episode::scenario::{ScenarioSource, load_scenario};
use plot::{Plot, Series};
pub use table::CellSummary;
use table::TrialRow;
pub use trial::{TrialResult, TrialSpec, is_active, prepare_scenario};

/// The default scenarios, in equal parts.
pub const DEFAULT_SCENARIOS: [&str; 3] = ["approach-grab", "approach-then-leave", "pass-by"];

/// Which perception source the trials use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PerceptionChoice {
    /// The HOI4ABOT model on the simulator's camera (needs the weights).
    SimModel,
    /// The simulator's ground truth through the oracle's noise model.
    SimOracle,
}

/// Whether the bottle holds liquid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Liquid {
    /// Particles in the bottle; each pour is judged.
    On,
    /// No particles (fast): fluency and serving time only.
    Off,
}

/// Arguments of `hoi-bt experiment`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The tree (it reads the blackboard entries `horizon` and `threshold`).
    #[arg(long, default_value = "trees/pour.xml")]
    pub tree: PathBuf,
    /// Anticipation horizons τ (s), comma-separated; τ = 0 is detection.
    #[arg(long, value_delimiter = ',', default_value = "0,1,3,5")]
    pub taus: Vec<f64>,
    /// Confidence thresholds θ, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "0.3,0.5,0.7")]
    pub thresholds: Vec<f64>,
    /// Trials per (τ, θ) cell.
    #[arg(long, default_value_t = 21)]
    pub trials: u32,
    /// Scenarios (built-in names or YAML files), comma-separated; trial k runs number k mod n.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "approach-grab,approach-then-leave,pass-by"
    )]
    pub scenarios: Vec<String>,
    /// The perception source; default `sim-model` when its weights are present, else
    /// `sim-oracle`.
    #[arg(long, value_enum)]
    pub perception: Option<PerceptionChoice>,
    /// Liquid in the bottle (`on`: particles and pour success; `off`: faster).
    #[arg(long, value_enum, default_value = "off")]
    pub liquid: Liquid,
    /// Base seed: trial k of every cell has seed S + k.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// Trials run at once (default: the number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Directory of the skills.
    #[arg(long, value_name = "DIR", default_value = "skills")]
    pub skills: PathBuf,
    /// Output directory (created; a second run resumes into it).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Serving time ends when the node of this name goes RUNNING.
    #[arg(long, value_name = "NAME", default_value = "pour")]
    pub serve_node: String,
}

/// What a finished sweep gave (the integration tests read it).
#[derive(Debug, Clone)]
pub struct Outcome {
    /// One summary per (τ, θ), τ major.
    pub cells: Vec<CellSummary>,
    /// Trials run now.
    pub ran: usize,
    /// Trials found in `trials.csv` and skipped.
    pub skipped: usize,
    /// The perception source used.
    pub perception: String,
    /// The stop signal that ended the sweep early (no summary was written then).
    pub stopped: Option<hoi_episode::run_loop::StopSignal>,
}

/// Loads a scenario by built-in name, or from a file when the name is a path that exists.
fn scenario_named(name: &str) -> miette::Result<Scenario> {
    match load_scenario(&ScenarioSource::NameOrFile(name.to_string())) {
        Ok((s, _)) => Ok(s),
        Err(e) => Err(match e.help() {
            Some(help) => miette!(help = help, "{e}"),
            None => miette!("{e}"),
        }),
    }
}

/// The perception source: `--perception`, or the default (sim-model when its weights exist).
/// The weights are loaded once here, so a missing or broken file stops the sweep before any
/// trial runs.
fn choose_perception(choice: Option<PerceptionChoice>) -> miette::Result<PerceptionSpec> {
    let spec = match choice {
        Some(PerceptionChoice::SimOracle) => PerceptionSpec::SimOracle,
        Some(PerceptionChoice::SimModel) => PerceptionSpec::SimModel(None),
        None => {
            let (spec, line) = PerceptionSpec::default_source();
            eprintln!("experiment: {line}");
            spec
        }
    };
    if let Some(path) = spec.weights() {
        SimModelSource::from_weights(&path, hoi_perception::HealthThresholds::default()).map_err(
            |e| {
                miette!(
                    help = "train weights with `hoi-bt train`, or run with --perception sim-oracle",
                    "{}: cannot load the sim-model weights: {e}",
                    path.display()
                )
            },
        )?;
    }
    Ok(spec)
}

fn check_values(
    name: &str,
    values: &[f64],
    ok: impl Fn(f64) -> bool,
    what: &str,
) -> miette::Result<()> {
    if values.is_empty() {
        return Err(miette!("{name} needs at least one value"));
    }
    for (i, v) in values.iter().enumerate() {
        if !ok(*v) {
            return Err(miette!("{name}: `{v}` is not {what}"));
        }
        if values[..i].contains(v) {
            return Err(miette!("{name}: `{v}` is given twice"));
        }
    }
    Ok(())
}

/// The settings a trial's result depends on besides its key, as `experiment.json` holds them.
fn settings_json(
    args: &Args,
    perception: &PerceptionSpec,
    scenarios: &[Scenario],
) -> serde_json::Value {
    let mut settings = json!({
        "tree": args.tree.display().to_string(),
        "perception": perception.kind(),
        "liquid": args.liquid == Liquid::On,
        "skills": args.skills.display().to_string(),
        "scenarios": scenarios.iter().map(|s| s.name.clone()).collect::<Vec<_>>(),
    });
    if let (Some(w), Some(map)) = (perception.weights(), settings.as_object_mut()) {
        map.insert("weights".into(), json!(w.display().to_string()));
    }
    settings
}

/// Runs `hoi-bt experiment`. Exit 0 when every trial ran; `Err` for invalid input (exit 2).
pub fn run(args: Args, app: &App) -> miette::Result<ExitCode> {
    let signals = crate::signals::StopSignals::listen(crate::signals::SecondSignal::Hurry)
        .map_err(|e| miette!("cannot listen for SIGINT/SIGTERM: {e}"))?;
    let outcome = execute(&args, app)?;
    drop(signals);
    if let Some(signal) = outcome.stopped {
        crate::signals::eprint_stopped(
            signal,
            &format!(
                "{} trials run now, {} already there, all in {} (partial: no summary written; \
                 the same command resumes)",
                outcome.ran,
                outcome.skipped,
                args.out.join("trials.csv").display()
            ),
        );
        return Ok(ExitCode::from(signal.exit_code()));
    }
    println!(
        "experiment: {} trials run, {} already in {}; perception {}; summary in {}",
        outcome.ran,
        outcome.skipped,
        args.out.join("trials.csv").display(),
        outcome.perception,
        args.out.join("summary.md").display()
    );
    Ok(ExitCode::SUCCESS)
}

/// [`run`], returning the summaries (the integration tests use it).
pub fn execute(args: &Args, app: &App) -> miette::Result<Outcome> {
    check_values(
        "--taus",
        &args.taus,
        |v| v.is_finite() && v >= 0.0,
        "a horizon ≥ 0 s",
    )?;
    check_values(
        "--thresholds",
        &args.thresholds,
        |v| v.is_finite() && v > 0.0 && v <= 1.0,
        "a confidence in (0, 1]",
    )?;
    if args.trials == 0 {
        return Err(miette!("--trials must be at least 1"));
    }
    if args.scenarios.is_empty() {
        return Err(miette!("--scenarios needs at least one scenario"));
    }
    let scenarios = args
        .scenarios
        .iter()
        .map(|s| scenario_named(s).map(|s| prepare_scenario(s, args.liquid == Liquid::On)))
        .collect::<miette::Result<Vec<_>>>()?;
    let perception = choose_perception(args.perception)?;
    if perception.weights().is_some() {
        if let Some(t) = args.taus.iter().find(|t| !HORIZONS_S.contains(t)) {
            return Err(miette!(
                help =
                    "the model's heads predict τ = 0, 1, 3 and 5 s; or use --perception sim-oracle",
                "--taus: the sim-model has no head for τ = {t} s"
            ));
        }
    }
    let registry = app.registry().map_err(|e| miette!("{e}"))?;
    let tree = match bt_engine::format::load_file(&args.tree) {
        Ok(t) => t,
        Err(d) => {
            eprint_diagnostics(&d);
            return Err(miette!("{}: the tree does not load", args.tree.display()));
        }
    };
    let mut horizons = OracleConfig::default().horizons_s;
    for t in &args.taus {
        if !horizons.contains(t) {
            horizons.push(*t);
        }
    }
    horizons.sort_by(f64::total_cmp);
    let setup = trial::TrialSetup {
        registry,
        tree,
        scenarios,
        perception: perception.clone(),
        horizons_s: horizons,
        skills: args.skills.clone(),
        liquid: args.liquid == Liquid::On,
        serve_nodes: hoi_episode::ServeNodes {
            serve: args.serve_node.clone(),
            ..hoi_episode::ServeNodes::default()
        },
        grab_node: trial::DEFAULT_GRAB_NODE.to_string(),
    };

    // The output directory, its settings and the trials it has.
    std::fs::create_dir_all(&args.out)
        .map_err(|e| miette!("cannot create {}: {e}", args.out.display()))?;
    let settings = settings_json(args, &perception, &setup.scenarios);
    let settings_path = args.out.join("experiment.json");
    if let Ok(text) = std::fs::read_to_string(&settings_path) {
        let old: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| miette!("{}: {e}", settings_path.display()))?;
        if old != settings {
            return Err(miette!(
                help = "use another --out, or the settings of that run",
                "{} holds trials of other settings: {old} (now {settings})",
                args.out.display()
            ));
        }
    }
    let text = serde_json::to_string_pretty(&settings).map_err(|e| miette!("{e}"))?;
    std::fs::write(&settings_path, text + "\n")
        .map_err(|e| miette!("cannot write {}: {e}", settings_path.display()))?;
    let trials_path = args.out.join("trials.csv");
    let existing = match std::fs::read_to_string(&trials_path) {
        Ok(text) => {
            table::parse_trials(&text).map_err(|e| miette!("{}: {e}", trials_path.display()))?
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => table::TrialFile::default(),
        Err(e) => return Err(miette!("cannot read {}: {e}", trials_path.display())),
    };
    for (line, why) in &existing.skipped {
        eprintln!(
            "experiment: {}:{line}: skipped ({why}); that trial runs again",
            trials_path.display()
        );
    }

    // The plan: trial index major, so an interrupted sweep has every cell about as far.
    let n = setup.scenarios.len();
    let mut plan = Vec::new();
    for k in 0..args.trials {
        for &tau_s in &args.taus {
            for &threshold in &args.thresholds {
                plan.push(TrialSpec {
                    tau_s,
                    threshold,
                    scenario: k as usize % n,
                    seed: args.seed + u64::from(k),
                });
            }
        }
    }
    let key_of = |s: &TrialSpec| {
        table::key(
            s.tau_s,
            s.threshold,
            &setup.scenarios[s.scenario].name,
            s.seed,
        )
    };
    let todo: Vec<TrialSpec> = plan
        .iter()
        .filter(|s| !existing.rows.contains_key(&key_of(s)))
        .cloned()
        .collect();
    let skipped = plan.len() - todo.len();
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, 256)
        .min(todo.len().max(1));
    eprintln!(
        "experiment: {} trials ({} cells × {}), {} already in {}, {} to run on {jobs} threads",
        plan.len(),
        args.taus.len() * args.thresholds.len(),
        args.trials,
        skipped,
        trials_path.display(),
        todo.len()
    );

    // Rewrite the file first (dropping cut-off lines), then append as trials finish.
    let mut rows = existing.rows;
    write_atomically(&trials_path, &table::trials_text(rows.values()))?;
    let mut file = std::fs::OpenOptions::new()
        .append(true)
        .open(&trials_path)
        .map_err(|e| miette!("cannot open {}: {e}", trials_path.display()))?;
    let mut ran = 0;
    let failure = run_all(&setup, &todo, jobs, |row| {
        let line = row.to_line() + "\n";
        file.write_all(line.as_bytes())
            .and_then(|()| file.flush())
            .map_err(|e| format!("cannot append to {}: {e}", trials_path.display()))?;
        rows.insert(row.key(), row);
        ran += 1;
        Ok(())
    });
    drop(file);
    if let Some(e) = failure {
        return Err(miette!("{e}"));
    }
    // Sorted, so the file does not depend on the order the threads finished in.
    write_atomically(&trials_path, &table::trials_text(rows.values()))?;
    if let Some(signal) = crate::signals::received() {
        // Stopped: the summaries of a partial sweep would read as the sweep's.
        return Ok(Outcome {
            cells: Vec::new(),
            ran,
            skipped,
            perception: perception_name(&perception).into(),
            stopped: Some(signal),
        });
    }

    // Summaries from the file as written (the same numbers a resumed run reads back).
    let text = std::fs::read_to_string(&trials_path)
        .map_err(|e| miette!("cannot read {}: {e}", trials_path.display()))?;
    let rows = table::parse_trials(&text)
        .map_err(|e| miette!("{}: {e}", trials_path.display()))?
        .rows;
    let in_plan: Vec<&TrialRow> = plan.iter().filter_map(|s| rows.get(&key_of(s))).collect();
    let cells = summarise_cells(&args.taus, &args.thresholds, &in_plan, None);
    write(&args.out.join("summary.csv"), &table::summary_csv(&cells))?;
    let md = summary_markdown(args, &perception, &setup.scenarios, &cells, &in_plan);
    write(&args.out.join("summary.md"), &md)?;
    for (file, plot) in plots(&args.taus, &args.thresholds, &cells) {
        write(&args.out.join(file), &plot::svg(&plot))?;
    }
    Ok(Outcome {
        cells,
        ran,
        skipped,
        perception: perception_name(&perception).into(),
        stopped: None,
    })
}

fn perception_name(p: &PerceptionSpec) -> &'static str {
    p.kind()
}

/// Runs `todo` on `jobs` threads, handing each finished row to `sink` on this thread; the
/// first error (a trial that cannot be set up or panicked, or the sink's) stops the rest. After
/// a stop signal no trial starts, and the trials it cut short are left out.
fn run_all(
    setup: &trial::TrialSetup,
    todo: &[TrialSpec],
    jobs: usize,
    mut sink: impl FnMut(TrialRow) -> Result<(), String>,
) -> Option<String> {
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let progress = crate::progress::Progress::counting("experiment", todo.len() as u64, "trials");
    let mut failure = None;
    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel::<Result<TrialRow, String>>();
        for _ in 0..jobs {
            let tx = tx.clone();
            let (next, stop) = (&next, &stop);
            scope.spawn(move || {
                while !stop.load(Ordering::Relaxed) && crate::signals::received().is_none() {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(spec) = todo.get(i) else { return };
                    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                        trial::run_trial(setup, spec)
                    }))
                    .unwrap_or_else(|_| Err("it panicked".into()))
                    .map(|r| TrialRow::from_result(&r))
                    .map_err(|e| {
                        format!(
                            "trial τ = {} θ = {} {} seed {}: {e}",
                            spec.tau_s,
                            spec.threshold,
                            setup.scenarios[spec.scenario].name,
                            spec.seed
                        )
                    });
                    if tx.send(result).is_err() {
                        return;
                    }
                }
            });
        }
        drop(tx);
        for result in rx {
            match result.and_then(&mut sink) {
                Ok(()) => progress.inc(),
                // A trial the signal halted: not a result, and not a failure.
                Err(e) if crate::signals::received().is_some() => {
                    progress.println(&format!(
                        "experiment: {e}; robot brought to a safe hold, trial left out"
                    ));
                }
                Err(e) => {
                    stop.store(true, Ordering::Relaxed);
                    failure.get_or_insert(e);
                }
            }
        }
        progress.finish();
    });
    failure
}

fn write(path: &Path, text: &str) -> miette::Result<()> {
    std::fs::write(path, text).map_err(|e| miette!("cannot write {}: {e}", path.display()))
}

fn write_atomically(path: &Path, text: &str) -> miette::Result<()> {
    let tmp = path.with_extension("csv.tmp");
    write(&tmp, text)?;
    std::fs::rename(&tmp, path).map_err(|e| miette!("cannot replace {}: {e}", path.display()))
}

/// One summary per (τ, θ), τ major, over `rows` (of `scenario` only, when given).
fn summarise_cells(
    taus: &[f64],
    thresholds: &[f64],
    rows: &[&TrialRow],
    scenario: Option<&str>,
) -> Vec<CellSummary> {
    let mut by_cell: BTreeMap<(u64, u64), Vec<&TrialRow>> = BTreeMap::new();
    for r in rows {
        if scenario.is_none_or(|s| s == r.scenario) {
            by_cell
                .entry((r.tau_s.to_bits(), r.threshold.to_bits()))
                .or_default()
                .push(r);
        }
    }
    let mut cells = Vec::new();
    for &tau in taus {
        for &theta in thresholds {
            let mut rows = by_cell
                .remove(&(tau.to_bits(), theta.to_bits()))
                .unwrap_or_default();
            rows.sort_by_key(|r| r.key());
            cells.push(table::summarise(tau, theta, &rows));
        }
    }
    cells
}

fn summary_markdown(
    args: &Args,
    perception: &PerceptionSpec,
    scenarios: &[Scenario],
    cells: &[CellSummary],
    rows: &[&TrialRow],
) -> String {
    let names: Vec<&str> = scenarios.iter().map(|s| s.name.as_str()).collect();
    let mut out = format!(
        "# Pouring study: summary\n\n\
         Tree `{}`, perception `{}`, liquid {}, scenarios {} (trial k runs scenario k mod {}), \
         {} trials per cell, seeds {}–{}.\n\n\
         Each cell: mean ± 95 % confidence half-width (Student's t). Serving time over the \
         served trials; fluency metrics (% of the task window) over all trials; pour success \
         over the poured trials (liquid on only); bottle returned over the trials with a grab; \
         unneeded grabs: grabs in trials where no human took the cup.\n\n",
        args.tree.display(),
        perception_name(perception),
        if args.liquid == Liquid::On {
            "on"
        } else {
            "off"
        },
        names.join(", "),
        names.len(),
        args.trials,
        args.seed,
        args.seed + u64::from(args.trials) - 1,
    );
    out.push_str("## All trials\n\n");
    out.push_str(&table::markdown_table(cells));
    if scenarios.len() > 1 {
        for name in names {
            out.push_str(&format!("\n## {name} only\n\n"));
            let cells = summarise_cells(&args.taus, &args.thresholds, rows, Some(name));
            out.push_str(&table::markdown_table(&cells));
        }
    }
    out
}

/// The plots: (file name, plot) for each metric.
fn plots(taus: &[f64], thresholds: &[f64], cells: &[CellSummary]) -> Vec<(&'static str, Plot)> {
    type Get = fn(&CellSummary) -> Option<hoi_metrics::MeanCi>;
    let metrics: [(&str, &str, &str, Get); 6] = [
        (
            "serving_time.svg",
            "Serving time",
            "Serving time [s]",
            |c| c.serving_time_s,
        ),
        ("h_idle.svg", "Human Idle Time", "Percentage [%]", |c| {
            c.h_idle
        }),
        ("r_idle.svg", "Robot Idle Time", "Percentage [%]", |c| {
            c.r_idle
        }),
        ("c_act.svg", "Concurrent Activity", "Percentage [%]", |c| {
            c.c_act
        }),
        ("f_del.svg", "Functional Delay", "Percentage [%]", |c| {
            c.f_del
        }),
        (
            "unneeded_grabs.svg",
            "Unneeded grabs",
            "Grabs per trial",
            |c| c.unneeded_grabs,
        ),
    ];
    let mut sorted_taus = taus.to_vec();
    sorted_taus.sort_by(f64::total_cmp);
    metrics
        .iter()
        .map(|&(file, title, y_label, get)| {
            let series = thresholds
                .iter()
                .map(|&theta| Series {
                    label: format!("θ = {theta}"),
                    points: sorted_taus
                        .iter()
                        .map(|&tau| {
                            let m = cells
                                .iter()
                                .find(|c| c.tau_s == tau && c.threshold == theta)
                                .and_then(get);
                            (tau, m.map(|m| m.mean), m.and_then(|m| m.ci95))
                        })
                        .collect(),
                })
                .collect();
            (
                file,
                Plot {
                    title: title.into(),
                    x_label: "τ [s]".into(),
                    y_label: y_label.into(),
                    x_ticks: sorted_taus.clone(),
                    series,
                },
            )
        })
        .collect()
}

//! One module per `hoi-bt` subcommand; each has an `Args` (clap) and a `run`.

pub mod bench;
#[cfg(feature = "groot2")]
pub mod bench_groot;
pub mod bench_inspector;
pub mod bench_model;
pub mod bench_reload;
pub mod bench_sim;
pub mod convert;
pub mod eval;
pub mod eval_decisions;
pub mod experiment;
pub mod fluency;
#[cfg(feature = "groot2")]
pub mod monitor;
pub mod nodes;
pub mod replay;
pub mod run;
pub mod scenario;
pub mod sim;
pub mod skill;
pub mod skill_eval;
pub mod soak;
pub mod teach;
pub mod test;
pub mod train;
pub mod train_families;
pub mod validate;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::app::App;

/// `hoi-bt`: author, run, inspect and test behavior trees that read human intention.
#[derive(Debug, Parser)]
#[command(name = "hoi-bt", version, about, long_about = None)]
pub struct Cli {
    /// The subcommand to run.
    #[command(subcommand)]
    pub command: Command,
}

/// Every subcommand of `hoi-bt`.
// Parsed once per process: boxing `run`'s arguments would save nothing that matters.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a tree in the terminal inspector (`--headless` for none).
    Run(run::Args),
    /// Check tree files against the node registry; exit 2 on any problem.
    Validate(validate::Args),
    /// Convert a tree file between XML and YAML (format from the extension).
    Convert(convert::Args),
    /// Print the node registry (text, Groot2 XML, JSON Schema or Markdown).
    Nodes(nodes::Args),
    /// Run tree tests; ends with `N passed, M failed`.
    Test(test::Args),
    /// Measure speed; prints one JSON line.
    Bench(bench::Args),
    /// Evaluate HOI predictions: triplet mAP (Full / Rare / Non-Rare) and person-wise top-k.
    Eval(eval::Args),
    /// Fluency metrics of an activity log: H-IDLE, R-IDLE, C-ACT and F-DEL.
    Fluency(fluency::Args),
    /// The paper's pouring study in simulation: every (τ, θ) × trials; CSV, Markdown, SVG.
    Experiment(experiment::Args),
    /// Learn DMP skills from one demonstration and roll them out (`fit`, `rollout`).
    Skill(skill::Args),
    /// Run a scenario in the simulated world; record observations and ground-truth labels.
    Sim(sim::Args),
    /// Scene families: list them, generate a scene from one, check scenario files.
    Scenario(scenario::Args),
    /// Open the inspector over a recorded trace (`run --trace FILE`): play, pause, seek, step.
    Replay(replay::Args),
    /// Watch a remote tree over the Groot2 protocol (`hoi-bt run --groot`, BehaviorTree.CPP).
    #[cfg(feature = "groot2")]
    Monitor(monitor::Args),
    /// Make the simulated HOI data set (`--generate`) or train the HOI4ABOT model on it.
    Train(train::Args),
    /// Kinesthetic teaching in the simulator: guide the arm through waypoints, record the TCP.
    Teach(teach::Args),
    /// Serve the `stream` scene for hours under reloads and perception dropouts; one JSON result.
    Soak(soak::Args),
}

impl Command {
    /// Runs the subcommand. `Err` means invalid input (exit 2).
    pub fn run(self, app: &App) -> miette::Result<ExitCode> {
        match self {
            Command::Run(a) => run::run(a, app),
            Command::Validate(a) => validate::run(a, app),
            Command::Convert(a) => convert::run(a),
            Command::Nodes(a) => nodes::run(a, app),
            Command::Test(a) => test::run(a, app),
            Command::Bench(a) => bench::run(a, app),
            Command::Eval(args) => eval::run(args, app),
            Command::Fluency(args) => fluency::run(args),
            Command::Experiment(args) => experiment::run(args, app),
            Command::Skill(args) => skill::run(args),
            Command::Sim(args) => sim::run(args),
            Command::Scenario(args) => scenario::run(args),
            Command::Replay(args) => replay::run(args),
            #[cfg(feature = "groot2")]
            Command::Monitor(args) => monitor::run(args),
            Command::Train(args) => train::run(args, app),
            Command::Teach(args) => teach::run(&args),
            Command::Soak(args) => soak::run(args, app),
        }
    }
}

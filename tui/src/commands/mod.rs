//! One module per `hoi-bt` subcommand; each has an `Args` (clap) and a `run`.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::app::App;

pub mod eval;
pub mod fluency;

/// `hoi-bt`: author, run, inspect and test behavior trees that read human intention.
#[derive(Debug, Parser)]
#[command(name = "hoi-bt", version, about, long_about = None)]
pub struct Cli {
    /// The subcommand to run.
    #[command(subcommand)]
    pub command: Command,
}

/// Every subcommand of `hoi-bt`.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Evaluate HOI predictions: triplet mAP (Full / Rare / Non-Rare) and person-wise top-k.
    Eval(eval::Args),
    /// Fluency metrics of an activity log: H-IDLE, R-IDLE, C-ACT and F-DEL.
    Fluency(fluency::Args),
}

impl Command {
    /// Runs the subcommand. `Err` means invalid input (exit 2).
    pub fn run(self, app: &App) -> miette::Result<ExitCode> {
        let _ = app;
        match self {
            Command::Eval(args) => eval::run(args),
            Command::Fluency(args) => fluency::run(args),
        }
    }
}

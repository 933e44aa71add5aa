//! One module per `hoi-bt` subcommand; each has an `Args` (clap) and a `run`.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::app::App;

pub mod skill;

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
    /// Learn DMP skills from one demonstration and roll them out (`fit`, `rollout`).
    Skill(skill::Args),
}

impl Command {
    /// Runs the subcommand. `Err` means invalid input (exit 2).
    pub fn run(self, app: &App) -> miette::Result<ExitCode> {
        let _ = app;
        match self {
            Command::Skill(args) => skill::run(args),
        }
    }
}

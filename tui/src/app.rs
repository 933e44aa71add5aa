//! The library entry point behind the binary.

use std::process::ExitCode;

use clap::Parser;

use crate::commands::Cli;

/// The `hoi-bt` application: parse the command line and run one command.
#[derive(Default)]
pub struct App {}

impl App {
    /// An application with the built-in nodes registered.
    pub fn new() -> Self {
        Self::default()
    }

    /// Parses `std::env::args` and runs the command; returns the process exit status.
    pub fn run(self) -> ExitCode {
        let cli = Cli::parse();
        match cli.command.run(&self) {
            Ok(code) => code,
            Err(report) => {
                eprintln!("{report:?}");
                ExitCode::from(2)
            }
        }
    }
}

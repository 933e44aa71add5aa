//! The library entry point behind the binary: `hoi_bt::App::new().plugin(my_nodes).run()`.

use std::process::ExitCode;
use std::sync::Arc;

use bt_engine::{NodePlugin, Registry, RegistryError};
use clap::Parser;

use crate::commands::Cli;

type Plugin = Box<dyn Fn(&mut Registry) -> Result<(), RegistryError>>;

/// The `hoi-bt` application: the built-in nodes, the robot and perception nodes, and any
/// plugins a user adds; `run` parses the command line and runs one command.
pub struct App {
    plugins: Vec<Plugin>,
}

impl Default for App {
    fn default() -> Self {
        Self::new()
    }
}

impl App {
    /// An application with the built-in nodes and `hoi-nodes` registered.
    pub fn new() -> Self {
        App {
            plugins: vec![Box::new(hoi_nodes::plugin)],
        }
    }

    /// Adds a plugin: its nodes become available to every command.
    pub fn plugin<P: NodePlugin + 'static>(mut self, plugin: P) -> Self {
        self.plugins
            .push(Box::new(move |r: &mut Registry| plugin.register(r)));
        self
    }

    /// The registry with every plugin applied.
    pub fn registry(&self) -> Result<Arc<Registry>, RegistryError> {
        let mut r = Registry::with_builtins();
        for p in &self.plugins {
            p(&mut r)?;
        }
        Ok(Arc::new(r))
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

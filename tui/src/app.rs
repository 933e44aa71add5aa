//! The library entry point behind the binary: `hoi_bt::App::new().plugin(my_nodes).run()`.
//!
//! An [`App`] is the built-in registry plus the plugins added to it, and optionally a user's
//! perception source and robot driver for `hoi-bt run` over the simulated world. Every
//! command (`nodes`, `validate`, `test`, `run`, the inspector, …) sees the plugins' nodes.
//! A plugin whose registration fails (a duplicate name, an invalid port declaration) makes
//! [`App::run`] print the error as a diagnostic and exit 2 before any command runs.

use std::process::ExitCode;
use std::sync::Arc;

use bt_engine::{NodePlugin, Registry, RegistryError};
use clap::Parser;
use hoi_nodes::SharedRobot;
use hoi_perception::Perception;

use crate::commands::Cli;
use hoi_episode::{EpisodeConfig, PerceptionSpec, SimEpisode};

type Plugin = Box<dyn Fn(&mut Registry) -> Result<(), RegistryError>>;

/// Makes the perception source of one `hoi-bt run` episode from its configuration (scenario,
/// seed, rates); `Err` is a message for the user (the run exits 2).
pub type PerceptionFactory =
    Box<dyn Fn(&EpisodeConfig) -> Result<Box<dyn Perception>, String> + Send + Sync>;

/// Makes the robot one `hoi-bt run` episode's nodes command, given the episode's own
/// simulated robot (a driver may wrap it, or ignore it and drive real hardware); `Err` is a
/// message for the user (the run exits 2).
pub type RobotFactory =
    Box<dyn Fn(&EpisodeConfig, SharedRobot) -> Result<SharedRobot, String> + Send + Sync>;

/// A plugin's registration failed.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error("plugin `{plugin}` cannot register its nodes: {source}")]
#[diagnostic(
    code(hoi_bt::plugin),
    help(
        "node names are unique across all plugins and the built-ins (`hoi-bt nodes` lists \
         them); port names are unique per node, not reserved (`name`, `ID`, …), and a \
         default must parse as the port's type"
    )
)]
pub struct PluginError {
    /// The plugin's type name.
    pub plugin: &'static str,
    /// What the registry refused.
    #[source]
    pub source: RegistryError,
}

/// The `hoi-bt` application: the built-in nodes, the robot and perception nodes, and any
/// plugins a user adds; `run` parses the command line and runs one command.
pub struct App {
    plugins: Vec<(&'static str, Plugin)>,
    perception: Option<PerceptionFactory>,
    robot: Option<RobotFactory>,
}

impl Default for App {
    fn default() -> Self {
        Self::new()
    }
}

impl std::fmt::Debug for App {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("App")
            .field(
                "plugins",
                &self.plugins.iter().map(|(n, _)| *n).collect::<Vec<_>>(),
            )
            .field("perception", &self.perception.is_some())
            .field("robot", &self.robot.is_some())
            .finish()
    }
}

impl App {
    /// An application with the built-in nodes and `hoi-nodes` registered.
    pub fn new() -> Self {
        App {
            plugins: vec![("hoi_nodes::plugin", Box::new(hoi_nodes::plugin))],
            perception: None,
            robot: None,
        }
    }

    /// Adds a plugin: its nodes become available to every command.
    pub fn plugin<P: NodePlugin + 'static>(mut self, plugin: P) -> Self {
        self.plugins.push((
            std::any::type_name::<P>(),
            Box::new(move |r: &mut Registry| plugin.register(r)),
        ));
        self
    }

    /// Sets the perception source of `hoi-bt run` over the simulated world: it replaces the
    /// default source (`sim-model` or `sim-oracle`) and an explicit `--perception sim-oracle`
    /// (an explicit `--perception sim-model…`, `stream:…` or `replay:…` still wins).
    pub fn perception<F>(mut self, factory: F) -> Self
    where
        F: Fn(&EpisodeConfig) -> Result<Box<dyn Perception>, String> + Send + Sync + 'static,
    {
        self.perception = Some(Box::new(factory));
        self
    }

    /// Sets the robot driver of `hoi-bt run`: the robot nodes (`DmpSkill`, `Gripper`, a
    /// plugin's) command what `factory` returns, the `robot` trace events report its state and
    /// the safe hold stops its command. The simulated scene (humans, objects) still steps.
    pub fn robot<F>(mut self, factory: F) -> Self
    where
        F: Fn(&EpisodeConfig, SharedRobot) -> Result<SharedRobot, String> + Send + Sync + 'static,
    {
        self.robot = Some(Box::new(factory));
        self
    }

    /// The registry with every plugin applied.
    pub fn registry(&self) -> Result<Arc<Registry>, RegistryError> {
        self.checked_registry().map_err(|e| e.source)
    }

    /// The registry with every plugin applied; the error names the plugin that failed.
    pub fn checked_registry(&self) -> Result<Arc<Registry>, PluginError> {
        let mut r = Registry::with_builtins();
        for (name, p) in &self.plugins {
            p(&mut r).map_err(|source| PluginError {
                plugin: name,
                source,
            })?;
        }
        Ok(Arc::new(r))
    }

    /// Whether a perception source was set ([`App::perception`]).
    pub fn has_perception(&self) -> bool {
        self.perception.is_some()
    }

    /// Applies the user's perception source and robot driver (if any) to a new episode.
    pub fn customize_episode(
        &self,
        episode: SimEpisode,
        config: &EpisodeConfig,
    ) -> Result<SimEpisode, String> {
        let mut episode = episode;
        if let Some(make) = &self.perception {
            if config.perception == PerceptionSpec::SimOracle {
                episode = episode.with_perception(make(config)?);
            }
        }
        if let Some(make) = &self.robot {
            let robot = make(config, episode.robot_resource().handle())?;
            episode = episode.with_robot(robot);
        }
        Ok(episode)
    }

    /// Parses `std::env::args` and runs the command; returns the process exit status.
    pub fn run(self) -> ExitCode {
        self.run_from(std::env::args_os())
    }

    /// [`App::run`] over the given arguments (the first is the program's name).
    pub fn run_from<I, T>(self, args: I) -> ExitCode
    where
        I: IntoIterator<Item = T>,
        T: Into<std::ffi::OsString> + Clone,
    {
        if let Err(e) = self.checked_registry() {
            eprintln!("{:?}", miette::Report::new(e));
            return ExitCode::from(2);
        }
        let cli = match Cli::try_parse_from(args) {
            Ok(cli) => cli,
            Err(e) => e.exit(),
        };
        match cli.command.run(&self) {
            Ok(code) => code,
            Err(report) => {
                eprintln!("{report:?}");
                ExitCode::from(2)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bt_engine::{NodeManifest, PortSpec, Status};

    fn duplicate(r: &mut Registry) -> Result<(), RegistryError> {
        r.register(NodeManifest::condition_fn("DmpSkill", |_| {
            Ok(Status::Success)
        }))
    }

    fn bad_default(r: &mut Registry) -> Result<(), RegistryError> {
        r.register(
            NodeManifest::action_fn("Beep", |_| Ok(Status::Success))
                .port(PortSpec::input::<f64>("volume").default("loud")),
        )
    }

    #[test]
    fn a_plugin_that_fails_to_register_is_named_in_the_error() {
        let e = App::new().plugin(duplicate).checked_registry().unwrap_err();
        assert!(e.plugin.ends_with("duplicate"), "{}", e.plugin);
        assert_eq!(e.source, RegistryError::Duplicate("DmpSkill".into()));
        let e = App::new()
            .plugin(bad_default)
            .checked_registry()
            .unwrap_err();
        let text = format!("{:?}", miette::Report::new(e));
        assert!(
            text.contains("node `Beep` declares an invalid port `volume`"),
            "{text}"
        );
        assert!(text.contains("`loud`"), "{text}");
    }

    #[test]
    fn run_exits_2_on_a_failed_registration() {
        let code = App::new().plugin(bad_default).run_from(["hoi-bt", "nodes"]);
        assert_eq!(code, ExitCode::from(2));
    }

    #[test]
    fn plugin_nodes_reach_the_registry() {
        let ok = |r: &mut Registry| {
            r.register(NodeManifest::condition_fn("Always", |_| {
                Ok(Status::Success)
            }))
        };
        let r = App::new().plugin(ok).registry().unwrap();
        assert!(r.get("Always").is_some_and(|m| !m.builtin));
        assert!(r.get("DmpSkill").is_some());
    }
}

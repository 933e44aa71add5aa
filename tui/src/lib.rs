//! # hoi_bt — the application behind the `hoi-bt` binary
//!
//! Wires the crates together: the engine's registry with the robot and perception
//! nodes, one module per CLI command (`commands/`: parse, build the episode with
//! [`hoi_episode::EpisodeBuilder`], run, print), and the terminal inspector. The run loop and
//! the simulated world are the harness's, [`hoi_episode`] (re-exported as [`episode`]). A user's own binary with extra nodes is
//! `hoi_bt::App::new().plugin(my_nodes).run()`; [`prelude`] has what a plugin needs
//! (docs/plugins.md is the guide).
//!
//! Exit status of every command: 0 success, 1 the run or test failed, 2 invalid input.

pub mod app;
pub mod commands;
pub mod diagnostics;
pub mod flags;
pub mod inspector;
pub mod prelude;
pub mod progress;
pub mod signals;

pub use hoi_episode as episode;
pub use hoi_episode::{reload, run_loop};

pub use app::App;

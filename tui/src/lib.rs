//! # hoi_bt — the application behind the `hoi-bt` binary
//!
//! Wires the crates together: the engine's registry with the robot and perception
//! nodes, the run loop over the simulated world, one module per CLI command
//! (`commands/`), and the terminal inspector. A user's own binary with extra nodes is
//! `hoi_bt::App::new().plugin(my_nodes).run()`; [`prelude`] has what a plugin needs
//! (docs/plugins.md is the guide).
//!
//! Exit status of every command: 0 success, 1 the run or test failed, 2 invalid input.

pub mod app;
pub mod commands;
pub mod diagnostics;
pub mod episode;
pub mod inspector;
pub mod prelude;
pub mod progress;
pub mod reload;
pub mod run_loop;

pub use app::App;

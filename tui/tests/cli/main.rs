//! End-to-end tests of the `hoi-bt` binary and of the commands' library entry points: one test
//! binary (one link instead of one per file), a module per theme, as ripgrep lays out its
//! tests. Shared helpers are in [`util`]; fixtures are under `tui/tests/data/`.

// Helpers outside #[test] fns are test code too (clippy.toml allows these inside tests only).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod util;

mod bench_inspector;
mod decisions;
mod demos;
mod engine;
mod formats;
mod groot;
mod harness;
mod inspector_pty;
mod metrics;
#[cfg(feature = "groot2")]
mod monitor;
mod names;
mod reload;
mod replay;
mod safety;
mod scenario;
mod sim;
mod skill;
mod skill_eval;
mod soak;
mod stop_signals;
mod teach;
mod train;

//! # hoi_episode — the episode harness: one behavior tree run over one world
//!
//! An *episode* is a tree ticked on a simulated clock while a world is stepped between the
//! ticks. [`run_loop::RunLoop`] owns the tree and the clock (pacing, limits, hot reload through
//! [`reload`], the control channel the inspector steers); a [`run_loop::WorldStepper`] is the
//! world. [`sim::SimEpisode`] is the simulator's: its modules feed perception, measure object
//! poses, bring the robot to a safe hold, judge a served drink and keep the report.
//! [`builder::EpisodeBuilder`] assembles tree, world and loop in one place for `run`,
//! `experiment`, `skill eval`, `bench sim` and `train --generate`. [`trace`] holds the typed
//! `robot`/`scene`/`prediction`/`log` events (docs/trace.md) the writer and readers share.

pub mod builder;
pub mod perception;
pub mod reload;
pub mod robot_lock;
pub mod run_loop;
pub mod scenario;
pub mod sim;
pub mod trace;

pub use builder::{Episode, EpisodeBuilder, ServeNodes};
pub use perception::PerceptionSpec;
pub use run_loop::{Control, End, Gate, LoopState, RunConfig, RunLoop, StopSignal, WorldStepper};
pub use sim::{EpisodeConfig, EpisodeError, EpisodeReport, PourResult, SimEpisode};

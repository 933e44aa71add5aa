//! # hoi-perception — sensing human–object interactions
//!
//! What a collaborative robot knows about the people around it: HOI predictions
//! ("human 1 will be `next_to` cup 2 within 3 s, p = 0.71"), the tracked objects they
//! refer to, and the [`Perception`] sources that produce them: the simulator's [`oracle`]
//! (ground truth through a seeded noise model), a JSON [`stream`] from an external model
//! (schema: `docs/perception-stream.md`), and a [`replay`]ed log.
//!
//! This crate knows nothing of behavior trees: `hoi-nodes` binds it to the engine.

pub mod health;
pub mod ids;
pub mod interaction;
/// The HOI4ABOT model in candle (feature `model`).
#[cfg(feature = "model")]
pub mod model;
pub mod oracle;
pub mod prediction;
pub mod replay;
mod rng;
#[cfg(feature = "model")]
pub mod sim_model;
pub mod stream;
pub mod wire;

use std::time::Duration;

pub use health::{Health, HealthThresholds};
pub use ids::{IdError, ObjectInstance, TrackId};
pub use interaction::Interaction;
pub use oracle::{GroundTruth, Label, Oracle, OracleConfig, OracleSource};
pub use prediction::{HoiPrediction, ObjectPose, PerceptionFrame, TrackedObject};
pub use replay::ReplaySource;
pub use stream::{StreamAddr, StreamSource};
pub use wire::{StreamMessage, WireError};

/// A source of HOI predictions, stepped by the run loop at the perception rate.
pub trait Perception: Send {
    /// A short name for logs and summaries (`sim-oracle`, `stream:127.0.0.1:7000`, …).
    fn name(&self) -> String;

    /// One perception step at `now` (local, simulated clock): the latest prediction for
    /// every (human, object, predicate, horizon) and the latest pose of every object.
    /// Never blocks on I/O.
    fn step(&mut self, now: Duration) -> PerceptionFrame;

    /// The source's health at `now`, as of the last step ([`HealthThresholds`]).
    fn health(&self, now: Duration) -> Health;

    /// Counters of what the source received and rejected.
    fn stats(&self) -> SourceStats {
        SourceStats::default()
    }
}

/// What a source received and rejected so far.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct SourceStats {
    /// Messages (stream lines, log lines, oracle steps) accepted.
    pub messages: u64,
    /// Predictions accepted.
    pub predictions: u64,
    /// Lines that were not valid messages (skipped, never fatal).
    pub malformed: u64,
    /// Connections made (stream sources).
    pub connects: u64,
    /// Connections lost or ended (stream sources).
    pub disconnects: u64,
    /// The most recent problems (malformed lines with their line numbers, connection
    /// errors), newest last, at most [`SourceStats::RECENT`].
    pub recent_problems: Vec<String>,
}

impl SourceStats {
    /// How many problems `recent_problems` keeps.
    pub const RECENT: usize = 8;

    pub(crate) fn problem(&mut self, text: String) {
        if self.recent_problems.len() == Self::RECENT {
            self.recent_problems.remove(0);
        }
        self.recent_problems.push(text);
    }
}

//! Time as the engine sees it: an injected [`Clock`], never the wall clock.

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

/// A source of the current time. The simulator drives a [`SimClock`]; a real robot would
/// inject a monotonic wall clock.
pub trait Clock: Send + Sync {
    /// Time since the clock's epoch.
    fn now(&self) -> Duration;
}

/// A simulated clock advanced explicitly; clones share the same time.
#[derive(Debug, Clone, Default)]
pub struct SimClock {
    nanos: Arc<AtomicU64>,
}

impl SimClock {
    /// A clock at time zero.
    pub fn new() -> Self {
        Self::default()
    }

    /// Moves time forward by `dt`.
    pub fn advance(&self, dt: Duration) {
        let n = u64::try_from(dt.as_nanos()).unwrap_or(u64::MAX);
        self.nanos.fetch_add(n, Ordering::SeqCst);
    }

    /// The current time (also available through [`Clock::now`]).
    pub fn now_duration(&self) -> Duration {
        Duration::from_nanos(self.nanos.load(Ordering::SeqCst))
    }

    /// Sets the time.
    pub fn set(&self, t: Duration) {
        let n = u64::try_from(t.as_nanos()).unwrap_or(u64::MAX);
        self.nanos.store(n, Ordering::SeqCst);
    }
}

impl Clock for SimClock {
    fn now(&self) -> Duration {
        Duration::from_nanos(self.nanos.load(Ordering::SeqCst))
    }
}

/// How fast simulated time runs against the wall clock (`--speed X|max`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Speed {
    /// As fast as the CPU allows (the default for headless runs).
    Max,
    /// `X` simulated seconds per wall second (`1.0` for the inspector).
    Factor(f64),
}

impl Speed {
    /// How long the wall clock should take for `sim` simulated time, `None` for `Max`.
    pub fn wall_time_for(self, sim: Duration) -> Option<Duration> {
        match self {
            Speed::Max => None,
            Speed::Factor(x) => Some(Duration::from_secs_f64(sim.as_secs_f64() / x)),
        }
    }
}

impl fmt::Display for Speed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Speed::Max => f.write_str("max"),
            Speed::Factor(x) => write!(f, "{x}"),
        }
    }
}

/// A `--speed` value that is neither `max` nor a positive number.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{0}` is not a speed (expected `max` or a positive number such as 0.25 or 1.0)")]
pub struct ParseSpeedError(pub String);

impl FromStr for Speed {
    type Err = ParseSpeedError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if s.eq_ignore_ascii_case("max") {
            return Ok(Speed::Max);
        }
        match s.parse::<f64>() {
            Ok(x) if x.is_finite() && x > 0.0 => Ok(Speed::Factor(x)),
            _ => Err(ParseSpeedError(s.to_string())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sim_clock_is_shared_and_explicit() {
        let c = SimClock::new();
        let d = c.clone();
        c.advance(Duration::from_millis(20));
        assert_eq!(d.now(), Duration::from_millis(20));
    }

    #[test]
    fn speed_parses_and_paces() {
        assert_eq!("max".parse::<Speed>(), Ok(Speed::Max));
        assert_eq!("0.5".parse::<Speed>(), Ok(Speed::Factor(0.5)));
        assert!("0".parse::<Speed>().is_err() && "fast".parse::<Speed>().is_err());
        assert_eq!(
            Speed::Factor(2.0).wall_time_for(Duration::from_secs(1)),
            Some(Duration::from_millis(500))
        );
    }
}

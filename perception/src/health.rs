//! Source health: fresh, stale or lost.

use std::fmt;
use std::time::Duration;

/// How current a source's data is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Health {
    /// The last update is at most `stale_after` old.
    Fresh,
    /// The last update is older than `stale_after` but at most `lost_after`, or the source
    /// has disconnected recently.
    Stale,
    /// Nothing for longer than `lost_after`, or never anything: the run loop holds the robot.
    Lost,
}

impl Health {
    /// `fresh`, `stale` or `lost`.
    pub fn as_str(self) -> &'static str {
        match self {
            Health::Fresh => "fresh",
            Health::Stale => "stale",
            Health::Lost => "lost",
        }
    }
}

impl fmt::Display for Health {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// When a source turns stale and lost, measured on the local (simulated) clock from its last
/// update. Defaults: stale after 0.5 s (five missed steps at the default 10 Hz perception
/// rate), lost after 2 s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HealthThresholds {
    /// Age of the last update beyond which the source is stale.
    pub stale_after: Duration,
    /// Age of the last update beyond which the source is lost.
    pub lost_after: Duration,
}

impl Default for HealthThresholds {
    fn default() -> Self {
        HealthThresholds {
            stale_after: Duration::from_millis(500),
            lost_after: Duration::from_secs(2),
        }
    }
}

impl HealthThresholds {
    /// The health at `now` of a source last updated at `last_update` (`None`: never).
    pub fn classify(&self, last_update: Option<Duration>, now: Duration) -> Health {
        let Some(t) = last_update else {
            return Health::Lost;
        };
        let age = now.saturating_sub(t);
        if age <= self.stale_after {
            Health::Fresh
        } else if age <= self.lost_after {
            Health::Stale
        } else {
            Health::Lost
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thresholds_classify_by_age() {
        let h = HealthThresholds::default();
        let s = Duration::from_secs_f64;
        assert_eq!(h.classify(None, s(1.0)), Health::Lost);
        assert_eq!(h.classify(Some(s(1.0)), s(1.5)), Health::Fresh);
        assert_eq!(h.classify(Some(s(1.0)), s(1.6)), Health::Stale);
        assert_eq!(h.classify(Some(s(1.0)), s(3.0)), Health::Stale);
        assert_eq!(h.classify(Some(s(1.0)), s(3.1)), Health::Lost);
    }
}

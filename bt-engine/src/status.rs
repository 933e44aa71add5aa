//! The result of ticking a node.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// What a node reports when ticked (BehaviorTree.CPP's `NodeStatus`).
///
/// `Idle` is the state of a node that has not been ticked since it was last reset; a node
/// never *returns* `Idle`. `Skipped` is returned by a node whose pre-condition skipped it; the
/// node itself stays `Idle`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum Status {
    /// Not ticked since the last reset.
    #[default]
    Idle,
    /// Still working; tick again.
    Running,
    /// Finished and succeeded.
    Success,
    /// Finished and failed.
    Failure,
    /// Not executed because a pre-condition said so.
    Skipped,
}

impl Status {
    /// `Success` when `ok`, else `Failure` (a condition's answer).
    pub fn from_bool(ok: bool) -> Self {
        if ok { Status::Success } else { Status::Failure }
    }

    /// `Success` or `Failure`.
    pub fn is_completed(self) -> bool {
        matches!(self, Status::Success | Status::Failure)
    }

    /// `Running`, `Success` or `Failure` (BehaviorTree.CPP's `isStatusActive`).
    pub fn is_active(self) -> bool {
        matches!(self, Status::Running | Status::Success | Status::Failure)
    }

    /// The upper-case name used in traces and tree tests.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Idle => "IDLE",
            Status::Running => "RUNNING",
            Status::Success => "SUCCESS",
            Status::Failure => "FAILURE",
            Status::Skipped => "SKIPPED",
        }
    }

    /// Every status, in BehaviorTree.CPP's numbering order.
    pub const ALL: [Status; 5] = [
        Status::Idle,
        Status::Running,
        Status::Success,
        Status::Failure,
        Status::Skipped,
    ];
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A string that names no status.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{0}` is not a node status (expected IDLE, RUNNING, SUCCESS, FAILURE or SKIPPED)")]
pub struct ParseStatusError(pub String);

impl FromStr for Status {
    type Err = ParseStatusError;

    /// Accepts the upper-case names (as BehaviorTree.CPP writes them) and their lower-case forms.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim();
        Status::ALL
            .into_iter()
            .find(|st| st.as_str().eq_ignore_ascii_case(t))
            .ok_or_else(|| ParseStatusError(s.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_both_cases_and_rejects_others() {
        assert_eq!("SUCCESS".parse(), Ok(Status::Success));
        assert_eq!(" failure ".parse(), Ok(Status::Failure));
        assert!("DONE".parse::<Status>().is_err());
    }

    #[test]
    fn completed_and_active() {
        assert!(Status::Success.is_completed() && Status::Failure.is_completed());
        assert!(!Status::Running.is_completed());
        assert!(Status::Running.is_active() && !Status::Skipped.is_active());
    }
}

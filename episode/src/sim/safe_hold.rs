//! The safe hold: when the tree ends or perception is lost the tree is halted (each motion
//! decelerates) and, [`HALT_DECELERATION_S`] later, the robot's remaining arm command is stopped
//! so it holds its pose.

use std::time::Duration;

use hoi_nodes::motion::HALT_DECELERATION_S;
use hoi_robot::Robot;

/// Whether the robot is held, and since when.
#[derive(Debug, Clone, Default)]
pub struct SafeHold {
    /// `Some((due, reason))` while held; `due` is when the hold is applied (after the
    /// deceleration), `None` once it was.
    state: Option<(Option<Duration>, String)>,
}

impl SafeHold {
    /// Whether the robot is held (or about to be).
    pub fn is_held(&self) -> bool {
        self.state.is_some()
    }

    /// Starts a hold at `now` for `reason`; `false` when one is already on.
    pub fn start(&mut self, now: Duration, reason: String) -> bool {
        if self.state.is_some() {
            return false;
        }
        let at = now + Duration::from_secs_f64(HALT_DECELERATION_S);
        self.state = Some((Some(at), reason));
        true
    }

    /// Whether the hold is due at `now` and not yet applied; marks it applied.
    pub fn take_due(&mut self, now: Duration) -> bool {
        if let Some((due, _)) = &mut self.state
            && due.is_some_and(|at| now >= at)
        {
            *due = None;
            true
        } else {
            false
        }
    }

    /// Whether a hold is waiting to be applied (at any time); marks it applied.
    pub fn take_pending(&mut self) -> bool {
        match &mut self.state {
            Some((due @ Some(_), _)) => {
                *due = None;
                true
            }
            _ => false,
        }
    }

    /// Ends the hold: the tree commands the robot again.
    pub fn release(&mut self) {
        self.state = None;
    }
}

/// Stops the robot's active arm command so it holds its current pose.
pub fn hold_pose(robot: &mut (dyn Robot + Send)) {
    if let Some(h) = robot.state().active_arm_command {
        robot.stop(h);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hold_is_applied_once_after_the_deceleration() {
        let mut hold = SafeHold::default();
        assert!(hold.start(Duration::ZERO, "test".into()));
        assert!(!hold.start(Duration::ZERO, "again".into()));
        assert!(!hold.take_due(Duration::ZERO));
        let later = Duration::from_secs_f64(HALT_DECELERATION_S + 0.001);
        assert!(hold.take_due(later));
        assert!(!hold.take_due(later));
        assert!(hold.is_held());
        hold.release();
        assert!(!hold.is_held());
    }
}

//! The one way the harness locks the robot and the data it shares with the nodes.
//!
//! Poison policy: a poisoned robot lock means a node panicked mid-command (the engine catches
//! a node's panic and fails the node). The command it left may be half-issued, so
//! [`lock_robot`] clears the poison, stops the arm's active command — the robot holds its pose
//! — and hands out the guard; the tree then decides again at its next tick. Plain data (the
//! ground-truth log, the model's frame queue) has no such invariant: [`lock_data`] takes it
//! as it is.

use std::sync::{Mutex, MutexGuard};

use hoi_robot::Robot;

/// Locks a robot (the simulated world, or an `App`'s driver); on a poisoned lock the arm's
/// active command is stopped first (see the module documentation).
pub fn lock_robot<R: Robot + ?Sized>(robot: &Mutex<R>) -> MutexGuard<'_, R> {
    match robot.lock() {
        Ok(guard) => guard,
        Err(poisoned) => {
            robot.clear_poison();
            let mut guard = poisoned.into_inner();
            if let Some(active) = guard.state().active_arm_command {
                guard.stop(active);
            }
            guard
        }
    }
}

/// Locks plain shared data; a poisoned lock only means a panic elsewhere while it was held.
pub fn lock_data<T: ?Sized>(data: &Mutex<T>) -> MutexGuard<'_, T> {
    data.lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

#[cfg(test)]
mod tests {
    use std::sync::{Arc, Mutex};

    use hoi_robot::Robot;
    use hoi_sim::{SimConfig, SimWorld};

    use super::*;

    #[test]
    fn a_poisoned_robot_lock_is_cleared_and_the_robot_held() {
        let world = Arc::new(Mutex::new(SimWorld::new(SimConfig::default())));
        let w = Arc::clone(&world);
        let _ = std::thread::spawn(move || {
            let _guard = w.lock();
            panic!("a node panics while it holds the robot");
        })
        .join();
        assert!(world.is_poisoned());
        let guard = lock_robot(&world);
        assert!(guard.state().active_arm_command.is_none());
        drop(guard);
        assert!(!world.is_poisoned());
    }
}

//! Speed measurements for `hoi-bt bench sim`. The only place in this crate that reads the
//! wall clock: simulated time never depends on it.

use std::time::Instant;

use hoi_robot::{CommandOwner, ImpedanceTarget, Robot};

use crate::error::SimError;
use crate::pour::{PourOutcome, PourSetup, run_pour};
use crate::scenario::Scenario;
use crate::world::{SimConfig, SimWorld};

/// Result of a real-time-factor measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RtfMeasurement {
    /// Simulated seconds stepped.
    pub sim_s: f64,
    /// Wall seconds it took.
    pub wall_s: f64,
}

impl RtfMeasurement {
    /// Simulated seconds per wall second.
    pub fn rtf(&self) -> f64 {
        if self.wall_s > 0.0 {
            self.sim_s / self.wall_s
        } else {
            f64::INFINITY
        }
    }
}

/// `arm_rtf`: the bare arm under the impedance controller (no objects), moving through 10 cm
/// steps back and forth every second for `sim_s` simulated seconds.
pub fn arm_rtf(sim_s: f64) -> RtfMeasurement {
    let mut world = SimWorld::new(SimConfig::default());
    let home = world.tcp_pose();
    let owner = CommandOwner(0);
    let start = Instant::now();
    let seconds = sim_s.max(0.0).ceil() as u64;
    for s in 0..seconds {
        let mut goal = home;
        if s % 2 == 1 {
            goal.position.x += 0.1;
        }
        // The home pose and 10 cm in front of it are always reachable and in the workspace.
        let _ = world.command_arm(owner, ImpedanceTarget::pose(goal));
        world.run_for(1.0);
    }
    RtfMeasurement {
        sim_s: world.time_s(),
        wall_s: start.elapsed().as_secs_f64(),
    }
}

/// `pour_s`: wall seconds of the notes' 120° pour of 400 balls (1.5 s tilt, 2 s hold; scene
/// set-up included, and the liquid's settling too unless an earlier call in this process already
/// settled the same liquid), with its outcome.
pub fn pour_s() -> Result<(f64, PourOutcome), SimError> {
    let start = Instant::now();
    let outcome = run_pour(&PourSetup::default())?;
    Ok((start.elapsed().as_secs_f64(), outcome))
}

/// Simulated seconds per wall second of a whole built-in scenario episode (`duration_s`, world
/// construction included) with the arm holding its pose: humans, objects and a liquid that
/// sleeps because nobody moves the bottle. Not `scene_rtf`, whose episode includes the robot's
/// pour; that needs a skill driving the arm (the tree's job).
pub fn scenario_rtf(name: &str, seed: u64) -> Result<RtfMeasurement, SimError> {
    let scenario = Scenario::builtin(name)
        .and_then(Result::ok)
        .ok_or_else(|| SimError::UnknownObject(format!("scenario {name}")))?;
    let start = Instant::now();
    let mut world = SimWorld::from_scenario(
        &scenario,
        SimConfig {
            seed,
            ..SimConfig::default()
        },
    )?;
    world.run_for(scenario.duration_s);
    Ok(RtfMeasurement {
        sim_s: world.time_s(),
        wall_s: start.elapsed().as_secs_f64(),
    })
}

//! An example `hoi-bt` plugin: a condition, [`HumanLeftWithoutDrink`], that reads perception,
//! and a stateful action, [`Wave`], that waves the arm (docs/plugins.md walks through it).
//!
//! `trees/wave.xml` waits until a human who came to the table walks away without having held
//! a cup, then waves at them:
//!
//! ```text
//! cargo run -p plugin-wave -- run examples/plugin-wave/trees/wave.xml --headless \
//!     --scenario scenarios/approach-then-leave.yaml --particles 20
//! ```

use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::time::Duration;

use hoi_bt::prelude::*;
use nalgebra::Vector3;

/// The plugin author's guide (docs/plugins.md); its Rust blocks are this crate's doc tests.
#[doc = include_str!("../../../docs/plugins.md")]
pub mod guide {}

/// Registers [`HumanLeftWithoutDrink`] and [`Wave`].
pub struct WavePlugin;

impl NodePlugin for WavePlugin {
    fn register(&self, registry: &mut Registry) -> Result<(), RegistryError> {
        registry.register(human_left_without_drink_manifest())?;
        registry.register(wave_manifest())?;
        Ok(())
    }
}

/// `HumanLeftWithoutDrink`: SUCCESS once a human who was in the scene (perception had
/// predictions about them) is gone from it while perception is fresh, and never held a cup
/// (the detected `hold` confidence at horizon 0 never stayed at or above `threshold` for
/// `dwell` seconds); else FAILURE.
///
/// A condition has no side effects on the world; it remembers what it saw in its own state
/// (one instance per use in a tree).
#[derive(Debug, Default)]
pub struct HumanLeftWithoutDrink {
    /// Humans seen so far, by track id.
    seen: BTreeMap<u32, Seen>,
}

/// What the condition remembers of one human.
#[derive(Debug, Default, Clone, Copy)]
struct Seen {
    /// Since when (perception time) a hold has been detected without a break.
    hold_since: Option<Duration>,
    /// A hold lasted `dwell`: they took a cup.
    held: bool,
}

impl Condition for HumanLeftWithoutDrink {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let threshold: f64 = ctx.input("threshold")?;
        let dwell = Duration::from_secs_f64(ctx.input::<f64>("dwell")?.clamp(0.0, 3600.0));
        let state = ctx
            .resource::<PerceptionState>()
            .ok_or_else(|| NodeError::new("HumanLeftWithoutDrink needs the perception state"))?;
        if state.health != Health::Fresh {
            return Ok(Status::Failure);
        }
        let mut present = Vec::new();
        let mut holding = Vec::new();
        for p in &state.predictions {
            present.push(p.human.0);
            if p.object_class == "cup"
                && p.interaction == Interaction::Hold
                && p.horizon_s.abs() < 1e-9
                && p.confidence >= threshold
            {
                holding.push(p.human.0);
            }
        }
        for human in &present {
            let seen = self.seen.entry(*human).or_default();
            if holding.contains(human) {
                let since = *seen.hold_since.get_or_insert(state.time);
                seen.held |= state.time.saturating_sub(since) >= dwell;
            } else {
                seen.hold_since = None;
            }
        }
        let left_dry = self
            .seen
            .iter()
            .any(|(human, seen)| !seen.held && !present.contains(human));
        Ok(Status::from_bool(left_dry))
    }
}

/// The `HumanLeftWithoutDrink` manifest.
pub fn human_left_without_drink_manifest() -> NodeManifest {
    NodeManifest::condition("HumanLeftWithoutDrink", |_| {
        Ok(HumanLeftWithoutDrink::default())
    })
    .describe("SUCCESS once a human who was in the scene left it without having held a cup")
    .port(
        PortSpec::input::<f64>("threshold")
            .default("0.5")
            .description("confidence from which a detected `hold` of a cup counts"),
    )
    .port(
        PortSpec::input::<f64>("dwell")
            .default("0.5")
            .unit("s")
            .description("how long a detected hold must last to count as taking the cup, in s"),
    )
    .needs::<PerceptionState>()
}

/// `Wave`: waves the TCP side to side (along the world's y axis) around the pose it had when
/// the node started: an impedance target oscillating with `amplitude` (m) for `cycles`
/// periods of `period` (s), then back to the start pose; SUCCESS after the last period.
/// FAILURE when the robot refuses a target (safety) or another command took the arm.
///
/// The node owns its arm command (the owner is its uid); halting it sends a rest target at
/// the current TCP pose through that command — or, if refused, stops the command so the arm
/// holds — before `on_halted` returns, and changes nothing if another node's command has
/// already replaced it.
#[derive(Debug, Default)]
pub struct Wave {
    motion: Option<WaveMotion>,
}

/// One started wave.
#[derive(Debug, Clone, Copy)]
struct WaveMotion {
    handle: CommandHandle,
    start: Duration,
    center: Pose,
    amplitude: f64,
    period: f64,
    cycles: i64,
}

impl WaveMotion {
    /// The target `t` s after the start.
    fn target(&self, t: f64) -> ImpedanceTarget {
        let phase = (t / self.period).min(self.cycles as f64);
        let y = self.amplitude * (TAU * phase).sin();
        let mut pose = self.center;
        pose.position += Vector3::new(0.0, y, 0.0);
        ImpedanceTarget::pose(pose)
    }
}

fn robot(ctx: &Ctx<'_>) -> Result<SharedRobot, NodeError> {
    ctx.resource::<RobotResource>()
        .map(RobotResource::handle)
        .ok_or_else(|| NodeError::new("Wave needs the robot"))
}

fn lock(
    robot: &SharedRobot,
) -> Result<std::sync::MutexGuard<'_, dyn Robot + Send + 'static>, NodeError> {
    robot
        .lock()
        .map_err(|_| NodeError::new("the robot's lock is poisoned"))
}

impl StatefulAction for Wave {
    fn on_start(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let amplitude: f64 = ctx.input("amplitude")?;
        let period: f64 = ctx.input("period")?;
        let cycles: i64 = ctx.input("cycles")?;
        let stiffness: f64 = ctx.input("stiffness")?;
        if !(amplitude > 0.0 && amplitude <= 0.2) {
            return Err(NodeError::new(format!(
                "amplitude must be in (0, 0.2] m, not {amplitude}"
            )));
        }
        if !(period >= 0.5 && period.is_finite()) || cycles < 1 {
            return Err(NodeError::new(
                "period must be at least 0.5 s and cycles at least 1",
            ));
        }
        let robot = robot(ctx)?;
        let mut arm = lock(&robot)?;
        let center = arm.state().tcp;
        let target = ImpedanceTarget::pose(center).with_stiffness(CartesianStiffness {
            translational: stiffness,
            ..CartesianStiffness::default()
        });
        let owner = CommandOwner(u64::from(ctx.uid()));
        match arm.command_arm(owner, target) {
            Ok(handle) => {
                self.motion = Some(WaveMotion {
                    handle,
                    start: ctx.now(),
                    center,
                    amplitude,
                    period,
                    cycles,
                });
                Ok(Status::Running)
            }
            Err(refused) => {
                drop(arm);
                ctx.log(LogLevel::Warn, &format!("Wave refused: {refused}"));
                Ok(Status::Failure)
            }
        }
    }

    fn on_running(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let Some(motion) = self.motion else {
            return Err(NodeError::new("Wave ticked while not started"));
        };
        let t = (ctx.now().saturating_sub(motion.start)).as_secs_f64();
        let robot = robot(ctx)?;
        let sent = lock(&robot)?.update_arm(motion.handle, motion.target(t));
        match sent {
            Ok(true) if t >= motion.period * motion.cycles as f64 => {
                self.motion = None;
                Ok(Status::Success)
            }
            Ok(true) => Ok(Status::Running),
            Ok(false) => {
                self.motion = None;
                ctx.log(LogLevel::Warn, "Wave lost the arm to another command");
                Ok(Status::Failure)
            }
            Err(refused) => {
                self.motion = None;
                let _ = lock(&robot)?.stop(motion.handle);
                ctx.log(LogLevel::Warn, &format!("Wave refused: {refused}"));
                Ok(Status::Failure)
            }
        }
    }

    fn on_halted(&mut self, ctx: &mut Ctx<'_>) {
        let Some(motion) = self.motion.take() else {
            return;
        };
        let Ok(robot) = robot(ctx) else {
            return;
        };
        let Ok(mut arm) = lock(&robot) else {
            return;
        };
        let here = arm.state().tcp;
        // Rest where the arm is now; a replaced command (Ok(false)) is another node's arm.
        if arm
            .update_arm(motion.handle, ImpedanceTarget::pose(here))
            .is_err()
        {
            let _ = arm.stop(motion.handle);
        }
    }
}

/// The `Wave` manifest.
pub fn wave_manifest() -> NodeManifest {
    NodeManifest::stateful_default::<Wave>("Wave")
        .describe("waves the TCP side to side around its current pose, then returns there")
        .port(
            PortSpec::input::<f64>("amplitude")
                .default("0.08")
                .unit("m")
                .description("how far the target swings to each side, in m"),
        )
        .port(
            PortSpec::input::<f64>("period")
                .default("1.2")
                .unit("s")
                .description("duration of one swing there and back, in s"),
        )
        .port(
            PortSpec::input::<i64>("cycles")
                .default("2")
                .description("how many swings"),
        )
        .port(
            PortSpec::input::<f64>("stiffness")
                .default("400")
                .unit("N/m")
                .description("translational Cartesian stiffness during the wave, in N/m"),
        )
        .needs::<RobotResource>()
}

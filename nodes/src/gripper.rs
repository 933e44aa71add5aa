//! `Gripper`: open, close or grasp (DESIGN.md §4).
//!
//! `open`: SUCCESS once the fingers are within 1 mm of `width`. `close` / `grasp`: SUCCESS once
//! the robot reports a grasped object (its name goes to the `grasped` output); FAILURE when the
//! fingers closed on nothing (width below 1 mm) or nothing was grasped within `timeout`.
//! Halting stops this node's own gripper command only.

use std::time::Duration;

use bt_engine::event::LogLevel;
use bt_engine::{Ctx, NodeError, NodeManifest, NodeResult, PortSpec, StatefulAction, Status};
use hoi_robot::{CommandHandle, CommandOwner, CommandStatus, GripperCommand};

use crate::robot_resource::RobotResource;

/// Width within which an `open` counts as done, and below which a closed hand holds nothing (m).
const WIDTH_TOLERANCE_M: f64 = 0.001;

/// What the gripper should do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GripperAction {
    /// Open to `width`.
    Open,
    /// Close until the fingers stop.
    Close,
    /// Grasp an object about `width` wide with `force`.
    Grasp,
}

impl GripperAction {
    /// Parses `open`, `close` or `grasp`.
    pub fn parse(s: &str) -> Result<Self, String> {
        match s.trim() {
            "open" => Ok(Self::Open),
            "close" => Ok(Self::Close),
            "grasp" => Ok(Self::Grasp),
            other => Err(format!(
                "`{other}` is not a gripper action (expected open, close or grasp)"
            )),
        }
    }
}

/// The `Gripper` node.
pub struct Gripper {
    run: Option<(CommandHandle, GripperAction, f64, Duration, f64)>,
}

impl StatefulAction for Gripper {
    fn on_start(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        self.run = None;
        let action =
            GripperAction::parse(&ctx.input::<String>("action")?).map_err(NodeError::new)?;
        let width = ctx.input::<f64>("width")?;
        let force = ctx.input::<f64>("force")?;
        let timeout = ctx.input::<f64>("timeout")?;
        if !(timeout.is_finite() && timeout > 0.0) {
            return Err(NodeError::new(format!(
                "port `timeout`: {timeout} s must be finite and > 0"
            )));
        }
        let command = match action {
            GripperAction::Open => GripperCommand::Open { width },
            GripperAction::Close => GripperCommand::Close,
            GripperAction::Grasp => GripperCommand::Grasp { width, force },
        };
        let shared = ctx
            .resource::<RobotResource>()
            .map(RobotResource::handle)
            .ok_or_else(|| NodeError::new("no RobotResource in the tree's resources"))?;
        let issued = {
            let mut robot = shared
                .lock()
                .map_err(|_| NodeError::new("the robot's lock is poisoned"))?;
            robot.command_gripper(CommandOwner(u64::from(ctx.uid())), command)
        };
        match issued {
            Ok(handle) => {
                self.run = Some((handle, action, width, ctx.now(), timeout));
                Ok(Status::Running)
            }
            Err(reason) => {
                ctx.log(
                    LogLevel::Warn,
                    &format!("gripper command refused: {reason}"),
                );
                Ok(Status::Failure)
            }
        }
    }

    fn on_running(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let Some((handle, action, width, started, timeout)) = self.run else {
            return Ok(Status::Failure);
        };
        let shared = ctx
            .resource::<RobotResource>()
            .map(RobotResource::handle)
            .ok_or_else(|| NodeError::new("no RobotResource in the tree's resources"))?;
        let elapsed = ctx.now().saturating_sub(started).as_secs_f64();
        let (status, grasped, message) = {
            let mut robot = shared
                .lock()
                .map_err(|_| NodeError::new("the robot's lock is poisoned"))?;
            let state = robot.state();
            if robot.command_status(handle) != CommandStatus::Active {
                (
                    Status::Failure,
                    None,
                    Some("the gripper command was stopped or replaced"),
                )
            } else {
                match action {
                    GripperAction::Open
                        if (state.gripper_width - width).abs() <= WIDTH_TOLERANCE_M =>
                    {
                        (Status::Success, None, None)
                    }
                    GripperAction::Close | GripperAction::Grasp if state.grasped.is_some() => {
                        (Status::Success, state.grasped, None)
                    }
                    GripperAction::Close | GripperAction::Grasp
                        if state.gripper_width < WIDTH_TOLERANCE_M =>
                    {
                        robot.stop(handle);
                        (Status::Failure, None, Some("the fingers closed on nothing"))
                    }
                    _ if elapsed > timeout => {
                        robot.stop(handle);
                        (Status::Failure, None, Some("timed out"))
                    }
                    _ => (Status::Running, None, None),
                }
            }
        };
        if let Some(message) = message {
            ctx.log(LogLevel::Warn, message);
        }
        if status != Status::Running {
            self.run = None;
        }
        if let Some(name) = grasped {
            if ctx.port_key("grasped").is_some() {
                ctx.set_output("grasped", name)?;
            }
        }
        Ok(status)
    }

    fn on_halted(&mut self, ctx: &mut Ctx<'_>) {
        let Some((handle, ..)) = self.run.take() else {
            return;
        };
        if let Some(shared) = ctx.resource::<RobotResource>().map(RobotResource::handle)
            && let Ok(mut robot) = shared.lock()
        {
            robot.stop(handle);
        }
    }
}

/// The `Gripper` manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::stateful_action("Gripper", |config| {
        if let Some(Err(e)) = config.literal("action").map(GripperAction::parse) {
            return Err(e);
        }
        Ok(Gripper { run: None })
    })
    .describe("opens, closes or grasps; FAILURE if a close or grasp holds nothing")
    .port(
        PortSpec::input::<String>("action")
            .required()
            .description("`open`, `close` or `grasp`"),
    )
    .port(
        PortSpec::input::<f64>("width")
            .default("0.08")
            .unit("m")
            .description(
                "open: finger distance in m to open to; grasp: expected object width in m (±1 cm)",
            ),
    )
    .port(
        PortSpec::input::<f64>("force")
            .default("20")
            .unit("N")
            .description("grasp force in N"),
    )
    .port(
        PortSpec::input::<f64>("timeout")
            .default("2")
            .unit("s")
            .description("FAILURE when not done this many s after the start"),
    )
    .port(
        PortSpec::output::<String>("grasped")
            .description("on SUCCESS of close/grasp: the name of the grasped object"),
    )
    .needs::<RobotResource>()
}

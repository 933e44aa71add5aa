//! `DmpSkill` and `ImpedanceMove`: arm motions streamed as impedance setpoints (DESIGN.md §4).
//!
//! Both compute a trajectory when they start — from the TCP's current pose to `goal ⊗ offset`
//! (the offset is expressed in the goal's frame, e.g. a grasp pose relative to the bottle) — and
//! at every tick stream its sample at the time since the start as a *direct* setpoint with its
//! velocity fed forward, through the command handle they own. SUCCESS once the planned duration
//! has passed and the TCP is within `tolerance` (m) and `angle_tolerance` (rad) of the goal;
//! FAILURE on an unreachable goal, a refused command (safety), a command lost to a safety stop,
//! or `timeout`. With `hold` > 0, SUCCESS needs the TCP to stay within those tolerances for
//! `hold` seconds once reached (the node streams the goal meanwhile); leaving them is FAILURE.
//! After SUCCESS the arm keeps holding the goal until another command replaces it.
//!
//! The `outcome` output says how the motion ended: `reached` (reached within tolerance and
//! held), or why it failed — `goal unreachable`, `command refused`, `timed out`,
//! `left the goal`, `command stopped` (replaced or stopped by a safety stop) or
//! `setpoint refused`. A caller counts a motion as done only on that evidence (a tilt
//! that never reached its pose did not pour).
//!
//! A direct setpoint more than 2 cm from the controller's desired pose is refused by the robot
//! (a jump); when the first setpoint is refused for that reason (the previous command's desired
//! pose lies ahead of the TCP), the node starts with a filtered target at the current pose and
//! sends filtered targets until direct ones are accepted again.
//!
//! Halting (the engine's contract: the arm is commanded before `on_halted` returns) is a
//! planned deceleration: the node replaces its own setpoint by a filtered rest target at
//! `p + v·T/2` with zero desired velocity (`T` = 0.45 s, the stop of a constant deceleration
//! from the current TCP velocity `v`); the controller's target filter and damping bring the arm
//! to rest there. If another node's command has already replaced this one (BT.CPP starts the
//! new child before halting the old), the halt changes nothing. If the rest target is refused,
//! the node stops its command, and the robot holds the current pose.

use std::sync::Arc;
use std::time::Duration;

use bt_engine::event::LogLevel;
use bt_engine::{Ctx, NodeError, NodeManifest, NodeResult, PortSpec, StatefulAction, Status};
use hoi_robot::dmp::{CartesianDmp, CartesianRollout, Obstacle, ObstacleAvoidance};
use hoi_robot::{
    CartesianStiffness, CommandHandle, CommandOwner, CommandRefused, CommandStatus,
    ImpedanceTarget, Pose, Reachability,
};
use nalgebra::{UnitQuaternion, Vector3, Vector6};

use crate::hoi_condition::ObjectSelector;
use crate::instance_list::InstanceList;
use crate::perception_state::PerceptionState;
use crate::pose::PoseValue;
use crate::robot_resource::{RobotResource, SharedRobot, SkillLibrary, load_skill};

/// Time over which a halted motion decelerates to rest (s).
pub const HALT_DECELERATION_S: f64 = 0.45;

/// The `outcome` of a motion that reached its goal within tolerance (and held it).
pub const OUTCOME_REACHED: &str = "reached";
/// The `outcome` of a motion whose goal the robot cannot reach.
pub const OUTCOME_UNREACHABLE: &str = "goal unreachable";

/// A trajectory sampled at the time since its start.
enum Trajectory {
    Dmp(Box<CartesianRollout>),
    MinJerk {
        start: Pose,
        goal: Pose,
        duration: f64,
    },
}

impl Trajectory {
    /// Pose and twist `[v; ω]` at `t` s since the start (t is non-decreasing between calls).
    fn sample(&mut self, t: f64) -> Result<(Pose, Vector6<f64>), NodeError> {
        match self {
            Trajectory::Dmp(rollout) => {
                let s = if t > rollout.time() {
                    rollout
                        .advance_to(t)
                        .map_err(|e| NodeError::new(e.to_string()))?
                } else {
                    rollout.sample()
                };
                let mut twist = Vector6::zeros();
                twist.fixed_rows_mut::<3>(0).copy_from(&s.velocity);
                twist.fixed_rows_mut::<3>(3).copy_from(&s.angular_velocity);
                Ok((Pose::new(s.position, s.orientation), twist))
            }
            Trajectory::MinJerk {
                start,
                goal,
                duration,
            } => Ok(min_jerk(start, goal, *duration, t)),
        }
    }
}

/// The min-jerk straight-line pose (position lerp, orientation slerp) and twist at `t`.
pub fn min_jerk(start: &Pose, goal: &Pose, duration: f64, t: f64) -> (Pose, Vector6<f64>) {
    let tau = (t / duration).clamp(0.0, 1.0);
    let s = 10.0 * tau.powi(3) - 15.0 * tau.powi(4) + 6.0 * tau.powi(5);
    let ds = if (0.0..1.0).contains(&tau) {
        (30.0 * tau.powi(2) - 60.0 * tau.powi(3) + 30.0 * tau.powi(4)) / duration
    } else {
        0.0
    };
    let dp = goal.position - start.position;
    let dq = goal.orientation * start.orientation.inverse();
    let rotvec = dq.scaled_axis();
    let position = start.position + dp * s;
    let orientation = UnitQuaternion::from_scaled_axis(rotvec * s) * start.orientation;
    let mut twist = Vector6::zeros();
    twist.fixed_rows_mut::<3>(0).copy_from(&(dp * ds));
    twist.fixed_rows_mut::<3>(3).copy_from(&(rotvec * ds));
    (Pose::new(position, orientation), twist)
}

/// A motion in progress.
struct Run {
    trajectory: Trajectory,
    handle: CommandHandle,
    started: Duration,
    goal: Pose,
    duration: f64,
    timeout: f64,
    tolerance: f64,
    angle_tolerance: f64,
    stiffness: CartesianStiffness,
    /// Seconds the goal must be held once reached.
    hold: f64,
    /// When the TCP was first within tolerance after the planned duration (s since start).
    reached_at: Option<f64>,
}

/// What the motion nodes share: reading the common ports, starting, streaming, halting.
struct MotionCore {
    run: Option<Run>,
    /// How the last motion ended, until written to the `outcome` port.
    outcome: Option<&'static str>,
}

/// Ports common to both motion nodes.
struct CommonInputs {
    goal: Pose,
    duration: Option<f64>,
    timeout: Option<f64>,
    tolerance: f64,
    angle_tolerance: f64,
    stiffness: CartesianStiffness,
    hold: f64,
}

fn positive(name: &str, v: f64) -> Result<f64, NodeError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(NodeError::new(format!(
            "port `{name}`: {v} must be finite and > 0"
        )))
    }
}

fn robot(ctx: &Ctx<'_>) -> Result<SharedRobot, NodeError> {
    ctx.resource::<RobotResource>()
        .map(RobotResource::handle)
        .ok_or_else(|| NodeError::new("no RobotResource in the tree's resources"))
}

fn lock(
    robot: &SharedRobot,
) -> Result<std::sync::MutexGuard<'_, dyn hoi_robot::Robot + Send + 'static>, NodeError> {
    robot
        .lock()
        .map_err(|_| NodeError::new("the robot's lock is poisoned (a panic while held)"))
}

fn owner(ctx: &Ctx<'_>) -> CommandOwner {
    CommandOwner(u64::from(ctx.uid()))
}

fn read_common(ctx: &Ctx<'_>) -> Result<CommonInputs, NodeError> {
    let goal = ctx.input::<PoseValue>("goal")?.0;
    let offset = ctx
        .try_input::<PoseValue>("offset")?
        .map_or_else(Pose::identity, |p| p.0);
    let goal = Pose::from_isometry(&(goal.to_isometry() * offset.to_isometry()));
    let duration = match ctx.try_input::<f64>("duration")? {
        Some(v) => Some(positive("duration", v)?),
        None => None,
    };
    let timeout = match ctx.try_input::<f64>("timeout")? {
        Some(v) => Some(positive("timeout", v)?),
        None => None,
    };
    let tolerance = positive("tolerance", ctx.input::<f64>("tolerance")?)?;
    let hold = ctx.input::<f64>("hold")?;
    if !(hold.is_finite() && hold >= 0.0) {
        return Err(NodeError::new(format!(
            "port `hold`: {hold} s must be finite and ≥ 0"
        )));
    }
    let angle_tolerance = positive("angle_tolerance", ctx.input::<f64>("angle_tolerance")?)?;
    let translational = ctx.input::<f64>("stiffness")?;
    let rotational = ctx.input::<f64>("rotational_stiffness")?;
    if !(translational.is_finite()
        && translational >= 0.0
        && rotational.is_finite()
        && rotational >= 0.0)
    {
        return Err(NodeError::new(format!(
            "stiffness {translational} N/m, {rotational} Nm/rad: expected finite values ≥ 0"
        )));
    }
    Ok(CommonInputs {
        goal,
        duration,
        timeout,
        tolerance,
        angle_tolerance,
        stiffness: CartesianStiffness {
            translational,
            rotational,
        },
        hold,
    })
}

fn target(pose: Pose, twist: Vector6<f64>, stiffness: CartesianStiffness) -> ImpedanceTarget {
    ImpedanceTarget::pose(pose)
        .with_velocity(twist)
        .with_stiffness(stiffness)
        .direct()
}

/// A filtered stand-in for a direct setpoint the robot refused as a jump.
fn filtered(mut t: ImpedanceTarget) -> ImpedanceTarget {
    t.direct = false;
    t.velocity = None;
    t
}

impl MotionCore {
    fn new() -> Self {
        Self {
            run: None,
            outcome: None,
        }
    }

    /// Writes the last motion's outcome to the `outcome` port, if connected.
    fn report(&mut self, ctx: &mut Ctx<'_>) -> Result<(), NodeError> {
        if let Some(outcome) = self.outcome.take()
            && ctx.port_key("outcome").is_some()
        {
            ctx.set_output("outcome", bt_engine::Value::str(outcome))?;
        }
        Ok(())
    }

    /// Starts a motion toward `inputs.goal`; `make` builds the trajectory from the current
    /// TCP pose and the goal, returning it with its duration.
    fn start(
        &mut self,
        ctx: &mut Ctx<'_>,
        inputs: CommonInputs,
        make: impl FnOnce(&Pose, &Pose) -> Result<(Trajectory, f64), NodeError>,
    ) -> NodeResult {
        self.run = None;
        self.outcome = None;
        let shared = robot(ctx)?;
        let owner = owner(ctx);
        let refused = {
            let mut robot = lock(&shared)?;
            let reach = robot.reachability(&inputs.goal);
            if let Reachability::Unreachable(reason) = reach {
                self.outcome = Some(OUTCOME_UNREACHABLE);
                Some(format!("{OUTCOME_UNREACHABLE}: {reason}"))
            } else {
                let start = robot.state().tcp;
                let (mut trajectory, duration) = make(&start, &inputs.goal)?;
                let (pose, _) = trajectory.sample(0.0)?;
                let mut first = target(pose, Vector6::zeros(), inputs.stiffness);
                // The nullspace term pulls toward the goal's posture (the inverse kinematics
                // nearest the current one), not the posture the controller started in: a
                // far-away nullspace posture leaks through the damped projector and holds the
                // TCP off its goal (measured: 7 mm and 0.074 rad at rest after grab_bottle).
                if let Reachability::Reachable(q_goal) = reach {
                    first = first.with_nullspace_posture(q_goal);
                }
                let issued = match robot.command_arm(owner, first) {
                    Err(CommandRefused::SetpointJump { .. }) => {
                        robot.command_arm(owner, filtered(first))
                    }
                    other => other,
                };
                match issued {
                    Ok(handle) => {
                        self.run = Some(Run {
                            trajectory,
                            handle,
                            started: ctx.now(),
                            goal: inputs.goal,
                            duration,
                            timeout: inputs.timeout.unwrap_or(duration + 3.0 + inputs.hold),
                            tolerance: inputs.tolerance,
                            angle_tolerance: inputs.angle_tolerance,
                            stiffness: inputs.stiffness,
                            hold: inputs.hold,
                            reached_at: None,
                        });
                        None
                    }
                    Err(reason) => {
                        self.outcome = Some("command refused");
                        Some(format!("command refused: {reason}"))
                    }
                }
            }
        };
        match refused {
            Some(message) => {
                ctx.log(LogLevel::Warn, &message);
                Ok(Status::Failure)
            }
            None => Ok(Status::Running),
        }
    }

    fn running(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let Some(run) = self.run.as_mut() else {
            return Ok(Status::Failure);
        };
        let shared = robot(ctx)?;
        let t = ctx.now().saturating_sub(run.started).as_secs_f64();
        let failure = {
            let mut robot = lock(&shared)?;
            if robot.command_status(run.handle) != CommandStatus::Active {
                Some((
                    "command stopped",
                    "the arm command was stopped or replaced".to_owned(),
                ))
            } else if t > run.timeout {
                let tcp = robot.state().tcp;
                robot.stop(run.handle);
                Some((
                    "timed out",
                    format!(
                        "timed out after {:.3} s, {:.4} m and {:.4} rad from the goal",
                        run.timeout,
                        (tcp.position - run.goal.position).norm(),
                        tcp.angle_to(&run.goal)
                    ),
                ))
            } else {
                let state = robot.state();
                let err = (state.tcp.position - run.goal.position).norm();
                let angle = state.tcp.angle_to(&run.goal);
                let within = err <= run.tolerance && angle <= run.angle_tolerance;
                if t >= run.duration && within {
                    let since = *run.reached_at.get_or_insert(t);
                    let hold = target(run.goal, Vector6::zeros(), run.stiffness);
                    // Holding the goal exactly; a refused hold keeps the last setpoint.
                    let _ = robot.update_arm(run.handle, hold);
                    if t - since + 1e-9 < run.hold {
                        return Ok(Status::Running);
                    }
                    drop(robot);
                    self.run = None;
                    self.outcome = Some(OUTCOME_REACHED);
                    return Ok(Status::Success);
                }
                if run.reached_at.is_some() {
                    robot.stop(run.handle);
                    Some((
                        "left the goal",
                        format!(
                            "left the goal while holding it: {err:.4} m and {angle:.4} rad from it \
                             (tolerance {} m, {} rad)",
                            run.tolerance, run.angle_tolerance
                        ),
                    ))
                } else {
                    let (pose, twist) = run.trajectory.sample(t)?;
                    let next = target(pose, twist, run.stiffness);
                    let sent = match robot.update_arm(run.handle, next) {
                        Err(CommandRefused::SetpointJump { .. }) => {
                            robot.update_arm(run.handle, filtered(next))
                        }
                        other => other,
                    };
                    match sent {
                        Ok(true) => None,
                        Ok(false) => {
                            Some(("command stopped", "the arm command was replaced".to_owned()))
                        }
                        Err(reason) => {
                            robot.stop(run.handle);
                            Some(("setpoint refused", format!("setpoint refused: {reason}")))
                        }
                    }
                }
            }
        };
        match failure {
            Some((outcome, message)) => {
                self.run = None;
                self.outcome = Some(outcome);
                ctx.log(LogLevel::Warn, &message);
                Ok(Status::Failure)
            }
            None => Ok(Status::Running),
        }
    }

    fn halted(&mut self, ctx: &mut Ctx<'_>) {
        let Some(run) = self.run.take() else {
            return;
        };
        let Ok(shared) = robot(ctx) else {
            return;
        };
        let Ok(mut robot) = lock(&shared) else {
            return;
        };
        let state = robot.state();
        let v: Vector3<f64> = state.tcp_twist.fixed_rows::<3>(0).into();
        let w: Vector3<f64> = state.tcp_twist.fixed_rows::<3>(3).into();
        let half = HALT_DECELERATION_S / 2.0;
        let rest = Pose::new(
            state.tcp.position + v * half,
            UnitQuaternion::from_scaled_axis(w * half) * state.tcp.orientation,
        );
        let rest_target = ImpedanceTarget::pose(rest).with_stiffness(run.stiffness);
        match robot.update_arm(run.handle, rest_target) {
            Ok(_) => {}
            Err(_) => {
                robot.stop(run.handle);
            }
        }
    }
}

/// `DmpSkill`: runs a named skill (a Cartesian DMP) from the current TCP pose to a goal.
pub struct DmpSkill {
    library: SkillLibrary,
    /// The skill, loaded when the tree is built (a literal `skill`) or at the first start.
    skill: Option<(String, Arc<CartesianDmp>)>,
    core: MotionCore,
}

impl DmpSkill {
    fn skill(&mut self, ctx: &Ctx<'_>) -> Result<Arc<CartesianDmp>, NodeError> {
        let name = ctx.input::<String>("skill")?;
        if let Some((loaded, dmp)) = &self.skill
            && *loaded == name
        {
            return Ok(Arc::clone(dmp));
        }
        let dmp = Arc::new(
            load_skill(&self.library.dir, &name).map_err(|e| NodeError::new(e.to_string()))?,
        );
        self.skill = Some((name, Arc::clone(&dmp)));
        Ok(dmp)
    }
}

/// The obstacles a `DmpSkill` keeps clear of: the tracked objects its `avoid` selects, but
/// those in `avoid_except`, each a vertical capsule from its pose up `avoid_height` with
/// radius `avoid_radius`; `None` when `avoid` is unset.
fn read_avoidance(ctx: &Ctx<'_>) -> Result<Option<ObstacleAvoidance>, NodeError> {
    let Some(selector) = ctx.try_input::<String>("avoid")? else {
        return Ok(None);
    };
    if selector.trim().is_empty() {
        return Ok(None);
    }
    let selector = ObjectSelector::parse(&selector).map_err(NodeError::new)?;
    let except = ctx
        .try_input::<InstanceList>("avoid_except")?
        .unwrap_or_default();
    let radius = ctx.input::<f64>("avoid_radius")?;
    let height = ctx.input::<f64>("avoid_height")?;
    let clearance = ctx.input::<f64>("clearance")?;
    for (name, v) in [
        ("avoid_radius", radius),
        ("avoid_height", height),
        ("clearance", clearance),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(NodeError::new(format!(
                "port `{name}`: {v} m must be finite and ≥ 0"
            )));
        }
    }
    let Some(state) = ctx.resource::<PerceptionState>() else {
        return Ok(None);
    };
    let obstacles = state
        .objects
        .iter()
        .filter(|o| {
            let selected = match &selector {
                ObjectSelector::Any => true,
                ObjectSelector::Class(c) => &o.instance.class == c,
                ObjectSelector::Instance(i) => &o.instance == i,
            };
            selected && !except.contains(&o.instance)
        })
        .map(|o| {
            let p = o.pose.position;
            Obstacle::vertical(p.x, p.y, p.z, p.z + height, radius)
        })
        .collect();
    let body = match ctx.try_input::<String>("avoid_body")? {
        Some(text) => {
            parse_points(&text).map_err(|e| NodeError::new(format!("port `avoid_body`: {e}")))?
        }
        None => Vec::new(),
    };
    Ok(Some(
        ObstacleAvoidance::new(obstacles, clearance).with_body(body),
    ))
}

/// Parses `x,y,z;x,y,z` (m) into points; the empty string is none.
fn parse_points(text: &str) -> Result<Vec<Vector3<f64>>, String> {
    text.split(';')
        .map(str::trim)
        .filter(|p| !p.is_empty())
        .map(|p| {
            let v: Vec<f64> = p
                .split(',')
                .map(|c| c.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|_| {
                    format!("`{p}` is not a point (expected `x,y,z` in m, points separated by `;`)")
                })?;
            match v[..] {
                [x, y, z] if v.iter().all(|c| c.is_finite() && c.abs() <= 2.0) => {
                    Ok(Vector3::new(x, y, z))
                }
                [_, _, _] => Err(format!(
                    "`{p}`: each coordinate must be finite and within 2 m of the TCP"
                )),
                _ => Err(format!(
                    "`{p}` has {} coordinates (expected `x,y,z` in m)",
                    v.len()
                )),
            }
        })
        .collect()
}

impl StatefulAction for DmpSkill {
    fn on_start(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let dmp = self.skill(ctx)?;
        let inputs = read_common(ctx)?;
        let avoidance = read_avoidance(ctx)?;
        let duration = inputs.duration.unwrap_or_else(|| dmp.duration());
        let status = self.core.start(ctx, inputs, |start, goal| {
            let mut rollout = dmp
                .execute(&start.to_isometry(), &goal.to_isometry(), duration)
                .map_err(|e| NodeError::new(e.to_string()))?;
            if let Some(a) = avoidance {
                rollout = rollout.with_avoidance(a);
            }
            Ok((Trajectory::Dmp(Box::new(rollout)), duration))
        });
        self.core.report(ctx)?;
        status
    }

    fn on_running(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let status = self.core.running(ctx);
        self.core.report(ctx)?;
        status
    }

    fn on_halted(&mut self, ctx: &mut Ctx<'_>) {
        self.core.halted(ctx);
    }
}

/// `ImpedanceMove`: a straight Cartesian move with min-jerk timing.
pub struct ImpedanceMove {
    core: MotionCore,
}

impl StatefulAction for ImpedanceMove {
    fn on_start(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let inputs = read_common(ctx)?;
        let duration = inputs.duration.unwrap_or(2.0);
        let status = self.core.start(ctx, inputs, |start, goal| {
            Ok((
                Trajectory::MinJerk {
                    start: *start,
                    goal: *goal,
                    duration,
                },
                duration,
            ))
        });
        self.core.report(ctx)?;
        status
    }

    fn on_running(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let status = self.core.running(ctx);
        self.core.report(ctx)?;
        status
    }

    fn on_halted(&mut self, ctx: &mut Ctx<'_>) {
        self.core.halted(ctx);
    }
}

fn common_ports(manifest: NodeManifest) -> NodeManifest {
    manifest
        .port(
            PortSpec::input::<PoseValue>("goal")
                .required()
                .unit("m")
                .description(
                    "goal frame `x;y;z;qw;qx;qy;qz` (position in m, world frame), e.g. {cup_pose}",
                ),
        )
        .port(
            PortSpec::input::<PoseValue>("offset")
                .default("0;0;0;1;0;0;0")
                .unit("m")
                .description(
                    "TCP pose in the goal's frame (position in m): the TCP goes to goal ⊗ offset",
                ),
        )
        .port(PortSpec::input::<f64>("timeout").unit("s").description(
            "FAILURE when not done this many s after the start (default: duration + 3 s + hold)",
        ))
        .port(
            PortSpec::input::<f64>("tolerance")
                .default("0.01")
                .unit("m")
                .description("SUCCESS when the TCP is within this distance in m of the goal"),
        )
        .port(
            PortSpec::input::<f64>("angle_tolerance")
                .default("0.05")
                .unit("rad")
                .description(
                    "SUCCESS needs the TCP orientation within this angle in rad of the goal's",
                ),
        )
        .port(
            PortSpec::input::<f64>("hold")
                .default("0")
                .unit("s")
                .description(
                    "once reached, the TCP must stay within the tolerances this many s before \
                     SUCCESS (the goal is held meanwhile); leaving them is FAILURE",
                ),
        )
        .port(PortSpec::output::<String>("outcome").description(
            "how the motion ended: `reached`, or why it failed (`goal unreachable`, \
                     `command refused`, `timed out`, `left the goal`, `command stopped`, \
                     `setpoint refused`)",
        ))
        .port(
            PortSpec::input::<f64>("stiffness")
                .default("400")
                .unit("N/m")
                .description("translational Cartesian stiffness in N/m during the motion"),
        )
        .port(
            PortSpec::input::<f64>("rotational_stiffness")
                .default("20")
                .unit("Nm/rad")
                .description("rotational Cartesian stiffness in Nm/rad during the motion"),
        )
        .needs::<RobotResource>()
}

/// The `DmpSkill` manifest.
pub fn dmp_skill_manifest() -> NodeManifest {
    let manifest = NodeManifest::stateful_action("DmpSkill", |config| {
        let library = config
            .resources
            .get::<SkillLibrary>()
            .cloned()
            .unwrap_or_default();
        let skill = match config.literal("skill") {
            Some(name) => {
                let name = name.trim().to_owned();
                let dmp = load_skill(&library.dir, &name).map_err(|e| e.to_string())?;
                Some((name, Arc::new(dmp)))
            }
            None => None,
        };
        Ok(DmpSkill {
            library,
            skill,
            core: MotionCore::new(),
        })
    })
    .describe("runs a skill (a DMP learned from one demonstration) from the current TCP pose to goal ⊗ offset")
    .port(
        PortSpec::input::<String>("skill")
            .required()
            .description("skill name: skills/NAME.json, or fitted from skills/NAME.csv when the tree is built"),
    )
    .port(
        PortSpec::input::<f64>("duration")
            .unit("s")
            .description("duration of the motion in s (default: the demonstration's)"),
    )
    .port(PortSpec::input::<String>("avoid").description(
        "tracked objects to keep clear of (a class such as `cup`, an instance, or `*`), from \
         perception's object poses when the motion starts (unset: none; the path is the \
         skill's own)",
    ))
    .port(PortSpec::input::<InstanceList>("avoid_except").description(
        "instances `avoid` leaves out, e.g. the target {cup} (`cup#2`; unset: none)",
    ))
    .port(
        PortSpec::input::<f64>("avoid_radius")
            .default("0.08")
            .unit("m")
            .description(
                "radius in m around each avoided object's vertical axis that the TCP stays out \
                 of (the object's radius plus the carried object's)",
            ),
    )
    .port(
        PortSpec::input::<f64>("avoid_height")
            .default("0.15")
            .unit("m")
            .description(
                "height in m above each avoided object's pose that the keep-out capsule's axis \
                 reaches (the object's height plus what hangs below the TCP)",
            ),
    )
    .port(
        PortSpec::input::<f64>("clearance")
            .default("0.02")
            .unit("m")
            .description("distance in m the TCP keeps from every keep-out capsule"),
    )
    .port(PortSpec::input::<String>("avoid_body").unit("m").description(
        "points on what the hand holds, in the TCP's frame (m), kept out of the capsules like \
         the TCP, placed with the path's orientation at each step: `x,y,z;x,y,z` (e.g. a held \
         bottle's bottom; unset: the TCP only)",
    ));
    common_ports(manifest)
}

/// The `ImpedanceMove` manifest.
pub fn impedance_move_manifest() -> NodeManifest {
    let manifest = NodeManifest::stateful_action("ImpedanceMove", |_| {
        Ok(ImpedanceMove {
            core: MotionCore::new(),
        })
    })
    .describe("moves the TCP in a straight line with min-jerk timing to goal ⊗ offset")
    .port(
        PortSpec::input::<f64>("duration")
            .default("2")
            .unit("s")
            .description("duration of the move in s"),
    );
    common_ports(manifest)
}

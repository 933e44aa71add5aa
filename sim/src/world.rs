//! [`SimWorld`]: the rapier world stepped at 1 kHz with the Panda torque-controlled by
//! [`ImpedanceController`], implementing [`Robot`].
//!
//! Each tick: read `q`, `q̇` from the multibody, compute the controller's torques, apply each
//! joint torque `τ_i` as `+τ_i·axis` on link `i` and `−τ_i·axis` on its parent (user torques are
//! reset first: rapier keeps them across steps), then step. No joint motor is used. Joint damping
//! is rapier's default 0.1 Nm·s/rad per joint; the arm links have `gravity_scale(0)`, the ideal
//! gravity compensation of the real arm. The solver is rapier's sequential one (the `parallel`
//! feature stays off), so the same inputs give bit-identical trajectories.

use hoi_robot::command::CommandChannel;
use hoi_robot::impedance::ImpedanceOutput;
use hoi_robot::kinematics::{JointVector, Matrix6x7, PANDA_DOF, PandaKinematics, panda_home};
use hoi_robot::{
    CommandBook, CommandHandle, CommandOwner, CommandRefused, CommandStatus, GripperCommand,
    ImpedanceController, ImpedanceParams, ImpedanceTarget, Payload, Pose, Reachability, Robot,
    RobotState, SafetyEvent, SafetyLimits, StopOutcome,
};
use nalgebra::{Isometry3, Vector3};
use rapier3d::prelude::*;

use crate::camera::{
    EntityObservation, Observation, PinholeCamera, appearance_id, class_of, cylinder_outline,
};
use crate::convert::{from_glam, pose_from_rapier, pose_to_rapier, to_glam};
use crate::error::SimError;
use crate::gripper::{GRASP_WIDTH_TOLERANCE, GRIPPER_MAX_WIDTH, GRIPPER_SPEED, encloses};
use crate::human::{
    Activity, ActivityInterval, ActivityLog, GRAB_REACH, HAND_RADIUS, Human, HumanAction,
    TORSO_HEIGHT, TORSO_RADIUS,
};
use crate::labels::{ForecastObject, HoiLabel, PoseFeatures, labels_of};
use crate::liquid::{Liquid, LiquidSpec, insert_particles, particle_position, settled_layout};
use crate::objects::{
    CylinderSpec, ObjectMotion, SimObject, body_pose, insert_cylinder, insert_table,
};
use crate::panda_model::{PandaHandles, build_panda};
use crate::scenario::Scenario;

/// Control and physics step (s): 1 kHz, the Franka's control rate.
pub const SIM_DT: f64 = 0.001;

/// How long a scenario's liquid settles before it is placed (s).
pub const LIQUID_SETTLE_S: f64 = 1.0;

/// Most safety events kept between two drains (older ones are counted, not kept).
const MAX_PENDING_EVENTS: usize = 4096;

/// Tilt of a container's axis from the vertical beyond which the balls frozen in it wake (rad):
/// 30°. Below it the settled, frictionless pile only leans against the wall; it reaches the
/// mouth of the filled bottle only past about 60°.
pub const LIQUID_WAKE_TILT_RAD: f64 = std::f64::consts::PI / 6.0;

/// Tilt from the vertical under which balls that came to rest in a container freeze again
/// (rad): 15°, half the wake tilt so that a container near the threshold does not flip.
pub const LIQUID_FREEZE_TILT_RAD: f64 = std::f64::consts::PI / 12.0;

/// Speed relative to their container under which balls count as at rest (m/s).
pub const LIQUID_FREEZE_SPEED: f64 = 0.02;

/// Ticks between two checks for liquid at rest (100: 10 Hz); balls freeze when two checks in a
/// row find every free ball in the container's intake at rest.
const LIQUID_FREEZE_CHECK_TICKS: u64 = 100;

/// How far above a container's rim its intake reaches (m): a free ball in the intake (the
/// interior, extended this far up) wakes the balls frozen in the container before it lands.
const LIQUID_INTAKE_ABOVE_RIM: f64 = 0.02;

/// Angle between a pose's z axis and the world's vertical (rad).
fn tilt_from_vertical(pose: &Isometry3<f64>) -> f64 {
    (pose.rotation * Vector3::z()).z.clamp(-1.0, 1.0).acos()
}

/// Whether `local` (a container's body frame) lies in the container's intake: its interior,
/// extended [`LIQUID_INTAKE_ABOVE_RIM`] above the rim.
fn in_intake(spec: &CylinderSpec, local: &Vector3<f64>) -> bool {
    let bottom = spec.hollow.map_or(0.0, |h| h.bottom);
    let half = spec.height / 2.0;
    (local.x * local.x + local.y * local.y).sqrt() <= spec.inner_radius()
        && local.z >= -half + bottom
        && local.z <= half + LIQUID_INTAKE_ABOVE_RIM
}

/// How a [`SimWorld`] is set up.
#[derive(Debug, Clone)]
pub struct SimConfig {
    /// Seed for everything random in the world (placements); equal seeds give equal runs.
    pub seed: u64,
    /// Posture the arm starts in.
    pub initial_q: JointVector,
    /// Controller tuning.
    pub controller: ImpedanceParams,
    /// Limits the robot enforces.
    pub limits: SafetyLimits,
    /// Whether a grasped object's weight is fed forward (the arm is told its mass).
    pub payload_feed_forward: bool,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            seed: 0,
            initial_q: panda_home(),
            controller: ImpedanceParams::default(),
            limits: SafetyLimits::default(),
            payload_feed_forward: true,
        }
    }
}

/// Freezes a liquid ball (fixed body, collider disabled: no broad-phase or contact work) or,
/// given its position and velocity, releases it there (dynamic, collider enabled, awake).
fn set_particle_frozen(
    physics: &mut PhysicsWorld,
    body: RigidBodyHandle,
    release: Option<(Vector3<f64>, Vector3<f64>)>,
) {
    let Some(rb) = physics.bodies.get_mut(body) else {
        return;
    };
    let frozen = release.is_none();
    match release {
        None => {
            rb.set_linvel(Vector::ZERO, false);
            rb.set_angvel(Vector::ZERO, false);
            rb.set_body_type(RigidBodyType::Fixed, false);
        }
        Some((position, velocity)) => {
            rb.set_body_type(RigidBodyType::Dynamic, true);
            rb.set_translation(to_glam(&position), true);
            rb.set_linvel(to_glam(&velocity), true);
            rb.set_angvel(Vector::ZERO, true);
            rb.wake_up(true);
        }
    }
    let colliders: Vec<ColliderHandle> = rb.colliders().to_vec();
    for c in colliders {
        if let Some(collider) = physics.colliders.get_mut(c) {
            collider.set_enabled(!frozen);
        }
    }
}

/// Contact impulses on one object by what touches it ([`SimWorld::contact_impulses`]; N·s).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ContactImpulses {
    /// From the arm's links (including the hand).
    pub arm: f64,
    /// From other named objects.
    pub objects: Vec<(String, f64)>,
    /// From liquid balls.
    pub liquid: f64,
    /// From fixed bodies (tables, floor).
    pub fixed: f64,
}

/// The work table's centre in the floor plane (m, base frame).
pub const WORK_TABLE_CENTRE_XY: [f64; 2] = [0.6, 0.0];
/// Half the work table's size along x and y (m): it spans x 0.3–0.9 m, y −0.5–0.5 m.
pub const WORK_TABLE_HALF_XY: [f64; 2] = [0.3, 0.5];

/// The work table with its top at `top_z`, as a box from the floor: `(centre, half extents)`
/// (m). The one copy of the table's geometry: the scenes, `skill eval` and the `scene` trace
/// events use it.
pub fn work_table(top_z: f64) -> (Vector3<f64>, Vector3<f64>) {
    (
        Vector3::new(
            WORK_TABLE_CENTRE_XY[0],
            WORK_TABLE_CENTRE_XY[1],
            top_z / 2.0,
        ),
        Vector3::new(WORK_TABLE_HALF_XY[0], WORK_TABLE_HALF_XY[1], top_z / 2.0),
    )
}

/// The camera's track id of a human: `100 +` the scenario's id (objects count from 1 in the
/// order added), unique over every entity; outside the simulator a human is named by the
/// scenario's id ([`crate::names::SceneNames`]).
pub fn human_track_id(id: u32) -> u32 {
    100 + id
}

/// The simulated world with a torque-controlled Panda.
pub struct SimWorld {
    physics: PhysicsWorld,
    arm: PandaHandles,
    kinematics: PandaKinematics,
    controller: ImpedanceController,
    book: CommandBook,
    limits: SafetyLimits,
    events: Vec<SafetyEvent>,
    dropped_events: u64,
    tick: u64,
    seed: u64,
    external_force: Vector3<f64>,
    external_torque: Vector3<f64>,
    last_output: Option<ImpedanceOutput>,
    objects: Vec<SimObject>,
    gripper_width: f64,
    /// Index into `objects` and the joint holding it.
    grasp: Option<(usize, ImpulseJointHandle)>,
    payload_feed_forward: bool,
    liquids: Vec<Liquid>,
    humans: Vec<Human>,
    /// Torso and hand bodies of each human.
    human_bodies: Vec<(RigidBodyHandle, RigidBodyHandle)>,
    robot_log: ActivityLog,
    /// Whether the last tick's motion exceeded a speed limit (a stop is raised once per excursion).
    overspeed: bool,
    /// Per object: how many liquid balls are frozen in it.
    frozen_balls: Vec<usize>,
    /// Per object: whether the last liquid check found every free ball in its intake at rest.
    liquid_calm: Vec<bool>,
}

impl SimWorld {
    /// Builds the world: gravity −Z, 1 kHz step, the arm at `config.initial_q` holding its pose.
    pub fn new(config: SimConfig) -> Self {
        let mut physics = PhysicsWorld::new();
        physics.gravity = Vector::new(0.0, 0.0, -9.81);
        physics.integration_parameters.dt = SIM_DT as f32;
        let kinematics = PandaKinematics::new();
        let arm = build_panda(
            &mut physics,
            &kinematics,
            &Isometry3::identity(),
            &config.initial_q,
        );
        let controller =
            ImpedanceController::new(kinematics.clone(), config.controller, &config.initial_q);
        Self {
            physics,
            arm,
            kinematics,
            controller,
            book: CommandBook::new(),
            limits: config.limits,
            events: Vec::new(),
            dropped_events: 0,
            tick: 0,
            seed: config.seed,
            external_force: Vector3::zeros(),
            external_torque: Vector3::zeros(),
            last_output: None,
            objects: Vec::new(),
            gripper_width: GRIPPER_MAX_WIDTH,
            grasp: None,
            payload_feed_forward: config.payload_feed_forward,
            overspeed: false,
            liquids: Vec::new(),
            humans: Vec::new(),
            human_bodies: Vec::new(),
            robot_log: ActivityLog::default(),
            frozen_balls: Vec::new(),
            liquid_calm: Vec::new(),
        }
    }

    /// The seed this world was built with.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Simulated time (s).
    pub fn time_s(&self) -> f64 {
        self.tick as f64 * SIM_DT
    }

    /// Ticks stepped so far.
    pub fn tick(&self) -> u64 {
        self.tick
    }

    /// The arm kinematics (shared with the controller).
    pub fn kinematics(&self) -> &PandaKinematics {
        &self.kinematics
    }

    /// The controller driving the arm.
    pub fn controller(&self) -> &ImpedanceController {
        &self.controller
    }

    /// The last tick's controller output (torques, error, saturation).
    pub fn last_output(&self) -> Option<&ImpedanceOutput> {
        self.last_output.as_ref()
    }

    /// Declares the load carried by the hand, whose weight the controller feeds forward.
    pub fn set_payload_feed_forward(&mut self, payload: Option<Payload>) {
        self.controller.set_payload(payload);
    }

    /// A constant external force (N, world frame) on the TCP from now on, e.g. a person pushing
    /// the hand; zero removes it.
    pub fn set_external_tcp_force(&mut self, force: Vector3<f64>) {
        self.external_force = force;
    }

    /// A constant external wrench on the hand from now on: `force` (N, world frame) at the TCP
    /// and `torque` (Nm, world frame) about it — a person guiding the hand, as in kinesthetic
    /// teaching; zeros remove it. Replaces any force set by [`Self::set_external_tcp_force`].
    pub fn set_external_tcp_wrench(&mut self, force: Vector3<f64>, torque: Vector3<f64>) {
        self.external_force = force;
        self.external_torque = torque;
    }

    /// Adds the work table, the one geometry every scene uses: a box under x 0.3–0.9 m,
    /// y −0.5–0.5 m ([`work_table`]) from the floor up to `top_z`.
    pub fn add_work_table(&mut self, top_z: f64) {
        let (center, half_extents) = work_table(top_z);
        self.add_table(center, half_extents);
    }

    /// Adds a fixed box (a table, the floor) centred at `center` with half extents
    /// `half_extents` (m).
    pub fn add_table(&mut self, center: Vector3<f64>, half_extents: Vector3<f64>) {
        insert_table(&mut self.physics, &center, &half_extents);
    }

    /// Adds an upright dynamic cylinder named `name` standing with its bottom centre at `bottom`.
    pub fn add_cylinder(
        &mut self,
        name: &str,
        bottom: Vector3<f64>,
        spec: CylinderSpec,
    ) -> Result<(), SimError> {
        self.add_object(name, bottom, spec, ObjectMotion::Dynamic)
    }

    /// Adds an upright cylinder named `name` standing with its bottom centre at `bottom`.
    pub fn add_object(
        &mut self,
        name: &str,
        bottom: Vector3<f64>,
        spec: CylinderSpec,
        motion: ObjectMotion,
    ) -> Result<(), SimError> {
        if self.objects.iter().any(|o| o.name == name) {
            return Err(SimError::DuplicateObject(name.to_owned()));
        }
        let body = insert_cylinder(&mut self.physics, &bottom, &spec, motion);
        self.objects.push(SimObject {
            name: name.to_owned(),
            body,
            spec,
        });
        self.frozen_balls.push(0);
        self.liquid_calm.push(false);
        Ok(())
    }

    fn object_index(&self, name: &str) -> Result<usize, SimError> {
        self.objects
            .iter()
            .position(|o| o.name == name)
            .ok_or_else(|| SimError::UnknownObject(name.to_owned()))
    }

    /// The objects' names in the order they were added: the object named `object_names()[i]`
    /// has track id `i + 1` in observations.
    pub fn object_names(&self) -> Vec<&str> {
        self.objects.iter().map(|o| o.name.as_str()).collect()
    }

    /// The name of the object the gripper holds, if any (cheaper than the robot's state).
    pub fn grasped_object(&self) -> Option<&str> {
        self.grasp
            .and_then(|(i, _)| self.objects.get(i))
            .map(|o| o.name.as_str())
    }

    /// The names the scene's entities go by outside the simulator (`cup#1`, `bottle#1`, the
    /// scenario's human ids), with the translation from the camera's track ids.
    pub fn scene_names(&self) -> crate::names::SceneNames {
        let ids: Vec<u32> = self.humans.iter().map(|h| h.id).collect();
        crate::names::SceneNames::new(&self.object_names(), &ids)
    }

    /// Shape and mass of the object named `name`.
    pub fn object_spec(&self, name: &str) -> Option<CylinderSpec> {
        self.objects.iter().find(|o| o.name == name).map(|o| o.spec)
    }

    /// World pose of the object named `name` (its centre, z along its axis).
    pub fn object_pose(&self, name: &str) -> Option<Pose> {
        let object = self.objects.iter().find(|o| o.name == name)?;
        body_pose(&self.physics, object.body).map(|iso| Pose::from_isometry(&iso))
    }

    /// Moves an object's centre to `pose`: a kinematic object gets there during the next step
    /// (with the matching velocity, so it pushes what it touches); others are placed there at rest.
    pub fn set_object_pose(&mut self, name: &str, pose: &Pose) -> Result<(), SimError> {
        let index = self.object_index(name)?;
        let target = pose_to_rapier(&pose.to_isometry());
        if let Some(rb) = self.physics.bodies.get_mut(self.objects[index].body) {
            if rb.is_kinematic() {
                rb.set_next_kinematic_position(target);
            } else {
                rb.set_position(target, true);
                rb.set_linvel(Vector::ZERO, true);
                rb.set_angvel(Vector::ZERO, true);
            }
        }
        Ok(())
    }

    /// Fills the container `name` with a particle liquid settled for `settle_s` (see
    /// [`crate::liquid`]; the clock does not advance) and puts the balls to sleep. Switches the
    /// world to `length_unit = 0.05`, which millimetre balls need (notes §4: at 1 they
    /// interpenetrate and jam).
    ///
    /// Sleeping balls are *frozen in a container*: fixed bodies with disabled colliders (no
    /// broad-phase, contact or solver work) whose positions follow the container's pose, while
    /// their mass rides on the container as additional mass at their centroid, so an arm that
    /// carries the bottle feels the liquid's weight. The rules, checked every tick before the
    /// physics step:
    /// - the balls frozen in a container wake (dynamic again, at their place in its current
    ///   pose, with its velocity there) when its axis tilts more than
    ///   [`LIQUID_WAKE_TILT_RAD`] (30°) from the vertical, or when a free ball enters its intake
    ///   (the interior extended 2 cm above the rim), so poured balls land on real ones;
    /// - every 0.1 s, the free balls in the intake of a container tilted less than
    ///   [`LIQUID_FREEZE_TILT_RAD`] (15°) freeze in it when this check and the previous one found
    ///   all of them moving slower than [`LIQUID_FREEZE_SPEED`] (2 cm/s) relative to it.
    ///
    /// Balls outside every container (spilled on the table) are left to rapier's own sleeping.
    pub fn fill_with_liquid(
        &mut self,
        name: &str,
        spec: LiquidSpec,
        settle_s: f64,
    ) -> Result<(), SimError> {
        let index = self.object_index(name)?;
        if self.liquids.iter().any(|l| l.container == index) {
            return Err(SimError::AlreadyFilled(name.to_owned()));
        }
        let object = &self.objects[index];
        if object.spec.hollow.is_none() {
            return Err(SimError::NotAContainer(name.to_owned()));
        }
        let layout = settled_layout(&object.spec, &spec, settle_s).ok_or_else(|| {
            SimError::LiquidDoesNotFit {
                name: name.to_owned(),
                count: spec.count,
            }
        })?;
        let pose = body_pose(&self.physics, object.body)
            .ok_or_else(|| SimError::UnknownObject(name.to_owned()))?;
        self.physics.integration_parameters.length_unit = 0.05;
        let particles = insert_particles(&mut self.physics, &pose, &layout, &spec);
        // Frozen rather than rapier-asleep: rapier wakes a force-slept pile ball by ball within
        // ~50 ticks; fixed balls with disabled colliders cost nothing until the bottle tilts.
        for h in &particles {
            set_particle_frozen(&mut self.physics, *h, None);
        }
        let frozen_in = layout.iter().map(|p| Some((index, *p))).collect();
        self.frozen_balls[index] += particles.len();
        self.liquids.push(Liquid {
            particles,
            spec,
            container: index,
            frozen_in,
        });
        self.update_frozen_mass(index);
        Ok(())
    }

    /// Number of liquid balls whose centre lies in the interior of the container `name`,
    /// counting every liquid in the world.
    pub fn particles_inside(&self, name: &str) -> Result<usize, SimError> {
        let object = &self.objects[self.object_index(name)?];
        let pose = body_pose(&self.physics, object.body)
            .ok_or_else(|| SimError::UnknownObject(name.to_owned()))?;
        let inverse = pose.inverse();
        Ok(self
            .particle_positions()
            .into_iter()
            .filter(|p| {
                object
                    .spec
                    .interior_contains(&(inverse * nalgebra::Point3::from(*p)).coords)
            })
            .count())
    }

    /// The contact impulses (N·s, this step's solver impulses summed over every manifold) on the
    /// object `name`, by what touches it: arm links, other objects (by name), liquid balls, and
    /// fixed bodies (table, floor). A diagnostic for what pushes an object.
    pub fn contact_impulses(&self, name: &str) -> Result<ContactImpulses, SimError> {
        let object = &self.objects[self.object_index(name)?];
        let mut out = ContactImpulses::default();
        let Some(rb) = self.physics.bodies.get(object.body) else {
            return Ok(out);
        };
        let particle_bodies: std::collections::HashSet<RigidBodyHandle> = self
            .liquids
            .iter()
            .flat_map(|l| l.particles.iter().copied())
            .collect();
        for own in rb.colliders() {
            for pair in self.physics.contact_pairs_with(*own) {
                let impulse = f64::from(pair.total_impulse_magnitude());
                if impulse == 0.0 {
                    continue;
                }
                let other = if pair.collider1 == *own {
                    pair.collider2
                } else {
                    pair.collider1
                };
                let Some(other_body) = self.physics.colliders.get(other).and_then(|c| c.parent())
                else {
                    continue;
                };
                if other_body == object.body {
                    continue;
                }
                if self.arm.links.contains(&other_body) {
                    out.arm += impulse;
                } else if particle_bodies.contains(&other_body) {
                    out.liquid += impulse;
                } else if let Some(o) = self.objects.iter().find(|o| o.body == other_body) {
                    match out.objects.iter_mut().find(|(n, _)| *n == o.name) {
                        Some((_, v)) => *v += impulse,
                        None => out.objects.push((o.name.clone(), impulse)),
                    }
                } else {
                    out.fixed += impulse;
                }
            }
        }
        Ok(out)
    }

    /// The smallest distance (m) between the colliders of the object `name` and those of the
    /// arm's links (the hand included) and of the objects `others`, measured on the physics'
    /// shapes (0 when they touch or overlap; +∞ when there is nothing to measure to). What
    /// `skill eval` reports as the clearance kept from a cup.
    pub fn clearance_from_arm_and(&self, name: &str, others: &[&str]) -> Result<f64, SimError> {
        let object = &self.objects[self.object_index(name)?];
        let mut bodies: Vec<RigidBodyHandle> = self.arm.links.to_vec();
        for other in others {
            bodies.push(self.objects[self.object_index(other)?].body);
        }
        let Some(rb) = self.physics.bodies.get(object.body) else {
            return Ok(f64::INFINITY);
        };
        let mut best = f64::INFINITY;
        for own in rb.colliders() {
            let Some(own) = self.physics.colliders.get(*own) else {
                continue;
            };
            for body in &bodies {
                let Some(other_rb) = self.physics.bodies.get(*body) else {
                    continue;
                };
                for c in other_rb.colliders() {
                    let Some(c) = self.physics.colliders.get(*c) else {
                        continue;
                    };
                    if !c.is_enabled() {
                        continue;
                    }
                    if let Ok(d) = rapier3d::parry::query::distance(
                        own.position(),
                        own.shape(),
                        c.position(),
                        c.shape(),
                    ) {
                        best = best.min(f64::from(d.distance));
                    }
                }
            }
        }
        Ok(best)
    }

    /// Whether every liquid ball is frozen in a container (see [`Self::fill_with_liquid`]).
    pub fn liquid_asleep(&self) -> bool {
        self.liquids
            .iter()
            .all(|l| l.frozen_in.iter().all(Option::is_some))
    }

    /// What `camera` sees now: every object in view with its box (see [`crate::camera`] for the
    /// rules). Object `i` (in the order added) has track id `i + 1`.
    pub fn observe(&self, camera: &PinholeCamera) -> Observation {
        let mut entities = Vec::new();
        for (i, object) in self.objects.iter().enumerate() {
            let Some(pose) = body_pose(&self.physics, object.body) else {
                continue;
            };
            let outline = cylinder_outline(&pose, object.spec.radius, object.spec.height);
            let Some(bbox) = camera.bounding_box(&outline) else {
                continue;
            };
            if !self.line_of_sight(
                camera,
                object.body,
                &pose,
                object.spec.radius,
                object.spec.height,
            ) {
                continue;
            }
            entities.push(EntityObservation {
                track_id: i as u32 + 1,
                class: class_of(&object.name).to_owned(),
                appearance_id: appearance_id(&object.name),
                bbox,
                pose: None,
            });
        }
        for (human, (torso, _)) in self.humans.iter().zip(&self.human_bodies) {
            let pose = human.torso_pose();
            let outline = cylinder_outline(&pose, TORSO_RADIUS, TORSO_HEIGHT);
            let Some(bbox) = camera.bounding_box(&outline) else {
                continue;
            };
            if !self.line_of_sight(camera, *torso, &pose, TORSO_RADIUS, TORSO_HEIGHT) {
                continue;
            }
            let (hand_height_m, reach_m) = human.pose_features();
            entities.push(EntityObservation {
                track_id: human_track_id(human.id),
                class: "person".to_owned(),
                appearance_id: appearance_id(&format!("person#{}", human.id)),
                bbox,
                pose: Some(PoseFeatures {
                    hand_height_m,
                    reach_m,
                }),
            });
        }
        Observation {
            time_s: self.time_s(),
            entities,
        }
    }

    /// Whether a ray from the camera reaches the body first at its centre, its top centre or one
    /// of 4 points on its side facing the camera (at mid-height and near the top).
    fn line_of_sight(
        &self,
        camera: &PinholeCamera,
        body: RigidBodyHandle,
        pose: &Isometry3<f64>,
        radius: f64,
        height: f64,
    ) -> bool {
        let eye = camera.centre();
        let centre = pose.translation.vector;
        let up = pose.rotation * Vector3::z();
        let toward = {
            let v = eye - centre;
            let side = v - up * v.dot(&up);
            if side.norm() > 1e-9 {
                side.normalize()
            } else {
                pose.rotation * Vector3::x()
            }
        };
        let across = up.cross(&toward);
        let r = radius * 0.9;
        let samples = [
            centre,
            centre + up * (height * 0.45),
            centre + toward * r,
            centre + toward * r + up * (height * 0.4),
            centre + (toward + across).normalize() * r,
            centre + (toward - across).normalize() * r,
        ];
        samples.iter().any(|target| {
            let d = target - eye;
            let dist = d.norm();
            if dist < 1e-9 {
                return true;
            }
            let ray = Ray::new(to_glam(&eye), to_glam(&(d / dist)));
            match self
                .physics
                .cast_ray(&ray, (dist + 1e-3) as f32, true, QueryFilter::default())
            {
                Some((collider, _)) => {
                    self.physics
                        .colliders
                        .get(collider)
                        .and_then(|c| c.parent())
                        == Some(body)
                }
                None => true,
            }
        })
    }

    /// World positions of every liquid ball (frozen ones where their container now holds them).
    pub fn particle_positions(&self) -> Vec<Vector3<f64>> {
        let container_pose = |i: usize| {
            self.objects
                .get(i)
                .and_then(|o| body_pose(&self.physics, o.body))
        };
        self.liquids
            .iter()
            .flat_map(|l| {
                (0..l.particles.len())
                    .filter_map(move |i| particle_position(&self.physics, l, i, container_pose))
            })
            .collect()
    }

    /// Number of liquid balls in the world and how many of them sleep (are frozen in place until
    /// their container moves).
    pub fn particle_counts(&self) -> (usize, usize) {
        let handles = self.liquids.iter().flat_map(|l| l.particles.iter());
        let total = handles.clone().count();
        let sleeping = handles
            .filter(|h| {
                self.physics
                    .bodies
                    .get(**h)
                    .is_some_and(|rb| rb.is_fixed() || rb.is_sleeping())
            })
            .count();
        (total, sleeping)
    }

    /// Puts the liquid balls frozen in container `object` on it as additional mass (at their
    /// centroid, with their inertia about it as point masses); none when no ball is frozen there.
    fn update_frozen_mass(&mut self, object: usize) {
        let mut mass = 0.0;
        let mut moment = Vector3::zeros();
        let mut second = Vector3::zeros();
        for liquid in &self.liquids {
            let m = liquid.ball_mass();
            for (o, local) in liquid.frozen_in.iter().flatten() {
                if *o == object {
                    mass += m;
                    moment += local * m;
                    second += local.component_mul(local) * m;
                }
            }
        }
        let props = if mass > 0.0 {
            let com = moment / mass;
            // Σ m (x² + …) about the centroid, per axis.
            let spread = second / mass - com.component_mul(&com);
            let inertia = Vector3::new(
                spread.y + spread.z,
                spread.x + spread.z,
                spread.x + spread.y,
            ) * mass;
            MassProperties::new(
                to_glam(&com),
                mass as f32,
                to_glam(&inertia.map(|v| v.max(0.0))),
            )
        } else {
            MassProperties::default()
        };
        if let Some(rb) = self.physics.bodies.get_mut(self.objects[object].body) {
            rb.set_additional_mass_properties(props, true);
        }
    }

    /// Wakes every ball frozen in container `object`, now at `pose`.
    fn thaw_container(&mut self, object: usize, pose: &Isometry3<f64>) {
        let body = self.objects[object].body;
        for liquid in &mut self.liquids {
            for (h, frozen) in liquid.particles.iter().zip(liquid.frozen_in.iter_mut()) {
                let Some((o, local)) = *frozen else {
                    continue;
                };
                if o != object {
                    continue;
                }
                let p = (pose * nalgebra::Point3::from(local)).coords;
                let v = self
                    .physics
                    .bodies
                    .get(body)
                    .map_or(Vector3::zeros(), |rb| {
                        from_glam(rb.velocity_at_point(to_glam(&p)))
                    });
                set_particle_frozen(&mut self.physics, *h, Some((p, v)));
                *frozen = None;
            }
        }
        self.frozen_balls[object] = 0;
        self.liquid_calm[object] = false;
        self.update_frozen_mass(object);
    }

    /// Whether a free liquid ball lies in the intake of container `object` at `pose`.
    fn free_ball_in_intake(&self, object: usize, pose: &Isometry3<f64>) -> bool {
        let inverse = pose.inverse();
        let spec = &self.objects[object].spec;
        self.liquids.iter().any(|l| {
            l.particles
                .iter()
                .zip(&l.frozen_in)
                .filter(|(_, f)| f.is_none())
                .filter_map(|(h, _)| self.physics.bodies.get(*h))
                .any(|rb| {
                    let p = inverse * nalgebra::Point3::from(from_glam(rb.translation()));
                    in_intake(spec, &p.coords)
                })
        })
    }

    /// Wakes and freezes liquid balls by the rules of [`Self::fill_with_liquid`].
    fn update_liquid_sleep(&mut self) {
        if self.liquids.is_empty() {
            return;
        }
        for object in 0..self.objects.len() {
            if self.frozen_balls[object] == 0 {
                continue;
            }
            let Some(pose) = body_pose(&self.physics, self.objects[object].body) else {
                continue;
            };
            if tilt_from_vertical(&pose) > LIQUID_WAKE_TILT_RAD
                || self.free_ball_in_intake(object, &pose)
            {
                self.thaw_container(object, &pose);
            }
        }
        if self.tick % LIQUID_FREEZE_CHECK_TICKS == 0 {
            for object in 0..self.objects.len() {
                self.freeze_calm_liquid(object);
            }
        }
    }

    /// The freezing rule of [`Self::fill_with_liquid`] for container `object`.
    fn freeze_calm_liquid(&mut self, object: usize) {
        let spec = self.objects[object].spec;
        let body = self.objects[object].body;
        let Some(pose) = body_pose(&self.physics, body) else {
            return;
        };
        if spec.hollow.is_none() || tilt_from_vertical(&pose) > LIQUID_FREEZE_TILT_RAD {
            self.liquid_calm[object] = false;
            return;
        }
        let Some(container) = self.physics.bodies.get(body) else {
            return;
        };
        let inverse = pose.inverse();
        let mut found = 0usize;
        let mut calm = true;
        for liquid in &self.liquids {
            for (h, _) in liquid
                .particles
                .iter()
                .zip(&liquid.frozen_in)
                .filter(|(_, f)| f.is_none())
            {
                let Some(rb) = self.physics.bodies.get(*h) else {
                    continue;
                };
                let local = inverse * nalgebra::Point3::from(from_glam(rb.translation()));
                if !in_intake(&spec, &local.coords) {
                    continue;
                }
                found += 1;
                let relative = rb.linvel() - container.velocity_at_point(rb.translation());
                if f64::from(relative.length()) >= LIQUID_FREEZE_SPEED {
                    calm = false;
                }
            }
        }
        let was_calm = self.liquid_calm[object];
        self.liquid_calm[object] = found > 0 && calm;
        if !(found > 0 && calm && was_calm) {
            return;
        }
        for liquid in &mut self.liquids {
            for (h, frozen) in liquid.particles.iter().zip(liquid.frozen_in.iter_mut()) {
                if frozen.is_some() {
                    continue;
                }
                let Some(rb) = self.physics.bodies.get(*h) else {
                    continue;
                };
                let local = (inverse * nalgebra::Point3::from(from_glam(rb.translation()))).coords;
                if in_intake(&spec, &local) {
                    set_particle_frozen(&mut self.physics, *h, None);
                    *frozen = Some((object, local));
                    self.frozen_balls[object] += 1;
                }
            }
        }
        self.liquid_calm[object] = false;
        self.update_frozen_mass(object);
    }

    /// Builds a scenario's world for one trial: floor, table, the objects at their seeded
    /// placements (`config.seed`), liquids settled ([`LIQUID_SETTLE_S`]) and asleep, then the humans at their
    /// start.
    pub fn from_scenario(scenario: &Scenario, config: SimConfig) -> Result<Self, SimError> {
        let seed = config.seed;
        let mut world = Self::new(config);
        world.add_table(Vector3::new(0.0, 0.0, -0.05), Vector3::new(5.0, 5.0, 0.05));
        world.add_work_table(scenario.table_top_z);
        for (placement, bottom) in scenario.objects.iter().zip(scenario.placements(seed)) {
            world.add_cylinder(&placement.name, bottom, placement.kind.spec())?;
        }
        for placement in scenario.objects.iter().filter(|o| o.liquid > 0) {
            let liquid = LiquidSpec {
                count: placement.liquid,
                ..LiquidSpec::default()
            };
            world.fill_with_liquid(&placement.name, liquid, LIQUID_SETTLE_S)?;
        }
        for (script, start) in scenario.humans.iter().zip(scenario.human_starts()) {
            // Face the table (−x) at the start.
            world.add_human(Human::new(
                script.id,
                start,
                std::f64::consts::PI,
                script.script.clone(),
            ));
        }
        Ok(world)
    }

    /// Adds a scripted human: a kinematic solid torso and a sensor hand.
    pub fn add_human(&mut self, human: Human) {
        let torso = self.physics.insert_body(
            RigidBodyBuilder::kinematic_position_based().pose(pose_to_rapier(&human.torso_pose())),
        );
        let half = (TORSO_HEIGHT / 2.0 - TORSO_RADIUS) as f32;
        self.physics.insert_collider(
            ColliderBuilder::capsule_z(half, TORSO_RADIUS as f32),
            Some(torso),
        );
        let hand = self.physics.insert_body(
            RigidBodyBuilder::kinematic_position_based().pose(pose_to_rapier(&human.hand_pose())),
        );
        self.physics.insert_collider(
            ColliderBuilder::ball(HAND_RADIUS as f32).sensor(true),
            Some(hand),
        );
        self.humans.push(human);
        self.human_bodies.push((torso, hand));
    }

    /// The humans.
    pub fn humans(&self) -> &[Human] {
        &self.humans
    }

    /// The activity intervals of each human (by id) and of the robot, each covering the episode
    /// so far without gaps.
    pub fn activity_intervals(&self) -> (Vec<(u32, Vec<ActivityInterval>)>, Vec<ActivityInterval>) {
        let now = self.time_s();
        (
            self.humans
                .iter()
                .map(|h| (h.id, h.log.intervals(now)))
                .collect(),
            self.robot_log.intervals(now),
        )
    }

    /// Ground-truth HOI labels now, for every human–object pair (see [`crate::labels`]).
    pub fn labels(&self) -> Vec<HoiLabel> {
        // Bodies are never removed from the world, so every object has a pose and its index
        // (the track id minus one) is kept.
        let objects: Vec<ForecastObject> = self
            .objects
            .iter()
            .filter_map(|object| {
                Some(ForecastObject {
                    name: object.name.clone(),
                    pose: body_pose(&self.physics, object.body)?,
                    radius: object.spec.radius,
                    particles: 0,
                })
            })
            .collect();
        labels_of(&self.humans, &objects)
    }

    fn grasp_point(&self, index: usize, human: &Human) -> Option<Vector3<f64>> {
        let object = &self.objects[index];
        let c = body_pose(&self.physics, object.body)?.translation.vector;
        let toward = nalgebra::Vector2::new(human.position.x - c.x, human.position.y - c.y);
        let dir = if toward.norm() > 1e-9 {
            toward.normalize()
        } else {
            nalgebra::Vector2::x()
        };
        let r = object.spec.radius + HAND_RADIUS;
        Some(Vector3::new(c.x + dir.x * r, c.y + dir.y * r, c.z))
    }

    /// Runs each human's script for one tick and moves their bodies (and what they hold).
    fn step_humans(&mut self) {
        let dt = SIM_DT;
        let now = self.time_s();
        for h in 0..self.humans.len() {
            // Instant actions (grab, release) run in the same tick as the next one.
            let mut activity = Activity::Done;
            for _ in 0..8 {
                let Some(action) = self.humans[h].action().cloned() else {
                    activity = Activity::Done;
                    break;
                };
                let elapsed = now - self.humans[h].step_started_s;
                let (done, act) = self.run_action(h, &action, elapsed, dt);
                activity = act;
                if !done {
                    break;
                }
                let human = &mut self.humans[h];
                human.step += 1;
                human.step_started_s = now;
                if act != Activity::Idle
                    || !matches!(action, HumanAction::Grab { .. } | HumanAction::Release)
                {
                    break;
                }
            }
            self.humans[h].log.record(now, activity);
            let human = &self.humans[h];
            let (torso, hand) = self.human_bodies[h];
            let torso_pose = pose_to_rapier(&human.torso_pose());
            let hand_pose = human.hand_pose();
            if let Some(rb) = self.physics.bodies.get_mut(torso) {
                rb.set_next_kinematic_position(torso_pose);
            }
            if let Some(rb) = self.physics.bodies.get_mut(hand) {
                rb.set_next_kinematic_position(pose_to_rapier(&hand_pose));
            }
            if let Some((index, in_hand)) = human.held {
                let body = self.objects[index].body;
                if let Some(rb) = self.physics.bodies.get_mut(body) {
                    rb.set_next_kinematic_position(pose_to_rapier(&(hand_pose * in_hand)));
                }
            }
        }
    }

    /// One tick of one action: whether it finished, and what the human was doing.
    fn run_action(
        &mut self,
        h: usize,
        action: &HumanAction,
        elapsed: f64,
        dt: f64,
    ) -> (bool, Activity) {
        match action {
            HumanAction::WalkTo { x, y, speed } => {
                let done = self.humans[h].walk_toward(&nalgebra::Vector2::new(*x, *y), *speed, dt);
                (done, Activity::Walking)
            }
            HumanAction::Approach {
                object,
                distance,
                speed,
                side,
            } => {
                let Ok(index) = self.object_index(object) else {
                    return (true, Activity::Idle);
                };
                let Some(pose) = body_pose(&self.physics, self.objects[index].body) else {
                    return (true, Activity::Idle);
                };
                let c = pose.translation.vector;
                let target = side.stand_point(nalgebra::Vector2::new(c.x, c.y), *distance);
                let human = &mut self.humans[h];
                // Arrived: turn to face the object (at the human's turn rate).
                let done = human.walk_toward(&target, *speed, dt)
                    && human
                        .turn_toward((c.y - human.position.y).atan2(c.x - human.position.x), dt);
                (done, Activity::Walking)
            }
            HumanAction::Wait { seconds } => (elapsed + dt > *seconds, Activity::Idle),
            HumanAction::Reach { object } => {
                let target = self
                    .object_index(object)
                    .ok()
                    .and_then(|i| self.grasp_point(i, &self.humans[h]));
                match target {
                    Some(target) => (
                        self.humans[h].move_hand_toward(&target, dt),
                        Activity::Reaching,
                    ),
                    None => (true, Activity::Idle),
                }
            }
            HumanAction::Grab { object } => {
                if let Ok(index) = self.object_index(object) {
                    let within = self
                        .grasp_point(index, &self.humans[h])
                        .is_some_and(|p| (p - self.humans[h].hand).norm() <= GRAB_REACH);
                    if within && self.humans[h].held.is_none() {
                        if let Some(pose) = body_pose(&self.physics, self.objects[index].body) {
                            let in_hand = self.humans[h].hand_pose().inverse() * pose;
                            if let Some(rb) = self.physics.bodies.get_mut(self.objects[index].body)
                            {
                                rb.set_body_type(RigidBodyType::KinematicPositionBased, true);
                            }
                            self.humans[h].take_hold(index, in_hand);
                        }
                    }
                }
                (true, Activity::Idle)
            }
            HumanAction::Release => {
                if let Some(index) = self.humans[h].let_go() {
                    if let Some(rb) = self.physics.bodies.get_mut(self.objects[index].body) {
                        rb.set_body_type(RigidBodyType::Dynamic, true);
                    }
                }
                (true, Activity::Idle)
            }
            HumanAction::PutBack => match self.humans[h].put_back_target() {
                Some(target) => {
                    let there = self.humans[h].move_hand_toward(&target, dt);
                    if there {
                        self.run_action(h, &HumanAction::Release, elapsed, dt);
                    }
                    (there, Activity::Reaching)
                }
                None => (true, Activity::Idle),
            },
            HumanAction::Retract => {
                let rest = self.humans[h].hand_rest();
                (
                    self.humans[h].move_hand_toward(&rest, dt),
                    Activity::Reaching,
                )
            }
            HumanAction::WaitUntilFilled {
                object,
                particles,
                timeout_s,
            } => {
                let filled = self.particles_inside(object).is_ok_and(|n| n >= *particles);
                (filled || elapsed + dt > *timeout_s, Activity::Waiting)
            }
        }
    }

    /// Joint positions and velocities as rapier has them.
    pub fn joint_state(&self) -> (JointVector, JointVector) {
        let mut q = JointVector::zeros();
        let mut dq = JointVector::zeros();
        if let Some((mb, _)) = self.physics.multibody_joints.get(self.arm.joints[0]) {
            let vel = mb.generalized_velocity();
            for i in 0..PANDA_DOF {
                if let Some(link) = mb.link(i + 1) {
                    // The free axis is rapier's angular x: coordinate index 3.
                    q[i] = f64::from(link.joint().coords()[3]);
                    dq[i] = f64::from(vel[link.assembly_id()]);
                }
            }
        }
        (q, dq)
    }

    /// TCP pose from rapier's link-7 body (not from the analytic FK).
    pub fn tcp_pose(&self) -> Pose {
        let link7 = &self.physics.bodies[self.arm.tool_link()];
        let iso = pose_from_rapier(link7.position()) * self.kinematics.flange_to_tcp;
        Pose::from_isometry(&iso)
    }

    /// The TCP Jacobian `[v; ω]` from rapier's multibody (world frame), its linear part shifted
    /// from link 7's centre of mass to the TCP: `J_v,tcp = J_v,com − [p_tcp − c]× J_ω`.
    pub fn rapier_tcp_jacobian(&self) -> Option<Matrix6x7<f64>> {
        let (mb, _) = self.physics.multibody_joints.get(self.arm.joints[0])?;
        let mut jac = Jacobian::zeros(0);
        let link_pose = mb.forward_kinematics_single_link(
            &self.physics.bodies,
            PANDA_DOF,
            None,
            Some(&mut jac),
        );
        let link7 = &self.physics.bodies[self.arm.tool_link()];
        let com = from_glam(link_pose * link7.local_center_of_mass());
        let tcp = (pose_from_rapier(&link_pose) * self.kinematics.flange_to_tcp)
            .translation
            .vector;
        let r = tcp - com;
        let mut out = Matrix6x7::zeros();
        for c in 0..PANDA_DOF {
            let v = Vector3::new(
                f64::from(jac[(0, c)]),
                f64::from(jac[(1, c)]),
                f64::from(jac[(2, c)]),
            );
            let w = Vector3::new(
                f64::from(jac[(3, c)]),
                f64::from(jac[(4, c)]),
                f64::from(jac[(5, c)]),
            );
            let v_tcp = v + w.cross(&r);
            out.fixed_view_mut::<3, 1>(0, c).copy_from(&v_tcp);
            out.fixed_view_mut::<3, 1>(3, c).copy_from(&w);
        }
        Some(out)
    }

    fn push_events(&mut self, events: impl IntoIterator<Item = SafetyEvent>) {
        for e in events {
            if self.events.len() < MAX_PENDING_EVENTS {
                self.events.push(e);
            } else {
                self.dropped_events += 1;
            }
        }
    }

    /// Safety events dropped because nobody drained them (more than 4096 pending).
    pub fn dropped_safety_events(&self) -> u64 {
        self.dropped_events
    }

    /// Advances the world by one 1 kHz tick. Motion beyond the speed limits stops every active
    /// command and holds the current pose (a [`SafetyEvent::SafetyStop`]).
    pub fn step(&mut self) {
        let (q, dq) = self.joint_state();
        let overspeed = self.limits.check_motion(&self.kinematics, &q, &dq);
        if let (Some(reason), false) = (overspeed, self.overspeed) {
            let stopped = self.book.stop_all();
            self.hold_current_pose();
            self.push_events([SafetyEvent::SafetyStop { reason, stopped }]);
        }
        self.overspeed = overspeed.is_some();
        // rapier simulates the Coriolis forces of the multibody but offers no model term to cancel
        // them with, so none is fed forward (slow motions make them small).
        let output = self.controller.update(&q, &dq, &JointVector::zeros());
        let tau = output.tau;
        let events = output.events.clone();
        self.last_output = Some(output);
        self.push_events(events);

        for body in self.arm.links.iter().skip(1) {
            if let Some(rb) = self.physics.bodies.get_mut(*body) {
                rb.reset_torques(false);
                rb.reset_forces(false);
            }
        }
        for i in 0..PANDA_DOF {
            let child = self.arm.links[i + 1];
            let parent = self.arm.links[i];
            let axis = self.physics.bodies[child].rotation() * Vector::Z;
            let torque = axis * tau[i] as f32;
            if let Some(rb) = self.physics.bodies.get_mut(child) {
                rb.add_torque(torque, true);
            }
            if let Some(rb) = self.physics.bodies.get_mut(parent) {
                rb.add_torque(-torque, true);
            }
        }
        self.step_gripper();
        self.step_humans();
        let moving = (self.kinematics.jacobian(&q) * dq)
            .fixed_rows::<3>(0)
            .norm()
            > 0.01;
        let now = self.time_s();
        self.robot_log.record(
            now,
            if moving {
                Activity::Moving
            } else {
                Activity::Idle
            },
        );
        self.update_liquid_sleep();
        if self.external_force != Vector3::zeros() || self.external_torque != Vector3::zeros() {
            let tcp = to_glam(&self.tcp_pose().position);
            if let Some(rb) = self.physics.bodies.get_mut(self.arm.tool_link()) {
                rb.add_force_at_point(to_glam(&self.external_force), tcp, true);
                rb.add_torque(to_glam(&self.external_torque), true);
            }
        }
        self.physics.step();
        self.tick += 1;
    }

    /// Steps for `seconds` of simulated time (rounded to whole ticks).
    pub fn run_for(&mut self, seconds: f64) {
        let ticks = (seconds / SIM_DT).round().max(0.0) as u64;
        for _ in 0..ticks {
            self.step();
        }
    }

    fn step_gripper(&mut self) {
        let dt = SIM_DT;
        match self.book.active_gripper().map(|(_, c)| *c) {
            Some(GripperCommand::Open { width }) => {
                self.release();
                let step =
                    (width - self.gripper_width).clamp(-GRIPPER_SPEED * dt, GRIPPER_SPEED * dt);
                self.gripper_width += step;
            }
            Some(command @ (GripperCommand::Close | GripperCommand::Grasp { .. })) => {
                if self.grasp.is_some() {
                    return;
                }
                let next = (self.gripper_width - GRIPPER_SPEED * dt).max(0.0);
                let tcp = self.tcp_pose().to_isometry();
                // Closing fingers push an object between them to the centre, so it is enclosed
                // if it lies within the fully open span while the fingers are still wider than it.
                let width = self.gripper_width;
                let enclosed = self.objects.iter().enumerate().find_map(|(i, o)| {
                    let pose = body_pose(&self.physics, o.body)?;
                    let diameter = 2.0 * o.spec.radius;
                    (width + 1e-9 >= diameter && encloses(&tcp, GRIPPER_MAX_WIDTH, o, &pose))
                        .then_some((i, diameter))
                });
                match enclosed {
                    Some((index, diameter)) if next <= diameter => {
                        self.gripper_width = diameter;
                        let fits = match command {
                            GripperCommand::Grasp { width, .. } => {
                                (width - diameter).abs() <= GRASP_WIDTH_TOLERANCE
                            }
                            _ => true,
                        };
                        if fits {
                            self.attach(index, &tcp);
                        }
                    }
                    _ => self.gripper_width = next,
                }
            }
            None => {}
        }
    }

    fn attach(&mut self, index: usize, tcp: &Isometry3<f64>) {
        let object = &self.objects[index];
        let Some(object_pose) = body_pose(&self.physics, object.body) else {
            return;
        };
        let link7 = pose_from_rapier(self.physics.bodies[self.arm.tool_link()].position());
        let joint = FixedJointBuilder::new()
            .local_frame1(pose_to_rapier(&(link7.inverse() * object_pose)))
            .contacts_enabled(false);
        let handle = self
            .physics
            .insert_impulse_joint(self.arm.tool_link(), object.body, joint);
        if self.payload_feed_forward {
            // The arm is told the container's mass plus its liquid's (centre of mass taken at the
            // container's centre).
            let liquid: f64 = self
                .liquids
                .iter()
                .filter(|l| l.container == index)
                .map(|l| l.spec.mass())
                .sum();
            let com_in_tcp = (tcp.inverse() * object_pose).translation.vector;
            self.controller.set_payload(Some(Payload {
                mass: object.spec.mass + liquid,
                com_in_tcp,
            }));
        }
        self.grasp = Some((index, handle));
    }

    fn release(&mut self) {
        if let Some((_, joint)) = self.grasp.take() {
            self.physics.impulse_joints.remove(joint, true);
            self.controller.set_payload(None);
        }
    }

    fn refuse(&mut self, reason: CommandRefused) -> CommandRefused {
        self.push_events([SafetyEvent::Refused(reason.clone())]);
        reason
    }

    fn checked(&mut self, target: &ImpedanceTarget) -> Result<ImpedanceTarget, CommandRefused> {
        if let Err(reason) = self
            .limits
            .check_setpoint_jump(&self.controller.filtered_target(), target)
        {
            return Err(self.refuse(reason));
        }
        let (q, _) = self.joint_state();
        match self.limits.check_target(&self.kinematics, target, &q) {
            Ok((checked, clamps)) => {
                self.push_events(clamps);
                Ok(checked)
            }
            Err(reason) => Err(self.refuse(reason)),
        }
    }

    fn hold_current_pose(&mut self) {
        let pose = self.tcp_pose();
        self.controller.hold(&pose);
    }
}

impl Robot for SimWorld {
    fn state(&self) -> RobotState {
        let (q, dq) = self.joint_state();
        RobotState {
            time_s: self.time_s(),
            q,
            dq,
            tau: *self.controller.last_torque(),
            tcp: self.tcp_pose(),
            tcp_twist: self.kinematics.jacobian(&q) * dq,
            gripper_width: self.gripper_width,
            grasped: self.grasp.map(|(i, _)| self.objects[i].name.clone()),
            active_arm_command: self.book.active_arm().map(|(h, _)| *h),
        }
    }

    fn limits(&self) -> &SafetyLimits {
        &self.limits
    }

    fn command_arm(
        &mut self,
        owner: CommandOwner,
        target: ImpedanceTarget,
    ) -> Result<CommandHandle, CommandRefused> {
        let checked = self.checked(&target)?;
        self.controller.set_target(&checked);
        Ok(self.book.issue_arm(owner, checked))
    }

    fn update_arm(
        &mut self,
        handle: CommandHandle,
        target: ImpedanceTarget,
    ) -> Result<bool, CommandRefused> {
        if self.book.active_arm().map(|(h, _)| *h) != Some(handle) {
            return Ok(false);
        }
        let checked = self.checked(&target)?;
        self.controller.set_target(&checked);
        Ok(self.book.update_arm(handle, checked))
    }

    fn command_gripper(
        &mut self,
        owner: CommandOwner,
        command: GripperCommand,
    ) -> Result<CommandHandle, CommandRefused> {
        let width_check = match command {
            GripperCommand::Open { width } | GripperCommand::Grasp { width, .. } => {
                self.limits.check_gripper_width(width)
            }
            GripperCommand::Close => Ok(()),
        };
        let force_check = match command {
            GripperCommand::Grasp { force, .. } => self.limits.check_grasp_force(force),
            _ => Ok(()),
        };
        if let Err(reason) = width_check.and(force_check) {
            return Err(self.refuse(reason));
        }
        Ok(self.book.issue_gripper(owner, command))
    }

    fn stop(&mut self, handle: CommandHandle) -> StopOutcome {
        let outcome = self.book.stop(handle);
        if outcome == StopOutcome::Stopped && handle.channel == CommandChannel::Arm {
            self.hold_current_pose();
        }
        outcome
    }

    fn stop_owner(&mut self, owner: CommandOwner) -> Vec<CommandHandle> {
        let stopped = self.book.stop_owner(owner);
        if stopped.iter().any(|h| h.channel == CommandChannel::Arm) {
            self.hold_current_pose();
        }
        stopped
    }

    fn command_status(&self, handle: CommandHandle) -> CommandStatus {
        self.book.status(handle)
    }

    fn reachability(&self, pose: &Pose) -> Reachability {
        if !pose.is_finite() {
            return Reachability::Unreachable(CommandRefused::NotFinite);
        }
        if !self.limits.workspace.contains(&pose.position) {
            return Reachability::Unreachable(CommandRefused::OutsideWorkspace {
                position: pose.position,
            });
        }
        let (q, _) = self.joint_state();
        match self.kinematics.inverse(pose, &q) {
            Ok(q) => Reachability::Reachable(q),
            Err(e) => Reachability::Unreachable(CommandRefused::Unreachable(e)),
        }
    }

    fn drain_safety_events(&mut self) -> Vec<SafetyEvent> {
        std::mem::take(&mut self.events)
    }
}

//! The notes' pouring experiment (§5) as a reusable routine: a liquid-filled bottle, moved
//! kinematically, tilts about its mouth over a fixed cup. It measures the liquid alone (the arm
//! is present but idle), for acceptance tests and for `pour_s` in `hoi-bt bench sim`.
//!
//! The mouth cannot simply start at its pouring point: upright, the 17 cm bottle hanging below a
//! mouth 5 cm over the rim would stand inside the cup (a kinematic bottle passes through it, and
//! the cup wall cuts through the liquid). So the bottle starts upright 8 cm further upstream and
//! 5 cm higher, clear of the cup, and its mouth reaches the pouring point while the tilt goes
//! from 0° to 60° — before any liquid leaves — then the tilt continues about the mouth.
//! Every tick checks that no point of the bottle's surface enters the cup's outer envelope.

use hoi_robot::Pose;
use nalgebra::{Point3, UnitQuaternion, Vector3};

use crate::error::SimError;
use crate::liquid::LiquidSpec;
use crate::objects::{CylinderSpec, ObjectMotion};
use crate::world::{LIQUID_SETTLE_S, SIM_DT, SimConfig, SimWorld};

/// Where and how far to pour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PourSetup {
    /// Mouth centre's offset from the cup axis along the pouring direction (+x) (m); negative is
    /// before the centre (upstream).
    pub offset_m: f64,
    /// Final tilt (degrees).
    pub tilt_deg: f64,
    /// Mouth centre's height over the cup rim (m).
    pub mouth_above_rim_m: f64,
    /// Settling time of the liquid, in a world of its own, before it is placed (s).
    pub settle_s: f64,
    /// Duration of the min-jerk tilt (s).
    pub tilt_s: f64,
    /// Time held at the final tilt (s).
    pub hold_s: f64,
    /// The liquid.
    pub liquid: LiquidSpec,
}

impl Default for PourSetup {
    /// The notes' protocol at 120°: mouth 5 cm over the rim and 4 cm upstream, 1.5 s tilt, 2 s
    /// hold, 400 balls, settled for 1 s (balls dropped from the grid are not all at rest after
    /// 0.5 s; measured at −4 cm: 225, 212 and 244 poured after 0.3, 0.5 and 1.0 s of settling).
    fn default() -> Self {
        Self {
            offset_m: -0.04,
            tilt_deg: 120.0,
            mouth_above_rim_m: 0.05,
            settle_s: LIQUID_SETTLE_S,
            tilt_s: 1.5,
            hold_s: 2.0,
            liquid: LiquidSpec::default(),
        }
    }
}

/// What a pour did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PourOutcome {
    /// Balls in the bottle at the start.
    pub total: usize,
    /// Balls still in the bottle at the end.
    pub left_in_bottle: usize,
    /// Balls in the cup at the end.
    pub in_cup: usize,
    /// Balls asleep when the tilt began.
    pub asleep_before_tilt: usize,
    /// Whether the bottle ever entered the cup's outer envelope (a collision a real pour has).
    pub bottle_hit_cup: bool,
}

impl PourOutcome {
    /// Balls that left the bottle.
    pub fn poured(&self) -> usize {
        self.total - self.left_in_bottle
    }

    /// Share of the poured balls that landed in the cup (0 when nothing was poured).
    pub fn in_cup_share(&self) -> f64 {
        if self.poured() == 0 {
            0.0
        } else {
            self.in_cup as f64 / self.poured() as f64
        }
    }
}

/// Cup bottom centre on the table.
const CUP_BOTTOM: Vector3<f64> = Vector3::new(0.5, 0.0, 0.2);

/// Builds the scene (floor, table, cup, filled bottle) and runs the pour.
pub fn run_pour(setup: &PourSetup) -> Result<PourOutcome, SimError> {
    let mut world = SimWorld::new(SimConfig::default());
    world.add_table(Vector3::new(0.6, 0.0, 0.1), Vector3::new(0.3, 0.5, 0.1));
    // The floor, so that a frictionless ball rolling off the table stays in the world.
    world.add_table(Vector3::new(0.0, 0.0, -0.05), Vector3::new(3.0, 3.0, 0.05));
    let cup = CylinderSpec::cup();
    world.add_object("cup", CUP_BOTTOM, cup, ObjectMotion::Fixed)?;
    let bottle = CylinderSpec::liquid_bottle();
    let mouth = Vector3::new(
        CUP_BOTTOM.x + setup.offset_m,
        0.0,
        CUP_BOTTOM.z + cup.height + setup.mouth_above_rim_m,
    );
    // Upright and clear of the cup (see the module docs).
    let mouth_start = mouth + Vector3::new(-0.08, 0.0, 0.05);
    world.add_object(
        "bottle",
        mouth_start - Vector3::new(0.0, 0.0, bottle.height),
        bottle,
        ObjectMotion::Kinematic,
    )?;
    world.fill_with_liquid("bottle", setup.liquid, setup.settle_s)?;
    let (total, asleep_before_tilt) = world.particle_counts();
    let upright = world
        .object_pose("bottle")
        .ok_or_else(|| SimError::UnknownObject("bottle".into()))?
        .orientation;
    let cup_pose = Pose::new(
        Vector3::new(CUP_BOTTOM.x, CUP_BOTTOM.y, CUP_BOTTOM.z + cup.height / 2.0),
        UnitQuaternion::identity(),
    );
    let mut bottle_hit_cup = false;
    let ticks = ((setup.tilt_s + setup.hold_s) / SIM_DT).round() as u64;
    for tick in 1..=ticks {
        let s = (tick as f64 * SIM_DT / setup.tilt_s).min(1.0);
        let frac = 10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5);
        let angle = setup.tilt_deg.to_radians() * frac;
        // The mouth travels from the clear start to the pouring point during the first 60°.
        let travel = (angle / 60f64.to_radians()).min(1.0);
        let mouth_now = mouth_start + (mouth - mouth_start) * travel;
        // Rotating about +y tips the mouth toward +x; the body hangs from the mouth along −axis.
        let rot = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), angle) * upright;
        let axis = rot * Vector3::z();
        let centre = mouth_now - axis * (bottle.height / 2.0);
        let pose = Pose::new(centre, rot);
        bottle_hit_cup |= bottle_enters_cup(&pose, &bottle, &cup_pose, &cup);
        world.set_object_pose("bottle", &pose)?;
        world.step();
    }
    Ok(PourOutcome {
        total,
        left_in_bottle: world.particles_inside("bottle")?,
        in_cup: world.particles_inside("cup")?,
        asleep_before_tilt,
        bottle_hit_cup,
    })
}

/// The pour-success rule of robotics-notes §5, the one copy every judge applies: at least 10 %
/// of the fill (`total` balls) left the bottle (`poured`), at least 90 % of what left is in the
/// cups (`in_cup`), and the bottle never hit a cup (`hit`).
pub fn pour_succeeded(total: usize, poured: usize, in_cup: usize, hit: bool) -> bool {
    total > 0 && poured as f64 >= 0.1 * total as f64 && in_cup as f64 >= 0.9 * poured as f64 && !hit
}

/// [`bottle_enters_cup`] for the shipped bottle ([`CylinderSpec::liquid_bottle`]) and cup
/// ([`CylinderSpec::cup`]).
pub fn shipped_bottle_enters_cup(bottle: &Pose, cup: &Pose) -> bool {
    bottle_enters_cup(
        bottle,
        &CylinderSpec::liquid_bottle(),
        cup,
        &CylinderSpec::cup(),
    )
}

/// Whether any of 24 × 12 points of the bottle's outer surface lies inside the cup's outer
/// cylinder (below its rim), both given by their centre poses: the collision rule of the pour
/// (robotics-notes §5) that `hoi-bt skill eval` and the run loop apply too.
pub fn bottle_enters_cup(
    bottle: &Pose,
    bottle_spec: &CylinderSpec,
    cup: &Pose,
    cup_spec: &CylinderSpec,
) -> bool {
    // Far apart: nothing to check.
    let reach = bottle_spec.height + cup_spec.height + bottle_spec.radius + cup_spec.radius;
    if (bottle.position - cup.position).norm() > reach {
        return false;
    }
    let iso = bottle.to_isometry();
    let inv = cup.to_isometry().inverse();
    (0..12).any(|k| {
        let z = -bottle_spec.height / 2.0 + bottle_spec.height * f64::from(k) / 11.0;
        (0..24).any(|j| {
            let phi = std::f64::consts::TAU * f64::from(j) / 24.0;
            let local = Point3::new(
                bottle_spec.radius * phi.cos(),
                bottle_spec.radius * phi.sin(),
                z,
            );
            let p = inv * (iso * local);
            nalgebra::Vector2::new(p.x, p.y).norm() <= cup_spec.radius
                && p.z.abs() <= cup_spec.height / 2.0
        })
    })
}

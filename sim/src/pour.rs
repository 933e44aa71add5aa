//! The notes' pouring experiment (§5) as a reusable routine: a liquid-filled bottle, moved
//! kinematically, tilts about its mouth over a fixed cup. It measures the liquid alone (the arm
//! is present but idle), for acceptance tests and for `pour_s` in `hoi-bt bench sim`.

use hoi_robot::Pose;
use nalgebra::{Point3, Translation3, UnitQuaternion, Vector3};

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
    world.add_object(
        "bottle",
        mouth - Vector3::new(0.0, 0.0, bottle.height),
        bottle,
        ObjectMotion::Kinematic,
    )?;
    world.fill_with_liquid("bottle", setup.liquid, setup.settle_s)?;
    let (total, asleep_before_tilt) = world.particle_counts();
    let start = world
        .object_pose("bottle")
        .ok_or_else(|| SimError::UnknownObject("bottle".into()))?
        .to_isometry();
    let ticks = ((setup.tilt_s + setup.hold_s) / SIM_DT).round() as u64;
    for tick in 1..=ticks {
        let s = (tick as f64 * SIM_DT / setup.tilt_s).min(1.0);
        let frac = 10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5);
        // Rotating about +y tips the mouth toward +x.
        let rot =
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), setup.tilt_deg.to_radians() * frac);
        let pivot = Point3::from(mouth);
        let about_mouth =
            Translation3::from(pivot.coords) * rot * Translation3::from(-pivot.coords);
        world.set_object_pose("bottle", &Pose::from_isometry(&(about_mouth * start)))?;
        world.step();
    }
    Ok(PourOutcome {
        total,
        left_in_bottle: world.particles_inside("bottle")?,
        in_cup: world.particles_inside("cup")?,
        asleep_before_tilt,
    })
}

//! A particle liquid: small frictionless balls (notes §5: 400 balls of radius 4 mm, density
//! 1000, μ = 0, with `length_unit = 0.05`). The balls are laid out on a staggered grid inside an
//! upright container and settled in a world of their own; the settled layout (in the container's
//! frame) is computed once per process for each container, liquid and settling time, so every
//! trial starts from the same, already settled liquid. In a scene the balls sleep — frozen in
//! their container's frame, carried with it as one rigid load — until the container tilts far
//! enough for the liquid to flow, and balls that came to rest in an upright container freeze
//! again (the rules and thresholds are on [`crate::world::SimWorld::fill_with_liquid`]), so a
//! scene pays for the liquid only while it can actually move.

use std::sync::Mutex;

use nalgebra::{Isometry3, Point3, Vector3};
use rapier3d::prelude::*;

use crate::convert::{from_glam, to_glam};
use crate::objects::{CylinderSpec, ObjectMotion, insert_cylinder};

/// The particle liquid's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiquidSpec {
    /// Number of balls.
    pub count: usize,
    /// Ball radius (m).
    pub radius: f64,
    /// Density (kg/m³).
    pub density: f64,
    /// Friction coefficient (combined with the `Min` rule, so it is the contact's friction).
    pub friction: f64,
}

impl Default for LiquidSpec {
    fn default() -> Self {
        Self {
            count: 400,
            radius: 0.004,
            density: 1000.0,
            friction: 0.0,
        }
    }
}

impl LiquidSpec {
    /// Total mass of the balls (kg).
    pub fn mass(&self) -> f64 {
        self.count as f64 * self.density * 4.0 / 3.0 * std::f64::consts::PI * self.radius.powi(3)
    }
}

/// Ball centres (container body frame) on a staggered grid filling the interior from the
/// bottom; `None` if `spec.count` balls do not fit.
pub fn grid_positions(container: &CylinderSpec, spec: &LiquidSpec) -> Option<Vec<Vector3<f64>>> {
    let hollow = container.hollow?;
    let gap = 0.0006;
    let d = 2.0 * spec.radius + gap;
    let max_r = container.inner_radius() - spec.radius - gap;
    let half = container.height / 2.0;
    let top = half - hollow.wall - spec.radius - gap;
    let n = (max_r / d).floor() as i32 + 1;
    let mut out = Vec::with_capacity(spec.count);
    let mut z = -half + hollow.bottom + spec.radius + gap;
    let mut layer = 0;
    while out.len() < spec.count {
        if z > top {
            return None;
        }
        let shift = if layer % 2 == 0 { 0.0 } else { d / 2.0 };
        for i in -n..=n {
            for j in -n..=n {
                let (x, y) = (f64::from(i) * d + shift, f64::from(j) * d + shift);
                if (x * x + y * y).sqrt() <= max_r && out.len() < spec.count {
                    out.push(Vector3::new(x, y, z));
                }
            }
        }
        z += d;
        layer += 1;
    }
    Some(out)
}

/// The balls of one container's liquid.
#[derive(Debug, Clone)]
pub struct Liquid {
    /// The balls' bodies.
    pub particles: Vec<RigidBodyHandle>,
    /// Their parameters.
    pub spec: LiquidSpec,
    /// Index of the container it was filled into, in the world's objects.
    pub container: usize,
    /// Per ball (same order as `particles`): while it is frozen, the object it is frozen in (an
    /// index into the world's objects) and its centre in that object's body frame; `None` while
    /// it moves freely.
    pub frozen_in: Vec<Option<(usize, Vector3<f64>)>>,
}

impl Liquid {
    /// Mass of one ball (kg).
    pub fn ball_mass(&self) -> f64 {
        self.spec.mass() / self.spec.count.max(1) as f64
    }
}

/// Inserts the balls at `positions` (container frame) of a container at `container_pose`.
pub fn insert_particles(
    world: &mut PhysicsWorld,
    container_pose: &Isometry3<f64>,
    positions: &[Vector3<f64>],
    spec: &LiquidSpec,
) -> Vec<RigidBodyHandle> {
    positions
        .iter()
        .map(|p| {
            let world_p = container_pose * Point3::from(*p);
            let body = world
                .insert_body(RigidBodyBuilder::dynamic().translation(to_glam(&world_p.coords)));
            let collider = ColliderBuilder::ball(spec.radius as f32)
                .density(spec.density as f32)
                .friction(spec.friction as f32)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .restitution(0.0);
            world.insert_collider(collider, Some(body));
            body
        })
        .collect()
}

/// World position of ball `i` of `liquid`: a frozen ball's centre in its container's current
/// pose (`container_pose(object index)`), a free ball's body position.
pub fn particle_position(
    world: &PhysicsWorld,
    liquid: &Liquid,
    i: usize,
    container_pose: impl Fn(usize) -> Option<Isometry3<f64>>,
) -> Option<Vector3<f64>> {
    match liquid.frozen_in.get(i).copied().flatten() {
        Some((object, local)) => {
            container_pose(object).map(|pose| (pose * Point3::from(local)).coords)
        }
        None => liquid
            .particles
            .get(i)
            .and_then(|h| world.bodies.get(*h))
            .map(|rb| from_glam(rb.translation())),
    }
}

/// Settled layouts computed so far, keyed by the bits of their inputs.
type LayoutCache = Vec<(Vec<u64>, Vec<Vector3<f64>>)>;
static SETTLED_LAYOUTS: Mutex<LayoutCache> = Mutex::new(Vec::new());

fn layout_key(container: &CylinderSpec, spec: &LiquidSpec, settle_s: f64) -> Vec<u64> {
    let hollow = container
        .hollow
        .map_or([0.0; 3], |h| [h.wall, h.bottom, h.mouth_radius]);
    [
        container.radius,
        container.height,
        hollow[0],
        hollow[1],
        hollow[2],
        spec.radius,
        spec.density,
        spec.friction,
        settle_s,
    ]
    .iter()
    .map(|v| v.to_bits())
    .chain([spec.count as u64])
    .collect()
}

/// Ball centres (container body frame) after settling for `settle_s` in an upright, fixed
/// container at 1 kHz; `None` if the balls do not fit. Computed once per process and input.
pub fn settled_layout(
    container: &CylinderSpec,
    spec: &LiquidSpec,
    settle_s: f64,
) -> Option<Vec<Vector3<f64>>> {
    let key = layout_key(container, spec, settle_s);
    // The lock is held while settling so that concurrent callers wait for one computation.
    let mut cache = SETTLED_LAYOUTS
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some((_, layout)) = cache.iter().find(|(k, _)| *k == key) {
        return Some(layout.clone());
    }
    let grid = grid_positions(container, spec)?;
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    world.integration_parameters.dt = 0.001;
    world.integration_parameters.length_unit = 0.05;
    let body = insert_cylinder(
        &mut world,
        &Vector3::zeros(),
        container,
        ObjectMotion::Fixed,
    );
    let centre = world.bodies[body].translation();
    let pose = Isometry3::translation(0.0, 0.0, f64::from(centre.z));
    let particles = insert_particles(&mut world, &pose, &grid, spec);
    for _ in 0..(settle_s / 0.001).round() as u64 {
        world.step();
    }
    let inverse = pose.inverse();
    let layout: Vec<Vector3<f64>> = particles
        .iter()
        .filter_map(|h| world.bodies.get(*h))
        .map(|rb| (inverse * Point3::from(from_glam(rb.translation()))).coords)
        .collect();
    cache.push((key, layout.clone()));
    Some(layout)
}

//! Passive objects of the scene: a table, upright solid cylinders and hollow containers (a
//! bottle with a narrow mouth, cups).
//!
//! Every cylinder's body frame is at its centre with z along its axis. A hollow one is a
//! compound of a bottom disk, 24 wall boxes and, for a bottle, 24 boxes forming the shoulder ring
//! around the mouth; its mass is spread over those colliders by volume.

use std::f32::consts::{FRAC_PI_2, PI};

use nalgebra::{Isometry3, Vector3};
use rapier3d::prelude::*;

use crate::convert::{pose_from_rapier, to_glam};

/// Number of wall (and shoulder) boxes of a hollow cylinder.
const WALL_SEGMENTS: usize = 24;

/// The open interior of a container.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HollowSpec {
    /// Wall and shoulder thickness (m).
    pub wall: f64,
    /// Bottom thickness (m): thicker than the wall, as the base of a real glass, so that balls
    /// pressed down by the ones above cannot tunnel through it.
    pub bottom: f64,
    /// Radius of the opening at the top (m); the inner radius for an open cup.
    pub mouth_radius: f64,
}

/// An upright cylinder, solid or hollow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderSpec {
    /// Outer radius (m).
    pub radius: f64,
    /// Height (m).
    pub height: f64,
    /// Mass (kg), excluding any liquid inside.
    pub mass: f64,
    /// `Some` for a container.
    pub hollow: Option<HollowSpec>,
}

impl CylinderSpec {
    /// A solid 0.6 kg stand-in for a filled bottle: 3.3 cm radius, 17 cm tall.
    pub fn bottle() -> Self {
        Self {
            radius: 0.033,
            height: 0.17,
            mass: 0.6,
            hollow: None,
        }
    }

    /// The notes' pouring bottle (§5): inner radius 3 cm, 16 cm inside, mouth radius 20 mm,
    /// 3 mm walls, 6 mm bottom; 0.2 kg empty.
    pub fn liquid_bottle() -> Self {
        let (wall, bottom) = (0.003, 0.006);
        Self {
            radius: 0.03 + wall,
            height: 0.16 + wall + bottom,
            mass: 0.2,
            hollow: Some(HollowSpec {
                wall,
                bottom,
                mouth_radius: 0.02,
            }),
        }
    }

    /// The notes' cup (§5): inner radius 4 cm, 8 cm inside, open top, 3 mm walls, 1 cm base;
    /// 0.15 kg.
    pub fn cup() -> Self {
        let (wall, bottom) = (0.003, 0.01);
        Self {
            radius: 0.04 + wall,
            height: 0.08 + bottom,
            mass: 0.15,
            hollow: Some(HollowSpec {
                wall,
                bottom,
                mouth_radius: 0.04,
            }),
        }
    }

    /// Radius of the interior (m); the outer radius for a solid cylinder.
    pub fn inner_radius(&self) -> f64 {
        self.hollow.map_or(self.radius, |h| self.radius - h.wall)
    }

    /// Whether `p` (in the body frame: centre origin, z along the axis) lies in the interior,
    /// counting a sphere of radius `margin` around it as inside when its centre is.
    pub fn interior_contains(&self, p: &Vector3<f64>) -> bool {
        let bottom = self.hollow.map_or(0.0, |h| h.bottom);
        let half = self.height / 2.0;
        (p.x * p.x + p.y * p.y).sqrt() <= self.inner_radius()
            && p.z >= -half + bottom
            && p.z <= half
    }
}

/// How an object moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObjectMotion {
    /// Moved by forces and contacts (a bottle on the table).
    Dynamic,
    /// Moved only by setting its pose (a scripted prop).
    Kinematic,
    /// Never moves.
    Fixed,
}

/// A named object in the world.
#[derive(Debug, Clone)]
pub struct SimObject {
    /// Unique name (e.g. `bottle`, `cup#2`).
    pub name: String,
    /// Its rapier body.
    pub body: RigidBodyHandle,
    /// Its shape and mass.
    pub spec: CylinderSpec,
}

/// Inserts a fixed box (a table) centred at `center` with the given half extents.
pub fn insert_table(
    world: &mut PhysicsWorld,
    center: &Vector3<f64>,
    half_extents: &Vector3<f64>,
) -> RigidBodyHandle {
    let body = world.insert_body(RigidBodyBuilder::fixed().translation(to_glam(center)));
    let h = to_glam(half_extents);
    world.insert_collider(ColliderBuilder::cuboid(h.x, h.y, h.z), Some(body));
    body
}

/// The colliders of a cylinder, each with its volume, in the body frame.
fn cylinder_colliders(spec: &CylinderSpec) -> Vec<(ColliderBuilder, f32)> {
    let r = spec.radius as f32;
    let half = (spec.height / 2.0) as f32;
    // rapier's cylinders stand along y; turn them so the axis is the body's z.
    let upright = Vector::X * FRAC_PI_2;
    let Some(hollow) = spec.hollow else {
        let volume = PI * r * r * 2.0 * half;
        return vec![(ColliderBuilder::cylinder(half, r).rotation(upright), volume)];
    };
    let wall = hollow.wall as f32;
    let base = hollow.bottom as f32;
    let mut parts = Vec::new();
    let bottom = ColliderBuilder::cylinder(base / 2.0, r)
        .rotation(upright)
        .translation(Vector::new(0.0, 0.0, -half + base / 2.0));
    parts.push((bottom, PI * r * r * base));
    // Each box spans its segment's chord with a little overlap so no gap opens at the seams.
    let half_chord = r * (PI / WALL_SEGMENTS as f32).tan() * 1.05;
    let mouth = hollow.mouth_radius as f32;
    let inner = r - wall;
    for k in 0..WALL_SEGMENTS {
        let phi = 2.0 * PI * k as f32 / WALL_SEGMENTS as f32;
        let dir = Vector::new(phi.cos(), phi.sin(), 0.0);
        let rot = Rotation::from_axis_angle(Vector::Z, phi);
        let wall_height = 2.0 * half - base;
        let center = dir * (inner + wall / 2.0) + Vector::new(0.0, 0.0, base / 2.0);
        let wall_box = ColliderBuilder::cuboid(wall / 2.0, half_chord, wall_height / 2.0)
            .position(Pose::from_parts(center, rot));
        parts.push((wall_box, wall * 2.0 * half_chord * wall_height));
        if mouth < inner {
            let depth = inner - mouth;
            let center = dir * (mouth + depth / 2.0) + Vector::new(0.0, 0.0, half - wall / 2.0);
            let ring = ColliderBuilder::cuboid(depth / 2.0, half_chord * inner / r, wall / 2.0)
                .position(Pose::from_parts(center, rot));
            parts.push((ring, depth * 2.0 * half_chord * inner / r * wall));
        }
    }
    parts
}

/// Inserts an upright cylinder standing with its bottom centre at `bottom`.
pub fn insert_cylinder(
    world: &mut PhysicsWorld,
    bottom: &Vector3<f64>,
    spec: &CylinderSpec,
    motion: ObjectMotion,
) -> RigidBodyHandle {
    let center = bottom + Vector3::new(0.0, 0.0, spec.height / 2.0);
    let builder = match motion {
        ObjectMotion::Dynamic => RigidBodyBuilder::dynamic(),
        ObjectMotion::Kinematic => RigidBodyBuilder::kinematic_position_based(),
        ObjectMotion::Fixed => RigidBodyBuilder::fixed(),
    };
    let body = world.insert_body(builder.translation(to_glam(&center)));
    let parts = cylinder_colliders(spec);
    let total: f32 = parts.iter().map(|(_, v)| v).sum();
    let density = spec.mass as f32 / total.max(f32::EPSILON);
    for (collider, _) in parts {
        world.insert_collider(collider.density(density), Some(body));
    }
    body
}

/// World pose of a body.
pub fn body_pose(world: &PhysicsWorld, body: RigidBodyHandle) -> Option<Isometry3<f64>> {
    world
        .bodies
        .get(body)
        .map(|rb| pose_from_rapier(rb.position()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_interior_of_the_bottle_excludes_its_walls_and_the_outside() {
        let bottle = CylinderSpec::liquid_bottle();
        assert!(bottle.interior_contains(&Vector3::new(0.0, 0.0, 0.0)));
        assert!(bottle.interior_contains(&Vector3::new(0.029, 0.0, -0.07)));
        assert!(!bottle.interior_contains(&Vector3::new(0.031, 0.0, 0.0)));
        assert!(!bottle.interior_contains(&Vector3::new(0.0, 0.0, -0.082)));
        assert!(!bottle.interior_contains(&Vector3::new(0.0, 0.0, 0.09)));
    }

    #[test]
    fn a_hollow_cylinder_has_the_requested_mass_spread_over_its_parts() {
        let mut world = PhysicsWorld::new();
        let spec = CylinderSpec::liquid_bottle();
        let body = insert_cylinder(&mut world, &Vector3::zeros(), &spec, ObjectMotion::Dynamic);
        let rb = &world.bodies[body];
        // bottom + 24 walls + 24 shoulder boxes
        assert_eq!(rb.colliders().len(), 49);
        assert!((f64::from(rb.mass()) - 0.2).abs() < 1e-5, "{}", rb.mass());
    }
}

//! A pinhole camera (OpenCV convention: x right, y down, z forward) and the per-frame
//! observations it produces: pixel boxes with track ids, classes and appearance ids of
//! everything in view.
//!
//! A box is the projection of points sampled on the object's surface (two circles of 16 points
//! for a cylinder), clipped to the image; an object is in view when its clipped box is not empty
//! and at least one ray from the camera centre to its centre or to one of 5 points on its
//! surface meets the object before anything else. Track ids are the simulator's own object ids,
//! so they are the same in every frame, also after an occlusion.

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, UnitQuaternion, Vector2, Vector3};
use serde::Serialize;

/// Pinhole intrinsics in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PinholeIntrinsics {
    /// Focal length along x (px).
    pub fx: f64,
    /// Focal length along y (px).
    pub fy: f64,
    /// Principal point x (px).
    pub cx: f64,
    /// Principal point y (px).
    pub cy: f64,
    /// Image width (px).
    pub width: u32,
    /// Image height (px).
    pub height: u32,
}

impl Default for PinholeIntrinsics {
    /// A 640×480 camera with a 77° horizontal (62° vertical) field of view.
    fn default() -> Self {
        Self {
            fx: 400.0,
            fy: 400.0,
            cx: 319.5,
            cy: 239.5,
            width: 640,
            height: 480,
        }
    }
}

/// An axis-aligned box in pixels.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PixelBox {
    /// Left edge (px).
    pub x_min: f64,
    /// Top edge (px).
    pub y_min: f64,
    /// Right edge (px).
    pub x_max: f64,
    /// Bottom edge (px).
    pub y_max: f64,
}

impl PixelBox {
    /// Area in px².
    pub fn area(&self) -> f64 {
        (self.x_max - self.x_min).max(0.0) * (self.y_max - self.y_min).max(0.0)
    }
}

/// Points closer than this to the image plane (m along the optical axis) are not projected.
pub const NEAR_PLANE_M: f64 = 0.05;

/// A pinhole camera at a pose in the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PinholeCamera {
    /// Intrinsics.
    pub intrinsics: PinholeIntrinsics,
    /// Pose of the camera frame (x right, y down, z forward) in the world.
    pub world_from_camera: Isometry3<f64>,
}

impl PinholeCamera {
    /// A camera at `eye` looking at `target`, the image's up as close to world +z as possible.
    pub fn look_at(intrinsics: PinholeIntrinsics, eye: Vector3<f64>, target: Vector3<f64>) -> Self {
        let forward = (target - eye).normalize();
        let mut right = forward.cross(&Vector3::z());
        if right.norm() < 1e-9 {
            // Looking straight up or down: any right works; pick world x.
            right = Vector3::x();
        }
        let right = right.normalize();
        let down = forward.cross(&right);
        let rot = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[right, down, forward]));
        Self {
            intrinsics,
            world_from_camera: Isometry3::from_parts(
                eye.into(),
                UnitQuaternion::from_rotation_matrix(&rot),
            ),
        }
    }

    /// The robot's view: 0.6 m behind and 1.6 m above its base, looking over the table toward
    /// where people come from.
    pub fn default_view() -> Self {
        Self::look_at(
            PinholeIntrinsics::default(),
            Vector3::new(-0.6, 0.0, 1.6),
            Vector3::new(1.8, 0.0, 0.5),
        )
    }

    /// Camera centre in the world.
    pub fn centre(&self) -> Vector3<f64> {
        self.world_from_camera.translation.vector
    }

    /// Pixel of a world point, `None` behind the near plane (the pixel may lie off the image).
    pub fn project(&self, p: &Vector3<f64>) -> Option<Vector2<f64>> {
        let c = self
            .world_from_camera
            .inverse_transform_point(&Point3::from(*p));
        if c.z < NEAR_PLANE_M {
            return None;
        }
        let k = &self.intrinsics;
        Some(Vector2::new(
            k.fx * c.x / c.z + k.cx,
            k.fy * c.y / c.z + k.cy,
        ))
    }

    /// The box of the visible projections of `points`, clipped to the image; `None` when no point
    /// is in front of the camera or the clipped box is empty.
    pub fn bounding_box(&self, points: &[Vector3<f64>]) -> Option<PixelBox> {
        let pixels: Vec<Vector2<f64>> = points.iter().filter_map(|p| self.project(p)).collect();
        let first = pixels.first()?;
        let mut b = PixelBox {
            x_min: first.x,
            y_min: first.y,
            x_max: first.x,
            y_max: first.y,
        };
        for p in &pixels {
            b.x_min = b.x_min.min(p.x);
            b.y_min = b.y_min.min(p.y);
            b.x_max = b.x_max.max(p.x);
            b.y_max = b.y_max.max(p.y);
        }
        let (w, h) = (
            f64::from(self.intrinsics.width),
            f64::from(self.intrinsics.height),
        );
        let clipped = PixelBox {
            x_min: b.x_min.clamp(0.0, w),
            y_min: b.y_min.clamp(0.0, h),
            x_max: b.x_max.clamp(0.0, w),
            y_max: b.y_max.clamp(0.0, h),
        };
        (clipped.area() > 0.0).then_some(clipped)
    }
}

/// Points on an upright cylinder's surface (two circles of 16), in the world.
pub fn cylinder_outline(pose: &Isometry3<f64>, radius: f64, height: f64) -> Vec<Vector3<f64>> {
    let mut out = Vec::with_capacity(32);
    for z in [-height / 2.0, height / 2.0] {
        for k in 0..16 {
            let phi = std::f64::consts::TAU * f64::from(k) / 16.0;
            out.push((pose * Point3::new(radius * phi.cos(), radius * phi.sin(), z)).coords);
        }
    }
    out
}

/// What the camera reports about one thing in view.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EntityObservation {
    /// Stable id of the thing, the same in every frame.
    pub track_id: u32,
    /// Its class (`bottle`, `cup`, `person`, …).
    pub class: String,
    /// Id of its appearance (a stand-in for what a re-identification model would compute):
    /// derived from its name, so equal across runs and seeds.
    pub appearance_id: u32,
    /// Its box in the image.
    pub bbox: PixelBox,
    /// Pose features, for persons.
    pub pose: Option<crate::labels::PoseFeatures>,
}

/// One camera frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Observation {
    /// Simulated time of the frame (s).
    pub time_s: f64,
    /// Everything in view, by ascending track id.
    pub entities: Vec<EntityObservation>,
}

/// FNV-1a hash of a name: a stable appearance id.
pub fn appearance_id(name: &str) -> u32 {
    let mut h: u32 = 0x811c_9dc5;
    for b in name.bytes() {
        h ^= u32::from(b);
        h = h.wrapping_mul(0x0100_0193);
    }
    h
}

/// The class of an object named `class#instance` (or just `class`).
pub fn class_of(name: &str) -> &str {
    name.split('#').next().unwrap_or(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_known_point_projects_where_the_pinhole_model_puts_it() {
        let cam = PinholeCamera::look_at(
            PinholeIntrinsics::default(),
            Vector3::new(2.0, 0.0, 0.5),
            Vector3::new(0.0, 0.0, 0.5),
        );
        // 1.5 m in front, 0.3 m to the camera's right (world +y when facing −x), 0.2 m below
        // the optical axis.
        let p = Vector3::new(0.5, 0.3, 0.3);
        let px = cam.project(&p).unwrap();
        let expected = Vector2::new(400.0 * 0.3 / 1.5 + 319.5, 400.0 * 0.2 / 1.5 + 239.5);
        assert!((px - expected).norm() < 0.5, "{px} vs {expected}");
        assert!((px - Vector2::new(399.5, 292.8333333333333)).norm() < 1e-9);
    }

    #[test]
    fn points_behind_the_camera_do_not_project_and_boxes_clip_to_the_image() {
        let cam = PinholeCamera::look_at(
            PinholeIntrinsics::default(),
            Vector3::new(2.0, 0.0, 0.5),
            Vector3::new(0.0, 0.0, 0.5),
        );
        assert!(cam.project(&Vector3::new(3.0, 0.0, 0.5)).is_none());
        // Far off to the side: no box at all.
        assert!(
            cam.bounding_box(&[Vector3::new(0.0, -5.0, 0.5), Vector3::new(0.0, -5.1, 0.6)])
                .is_none()
        );
        // From the centre past the right edge: clipped at the image width.
        let b = cam
            .bounding_box(&[Vector3::new(0.0, 0.0, 0.5), Vector3::new(0.0, 2.5, 0.6)])
            .unwrap();
        assert_eq!(b.x_max, 640.0);
        assert!((b.x_min - 319.5).abs() < 1e-9);
        // And past the left edge: clipped at 0.
        let b = cam
            .bounding_box(&[Vector3::new(0.0, 0.0, 0.5), Vector3::new(0.0, -2.5, 0.6)])
            .unwrap();
        assert_eq!(b.x_min, 0.0);
    }

    #[test]
    fn classes_and_appearance_ids_come_from_names() {
        assert_eq!(class_of("cup#2"), "cup");
        assert_eq!(class_of("bottle"), "bottle");
        assert_eq!(appearance_id("cup#2"), appearance_id("cup#2"));
        assert_ne!(appearance_id("cup#1"), appearance_id("cup#2"));
    }
}

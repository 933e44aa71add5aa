//! The synthetic frame encoder: what stands in for DINOv2 on simulated observations.
//!
//! A frame is cut into a `rows × columns` lattice of patches over the image (the same lattice the
//! Patch Merger pools over). Each patch token is
//!
//! ```text
//! token[p] = Σ_e cover(e, p) · (a_e + Σ_k f_k(e) · u_k) + σ · n[p]
//! ```
//!
//! over the entities `e` in view: `cover(e, p)` ∈ [0, 1] is the fraction of patch `p` its box
//! covers, `a_e` its appearance vector (a seeded unit-variance Gaussian vector keyed by the
//! entity's appearance id, so one person or cup looks the same in every frame), `f_k(e)` its
//! pose features (persons: hand height and reach, centred on the hand's rest position and
//! scaled to about unit range; zero for objects) and `u_k` seeded Gaussian directions, one per
//! pose feature. `n` is Gaussian noise drawn from a stream keyed by (seed, frame time), so the
//! same seed and the same observation give the same tokens. The cls token is the mean of the patch tokens.
//!
//! Only what the camera reports about the current frame enters: boxes, appearance ids and pose
//! features. Nothing about a human's script, intent or future does.

use candle_core::{Device, Tensor};

use crate::model::record::{EntityObservation, Observation};
use crate::rng::{mix64, unit};

/// Settings of the synthetic encoder.
#[derive(Debug, Clone, PartialEq)]
pub struct SyntheticEncoderConfig {
    /// The patch lattice, (rows, columns); tokens are row-major.
    pub grid: (usize, usize),
    /// Token width (the model's feature width).
    pub dim: usize,
    /// Standard deviation of the per-patch noise.
    pub noise_std: f32,
    /// Seed of the appearance vectors, pose directions and noise.
    pub seed: u64,
    /// Image width (px) the boxes refer to.
    pub image_width: f64,
    /// Image height (px) the boxes refer to.
    pub image_height: f64,
}

impl SyntheticEncoderConfig {
    /// The simulator's 640×480 camera on a `grid` lattice of `dim`-wide tokens, noise 0.1.
    pub fn for_sim_camera(grid: (usize, usize), dim: usize, seed: u64) -> Self {
        Self {
            grid,
            dim,
            noise_std: 0.1,
            seed,
            image_width: 640.0,
            image_height: 480.0,
        }
    }
}

/// Tokens of one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct EncodedFrame {
    /// `rows · columns × dim` patch tokens, row-major (patch `row · columns + column`).
    pub patches: Vec<f32>,
    /// The `dim`-wide cls token.
    pub cls: Vec<f32>,
}

/// Turns one frame of observations into patch tokens and a cls token.
pub trait FrameEncoder {
    /// The patch lattice (rows, columns).
    fn grid(&self) -> (usize, usize);
    /// Token width.
    fn dim(&self) -> usize;
    /// The tokens of `frame`.
    fn encode(&self, frame: &Observation) -> EncodedFrame;
}

/// Number of pose features a person carries.
pub const POSE_FEATURES: usize = 2;

/// The synthetic encoder ([module docs](self)).
#[derive(Debug, Clone)]
pub struct SyntheticEncoder {
    config: SyntheticEncoderConfig,
    /// `POSE_FEATURES × dim` pose directions.
    pose_directions: Vec<f32>,
}

/// Lanes of the counter-based generator, so that no two uses share numbers.
const LANE_APPEARANCE: u64 = 1;
const LANE_POSE: u64 = 2;
const LANE_NOISE: u64 = 3;

/// A standard normal number from the counter-based generator (Box–Muller).
fn gaussian(seed: u64, key: u64, counter: u64, lane: u64) -> f32 {
    let u1 = unit(seed, key, 2 * counter, lane).max(1e-12);
    let u2 = unit(seed, key, 2 * counter + 1, lane);
    ((-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()) as f32
}

impl SyntheticEncoder {
    /// An encoder with `config`'s seeded directions.
    pub fn new(config: SyntheticEncoderConfig) -> Self {
        let pose_directions = (0..POSE_FEATURES)
            .flat_map(|k| {
                (0..config.dim)
                    .map(move |i| (k, i))
                    .collect::<Vec<_>>()
                    .into_iter()
            })
            .map(|(k, i)| gaussian(config.seed, k as u64, i as u64, LANE_POSE))
            .collect();
        Self {
            config,
            pose_directions,
        }
    }

    /// The settings.
    pub fn config(&self) -> &SyntheticEncoderConfig {
        &self.config
    }

    /// The appearance vector of an entity: Gaussian, keyed by the seed and its appearance id.
    pub fn appearance(&self, appearance_id: u32) -> Vec<f32> {
        (0..self.config.dim)
            .map(|i| {
                gaussian(
                    self.config.seed,
                    u64::from(appearance_id),
                    i as u64,
                    LANE_APPEARANCE,
                )
            })
            .collect()
    }

    /// The pose features of an entity, centred on the hand at rest (1.0 m high, 0.25 m in front
    /// of the torso) and scaled by 4 per metre; zero without pose.
    pub fn pose_features(entity: &EntityObservation) -> [f32; POSE_FEATURES] {
        entity.pose.map_or([0.0; POSE_FEATURES], |p| {
            [
                ((p.hand_height_m - 1.0) * 4.0) as f32,
                ((p.reach_m - 0.25) * 4.0) as f32,
            ]
        })
    }

    /// The entity's vector `a_e + Σ_k f_k(e) · u_k`.
    fn entity_vector(&self, entity: &EntityObservation) -> Vec<f32> {
        let mut v = self.appearance(entity.appearance_id);
        let dim = self.config.dim;
        for (k, f) in Self::pose_features(entity).iter().enumerate() {
            for (x, u) in v.iter_mut().zip(&self.pose_directions[k * dim..(k + 1) * dim]) {
                *x += f * u;
            }
        }
        v
    }

    /// The fraction of every patch the box covers (row-major), for a box in pixels.
    pub fn coverage(&self, bbox: [f64; 4]) -> Vec<f32> {
        coverage(
            normalised_box(bbox, self.config.image_width, self.config.image_height),
            self.config.grid,
        )
    }

    /// The tokens of `frame` as tensors: patches `(rows · columns, dim)` and cls `(dim)`.
    pub fn encode_tensors(
        &self,
        frame: &Observation,
        device: &Device,
    ) -> candle_core::Result<(Tensor, Tensor)> {
        let encoded = self.encode(frame);
        let n = self.config.grid.0 * self.config.grid.1;
        Ok((
            Tensor::from_vec(encoded.patches, (n, self.config.dim), device)?,
            Tensor::from_vec(encoded.cls, self.config.dim, device)?,
        ))
    }
}

impl FrameEncoder for SyntheticEncoder {
    fn grid(&self) -> (usize, usize) {
        self.config.grid
    }

    fn dim(&self) -> usize {
        self.config.dim
    }

    fn encode(&self, frame: &Observation) -> EncodedFrame {
        let (grid, dim) = (self.config.grid, self.config.dim);
        let n = grid.0 * grid.1;
        let mut patches = vec![0f32; n * dim];
        for entity in &frame.entities {
            let vector = self.entity_vector(entity);
            for (p, c) in self.coverage(entity.bbox.to_array()).iter().enumerate() {
                if *c > 0.0 {
                    for (x, v) in patches[p * dim..(p + 1) * dim].iter_mut().zip(&vector) {
                        *x += c * v;
                    }
                }
            }
        }
        // Frame times are multiples of the simulator's 1 ms step: key the noise by the millisecond.
        let frame_key = mix64((frame.time_s * 1000.0).round() as i64 as u64);
        let mut noise = NormalStream::new(mix64(self.config.seed ^ frame_key ^ LANE_NOISE));
        for x in patches.iter_mut() {
            *x += self.config.noise_std * noise.next();
        }
        let mut cls = vec![0f32; dim];
        for p in 0..n {
            for (c, x) in cls.iter_mut().zip(&patches[p * dim..(p + 1) * dim]) {
                *c += x / n as f32;
            }
        }
        EncodedFrame { patches, cls }
    }
}

/// A pixel box as `[x1, y1, x2, y2]` in [0, 1] image coordinates (clamped).
pub fn normalised_box(bbox: [f64; 4], width: f64, height: f64) -> [f64; 4] {
    [
        (bbox[0] / width).clamp(0.0, 1.0),
        (bbox[1] / height).clamp(0.0, 1.0),
        (bbox[2] / width).clamp(0.0, 1.0),
        (bbox[3] / height).clamp(0.0, 1.0),
    ]
}

/// The fraction of every cell of a `(rows, columns)` lattice over the unit square that the
/// normalised box covers (row-major): 2-D average pooling of the box's indicator.
pub fn coverage(unit_box: [f64; 4], grid: (usize, usize)) -> Vec<f32> {
    let (rows, cols) = grid;
    let overlap = |lo: f64, hi: f64, cell: usize, cells: usize| {
        let g = cells as f64;
        let (a, b) = (cell as f64 / g, (cell + 1) as f64 / g);
        ((hi.min(b) - lo.max(a)).max(0.0) * g) as f32
    };
    let mut out = vec![0f32; rows * cols];
    for row in 0..rows {
        let fy = overlap(unit_box[1], unit_box[3], row, rows);
        if fy == 0.0 {
            continue;
        }
        for col in 0..cols {
            out[row * cols + col] = fy * overlap(unit_box[0], unit_box[2], col, cols);
        }
    }
    out
}

/// Standard normal numbers from a SplitMix64 stream (Box–Muller, both outputs used).
#[derive(Debug, Clone)]
struct NormalStream {
    state: u64,
    spare: Option<f32>,
}

impl NormalStream {
    fn new(seed: u64) -> Self {
        Self {
            state: seed,
            spare: None,
        }
    }

    fn uniform(&mut self) -> f64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn next(&mut self) -> f32 {
        if let Some(s) = self.spare.take() {
            return s;
        }
        let u1 = self.uniform().max(1e-12);
        let u2 = self.uniform();
        let r = (-2.0 * u1.ln()).sqrt();
        let phi = std::f64::consts::TAU * u2;
        self.spare = Some((r * phi.sin()) as f32);
        (r * phi.cos()) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::record::{PixelBox, PoseFeatures};

    fn entity(track: u32, appearance: u32, bbox: [f64; 4], pose: Option<(f64, f64)>) -> EntityObservation {
        EntityObservation {
            track_id: track,
            class: if pose.is_some() { "person" } else { "cup" }.into(),
            appearance_id: appearance,
            bbox: PixelBox {
                x_min: bbox[0],
                y_min: bbox[1],
                x_max: bbox[2],
                y_max: bbox[3],
            },
            pose: pose.map(|(h, r)| PoseFeatures {
                hand_height_m: h,
                reach_m: r,
            }),
        }
    }

    fn config(noise: f32) -> SyntheticEncoderConfig {
        SyntheticEncoderConfig {
            noise_std: noise,
            ..SyntheticEncoderConfig::for_sim_camera((4, 4), 8, 7)
        }
    }

    #[test]
    fn coverage_is_the_covered_fraction_of_each_cell() {
        // The left half of the top row, and half of the second cell.
        let c = coverage([0.0, 0.0, 0.375, 0.25], (4, 4));
        assert_eq!(&c[..4], &[1.0, 0.5, 0.0, 0.0]);
        assert!(c[4..].iter().all(|x| *x == 0.0));
        let total: f32 = coverage([0.1, 0.2, 0.7, 0.9], (4, 4)).iter().sum();
        // A 2 × 4 lattice: a row is half the image high, so the box covers half a cell.
        assert_eq!(&coverage([0.0, 0.0, 0.25, 0.25], (2, 4))[..5], &[0.5, 0.0, 0.0, 0.0, 0.0]);
        assert!((total - 0.6 * 0.7 * 16.0).abs() < 1e-5);
    }

    #[test]
    fn a_token_is_the_covering_entities_vectors_plus_noise() {
        let enc = SyntheticEncoder::new(config(0.0));
        // A cup over the top-left patch, a person over the top-left two patches with the hand at rest.
        let cup = entity(2, 11, [0.0, 0.0, 160.0, 120.0], None);
        let person = entity(101, 12, [0.0, 0.0, 320.0, 120.0], Some((1.0, 0.25)));
        let frame = Observation {
            time_s: 1.0,
            entities: vec![cup, person],
        };
        let out = enc.encode(&frame);
        let (a_cup, a_person) = (enc.appearance(11), enc.appearance(12));
        for i in 0..8 {
            assert!((out.patches[i] - (a_cup[i] + a_person[i])).abs() < 1e-5);
            assert!((out.patches[8 + i] - a_person[i]).abs() < 1e-5);
            assert_eq!(out.patches[2 * 8 + i], 0.0);
        }
        // Raising the hand changes the person's tokens and nothing else.
        let mut raised = frame.clone();
        raised.entities[1].pose = Some(PoseFeatures {
            hand_height_m: 1.2,
            reach_m: 0.25,
        });
        let out2 = enc.encode(&raised);
        assert_ne!(out.patches[8..16], out2.patches[8..16]);
        assert_eq!(out.patches[16..], out2.patches[16..]);
        let mean0: f32 = (0..16).map(|p| out.patches[p * 8]).sum::<f32>() / 16.0;
        assert!((out.cls[0] - mean0).abs() < 1e-5);
    }

    #[test]
    fn tokens_are_deterministic_per_seed_and_the_noise_differs_across_frames() {
        let frame = |t| Observation {
            time_s: t,
            entities: vec![entity(2, 11, [10.0, 20.0, 200.0, 300.0], None)],
        };
        let a = SyntheticEncoder::new(config(0.1));
        let b = SyntheticEncoder::new(config(0.1));
        assert_eq!(a.encode(&frame(1.0)), b.encode(&frame(1.0)));
        assert_ne!(a.encode(&frame(1.0)).patches, a.encode(&frame(2.0)).patches);
        let other_seed = SyntheticEncoder::new(SyntheticEncoderConfig { seed: 8, ..config(0.1) });
        assert_ne!(a.encode(&frame(1.0)), other_seed.encode(&frame(1.0)));
        let (patches, cls) = a.encode_tensors(&frame(1.0), &Device::Cpu).unwrap();
        assert_eq!(patches.dims(), &[16, 8]);
        assert_eq!(cls.dims(), &[8]);
    }
}

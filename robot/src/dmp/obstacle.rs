//! Obstacle avoidance for position DMPs: a coupling term added to the transformation
//! system's acceleration, in the spirit of Park et al. (Humanoids 2008, "Movement
//! reproduction and obstacle avoidance with dynamic movement primitives and potential
//! fields") with the steering idea of Hoffmann et al. (ICRA 2009): near an obstacle the
//! trajectory is pushed away along the obstacle's outward normal by
//!
//! - a static barrier `k (1/d − 1/d₀) / d²` for `d < d₀`, which grows without bound as the
//!   clearance margin is used up (`d` is the distance to the obstacle's surface minus the
//!   clearance to keep), so a rollout never gets closer than the clearance; and
//! - a dynamic term `λ cos^β(θ) ‖v‖ / d²` for motion heading toward the obstacle (θ between
//!   the velocity and the direction to the obstacle), which steers early instead of
//!   braking late.
//!
//! Both vanish beyond the influence distance `d₀`: a rollout whose path stays farther than
//! `d₀ + clearance` from every obstacle is identical, sample for sample, to one without
//! obstacles (the movement_primitives reference still holds).
//!
//! Obstacles are vertical capsules — a segment from `bottom` to `top` on one vertical axis
//! with a radius — which cover cups, bottles and, with a large radius and a low top, the
//! edge of a table; a sphere is a capsule of zero height.
//!
//! The term acts on the TCP and, optionally, on points fixed in the TCP's frame
//! ([`ObstacleAvoidance::body`]: what the hand holds, e.g. the bottom of a bottle 15 cm
//! below the grasp), each placed with the rollout's orientation at that step; their pushes
//! add up on the TCP's translation. A tilted bottle's bottom sweeps far from the hand, where
//! a keep-out around the TCP alone lets it touch a cup.

use nalgebra::{UnitQuaternion, Vector3};

/// One obstacle: the points within `radius` of the vertical segment from `(x, y, bottom)` to
/// `(x, y, top)` (m, the robot's base frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obstacle {
    /// The axis's x and y (m).
    pub x: f64,
    /// The axis's y (m).
    pub y: f64,
    /// The segment's lower end (m).
    pub bottom: f64,
    /// The segment's upper end (m), ≥ `bottom`.
    pub top: f64,
    /// The radius around the segment (m), ≥ 0.
    pub radius: f64,
}

impl Obstacle {
    /// A sphere of `radius` around `center`.
    pub fn sphere(center: Vector3<f64>, radius: f64) -> Self {
        Self {
            x: center.x,
            y: center.y,
            bottom: center.z,
            top: center.z,
            radius,
        }
    }

    /// A vertical capsule of `radius` around the axis at `(x, y)` from `bottom` to `top`.
    pub fn vertical(x: f64, y: f64, bottom: f64, top: f64, radius: f64) -> Self {
        Self {
            x,
            y,
            bottom: bottom.min(top),
            top: top.max(bottom),
            radius,
        }
    }

    /// The distance from `p` to the obstacle's surface (negative inside) and the outward
    /// unit normal at the nearest point.
    pub fn distance(&self, p: &Vector3<f64>) -> (f64, Vector3<f64>) {
        let axis = Vector3::new(self.x, self.y, p.z.clamp(self.bottom, self.top));
        let d = p - axis;
        let n = d.norm();
        let normal = if n > 1e-12 {
            d / n
        } else {
            // On the axis: push horizontally along x (any direction is as good).
            Vector3::x()
        };
        (n - self.radius, normal)
    }
}

/// The coupling term's gains and the clearance it keeps.
#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleAvoidance {
    /// The obstacles.
    pub obstacles: Vec<Obstacle>,
    /// Distance to keep from every obstacle's surface (m).
    pub clearance: f64,
    /// Influence distance `d₀` beyond the clearance (m): farther, the term is zero.
    pub influence: f64,
    /// Static barrier gain `k` (m⁴/s²).
    pub barrier_gain: f64,
    /// Dynamic steering gain `λ` (m/s).
    pub steering_gain: f64,
    /// Exponent β of the heading factor `cos^β θ`.
    pub steering_exponent: f64,
    /// The largest coupling acceleration (m/s²): a rollout that starts inside an obstacle's
    /// margin is pushed out, not thrown.
    pub max_acceleration: f64,
    /// The rollout's goal, when known ([`crate::dmp::CartesianRollout::with_avoidance`] sets
    /// it): an obstacle nearer the goal than `clearance + influence` acts only within the
    /// goal's own distance, so the term is zero at the goal and the rollout still converges
    /// to it (a cup standing 12 cm from the bottle to grasp would otherwise hold the hand
    /// short of it); an obstacle within `clearance` of the goal is not avoided (the goal needs
    /// that place).
    pub goal: Option<Vector3<f64>>,
    /// The goal's orientation, when known: where [`Self::body`]'s points are at the goal.
    pub goal_orientation: Option<UnitQuaternion<f64>>,
    /// Points in the TCP's frame (m) kept clear like the TCP itself (empty: the TCP only).
    pub body: Vec<Vector3<f64>>,
}

/// The smallest margin the barrier is evaluated at (m): below it the push is capped, so
/// the term stays finite.
const MIN_MARGIN_M: f64 = 1e-3;

impl ObstacleAvoidance {
    /// Avoids `obstacles`, keeping `clearance` (m), with the default gains (influence 6 cm,
    /// barrier 2·10⁻⁴ m⁴/s², steering 0.5 m/s, β = 2, at most 30 m/s²).
    pub fn new(obstacles: Vec<Obstacle>, clearance: f64) -> Self {
        Self {
            obstacles,
            clearance,
            influence: 0.06,
            barrier_gain: 2e-4,
            steering_gain: 0.5,
            steering_exponent: 2.0,
            max_acceleration: 30.0,
            goal: None,
            goal_orientation: None,
            body: Vec::new(),
        }
    }

    /// Also keeps `points` (m, in the TCP's frame) clear: what the hand holds.
    pub fn with_body(mut self, points: Vec<Vector3<f64>>) -> Self {
        self.body = points;
        self
    }

    /// Whether the term can be non-zero anywhere.
    pub fn is_active(&self) -> bool {
        !self.obstacles.is_empty()
    }

    /// The coupling acceleration (m/s²) at TCP position `y` with velocity `v` and
    /// orientation `orientation` (which places [`Self::body`]'s points). Each obstacle acts
    /// once, on whichever of the TCP and the body's points is nearest to it (so a body
    /// hanging straight under the TCP adds nothing to a vertical capsule's push).
    pub fn acceleration(
        &self,
        y: &Vector3<f64>,
        v: &Vector3<f64>,
        orientation: &UnitQuaternion<f64>,
    ) -> Vector3<f64> {
        let origin = Vector3::zeros();
        let points: Vec<(Vector3<f64>, &Vector3<f64>)> = std::iter::once((*y, &origin))
            .chain(self.body.iter().map(|r| (y + orientation * r, r)))
            .collect();
        let mut a = Vector3::zeros();
        for o in &self.obstacles {
            let nearest = points
                .iter()
                .map(|(p, r)| (o.distance(p), *r))
                .min_by(|((a, _), _), ((b, _), _)| a.total_cmp(b));
            let Some(((surface, normal), r)) = nearest else {
                continue;
            };
            let influence = match &self.goal {
                Some(g) => {
                    let at_goal = match &self.goal_orientation {
                        Some(q) => g + q * r,
                        None => g + r,
                    };
                    self.influence.min(o.distance(&at_goal).0 - self.clearance)
                }
                None => self.influence,
            };
            if influence <= MIN_MARGIN_M {
                continue;
            }
            let d = surface - self.clearance;
            if d >= influence {
                continue;
            }
            let d = d.max(MIN_MARGIN_M);
            let barrier = self.barrier_gain * (1.0 / d - 1.0 / influence) / (d * d);
            let speed = v.norm();
            let toward = if speed > 1e-9 {
                (-v.dot(&normal) / speed).max(0.0)
            } else {
                0.0
            };
            let steering =
                self.steering_gain * toward.powf(self.steering_exponent) * speed / (d * d);
            a += normal * (barrier + steering);
        }
        let n = a.norm();
        if n > self.max_acceleration {
            a *= self.max_acceleration / n;
        }
        a
    }

    /// The smallest distance from `p` to any obstacle's surface (m; +∞ without obstacles).
    pub fn clearance_at(&self, p: &Vector3<f64>) -> f64 {
        self.obstacles
            .iter()
            .map(|o| o.distance(p).0)
            .fold(f64::INFINITY, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion};

    use super::*;
    use crate::dmp::{CartesianDmp, CartesianSample, Demonstration, DmpParams};

    /// A 2 s minimum-jerk reach from (0.3, −0.2, 0.3) to (0.3, 0.2, 0.3), orientation fixed.
    fn reach() -> CartesianDmp {
        let times: Vec<f64> = (0..=2000).map(|k| k as f64 * 0.001).collect();
        let (a, b) = (Vector3::new(0.3, -0.2, 0.3), Vector3::new(0.3, 0.2, 0.3));
        let positions = times
            .iter()
            .map(|t| {
                let s = t / 2.0;
                a + (b - a) * (10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5))
            })
            .collect();
        let orientations = vec![UnitQuaternion::identity(); times.len()];
        let demo = Demonstration::new(times, positions, orientations).unwrap();
        CartesianDmp::fit(&demo, DmpParams::default()).unwrap()
    }

    fn rollout(dmp: &CartesianDmp, avoid: Option<ObstacleAvoidance>) -> Vec<CartesianSample> {
        let pose = |v: Vector3<f64>| {
            Isometry3::from_parts(Translation3::from(v), UnitQuaternion::identity())
        };
        let mut r = dmp
            .execute(
                &pose(Vector3::new(0.3, -0.2, 0.3)),
                &pose(Vector3::new(0.3, 0.2, 0.3)),
                2.0,
            )
            .unwrap();
        if let Some(a) = avoid {
            r = r.with_avoidance(a);
        }
        let mut out = vec![r.sample()];
        for k in 1..=3000 {
            out.push(r.advance_to(k as f64 * 0.001).unwrap());
        }
        out
    }

    #[test]
    fn a_rollout_keeps_the_clearance_from_an_obstacle_on_its_path_and_still_arrives() {
        let dmp = reach();
        // A cup-sized capsule standing 1 cm off the straight path, half-way.
        let cup = Obstacle::vertical(0.31, 0.0, 0.2, 0.32, 0.05);
        let avoid = ObstacleAvoidance::new(vec![cup], 0.02);
        let plain = rollout(&dmp, None);
        let coupled = rollout(&dmp, Some(avoid.clone()));
        let min_plain = plain
            .iter()
            .map(|s| avoid.clearance_at(&s.position))
            .fold(f64::INFINITY, f64::min);
        let min_coupled = coupled
            .iter()
            .map(|s| avoid.clearance_at(&s.position))
            .fold(f64::INFINITY, f64::min);
        assert!(
            min_plain < 0.0,
            "the plain path goes through it: {min_plain} m"
        );
        assert!(min_coupled >= 0.02, "clearance {min_coupled} m");
        let end = coupled.last().unwrap().position;
        assert!(
            (end - Vector3::new(0.3, 0.2, 0.3)).norm() < 0.005,
            "ends at {end:?}"
        );
        assert!(
            coupled
                .iter()
                .all(|s| s.position.iter().all(|v| v.is_finite()))
        );
    }

    #[test]
    fn a_sphere_is_passed_at_the_clearance() {
        let dmp = reach();
        let ball = Obstacle::sphere(Vector3::new(0.3, 0.0, 0.295), 0.03);
        let avoid = ObstacleAvoidance::new(vec![ball], 0.02);
        let min = rollout(&dmp, Some(avoid.clone()))
            .iter()
            .map(|s| avoid.clearance_at(&s.position))
            .fold(f64::INFINITY, f64::min);
        assert!(min >= 0.02, "clearance {min} m");
    }

    #[test]
    fn obstacles_out_of_reach_change_nothing() {
        let dmp = reach();
        let plain = rollout(&dmp, None);
        // 10 cm from the path: beyond clearance + influence (2 + 6 cm).
        let far = ObstacleAvoidance::new(vec![Obstacle::vertical(0.45, 0.0, 0.0, 0.4, 0.05)], 0.02);
        assert_eq!(plain, rollout(&dmp, Some(far)));
        assert_eq!(
            plain,
            rollout(&dmp, Some(ObstacleAvoidance::new(vec![], 0.02)))
        );
    }

    #[test]
    fn an_obstacle_near_the_goal_still_lets_the_rollout_arrive() {
        let dmp = reach();
        // A cup-sized capsule whose surface is 4 cm from the goal: within clearance +
        // influence (8 cm), so without the goal the barrier pushes at the goal itself.
        let goal = Vector3::new(0.3, 0.2, 0.3);
        let near = Obstacle::vertical(0.3, 0.29, 0.2, 0.32, 0.05);
        let mut avoid = ObstacleAvoidance::new(vec![near], 0.02);
        let at_rest = Vector3::zeros();
        let upright = UnitQuaternion::identity();
        assert!(avoid.acceleration(&goal, &at_rest, &upright).norm() > 0.01);
        avoid.goal = Some(goal);
        assert_eq!(
            avoid.acceleration(&goal, &at_rest, &upright),
            Vector3::zeros()
        );
        // The rollout (which fits the term to its goal) arrives and keeps the clearance.
        let samples = rollout(&dmp, Some(avoid.clone()));
        let end = samples.last().unwrap().position;
        assert!((end - goal).norm() < 0.002, "ends at {end:?}");
        let min = samples
            .iter()
            .map(|s| avoid.clearance_at(&s.position))
            .fold(f64::INFINITY, f64::min);
        assert!(min >= 0.02, "clearance {min} m");
    }

    #[test]
    fn distances_are_to_the_capsule_surface() {
        let o = Obstacle::vertical(0.0, 0.0, 0.0, 1.0, 0.1);
        let (d, n) = o.distance(&Vector3::new(0.3, 0.0, 0.5));
        assert!((d - 0.2).abs() < 1e-12 && (n - Vector3::x()).norm() < 1e-12);
        let (d, n) = o.distance(&Vector3::new(0.0, 0.0, 1.5));
        assert!((d - 0.4).abs() < 1e-12 && (n - Vector3::z()).norm() < 1e-12);
    }

    #[test]
    fn a_held_body_point_is_kept_clear_where_the_tcp_alone_would_touch() {
        let dmp = reach();
        // The hand passes 9 cm beside a cup; what it holds reaches 8 cm toward it (a point
        // fixed in the TCP's frame, here +x with the orientation fixed).
        let cup = Obstacle::vertical(0.39, 0.0, 0.2, 0.32, 0.03);
        let held = Vector3::new(0.08, 0.0, 0.0);
        let tcp_only = ObstacleAvoidance::new(vec![cup], 0.02);
        let with_body = tcp_only.clone().with_body(vec![held]);
        let body_clearance = |samples: &[CartesianSample]| {
            samples
                .iter()
                .map(|s| tcp_only.clearance_at(&(s.position + s.orientation * held)))
                .fold(f64::INFINITY, f64::min)
        };
        let plain = rollout(&dmp, Some(tcp_only.clone()));
        assert!(
            body_clearance(&plain) < 0.0,
            "the TCP's keep-out alone lets the held point into the cup: {} m",
            body_clearance(&plain)
        );
        let kept = rollout(&dmp, Some(with_body));
        assert!(
            body_clearance(&kept) >= 0.02,
            "held point clearance {} m",
            body_clearance(&kept)
        );
        let end = kept.last().unwrap().position;
        assert!(
            (end - Vector3::new(0.3, 0.2, 0.3)).norm() < 0.005,
            "ends at {end:?}"
        );
    }
}

//! `sim-oracle`: predictions made from ground-truth labels through a seeded noise model.
//!
//! # The noise model
//!
//! At a step at local time `now` the oracle observes the world as it was at
//! `t_obs = now − latency` (nothing before `latency` has passed) and, for every human–object
//! pair present at `t_obs` ([`GroundTruth::pairs_at`]), every configured predicate and every
//! horizon τ, looks up the truth `y` = "the label is in [`GroundTruth::labels_at`]`(t_obs + τ)`".
//! The prediction is stamped `t_obs`.
//!
//! - **Evidence.** Each (human, object, predicate, τ) keeps an evidence level `e ∈ [0, 1]`
//!   that starts at 0 when the pair first appears and follows the truth with a first-order
//!   lag: `e ← e + (y − e)·(1 − exp(−Δt / rise_time))`, where Δt is the time since that
//!   key's previous observation.
//! - **Errors.** Each sample is an error with probability `false_negative_rate` when `y` is
//!   true and `false_positive_rate` when it is false, drawn independently per sample.
//! - **Confidence.** A correct positive: `clamp(e + n, 0.5, 1)`; a correct negative:
//!   `clamp(e + n, 0, 0.5⁻)`, with `n` uniform in `[−jitter, jitter]`, so confidence rises
//!   with the evidence and stays on the right side of the decision threshold 0.5
//!   ([`DECISION_THRESHOLD`]). A miss (false negative) is uniform in `[0.2, 0.5)`, a false
//!   alarm (false positive) uniform in `[0.5, 0.8)`.
//!
//! So, judged at 0.5, the observed false-positive and false-negative rates are the
//! configured ones. Randomness comes from a counter-based generator keyed by
//! (seed, key, step number): the same seed and the same sequence of steps give the same
//! predictions, whatever order pairs come in.

use std::collections::{HashMap, HashSet};
use std::time::Duration;

use crate::health::{Health, HealthThresholds};
use crate::ids::{ObjectInstance, TrackId};
use crate::interaction::Interaction;
use crate::prediction::{HoiPrediction, PerceptionFrame, TrackedObject};
use crate::rng::{fnv1a, unit};
use crate::{Perception, SourceStats};

/// The threshold at which the oracle's false-positive and false-negative rates are defined.
pub const DECISION_THRESHOLD: f64 = 0.5;

/// A ground-truth fact: human `human` is in `interaction` with `object`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Label {
    /// The human's track id.
    pub human: TrackId,
    /// The object.
    pub object: ObjectInstance,
    /// The predicate.
    pub interaction: Interaction,
}

/// The world's ground truth, by time (the simulator implements it).
pub trait GroundTruth {
    /// The labels that hold at `t` (every other (pair, predicate) is false).
    fn labels_at(&self, t: Duration) -> Vec<Label>;

    /// Every human–object pair in the scene at `t`, the pairs the oracle predicts for.
    /// The default takes the pairs that have some label at `t`.
    fn pairs_at(&self, t: Duration) -> Vec<(TrackId, ObjectInstance)> {
        let mut v: Vec<_> = self
            .labels_at(t)
            .into_iter()
            .map(|l| (l.human, l.object))
            .collect();
        v.sort();
        v.dedup();
        v
    }

    /// The objects and their poses at `t` (default: none).
    fn objects_at(&self, t: Duration) -> Vec<TrackedObject> {
        let _ = t;
        Vec::new()
    }
}

/// Settings of the noise model.
#[derive(Debug, Clone, PartialEq)]
pub struct OracleConfig {
    /// The seed of every random draw.
    pub seed: u64,
    /// The predicates to predict (default `next_to`, `hold`).
    pub interactions: Vec<Interaction>,
    /// The horizons in seconds (default 0, 1, 3, 5: the model's heads).
    pub horizons_s: Vec<f64>,
    /// Probability that a negative sample is reported at or above 0.5 (default 0.02).
    pub false_positive_rate: f64,
    /// Probability that a positive sample is reported below 0.5 (default 0.05).
    pub false_negative_rate: f64,
    /// Seconds from observation to availability (default 0.1).
    pub latency_s: f64,
    /// Time constant of the evidence lag, in seconds (default 0.5).
    pub rise_time_s: f64,
    /// Half-width of the uniform confidence noise (default 0.05).
    pub jitter: f64,
    /// When the source turns stale and lost.
    pub health: HealthThresholds,
}

impl Default for OracleConfig {
    fn default() -> Self {
        OracleConfig {
            seed: 0,
            interactions: vec![Interaction::NextTo, Interaction::Hold],
            horizons_s: vec![0.0, 1.0, 3.0, 5.0],
            false_positive_rate: 0.02,
            false_negative_rate: 0.05,
            latency_s: 0.1,
            rise_time_s: 0.5,
            jitter: 0.05,
            health: HealthThresholds::default(),
        }
    }
}

/// A noise-model setting out of range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("oracle setting `{setting}` = {value}: {reason}")]
pub struct OracleConfigError {
    /// The setting.
    pub setting: &'static str,
    /// Its value.
    pub value: f64,
    /// The allowed range.
    pub reason: &'static str,
}

impl OracleConfig {
    /// Checks every setting's range.
    pub fn validate(&self) -> Result<(), OracleConfigError> {
        let check = |setting, value: f64, ok: bool, reason| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(OracleConfigError {
                    setting,
                    value,
                    reason,
                })
            }
        };
        let fp = self.false_positive_rate;
        let fn_ = self.false_negative_rate;
        check(
            "false_positive_rate",
            fp,
            (0.0..=1.0).contains(&fp),
            "must lie in [0, 1]",
        )?;
        check(
            "false_negative_rate",
            fn_,
            (0.0..=1.0).contains(&fn_),
            "must lie in [0, 1]",
        )?;
        check(
            "latency_s",
            self.latency_s,
            self.latency_s >= 0.0,
            "must be ≥ 0",
        )?;
        check(
            "rise_time_s",
            self.rise_time_s,
            self.rise_time_s > 0.0,
            "must be > 0",
        )?;
        check(
            "jitter",
            self.jitter,
            (0.0..=0.5).contains(&self.jitter),
            "must lie in [0, 0.5]",
        )?;
        for h in &self.horizons_s {
            check("horizons_s", *h, *h >= 0.0, "must be ≥ 0")?;
        }
        Ok(())
    }
}

#[derive(Debug, Clone, Copy)]
struct Evidence {
    level: f64,
    last: Duration,
}

/// The noise model, stepped with a [`GroundTruth`] (see the module documentation).
#[derive(Debug, Clone)]
pub struct Oracle {
    config: OracleConfig,
    evidence: HashMap<String, Evidence>,
    steps: u64,
}

/// Largest confidence that still counts as below the decision threshold.
const BELOW: f64 = DECISION_THRESHOLD - 1e-9;

impl Oracle {
    /// An oracle with these settings.
    pub fn new(config: OracleConfig) -> Result<Self, OracleConfigError> {
        config.validate()?;
        Ok(Oracle {
            config,
            evidence: HashMap::new(),
            steps: 0,
        })
    }

    /// The settings.
    pub fn config(&self) -> &OracleConfig {
        &self.config
    }

    /// The observation time of a step at `now`, `None` before `latency` has passed.
    pub fn observation_time(&self, now: Duration) -> Option<Duration> {
        now.checked_sub(Duration::from_secs_f64(self.config.latency_s))
    }

    /// One step at `now`: predictions for every pair, predicate and horizon.
    pub fn predict(&mut self, truth: &dyn GroundTruth, now: Duration) -> PerceptionFrame {
        let Some(t_obs) = self.observation_time(now) else {
            return PerceptionFrame {
                time: now,
                ..PerceptionFrame::default()
            };
        };
        self.steps += 1;
        let c = &self.config;
        let pairs = truth.pairs_at(t_obs);
        let labels: Vec<Vec<Label>> = c
            .horizons_s
            .iter()
            .map(|h| truth.labels_at(t_obs + Duration::from_secs_f64(*h)))
            .collect();
        let mut predictions = Vec::with_capacity(pairs.len() * c.interactions.len() * labels.len());
        let mut seen = HashSet::new();
        for (human, object) in &pairs {
            for interaction in &c.interactions {
                for (hi, (h, labels_at_h)) in c.horizons_s.iter().zip(&labels).enumerate() {
                    let y = labels_at_h.iter().any(|l| {
                        l.human == *human && &l.object == object && &l.interaction == interaction
                    });
                    let key = format!("{human}|{object}|{interaction}|{hi}");
                    let e = self.evidence.entry(key.clone()).or_insert(Evidence {
                        level: 0.0,
                        last: t_obs,
                    });
                    let dt = t_obs.saturating_sub(e.last).as_secs_f64();
                    let alpha = 1.0 - (-dt / c.rise_time_s).exp();
                    e.level += (if y { 1.0 } else { 0.0 } - e.level) * alpha;
                    e.last = t_obs;
                    let k = fnv1a(key.as_bytes());
                    let u_err = unit(c.seed, k, self.steps, 0);
                    let u = unit(c.seed, k, self.steps, 1);
                    let rate = if y {
                        c.false_negative_rate
                    } else {
                        c.false_positive_rate
                    };
                    let noise = c.jitter * (2.0 * u - 1.0);
                    let confidence = match (y, u_err < rate) {
                        (true, false) => (e.level + noise).clamp(DECISION_THRESHOLD, 1.0),
                        (false, false) => (e.level + noise).clamp(0.0, BELOW),
                        (true, true) => (0.2 + 0.3 * u).min(BELOW),
                        (false, true) => DECISION_THRESHOLD + 0.3 * u,
                    };
                    seen.insert(key);
                    predictions.push(HoiPrediction {
                        time: t_obs,
                        human: *human,
                        object: object.track,
                        object_class: object.class.clone(),
                        interaction: interaction.clone(),
                        horizon_s: *h,
                        confidence,
                    });
                }
            }
        }
        // A pair that left the scene starts from no evidence when it comes back.
        self.evidence.retain(|k, _| seen.contains(k));
        let objects = truth.objects_at(t_obs);
        PerceptionFrame {
            time: now,
            predictions,
            objects,
        }
    }
}

/// A [`Perception`] source: an [`Oracle`] over a [`GroundTruth`] it owns.
pub struct OracleSource<G> {
    oracle: Oracle,
    truth: G,
    last_update: Option<Duration>,
    stats: SourceStats,
}

impl<G: GroundTruth> OracleSource<G> {
    /// The oracle `config` over `truth`.
    pub fn new(truth: G, config: OracleConfig) -> Result<Self, OracleConfigError> {
        Ok(OracleSource {
            oracle: Oracle::new(config)?,
            truth,
            last_update: None,
            stats: SourceStats::default(),
        })
    }

    /// The ground truth.
    pub fn truth(&self) -> &G {
        &self.truth
    }

    /// The ground truth, mutably (the simulator updates it between steps).
    pub fn truth_mut(&mut self) -> &mut G {
        &mut self.truth
    }
}

impl<G: GroundTruth + Send> Perception for OracleSource<G> {
    fn name(&self) -> String {
        "sim-oracle".into()
    }

    fn step(&mut self, now: Duration) -> PerceptionFrame {
        let frame = self.oracle.predict(&self.truth, now);
        if self.oracle.observation_time(now).is_some() {
            self.last_update = Some(now);
            self.stats.messages += 1;
            self.stats.predictions += frame.predictions.len() as u64;
        }
        frame
    }

    fn health(&self, now: Duration) -> Health {
        self.oracle.config.health.classify(self.last_update, now)
    }

    fn stats(&self) -> SourceStats {
        self.stats.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Human 1 is next to cup#1 during [0, 5) s, [10, 15) s, … and never holds it.
    struct Toggling;

    impl GroundTruth for Toggling {
        fn labels_at(&self, t: Duration) -> Vec<Label> {
            if (t.as_secs_f64() / 5.0).floor() as u64 % 2 == 0 {
                vec![Label {
                    human: TrackId(1),
                    object: ObjectInstance::new("cup", 1),
                    interaction: Interaction::NextTo,
                }]
            } else {
                Vec::new()
            }
        }
        fn pairs_at(&self, _t: Duration) -> Vec<(TrackId, ObjectInstance)> {
            vec![(TrackId(1), ObjectInstance::new("cup", 1))]
        }
    }

    fn ms(n: u64) -> Duration {
        Duration::from_millis(n)
    }

    fn config(fp: f64, fn_: f64) -> OracleConfig {
        OracleConfig {
            seed: 42,
            horizons_s: vec![0.0],
            false_positive_rate: fp,
            false_negative_rate: fn_,
            ..OracleConfig::default()
        }
    }

    /// Observed (FP, FN, negatives, positives) of `next_to` at τ = 0 over `steps` 10 Hz steps.
    fn observed_rates(cfg: OracleConfig, steps: u64) -> (f64, f64, u64, u64) {
        let mut o = Oracle::new(cfg).unwrap();
        let (mut fp, mut fn_, mut neg, mut pos) = (0u64, 0u64, 0u64, 0u64);
        for i in 1..=steps {
            let now = ms(100 * i);
            let t_obs = o.observation_time(now).unwrap();
            let truth = !Toggling.labels_at(t_obs).is_empty();
            let f = o.predict(&Toggling, now);
            let p = f
                .predictions
                .iter()
                .find(|p| p.interaction == Interaction::NextTo)
                .unwrap();
            let said = p.confidence >= DECISION_THRESHOLD;
            if truth {
                pos += 1;
                fn_ += u64::from(!said);
            } else {
                neg += 1;
                fp += u64::from(said);
            }
        }
        (fp as f64 / neg as f64, fn_ as f64 / pos as f64, neg, pos)
    }

    #[test]
    fn observed_error_rates_match_the_configured_ones() {
        for (cfg_fp, cfg_fn) in [(0.05, 0.10), (0.02, 0.05), (0.2, 0.0)] {
            let (fp, fn_, neg, pos) = observed_rates(config(cfg_fp, cfg_fn), 20_000);
            assert!(
                neg >= 10_000 && pos >= 9_999,
                "{neg} negatives, {pos} positives"
            );
            assert!((fp - cfg_fp).abs() <= 0.02, "FP {fp} vs {cfg_fp}");
            assert!((fn_ - cfg_fn).abs() <= 0.02, "FN {fn_} vs {cfg_fn}");
            eprintln!("configured FP {cfg_fp} FN {cfg_fn}: observed FP {fp:.4} FN {fn_:.4}");
        }
    }

    #[test]
    fn confidence_rises_with_evidence_and_latency_delays_it() {
        let cfg = OracleConfig {
            latency_s: 0.3,
            ..config(0.0, 0.0)
        };
        let mut o = Oracle::new(cfg).unwrap();
        assert!(
            o.predict(&Toggling, ms(200)).predictions.is_empty(),
            "nothing before the latency"
        );
        let mut next_to = Vec::new();
        for i in 3..=130 {
            let f = o.predict(&Toggling, ms(100 * i));
            let p = f
                .predictions
                .iter()
                .find(|p| p.interaction == Interaction::NextTo)
                .unwrap();
            assert_eq!(p.time, ms(100 * i - 300));
            next_to.push((100 * i, p.confidence));
        }
        let at = |t: u64| next_to.iter().find(|(x, _)| *x == t).unwrap().1;
        // Evidence builds up: early positives are weaker than established ones.
        assert!(at(400) < at(1500) - 0.3, "{} vs {}", at(400), at(1500));
        // GT turns false at 5.0 s; with 0.3 s latency the oracle still says yes at 5.2 s.
        assert!(at(5200) >= 0.5 && at(5400) < 0.5);
        // And it reaches 10 s's onset only at 10.3 s.
        assert!(at(10_200) < 0.5 && at(10_300) >= 0.5);
    }

    #[test]
    fn the_same_seed_gives_the_same_predictions() {
        let run = |seed| {
            let mut o = Oracle::new(OracleConfig {
                seed,
                ..OracleConfig::default()
            })
            .unwrap();
            (1..200)
                .map(|i| o.predict(&Toggling, ms(100 * i)))
                .collect::<Vec<_>>()
        };
        assert_eq!(run(7), run(7));
        assert_ne!(run(7), run(8));
    }

    #[test]
    fn bad_settings_are_refused() {
        assert!(Oracle::new(config(1.5, 0.0)).is_err());
        assert!(
            Oracle::new(OracleConfig {
                rise_time_s: 0.0,
                ..OracleConfig::default()
            })
            .is_err()
        );
        assert!(
            Oracle::new(OracleConfig {
                latency_s: f64::NAN,
                ..OracleConfig::default()
            })
            .is_err()
        );
    }

    #[test]
    fn the_source_reports_health() {
        let mut s = OracleSource::new(Toggling, OracleConfig::default()).unwrap();
        assert_eq!(s.health(ms(0)), Health::Lost);
        s.step(ms(100));
        assert_eq!(s.health(ms(100)), Health::Fresh);
        assert_eq!(s.health(ms(700)), Health::Stale);
        assert_eq!(s.name(), "sim-oracle");
    }
}

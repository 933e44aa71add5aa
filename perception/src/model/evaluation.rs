//! Predictors evaluated side by side on recorded episodes: the model (in `hoi-bt eval`), the
//! simulator's oracle and a constant-prior baseline, all answering "p(predicate at t + τ)" for
//! every pair of a window; and the anticipation lead of an approach episode.

use std::time::Duration;

use crate::ids::{ObjectInstance, TrackId};
use crate::model::dataset::{Episode, HORIZONS_S, SIM_PREDICATES, WindowSample};
use crate::oracle::{GroundTruth, Label, Oracle, OracleConfig, OracleConfigError};

/// Per pair of a window (in the window's order), per horizon, per predicate: a probability.
pub type WindowPrediction = Vec<Vec<Vec<f32>>>;

/// An episode's ground truth by time, for the oracle: labels of the recorded frame at or
/// before `t`, pairs of the entities in view then.
#[derive(Debug, Clone, Copy)]
pub struct EpisodeTruth<'a> {
    /// The episode.
    pub episode: &'a Episode,
}

impl EpisodeTruth<'_> {
    fn frame_at(&self, t: Duration) -> Option<usize> {
        let i = (t.as_secs_f64() * self.episode.fps + 1e-6).floor() as usize;
        (i < self.episode.frames.len()).then_some(i)
    }
}

impl GroundTruth for EpisodeTruth<'_> {
    fn labels_at(&self, t: Duration) -> Vec<Label> {
        let Some(i) = self.frame_at(t) else {
            return Vec::new();
        };
        self.episode.frames[i]
            .labels
            .iter()
            .map(|l| Label {
                human: TrackId(l.human),
                object: ObjectInstance::new(l.object_class.clone(), l.object),
                interaction: crate::interaction::Interaction::from_name(&l.interaction),
            })
            .collect()
    }

    fn pairs_at(&self, t: Duration) -> Vec<(TrackId, ObjectInstance)> {
        let Some(i) = self.frame_at(t) else {
            return Vec::new();
        };
        let obs = &self.episode.frames[i].observation;
        crate::model::dataset::pairs_in_view(obs)
            .into_iter()
            .filter_map(|(h, o)| {
                let class = obs.entity(o)?.class.clone();
                Some((TrackId(h), ObjectInstance::new(class, o)))
            })
            .collect()
    }
}

/// The oracle's predictions for every window of one episode, stepping it at each window's
/// time plus its latency (so it observes the window's last frame), windows in time order.
pub fn oracle_predictions(
    episode: &Episode,
    windows: &[&WindowSample],
    config: OracleConfig,
) -> Result<Vec<WindowPrediction>, OracleConfigError> {
    let mut oracle = Oracle::new(OracleConfig {
        interactions: SIM_PREDICATES.to_vec(),
        horizons_s: HORIZONS_S.to_vec(),
        ..config
    })?;
    let truth = EpisodeTruth { episode };
    let latency = oracle.config().latency_s;
    Ok(windows
        .iter()
        .map(|w| {
            let t = episode.frames[w.end_frame()].observation.time_s;
            let frame = oracle.predict(&truth, Duration::from_secs_f64(t + latency));
            w.pairs
                .iter()
                .map(|p| {
                    HORIZONS_S
                        .iter()
                        .map(|tau| {
                            SIM_PREDICATES
                                .iter()
                                .map(|pred| {
                                    frame
                                        .predictions
                                        .iter()
                                        .find(|q| {
                                            q.human.0 == p.human
                                                && q.object.0 == p.object
                                                && &q.interaction == pred
                                                && (q.horizon_s - tau).abs() < 1e-6
                                        })
                                        .map_or(0.0, |q| q.confidence as f32)
                                })
                                .collect()
                        })
                        .collect()
                })
                .collect()
        })
        .collect())
}

/// The constant-prior baseline: for every (object class, horizon, predicate) the fraction of
/// positive targets among the training windows' existing pairs; the same for every pair.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstantPrior {
    /// (object class, per horizon, per predicate) rates.
    rates: Vec<(String, Vec<Vec<f32>>)>,
}

impl ConstantPrior {
    /// The rates of `windows`.
    pub fn fit(windows: &[WindowSample]) -> Self {
        let mut counts: Vec<(String, Vec<Vec<(f32, f32)>>)> = Vec::new();
        for p in windows.iter().flat_map(|w| &w.pairs) {
            let index = match counts.iter().position(|(c, _)| c == &p.object_class) {
                Some(i) => i,
                None => {
                    counts.push((
                        p.object_class.clone(),
                        vec![vec![(0.0, 0.0); SIM_PREDICATES.len()]; HORIZONS_S.len()],
                    ));
                    counts.len() - 1
                }
            };
            for (h, (targets, exists)) in p.targets.iter().zip(&p.exists).enumerate() {
                if *exists {
                    for (c, y) in targets.iter().enumerate() {
                        let cell = &mut counts[index].1[h][c];
                        cell.0 += y;
                        cell.1 += 1.0;
                    }
                }
            }
        }
        let rates = counts
            .into_iter()
            .map(|(class, by_h)| {
                let r = by_h
                    .into_iter()
                    .map(|cs| {
                        cs.into_iter()
                            .map(|(pos, n)| if n > 0.0 { pos / n } else { 0.0 })
                            .collect()
                    })
                    .collect();
                (class, r)
            })
            .collect();
        Self { rates }
    }

    /// The prior of a window's pairs.
    pub fn predict(&self, window: &WindowSample) -> WindowPrediction {
        window
            .pairs
            .iter()
            .map(|p| {
                self.rates
                    .iter()
                    .find(|(c, _)| c == &p.object_class)
                    .map_or_else(
                        || vec![vec![0.0; SIM_PREDICATES.len()]; HORIZONS_S.len()],
                        |(_, r)| r.clone(),
                    )
            })
            .collect()
    }
}

/// When an approach was anticipated: the ground-truth onset of `next_to` with the target object
/// (first recorded frame with the label) and how long before it the prediction was at or above
/// 0.5 without a break (0 when it was below at the last window before the onset).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnticipationLead {
    /// Onset time (s).
    pub onset_s: f64,
    /// Seconds before the onset from which every window's prediction was ≥ 0.5.
    pub lead_s: f64,
}

/// The lead of `predictions` (window end time, probability), sorted by time, for an episode
/// whose `next_to` label between `human` and `object` starts at its first frame with the label.
/// `None` when the label never holds.
pub fn anticipation_lead(
    episode: &Episode,
    human: u32,
    object: u32,
    predictions: &[(f64, f32)],
) -> Option<AnticipationLead> {
    let onset = (0..episode.frames.len())
        .find(|&i| episode.has_label(i, human, object, &SIM_PREDICATES[0]))?;
    let onset_s = episode.frames[onset].observation.time_s;
    let before: Vec<&(f64, f32)> = predictions.iter().filter(|(t, _)| *t < onset_s).collect();
    let mut start = None;
    for (t, p) in before.iter().rev() {
        if *p >= 0.5 {
            start = Some(*t);
        } else {
            break;
        }
    }
    Some(AnticipationLead {
        onset_s,
        lead_s: start.map_or(0.0, |t| onset_s - t),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::dataset::{windows_of, window_at};
    use crate::model::record::{EntityObservation, FrameRecord, HoiLabel, Observation, PixelBox};

    fn episode() -> Episode {
        let frames = (0..40)
            .map(|i| {
                let t = i as f64 / 2.0;
                let e = |track, class: &str| EntityObservation {
                    track_id: track,
                    class: class.into(),
                    appearance_id: track,
                    bbox: PixelBox {
                        x_min: 10.0,
                        y_min: 10.0,
                        x_max: 50.0,
                        y_max: 90.0,
                    },
                    pose: None,
                };
                FrameRecord {
                    frame: i,
                    observation: Observation {
                        time_s: t,
                        entities: vec![e(2, "cup"), e(101, "person")],
                    },
                    labels: if t >= 12.0 {
                        vec![HoiLabel {
                            human: 101,
                            object: 2,
                            object_class: "cup".into(),
                            interaction: "next_to".into(),
                        }]
                    } else {
                        vec![]
                    },
                }
            })
            .collect();
        Episode::new("e", frames).unwrap()
    }

    #[test]
    fn the_oracle_sees_the_future_labels_and_the_prior_the_base_rate() {
        let e = episode();
        let w = window_at(&e, 0, 20).unwrap(); // t = 10 s
        let config = OracleConfig {
            false_negative_rate: 0.0,
            false_positive_rate: 0.0,
            rise_time_s: 1e-3,
            ..OracleConfig::default()
        };
        let p = oracle_predictions(&e, &[&w], config).unwrap();
        let next_to: Vec<f32> = p[0][0].iter().map(|h| h[0]).collect();
        assert!(next_to[0] < 0.5 && next_to[1] < 0.5, "{next_to:?}");
        assert!(next_to[2] >= 0.5 && next_to[3] >= 0.5, "{next_to:?}");
        let windows = windows_of(&e, 0, 1);
        let prior = ConstantPrior::fit(&windows);
        let q = prior.predict(&w);
        assert!(q[0][0][0] > 0.0 && q[0][0][0] < q[0][3][0]);
        assert_eq!(q[0][0][1], 0.0);
    }

    #[test]
    fn the_lead_is_the_unbroken_run_of_confident_windows_before_the_onset() {
        let e = episode();
        let preds = [(8.0, 0.7), (9.0, 0.3), (10.0, 0.6), (11.0, 0.8), (12.0, 0.9)];
        let lead = anticipation_lead(&e, 101, 2, &preds).unwrap();
        assert_eq!(lead.onset_s, 12.0);
        assert_eq!(lead.lead_s, 2.0);
        let late = anticipation_lead(&e, 101, 2, &[(11.0, 0.2), (12.0, 0.9)]).unwrap();
        assert_eq!(late.lead_s, 0.0);
        assert!(anticipation_lead(&e, 101, 3, &preds).is_none());
    }
}

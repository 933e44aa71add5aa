//! Training and evaluation samples from `hoi-bt sim --record` episodes.
//!
//! An episode is one record file. A sample is a window of [`WINDOW_FRAMES`] key frames one
//! second apart (the paper's 1 fps), newest last, ending at key frame `t`; its pairs are every
//! (person, object) both in view at `t`; its targets are the simulator's ground-truth labels at
//! `t + τ` for each horizon τ of [`HORIZONS_S`]. A pair that is no longer in view at `t + τ`, or
//! whose `t + τ` lies past the end of the episode, is masked out at that horizon (`exists` is
//! false) as ST-Gaze masks pairs that disappear. A sample *changes* when some pair's `next_to`
//! or `hold` label at `t + τ` differs from that at `t` for some τ > 0: [`ChangeFocusedSampler`] draws half of each
//! epoch from those (the paper's remedy for "people already hold the cup").

use std::path::{Path, PathBuf};

use crate::interaction::Interaction;
use crate::model::record::{FrameRecord, Observation, RecordParseError, parse_records};
use crate::rng::{mix64, unit};

/// The first this many of [`SIM_PREDICATES`] (`next_to`, `hold`) are the task's: a window
/// *changes* (for the [`ChangeFocusedSampler`]) when one of them changes within a horizon. The
/// others (`towards`, `watch`, `behind`, …) flip whenever a person walks, so counting them
/// would call most windows changing and dilute the sampler's focus.
pub const TASK_PREDICATES: usize = 2;

/// Key frames per window (the paper's reference T = 6).
pub const WINDOW_FRAMES: usize = 6;

/// The anticipation horizons of the Hydra heads (s).
pub const HORIZONS_S: [f64; 4] = [0.0, 1.0, 3.0, 5.0];

/// The predicates the simulator labels (`hoi_sim::labels::labels_of`), in the order of the
/// model's outputs: `next_to` and `hold` (the two the pouring task reads) first, then the
/// motion, gaze and occlusion predicates. Training every one of them makes the backbone's
/// detection features carry where a person walks and looks, and makes the mAP over triplet
/// classes meaningful (with two predicates nearly every frame's candidates are positives).
pub const SIM_PREDICATES: [Interaction; 8] = [
    Interaction::NextTo,
    Interaction::Hold,
    Interaction::Towards,
    Interaction::Away,
    Interaction::Watch,
    Interaction::Carry,
    Interaction::InFrontOf,
    Interaction::Behind,
];

/// One recorded episode.
#[derive(Debug, Clone, PartialEq)]
pub struct Episode {
    /// Where it was read from (or a name).
    pub name: String,
    /// Its frames in time order.
    pub frames: Vec<FrameRecord>,
    /// Recorded frames per second of simulated time.
    pub fps: f64,
}

/// An episode that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum DatasetError {
    /// A file or folder could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// The error.
        #[source]
        source: std::io::Error,
    },
    /// A record line does not parse.
    #[error("{path}: {source}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The error.
        #[source]
        source: RecordParseError,
    },
    /// Frames are not evenly spaced at a whole number of frames per second.
    #[error("{0}: frames must be evenly spaced at a whole number of frames per second (1, 2, …)")]
    Spacing(String),
    /// The folder holds no episode.
    #[error("{0}: no `*.jsonl` record file")]
    Empty(PathBuf),
}

impl Episode {
    /// An episode from its frames; the frame rate is read from their times.
    pub fn new(name: impl Into<String>, frames: Vec<FrameRecord>) -> Result<Self, DatasetError> {
        let name = name.into();
        let fps = match frames.as_slice() {
            [a, b, ..] => 1.0 / (b.observation.time_s - a.observation.time_s),
            _ => 1.0,
        };
        if !(fps.is_finite() && fps >= 0.999 && (fps - fps.round()).abs() < 1e-3) {
            return Err(DatasetError::Spacing(name));
        }
        Ok(Self {
            name,
            frames,
            fps: fps.round(),
        })
    }

    /// Reads one record file.
    pub fn read(path: &Path) -> Result<Self, DatasetError> {
        let text = std::fs::read_to_string(path).map_err(|source| DatasetError::Io {
            path: path.to_owned(),
            source,
        })?;
        let frames = parse_records(&text).map_err(|source| DatasetError::Parse {
            path: path.to_owned(),
            source,
        })?;
        Self::new(path.display().to_string(), frames)
    }

    /// Recorded frames per key frame (per simulated second).
    pub fn stride(&self) -> usize {
        self.fps as usize
    }

    /// Whether `(human, object)` has `predicate` at frame `frame`.
    pub fn has_label(
        &self,
        frame: usize,
        human: u32,
        object: u32,
        predicate: &Interaction,
    ) -> bool {
        self.frames[frame]
            .labels
            .iter()
            .any(|l| l.human == human && l.object == object && l.interaction == predicate.name())
    }
}

/// Reads every `*.jsonl` file of a folder (sorted by name).
pub fn read_episodes(dir: &Path) -> Result<Vec<Episode>, DatasetError> {
    let io = |source| DatasetError::Io {
        path: dir.to_owned(),
        source,
    };
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(io)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "jsonl"))
        .collect();
    paths.sort();
    if paths.is_empty() {
        return Err(DatasetError::Empty(dir.to_owned()));
    }
    paths.iter().map(|p| Episode::read(p)).collect()
}

/// One human–object pair of a window.
#[derive(Debug, Clone, PartialEq)]
pub struct PairSample {
    /// The person's track id.
    pub human: u32,
    /// The object's track id.
    pub object: u32,
    /// The object's class.
    pub object_class: String,
    /// Per horizon, per predicate: 1 when the label holds at `t + τ`.
    pub targets: Vec<Vec<f32>>,
    /// Per horizon: whether the pair is still in view at `t + τ` (else masked out).
    pub exists: Vec<bool>,
}

/// One window of an episode.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowSample {
    /// Index of the episode in the data set.
    pub episode: usize,
    /// Frame indices of the window's key frames, oldest first; the last is `t`.
    pub frames: Vec<usize>,
    /// The pairs.
    pub pairs: Vec<PairSample>,
    /// Whether some pair's `next_to` or `hold` label ([`TASK_PREDICATES`]) changes between `t`
    /// and some `t + τ`, τ > 0.
    pub changes: bool,
}

impl WindowSample {
    /// The newest key frame.
    pub fn end_frame(&self) -> usize {
        self.frames[WINDOW_FRAMES - 1]
    }
}

/// Every (person, object) pair in view at `obs`, persons and objects by ascending track id.
pub fn pairs_in_view(obs: &Observation) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    for h in obs.entities.iter().filter(|e| e.is_person()) {
        for o in obs.entities.iter().filter(|e| !e.is_person()) {
            out.push((h.track_id, o.track_id));
        }
    }
    out
}

/// The windows of one episode that end at recorded frame `end` for every `end` with five
/// seconds of history, every `every` recorded frames.
pub fn windows_of(episode: &Episode, index: usize, every: usize) -> Vec<WindowSample> {
    let stride = episode.stride();
    let first_end = (WINDOW_FRAMES - 1) * stride;
    (first_end..episode.frames.len())
        .step_by(every.max(1))
        .filter_map(|end| window_at(episode, index, end))
        .collect()
}

/// The window ending at recorded frame `end`; `None` without five seconds of history or when no
/// pair is in view at `end`.
pub fn window_at(episode: &Episode, index: usize, end: usize) -> Option<WindowSample> {
    let stride = episode.stride();
    let span = (WINDOW_FRAMES - 1) * stride;
    if end < span || end >= episode.frames.len() {
        return None;
    }
    let frames: Vec<usize> = (0..WINDOW_FRAMES)
        .map(|k| end - span + k * stride)
        .collect();
    let now = &episode.frames[end].observation;
    let classes = |track: u32| now.entity(track).map(|e| e.class.clone());
    let mut changes = false;
    let pairs: Vec<PairSample> = pairs_in_view(now)
        .into_iter()
        .filter_map(|(human, object)| {
            let object_class = classes(object)?;
            let labels_at = |frame: usize| -> Vec<f32> {
                SIM_PREDICATES
                    .iter()
                    .map(|p| f32::from(u8::from(episode.has_label(frame, human, object, p))))
                    .collect()
            };
            let current = labels_at(end);
            let mut targets = Vec::with_capacity(HORIZONS_S.len());
            let mut exists = Vec::with_capacity(HORIZONS_S.len());
            for tau in HORIZONS_S {
                let target = end + (tau as usize) * stride;
                let in_view = episode.frames.get(target).is_some_and(|f| {
                    f.observation.entity(human).is_some() && f.observation.entity(object).is_some()
                });
                let labels = if in_view {
                    labels_at(target)
                } else {
                    vec![0.0; SIM_PREDICATES.len()]
                };
                if in_view && tau > 0.0 && labels[..TASK_PREDICATES] != current[..TASK_PREDICATES] {
                    changes = true;
                }
                targets.push(labels);
                exists.push(in_view);
            }
            Some(PairSample {
                human,
                object,
                object_class,
                targets,
                exists,
            })
        })
        .collect();
    (!pairs.is_empty()).then_some(WindowSample {
        episode: index,
        frames,
        pairs,
        changes,
    })
}

/// Every window of every episode (a window every `every` recorded frames).
pub fn all_windows(episodes: &[Episode], every: usize) -> Vec<WindowSample> {
    episodes
        .iter()
        .enumerate()
        .flat_map(|(i, e)| windows_of(e, i, every))
        .collect()
}

/// Draws epochs of sample indices: half from the windows that change (uniformly), half from
/// all windows (uniformly), shuffled, from a seed.
#[derive(Debug, Clone)]
pub struct ChangeFocusedSampler {
    changing: Vec<usize>,
    count: usize,
    seed: u64,
}

impl ChangeFocusedSampler {
    /// A sampler over `windows`.
    pub fn new(windows: &[WindowSample], seed: u64) -> Self {
        Self {
            changing: (0..windows.len()).filter(|&i| windows[i].changes).collect(),
            count: windows.len(),
            seed,
        }
    }

    /// Indices of the windows that change.
    pub fn changing(&self) -> &[usize] {
        &self.changing
    }

    /// `size` indices for epoch `epoch`.
    pub fn epoch(&self, epoch: u64, size: usize) -> Vec<usize> {
        if self.count == 0 {
            return Vec::new();
        }
        let key = mix64(epoch);
        let pick = |n: usize, i: usize, lane: u64| {
            ((unit(self.seed, key, i as u64, lane) * n as f64) as usize).min(n - 1)
        };
        let mut out: Vec<usize> = (0..size)
            .map(|i| {
                if i % 2 == 0 && !self.changing.is_empty() {
                    self.changing[pick(self.changing.len(), i, 1)]
                } else {
                    pick(self.count, i, 2)
                }
            })
            .collect();
        // Fisher–Yates with the same generator.
        for i in (1..out.len()).rev() {
            let j = pick(i + 1, i, 3);
            out.swap(i, j);
        }
        out
    }
}

/// Positives per predicate over the existing targets at horizon `h` (for the class weights).
pub fn positives(windows: &[WindowSample], h: usize) -> Vec<usize> {
    let mut out = vec![0usize; SIM_PREDICATES.len()];
    for p in windows.iter().flat_map(|w| &w.pairs) {
        if p.exists[h] {
            for (n, y) in out.iter_mut().zip(&p.targets[h]) {
                *n += usize::from(*y > 0.5);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::record::{EntityObservation, HoiLabel, PixelBox};

    /// A 2 fps episode of `seconds` s: a cup (track 1) always in view, a person (101) in view
    /// until `leaves_s`, next to the cup from `next_to_s` on.
    pub(crate) fn toy_episode(seconds: usize, next_to_s: f64, leaves_s: f64) -> Episode {
        let frames = (0..seconds * 2)
            .map(|i| {
                let t = i as f64 / 2.0;
                let bbox = |x: f64| PixelBox {
                    x_min: x,
                    y_min: 100.0,
                    x_max: x + 50.0,
                    y_max: 300.0,
                };
                let mut entities = vec![EntityObservation {
                    track_id: 1,
                    class: "cup".into(),
                    appearance_id: 5,
                    bbox: bbox(300.0),
                    pose: None,
                }];
                if t < leaves_s {
                    entities.push(EntityObservation {
                        track_id: 101,
                        class: "person".into(),
                        appearance_id: 6,
                        bbox: bbox(600.0 - 20.0 * t),
                        pose: None,
                    });
                }
                let labels = if t >= next_to_s && t < leaves_s {
                    vec![HoiLabel {
                        human: 101,
                        object: 1,
                        object_class: "cup".into(),
                        interaction: "next_to".into(),
                    }]
                } else {
                    vec![]
                };
                FrameRecord {
                    frame: i as u64,
                    observation: Observation {
                        time_s: t,
                        entities,
                    },
                    labels,
                }
            })
            .collect();
        Episode::new("toy", frames).unwrap()
    }

    #[test]
    fn windows_take_key_frames_one_second_apart_and_label_t_plus_tau() {
        let e = toy_episode(20, 9.0, 15.0);
        assert_eq!(e.stride(), 2);
        let w = window_at(&e, 0, 12).unwrap(); // t = 6 s
        assert_eq!(w.frames, vec![2, 4, 6, 8, 10, 12]);
        let p = &w.pairs[0];
        assert_eq!(
            (p.human, p.object, p.object_class.as_str()),
            (101, 1, "cup")
        );
        // next_to from 9 s: false at 6 and 7 s, true at 9 and 11 s.
        let next_to: Vec<f32> = p.targets.iter().map(|t| t[0]).collect();
        assert_eq!(next_to, vec![0.0, 0.0, 1.0, 1.0]);
        assert!(w.changes);
        assert_eq!(p.exists, vec![true; 4]);
        // Too little history.
        assert!(window_at(&e, 0, 9).is_none());
    }

    #[test]
    fn pairs_that_leave_the_view_or_the_episode_are_masked() {
        let e = toy_episode(20, 9.0, 15.0);
        let w = window_at(&e, 0, 22).unwrap(); // t = 11 s; the person is gone from 15 s on
        assert_eq!(w.pairs[0].exists, vec![true, true, true, false]);
        let last = window_at(&e, 0, 28).unwrap(); // t = 14 s: gone at 15 s
        assert_eq!(last.pairs[0].exists, vec![true, false, false, false]);
        // No person in view: no pair, no window.
        assert!(window_at(&e, 0, 32).is_none());
    }

    #[test]
    fn the_sampler_draws_half_of_each_epoch_from_changing_windows() {
        let e = toy_episode(20, 9.0, 15.0);
        let windows = windows_of(&e, 0, 1);
        let sampler = ChangeFocusedSampler::new(&windows, 3);
        let changing = sampler.changing().len();
        assert!(changing > 0 && changing < windows.len());
        let epoch = sampler.epoch(0, 1000);
        let drawn = epoch.iter().filter(|&&i| windows[i].changes).count();
        let expected = 500.0 + 500.0 * changing as f64 / windows.len() as f64;
        assert!(
            (drawn as f64 - expected).abs() < 60.0,
            "{drawn} vs {expected}"
        );
        assert_eq!(epoch, sampler.epoch(0, 1000));
        assert_ne!(epoch, sampler.epoch(1, 1000));
        assert_eq!(positives(&windows, 0)[1], 0);
    }
}

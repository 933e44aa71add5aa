//! `replay`: a prediction log played back on the simulated clock.
//!
//! The log is JSON lines. Each line is either a trace event (only `prediction` events are
//! used: the prediction becomes available at the event's `time_s` and keeps its observation
//! time `t`, so a replay reproduces the recorded latency; other events are skipped) or a
//! stream message (`{"v":1,"t":…,…}`, available at `t`, which it then requires). A line that
//! is neither is counted as malformed and skipped. Times are shifted by `shift`, so a log
//! recorded from 12.0 s can start at 0 s with a shift of −12 s.

use std::io::BufRead;
use std::path::Path;
use std::time::Duration;

use serde_json::Value;

use crate::health::{Health, HealthThresholds};
use crate::prediction::{HoiPrediction, LatestTable, PerceptionFrame, TrackedObject};
use crate::wire::{StreamMessage, prediction_from_event};
use crate::{Perception, SourceStats};

/// A log that cannot be read at all (a malformed line is not an error).
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// The file cannot be opened or read.
    #[error("cannot read the prediction log `{path}`: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
}

/// Something recorded, with the local time it becomes available.
#[derive(Debug, Clone)]
enum Entry {
    Prediction(HoiPrediction),
    Object(TrackedObject),
}

/// A [`Perception`] source replaying a prediction log.
#[derive(Debug, Clone)]
pub struct ReplaySource {
    name: String,
    /// (available at, what) sorted by availability; ties keep file order.
    entries: Vec<(Duration, Entry)>,
    cursor: usize,
    table: LatestTable,
    last_update: Option<Duration>,
    health: HealthThresholds,
    stats: SourceStats,
    skipped_events: u64,
}

fn shifted(t: Duration, shift_s: f64) -> Option<Duration> {
    let s = t.as_secs_f64() + shift_s;
    (s.is_finite() && s >= 0.0).then(|| Duration::from_secs_f64(s))
}

impl ReplaySource {
    /// Reads a log file; see [`ReplaySource::from_reader`].
    pub fn from_path(
        path: &Path,
        shift_s: f64,
        health: HealthThresholds,
    ) -> Result<Self, ReplayError> {
        let io = |source| ReplayError::Io {
            path: path.display().to_string(),
            source,
        };
        let f = std::fs::File::open(path).map_err(io)?;
        let name = format!("replay:{}", path.display());
        Self::from_reader(name, std::io::BufReader::new(f), shift_s, health).map_err(|e| match e {
            ReplayError::Io { source, .. } => io(source),
        })
    }

    /// Reads a log; every time is shifted by `shift_s` seconds (entries that would fall
    /// before 0 s are dropped and counted as skipped).
    pub fn from_reader(
        name: impl Into<String>,
        reader: impl BufRead,
        shift_s: f64,
        health: HealthThresholds,
    ) -> Result<Self, ReplayError> {
        let name = name.into();
        let mut entries = Vec::new();
        let mut stats = SourceStats::default();
        let mut skipped_events = 0;
        for (i, line) in reader.lines().enumerate() {
            let line = line.map_err(|source| ReplayError::Io {
                path: name.clone(),
                source,
            })?;
            let text = line.trim();
            if text.is_empty() {
                continue;
            }
            let n = i + 1;
            let bad = |stats: &mut SourceStats, why: String| {
                stats.malformed += 1;
                stats.problem(format!("line {n}: {why}"));
            };
            let v: Value = match serde_json::from_str(text) {
                Ok(v) => v,
                Err(e) => {
                    bad(&mut stats, format!("not JSON: {e}"));
                    continue;
                }
            };
            if let Some(kind) = v.get("event") {
                if kind.as_str() != Some("prediction") {
                    skipped_events += 1;
                    continue;
                }
                // The run loop's form (`--trace`): one event per perception step with a
                // `predictions` array, each entry stamped with its own `time`.
                if let Some(list) = v.get("predictions").and_then(Value::as_array) {
                    let published = v.get("time_s").and_then(Value::as_f64);
                    for (k, item) in list.iter().enumerate() {
                        let observed = item.get("time").and_then(Value::as_f64).or(published);
                        let (Some(t), Some(at)) = (observed, published.or(observed)) else {
                            bad(&mut stats, format!("predictions[{k}]: no `time`"));
                            continue;
                        };
                        if !(t.is_finite() && t >= 0.0 && at.is_finite() && at >= 0.0) {
                            bad(&mut stats, format!("predictions[{k}]: bad `time`"));
                            continue;
                        }
                        match crate::wire::prediction_from_json(item, Duration::from_secs_f64(t)) {
                            Ok(mut p) => match (
                                shifted(p.time, shift_s),
                                shifted(Duration::from_secs_f64(at), shift_s),
                            ) {
                                (Some(t), Some(at)) => {
                                    p.time = t;
                                    entries.push((at, Entry::Prediction(p)));
                                }
                                _ => skipped_events += 1,
                            },
                            Err(e) => bad(&mut stats, format!("predictions[{k}]: {e}")),
                        }
                    }
                    stats.messages += 1;
                    continue;
                }
                match prediction_from_event(&v) {
                    Ok((mut p, at)) => match (shifted(p.time, shift_s), shifted(at, shift_s)) {
                        (Some(t), Some(at)) => {
                            p.time = t;
                            stats.messages += 1;
                            entries.push((at, Entry::Prediction(p)));
                        }
                        _ => skipped_events += 1,
                    },
                    Err(e) => bad(&mut stats, e.to_string()),
                }
                continue;
            }
            match StreamMessage::from_json(&v) {
                Ok(m) => {
                    let Some(t) = m.sender_time_s.filter(|t| *t >= 0.0) else {
                        bad(
                            &mut stats,
                            "a logged stream message needs its time `t`".into(),
                        );
                        continue;
                    };
                    let Some(at) = shifted(Duration::from_secs_f64(t), shift_s) else {
                        skipped_events += 1;
                        continue;
                    };
                    stats.messages += 1;
                    for mut p in m.predictions {
                        p.time = at;
                        entries.push((at, Entry::Prediction(p)));
                    }
                    for mut o in m.objects {
                        o.time = at;
                        entries.push((at, Entry::Object(o)));
                    }
                }
                Err(e) => bad(&mut stats, e.to_string()),
            }
        }
        entries.sort_by_key(|(at, _)| *at);
        Ok(ReplaySource {
            name,
            entries,
            cursor: 0,
            table: LatestTable::default(),
            last_update: None,
            health,
            stats,
            skipped_events,
        })
    }

    /// The number of predictions and object poses in the log.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether the log holds nothing to replay.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Trace events of other kinds, and entries shifted before 0 s, that were skipped.
    pub fn skipped_events(&self) -> u64 {
        self.skipped_events
    }

    /// When the last entry becomes available (`None` for an empty log).
    pub fn end(&self) -> Option<Duration> {
        self.entries.last().map(|(at, _)| *at)
    }
}

impl Perception for ReplaySource {
    fn name(&self) -> String {
        self.name.clone()
    }

    fn step(&mut self, now: Duration) -> PerceptionFrame {
        while let Some((at, e)) = self.entries.get(self.cursor) {
            if *at > now {
                break;
            }
            match e {
                Entry::Prediction(p) => {
                    self.stats.predictions += 1;
                    self.table.put_prediction(p.clone());
                }
                Entry::Object(o) => self.table.put_object(o.clone()),
            }
            self.last_update = Some(*at);
            self.cursor += 1;
        }
        if let Some(cutoff) = now.checked_sub(self.health.lost_after) {
            self.table.prune_before(cutoff);
        }
        self.table.frame(now)
    }

    fn health(&self, now: Duration) -> Health {
        self.health.classify(self.last_update, now)
    }

    fn stats(&self) -> SourceStats {
        self.stats.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interaction::Interaction;

    const LOG: &str = r#"{"event":"tree","nodes":[]}
{"event":"prediction","tick":5,"time_s":0.6,"t":0.5,"human":1,"object":"cup#1","interaction":"next_to","horizon_s":3,"confidence":0.4}
this line is not JSON
{"event":"prediction","tick":10,"time_s":1.1,"t":1.0,"human":1,"object":"cup#1","interaction":"next_to","horizon_s":3,"confidence":0.8}
{"v":1,"t":1.5,"predictions":[{"human":1,"object":"cup#1","interaction":"hold","confidence":0.9}],"objects":[{"id":"cup#1","position":[0.5,0,0.8]}]}
{"event":"prediction","time_s":2.0,"human":1,"object":"cup#1","interaction":"hold","confidence":"high"}
"#;

    fn s(x: f64) -> Duration {
        Duration::from_secs_f64(x)
    }

    /// The run loop's `prediction` events (one per perception step, `hoi-bt run --trace`).
    #[test]
    fn a_trace_of_the_run_loop_replays() {
        let trace = r#"{"event":"tree","nodes":[]}
{"event":"prediction","tick":5,"time_s":0.5,"source":"sim-oracle","health":"fresh","predictions":[{"human":101,"object":"cup#2","object_class":"cup","interaction":"next_to","horizon_s":3.0,"confidence":0.7,"time":0.4},{"human":101,"object":"cup#2","interaction":"hold","horizon_s":0.0,"confidence":0.1,"time":0.4}]}
{"event":"prediction","tick":10,"time_s":0.6,"source":"sim-oracle","health":"fresh","predictions":[{"human":101,"object":"cup#2","interaction":"next_to","horizon_s":3.0,"confidence":"x","time":0.5}]}
"#;
        let mut r =
            ReplaySource::from_reader("t", trace.as_bytes(), 0.0, HealthThresholds::default())
                .unwrap();
        assert_eq!(r.stats().malformed, 1, "{:?}", r.stats());
        assert!(r.step(s(0.45)).predictions.is_empty());
        let f = r.step(s(0.5));
        assert_eq!(f.predictions.len(), 2);
        assert_eq!(f.predictions[0].time, s(0.4));
        assert_eq!(f.predictions[0].instance().to_string(), "cup#2");
    }

    #[test]
    fn replay_follows_the_simulated_clock() {
        let mut r =
            ReplaySource::from_reader("log", LOG.as_bytes(), 0.0, HealthThresholds::default())
                .unwrap();
        assert_eq!(r.stats().malformed, 2);
        assert_eq!(r.skipped_events(), 1);
        assert_eq!(r.health(s(0.0)), Health::Lost);
        assert!(r.step(s(0.55)).predictions.is_empty());
        let f = r.step(s(0.6));
        assert_eq!(f.predictions.len(), 1);
        assert_eq!(f.predictions[0].time, s(0.5), "keeps the observation time");
        assert_eq!(r.health(s(0.6)), Health::Fresh);
        let f = r.step(s(1.2));
        assert_eq!(
            f.predictions.len(),
            1,
            "the newer prediction replaces the older"
        );
        assert_eq!(f.predictions[0].confidence, 0.8);
        let f = r.step(s(1.5));
        assert_eq!(f.predictions.len(), 2);
        assert!(
            f.predictions
                .iter()
                .any(|p| p.interaction == Interaction::Hold)
        );
        assert_eq!(f.objects.len(), 1);
        assert_eq!(r.health(s(2.0)), Health::Fresh);
        assert_eq!(r.health(s(2.5)), Health::Stale);
        assert_eq!(r.health(s(4.0)), Health::Lost);
    }

    #[test]
    fn a_shift_moves_the_log() {
        let mut r =
            ReplaySource::from_reader("log", LOG.as_bytes(), -0.5, HealthThresholds::default())
                .unwrap();
        let f = r.step(s(0.1));
        assert_eq!(f.predictions.len(), 1);
        assert_eq!(f.predictions[0].time, s(0.0));
        assert_eq!(r.end(), Some(s(1.0)));
    }
}

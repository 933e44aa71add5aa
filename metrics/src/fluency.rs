//! The objective fluency metrics of human–robot collaboration (Hoffman, IEEE THMS 2019, as used
//! by García et al. 2020 and the HOI4ABOT paper), with this project's definitions
//! (`hoi-model-notes.md` §5).
//!
//! Task window [t0, t1], T = t1 − t0; A_H and A_R are the unions of the human's and the robot's
//! activity intervals. All four metrics are percentages of T:
//! - H-IDLE = 100 · (T − |A_H|) / T, the share of the task the human waits;
//! - R-IDLE = 100 · (T − |A_R|) / T, the same for the robot;
//! - C-ACT = 100 · |A_H ∩ A_R| / T, the share both act at once;
//! - F-DEL = 100 · Σ (s_next − e_prev) / T over the hand-offs, signed: each agent's intervals
//!   are first merged (touching or overlapping ones become one), all merged activities are
//!   ordered by start, and each pair of consecutive activities of *different* agents is a
//!   hand-off; a negative F-DEL means the agents' actions overlap (the paper's convention).
//!
//! Worked example: human [0,4], [9,14], [15,18]; robot [3,8], [16,20]; task [0,20] gives H-IDLE
//! 40 %, R-IDLE 55 %, C-ACT 15 % and hand-offs −1, +1, −2, so F-DEL −10 %.
//!
//! CHOICEs the definition leaves open: activity outside the task window is clipped to it; an
//! interval of zero length (after clipping) is no activity and dropped; activities of both agents
//! starting at the same time are ordered by end (the shorter first, so the hand-off is minus
//! their overlap), then human before robot.

use serde::{Deserialize, Serialize};

use crate::error::InputError;

/// A closed time interval `[start, end]` in seconds.
pub type Interval = [f64; 2];

/// The activity log of one collaborative task: `{"task":[t0,t1],"human":[[s,e],…],"robot":[[s,e],…]}`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub struct ActivityLog {
    /// The task window [t0, t1] (t0 < t1).
    pub task: Interval,
    /// The human's activity intervals, in any order, possibly overlapping.
    pub human: Vec<Interval>,
    /// The robot's activity intervals.
    pub robot: Vec<Interval>,
}

impl ActivityLog {
    /// Parses an activity log; the error names the offending value by its JSON path.
    pub fn from_json(json: &str) -> Result<Self, InputError> {
        let log: Self = InputError::parse_json(json)?;
        log.validate()?;
        Ok(log)
    }

    /// Checks that the window is a proper interval and every activity has start ≤ end.
    pub fn validate(&self) -> Result<(), InputError> {
        let [t0, t1] = self.task;
        if !(t0.is_finite() && t1.is_finite() && t0 < t1) {
            return Err(InputError::invalid(
                "task",
                format!("the task window [{t0}, {t1}] must have t0 < t1"),
            ));
        }
        for (agent, intervals) in [("human", &self.human), ("robot", &self.robot)] {
            for (i, &[start, end]) in intervals.iter().enumerate() {
                if !(start.is_finite() && end.is_finite() && start <= end) {
                    return Err(InputError::invalid(
                        format!("{agent}[{i}]"),
                        format!("the activity [{start}, {end}] ends before it starts"),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The four fluency metrics, in percent of the task duration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FluencyMetrics {
    /// Human idle time, %.
    pub h_idle: f64,
    /// Robot idle time, %.
    pub r_idle: f64,
    /// Concurrent activity, %.
    pub c_act: f64,
    /// Functional delay, % (negative: the agents overlap at hand-offs).
    pub f_del: f64,
}

/// The union of `intervals` as disjoint, sorted intervals: touching or overlapping intervals
/// become one, zero-length ones are dropped.
pub fn merge_intervals(intervals: &[Interval]) -> Vec<Interval> {
    let mut sorted: Vec<Interval> = intervals.iter().copied().filter(|i| i[1] > i[0]).collect();
    sorted.sort_by(|a, b| a[0].total_cmp(&b[0]));
    let mut merged: Vec<Interval> = Vec::with_capacity(sorted.len());
    for interval in sorted {
        match merged.last_mut() {
            Some(last) if interval[0] <= last[1] => last[1] = last[1].max(interval[1]),
            _ => merged.push(interval),
        }
    }
    merged
}

/// Total length of disjoint intervals.
fn total_length(intervals: &[Interval]) -> f64 {
    intervals.iter().map(|i| i[1] - i[0]).sum()
}

/// Length of the intersection of two sets of disjoint, sorted intervals.
fn overlap_length(a: &[Interval], b: &[Interval]) -> f64 {
    let (mut i, mut j, mut total) = (0, 0, 0.0);
    while i < a.len() && j < b.len() {
        let start = a[i][0].max(b[j][0]);
        let end = a[i][1].min(b[j][1]);
        if end > start {
            total += end - start;
        }
        // Advance whichever ends first: it cannot meet anything further in the other set.
        if a[i][1] < b[j][1] {
            i += 1;
        } else {
            j += 1;
        }
    }
    total
}

/// The signed hand-off delays `s_next − e_prev` between consecutive merged activities of
/// different agents, in start order.
pub fn hand_offs(human: &[Interval], robot: &[Interval]) -> Vec<f64> {
    #[derive(Clone, Copy, PartialEq)]
    enum Agent {
        Human,
        Robot,
    }
    let mut activities: Vec<(Interval, Agent)> = human
        .iter()
        .map(|&i| (i, Agent::Human))
        .chain(robot.iter().map(|&i| (i, Agent::Robot)))
        .collect();
    activities.sort_by(|(a, agent_a), (b, agent_b)| {
        a[0].total_cmp(&b[0])
            .then(a[1].total_cmp(&b[1]))
            .then((*agent_a == Agent::Robot).cmp(&(*agent_b == Agent::Robot)))
    });
    activities
        .windows(2)
        .filter(|pair| pair[0].1 != pair[1].1)
        .map(|pair| pair[1].0[0] - pair[0].0[1])
        .collect()
}

/// The fluency metrics of a log (see the module documentation for the definitions).
pub fn fluency(log: &ActivityLog) -> Result<FluencyMetrics, InputError> {
    log.validate()?;
    let [t0, t1] = log.task;
    let duration = t1 - t0;
    let clip = |intervals: &[Interval]| -> Vec<Interval> {
        let clipped: Vec<Interval> = intervals
            .iter()
            .map(|&[s, e]| [s.max(t0), e.min(t1)])
            .collect();
        merge_intervals(&clipped)
    };
    let human = clip(&log.human);
    let robot = clip(&log.robot);
    let percent = |seconds: f64| 100.0 * seconds / duration;
    Ok(FluencyMetrics {
        h_idle: percent(duration - total_length(&human)),
        r_idle: percent(duration - total_length(&robot)),
        c_act: percent(overlap_length(&human, &robot)),
        f_del: percent(hand_offs(&human, &robot).iter().sum()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn metrics(task: Interval, human: &[Interval], robot: &[Interval]) -> FluencyMetrics {
        fluency(&ActivityLog {
            task,
            human: human.to_vec(),
            robot: robot.to_vec(),
        })
        .unwrap()
    }

    fn assert_close(actual: FluencyMetrics, expected: [f64; 4]) {
        let got = [actual.h_idle, actual.r_idle, actual.c_act, actual.f_del];
        for (name, (g, e)) in ["h_idle", "r_idle", "c_act", "f_del"]
            .iter()
            .zip(got.iter().zip(expected))
        {
            assert!((g - e).abs() < 1e-12, "{name}: got {g}, expected {e}");
        }
    }

    #[test]
    fn worked_example_of_the_notes() {
        let m = metrics(
            [0.0, 20.0],
            &[[0.0, 4.0], [9.0, 14.0], [15.0, 18.0]],
            &[[3.0, 8.0], [16.0, 20.0]],
        );
        assert_close(m, [40.0, 55.0, 15.0, -10.0]);
        // Input order does not matter.
        let shuffled = metrics(
            [0.0, 20.0],
            &[[15.0, 18.0], [0.0, 4.0], [9.0, 14.0]],
            &[[16.0, 20.0], [3.0, 8.0]],
        );
        assert_eq!(m, shuffled);
    }

    #[test]
    fn merging_touching_overlapping_nested_and_empty() {
        assert_eq!(
            merge_intervals(&[
                [5.0, 7.0],
                [0.0, 2.0],
                [2.0, 3.0],
                [6.0, 9.0],
                [6.5, 8.0],
                [4.0, 4.0]
            ]),
            vec![[0.0, 3.0], [5.0, 9.0]]
        );
        assert!(merge_intervals(&[]).is_empty());
        assert!(merge_intervals(&[[1.0, 1.0]]).is_empty());
    }

    #[test]
    fn touching_same_agent_intervals_are_one_activity_without_hand_off() {
        // Human [0,2]+[2,5] is one activity [0,5]; robot [5,10] follows it: one hand-off of 0.
        let m = metrics([0.0, 10.0], &[[0.0, 2.0], [2.0, 5.0]], &[[5.0, 10.0]]);
        assert_close(m, [50.0, 50.0, 0.0, 0.0]);
        assert_eq!(
            hand_offs(&merge_intervals(&[[0.0, 2.0], [2.0, 5.0]]), &[[5.0, 10.0]]),
            vec![0.0]
        );
    }

    #[test]
    fn overlapping_same_agent_intervals_count_once() {
        // Human [0,6]∪[4,8] = [0,8] (8 s, not 10); robot [7,9]: overlap 1, hand-off 7 − 8 = −1.
        let m = metrics([0.0, 10.0], &[[0.0, 6.0], [4.0, 8.0]], &[[7.0, 9.0]]);
        assert_close(m, [20.0, 80.0, 10.0, -10.0]);
    }

    #[test]
    fn nested_activity_is_a_hand_off_from_the_enclosing_start() {
        // Robot [2,5] inside human [0,10]: both idle the rest, overlap 3 s, hand-off 2 − 10 = −8.
        let m = metrics([0.0, 10.0], &[[0.0, 10.0]], &[[2.0, 5.0]]);
        assert_close(m, [0.0, 70.0, 30.0, -80.0]);
        // The human resumes after the nested robot action: −8 (H→R), then 11 − 5 = +6 (R→H).
        let m = metrics([0.0, 20.0], &[[0.0, 10.0], [11.0, 12.0]], &[[2.0, 5.0]]);
        assert_close(m, [45.0, 85.0, 15.0, -10.0]);
    }

    #[test]
    fn empty_activity_lists_and_zero_length_intervals() {
        // Nobody acts: both idle throughout, no hand-off.
        assert_close(metrics([0.0, 10.0], &[], &[]), [100.0, 100.0, 0.0, 0.0]);
        // Only the robot acts: no hand-off either.
        assert_close(
            metrics([0.0, 10.0], &[], &[[1.0, 4.0]]),
            [100.0, 70.0, 0.0, 0.0],
        );
        // A zero-length human "activity" is none, so it creates no hand-off.
        assert_close(
            metrics([0.0, 10.0], &[[5.0, 5.0]], &[[1.0, 4.0], [6.0, 8.0]]),
            [100.0, 50.0, 0.0, 0.0],
        );
    }

    #[test]
    fn simultaneous_starts_put_the_shorter_activity_first() {
        // Both start at 0; the robot's [0,3] ends first, so the hand-off is 0 − 3 = −3 (−overlap).
        let m = metrics([0.0, 10.0], &[[0.0, 5.0]], &[[0.0, 3.0]]);
        assert_close(m, [50.0, 70.0, 30.0, -30.0]);
    }

    #[test]
    fn activity_outside_the_window_is_clipped() {
        // Robot [8,14] counts as [8,10]; human [-2,3] as [0,3].
        let m = metrics([0.0, 10.0], &[[-2.0, 3.0]], &[[8.0, 14.0]]);
        assert_close(m, [70.0, 80.0, 0.0, 50.0]);
        // Entirely outside: no activity at all.
        assert_close(
            metrics([0.0, 10.0], &[[12.0, 13.0]], &[]),
            [100.0, 100.0, 0.0, 0.0],
        );
    }

    #[test]
    fn window_offset_does_not_change_percentages() {
        let m = metrics(
            [100.0, 120.0],
            &[[100.0, 104.0], [109.0, 114.0], [115.0, 118.0]],
            &[[103.0, 108.0], [116.0, 120.0]],
        );
        assert_close(m, [40.0, 55.0, 15.0, -10.0]);
    }

    #[test]
    fn malformed_logs_name_the_json_path() {
        let err = ActivityLog::from_json(r#"{"task":[0,10],"human":[[0,1],[5,3]],"robot":[]}"#)
            .unwrap_err();
        assert_eq!(err.path(), "human[1]");
        let err = ActivityLog::from_json(r#"{"task":[10,10],"human":[],"robot":[]}"#).unwrap_err();
        assert_eq!(err.path(), "task");
        let err =
            ActivityLog::from_json(r#"{"task":[0,10],"human":[],"robot":[[1,2,3]]}"#).unwrap_err();
        assert_eq!(err.path(), "robot[0]");
        let err = ActivityLog::from_json(r#"{"task":[0,10],"human":[]}"#).unwrap_err();
        assert!(err.to_string().contains("missing field `robot`"), "{err}");
    }
}

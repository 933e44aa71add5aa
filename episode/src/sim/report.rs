//! What an episode recorded ([`EpisodeReport`]) and its summary lines.

use serde::Serialize;

use super::judge::{HumanService, PourResult, TreeClaims};

/// How far (m, horizontally) from its start the bottle may stand and be back home.
pub const BOTTLE_HOME_TOLERANCE_M: f64 = 0.03;
/// How far (rad) from upright the bottle may be tilted and be back home.
pub const BOTTLE_HOME_TILT_RAD: f64 = 0.2;

/// What the episode recorded, for the summary.
#[derive(Debug, Clone, Default, Serialize)]
pub struct EpisodeReport {
    /// The scenario's name.
    pub scenario: String,
    /// The seed.
    pub seed: u64,
    /// The perception source's name.
    pub perception: String,
    /// `sim-model`: the weights file.
    pub perception_weights: Option<String>,
    /// `sim-model`: the latency its predictions are published with (simulated s).
    pub model_latency_s: Option<f64>,
    /// `sim-model`: calls of the model.
    pub model_calls: u64,
    /// `sim-model`: mean wall-clock time per call (ms; varies from run to run).
    pub model_compute_ms_mean: f64,
    /// `sim-model`: the longest call (wall-clock ms).
    pub model_compute_ms_max: f64,
    /// Every ground-truth label's onsets: `(human id, instance, predicate, s)`, at 10 ms.
    pub label_onsets: Vec<(u32, String, String, f64)>,
    /// Ground-truth moments a human's hand took an object: `(human id, instance, s)`.
    pub hold_onsets: Vec<(u32, String, f64)>,
    /// Ground-truth moments a human's hand let go of what it held: `(human id, instance, s)`.
    pub hold_ends: Vec<(u32, String, f64)>,
    /// Simulated times the serve node (`pour`) started (went RUNNING), in s.
    pub pour_starts_s: Vec<f64>,
    /// For each pour start, the time since the latest hold onset before it (s).
    pub serving_times_s: Vec<f64>,
    /// The pour, judged at the end.
    pub pour: PourResult,
    /// The source's counters.
    pub messages: u64,
    /// Malformed lines the source skipped.
    pub malformed: u64,
    /// Disconnects the source saw.
    pub disconnects: u64,
    /// Times the run held the robot because perception was lost.
    pub perception_losses: u32,
    /// Why the robot was last brought to a safe hold.
    pub safe_hold: Option<String>,
    /// What the tree says it served and gave up on (its `served`/`failed` lists at the end).
    pub tree_claims: TreeClaims,
    /// Every human who took a cup, in hold order: served or not, which cup, the particles in
    /// it, the serving time.
    pub humans: Vec<HumanService>,
    /// Each time the robot's gripper took hold of an object: `(instance, s)`.
    pub robot_grasps: Vec<(String, f64)>,
    /// What the gripper holds when the episode is judged.
    pub grasped_at_end: Option<String>,
    /// The bottle is back where it stood at the start when the episode is judged: released,
    /// within [`BOTTLE_HOME_TOLERANCE_M`] of its start (horizontally), tilted less than
    /// [`BOTTLE_HOME_TILT_RAD`]; `None` in a scene without a bottle.
    pub bottle_home: Option<bool>,
    /// Simulated seconds stepped after the tree ended: the halted motions' deceleration and
    /// the liquid's settling before the pour is judged (the summary's own `settle_s`).
    #[serde(skip)]
    pub settle_s: f64,
    /// The serve node's name (`--serve-node`), for the summary's lines.
    #[serde(skip)]
    pub serve_node: String,
}

/// The summary lines of an episode: perception source, serving time, pour result, particles
/// in the cups.
pub fn summary_lines(r: &EpisodeReport) -> Vec<String> {
    let mut out = vec![match (&r.perception_weights, r.model_latency_s) {
        (Some(w), Some(l)) => format!(
            "perception: {} ({w}; latency {l:.2} s simulated; {} calls, {:.1} ms mean, {:.1} ms max wall-clock)",
            r.perception, r.model_calls, r.model_compute_ms_mean, r.model_compute_ms_max
        ),
        _ => format!("perception: {}", r.perception),
    }];
    match r.serving_times_s.as_slice() {
        [] => out.push(format!(
            "serving time: n/a (the `{}` node never started after a hold)",
            r.serve_node
        )),
        [t] => out.push(format!("serving time: {t:.2} s")),
        ts => out.push(format!(
            "serving time: {:.2} s (each pour: {})",
            ts[0],
            ts.iter()
                .map(|t| format!("{t:.2} s"))
                .collect::<Vec<_>>()
                .join(", ")
        )),
    }
    let p = &r.pour;
    let mut why: Vec<String> = r
        .tree_claims
        .failed
        .iter()
        .map(|(c, reason)| format!("{c}: {reason}"))
        .collect();
    // A person who put their cup back before a pour changed their mind: not pouring is right.
    for h in r.humans.iter().filter(|h| !h.served && !h.put_back) {
        if !r.tree_claims.failed.iter().any(|(c, _)| c == &h.cup) {
            let reason = h.reason.as_deref().unwrap_or("not served");
            why.push(format!("human {} not served: {reason}", h.human));
        }
    }
    let detail = format!(
        "{} of {} particles left the bottle{}",
        p.poured,
        p.total,
        if p.cup_hit {
            "; the bottle hit a cup"
        } else {
            ""
        }
    );
    // `success` only when every human who held a cup was served and the §5 rule holds.
    let line = if r.pour_starts_s.is_empty() && why.is_empty() {
        format!("pour result: not poured ({detail})")
    } else if p.success && why.is_empty() {
        format!("pour result: success ({detail})")
    } else if why.is_empty() {
        format!("pour result: failed ({detail})")
    } else {
        format!("pour result: failed ({}; {detail})", why.join("; "))
    };
    out.push(line);
    out.push(format!(
        "particles in the cup: {} ({})",
        p.in_cup,
        p.in_cups
            .iter()
            .map(|(c, n)| format!("{c}: {n}"))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    for h in &r.humans {
        let time = h.serving_time_s.map_or_else(
            || "serving time n/a".to_string(),
            |t| format!("serving time {t:.2} s"),
        );
        out.push(if h.served {
            format!(
                "human {}: served ({}: {} particles, {time})",
                h.human, h.cup, h.particles
            )
        } else {
            format!(
                "human {}: not served ({}: {} particles; {})",
                h.human,
                h.cup,
                h.particles,
                h.reason.as_deref().unwrap_or("not served")
            )
        });
    }
    if let Some(n) = p.in_cup_after_pour {
        out.push(format!(
            "particles in the cup after the pour (bottle tilted back): {n}"
        ));
    }
    if r.malformed > 0 || r.disconnects > 0 || r.perception_losses > 0 {
        out.push(format!(
            "perception `{}`: {} messages, {} malformed, {} disconnects, lost {} times",
            r.perception, r.messages, r.malformed, r.disconnects, r.perception_losses
        ));
    }
    out
}

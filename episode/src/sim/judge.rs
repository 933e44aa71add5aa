//! The judge of a served drink: when serving starts (the configured serve node goes RUNNING),
//! the serving time since the latest ground-truth hold onset, whether the bottle ever entered a
//! cup, the balls in the cups when the bottle is upright again, and the pour judged by the §5
//! rule ([`hoi_sim::pour::pour_succeeded`]) at the end.

use bt_engine::{Status, Tree};
use hoi_sim::SimWorld;
use hoi_sim::pour::{pour_succeeded, shipped_bottle_enters_cup};
use serde::Serialize;

/// The node names the judge watches; configuration (`--serve-node`), not code.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ServeNodes {
    /// Serving time ends when the node of this name goes RUNNING (`pour` in `trees/pour.xml`).
    pub serve: String,
    /// The bottle is upright again after pouring when the node of this name first succeeds
    /// (`tilt_back` in `trees/pour-skills.xml`): the balls in the cups then are what the pour
    /// delivered.
    pub upright: String,
}

impl Default for ServeNodes {
    fn default() -> Self {
        ServeNodes {
            serve: "pour".into(),
            upright: "tilt_back".into(),
        }
    }
}

/// One pour judged by the robotics-notes §5 rule (as `hoi-bt skill eval` judges it).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct PourResult {
    /// Balls in the bottle at the start.
    pub total: usize,
    /// Balls that left the bottle.
    pub poured: usize,
    /// Balls in the cups at the end, per cup instance.
    pub in_cups: Vec<(String, usize)>,
    /// Balls in all cups together.
    pub in_cup: usize,
    /// The bottle entered a cup's outer envelope at some tick.
    pub cup_hit: bool,
    /// Balls in all cups when the upright node (`tilt_back`) first succeeded (the bottle
    /// upright again after pouring), if it did: what the pour delivered, before the human
    /// moved the cup.
    pub in_cup_after_pour: Option<usize>,
    /// At least 10 % of the fill left the bottle, at least 90 % of that is in the cups, no hit.
    pub success: bool,
}

/// The root blackboard entry a tree lists the cups it served in (an `InstanceList`, as
/// `trees/pour.xml` keeps it), and the one of the cups it gave up on, each with its reason.
pub const SERVED_KEY: &str = "served";
/// See [`SERVED_KEY`].
pub const FAILED_KEY: &str = "failed";

/// What the tree itself says it did: the cups it served and the cups it gave up on (with the
/// reason), read from [`SERVED_KEY`] and [`FAILED_KEY`] at the end; `None` for a tree that
/// keeps no such list (then the particles alone say whether a cup was served).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct TreeClaims {
    /// The cups the tree lists as served, in order.
    pub served: Option<Vec<String>>,
    /// The cups the tree gave up on, with its reason (`goal unreachable`).
    pub failed: Vec<(String, String)>,
}

impl TreeClaims {
    /// Reads the lists from the tree's root blackboard.
    pub fn read(tree: &Tree) -> Self {
        let list = |key: &str| -> Option<Vec<(String, Option<String>)>> {
            let v = tree.blackboard().get(bt_engine::ScopeId::ROOT, key)?;
            Some(parse_instance_list(&v.to_json()))
        };
        TreeClaims {
            served: list(SERVED_KEY).map(|l| l.into_iter().map(|(c, _)| c).collect()),
            failed: list(FAILED_KEY)
                .unwrap_or_default()
                .into_iter()
                .map(|(c, r)| (c, r.unwrap_or_else(|| "gave up".into())))
                .collect(),
        }
    }
}

/// An instance list as the trace writes it: a JSON array of `{"instance", "reason"?}`, or the
/// literal form `cup#1;cup#3:goal unreachable` (the empty string is the empty list).
fn parse_instance_list(v: &serde_json::Value) -> Vec<(String, Option<String>)> {
    match v {
        serde_json::Value::Array(items) => items
            .iter()
            .filter_map(|e| {
                let i = e.get("instance")?.as_str()?.to_string();
                let r = e.get("reason").and_then(|r| r.as_str()).map(str::to_string);
                Some((i, r))
            })
            .collect(),
        serde_json::Value::String(s) => s
            .split(';')
            .map(str::trim)
            .filter(|e| !e.is_empty())
            .map(|e| match e.split_once(':') {
                Some((i, r)) => (i.trim().to_string(), Some(r.trim().to_string())),
                None => (e.to_string(), None),
            })
            .collect(),
        _ => Vec::new(),
    }
}

/// One human who held a cup, and whether the robot served them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HumanService {
    /// The human (the scenario's id).
    pub human: u32,
    /// The cup they took first (`cup#1`).
    pub cup: String,
    /// The tree served that cup (listed it as served, or keeps no list) and balls are in it.
    pub served: bool,
    /// Balls in that cup at the end.
    pub particles: usize,
    /// From their hold to the start of the pour that served them (s).
    pub serving_time_s: Option<f64>,
    /// Why not, when not served (`goal unreachable`, `never poured`, `put the cup back before
    /// a pour`).
    pub reason: Option<String>,
    /// They let go of the cup before any pour started after their hold: a person who changed
    /// their mind, for whom not pouring is right (not counted as a failure).
    pub put_back: bool,
}

/// Each human who took a cup, in hold order, matched with the pours in the order they started
/// (the tree serves holds in the order they were detected).
pub fn human_services(
    hold_onsets: &[(u32, String, f64)],
    hold_ends: &[(u32, String, f64)],
    pour_starts_s: &[f64],
    pour: &PourResult,
    claims: &TreeClaims,
) -> Vec<HumanService> {
    let mut seen: Vec<u32> = Vec::new();
    let mut pours = pour_starts_s.iter().copied().peekable();
    let mut out = Vec::new();
    for (human, cup, onset) in hold_onsets {
        if seen.contains(human) {
            continue;
        }
        seen.push(*human);
        let particles = pour
            .in_cups
            .iter()
            .find(|(c, _)| c == cup)
            .map_or(0, |(_, n)| *n);
        let listed = claims.served.as_ref().is_none_or(|s| s.contains(cup));
        // The first pour that started after this hold serves it.
        while pours.peek().is_some_and(|t| *t + 1e-9 < *onset) {
            pours.next();
        }
        let pour_start = if listed { pours.next() } else { None };
        let served = listed && particles > 0;
        let failed = claims.failed.iter().find(|(c, _)| c == cup);
        // The first time they let go of that cup after taking it, with no pour in between.
        let put_back = !served
            && failed.is_none()
            && hold_ends
                .iter()
                .find(|(h, c, t)| h == human && c == cup && *t >= *onset)
                .is_some_and(|(_, _, end)| {
                    !pour_starts_s.iter().any(|t| *t >= *onset && *t <= *end)
                });
        let reason = if served {
            None
        } else if let Some((_, r)) = failed {
            Some(r.clone())
        } else if put_back {
            Some("put the cup back before a pour".into())
        } else if listed {
            Some("no particle in the cup".into())
        } else {
            Some("never poured".into())
        };
        out.push(HumanService {
            human: *human,
            cup: cup.clone(),
            served,
            particles,
            serving_time_s: pour_start.map(|t| t - onset),
            reason,
            put_back,
        });
    }
    out
}

/// Whether a node of this name has this status (`last`: its last completed result).
pub fn node_status_is(tree: &Tree, name: &str, status: Status, last: bool) -> bool {
    tree.nodes()
        .iter()
        .zip(tree.stats())
        .any(|(n, s)| n.name == name && (if last { s.last_status } else { s.status }) == status)
}

/// The judge's state over one episode.
#[derive(Debug, Clone, Default)]
pub struct ServeJudge {
    nodes: ServeNodes,
    serving: bool,
    upright_done: bool,
    cup_hit: bool,
    in_cup_after_pour: Option<usize>,
}

/// What one tick told the judge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ServeEvent {
    /// Nothing new.
    None,
    /// The serve node started now.
    Started,
}

impl ServeJudge {
    /// A judge watching `nodes`.
    pub fn new(nodes: ServeNodes) -> Self {
        ServeJudge {
            nodes,
            ..ServeJudge::default()
        }
    }

    /// After a tick: did serving start; is the bottle upright again (then the cups' balls are
    /// counted in `world`)?
    pub fn after_tick(&mut self, tree: &Tree, world: impl FnOnce() -> usize) -> ServeEvent {
        let serving = node_status_is(tree, &self.nodes.serve, Status::Running, false);
        let started = serving && !self.serving;
        self.serving = serving;
        let upright = node_status_is(tree, &self.nodes.upright, Status::Success, true);
        if upright && !self.upright_done {
            self.in_cup_after_pour = Some(world());
        }
        self.upright_done = upright;
        if started {
            ServeEvent::Started
        } else {
            ServeEvent::None
        }
    }

    /// After a world step: whether the bottle entered a cup.
    pub fn after_step(&mut self, world: &SimWorld, bottle: Option<&str>, cups: &[String]) {
        if self.cup_hit {
            return;
        }
        let Some(bp) = bottle.and_then(|b| world.object_pose(b)) else {
            return;
        };
        self.cup_hit = cups.iter().any(|c| {
            world
                .object_pose(c)
                .is_some_and(|cp| shipped_bottle_enters_cup(&bp, &cp))
        });
    }

    /// The pour judged now: `total` balls at the start, `left` in the bottle, per cup now.
    pub fn judge(&self, total: usize, left: usize, in_cups: Vec<(String, usize)>) -> PourResult {
        let in_cup: usize = in_cups.iter().map(|(_, n)| n).sum();
        let poured = total.saturating_sub(left);
        PourResult {
            total,
            poured,
            in_cups,
            in_cup,
            cup_hit: self.cup_hit,
            in_cup_after_pour: self.in_cup_after_pour,
            success: pour_succeeded(total, poured, in_cup, self.cup_hit),
        }
    }
}

/// The serving time of a pour starting at `t`: since the latest hold onset at or before it.
pub fn serving_time(hold_onsets: &[(u32, String, f64)], t: f64) -> Option<f64> {
    hold_onsets
        .iter()
        .filter(|(_, _, o)| *o <= t + 1e-9)
        .map(|(_, _, o)| *o)
        .fold(None, |a: Option<f64>, o| Some(a.map_or(o, |a| a.max(o))))
        .map(|o| t - o)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn serving_time_counts_from_the_latest_hold_before_the_pour() {
        let onsets = vec![(1, "cup#1".to_string(), 2.0), (2, "cup#2".into(), 5.0)];
        assert_eq!(serving_time(&onsets, 4.0), Some(2.0));
        assert_eq!(serving_time(&onsets, 6.5), Some(1.5));
        assert_eq!(serving_time(&onsets, 1.0), None);
    }

    #[test]
    fn the_section_5_rule() {
        let judge = ServeJudge::new(ServeNodes::default());
        let r = judge.judge(400, 160, vec![("cup#2".into(), 215)]);
        assert_eq!(r.poured, 240);
        assert!(!r.success, "215 of 240 is below 90 %");
        let r = judge.judge(400, 160, vec![("cup#2".into(), 216)]);
        assert!(r.success);
        assert!(!judge.judge(0, 0, vec![]).success);
    }
}

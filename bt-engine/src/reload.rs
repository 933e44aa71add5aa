//! Hot reload: swapping a running tree for a new definition at a tick boundary.
//!
//! The rule (DESIGN.md §3): the blackboard is kept, and a reload never re-runs a node that
//! already completed in the running ancestors' current pass. Starting at the root, every
//! RUNNING node is matched with its counterpart in the new definition (same type; among its
//! siblings by definition, then by name, then in order — so renames, comments, added or
//! removed siblings and edits elsewhere do not lose the match):
//!
//! - a running node whose definition (itself and everything below) is unchanged is *kept*:
//!   its instance and the state of its subtree move into the new tree;
//! - a running control, decorator or SubTree whose subtree changed is *rebuilt* and resumes
//!   where it was: it is told which children are running and which already completed in the
//!   current pass ([`ResumeState`]), and goes on from the child the running path goes
//!   through — completed children keep their status and are not ticked again;
//! - a running leaf whose definition changed is halted and *restarted*: its rebuilt parent
//!   ticks the new definition from the start at the next tick;
//! - a running node with no counterpart (removed, or its type changed) is *halted*; its
//!   parent continues after the place it had.
//!
//! Halts happen once, before the swap, on the old instances.

use std::collections::{HashMap, VecDeque};

use crate::event::{Event, LogLevel, NodeInfo, NodeStats};
use crate::node::Behavior;
use crate::status::Status;
use crate::tree::{Pending, Slot, Tree, halt_slot};

/// Hashes that find a node's counterpart among the new definition's siblings.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct ReloadKeys {
    /// Type and instance name.
    pub named: u64,
    /// Type, and for a SubTree the tree it runs: nodes of different kinds never match.
    pub kind: u64,
    /// Type and own attributes except `name`: a rebuilt decorator whose `shallow` is
    /// unchanged keeps its instance (its counters, timers and attempts).
    pub shallow: u64,
}

/// What one child of a control was doing in the current pass when a hot reload rebuilt
/// the control (see [`ResumeState`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChildState {
    /// Not ticked in the current pass (or new in this definition).
    NotRun,
    /// Running: kept running, or restarted because its definition changed (then it starts
    /// afresh when ticked next).
    Running,
    /// Completed in the current pass with this status (SUCCESS or FAILURE); its status is
    /// kept and it must not be ticked again in this pass.
    Done(Status),
}

/// What a control rebuilt by a hot reload learns about its new children, so that its next
/// tick continues the current pass instead of starting it again
/// ([`crate::Control::resume_from`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ResumeState {
    children: Vec<ChildState>,
    at: usize,
}

impl ResumeState {
    /// A state over `children` (one entry per new child) continuing at child `at`.
    pub fn new(children: Vec<ChildState>, at: usize) -> Self {
        ResumeState { children, at }
    }

    /// Each new child's state, in order.
    pub fn children(&self) -> &[ChildState] {
        &self.children
    }

    /// Child `i`'s state ([`ChildState::NotRun`] beyond the last child).
    pub fn child(&self, i: usize) -> ChildState {
        self.children.get(i).copied().unwrap_or(ChildState::NotRun)
    }

    /// The child where the current pass continues: the first running one; when the running
    /// child was removed, the first child after the place it had (this may equal the number
    /// of children: every remaining child already completed).
    pub fn at(&self) -> usize {
        self.at
    }

    /// The indices of the running children.
    pub fn running(&self) -> impl Iterator<Item = usize> + '_ {
        self.children
            .iter()
            .enumerate()
            .filter(|(_, c)| **c == ChildState::Running)
            .map(|(i, _)| i)
    }

    /// How many children completed in the current pass with `status`.
    pub fn count_done(&self, status: Status) -> usize {
        self.children
            .iter()
            .filter(|c| **c == ChildState::Done(status))
            .count()
    }
}

/// Which of the nodes RUNNING before a reload were kept, restarted or halted.
#[derive(Debug, Default, Clone, PartialEq, Eq)]
pub(crate) struct ReloadReport {
    /// New paths of the nodes that keep running (unchanged, or rebuilt and resumed).
    pub kept: Vec<String>,
    /// New paths of the running leaves halted because their definition changed; their
    /// parents tick them afresh.
    pub restarted: Vec<String>,
    /// Old paths of the running nodes halted because they have no counterpart.
    pub halted: Vec<String>,
}

/// The old node's sibling-matching keys: its full definition, type and name, kind.
fn keys(info: &NodeInfo, slot: &Slot) -> [u64; 3] {
    [info.def_hash, slot.reload.named, slot.reload.kind]
}

/// Matches old children to new ones, monotonically (order is kept): first nodes whose whole
/// definition is unique among both sibling lists and unchanged, then within the gaps nodes
/// whose type and name are unique, then within the remaining gaps nodes of the same kind in
/// order. Returns, per old child, its new index. O(n log n) in the number of children.
fn align(old: &[[u64; 3]], new: &[[u64; 3]]) -> Vec<Option<usize>> {
    let mut map = vec![None; old.len()];
    let mut gaps = vec![(0..old.len(), 0..new.len())];
    for level in 0..2 {
        let mut next = Vec::with_capacity(gaps.len());
        for (o, n) in gaps {
            if o.is_empty() || n.is_empty() {
                next.push((o, n));
                continue;
            }
            let (mut po, mut pn) = (o.start, n.start);
            for (a, b) in unique_anchors(&old[o.clone()], &new[n.clone()], level) {
                let (a, b) = (a + o.start, b + n.start);
                map[a] = Some(b);
                next.push((po..a, pn..b));
                po = a + 1;
                pn = b + 1;
            }
            next.push((po..o.end, pn..n.end));
        }
        gaps = next;
    }
    for (o, n) in gaps {
        if o.is_empty() || n.is_empty() {
            continue;
        }
        let mut by_kind: HashMap<u64, VecDeque<usize>> = HashMap::new();
        for j in n.clone() {
            by_kind.entry(new[j][2]).or_default().push_back(j);
        }
        let mut next_free = n.start;
        for i in o {
            let Some(q) = by_kind.get_mut(&old[i][2]) else {
                continue;
            };
            while q.front().is_some_and(|&j| j < next_free) {
                q.pop_front();
            }
            if let Some(j) = q.pop_front() {
                map[i] = Some(j);
                next_free = j + 1;
            }
        }
    }
    map
}

/// Pairs `(old, new)` of keys (at `level`) unique in both lists, reduced to the longest
/// order-preserving subset (patience diff's anchors).
fn unique_anchors(old: &[[u64; 3]], new: &[[u64; 3]], level: usize) -> Vec<(usize, usize)> {
    // key → (count in old, index in old, count in new, index in new)
    let mut seen: HashMap<u64, (u32, usize, u32, usize)> = HashMap::with_capacity(old.len());
    for (i, k) in old.iter().enumerate() {
        let e = seen.entry(k[level]).or_insert((0, i, 0, 0));
        e.0 += 1;
    }
    for (j, k) in new.iter().enumerate() {
        if let Some(e) = seen.get_mut(&k[level]) {
            e.2 += 1;
            e.3 = j;
        }
    }
    let mut pairs: Vec<(usize, usize)> = seen
        .into_values()
        .filter(|e| e.0 == 1 && e.2 == 1)
        .map(|e| (e.1, e.3))
        .collect();
    pairs.sort_unstable();
    // Longest increasing subsequence of the new indices (patience sorting).
    let mut tails: Vec<usize> = Vec::new(); // index into `pairs` ending each pile
    let mut prev: Vec<Option<usize>> = vec![None; pairs.len()];
    for (p, &(_, b)) in pairs.iter().enumerate() {
        let pile = tails.partition_point(|&t| pairs[t].1 < b);
        if pile > 0 {
            prev[p] = Some(tails[pile - 1]);
        }
        if pile == tails.len() {
            tails.push(p);
        } else {
            tails[pile] = p;
        }
    }
    let mut out = Vec::with_capacity(tails.len());
    let mut at = tails.last().copied();
    while let Some(p) = at {
        out.push(pairs[p]);
        at = prev[p];
    }
    out.reverse();
    out
}

/// What the swap will do, decided on the old and new trees before anything changes.
#[derive(Default)]
struct Plan {
    /// Whole subtrees moved unchanged (old uid, new uid).
    moves: Vec<(usize, usize)>,
    /// Rebuilt decorators that keep their old instance.
    keep_instance: Vec<(usize, usize)>,
    /// Nodes whose status and counters carry over (rebuilt ancestors, completed children).
    carried: Vec<(usize, usize)>,
    /// Rebuilt controls and what they resume from.
    resumes: Vec<(usize, ResumeState)>,
    /// Rebuilt decorators with a fresh instance, told their child runs.
    revive: Vec<usize>,
    /// Old subtrees to halt.
    halts: Vec<usize>,
    report: ReloadReport,
}

struct Planner<'a> {
    old_infos: &'a [NodeInfo],
    old_slots: &'a [Slot],
    new_infos: &'a [NodeInfo],
    new_slots: &'a [Slot],
    plan: Plan,
}

impl Planner<'_> {
    fn running_paths(&self, ou: usize, infos: &[NodeInfo], base: usize) -> Vec<String> {
        let size = self.old_slots[ou].size as usize;
        (0..size)
            .filter(|k| self.old_slots[ou + k].status == Status::Running)
            .filter_map(|k| infos.get(base + k).map(|i| i.path.clone()))
            .collect()
    }

    /// `ou` is RUNNING in the old tree and `nu` is its counterpart (same kind).
    fn visit(&mut self, ou: usize, nu: usize) {
        let (old_infos, old_slots) = (self.old_infos, self.old_slots);
        let (new_infos, new_slots) = (self.new_infos, self.new_slots);
        let (oi, ni) = (&old_infos[ou], &new_infos[nu]);
        let unchanged = oi.def_hash == ni.def_hash && old_slots[ou].size == new_slots[nu].size;
        // A renamed leaf is the same leaf: it keeps running.
        let renamed_leaf = oi.children.is_empty()
            && ni.children.is_empty()
            && old_slots[ou].reload.shallow == new_slots[nu].reload.shallow;
        if unchanged || renamed_leaf {
            self.plan.moves.push((ou, nu));
            let kept = self.running_paths(ou, new_infos, nu);
            self.plan.report.kept.extend(kept);
            return;
        }
        if oi.children.is_empty() || ni.children.is_empty() {
            self.plan.halts.push(ou);
            self.plan.report.restarted.push(ni.path.clone());
            return;
        }
        self.plan.report.kept.push(ni.path.clone());
        self.plan.carried.push((ou, nu));
        let old_keys: Vec<[u64; 3]> = oi
            .children
            .iter()
            .map(|&c| keys(&old_infos[c as usize], &old_slots[c as usize]))
            .collect();
        let new_keys: Vec<[u64; 3]> = ni
            .children
            .iter()
            .map(|&c| keys(&new_infos[c as usize], &new_slots[c as usize]))
            .collect();
        let map = align(&old_keys, &new_keys);
        let (old_children, new_children) = (&oi.children, &ni.children);
        let mut states = vec![ChildState::NotRun; new_children.len()];
        let mut at: Option<usize> = None;
        let mut gap: Option<usize> = None;
        let mut prev_mapped: Option<usize> = None;
        for (i, &c) in old_children.iter().enumerate() {
            let c = c as usize;
            let status = old_slots[c].status;
            match (status, map[i]) {
                (Status::Running, Some(j)) => {
                    self.visit(c, new_children[j] as usize);
                    states[j] = ChildState::Running;
                    at = Some(at.map_or(j, |a| a.min(j)));
                }
                (Status::Running, None) => {
                    self.plan.halts.push(c);
                    let halted = self.running_paths(c, old_infos, c);
                    self.plan.report.halted.extend(halted);
                    if gap.is_none() {
                        gap = Some(prev_mapped.map_or(0, |p| p + 1));
                    }
                }
                (Status::Success | Status::Failure, Some(j)) => {
                    states[j] = ChildState::Done(status);
                    self.plan.carried.push((c, new_children[j] as usize));
                }
                _ => {}
            }
            if let Some(j) = map[i] {
                prev_mapped = Some(j);
            }
        }
        let at = at.or(gap).unwrap_or(0);
        match &new_slots[nu].behavior {
            Behavior::Control(_) => self.plan.resumes.push((nu, ResumeState::new(states, at))),
            Behavior::Decorator(_) => {
                let same = matches!(old_slots[ou].behavior, Behavior::Decorator(_))
                    && old_slots[ou].reload.shallow == new_slots[nu].reload.shallow;
                if same {
                    self.plan.keep_instance.push((ou, nu));
                } else {
                    self.plan.revive.push(nu);
                }
            }
            _ => {}
        }
    }
}

pub(crate) fn swap(tree: &mut Tree, pending: Pending) -> ReloadReport {
    let Pending { layout, set } = pending;
    if let Err(diags) = crate::build::install(&layout, &mut tree.env.blackboard) {
        // Checked on a copy when `replace` was called; only a write since then can clash.
        for d in diags {
            tree.env.log(LogLevel::Error, &d.message, None);
        }
    }
    let mut new_slots = layout.slots;
    let new_infos = layout.infos;
    let old_infos = tree.env.infos.clone();
    let mut old_slots = std::mem::take(&mut tree.slots);

    let plan = {
        let mut planner = Planner {
            old_infos: &old_infos,
            old_slots: &old_slots,
            new_infos: &new_infos,
            new_slots: &new_slots,
            plan: Plan::default(),
        };
        let root_running = old_slots.first().map(|s| s.status) == Some(Status::Running);
        if root_running {
            let same_kind = match (old_slots.first(), new_slots.first()) {
                (Some(o), Some(n)) => o.reload.kind == n.reload.kind,
                _ => false,
            };
            if same_kind {
                planner.visit(0, 0);
            } else {
                planner.plan.halts.push(0);
                let halted = planner.running_paths(0, &old_infos, 0);
                planner.plan.report.halted.extend(halted);
            }
        }
        planner.plan
    };

    // Halt what does not carry over, on the old instances, before anything moves.
    for &ou in &plan.halts {
        if let Some(range) = old_slots.get_mut(ou..) {
            halt_slot(range, &mut tree.env);
        }
    }

    let mut stats = vec![NodeStats::default(); new_infos.len()];
    for &(ou, nu) in &plan.moves {
        let size = old_slots[ou].size as usize;
        for k in 0..size {
            std::mem::swap(
                &mut old_slots[ou + k].behavior,
                &mut new_slots[nu + k].behavior,
            );
            new_slots[nu + k].status = old_slots[ou + k].status;
            if let Some(s) = tree.env.stats.get(ou + k) {
                stats[nu + k] = *s;
            }
        }
    }
    for &(ou, nu) in &plan.keep_instance {
        std::mem::swap(&mut old_slots[ou].behavior, &mut new_slots[nu].behavior);
    }
    for &(ou, nu) in &plan.carried {
        new_slots[nu].status = old_slots[ou].status;
        if let Some(s) = tree.env.stats.get(ou) {
            stats[nu] = *s;
        }
    }
    for (nu, state) in &plan.resumes {
        if let Behavior::Control(b) = &mut new_slots[*nu].behavior {
            b.resume_from(state);
        }
    }
    for &nu in &plan.revive {
        if let Behavior::Decorator(b) = &mut new_slots[nu].behavior {
            b.resume();
        }
    }
    tree.slots = new_slots;
    tree.env.infos = new_infos.into();
    tree.env.stats = stats;
    tree.main = layout.main;
    let file = set
        .main_doc()
        .and_then(|d| set.sources.get(d.file))
        .map(|f| f.name.clone())
        .unwrap_or_default();
    tree.set = set;
    tree.refresh_hooks();

    if !tree.env.sinks.is_empty() {
        let tick = tree.env.tick;
        let infos = tree.env.infos.clone();
        for s in &mut tree.env.sinks {
            s.event(&Event::Reload {
                tick,
                ok: true,
                file: &file,
                diagnostic: None,
            });
            s.event(&Event::Tree { nodes: &infos });
        }
        // A reader that resets every node to IDLE at a `tree` event sees the kept state.
        let now = tree.env.clock.now();
        for (slot, info) in tree.slots.iter().zip(infos.iter()) {
            if slot.status != Status::Idle {
                let ev = Event::Status {
                    tick,
                    time: now,
                    node: info,
                    status: slot.status,
                    prev: Status::Idle,
                };
                for s in &mut tree.env.sinks {
                    s.event(&ev);
                }
            }
        }
    }
    plan.report
}

#[cfg(test)]
mod tests {
    use super::*;

    fn k(exact: u64, named: u64, kind: u64) -> [u64; 3] {
        [exact, named, kind]
    }

    #[test]
    fn alignment_survives_insertions_removals_and_renames() {
        // old: A B C D ; new: X A C' D (B removed, C changed, X inserted)
        let old = [k(1, 11, 100), k(2, 12, 100), k(3, 13, 101), k(4, 14, 102)];
        let new = [k(9, 19, 100), k(1, 11, 100), k(33, 13, 101), k(4, 14, 102)];
        assert_eq!(align(&old, &new), vec![Some(1), None, Some(2), Some(3)]);
        // A renamed node of the same kind matches in order.
        let old = [k(1, 11, 100), k(2, 12, 200)];
        let new = [k(1, 11, 100), k(5, 15, 200)];
        assert_eq!(align(&old, &new), vec![Some(0), Some(1)]);
        // Different kinds never match.
        let old = [k(1, 11, 100)];
        let new = [k(2, 12, 200)];
        assert_eq!(align(&old, &new), vec![None]);
    }

    #[test]
    fn alignment_keeps_order_when_unique_keys_cross() {
        let old = [k(1, 1, 1), k(2, 2, 1)];
        let new = [k(2, 2, 1), k(1, 1, 1)];
        let map = align(&old, &new);
        // One of the two crossing anchors is dropped; the result stays monotone.
        let matched: Vec<usize> = map.iter().flatten().copied().collect();
        assert!(matched.windows(2).all(|w| w[0] < w[1]), "{map:?}");
        assert_eq!(matched.len(), 1);
    }

    #[test]
    fn alignment_is_fast_on_many_siblings() {
        let n = 200_000u64;
        let old: Vec<[u64; 3]> = (0..n).map(|i| k(i, i, 7)).collect();
        let mut new = old.clone();
        new.insert(0, k(u64::MAX, u64::MAX, 7));
        let map = align(&old, &new);
        assert!(map.iter().enumerate().all(|(i, m)| *m == Some(i + 1)));
    }
}

//! Hot reload: swapping a running tree for a new definition at a tick boundary.
//!
//! The rule (DESIGN.md §3): the blackboard is kept; every RUNNING node whose definition
//! (itself and everything below it) and path are unchanged keeps running — its instance and
//! the state of its subtree move into the new tree, and its rebuilt ancestors are told which
//! child is running ([`crate::Control::resume`]); RUNNING nodes that were removed or changed
//! are halted, once, before the swap.

use std::collections::HashMap;

use crate::event::{Event, LogLevel, NodeStats};
use crate::node::Behavior;
use crate::status::Status;
use crate::tree::{Pending, Slot, Tree, halt_slot};

pub(crate) fn swap(tree: &mut Tree, pending: Pending) {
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

    let by_path: HashMap<&str, u32> = new_infos.iter().map(|i| (i.path.as_str(), i.uid)).collect();

    // Running subtrees that survive unchanged (outermost first).
    let mut kept: Vec<(usize, usize)> = Vec::new();
    let mut u = 0;
    while u < old_slots.len() {
        let slot = &old_slots[u];
        let info = &old_infos[u];
        if slot.status == Status::Running {
            if let Some(&nu) = by_path.get(info.path.as_str()) {
                let nu = nu as usize;
                if new_infos[nu].def_hash == info.def_hash && new_slots[nu].size == slot.size {
                    kept.push((u, nu));
                    u += slot.size as usize;
                    continue;
                }
            }
        }
        u += 1;
    }

    // Old nodes that have a kept node below them are rebuilt, not halted.
    let mut above_kept = vec![false; old_slots.len()];
    for &(ou, _) in &kept {
        let mut p = old_infos[ou].parent;
        while let Some(x) = p {
            above_kept[x as usize] = true;
            p = old_infos[x as usize].parent;
        }
    }
    let kept_old: Vec<usize> = kept.iter().map(|k| k.0).collect();
    halt_unkept(&mut old_slots, 0, &kept_old, &above_kept, tree);

    // Move the kept instances and their subtrees' state.
    let mut stats = vec![NodeStats::default(); new_infos.len()];
    for &(ou, nu) in &kept {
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
    // Rebuilt ancestors continue with the kept child.
    for &(_, nu) in &kept {
        let mut child = nu;
        while let Some(p) = new_infos[child].parent {
            let p = p as usize;
            let index = new_infos[p]
                .children
                .iter()
                .position(|c| *c as usize == child)
                .unwrap_or(0);
            let slot: &mut Slot = &mut new_slots[p];
            if slot.status != Status::Running {
                slot.status = Status::Running;
                stats[p].status = Status::Running;
                stats[p].last_status = Status::Running;
            }
            match &mut slot.behavior {
                Behavior::Control(b) => b.resume(index),
                Behavior::Decorator(b) => b.resume(),
                _ => {}
            }
            child = p;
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
}

fn halt_unkept(slots: &mut [Slot], u: usize, kept: &[usize], above_kept: &[bool], tree: &mut Tree) {
    if slots.get(u).map(|s| s.status) != Some(Status::Running) || kept.contains(&u) {
        return;
    }
    if above_kept[u] {
        let children: Vec<u32> = tree.env.infos[u].children.clone();
        for c in children {
            halt_unkept(slots, c as usize, kept, above_kept, tree);
        }
        return;
    }
    halt_slot(&mut slots[u..], &mut tree.env);
}

//! A built tree and its execution: ticking, halting, hooks, events, hot reload.
//!
//! Nodes live in one pre-order array, so every node's descendants follow it contiguously:
//! ticking a child borrows exactly the slice below its parent, without locks or reference
//! counting. Nodes are ticked on the caller's thread; time comes from the injected clock.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::time::Duration;

use crate::blackboard::{Blackboard, Entry, ScopeId, WriteStamp};
use crate::clock::{Clock, SimClock};
use crate::def::TreeSet;
use crate::diagnostic::Diagnostics;
use crate::event::{EntrySnapshot, Event, EventSink, LogLevel, NodeInfo, NodeStats, TreeSnapshot};
use crate::hooks::{BreakHandler, Hook, HookAction, HookId, NodeSelector, Resume, path_matches};
use crate::node::{Behavior, InlineNode, NodeError, NodeResult};
use crate::port::{PortSpec, PortValue};
use crate::registry::Registry;
use crate::resources::Resources;
use crate::script::Script;
use crate::script_env::NodeScriptEnv;
use crate::status::Status;
use crate::value::Value;

/// How a port of a built node gets its value.
#[derive(Debug, Clone)]
pub(crate) enum PortSource {
    /// A literal, parsed by the port's type at build time.
    Literal(Value),
    /// A blackboard key (already stripped of braces).
    Entry(String),
    /// Neither set nor defaulted.
    Missing,
}

#[derive(Debug, Clone)]
pub(crate) struct PortBinding {
    pub spec: PortSpec,
    pub source: PortSource,
}

pub(crate) struct Slot {
    pub behavior: Behavior,
    pub status: Status,
    pub uid: u32,
    pub scope: ScopeId,
    pub hooked: bool,
    /// Children as offsets from this slot (always ≥ 1).
    pub children: Box<[u32]>,
    /// Number of slots in this node's subtree, itself included.
    pub size: u32,
    pub ports: Box<[PortBinding]>,
    /// `_skipIf`, `_onSuccess`, … scripts, parsed at build time.
    pub conditions: Option<Box<Conditions>>,
    /// What a hot reload matches this node by.
    pub reload: crate::reload::ReloadKeys,
}

/// The pre-condition attributes, in BT.CPP's evaluation order.
pub(crate) const PRE_CONDITIONS: [&str; 4] = ["_failureIf", "_successIf", "_skipIf", "_while"];
/// The post-condition attributes: `_onSuccess`, `_onFailure`, `_post`, `_onHalted`.
pub(crate) const POST_CONDITIONS: [&str; 4] = ["_onSuccess", "_onFailure", "_post", "_onHalted"];

/// A node's pre- and post-condition scripts (BT.CPP's `PreScripts` / `PostScripts`).
#[derive(Debug, Clone, Default)]
pub(crate) struct Conditions {
    pub pre: [Option<Script>; 4],
    pub post: [Option<Script>; 4],
}

fn run_script(
    env: &mut Env,
    scope: ScopeId,
    uid: u32,
    script: &Script,
    attr: &str,
) -> Result<Option<Value>, NodeError> {
    let mut senv = NodeScriptEnv {
        env,
        scope,
        uid: Some(uid),
    };
    script
        .eval_maybe_empty(&mut senv)
        .map_err(|e| NodeError::new(format!("{attr}=\"{}\": {e}", script.source())))
}

fn script_is_true(
    env: &mut Env,
    scope: ScopeId,
    uid: u32,
    script: &Script,
    attr: &str,
) -> Result<bool, NodeError> {
    match run_script(env, scope, uid, script, attr)? {
        Some(v) => crate::script::try_truthy(&v)
            .map_err(|e| NodeError::new(format!("{attr}=\"{}\": {e}", script.source()))),
        None => Err(NodeError::new(format!(
            "{attr}=\"{}\": the script has no value",
            script.source()
        ))),
    }
}

/// BT.CPP's `checkPreConditions`: `Some(status)` replaces the tick.
fn check_preconditions(slots: &mut [Slot], env: &mut Env) -> Result<Option<Status>, NodeError> {
    // Decide while borrowing the node's scripts (no copy on this per-visit path); a false
    // `_while` of a RUNNING node halts it afterwards, when the borrow has ended.
    let halt_for_while = {
        let Some(me) = slots.first() else {
            return Ok(None);
        };
        let Some(conditions) = me.conditions.as_deref() else {
            return Ok(None);
        };
        let (uid, scope, status) = (me.uid, me.scope, me.status);
        let mut halt = false;
        for (i, script) in conditions.pre.iter().enumerate() {
            let Some(script) = script else { continue };
            let attr = PRE_CONDITIONS[i];
            if matches!(status, Status::Idle | Status::Skipped) {
                let holds = script_is_true(env, scope, uid, script, attr)?;
                match (i, holds) {
                    (0, true) => return Ok(Some(Status::Failure)),
                    (1, true) => return Ok(Some(Status::Success)),
                    (2, true) => return Ok(Some(Status::Skipped)),
                    (3, false) => return Ok(Some(Status::Skipped)),
                    _ => {}
                }
            } else if status == Status::Running
                && i == 3
                && !script_is_true(env, scope, uid, script, attr)?
            {
                halt = true;
                break;
            }
        }
        halt
    };
    if halt_for_while {
        halt_slot(slots, env);
        return Ok(Some(Status::Skipped));
    }
    Ok(None)
}

/// BT.CPP's `checkPostConditions`, run when the node completed.
fn run_postconditions(me: &Slot, env: &mut Env, status: Status) -> Result<(), NodeError> {
    let Some(c) = &me.conditions else {
        return Ok(());
    };
    let first = match status {
        Status::Success => c.post[0].as_ref().map(|s| (s, POST_CONDITIONS[0])),
        Status::Failure => c.post[1].as_ref().map(|s| (s, POST_CONDITIONS[1])),
        _ => None,
    };
    for (script, attr) in first
        .into_iter()
        .chain(c.post[2].as_ref().map(|s| (s, POST_CONDITIONS[2])))
    {
        run_script(env, me.scope, me.uid, script, attr)?;
    }
    Ok(())
}

/// A timer registered with [`Ctx::wake_up_at`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TimerId(u64);

pub(crate) struct Env {
    pub blackboard: Blackboard,
    pub resources: Resources,
    pub clock: Arc<dyn Clock>,
    pub tick: u64,
    pub wake: bool,
    pub timers: Vec<(TimerId, Duration)>,
    pub next_timer: u64,
    pub infos: Arc<[NodeInfo]>,
    pub stats: Vec<NodeStats>,
    pub sinks: Vec<Box<dyn EventSink>>,
    pub hooks: Vec<Hook>,
    pub hooks_by_uid: Vec<Vec<usize>>,
    pub next_hook: u64,
    pub break_handler: Option<Box<dyn BreakHandler>>,
    pub enums: Arc<std::collections::BTreeMap<String, i64>>,
}

impl Env {
    fn now(&self) -> Duration {
        self.clock.now()
    }

    fn emit(&mut self, event: &Event<'_>) {
        for s in &mut self.sinks {
            s.event(event);
        }
    }

    pub(crate) fn log(&mut self, level: LogLevel, message: &str, uid: Option<u32>) {
        if self.sinks.is_empty() {
            return;
        }
        let infos = self.infos.clone();
        let path = uid
            .and_then(|u| infos.get(u as usize))
            .map(|i| i.path.as_str());
        let ev = Event::Log {
            tick: self.tick,
            time: self.now(),
            level,
            message,
            path,
        };
        self.emit(&ev);
    }

    pub(crate) fn emit_blackboard(&mut self, scope: ScopeId, key: &str, writer: Option<u32>) {
        if self.sinks.is_empty() {
            return;
        }
        let Some(entry) = self.blackboard.entry(scope, key) else {
            return;
        };
        let Some(value) = entry.value() else { return };
        let infos = self.infos.clone();
        let writer = writer
            .and_then(|u| infos.get(u as usize))
            .map(|i| i.path.as_str());
        let ev = Event::Blackboard {
            tick: self.tick,
            time: self.clock.now(),
            key,
            scope: self.blackboard.scope_path(scope),
            value,
            type_name: entry.type_name(),
            writer,
        };
        for s in &mut self.sinks {
            s.event(&ev);
        }
    }

    fn fire_timers(&mut self) {
        if self.timers.is_empty() {
            return;
        }
        let now = self.now();
        let before = self.timers.len();
        self.timers.retain(|(_, at)| *at > now);
        if self.timers.len() != before {
            self.wake = true;
        }
    }

    fn take_wake(&mut self) -> bool {
        self.fire_timers();
        std::mem::take(&mut self.wake)
    }
}

/// Sets a node's status and its stats; an event only when someone listens. Inlined into the
/// tick path (three calls per visited node), with the event part out of line.
#[inline(always)]
fn change_status(env: &mut Env, uid: u32, slot: &mut Status, new: Status) {
    let prev = *slot;
    if prev == new {
        return;
    }
    *slot = new;
    if let Some(st) = env.stats.get_mut(uid as usize) {
        st.status = new;
        st.changed_at = env.tick;
        if new != Status::Idle {
            st.last_status = new;
        }
    }
    if !env.sinks.is_empty() {
        emit_status(env, uid, new, prev);
    }
}

#[cold]
#[inline(never)]
fn emit_status(env: &mut Env, uid: u32, new: Status, prev: Status) {
    let infos = env.infos.clone();
    if let Some(node) = infos.get(uid as usize) {
        let ev = Event::Status {
            tick: env.tick,
            time: env.now(),
            node,
            status: new,
            prev,
        };
        env.emit(&ev);
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".to_string()
    }
}

/// Ticks the node at `slots[0]` (BehaviorTree.CPP's `TreeNode::executeTick`): hooks, the
/// node's own tick with panics caught, status bookkeeping, and the decorator child reset.
#[inline]
pub(crate) fn execute(slots: &mut [Slot], env: &mut Env) -> NodeResult {
    let Some((me, rest)) = slots.split_first_mut() else {
        return Err(empty_range());
    };
    let uid = me.uid;
    if let Some(st) = env.stats.get_mut(uid as usize) {
        st.ticks += 1;
    }
    if me.hooked || me.conditions.is_some() {
        return execute_guarded(slots, env);
    }
    // No pre/post-condition scripts and no hooks (most nodes): `execute_guarded` without the
    // steps that would do nothing.
    let status = dispatch(me, rest, env)?;
    finish_tick(me, rest, env, status);
    Ok(status)
}

#[cold]
fn empty_range() -> NodeError {
    NodeError::new("internal error: ticked an empty node range")
}

/// The end of `executeTick`: the status (a skipped node stays IDLE but reports SKIPPED to
/// its parent), then a decorator's or SubTree's completed child is reset.
#[inline(always)]
fn finish_tick(me: &mut Slot, rest: &mut [Slot], env: &mut Env, status: Status) {
    if status != Status::Skipped {
        change_status(env, me.uid, &mut me.status, status);
    }
    if me.behavior.resets_completed_child() {
        if let Some(child) = rest.first_mut() {
            if child.status.is_completed() {
                let cu = child.uid;
                change_status(env, cu, &mut child.status, Status::Idle);
            }
        }
    }
}

/// [`execute`] for a node with pre/post-condition scripts or hooks (its tick count is
/// already counted).
#[inline(never)]
fn execute_guarded(slots: &mut [Slot], env: &mut Env) -> NodeResult {
    let Some((uid, hooked, prev)) = slots.first().map(|s| (s.uid, s.hooked, s.status)) else {
        return Err(empty_range());
    };
    let pre = check_preconditions(slots, env).map_err(|mut e| {
        e.uid.get_or_insert(uid);
        e
    })?;
    let forced = if pre.is_none() && hooked && !prev.is_completed() {
        run_pre_hooks(env, uid)
    } else {
        None
    };
    // A result forced onto a RUNNING node replaces its work: stop that work first, so no
    // motion is left running below a node that reports it is done.
    if forced.is_some() && prev == Status::Running {
        halt_slot(slots, env);
    }
    let Some((me, rest)) = slots.split_first_mut() else {
        return Err(NodeError::new("internal error: ticked an empty node range"));
    };
    let mut status = match pre.or(forced) {
        Some(s) => s,
        None => dispatch(me, rest, env)?,
    };
    if status.is_completed() {
        run_postconditions(me, env, status).map_err(|mut e| {
            e.uid.get_or_insert(uid);
            e
        })?;
    }
    if me.hooked {
        status = run_post_hooks(env, uid, status);
    }
    finish_tick(me, rest, env, status);
    Ok(status)
}

/// A node's behavior and the context it runs in: its own fields, its descendants, the tree.
fn split_node<'a>(
    me: &'a mut Slot,
    rest: &'a mut [Slot],
    env: &'a mut Env,
) -> (&'a mut Behavior, Ctx<'a>) {
    let Slot {
        behavior,
        status,
        uid,
        scope,
        children,
        ports,
        ..
    } = me;
    let ctx = Ctx {
        env,
        uid: *uid,
        status,
        ports,
        scope: *scope,
        children: rest,
        offsets: children,
    };
    (behavior, ctx)
}

#[inline(always)]
fn dispatch(me: &mut Slot, rest: &mut [Slot], env: &mut Env) -> NodeResult {
    if let Behavior::Inline(node) = me.behavior {
        return tick_inline(node, me, rest, env);
    }
    let uid = me.uid;
    let (behavior, mut ctx) = split_node(me, rest, env);
    let outcome = catch_unwind(AssertUnwindSafe(|| tick_behavior(behavior, &mut ctx)));
    match outcome {
        Ok(Ok(s)) => Ok(s),
        Ok(Err(mut e)) => {
            e.uid.get_or_insert(uid);
            Err(e)
        }
        Err(payload) => Ok(after_panic(behavior, &mut ctx, payload.as_ref(), uid)),
    }
}

/// Ticks a [`Behavior::Inline`] node: exactly what its struct's `tick` does through a
/// [`Ctx`] (`AlwaysSuccess`, `Inverter`, …), on the slots directly. None of it can panic; the
/// child is ticked through [`execute`], with its own guard.
#[inline(always)]
fn tick_inline(node: InlineNode, me: &mut Slot, rest: &mut [Slot], env: &mut Env) -> NodeResult {
    let (on_success, on_failure, resets) = match node {
        InlineNode::AlwaysSuccess => return Ok(Status::Success),
        InlineNode::AlwaysFailure => return Ok(Status::Failure),
        InlineNode::Inverter => (Status::Failure, Status::Success, true),
        InlineNode::ForceSuccess => (Status::Success, Status::Success, false),
        InlineNode::ForceFailure => (Status::Failure, Status::Failure, false),
    };
    let uid = me.uid;
    change_status(env, uid, &mut me.status, Status::Running);
    let Some(child) = me
        .children
        .first()
        .and_then(|off| rest.get_mut(*off as usize - 1..))
    else {
        let mut e = child_out_of_range(0);
        e.uid = Some(uid);
        return Err(e);
    };
    let status = match execute(child, env)? {
        Status::Success => on_success,
        Status::Failure => on_failure,
        s @ (Status::Running | Status::Skipped) => return Ok(s),
        Status::Idle => {
            let mut e = NodeError::new("the child returned IDLE");
            e.uid = Some(uid);
            return Err(e);
        }
    };
    // The Inverter resets its child itself (BT.CPP's `resetChild`); the others leave it to
    // the decorator reset after the tick.
    if resets {
        halt_slot(child, env);
    }
    Ok(status)
}

/// A node panicked while ticking: log it, stop what it started; its result is FAILURE.
#[cold]
#[inline(never)]
fn after_panic(
    behavior: &mut Behavior,
    ctx: &mut Ctx<'_>,
    payload: &(dyn std::any::Any + Send),
    uid: u32,
) -> Status {
    let msg = panic_message(payload);
    ctx.env.log(
        LogLevel::Error,
        &format!("node panicked: {msg}; its result is FAILURE"),
        Some(uid),
    );
    // Stop whatever the node had started, so the robot stays safe.
    if let Behavior::Stateful(b) = behavior {
        let halted = catch_unwind(AssertUnwindSafe(|| b.on_halted(ctx)));
        if halted.is_err() {
            ctx.env.log(
                LogLevel::Error,
                "node panicked again while being halted",
                Some(uid),
            );
        }
    }
    ctx.reset_children();
    Status::Failure
}

#[inline(always)]
fn tick_behavior(b: &mut Behavior, ctx: &mut Ctx<'_>) -> NodeResult {
    use crate::node::{Decorator as _, SyncAction as _};
    let s = match b {
        // `dispatch` ticks these without a context; through one they are their structs.
        Behavior::Inline(n) => match n {
            InlineNode::AlwaysSuccess => crate::actions::AlwaysSuccess.tick(ctx)?,
            InlineNode::AlwaysFailure => crate::actions::AlwaysFailure.tick(ctx)?,
            InlineNode::Inverter => crate::decorators::Inverter.tick(ctx)?,
            InlineNode::ForceSuccess => crate::decorators::ForceSuccess.tick(ctx)?,
            InlineNode::ForceFailure => crate::decorators::ForceFailure.tick(ctx)?,
        },
        Behavior::Sync(n) => {
            let s = n.tick(ctx)?;
            if s == Status::Running {
                return Err(NodeError::new(
                    "a synchronous action returned RUNNING (use a stateful action)",
                ));
            }
            s
        }
        Behavior::Condition(n) => {
            let s = n.tick(ctx)?;
            if s == Status::Running {
                return Err(NodeError::new("a condition returned RUNNING"));
            }
            s
        }
        Behavior::Stateful(n) => match *ctx.status {
            Status::Idle => n.on_start(ctx)?,
            Status::Running => n.on_running(ctx)?,
            other => other,
        },
        Behavior::Control(n) => n.tick(ctx)?,
        Behavior::Decorator(n) => n.tick(ctx)?,
        Behavior::SubTree => {
            if *ctx.status == Status::Idle {
                ctx.set_running();
            }
            ctx.tick_child(0)?
        }
    };
    if s == Status::Idle {
        return Err(NodeError::new("a node must never return IDLE"));
    }
    Ok(s)
}

fn run_pre_hooks(env: &mut Env, uid: u32) -> Option<Status> {
    let idx: Vec<usize> = env
        .hooks_by_uid
        .get(uid as usize)
        .cloned()
        .unwrap_or_default();
    let infos = env.infos.clone();
    let info = infos.get(uid as usize)?;
    let mut forced = None;
    let mut fired_once = Vec::new();
    for i in idx {
        let Some(hook) = env.hooks.get_mut(i) else {
            continue;
        };
        match &mut hook.action {
            HookAction::Breakpoint => {
                let tick = env.tick;
                env.log(LogLevel::Warn, "breakpoint hit", Some(uid));
                let resume = match env.break_handler.as_mut() {
                    Some(h) => h.on_break(info, tick),
                    None => Resume::Continue,
                };
                if let Resume::Force(s) = resume {
                    forced = Some(s);
                    break;
                }
            }
            HookAction::Force { status, once } => {
                let s = *status;
                if *once {
                    fired_once.push(hook.id);
                }
                forced = Some(s);
                break;
            }
            HookAction::PreTick(f) => {
                if let Some(s) = f(info) {
                    forced = Some(s);
                    break;
                }
            }
            HookAction::PostTick(_) => {}
        }
    }
    if let Some(s) = forced {
        env.log(
            LogLevel::Warn,
            &format!("forced result {s} instead of ticking the node"),
            Some(uid),
        );
    }
    if !fired_once.is_empty() {
        env.hooks.retain(|h| !fired_once.contains(&h.id));
        resolve_hooks(env);
        // The slot's `hooked` flag may now be stale; a stale `true` only costs a lookup.
    }
    forced
}

fn run_post_hooks(env: &mut Env, uid: u32, status: Status) -> Status {
    let idx: Vec<usize> = env
        .hooks_by_uid
        .get(uid as usize)
        .cloned()
        .unwrap_or_default();
    let infos = env.infos.clone();
    let Some(info) = infos.get(uid as usize) else {
        return status;
    };
    let mut status = status;
    for i in idx {
        if let Some(Hook {
            action: HookAction::PostTick(f),
            ..
        }) = env.hooks.get_mut(i)
        {
            if let Some(s) = f(info, status) {
                status = s;
            }
        }
    }
    status
}

fn resolve_hooks(env: &mut Env) {
    let n = env.infos.len();
    let mut by_uid = vec![Vec::new(); n];
    for (i, h) in env.hooks.iter().enumerate() {
        for info in env.infos.iter() {
            if path_matches(&h.pattern, &info.path) {
                by_uid[info.uid as usize].push(i);
            }
        }
    }
    env.hooks_by_uid = by_uid;
}

/// Halts (if RUNNING) and resets the node at `slots[0]` (BehaviorTree.CPP's `haltChild`).
#[inline]
pub(crate) fn halt_slot(slots: &mut [Slot], env: &mut Env) {
    // Resetting a node that is not RUNNING is only a status change (controls reset every
    // child this way after each completed tick).
    match slots.first_mut() {
        Some(me) if me.status != Status::Running => {
            let uid = me.uid;
            change_status(env, uid, &mut me.status, Status::Idle);
        }
        Some(_) => halt_node(slots, env, false),
        None => {}
    }
}

/// BehaviorTree.CPP's `haltNode` (`halt()` then `_onHalted`) when `always`, else its
/// `haltChild` (only a RUNNING node is halted; any node is reset).
#[inline(never)]
fn halt_node(slots: &mut [Slot], env: &mut Env, always: bool) {
    let Some((me, rest)) = slots.split_first_mut() else {
        return;
    };
    if always || me.status == Status::Running {
        let uid = me.uid;
        let (behavior, mut ctx) = split_node(me, rest, env);
        let running = *ctx.status == Status::Running;
        let r = catch_unwind(AssertUnwindSafe(|| match behavior {
            Behavior::Control(b) => b.halt(&mut ctx),
            Behavior::Decorator(b) => b.halt(&mut ctx),
            // `StatefulActionNode::halt` calls `onHalted` only while RUNNING.
            Behavior::Stateful(b) if running => b.on_halted(&mut ctx),
            _ => {}
        }));
        if let Err(p) = r {
            let msg = panic_message(p.as_ref());
            ctx.env.log(
                LogLevel::Error,
                &format!("node panicked while halting: {msg}"),
                Some(uid),
            );
        }
        // Whatever a control's halt did, its children end up halted and reset.
        ctx.reset_children();
        // BT.CPP's haltNode: `_onHalted` runs after halt(), only for a RUNNING node.
        if let Some(script) = me.conditions.as_ref().and_then(|c| c.post[3].as_ref()) {
            if let Err(e) = run_script(env, me.scope, uid, script, POST_CONDITIONS[3]) {
                env.log(LogLevel::Error, &e.message, Some(uid));
            }
        }
    }
    let uid = me.uid;
    change_status(env, uid, &mut me.status, Status::Idle);
}

#[cold]
fn child_out_of_range(i: usize) -> NodeError {
    NodeError::new(format!("child index {i} out of range"))
}

/// What a node sees while it is ticked or halted: its ports, the blackboard, resources,
/// time, and — for controls and decorators — its children.
pub struct Ctx<'a> {
    env: &'a mut Env,
    uid: u32,
    status: &'a mut Status,
    ports: &'a [PortBinding],
    scope: ScopeId,
    children: &'a mut [Slot],
    offsets: &'a [u32],
}

impl<'a> Ctx<'a> {
    /// This node's uid.
    pub fn uid(&self) -> u32 {
        self.uid
    }

    /// This node's path.
    pub fn path(&self) -> &str {
        self.env
            .infos
            .get(self.uid as usize)
            .map(|i| i.path.as_str())
            .unwrap_or("")
    }

    /// This node's instance name.
    pub fn name(&self) -> &str {
        self.env
            .infos
            .get(self.uid as usize)
            .map(|i| i.name.as_str())
            .unwrap_or("")
    }

    /// This node's status before this tick (IDLE when starting).
    pub fn status(&self) -> Status {
        *self.status
    }

    /// Marks this node RUNNING now, before ticking children (BehaviorTree.CPP's controls do
    /// this so observers see the parent running while its children tick).
    #[inline]
    pub fn set_running(&mut self) {
        change_status(self.env, self.uid, self.status, Status::Running);
    }

    /// The current tick number.
    pub fn tick_number(&self) -> u64 {
        self.env.tick
    }

    /// Simulated time now.
    pub fn now(&self) -> Duration {
        self.env.now()
    }

    // ---- children ----------------------------------------------------------------------

    /// The number of children.
    pub fn child_count(&self) -> usize {
        self.offsets.len()
    }

    /// Ticks child `i` and returns its status.
    #[inline]
    pub fn tick_child(&mut self, i: usize) -> NodeResult {
        let Some(&off) = self.offsets.get(i) else {
            return Err(child_out_of_range(i));
        };
        let Some(range) = self.children.get_mut(off as usize - 1..) else {
            return Err(NodeError::new(
                "internal error: child outside the node's range",
            ));
        };
        execute(range, self.env)
    }

    /// The status of child `i` (IDLE if out of range).
    pub fn child_status(&self, i: usize) -> Status {
        self.offsets
            .get(i)
            .and_then(|off| self.children.get(*off as usize - 1))
            .map(|s| s.status)
            .unwrap_or(Status::Idle)
    }

    /// Halts child `i` if it is RUNNING, then resets it to IDLE (BehaviorTree.CPP's
    /// `haltChild`; also what `resetChild` does for a completed child).
    #[inline]
    pub fn halt_child(&mut self, i: usize) {
        let Some(off) = self.offsets.get(i).copied() else {
            return;
        };
        if let Some(range) = self.children.get_mut(off as usize - 1..) {
            halt_slot(range, self.env);
        }
    }

    /// Halts every RUNNING child and resets all children to IDLE.
    pub fn reset_children(&mut self) {
        self.halt_children_from(0);
    }

    /// Halts and resets children `first..`.
    pub fn halt_children_from(&mut self, first: usize) {
        for i in first..self.offsets.len() {
            self.halt_child(i);
        }
    }

    // ---- ports --------------------------------------------------------------------------

    fn binding(&self, name: &str) -> Result<&PortBinding, NodeError> {
        self.ports
            .iter()
            .find(|p| p.spec.name == name)
            .ok_or_else(|| NodeError::new(format!("the node declares no port `{name}`")))
    }

    /// The blackboard key a port is connected to, if it is connected to one.
    pub fn port_key(&self, name: &str) -> Option<&str> {
        match &self.ports.iter().find(|p| p.spec.name == name)?.source {
            PortSource::Entry(k) => Some(k),
            _ => None,
        }
    }

    /// The raw value of an input port: the literal, or the connected entry's value; `None`
    /// if unset or the entry holds nothing yet.
    pub fn input_value(&self, name: &str) -> Result<Option<Value>, NodeError> {
        let b = self.binding(name)?;
        Ok(match &b.source {
            PortSource::Literal(v) => Some(v.clone()),
            PortSource::Entry(k) => self.env.blackboard.get(self.scope, k).cloned(),
            PortSource::Missing => None,
        })
    }

    /// An input port converted to `T`; `None` if unset.
    pub fn try_input<T: PortValue>(&self, name: &str) -> Result<Option<T>, NodeError> {
        let Some(v) = self.input_value(name)? else {
            return Ok(None);
        };
        T::from_value(&v)
            .map(Some)
            .map_err(|e| NodeError::new(format!("port `{name}`: {e}")))
    }

    /// An input port converted to `T`; an error if unset.
    pub fn input<T: PortValue>(&self, name: &str) -> Result<T, NodeError> {
        match self.try_input(name)? {
            Some(v) => Ok(v),
            None => Err(NodeError::new(match self.port_key(name) {
                Some(k) => format!("port `{name}`: blackboard entry `{k}` is not set"),
                None => format!("port `{name}` is not set and has no default"),
            })),
        }
    }

    /// Writes an output port's connected entry. An unconnected output port is an error.
    pub fn set_output(&mut self, name: &str, value: impl Into<Value>) -> Result<(), NodeError> {
        let key = match &self.binding(name)?.source {
            PortSource::Entry(k) => k.clone(),
            _ => {
                return Err(NodeError::new(format!(
                    "output port `{name}` is not connected to a blackboard entry"
                )));
            }
        };
        self.set(&key, value.into())
    }

    // ---- blackboard ---------------------------------------------------------------------

    /// The node's blackboard scope.
    pub fn scope(&self) -> ScopeId {
        self.scope
    }

    /// The blackboard, for reading.
    pub fn blackboard(&self) -> &Blackboard {
        &self.env.blackboard
    }

    /// The entry for `key` in this node's scope.
    pub fn entry(&self, key: &str) -> Option<&Entry> {
        self.env.blackboard.entry(self.scope, key)
    }

    /// The value of `key` in this node's scope.
    pub fn get(&self, key: &str) -> Option<&Value> {
        self.env.blackboard.get(self.scope, key)
    }

    /// Writes `key` in this node's scope (recording this node as the writer).
    pub fn set(&mut self, key: &str, value: Value) -> Result<(), NodeError> {
        let stamp = WriteStamp {
            tick: self.env.tick,
            writer: Some(self.uid),
            time: self.env.now(),
        };
        let (scope, k) = self
            .env
            .blackboard
            .set(self.scope, key, value, stamp)
            .map_err(|e| NodeError::new(e.to_string()))?;
        self.env.emit_blackboard(scope, &k, Some(self.uid));
        Ok(())
    }

    /// Runs a script on this node's blackboard scope; `None` when its value is empty.
    pub fn eval_script(&mut self, script: &Script) -> Result<Option<Value>, NodeError> {
        let mut senv = NodeScriptEnv {
            env: self.env,
            scope: self.scope,
            uid: Some(self.uid),
        };
        script
            .eval_maybe_empty(&mut senv)
            .map_err(|e| NodeError::new(format!("script \"{}\": {e}", script.source())))
    }

    /// Removes `key` from this node's scope; `true` if it existed.
    pub fn remove(&mut self, key: &str) -> bool {
        self.env.blackboard.remove(self.scope, key)
    }

    // ---- resources, time, logging -------------------------------------------------------

    /// The resource of type `T`.
    pub fn resource<T: std::any::Any + Send>(&self) -> Option<&T> {
        self.env.resources.get::<T>()
    }

    /// The resource of type `T`, mutably.
    pub fn resource_mut<T: std::any::Any + Send>(&mut self) -> Option<&mut T> {
        self.env.resources.get_mut::<T>()
    }

    /// The resource of type `T`, mutably, or a node error naming the missing type.
    pub fn require_mut<T: std::any::Any + Send>(&mut self) -> Result<&mut T, NodeError> {
        self.env.resources.get_mut::<T>().ok_or_else(|| {
            NodeError::new(format!(
                "the resource `{}` is missing",
                std::any::type_name::<T>()
            ))
        })
    }

    /// The number of a registered scripting enum name.
    pub fn enum_value(&self, name: &str) -> Option<i64> {
        self.env.enums.get(name).copied()
    }

    /// Asks the tree to re-tick at once (BehaviorTree.CPP's `emitWakeUpSignal`).
    pub fn emit_wake_up(&mut self) {
        self.env.wake = true;
    }

    /// Registers a timer: when simulated time reaches `at`, a wake-up is emitted.
    pub fn wake_up_at(&mut self, at: Duration) -> TimerId {
        let id = TimerId(self.env.next_timer);
        self.env.next_timer += 1;
        self.env.timers.push((id, at));
        id
    }

    /// Cancels a timer (no wake-up will be emitted for it).
    pub fn cancel_timer(&mut self, id: TimerId) {
        self.env.timers.retain(|(t, _)| *t != id);
    }

    /// Emits a `log` event about this node.
    pub fn log(&mut self, level: LogLevel, message: &str) {
        let uid = self.uid;
        self.env.log(level, message, Some(uid));
    }
}

/// How the root is ticked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TickMode {
    /// Tick, then re-tick at once while RUNNING and a wake-up is pending
    /// (BehaviorTree.CPP's `tickOnce`).
    #[default]
    Once,
    /// Exactly one root tick (`tickExactlyOnce`).
    ExactlyOnce,
    /// Tick until the root is not RUNNING, without time passing (`tickWhileRunning(0)`).
    WhileRunning,
}

/// How many root ticks one `WhileRunning` tick may take before it is reported as stuck.
pub const WHILE_RUNNING_LIMIT: usize = 100_000;

/// A tick stopped by a node error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{message}", path.as_ref().map(|p| format!("{p}: ")).unwrap_or_default())]
pub struct TickError {
    /// What went wrong.
    pub message: String,
    /// The failing node's path.
    pub path: Option<String>,
}

pub(crate) struct Pending {
    pub layout: crate::build::Layout,
    pub set: TreeSet,
}

/// A built behavior tree, ready to tick.
pub struct Tree {
    pub(crate) slots: Vec<Slot>,
    pub(crate) env: Env,
    pub(crate) registry: Arc<Registry>,
    pub(crate) set: TreeSet,
    pub(crate) main: String,
    /// The main tree the caller asked for (kept for hot reloads), if not the file's own.
    pub(crate) main_override: Option<String>,
    /// The limit on expanded nodes, kept for hot reloads.
    pub(crate) max_nodes: u64,
    pub(crate) pending: Option<Box<Pending>>,
    /// The changed file [`Tree::replace_from`] named for the pending replacement.
    pending_file: Option<String>,
}

impl std::fmt::Debug for Tree {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Tree")
            .field("main", &self.main)
            .field("nodes", &self.slots.len())
            .field("tick", &self.env.tick)
            .finish_non_exhaustive()
    }
}

/// Builds a [`Tree`] from a [`TreeSet`].
pub struct TreeBuilder {
    registry: Arc<Registry>,
    clock: Option<Arc<dyn Clock>>,
    resources: Resources,
    main_tree: Option<String>,
    blackboard: Blackboard,
    max_nodes: u64,
}

impl TreeBuilder {
    /// A builder over `registry`.
    pub fn new(registry: Arc<Registry>) -> Self {
        TreeBuilder {
            registry,
            clock: None,
            resources: Resources::new(),
            main_tree: None,
            blackboard: Blackboard::new(),
            max_nodes: crate::build::DEFAULT_MAX_NODES,
        }
    }

    /// The clock (default: a fresh [`SimClock`] at zero).
    pub fn clock(mut self, clock: Arc<dyn Clock>) -> Self {
        self.clock = Some(clock);
        self
    }

    /// The resources nodes may use.
    pub fn resources(mut self, resources: Resources) -> Self {
        self.resources = resources;
        self
    }

    /// Runs this tree instead of the file's `main_tree_to_execute`.
    pub fn main_tree(mut self, id: impl Into<String>) -> Self {
        self.main_tree = Some(id.into());
        self
    }

    /// The most nodes the tree may expand to, SubTree copies included (default
    /// [`crate::build::DEFAULT_MAX_NODES`], 1,000,000); hot reloads keep the limit.
    pub fn max_nodes(mut self, max_nodes: u64) -> Self {
        self.max_nodes = max_nodes;
        self
    }

    /// Root entries written before the tree is built (`--bb`, tree-test `setup`).
    pub fn entry(mut self, key: &str, value: Value) -> Self {
        // Writes to a fresh root scope cannot fail: untyped entries accept any first value.
        let _ = self
            .blackboard
            .set(ScopeId::ROOT, key, value, WriteStamp::default());
        self
    }

    /// Validates and builds the tree.
    pub fn build(self, set: TreeSet) -> Result<Tree, Diagnostics> {
        let mut resources = self.resources;
        resources.get_or_default::<crate::actions::TestCounters>();
        let layout = crate::build::build_layout(
            &self.registry,
            &set,
            self.main_tree.as_deref(),
            &resources,
            self.max_nodes,
        )?;
        let mut blackboard = self.blackboard;
        if let Err(items) = crate::build::install(&layout, &mut blackboard) {
            return Err(Diagnostics {
                items,
                sources: set.sources.clone(),
            });
        }
        let main = layout.main.clone();
        let main_override = self.main_tree;
        let n = layout.infos.len();
        let mut env = Env {
            blackboard,
            resources,
            clock: self.clock.unwrap_or_else(|| Arc::new(SimClock::new())),
            tick: 0,
            wake: false,
            timers: Vec::new(),
            next_timer: 0,
            infos: layout.infos.into(),
            stats: vec![NodeStats::default(); n],
            sinks: Vec::new(),
            hooks: Vec::new(),
            hooks_by_uid: vec![Vec::new(); n],
            next_hook: 0,
            break_handler: None,
            enums: Arc::new(self.registry.enums().clone()),
        };
        resolve_hooks(&mut env);
        Ok(Tree {
            slots: layout.slots,
            env,
            registry: self.registry,
            set,
            main,
            main_override,
            max_nodes: self.max_nodes,
            pending: None,
            pending_file: None,
        })
    }
}

impl Tree {
    /// A builder over `registry`.
    pub fn builder(registry: Arc<Registry>) -> TreeBuilder {
        TreeBuilder::new(registry)
    }

    /// Ticks the root once in `mode`. Applies a pending [`Tree::replace`] first.
    pub fn tick(&mut self, mode: TickMode) -> Result<Status, TickError> {
        self.env.tick += 1;
        self.apply_pending();
        let result = self.tick_root(mode);
        let status = match &result {
            Ok(s) => s.as_str(),
            Err(_) => "ERROR",
        };
        if let Err(e) = &result {
            let msg = e.message.clone();
            let uid = e
                .path
                .as_ref()
                .and_then(|p| self.env.infos.iter().find(|i| &i.path == p))
                .map(|i| i.uid);
            self.env.log(LogLevel::Error, &msg, uid);
        }
        if !self.env.sinks.is_empty() {
            let ev = Event::TickEnd {
                tick: self.env.tick,
                time: self.env.now(),
                status,
            };
            self.env.emit(&ev);
        }
        result
    }

    fn to_tick_error(&self, e: NodeError) -> TickError {
        TickError {
            path: e
                .uid
                .and_then(|u| self.env.infos.get(u as usize))
                .map(|i| i.path.clone()),
            message: e.message,
        }
    }

    fn tick_root(&mut self, mode: TickMode) -> Result<Status, TickError> {
        let mut rounds = 0usize;
        loop {
            self.env.fire_timers();
            let mut status = match execute(&mut self.slots, &mut self.env) {
                Ok(s) => s,
                Err(e) => return Err(self.to_tick_error(e)),
            };
            while mode != TickMode::ExactlyOnce && status == Status::Running && self.env.take_wake()
            {
                rounds += 1;
                if rounds > WHILE_RUNNING_LIMIT {
                    return Err(TickError {
                        message: format!(
                            "the tree kept waking itself up for {WHILE_RUNNING_LIMIT} root ticks"
                        ),
                        path: None,
                    });
                }
                status = match execute(&mut self.slots, &mut self.env) {
                    Ok(s) => s,
                    Err(e) => return Err(self.to_tick_error(e)),
                };
            }
            if status.is_completed() {
                if let Some(root) = self.slots.first_mut() {
                    let uid = root.uid;
                    change_status(&mut self.env, uid, &mut root.status, Status::Idle);
                }
            }
            if !(mode == TickMode::WhileRunning && status == Status::Running) {
                return Ok(status);
            }
            rounds += 1;
            if rounds > WHILE_RUNNING_LIMIT {
                return Err(TickError {
                    message: format!(
                        "the tree was still RUNNING after {WHILE_RUNNING_LIMIT} root ticks \
                         with no time passing"
                    ),
                    path: None,
                });
            }
        }
    }

    /// Halts the whole tree (BehaviorTree.CPP's `haltTree`): the root is halted — every
    /// RUNNING node with it — and then every node gets its `halt()` and `_onHalted`, so all
    /// nodes end IDLE with their internal state reset.
    pub fn halt(&mut self) {
        halt_node(&mut self.slots, &mut self.env, true);
        for u in 0..self.slots.len() {
            if let Some(range) = self.slots.get_mut(u..) {
                halt_node(range, &mut self.env, true);
            }
        }
    }

    /// The root's current status.
    pub fn root_status(&self) -> Status {
        self.slots.first().map(|s| s.status).unwrap_or(Status::Idle)
    }

    /// The main tree's ID.
    pub fn main_tree(&self) -> &str {
        &self.main
    }

    /// The tree's nodes, by uid.
    pub fn nodes(&self) -> &[NodeInfo] {
        &self.env.infos
    }

    /// The node with this path.
    pub fn node_by_path(&self, path: &str) -> Option<&NodeInfo> {
        self.env.infos.iter().find(|i| i.path == path)
    }

    /// Per-node state, by uid.
    pub fn stats(&self) -> &[NodeStats] {
        &self.env.stats
    }

    /// The number of ticks so far.
    pub fn tick_number(&self) -> u64 {
        self.env.tick
    }

    /// The definition the tree was built from.
    pub fn definition(&self) -> &TreeSet {
        &self.set
    }

    /// The registry the tree was built with.
    pub fn registry(&self) -> &Arc<Registry> {
        &self.registry
    }

    /// The clock.
    pub fn clock(&self) -> &Arc<dyn Clock> {
        &self.env.clock
    }

    /// The blackboard.
    pub fn blackboard(&self) -> &Blackboard {
        &self.env.blackboard
    }

    /// Writes a root entry from outside the tree (`--bb`, tree-test `set`), with an event.
    pub fn set_entry(&mut self, key: &str, value: Value) -> Result<(), crate::BlackboardError> {
        let stamp = WriteStamp {
            tick: self.env.tick,
            writer: None,
            time: self.env.now(),
        };
        let (scope, k) = self.env.blackboard.set(ScopeId::ROOT, key, value, stamp)?;
        self.env.emit_blackboard(scope, &k, None);
        Ok(())
    }

    /// The resources.
    pub fn resources(&self) -> &Resources {
        &self.env.resources
    }

    /// The resources, mutably (the run loop updates perception and robot state here).
    pub fn resources_mut(&mut self) -> &mut Resources {
        &mut self.env.resources
    }

    /// Adds an event sink; it receives a `tree` event at once, then a `blackboard` event for
    /// every entry already written (`--bb` entries set before the build, say), so a trace
    /// replays the blackboard from its start.
    pub fn add_sink(&mut self, mut sink: Box<dyn EventSink>) {
        let infos = self.env.infos.clone();
        sink.event(&Event::Tree { nodes: &infos });
        for (_, scope, key, entry) in self.env.blackboard.all_entries() {
            let Some(value) = entry.value() else { continue };
            let stamp = entry.stamp();
            sink.event(&Event::Blackboard {
                tick: stamp.tick,
                time: stamp.time,
                key,
                scope,
                value,
                type_name: entry.type_name(),
                writer: stamp
                    .writer
                    .and_then(|u| infos.get(u as usize))
                    .map(|i| i.path.as_str()),
            });
        }
        self.env.sinks.push(sink);
    }

    /// Ends every sink (flushing traces); returns the errors they met.
    pub fn finish_sinks(&mut self) -> Vec<String> {
        self.env
            .sinks
            .iter_mut()
            .filter_map(|s| s.finish().err())
            .collect()
    }

    /// Emits an event kind defined outside the engine (`robot`, `scene`, `prediction`).
    pub fn emit_custom(&mut self, kind: &str, fields: &serde_json::Map<String, serde_json::Value>) {
        if self.env.sinks.is_empty() {
            return;
        }
        let ev = Event::Custom {
            kind,
            tick: self.env.tick,
            time: self.env.now(),
            fields,
        };
        self.env.emit(&ev);
    }

    /// Emits a `log` event.
    pub fn log(&mut self, level: LogLevel, message: &str) {
        self.env.log(level, message, None);
    }

    /// Records a failed reload (the old tree keeps running).
    pub fn report_reload_failure(&mut self, file: &str, diagnostic: &str) {
        let ev = Event::Reload {
            tick: self.env.tick,
            ok: false,
            file,
            diagnostic: Some(diagnostic),
        };
        self.env.emit(&ev);
    }

    /// Everything an inspector needs to redraw.
    pub fn snapshot(&self) -> TreeSnapshot {
        let infos = &self.env.infos;
        TreeSnapshot {
            tick: self.env.tick,
            time: self.env.now(),
            nodes: infos.to_vec(),
            stats: self.env.stats.clone(),
            blackboard: self
                .env
                .blackboard
                .all_entries()
                .map(|(_, scope, key, e)| EntrySnapshot {
                    scope: scope.to_string(),
                    key: key.to_string(),
                    type_name: e.type_name().to_string(),
                    value: e.value().cloned(),
                    writer: e
                        .stamp()
                        .writer
                        .and_then(|u| infos.get(u as usize))
                        .map(|i| i.path.clone()),
                    tick: e.stamp().tick,
                })
                .collect(),
        }
    }

    // ---- hooks --------------------------------------------------------------------------

    /// Installs a hook on the nodes `selector` picks.
    pub fn add_hook(&mut self, selector: NodeSelector, action: HookAction) -> HookId {
        let pattern = match selector {
            NodeSelector::Uid(u) => self
                .env
                .infos
                .get(u as usize)
                .map(|i| i.path.clone())
                .unwrap_or_default(),
            NodeSelector::Path(p) => p,
        };
        let id = HookId(self.env.next_hook);
        self.env.next_hook += 1;
        self.env.hooks.push(Hook {
            id,
            pattern,
            action,
        });
        self.refresh_hooks();
        id
    }

    /// Removes a hook; `true` if it was installed.
    pub fn remove_hook(&mut self, id: HookId) -> bool {
        let before = self.env.hooks.len();
        self.env.hooks.retain(|h| h.id != id);
        let removed = self.env.hooks.len() != before;
        self.refresh_hooks();
        removed
    }

    /// Sets who decides what happens at a breakpoint.
    pub fn set_break_handler(&mut self, handler: Box<dyn BreakHandler>) {
        self.env.break_handler = Some(handler);
    }

    pub(crate) fn refresh_hooks(&mut self) {
        resolve_hooks(&mut self.env);
        for s in &mut self.slots {
            s.hooked = self
                .env
                .hooks_by_uid
                .get(s.uid as usize)
                .is_some_and(|v| !v.is_empty());
        }
    }

    // ---- hot reload ---------------------------------------------------------------------

    /// Validates and builds `set` now; swaps it in at the next tick boundary. The blackboard
    /// is kept; every RUNNING node whose definition and path are unchanged keeps running;
    /// removed or changed RUNNING nodes are halted. On error the current tree is untouched.
    pub fn replace(&mut self, set: TreeSet) -> Result<(), Diagnostics> {
        let layout = crate::build::build_layout(
            &self.registry,
            &set,
            self.main_override.as_deref(),
            &self.env.resources,
            self.max_nodes,
        )?;
        let mut scratch = self.env.blackboard.clone();
        if let Err(items) = crate::build::install(&layout, &mut scratch) {
            return Err(Diagnostics {
                items,
                sources: set.sources.clone(),
            });
        }
        self.pending = Some(Box::new(Pending { layout, set }));
        self.pending_file = None;
        Ok(())
    }

    /// [`Tree::replace`], naming the file whose change caused it (an include, say): the
    /// `reload` and `reload_nodes` events carry `changed` instead of the main file's name.
    pub fn replace_from(&mut self, set: TreeSet, changed: &str) -> Result<(), Diagnostics> {
        self.replace(set)?;
        self.pending_file = Some(changed.to_string());
        Ok(())
    }

    /// Whether a replacement is waiting for the next tick.
    pub fn has_pending_replace(&self) -> bool {
        self.pending.is_some()
    }

    fn apply_pending(&mut self) {
        let Some(p) = self.pending.take() else {
            return;
        };
        let file = self.pending_file.take();
        if self.env.sinks.is_empty() {
            crate::reload::swap(self, *p);
            return;
        }
        let report = match &file {
            Some(name) => {
                // The swap names the main file; the sinks hear the changed one instead.
                let sinks = Arc::new(std::sync::Mutex::new(std::mem::take(&mut self.env.sinks)));
                self.env.sinks.push(Box::new(NameReloadFile {
                    sinks: sinks.clone(),
                    file: name.clone(),
                }));
                let report = crate::reload::swap(self, *p);
                self.env.sinks.clear();
                self.env.sinks = match Arc::try_unwrap(sinks) {
                    Ok(m) => m.into_inner().unwrap_or_else(|e| e.into_inner()),
                    Err(shared) => shared
                        .lock()
                        .map(|mut v| std::mem::take(&mut *v))
                        .unwrap_or_else(|e| std::mem::take(&mut *e.into_inner())),
                };
                report
            }
            None => crate::reload::swap(self, *p),
        };
        let file = file.unwrap_or_else(|| {
            self.set
                .main_doc()
                .and_then(|d| self.set.sources.get(d.file))
                .map(|f| f.name.clone())
                .unwrap_or_default()
        });
        let ev = Event::ReloadNodes {
            tick: self.env.tick,
            file: &file,
            kept: &report.kept,
            restarted: &report.restarted,
            halted: &report.halted,
        };
        self.env.emit(&ev);
    }
}

/// Forwards events to the tree's sinks during a swap, naming `file` in the `reload` event.
struct NameReloadFile {
    sinks: Arc<std::sync::Mutex<Vec<Box<dyn EventSink>>>>,
    file: String,
}

impl EventSink for NameReloadFile {
    fn event(&mut self, event: &Event<'_>) {
        let renamed;
        let event = match event {
            Event::Reload {
                tick,
                ok,
                diagnostic,
                ..
            } => {
                renamed = Event::Reload {
                    tick: *tick,
                    ok: *ok,
                    file: &self.file,
                    diagnostic: *diagnostic,
                };
                &renamed
            }
            other => other,
        };
        if let Ok(mut sinks) = self.sinks.lock() {
            for s in sinks.iter_mut() {
                s.event(event);
            }
        }
    }
}

#[cfg(test)]
mod reload_event_tests {
    use std::sync::Arc;

    use crate::event::EventLog;
    use crate::{Registry, SimClock, Status, TickMode, Tree, format};

    fn doc(body: &str) -> String {
        format!(r#"<root BTCPP_format="4"><BehaviorTree ID="Main">{body}</BehaviorTree></root>"#)
    }

    fn tree(xml: &str) -> (Tree, EventLog) {
        let set = format::load_text("main.xml", None, xml).unwrap();
        let mut tree = Tree::builder(Arc::new(Registry::with_builtins()))
            .clock(Arc::new(SimClock::new()))
            .build(set)
            .unwrap();
        let log = EventLog::default();
        tree.add_sink(Box::new(log.clone()));
        (tree, log)
    }

    fn of(log: &EventLog, kind: &str) -> Vec<serde_json::Value> {
        log.snapshot()
            .into_iter()
            .filter(|e| e["event"] == kind)
            .collect()
    }

    const V1: &str = r#"<Parallel success_count="2" failure_count="1">
        <Sequence name="arm"><TestAction id="a" running="-1"/></Sequence>
        <Sequence name="eye"><TestAction id="b" running="-1"/></Sequence>
      </Parallel>"#;

    #[test]
    fn reload_nodes_lists_the_running_nodes_kept_restarted_and_halted() {
        let (mut t, log) = tree(&doc(V1));
        assert_eq!(t.tick(TickMode::Once).unwrap(), Status::Running);
        let v2 = doc(&V1.replace(r#"id="b" running="-1""#, r#"id="b" running="5""#));
        t.replace(format::load_text("main.xml", None, &v2).unwrap())
            .unwrap();
        t.tick(TickMode::Once).unwrap();
        let nodes = of(&log, "reload_nodes");
        assert_eq!(nodes.len(), 1);
        let strings = |n: usize, k: &str| -> Vec<String> {
            of(&log, "reload_nodes")[n][k]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_str().unwrap().to_string())
                .collect()
        };
        let kept = strings(0, "kept");
        assert!(kept.iter().any(|p| p.ends_with("/arm")), "{kept:?}");
        assert!(
            kept.iter().any(|p| p.ends_with("/arm/TestAction[0]")),
            "{kept:?}"
        );
        // `eye` changed below: rebuilt and resumed; its changed action restarts.
        assert!(kept.iter().any(|p| p.ends_with("/eye")), "{kept:?}");
        assert_eq!(
            strings(0, "restarted"),
            ["Main/Parallel[0]/eye/TestAction[0]"]
        );
        assert!(strings(0, "halted").is_empty());
        assert_eq!(nodes[0]["file"], "main.xml");
        // The events come in order: reload, tree, …, reload_nodes.
        let kinds: Vec<String> = log
            .snapshot()
            .iter()
            .map(|e| e["event"].as_str().unwrap_or("").to_string())
            .collect();
        let r = kinds.iter().position(|k| k == "reload").unwrap();
        let n = kinds.iter().position(|k| k == "reload_nodes").unwrap();
        assert!(r < n);
        // Removing `eye` halts it and what ran below it (old paths).
        let v3 = doc(r#"<Parallel success_count="1" failure_count="1">
        <Sequence name="arm"><TestAction id="a" running="-1"/></Sequence>
      </Parallel>"#);
        t.replace(format::load_text("main.xml", None, &v3).unwrap())
            .unwrap();
        t.tick(TickMode::Once).unwrap();
        assert_eq!(
            strings(1, "halted"),
            ["Main/Parallel[0]/eye", "Main/Parallel[0]/eye/TestAction[0]"]
        );
        assert!(strings(1, "kept").iter().any(|p| p.ends_with("/arm")));
    }

    #[test]
    fn a_new_sink_hears_the_entries_written_before_it() {
        let set = format::load_text("main.xml", None, &doc(V1)).unwrap();
        let t = Tree::builder(Arc::new(Registry::with_builtins()))
            .entry("threshold", crate::Value::Double(0.6))
            .build(set)
            .unwrap();
        let mut t = t;
        let log = EventLog::default();
        t.add_sink(Box::new(log.clone()));
        let events = log.snapshot();
        assert_eq!(events[0]["event"], "tree");
        assert_eq!(events[1]["event"], "blackboard");
        assert_eq!(events[1]["key"], "threshold");
        assert_eq!(events[1]["value"], 0.6);
        assert_eq!(events[1]["tick"], 0);
    }

    #[test]
    fn replace_from_names_the_changed_file_in_the_reload_event() {
        let (mut t, log) = tree(&doc(V1));
        t.tick(TickMode::Once).unwrap();
        let set = format::load_text("main.xml", None, &doc(V1)).unwrap();
        t.replace_from(set, "trees/sub/include.xml").unwrap();
        t.tick(TickMode::Once).unwrap();
        let reload = of(&log, "reload");
        assert_eq!(reload[0]["file"], "trees/sub/include.xml");
        assert_eq!(of(&log, "reload_nodes")[0]["file"], "trees/sub/include.xml");
        assert_eq!(of(&log, "tree").len(), 2, "the sinks still get every event");
        // A later plain replace names the main file again.
        let set = format::load_text("main.xml", None, &doc(V1)).unwrap();
        t.replace(set).unwrap();
        t.tick(TickMode::Once).unwrap();
        assert_eq!(of(&log, "reload")[1]["file"], "main.xml");
        // Every running node was unchanged: all kept, none halted.
        let last = of(&log, "reload_nodes");
        assert_eq!(last[1]["halted"].as_array().map(Vec::len), Some(0));
        assert_eq!(last[1]["kept"].as_array().map(Vec::len), Some(5));
    }
}

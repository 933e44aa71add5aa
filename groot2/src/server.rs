//! The server: a REP socket on PORT and a PUB socket on PORT+1, served from one background
//! thread (a tokio current-thread runtime), and the bridge that connects it to a tree ticked on
//! the caller's thread.
//!
//! The tree is never touched from the server thread. Statuses and transitions reach the
//! server through an [`EventSink`] (live, as BehaviorTree.CPP's status-change logger does);
//! the blackboard through a snapshot [`Groot2Handle::publish`] takes after a tick when a client
//! asked for it in the last few seconds; hooks are state shared with per-node pre/post-tick
//! callbacks (`bt_engine::hooks::HookAction::PreTick`/`PostTick`) that `publish` installs on
//! the hooked nodes only. A breakpoint blocks the tick inside such a callback until `U`, a
//! hook removal, the heartbeat's timeout or the server's end releases it.

use std::collections::{BTreeMap, HashMap, VecDeque};
use std::net::{TcpListener, ToSocketAddrs};
use std::sync::atomic::{AtomicBool, AtomicU8, AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use bt_engine::event::LogLevel;
use bt_engine::hooks::{HookAction, HookId, NodeSelector};
use bt_engine::{Event, EventSink, NodeInfo, Status, Tree};
use serde_json::Value as Json;
use zeromq::{PubSocket, RepSocket, Socket, SocketRecv, SocketSend, ZmqMessage};

use crate::Groot2Error;
use crate::hooks::{HookKey, HookSpec, Mode, Position, Unlock, is_completed, parse_json};
use crate::model::{TreeModel, engine_uid, protocol_uid};
use crate::wire::{self, RequestHeader, Transition, errors, request};

/// How a server behaves.
#[derive(Debug, Clone)]
pub struct ServerOptions {
    /// Accept hooks that change node results: `I` in REPLACE mode and `U` with SUCCESS or
    /// FAILURE. Off by default: the protocol has no authentication.
    pub allow_result_hooks: bool,
    /// Without any request for this long every hook is disabled (and a waiting breakpoint
    /// released); BehaviorTree.CPP's default is 5 s.
    pub heartbeat: Duration,
    /// How long a `B` request waits for the next tick's blackboard snapshot before it is
    /// answered from the last one (the tree may be paused at a breakpoint).
    pub blackboard_wait: Duration,
}

impl Default for ServerOptions {
    fn default() -> Self {
        ServerOptions {
            allow_result_hooks: false,
            heartbeat: Duration::from_secs(5),
            blackboard_wait: Duration::from_millis(200),
        }
    }
}

/// Starts servers; see [`Groot2Server::start`].
#[derive(Debug)]
pub struct Groot2Server;

/// A hook as the server holds it.
#[derive(Debug, Clone)]
struct Hook {
    spec: HookSpec,
    /// Set by `U` to release a waiting breakpoint.
    ready: bool,
    /// Distinguishes a hook from a later one at the same place.
    serial: u64,
}

struct State {
    uuid: [u8; 16],
    model: Option<TreeModel>,
    /// Engine paths by engine uid (for log lines).
    paths: Vec<String>,
    /// `ExportBlackboardToJSON` of each instance, by blackboard name.
    blackboards: BTreeMap<String, Json>,
    blackboard_serial: u64,
    hooks: BTreeMap<(Position, u16), Hook>,
    next_serial: u64,
    recording_start: Instant,
    transitions: VecDeque<Transition>,
    last_request: Instant,
    connected: bool,
    /// Hook changes, for the caller's trace.
    log: Vec<(LogLevel, String)>,
    /// Tree events the sink saw when the model was last built.
    tree_events_seen: u64,
    attached: bool,
    shutdown: bool,
}

impl State {
    fn path_of(&self, uid: u16) -> &str {
        engine_uid(uid)
            .and_then(|e| self.paths.get(e as usize))
            .map(String::as_str)
            .unwrap_or("?")
    }

    fn has_node(&self, uid: u16) -> bool {
        engine_uid(uid).is_some_and(|e| (e as usize) < self.paths.len())
    }

    fn note(&mut self, level: LogLevel, msg: String) {
        self.log.push((level, format!("groot2: {msg}")));
    }
}

/// The STATUS buffer, written by the tick thread without a lock.
struct StatusBuffer {
    /// 3-byte records in BehaviorTree.CPP's order (SubTree instance by instance).
    records: Vec<AtomicU8>,
    /// The index of each node's status byte in `records`, by engine uid.
    at: Vec<usize>,
}

impl StatusBuffer {
    fn bytes(&self) -> Vec<u8> {
        self.records
            .iter()
            .map(|b| b.load(Ordering::Relaxed))
            .collect()
    }
}

struct Shared {
    state: Mutex<State>,
    /// The current STATUS buffer (replaced when a tree is attached or reloaded).
    status: Mutex<Arc<StatusBuffer>>,
    /// Bumped whenever `status` is replaced, so the sink refreshes its copy.
    status_generation: AtomicU64,
    /// Whether transitions are recorded (`r start`).
    recording: AtomicBool,
    /// Woken when a hook changes (breakpoints wait on it) and when a blackboard snapshot lands.
    changed: Condvar,
    options: ServerOptions,
    /// `publish` must (un)install engine hooks.
    hooks_dirty: AtomicBool,
    /// A `B` request waits for the next snapshot.
    blackboard_wanted: AtomicBool,
    /// Until when (ms since `epoch`) `publish` keeps snapshotting the blackboard.
    blackboard_interest_until: AtomicU64,
    /// `tree` events the sink has seen (one when attached, one per hot reload).
    tree_events: AtomicU64,
    epoch: Instant,
    publisher: tokio::sync::mpsc::UnboundedSender<ZmqMessage>,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, State> {
        // A panic while holding the lock leaves plain data behind: keep serving it.
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn millis(&self) -> u64 {
        self.epoch.elapsed().as_millis() as u64
    }
}

/// A running server. Dropping it stops the server thread and releases any waiting breakpoint.
pub struct Groot2Handle {
    shared: Arc<Shared>,
    thread: Option<JoinHandle<()>>,
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    port: u16,
    host: String,
    /// Engine hooks installed by `publish`, by engine uid.
    installed: HashMap<u32, [HookId; 2]>,
}

impl std::fmt::Debug for Groot2Handle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Groot2Handle")
            .field("host", &self.host)
            .field("port", &self.port)
            .finish_non_exhaustive()
    }
}

/// Splits `[HOST:]PORT` (`1667`, `0.0.0.0:1667`, `[::1]:1667`); the host defaults to
/// 127.0.0.1.
pub fn parse_address(addr: &str) -> Result<(String, u16), Groot2Error> {
    let bad = |why: &str| Groot2Error::Address {
        address: addr.to_string(),
        reason: why.to_string(),
    };
    let (host, port) = match addr.rsplit_once(':') {
        Some((h, p)) => (h.trim_start_matches('[').trim_end_matches(']'), p),
        None => ("127.0.0.1", addr),
    };
    if host.is_empty() {
        return Err(bad("the host is empty (write 127.0.0.1:PORT or just PORT)"));
    }
    let port: u16 = port
        .parse()
        .map_err(|_| bad("the port is not a number from 0 to 65535"))?;
    if port == u16::MAX {
        return Err(bad("the port must leave room for the PUB socket on PORT+1"));
    }
    Ok((host.to_string(), port))
}

fn bind(host: &str, port: u16) -> std::io::Result<TcpListener> {
    let addrs: Vec<_> = (host, port).to_socket_addrs()?.collect();
    TcpListener::bind(&addrs[..])
}

/// Binds REP on `port` and PUB on `port + 1`; port 0 picks a free pair.
fn bind_pair(host: &str, port: u16) -> Result<(TcpListener, TcpListener, u16), Groot2Error> {
    let err = |p: u16, source: std::io::Error| Groot2Error::Bind {
        address: format!("{host}:{p}"),
        source,
    };
    if port != 0 {
        let rep = bind(host, port).map_err(|e| err(port, e))?;
        let publ = bind(host, port + 1).map_err(|e| err(port + 1, e))?;
        return Ok((rep, publ, port));
    }
    let mut last = None;
    for _ in 0..50 {
        let rep = bind(host, 0).map_err(|e| err(0, e))?;
        let p = rep.local_addr().map_err(|e| err(0, e))?.port();
        if p == u16::MAX {
            continue;
        }
        match bind(host, p + 1) {
            Ok(publ) => return Ok((rep, publ, p)),
            Err(e) => last = Some(err(p + 1, e)),
        }
    }
    Err(last.unwrap_or_else(|| err(0, std::io::Error::other("no free port pair"))))
}

impl Groot2Server {
    /// Binds `addr` (`[HOST:]PORT`; REP on PORT, PUB on PORT+1; host 127.0.0.1 unless given)
    /// and starts serving. Until [`Groot2Handle::attach`] is called, `T` gets an empty tree.
    pub fn start(addr: &str, options: ServerOptions) -> Result<Groot2Handle, Groot2Error> {
        let (host, port) = parse_address(addr)?;
        let (rep_listener, pub_listener, port) = bind_pair(&host, port)?;
        let (pub_tx, pub_rx) = tokio::sync::mpsc::unbounded_channel();
        let now = Instant::now();
        let shared = Arc::new(Shared {
            state: Mutex::new(State {
                uuid: *uuid::Uuid::new_v4().as_bytes(),
                model: None,
                paths: Vec::new(),
                blackboards: BTreeMap::new(),
                blackboard_serial: 0,
                hooks: BTreeMap::new(),
                next_serial: 0,
                recording_start: now,
                transitions: VecDeque::new(),
                last_request: now,
                connected: true,
                log: Vec::new(),
                tree_events_seen: 0,
                attached: false,
                shutdown: false,
            }),
            changed: Condvar::new(),
            status: Mutex::new(Arc::new(StatusBuffer {
                records: Vec::new(),
                at: Vec::new(),
            })),
            status_generation: AtomicU64::new(0),
            recording: AtomicBool::new(false),
            options,
            hooks_dirty: AtomicBool::new(false),
            blackboard_wanted: AtomicBool::new(false),
            blackboard_interest_until: AtomicU64::new(0),
            tree_events: AtomicU64::new(0),
            epoch: now,
            publisher: pub_tx,
        });
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .map_err(Groot2Error::Runtime)?;
        let (stop_tx, stop_rx) = tokio::sync::oneshot::channel();
        let (ready_tx, ready_rx) = std::sync::mpsc::channel();
        let serving = shared.clone();
        let thread = std::thread::Builder::new()
            .name("groot2-server".into())
            .spawn(move || {
                runtime.block_on(serve(
                    serving,
                    rep_listener,
                    pub_listener,
                    pub_rx,
                    stop_rx,
                    ready_tx,
                ));
            })
            .map_err(Groot2Error::Runtime)?;
        match ready_rx.recv() {
            Ok(Ok(())) => {}
            Ok(Err(e)) => {
                let _ = thread.join();
                return Err(e);
            }
            Err(_) => {
                let _ = thread.join();
                return Err(Groot2Error::Runtime(std::io::Error::other(
                    "the server thread ended before it started",
                )));
            }
        }
        Ok(Groot2Handle {
            shared,
            thread: Some(thread),
            stop: Some(stop_tx),
            port,
            host,
            installed: HashMap::new(),
        })
    }
}

async fn serve(
    shared: Arc<Shared>,
    rep_listener: TcpListener,
    pub_listener: TcpListener,
    mut pub_rx: tokio::sync::mpsc::UnboundedReceiver<ZmqMessage>,
    mut stop: tokio::sync::oneshot::Receiver<()>,
    ready: std::sync::mpsc::Sender<Result<(), Groot2Error>>,
) {
    let zmq_err = |e: zeromq::ZmqError| Groot2Error::Zmq(e.to_string());
    let mut rep = RepSocket::new();
    let mut publisher = PubSocket::new();
    if let Err(e) = rep.bind_listener(rep_listener).await {
        let _ = ready.send(Err(zmq_err(e)));
        return;
    }
    if let Err(e) = publisher.bind_listener(pub_listener).await {
        let _ = ready.send(Err(zmq_err(e)));
        return;
    }
    let _ = ready.send(Ok(()));
    let mut heartbeat = tokio::time::interval(Duration::from_millis(10));
    loop {
        tokio::select! {
            _ = &mut stop => break,
            _ = heartbeat.tick() => check_heartbeat(&shared),
            Some(m) = pub_rx.recv() => {
                let _ = publisher.send(m).await;
            }
            msg = rep.recv() => {
                let Ok(msg) = msg else { continue };
                let frames: Vec<Vec<u8>> = msg.iter().map(|b| b.to_vec()).collect();
                let reply = handle_request(&shared, &frames);
                let reply: Vec<bytes::Bytes> = reply.into_iter().map(bytes::Bytes::from).collect();
                if let Ok(m) = ZmqMessage::try_from(reply) {
                    let _ = rep.send(m).await;
                }
            }
        }
    }
    let _ = publisher.close().await;
    let _ = rep.close().await;
}

/// `heartbeatLoop`: losing the client disables every hook (releasing a waiting breakpoint);
/// a request after that enables them again.
fn check_heartbeat(shared: &Shared) {
    let mut st = shared.lock();
    let connected = st.last_request.elapsed() < shared.options.heartbeat;
    if connected == st.connected {
        return;
    }
    st.connected = connected;
    if st.hooks.is_empty() {
        return;
    }
    for h in st.hooks.values_mut() {
        h.spec.enabled = connected;
    }
    let msg = if connected {
        "a client is back: every hook enabled again".to_string()
    } else {
        format!(
            "no request for {:.1} s: every hook disabled (a waiting breakpoint is released)",
            shared.options.heartbeat.as_secs_f64()
        )
    };
    st.note(LogLevel::Warn, msg);
    drop(st);
    shared.changed.notify_all();
}

fn error_reply(text: &str) -> Vec<Vec<u8>> {
    vec![b"error".to_vec(), text.as_bytes().to_vec()]
}

/// Answers one request (BehaviorTree.CPP's `serverLoop` body).
fn handle_request(shared: &Shared, frames: &[Vec<u8>]) -> Vec<Vec<u8>> {
    let Some(first) = frames.first() else {
        return error_reply(errors::WRONG_HEADER);
    };
    {
        let mut st = shared.lock();
        st.last_request = Instant::now();
    }
    let Some(header) = RequestHeader::parse(first) else {
        return error_reply(errors::WRONG_HEADER);
    };
    let two_parts = || frames.get(1).filter(|_| frames.len() == 2);
    let uuid = shared.lock().uuid;
    let mut reply = vec![header.reply(&uuid)];
    let outcome: Result<(), String> = match header.kind {
        request::FULLTREE => {
            let st = shared.lock();
            let xml = st.model.as_ref().map(|m| m.xml.clone()).unwrap_or_default();
            drop(st);
            reply.push(xml.into_bytes());
            Ok(())
        }
        request::STATUS => {
            let buffer = shared
                .status
                .lock()
                .map(|b| b.clone())
                .unwrap_or_else(|e| e.into_inner().clone());
            reply.push(buffer.bytes());
            Ok(())
        }
        request::BLACKBOARD => {
            let Some(names) = two_parts() else {
                return error_reply(errors::TWO_PARTS);
            };
            blackboard_dump(shared, &String::from_utf8_lossy(names)).map(|b| reply.push(b))
        }
        request::HOOK_INSERT => {
            let Some(body) = two_parts() else {
                return error_reply(errors::TWO_PARTS);
            };
            insert_hooks(shared, body)
        }
        request::BREAKPOINT_UNLOCK => {
            let Some(body) = two_parts() else {
                return error_reply(errors::TWO_PARTS);
            };
            unlock(shared, body)
        }
        request::HOOK_REMOVE => {
            let Some(body) = two_parts() else {
                return error_reply(errors::TWO_PARTS);
            };
            remove_hook(shared, body)
        }
        request::REMOVE_ALL_HOOKS => {
            let mut st = shared.lock();
            if !st.hooks.is_empty() {
                let n = st.hooks.len();
                st.hooks.clear();
                st.note(LogLevel::Info, format!("every hook removed ({n})"));
                shared.hooks_dirty.store(true, Ordering::Release);
            }
            drop(st);
            shared.changed.notify_all();
            Ok(())
        }
        request::DISABLE_ALL_HOOKS => {
            let mut st = shared.lock();
            if !st.hooks.is_empty() {
                for h in st.hooks.values_mut() {
                    h.spec.enabled = false;
                }
                st.note(LogLevel::Info, "every hook disabled".to_string());
            }
            drop(st);
            shared.changed.notify_all();
            Ok(())
        }
        request::HOOKS_DUMP => {
            let st = shared.lock();
            let dump: Vec<Json> = st.hooks.values().map(|h| h.spec.to_json()).collect();
            drop(st);
            reply.push(Json::Array(dump).to_string().into_bytes());
            Ok(())
        }
        request::TOGGLE_RECORDING => {
            let Some(cmd) = two_parts() else {
                return error_reply(errors::TWO_PARTS);
            };
            let mut st = shared.lock();
            match cmd.as_slice() {
                b"start" => {
                    st.recording_start = Instant::now();
                    st.transitions.clear();
                    shared.recording.store(true, Ordering::Release);
                    let micros = SystemTime::now()
                        .duration_since(UNIX_EPOCH)
                        .map(|d| d.as_micros())
                        .unwrap_or(0);
                    reply.push(micros.to_string().into_bytes());
                }
                b"stop" => shared.recording.store(false, Ordering::Release),
                _ => {}
            }
            Ok(())
        }
        request::GET_TRANSITIONS => {
            let mut st = shared.lock();
            let drained = std::mem::take(&mut st.transitions);
            drop(st);
            let mut out = Vec::with_capacity(9 * drained.len());
            for t in &drained {
                wire::push_transition(&mut out, t);
            }
            reply.push(out);
            Ok(())
        }
        _ => return error_reply(errors::NOT_RECOGNIZED),
    };
    match outcome {
        Ok(()) => reply,
        Err(text) => error_reply(&text),
    }
}

/// `generateBlackboardsDump`: each named instance's own entries; `ROOT` for the root
/// blackboard of a SubTree instance (once), with BehaviorTree.CPP's refusals.
fn blackboard_dump(shared: &Shared, names: &str) -> Result<Vec<u8>, String> {
    let wait = shared.options.blackboard_wait;
    let until = shared.millis() + shared.options.heartbeat.as_millis() as u64;
    shared
        .blackboard_interest_until
        .store(until, Ordering::Release);
    let mut st = shared.lock();
    // Snapshots are taken after ticks only while someone asks: wait for a fresh one.
    if st.attached && !st.shutdown {
        let serial = st.blackboard_serial;
        shared.blackboard_wanted.store(true, Ordering::Release);
        let deadline = Instant::now() + wait;
        while st.blackboard_serial == serial && !st.shutdown {
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                break;
            }
            st = shared
                .changed
                .wait_timeout(st, left)
                .map(|(g, _)| g)
                .unwrap_or_else(|e| e.into_inner().0);
        }
    }
    let Some(model) = st.model.as_ref() else {
        return Ok(wire::msgpack(&Json::Null));
    };
    let root_name = model
        .subtrees
        .first()
        .map(|s| s.blackboard_name().to_string());
    let mut out: Option<serde_json::Map<String, Json>> = None;
    let mut exported_root = false;
    const ROOT: &str = "ROOT";
    for name in names.split(';') {
        let Some(inst) = model.subtree_by_blackboard_name(name) else {
            continue;
        };
        let needs_root = !inst.scope_path.is_empty();
        if name == ROOT && (needs_root || exported_root) {
            return Err(errors::RESERVED_ROOT.to_string());
        }
        let json = out.get_or_insert_with(serde_json::Map::new);
        let own = st.blackboards.get(name).cloned().unwrap_or(Json::Null);
        json.insert(name.to_string(), own);
        if needs_root {
            if exported_root {
                continue;
            }
            if json.contains_key(ROOT) {
                return Err(errors::OVERWRITE_ROOT.to_string());
            }
            let root = root_name
                .as_ref()
                .and_then(|r| st.blackboards.get(r))
                .cloned()
                .unwrap_or(Json::Null);
            json.insert(ROOT.to_string(), root);
            exported_root = true;
        }
    }
    Ok(wire::msgpack(&out.map(Json::Object).unwrap_or(Json::Null)))
}

fn hooks_refused(st: &mut State, what: &str) -> String {
    st.note(
        LogLevel::Warn,
        format!("refused {what}: hooks that change node results are not allowed"),
    );
    errors::HOOKS_NOT_ALLOWED.to_string()
}

/// `I`: one hook or an array of them; a hook on an unknown uid is ignored, as BehaviorTree.CPP
/// does. A REPLACE-mode hook is refused unless result hooks are allowed.
fn insert_hooks(shared: &Shared, body: &[u8]) -> Result<(), String> {
    let json = parse_json(body)?;
    let items: Vec<&Json> = match &json {
        Json::Array(a) => a.iter().collect(),
        other => vec![other],
    };
    let mut specs = Vec::with_capacity(items.len());
    for item in items {
        specs.push(HookSpec::from_json(item)?);
    }
    let mut st = shared.lock();
    if !shared.options.allow_result_hooks
        && let Some(s) = specs.iter().find(|s| s.changes_results())
    {
        let what = format!(
            "a replace hook ({}) on uid {} ({})",
            wire::status_name(s.desired_status),
            s.uid,
            st.path_of(s.uid)
        );
        return Err(hooks_refused(&mut st, &what));
    }
    for spec in specs {
        let key = (spec.position, spec.uid);
        let path = st.path_of(spec.uid).to_string();
        let describe = |s: &HookSpec| match s.mode {
            Mode::Breakpoint => format!("breakpoint ({})", s.position.word()),
            Mode::Replace => format!(
                "forced {} ({}{})",
                wire::status_name(s.desired_status),
                s.position.word(),
                if s.once { ", once" } else { "" }
            ),
        };
        let text = describe(&spec);
        if let Some(h) = st.hooks.get_mut(&key) {
            let was_interactive = h.spec.mode == Mode::Breakpoint;
            let now_replace = spec.mode == Mode::Replace;
            h.spec = spec;
            if was_interactive && now_replace {
                h.ready = true;
            }
            st.note(
                LogLevel::Warn,
                format!("hook on uid {} ({path}) changed to {text}", key.1),
            );
        } else if st.has_node(spec.uid) {
            let serial = st.next_serial;
            st.next_serial += 1;
            st.hooks.insert(
                key,
                Hook {
                    spec,
                    ready: false,
                    serial,
                },
            );
            st.note(
                LogLevel::Warn,
                format!("{text} inserted on uid {} ({path})", key.1),
            );
        }
    }
    shared.hooks_dirty.store(true, Ordering::Release);
    drop(st);
    shared.changed.notify_all();
    Ok(())
}

/// `U`: releases a breakpoint; SUCCESS/FAILURE replace the node's result (refused unless
/// allowed), anything else ticks it normally.
fn unlock(shared: &Shared, body: &[u8]) -> Result<(), String> {
    let u = Unlock::from_json(&parse_json(body)?)?;
    let mut st = shared.lock();
    if !st.has_node(u.uid) || !st.hooks.contains_key(&(u.position, u.uid)) {
        return Err(errors::NODE_NOT_FOUND.to_string());
    }
    if is_completed(u.desired_status) && !shared.options.allow_result_hooks {
        let what = format!(
            "releasing uid {} ({}) with {}",
            u.uid,
            st.path_of(u.uid),
            wire::status_name(u.desired_status)
        );
        return Err(hooks_refused(&mut st, &what));
    }
    let path = st.path_of(u.uid).to_string();
    if let Some(h) = st.hooks.get_mut(&(u.position, u.uid)) {
        h.spec.desired_status = u.desired_status;
        h.spec.once |= u.remove_when_done;
        if h.spec.mode == Mode::Breakpoint {
            h.ready = true;
        }
    }
    let result = if is_completed(u.desired_status) {
        format!("with forced {}", wire::status_name(u.desired_status))
    } else {
        "to tick normally".to_string()
    };
    st.note(
        LogLevel::Warn,
        format!("breakpoint on uid {} ({path}) released {result}", u.uid),
    );
    drop(st);
    shared.changed.notify_all();
    Ok(())
}

/// `R`.
fn remove_hook(shared: &Shared, body: &[u8]) -> Result<(), String> {
    let k = HookKey::from_json(&parse_json(body)?)?;
    let mut st = shared.lock();
    if !st.has_node(k.uid) || st.hooks.remove(&(k.position, k.uid)).is_none() {
        return Err(errors::NODE_NOT_FOUND.to_string());
    }
    let path = st.path_of(k.uid).to_string();
    st.note(
        LogLevel::Info,
        format!(
            "{} hook on uid {} ({path}) removed",
            k.position.word(),
            k.uid
        ),
    );
    shared.hooks_dirty.store(true, Ordering::Release);
    drop(st);
    shared.changed.notify_all();
    Ok(())
}

/// The tick-thread side of a hook (`PImpl::runHook`): `Some(status)` replaces the node's
/// tick (pre) or result (post).
fn run_hook(shared: &Shared, position: Position, info: &NodeInfo) -> Option<Status> {
    let uid = protocol_uid(info.uid)?;
    let mut st = shared.lock();
    // A hot reload renumbered the nodes: the hooks are for the old tree.
    if st.tree_events_seen != shared.tree_events.load(Ordering::Acquire) || !st.attached {
        return None;
    }
    let hook = st.hooks.get(&(position, uid))?;
    if !hook.spec.enabled {
        return None;
    }
    let serial = hook.serial;
    let mode = hook.spec.mode;
    let mut header = RequestHeader {
        protocol: wire::PROTOCOL_ID,
        kind: request::BREAKPOINT_REACHED,
        id: 0,
    };
    let random = uuid::Uuid::new_v4();
    let b = random.as_bytes();
    header.id = u32::from_le_bytes([b[0], b[1], b[2], b[3]]);
    let frames = vec![
        bytes::Bytes::copy_from_slice(&header.to_bytes()),
        bytes::Bytes::from(uid.to_string()),
    ];
    if let Ok(m) = ZmqMessage::try_from(frames) {
        let _ = shared.publisher.send(m);
    }
    let current = |st: &State| {
        st.hooks
            .get(&(position, uid))
            .filter(|h| h.serial == serial)
            .cloned()
    };
    if mode == Mode::Breakpoint {
        let path = info.path.clone();
        st.note(
            LogLevel::Warn,
            format!("breakpoint reached on uid {uid} ({path}): the tick waits for Groot2"),
        );
        loop {
            match current(&st) {
                Some(h) if h.spec.enabled && !h.ready && !st.shutdown => {}
                _ => break,
            }
            st = shared.changed.wait(st).unwrap_or_else(|e| e.into_inner());
        }
        if let Some(h) = st.hooks.get_mut(&(position, uid))
            && h.serial == serial
        {
            h.ready = false;
        }
    }
    let hook = current(&st).filter(|h| h.spec.enabled)?;
    if hook.spec.once {
        st.hooks.remove(&(position, uid));
        shared.hooks_dirty.store(true, Ordering::Release);
    }
    let desired = hook.spec.desired_status;
    if !is_completed(desired) {
        return None;
    }
    if position == Position::Post {
        // The engine logs forced pre-tick results itself; a replaced result it does not.
        let path = info.path.clone();
        st.note(
            LogLevel::Warn,
            format!(
                "forced result {} after the tick of uid {uid} ({path})",
                wire::status_name(desired)
            ),
        );
    }
    Some(desired)
}

/// Feeds the STATUS buffer and the recording from the tree's events.
struct StatusSink {
    shared: Arc<Shared>,
    buffer: Arc<StatusBuffer>,
    generation: u64,
}

impl EventSink for StatusSink {
    fn event(&mut self, event: &Event<'_>) {
        match event {
            Event::Status {
                node, status, prev, ..
            } => {
                let generation = self.shared.status_generation.load(Ordering::Acquire);
                if generation != self.generation {
                    if let Ok(b) = self.shared.status.lock() {
                        self.buffer = b.clone();
                    }
                    self.generation = generation;
                }
                if let Some(&at) = self.buffer.at.get(node.uid as usize)
                    && let Some(b) = self.buffer.records.get(at)
                {
                    b.store(wire::status_after(*prev, *status), Ordering::Relaxed);
                }
                if self.shared.recording.load(Ordering::Acquire) {
                    let mut st = self.shared.lock();
                    let micros = st.recording_start.elapsed().as_micros() as u64;
                    if let Some(uid) = protocol_uid(node.uid) {
                        st.transitions.push_back(Transition {
                            micros,
                            uid,
                            status: wire::status_code(*status),
                        });
                        while st.transitions.len() > 1000 {
                            st.transitions.pop_front();
                        }
                    }
                }
            }
            Event::Tree { .. } => {
                self.shared.tree_events.fetch_add(1, Ordering::AcqRel);
            }
            _ => {}
        }
    }
}

/// `ExportBlackboardToJSON` of every instance, by blackboard name: its own entries (an entry
/// declared but never written is `null`), `null` for an instance without entries.
fn export_blackboards(tree: &Tree, model: &TreeModel) -> BTreeMap<String, Json> {
    let mut by_scope: HashMap<&str, serde_json::Map<String, Json>> = HashMap::new();
    for (_, scope, key, entry) in tree.blackboard().all_entries() {
        let value = entry.value().map(|v| v.to_json()).unwrap_or(Json::Null);
        by_scope
            .entry(scope)
            .or_default()
            .insert(key.to_string(), value);
    }
    model
        .subtrees
        .iter()
        .map(|s| {
            let json = by_scope
                .get(s.scope_path.as_str())
                .filter(|m| !m.is_empty())
                .map(|m| Json::Object(m.clone()))
                .unwrap_or(Json::Null);
            (s.blackboard_name().to_string(), json)
        })
        .collect()
}

impl Groot2Handle {
    /// The REP port (PUB is this + 1).
    pub fn port(&self) -> u16 {
        self.port
    }

    /// The host the sockets are bound to.
    pub fn host(&self) -> &str {
        &self.host
    }

    /// The tree's current UUID (new at every attach and hot reload).
    pub fn uuid(&self) -> [u8; 16] {
        self.shared.lock().uuid
    }

    /// Serves `tree`: builds its XML and uid map, fills the STATUS buffer from its current
    /// state, and adds the event sink that keeps statuses live. Call once per tree (a hot
    /// reload of the same tree is picked up by [`Groot2Handle::publish`]).
    pub fn attach(&mut self, tree: &mut Tree) -> Result<(), Groot2Error> {
        self.rebuild(tree, false)?;
        let buffer = self
            .shared
            .status
            .lock()
            .map(|b| b.clone())
            .unwrap_or_else(|e| e.into_inner().clone());
        tree.add_sink(Box::new(StatusSink {
            shared: self.shared.clone(),
            generation: self.shared.status_generation.load(Ordering::Acquire),
            buffer,
        }));
        let seen = self.shared.tree_events.load(Ordering::Acquire);
        self.shared.lock().tree_events_seen = seen;
        Ok(())
    }

    /// After a hot reload ([`Tree::replace`] applied): a new UUID and XML; every hook is
    /// removed (the uids changed). [`Groot2Handle::publish`] calls it by itself when it sees
    /// the reload's `tree` event.
    pub fn tree_replaced(&mut self, tree: &mut Tree) -> Result<(), Groot2Error> {
        self.rebuild(tree, true)?;
        let seen = self.shared.tree_events.load(Ordering::Acquire);
        self.shared.lock().tree_events_seen = seen;
        self.sync_engine_hooks(tree);
        Ok(())
    }

    fn rebuild(&mut self, tree: &Tree, reload: bool) -> Result<(), Groot2Error> {
        let model = TreeModel::build(tree)?;
        let mut status = Vec::with_capacity(3 * model.node_count);
        let mut status_at = vec![0usize; model.node_count];
        let stats = tree.stats();
        for inst in &model.subtrees {
            for &uid in &inst.uids {
                let Some(e) = engine_uid(uid) else { continue };
                let code = stats
                    .get(e as usize)
                    .map(|s| wire::status_from_state(s.status, s.last_status))
                    .unwrap_or(0);
                wire::push_status_record(&mut status, uid, code);
                if let Some(slot) = status_at.get_mut(e as usize) {
                    *slot = status.len() - 1;
                }
            }
        }
        let blackboards = export_blackboards(tree, &model);
        let buffer = Arc::new(StatusBuffer {
            records: status.into_iter().map(AtomicU8::new).collect(),
            at: status_at,
        });
        match self.shared.status.lock() {
            Ok(mut b) => *b = buffer,
            Err(e) => *e.into_inner() = buffer,
        }
        self.shared.status_generation.fetch_add(1, Ordering::AcqRel);
        let mut st = self.shared.lock();
        st.uuid = *uuid::Uuid::new_v4().as_bytes();
        st.paths = tree.nodes().iter().map(|n| n.path.clone()).collect();
        st.blackboards = blackboards;
        st.blackboard_serial += 1;
        st.model = Some(model);
        st.attached = true;
        if reload && !st.hooks.is_empty() {
            let n = st.hooks.len();
            st.hooks.clear();
            st.note(
                LogLevel::Info,
                format!("the tree was reloaded: {n} hook(s) removed (new uids, new UUID)"),
            );
        }
        self.shared.hooks_dirty.store(true, Ordering::Release);
        drop(st);
        self.shared.changed.notify_all();
        Ok(())
    }

    /// Call after every tick: applies hook changes to the tree (installing the pre/post-tick
    /// callbacks on hooked nodes only), picks up a hot reload, snapshots the blackboard when
    /// a client asked for it in the last heartbeat period, and writes every hook change since
    /// the last call to the tree's trace as a `log` event. Returns those log lines. When no
    /// client asks for anything it costs a few atomic loads and one uncontended lock.
    pub fn publish(&mut self, tree: &mut Tree) -> Vec<String> {
        let shared = self.shared.clone();
        let seen = shared.lock().tree_events_seen;
        if shared.tree_events.load(Ordering::Acquire) != seen
            && let Err(e) = self.tree_replaced(tree)
        {
            tree.log(
                LogLevel::Error,
                &format!("groot2: cannot serve the reloaded tree: {e}"),
            );
        }
        if shared.hooks_dirty.swap(false, Ordering::AcqRel) {
            self.sync_engine_hooks(tree);
        }
        let wanted = shared.blackboard_wanted.swap(false, Ordering::AcqRel);
        let interested = shared.blackboard_interest_until.load(Ordering::Acquire) > shared.millis();
        if wanted || interested {
            let st = shared.lock();
            let model = st.model.clone();
            drop(st);
            if let Some(model) = model {
                let bbs = export_blackboards(tree, &model);
                let mut st = shared.lock();
                st.blackboards = bbs;
                st.blackboard_serial += 1;
                drop(st);
                shared.changed.notify_all();
            }
        }
        let lines = std::mem::take(&mut shared.lock().log);
        lines
            .into_iter()
            .map(|(level, msg)| {
                tree.log(level, &msg);
                msg
            })
            .collect()
    }

    /// Installs a pre- and a post-tick callback on every node with a hook, and removes them
    /// from nodes whose hooks are gone.
    fn sync_engine_hooks(&mut self, tree: &mut Tree) {
        let wanted: std::collections::HashSet<u32> = {
            let st = self.shared.lock();
            st.hooks
                .keys()
                .filter_map(|(_, uid)| engine_uid(*uid))
                .collect()
        };
        let stale: Vec<u32> = self
            .installed
            .keys()
            .filter(|u| !wanted.contains(u))
            .copied()
            .collect();
        for u in stale {
            if let Some(ids) = self.installed.remove(&u) {
                for id in ids {
                    tree.remove_hook(id);
                }
            }
        }
        for u in wanted {
            if self.installed.contains_key(&u) || u as usize >= tree.nodes().len() {
                continue;
            }
            let pre_shared = self.shared.clone();
            let post_shared = self.shared.clone();
            let pre = tree.add_hook(
                NodeSelector::Uid(u),
                HookAction::PreTick(Box::new(move |info| {
                    run_hook(&pre_shared, Position::Pre, info)
                })),
            );
            let post = tree.add_hook(
                NodeSelector::Uid(u),
                HookAction::PostTick(Box::new(move |info, _status| {
                    run_hook(&post_shared, Position::Post, info)
                })),
            );
            self.installed.insert(u, [pre, post]);
        }
    }

    /// Stops the server now (dropping the handle does the same): a waiting breakpoint is
    /// released and the sockets are closed.
    pub fn shutdown(&mut self) {
        {
            let mut st = self.shared.lock();
            st.shutdown = true;
        }
        self.shared.changed.notify_all();
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for Groot2Handle {
    fn drop(&mut self) {
        self.shutdown();
    }
}

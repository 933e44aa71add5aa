//! A Rust client (zeromq REQ + SUB) against the server over loopback: T, S, B, error frames,
//! a breakpoint (insert → `N` on SUB → the tick waits → `U` → it resumes), forced results
//! (refused without result hooks, applied with them) and the heartbeat.

#![allow(clippy::unwrap_used)] // test helpers: a failed setup should panic with its error

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use bt_engine::{Registry, SimClock, Status, TickMode, Tree, Value, format};
use hoi_groot2::wire::errors;
use hoi_groot2::{Groot2Server, ServerOptions};
use zeromq::{ReqSocket, Socket, SocketRecv, SocketSend, SubSocket, ZmqMessage};

const XML: &str = r#"<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence name="main">
      <Script name="count" code="counter := counter + 1"/>
      <SubTree ID="Grasp" name="grasp"/>
      <AlwaysSuccess name="pour"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Grasp">
    <Sequence name="grasp_seq">
      <Script name="aim" code="target := 'mug'"/>
      <AlwaysSuccess name="close"/>
    </Sequence>
  </BehaviorTree>
</root>"#;

/// uid of `pour` in BehaviorTree.CPP's numbering: main 1, count 2, grasp 3, grasp_seq 4,
/// aim 5, close 6, pour 7.
const POUR: u16 = 7;

struct Running {
    port: u16,
    ticks: Arc<AtomicU64>,
    failures: Arc<AtomicU64>,
    log: Arc<Mutex<Vec<String>>>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl Drop for Running {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Release);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn run(options: ServerOptions) -> Running {
    run_at("127.0.0.1:0", options)
}

fn run_at(address: &str, options: ServerOptions) -> Running {
    let set = format::load_text("loopback.xml", None, XML).unwrap();
    let clock = Arc::new(SimClock::new());
    let mut tree = Tree::builder(Arc::new(Registry::with_builtins()))
        .clock(clock.clone())
        .entry("counter", Value::Int(0))
        .build(set)
        .unwrap();
    let mut server = Groot2Server::start(address, options).unwrap();
    server.attach(&mut tree).unwrap();
    let port = server.port();
    let ticks = Arc::new(AtomicU64::new(0));
    let failures = Arc::new(AtomicU64::new(0));
    let log = Arc::new(Mutex::new(Vec::new()));
    let stop = Arc::new(AtomicBool::new(false));
    let (t, f, l, s) = (ticks.clone(), failures.clone(), log.clone(), stop.clone());
    let thread = std::thread::spawn(move || {
        while !s.load(Ordering::Acquire) {
            let status = tree.tick(TickMode::Once).unwrap();
            if status == Status::Failure {
                f.fetch_add(1, Ordering::AcqRel);
            }
            let lines = server.publish(&mut tree);
            l.lock().unwrap().extend(lines);
            t.fetch_add(1, Ordering::AcqRel);
            clock.advance(Duration::from_millis(20));
            std::thread::sleep(Duration::from_millis(5));
        }
    });
    Running {
        port,
        ticks,
        failures,
        log,
        stop,
        thread: Some(thread),
    }
}

fn rt() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap()
}

async fn client(port: u16) -> ReqSocket {
    let mut req = ReqSocket::new();
    req.connect(&format!("tcp://127.0.0.1:{port}"))
        .await
        .unwrap();
    req
}

fn header(kind: u8, id: u32) -> Vec<u8> {
    let mut h = vec![2, kind];
    h.extend_from_slice(&id.to_le_bytes());
    h
}

async fn ask(req: &mut ReqSocket, frames: Vec<Vec<u8>>) -> Vec<Vec<u8>> {
    let frames: Vec<bytes::Bytes> = frames.into_iter().map(bytes::Bytes::from).collect();
    req.send(ZmqMessage::try_from(frames).unwrap())
        .await
        .unwrap();
    let reply = tokio::time::timeout(Duration::from_secs(5), req.recv())
        .await
        .expect("a reply within 5 s")
        .unwrap();
    reply.iter().map(|b| b.to_vec()).collect()
}

fn hook_json(uid: u16, mode: u8, status: &str) -> Vec<u8> {
    format!(
        r#"{{"enabled":true,"uid":{uid},"mode":{mode},"once":false,"desired_status":"{status}","position":0}}"#
    )
    .into_bytes()
}

fn unlock_json(uid: u16, status: &str) -> Vec<u8> {
    format!(r#"{{"uid":{uid},"desired_status":"{status}","position":0,"remove_when_done":true}}"#)
        .into_bytes()
}

fn wait_for(what: &str, mut cond: impl FnMut() -> bool) {
    let start = Instant::now();
    while !cond() {
        assert!(
            start.elapsed() < Duration::from_secs(5),
            "timed out: {what}"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

#[test]
fn fulltree_status_blackboard_and_error_frames() {
    let r = run(ServerOptions::default());
    wait_for("a few ticks", || r.ticks.load(Ordering::Acquire) > 3);
    rt().block_on(async {
        let mut req = client(r.port).await;
        let t = ask(&mut req, vec![header(b'T', 0x0403_0201)]).await;
        assert_eq!(t.len(), 2);
        assert_eq!(t[0].len(), 22);
        assert_eq!(t[0][..6], [2, b'T', 1, 2, 3, 4]);
        let uuid = t[0][6..].to_vec();
        assert_eq!(uuid[6] >> 4, 4, "a v4 UUID");
        let xml = String::from_utf8(t[1].clone()).unwrap();
        assert!(
            xml.contains(r#"<AlwaysSuccess name="pour" _uid="7"/>"#),
            "{xml}"
        );
        assert!(xml.contains(r#"<BehaviorTree ID="Grasp" _fullpath="grasp">"#));

        let s = ask(&mut req, vec![header(b'S', 9)]).await;
        assert_eq!(s[0][6..], uuid[..], "the same UUID in every reply");
        assert_eq!(s[1].len(), 3 * 7);
        // Subtree by subtree: MainTree's 1, 2, 3, 7, then grasp's 4, 5, 6.
        let uids: Vec<u16> = s[1]
            .chunks(3)
            .map(|c| u16::from_le_bytes([c[0], c[1]]))
            .collect();
        assert_eq!(uids, [1, 2, 3, 7, 4, 5, 6]);
        // Between ticks every node is back to IDLE after SUCCESS (12).
        assert!(s[1].chunks(3).all(|c| c[2] == 12), "{:?}", s[1]);

        let b = ask(&mut req, vec![header(b'B', 7), b"MainTree;grasp".to_vec()]).await;
        let json: serde_json::Value = rmp_serde::from_slice(&b[1]).unwrap();
        assert!(json["MainTree"]["counter"].as_i64().unwrap() > 0, "{json}");
        assert_eq!(json["grasp"]["target"], "mug", "{json}");
        assert_eq!(json["ROOT"], json["MainTree"], "{json}");
        let none = ask(&mut req, vec![header(b'B', 8), b"".to_vec()]).await;
        assert_eq!(none[1], [0xc0]);
        // `ROOT` names an instance only when a SubTree is called so; here it names none.
        let root = ask(&mut req, vec![header(b'B', 8), b"ROOT".to_vec()]).await;
        assert_eq!(root[1], [0xc0]);

        let e = ask(&mut req, vec![vec![2, b'T']]).await;
        assert_eq!(e, [b"error".to_vec(), b"wrong request header".to_vec()]);
        let e = ask(&mut req, vec![header(b'H', 11)]).await;
        assert_eq!(e, [b"error".to_vec(), b"Request not recognized".to_vec()]);
        let e = ask(&mut req, vec![header(b'B', 12)]).await;
        assert_eq!(e, [b"error".to_vec(), b"must be 2 parts message".to_vec()]);
        let e = ask(&mut req, vec![header(b'U', 13), unlock_json(99, "SKIPPED")]).await;
        assert_eq!(e, [b"error".to_vec(), b"Node ID not found".to_vec()]);
        let e = ask(&mut req, vec![header(b'I', 14), b"{".to_vec()]).await;
        assert!(
            String::from_utf8_lossy(&e[1]).starts_with("[json.exception.parse_error.101]"),
            "{e:?}"
        );
        // Recording: `start` answers the server's time in µs, transitions come in 9 bytes.
        let start = ask(&mut req, vec![header(b'r', 15), b"start".to_vec()]).await;
        let micros: u64 = String::from_utf8(start[1].clone())
            .unwrap()
            .parse()
            .unwrap();
        assert!(micros > 1_700_000_000_000_000);
        tokio::time::sleep(Duration::from_millis(100)).await;
        let tr = ask(&mut req, vec![header(b't', 16)]).await;
        assert!(!tr[1].is_empty() && tr[1].len() % 9 == 0, "{}", tr[1].len());
        let stop = ask(&mut req, vec![header(b'r', 17), b"stop".to_vec()]).await;
        assert_eq!(stop.len(), 1);
    });
}

#[test]
fn a_breakpoint_stops_the_tick_until_unlocked() {
    let r = run(ServerOptions::default());
    wait_for("a few ticks", || r.ticks.load(Ordering::Acquire) > 3);
    rt().block_on(async {
        let mut sub = SubSocket::new();
        sub.connect(&format!("tcp://127.0.0.1:{}", r.port + 1))
            .await
            .unwrap();
        sub.subscribe("").await.unwrap();
        tokio::time::sleep(Duration::from_millis(200)).await;
        let mut req = client(r.port).await;
        let ok = ask(&mut req, vec![header(b'I', 1), hook_json(POUR, 0, "SKIPPED")]).await;
        assert_eq!(ok.len(), 1, "header only: {ok:?}");
        let n = tokio::time::timeout(Duration::from_secs(5), sub.recv())
            .await
            .expect("N within 5 s")
            .unwrap();
        let n: Vec<Vec<u8>> = n.iter().map(|b| b.to_vec()).collect();
        assert_eq!(n[0][..2], [2, b'N']);
        assert_eq!(n[0].len(), 6);
        assert_eq!(n[1], b"7");
        let held = r.ticks.load(Ordering::Acquire);
        tokio::time::sleep(Duration::from_millis(300)).await;
        assert_eq!(r.ticks.load(Ordering::Acquire), held, "the tick waits");
        let dump = ask(&mut req, vec![header(b'D', 2)]).await;
        assert_eq!(
            String::from_utf8_lossy(&dump[1]),
            r#"[{"desired_status":"SKIPPED","enabled":true,"mode":0,"once":false,"position":0,"uid":7}]"#
        );
        // A forced result is refused on a server without result hooks; the tick stays paused.
        let refused = ask(&mut req, vec![header(b'U', 3), unlock_json(POUR, "FAILURE")]).await;
        assert_eq!(refused[0], b"error");
        assert_eq!(refused[1], errors::HOOKS_NOT_ALLOWED.as_bytes());
        tokio::time::sleep(Duration::from_millis(50)).await;
        assert_eq!(r.ticks.load(Ordering::Acquire), held);
        let ok = ask(&mut req, vec![header(b'U', 4), unlock_json(POUR, "SKIPPED")]).await;
        assert_eq!(ok.len(), 1);
        tokio::time::sleep(Duration::from_millis(100)).await;
        assert!(r.ticks.load(Ordering::Acquire) > held + 2, "it resumed");
        let dump = ask(&mut req, vec![header(b'D', 5)]).await;
        assert_eq!(dump[1], b"[]", "remove_when_done removed it");
        // A replace hook is refused too.
        let refused = ask(&mut req, vec![header(b'I', 6), hook_json(POUR, 1, "FAILURE")]).await;
        assert_eq!(refused[1], errors::HOOKS_NOT_ALLOWED.as_bytes());
    });
    assert_eq!(r.failures.load(Ordering::Acquire), 0);
    let log = r.log.lock().unwrap().clone();
    assert!(
        log.iter()
            .any(|l| l.contains("breakpoint (pre-tick) inserted on uid 7")),
        "{log:?}"
    );
    assert!(
        log.iter()
            .any(|l| l.contains("breakpoint reached on uid 7")),
        "{log:?}"
    );
    assert!(
        log.iter().any(|l| l.contains("released to tick normally")),
        "{log:?}"
    );
    assert!(
        log.iter().any(|l| l.starts_with("groot2: refused")),
        "{log:?}"
    );
}

#[test]
fn a_forced_failure_applies_when_result_hooks_are_allowed() {
    let r = run(ServerOptions {
        allow_result_hooks: true,
        ..ServerOptions::default()
    });
    wait_for("a few ticks", || r.ticks.load(Ordering::Acquire) > 3);
    assert_eq!(r.failures.load(Ordering::Acquire), 0);
    rt().block_on(async {
        let mut req = client(r.port).await;
        let ok = ask(
            &mut req,
            vec![header(b'I', 1), hook_json(POUR, 1, "FAILURE")],
        )
        .await;
        assert_eq!(ok.len(), 1, "{ok:?}");
        tokio::time::sleep(Duration::from_millis(200)).await;
        assert!(r.failures.load(Ordering::Acquire) > 0, "the tree fails");
        let ok = ask(&mut req, vec![header(b'A', 2)]).await;
        assert_eq!(ok.len(), 1);
    });
    let failures = r.failures.load(Ordering::Acquire);
    std::thread::sleep(Duration::from_millis(200));
    assert_eq!(
        r.failures.load(Ordering::Acquire),
        failures,
        "removing the hook ends it"
    );
    let log = r.log.lock().unwrap().clone();
    assert!(
        log.iter()
            .any(|l| l.contains("forced FAILURE (pre-tick) inserted on uid 7")),
        "{log:?}"
    );
    assert!(
        log.iter().any(|l| l.contains("every hook removed")),
        "{log:?}"
    );
}

#[test]
fn losing_the_heartbeat_releases_a_breakpoint() {
    let r = run(ServerOptions {
        heartbeat: Duration::from_millis(400),
        ..ServerOptions::default()
    });
    wait_for("a few ticks", || r.ticks.load(Ordering::Acquire) > 3);
    let held = rt().block_on(async {
        let mut req = client(r.port).await;
        let ok = ask(
            &mut req,
            vec![header(b'I', 1), hook_json(POUR, 0, "SKIPPED")],
        )
        .await;
        assert_eq!(ok.len(), 1);
        tokio::time::sleep(Duration::from_millis(100)).await;
        r.ticks.load(Ordering::Acquire)
    });
    std::thread::sleep(Duration::from_millis(150));
    assert_eq!(
        r.ticks.load(Ordering::Acquire),
        held,
        "paused at the breakpoint"
    );
    wait_for("the heartbeat releases it", || {
        r.ticks.load(Ordering::Acquire) > held + 2
    });
    let log = r.log.lock().unwrap().clone();
    assert!(
        log.iter().any(|l| l.contains("every hook disabled")),
        "{log:?}"
    );
}

#[test]
fn addresses_default_to_loopback() {
    use hoi_groot2::parse_address;
    assert_eq!(
        parse_address("1667").unwrap(),
        ("127.0.0.1".to_string(), 1667)
    );
    assert_eq!(
        parse_address("0.0.0.0:1667").unwrap(),
        ("0.0.0.0".to_string(), 1667)
    );
    assert_eq!(
        parse_address("[::1]:1667").unwrap(),
        ("::1".to_string(), 1667)
    );
    assert!(parse_address("localhost:x").is_err());
    assert!(parse_address("65535").is_err());
}

#[test]
fn a_hot_reload_rotates_the_uuid_and_drops_the_hooks() {
    let set = format::load_text("loopback.xml", None, XML).unwrap();
    let mut tree = Tree::builder(Arc::new(Registry::with_builtins()))
        .entry("counter", Value::Int(0))
        .build(set)
        .unwrap();
    let mut server = Groot2Server::start("127.0.0.1:0", ServerOptions::default()).unwrap();
    server.attach(&mut tree).unwrap();
    let port = server.port();
    let first = server.uuid();
    let rt = rt();
    let mut req = rt.block_on(client(port));
    let ok = rt.block_on(ask(
        &mut req,
        vec![header(b'I', 1), hook_json(POUR, 0, "SKIPPED")],
    ));
    assert_eq!(ok.len(), 1);
    // The edit renames `pour`; the reload applies at the next tick.
    let edited = XML.replace(r#"name="pour""#, r#"name="serve""#);
    tree.replace(format::load_text("loopback.xml", None, &edited).unwrap())
        .unwrap();
    tree.tick(TickMode::Once).unwrap();
    let lines = server.publish(&mut tree);
    assert!(
        lines
            .iter()
            .any(|l| l.contains("reloaded: 1 hook(s) removed")),
        "{lines:?}"
    );
    assert_ne!(server.uuid(), first);
    let t = rt.block_on(ask(&mut req, vec![header(b'T', 2)]));
    assert_eq!(t[0][6..], server.uuid());
    let xml = String::from_utf8(t[1].clone()).unwrap();
    assert!(
        xml.contains(r#"<AlwaysSuccess name="serve" _uid="7"/>"#),
        "{xml}"
    );
    let dump = rt.block_on(ask(&mut req, vec![header(b'D', 3)]));
    assert_eq!(dump[1], b"[]");
}

#[test]
fn root_is_reserved_as_btcpp_rules() {
    // A main tree called ROOT, and a SubTree instance called ROOT.
    let xml = XML
        .replace(
            r#"main_tree_to_execute="MainTree""#,
            r#"main_tree_to_execute="ROOT""#,
        )
        .replace(
            r#"<BehaviorTree ID="MainTree">"#,
            r#"<BehaviorTree ID="ROOT">"#,
        );
    let mut tree = Tree::builder(Arc::new(Registry::with_builtins()))
        .entry("counter", Value::Int(0))
        .build(format::load_text("root.xml", None, &xml).unwrap())
        .unwrap();
    let mut server = Groot2Server::start("127.0.0.1:0", ServerOptions::default()).unwrap();
    server.attach(&mut tree).unwrap();
    let rt = rt();
    let mut req = rt.block_on(client(server.port()));
    let e = rt.block_on(ask(&mut req, vec![header(b'B', 1), b"ROOT;grasp".to_vec()]));
    assert_eq!(e[1], errors::OVERWRITE_ROOT.as_bytes());
    let ok = rt.block_on(ask(&mut req, vec![header(b'B', 2), b"ROOT".to_vec()]));
    let json: serde_json::Value = rmp_serde::from_slice(&ok[1]).unwrap();
    assert_eq!(json["ROOT"]["counter"], 0, "{json}");

    let named = XML.replace(r#"name="grasp""#, r#"name="ROOT""#);
    let mut tree = Tree::builder(Arc::new(Registry::with_builtins()))
        .entry("counter", Value::Int(0))
        .build(format::load_text("root.xml", None, &named).unwrap())
        .unwrap();
    let mut server = Groot2Server::start("127.0.0.1:0", ServerOptions::default()).unwrap();
    server.attach(&mut tree).unwrap();
    let mut req = rt.block_on(client(server.port()));
    let e = rt.block_on(ask(&mut req, vec![header(b'B', 3), b"ROOT".to_vec()]));
    assert_eq!(e[1], errors::RESERVED_ROOT.as_bytes());
}

/// `hoi_groot2::Groot2Client` (what `hoi-bt monitor` uses) against the server: the tree reads
/// back as `RemoteTree`, statuses and blackboards arrive, and when the server goes away and a
/// new one comes up on the same port the client picks it up, with a new UUID.
#[test]
fn the_client_reads_the_tree_and_survives_a_server_restart() {
    use hoi_groot2::{Groot2Client, RemoteTree};
    let first = run(ServerOptions::default());
    let port = first.port;
    let mut c = Groot2Client::new(&port.to_string(), Duration::from_secs(2)).unwrap();
    let tree = c.tree().unwrap();
    let mut remote = RemoteTree::parse(&tree.payload).unwrap();
    let names: Vec<&str> = remote.nodes.iter().map(|n| n.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "main",
            "count",
            "grasp",
            "grasp_seq",
            "aim",
            "close",
            "pour"
        ]
    );
    assert_eq!(remote.blackboards, ["MainTree", "grasp"]);
    wait_for("a tick", || first.ticks.load(Ordering::Acquire) > 2);
    let statuses = c.statuses().unwrap();
    assert_eq!(statuses.uuid, tree.uuid);
    remote.apply_statuses(&statuses.payload);
    assert_eq!(remote.unknown_uids, 0);
    assert!(
        remote.stats.iter().any(|s| s.last_status != Status::Idle),
        "{:?}",
        remote.stats
    );
    let bb = c.blackboards(&remote.blackboards).unwrap();
    let entries = remote.entries(&bb.payload);
    assert!(
        entries
            .iter()
            .any(|e| e.scope.is_empty() && e.key == "counter"),
        "{entries:?}"
    );
    drop(first);
    let mut c_fast = Groot2Client::new(&port.to_string(), Duration::from_millis(300)).unwrap();
    assert!(c_fast.statuses().is_err(), "nothing serves the port now");
    let second = run_at(&format!("127.0.0.1:{port}"), ServerOptions::default());
    let start = Instant::now();
    let again = loop {
        match c.statuses() {
            Ok(r) => break r,
            Err(e) if start.elapsed() < Duration::from_secs(10) => {
                let _ = e;
                std::thread::sleep(Duration::from_millis(100));
            }
            Err(e) => panic!("the client did not reconnect: {e}"),
        }
    };
    assert_ne!(again.uuid, tree.uuid, "a new server has a new tree UUID");
    drop(second);
}

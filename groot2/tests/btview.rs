//! btview 0.2.0 (PyPI) and a pyzmq client against the server, in a venv under the target
//! directory (`$CARGO_TARGET_DIR` or `target/`, made once and reused): `btview snapshot --ascii
//! --uid`, `btview info` and `btview blackboard --json` on trees/demo.xml ticked at 50 Hz, then
//! `tests/groot2_client.py` drives a breakpoint and a forced FAILURE. The tests skip, saying
//! why, only when PyPI cannot be reached to make the venv.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

use bt_engine::{Registry, SimClock, TickMode, Tree, TreeSet, Value, format};
use hoi_groot2::{Groot2Server, ServerOptions};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default()
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo().join("target"))
}

static VENV: Mutex<Option<Result<PathBuf, String>>> = Mutex::new(None);

fn pypi_reachable() -> bool {
    Command::new("python3")
        .args([
            "-c",
            "import urllib.request; urllib.request.urlopen('https://pypi.org/simple/btview/', timeout=15)",
        ])
        .status()
        .is_ok_and(|s| s.success())
}

/// The venv's `bin/`, made on first use; `Err(reason)` when PyPI cannot be reached.
fn venv() -> Result<PathBuf, String> {
    let mut guard = VENV.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(v) = guard.as_ref() {
        return v.clone();
    }
    let dir = target_dir().join("groot2-venv");
    let bin = dir.join("bin");
    let ready = bin.join("btview").exists()
        && Command::new(bin.join("python"))
            .args(["-c", "import zmq, msgpack, btview"])
            .status()
            .is_ok_and(|s| s.success());
    let result = if ready {
        Ok(bin)
    } else {
        let made = Command::new("python3")
            .args(["-m", "venv"])
            .arg(&dir)
            .status()
            .expect("python3 runs");
        assert!(made.success(), "python3 -m venv {} failed", dir.display());
        let out = Command::new(bin.join("pip"))
            .args(["install", "-q", "btview==0.2.0"])
            .output()
            .expect("pip runs");
        if out.status.success() {
            Ok(bin)
        } else if !pypi_reachable() {
            Err(format!(
                "PyPI cannot be reached: {}",
                String::from_utf8_lossy(&out.stderr)
                    .lines()
                    .last()
                    .unwrap_or("")
            ))
        } else {
            panic!(
                "pip install btview==0.2.0 failed with PyPI reachable:\n{}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
    };
    *guard = Some(result.clone());
    result
}

struct Served {
    port: u16,
    ticks: Arc<AtomicU64>,
    log: Arc<Mutex<Vec<String>>>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl Drop for Served {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Release);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Ticks `set` at 50 Hz on the wall clock (restarting when it finishes) and serves it.
fn serve(set: TreeSet, entries: &[(&str, Value)], hooks: bool) -> Served {
    let clock = Arc::new(SimClock::new());
    let mut builder = Tree::builder(Arc::new(Registry::with_builtins())).clock(clock.clone());
    for (k, v) in entries {
        builder = builder.entry(k, v.clone());
    }
    let mut tree = builder.build(set).expect("the tree builds");
    let options = ServerOptions {
        allow_result_hooks: hooks,
        ..ServerOptions::default()
    };
    let mut server = Groot2Server::start("127.0.0.1:0", options).expect("the server starts");
    server.attach(&mut tree).expect("the tree is served");
    let port = server.port();
    let ticks = Arc::new(AtomicU64::new(0));
    let log = Arc::new(Mutex::new(Vec::new()));
    let stop = Arc::new(AtomicBool::new(false));
    let (t, l, s) = (ticks.clone(), log.clone(), stop.clone());
    let thread = std::thread::spawn(move || {
        while !s.load(Ordering::Acquire) {
            tree.tick(TickMode::Once).expect("the tick succeeds");
            let lines = server.publish(&mut tree);
            l.lock().unwrap_or_else(|e| e.into_inner()).extend(lines);
            t.fetch_add(1, Ordering::AcqRel);
            clock.advance(Duration::from_millis(20));
            std::thread::sleep(Duration::from_millis(20));
        }
    });
    Served {
        port,
        ticks,
        log,
        stop,
        thread: Some(thread),
    }
}

fn run(bin: &Path, program: &str, args: &[&str]) -> String {
    let out = Command::new(bin.join(program))
        .args(args)
        .current_dir(repo())
        .output()
        .unwrap_or_else(|e| panic!("{program} runs: {e}"));
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "{program} {args:?} failed ({}):\n{stdout}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

macro_rules! venv_or_skip {
    () => {
        match venv() {
            Ok(bin) => bin,
            Err(reason) => {
                eprintln!("SKIPPED: {reason}");
                return;
            }
        }
    };
}

#[test]
fn btview_sees_every_node_and_the_blackboard() {
    let bin = venv_or_skip!();
    let set = format::load_file(&repo().join("trees/demo.xml")).expect("trees/demo.xml loads");
    let served = serve(set, &[("human_present", Value::Bool(true))], false);
    std::thread::sleep(Duration::from_millis(300));
    let port = served.port.to_string();
    let snapshot = run(
        &bin,
        "btview",
        &["snapshot", "--ascii", "--uid", "-p", &port],
    );
    // Every node appears once, with its uid (`#N`), its name (or type) and a status.
    let nodes = bt_engine::format::load_file(&repo().join("trees/demo.xml"))
        .map(|set| {
            Tree::builder(Arc::new(Registry::with_builtins()))
                .build(set)
                .expect("the tree builds")
                .nodes()
                .to_vec()
        })
        .expect("trees/demo.xml loads");
    let statuses = ["RUNNING", "SUCCESS", "FAILURE", "IDLE", "SKIPPED"];
    for node in &nodes {
        let uid = format!("#{} ", node.uid + 1);
        let line = snapshot
            .lines()
            .find(|l| l.contains(&uid) || l.trim_end().ends_with(uid.trim_end()))
            .unwrap_or_else(|| panic!("{} ({uid}) missing:\n{snapshot}", node.path));
        assert!(line.contains(&node.name), "{}: {line}", node.name);
        assert!(
            statuses.iter().any(|s| line.contains(s)),
            "no status: {line}"
        );
    }
    assert!(
        snapshot.contains(&format!("{} nodes", nodes.len())),
        "{snapshot}"
    );

    let info = run(&bin, "btview", &["info", "-p", &port]);
    assert!(info.to_lowercase().contains("node"), "{info}");

    let bb = run(
        &bin,
        "btview",
        &["blackboard", "--json", "-p", &port, "Main"],
    );
    let json: serde_json::Value =
        serde_json::from_str(bb.trim()).unwrap_or_else(|e| panic!("{e}: {bb}"));
    assert_eq!(json["Main"]["human_present"], true, "{json}");
    assert!(served.ticks.load(Ordering::Acquire) > 5);
}

const BARTENDER: &str = r#"<root BTCPP_format="4" main_tree_to_execute="Bartender">
  <BehaviorTree ID="Bartender">
    <Sequence name="cycle">
      <Script name="count" code="counter := counter + 1"/>
      <Fallback name="maybe_pour">
        <Sequence name="pour_branch">
          <ScriptCondition name="hold_detected" code="true"/>
          <Script name="pour" code="poured := poured + 1"/>
        </Sequence>
        <AlwaysSuccess name="idle"/>
      </Fallback>
    </Sequence>
  </BehaviorTree>
</root>"#;

fn bartender(hooks: bool) -> Served {
    let set = format::load_text("bartender.xml", None, BARTENDER).expect("the tree loads");
    serve(
        set,
        &[("counter", Value::Int(0)), ("poured", Value::Int(0))],
        hooks,
    )
}

fn client(bin: &Path, args: &[&str]) -> serde_json::Value {
    let script = repo().join("groot2/tests/groot2_client.py");
    let mut all = vec![script.to_str().unwrap_or_default()];
    all.extend_from_slice(args);
    let out = run(bin, "python", &all);
    serde_json::from_str(out.trim()).unwrap_or_else(|e| panic!("{e}: {out}"))
}

#[test]
fn pyzmq_drives_a_breakpoint() {
    let bin = venv_or_skip!();
    let served = bartender(false);
    std::thread::sleep(Duration::from_millis(200));
    let port = served.port.to_string();
    let report = client(&bin, &[&port, "breakpoint", "pour"]);
    assert_eq!(report["uid"], 6, "{report}");
    let held = &report["held"];
    assert_eq!(held[0], held[1], "{report}");
    let refused = client(&bin, &[&port, "refused", "hold_detected"]);
    assert!(
        refused["error"]
            .as_str()
            .unwrap_or("")
            .contains("--groot-hooks"),
        "{refused}"
    );
    // Hook changes reach the log at the tick after them (`publish`): wait for the refusal's.
    let deadline = std::time::Instant::now() + Duration::from_secs(10);
    let log = loop {
        let log = served.log.lock().unwrap_or_else(|e| e.into_inner()).clone();
        if log.iter().any(|l| l.contains("refused")) || std::time::Instant::now() > deadline {
            break log;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    assert!(
        log.iter()
            .any(|l| l.contains("breakpoint reached on uid 6")),
        "{log:?}"
    );
    assert!(log.iter().any(|l| l.contains("refused")), "{log:?}");
}

#[test]
fn pyzmq_forces_a_failure_when_hooks_are_allowed() {
    let bin = venv_or_skip!();
    let served = bartender(true);
    std::thread::sleep(Duration::from_millis(200));
    let port = served.port.to_string();
    let report = client(&bin, &[&port, "force", "hold_detected", "poured"]);
    let poured = &report["poured"];
    assert_eq!(poured[0], poured[1], "{report}");
    let log = served.log.lock().unwrap_or_else(|e| e.into_inner()).clone();
    assert!(log.iter().any(|l| l.contains("forced FAILURE")), "{log:?}");
}

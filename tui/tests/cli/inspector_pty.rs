//! End-to-end (issue 10's acceptance): the real binary's inspector over a copy of
//! `trees/pour.xml` and the simulated world, in a pseudo-terminal (portable-pty, the screen
//! read back through vt100). The tree appears; pause holds the tick counter, a step advances
//! it by exactly one, a breakpoint on the selected node stops the tree when that node is
//! ticked; a valid edit (saved by rename, as editors do) is applied while the arm keeps moving
//! and its running skill is kept; an invalid edit shows its `file:line:col` diagnostic while
//! the ticks go on, and fixing it clears it; `q` exits 0. Also at 80×24 (tabs).
//!
//! Every wait polls the screen with a generous limit (a loaded CI machine may be slow); nothing
//! is asserted about speed. Perception is the default (the shipped model) and the seed fixed.
//!
//! A toy tree (no world) checks the rest in the same terminal: `NO_COLOR` draws no colour, `?`
//! lists the keys, `/` searches by name, and the log file gets the engine's events.

use std::io::{Read, Write};
use std::num::NonZeroU16;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use portable_pty::{Child, CommandBuilder, MasterPty, PtySize, native_pty_system};

use super::util::{BIN, root, save, toy_tree};

/// How long any one step may take before the test gives up (a loaded machine, a debug build).
const STEP_LIMIT: Duration = Duration::from_secs(90);

/// The binary running in a pseudo-terminal, its output parsed into a screen.
struct Pty {
    screen: Arc<Mutex<vt100::Parser>>,
    writer: Box<dyn Write + Send>,
    child: Box<dyn Child + Send + Sync>,
    _master: Box<dyn MasterPty + Send>,
    reader: Option<std::thread::JoinHandle<()>>,
}

impl Pty {
    /// Starts `hoi-bt ARGS…` in a `cols × rows` terminal, in the workspace root.
    fn spawn(args: &[&str], cols: u16, rows: u16, env: &[(&str, &str)]) -> Pty {
        let pair = native_pty_system()
            .openpty(PtySize {
                rows,
                cols,
                pixel_width: 0,
                pixel_height: 0,
            })
            .unwrap();
        let mut cmd = CommandBuilder::new(BIN);
        cmd.args(args);
        cmd.cwd(root());
        cmd.env("TERM", "xterm-256color");
        for (k, v) in env {
            cmd.env(k, v);
        }
        let child = pair.slave.spawn_command(cmd).unwrap();
        // Only the child holds the terminal's slave side: the reader sees the end when it exits.
        drop(pair.slave);
        let parser = vt100::Parser::new(
            NonZeroU16::new(rows).unwrap(),
            NonZeroU16::new(cols).unwrap(),
            0,
        );
        let screen = Arc::new(Mutex::new(parser));
        let mut out = pair.master.try_clone_reader().unwrap();
        let feed = screen.clone();
        let reader = std::thread::spawn(move || {
            let mut buf = [0u8; 8192];
            loop {
                match out.read(&mut buf) {
                    Ok(0) | Err(_) => break,
                    Ok(n) => feed.lock().unwrap().process(&buf[..n]),
                }
            }
        });
        let writer = pair.master.take_writer().unwrap();
        Pty {
            screen,
            writer,
            child,
            _master: pair.master,
            reader: Some(reader),
        }
    }

    /// The screen as text, one line per row.
    fn screen(&self) -> String {
        self.screen.lock().unwrap().screen().contents()
    }

    /// Types `keys`.
    fn keys(&mut self, keys: &str) {
        self.writer.write_all(keys.as_bytes()).unwrap();
        self.writer.flush().unwrap();
    }

    /// Polls the screen until `done` holds; panics with the screen after [`STEP_LIMIT`].
    fn wait(&self, what: &str, done: impl Fn(&str) -> bool) -> String {
        let start = Instant::now();
        loop {
            let s = self.screen();
            if done(&s) {
                return s;
            }
            assert!(
                start.elapsed() < STEP_LIMIT,
                "timed out waiting for {what}; the screen:\n{s}"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// Several screens over `span`, to check that something holds still.
    fn screens_over(&self, span: Duration) -> Vec<String> {
        let start = Instant::now();
        let mut out = vec![self.screen()];
        while start.elapsed() < span {
            std::thread::sleep(Duration::from_millis(100));
            out.push(self.screen());
        }
        out
    }

    /// Waits for the program to exit; its exit code.
    fn exit_code(&mut self) -> u32 {
        let start = Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                return status.exit_code();
            }
            assert!(
                start.elapsed() < STEP_LIMIT,
                "the inspector did not exit; the screen:\n{}",
                self.screen()
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

impl Drop for Pty {
    fn drop(&mut self) {
        if let Ok(None) = self.child.try_wait() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
        if let Some(r) = self.reader.take() {
            let _ = r.join();
        }
    }
}

/// The tick number in the header (`tick 123`).
fn header_tick(screen: &str) -> Option<u64> {
    let line = screen.lines().next()?;
    let at = line.find(" tick ")? + 6;
    line[at..]
        .split(|c: char| !c.is_ascii_digit())
        .next()?
        .parse()
        .ok()
}

/// The robot panel's TCP position (`TCP     x 0.452 y -0.081 z 0.312`), as shown.
fn tcp(screen: &str) -> Option<String> {
    screen.lines().find_map(|l| {
        let at = l.find("TCP ")?;
        let rest = l[at + 4..].trim_start();
        let end = rest.find(" z ")? + 3;
        let tail = &rest[end..];
        let z_end = tail
            .find(|c: char| c.is_whitespace() || c == '│')
            .unwrap_or(tail.len());
        Some(rest[..end + z_end].to_string())
    })
}

/// The footer's message line, e.g. `breakpoint before Pour/…`.
fn footer(screen: &str) -> &str {
    screen.lines().last().unwrap_or("")
}

/// The DmpSkill rows running on screen (their names): the tree panel's rows whose status
/// symbol is `▶` (RUNNING).
fn running_skills(screen: &str) -> Vec<String> {
    screen
        .lines()
        .filter_map(|l| {
            let cell = l.split('│').nth(1)?;
            let words: Vec<&str> = cell.split_whitespace().collect();
            let at = words.iter().position(|w| *w == "DmpSkill")?;
            // The first word is the status symbol, after a breakpoint mark when one is set.
            let status = words.first()?.trim_start_matches('●');
            (status == "▶")
                .then(|| words.get(at + 1).map(|s| s.to_string()))
                .flatten()
        })
        .collect()
}

fn pour_args<'a>(tree: &'a str, log: &'a str, speed: &'a str) -> Vec<&'a str> {
    vec![
        "run",
        tree,
        "--seed",
        "7",
        "--particles",
        "30",
        "--speed",
        speed,
        "--log",
        log,
        // Serve on after the drink and never hit the scenario's time limit, so the ticks go
        // on for the whole test however slow the machine is.
        "--bb",
        "serve_forever=true",
        "--seconds",
        "100000",
    ]
}

/// Copies `trees/pour.xml` and the files it includes (paths relative to it) into `dir`.
fn copy_pour_tree(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(root().join("trees/pour.xml")).unwrap();
    for include in text.split("<include path=\"").skip(1) {
        let name = include.split('"').next().unwrap();
        std::fs::copy(root().join("trees").join(name), dir.join(name)).unwrap();
    }
    let file = dir.join("pour.xml");
    std::fs::write(&file, text).unwrap();
    file
}

#[test]
fn pour_in_a_pty_pauses_steps_breaks_reloads_while_the_arm_moves_and_quits_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let file = copy_pour_tree(dir.path());
    let original = std::fs::read_to_string(&file).unwrap();
    let log = dir.path().join("inspector.log");
    let (tree_arg, log_arg) = (file.display().to_string(), log.display().to_string());
    let mut pty = Pty::spawn(&pour_args(&tree_arg, &log_arg, "2"), 120, 40, &[]);

    // The tree appears, following the running path (the serve loop below the setup that ran
    // once), with the world's robot panel.
    let first = pty.wait("the tree", |s| {
        s.contains("Tree · following")
            && s.contains("▶   ▾ ? Fallback serve")
            && s.contains("root RUNNING")
            && tcp(s).is_some()
    });
    assert!(first.contains("pour.xml"), "{first}");

    // Pause: the tick counter holds still.
    pty.keys(" ");
    pty.wait("PAUSED", |s| s.contains(" PAUSED "));
    let held = pty.screens_over(Duration::from_millis(600));
    let t0 = header_tick(held.last().unwrap()).unwrap();
    // The first screen may still show the tick in flight when the pause arrived.
    for s in &held[1..] {
        assert_eq!(header_tick(s), Some(t0), "paused means no ticks:\n{s}");
    }
    // A step is exactly one tick.
    pty.keys("s");
    pty.wait("one step", |s| header_tick(s) == Some(t0 + 1));
    for s in pty.screens_over(Duration::from_millis(600)) {
        assert_eq!(header_tick(&s), Some(t0 + 1), "a step is one tick:\n{s}");
    }

    // A breakpoint on the selected node (the inspector follows the deepest running node),
    // then resume: the tree stops before that node's next tick.
    pty.keys("b");
    let set = pty.wait("the breakpoint set", |s| {
        footer(s).contains("breakpoint before ")
    });
    let path = footer(&set)
        .split("breakpoint before ")
        .nth(1)
        .unwrap()
        .trim()
        .to_string();
    pty.keys(" ");
    let at_break = pty.wait("the breakpoint", |s| s.contains(" BREAK before "));
    let shown = at_break.lines().next().unwrap();
    let leaf = path.rsplit('/').next().unwrap();
    assert!(shown.contains(leaf), "BREAK names {leaf}:\n{at_break}");
    // The header shows the last tick completed: the breakpoint stopped the next one.
    let t_break = header_tick(&at_break).unwrap();
    assert!(t_break > t0, "{at_break}");
    for s in pty.screens_over(Duration::from_millis(400)) {
        assert!(
            s.contains(" BREAK before "),
            "the tree waits at the breakpoint:\n{s}"
        );
        assert_eq!(header_tick(&s), Some(t_break));
    }
    // Clear the breakpoints and continue: the ticks go on.
    pty.keys("B");
    pty.keys("c");
    pty.wait("ticks after the breakpoint", |s| {
        !s.contains(" BREAK before ") && header_tick(s).is_some_and(|t| t > t_break + 2)
    });

    // Wait until the arm moves (a skill runs and the TCP changes), then edit a subtree that
    // is not running: the edit is applied and the arm keeps moving.
    let moving = pty.wait("a running skill", |s| !running_skills(s).is_empty());
    let tcp_before = tcp(&moving).unwrap();
    pty.wait("the arm moving", |s| {
        tcp(s).is_some_and(|t| t != tcp_before)
    });
    let edited = original.replace(
        r#"<AlwaysSuccess name="try_again"/>"#,
        r#"<AlwaysSuccess name="try_again_edited"/>"#,
    );
    assert_ne!(edited, original, "the edit must change the file");
    save(&file, &edited);
    // The header keeps the last reload (the events view scrolls by fast at speed).
    let reloaded = pty.wait("the reload applied", |s| {
        s.lines()
            .next()
            .is_some_and(|h| h.contains(" reloaded at tick "))
    });
    let tcp_at_reload = tcp(&reloaded).unwrap();
    pty.wait("the arm still moving after the reload", |s| {
        tcp(s).is_some_and(|t| t != tcp_at_reload)
    });
    let logged = std::fs::read_to_string(&log).unwrap();
    let reload_ok = logged
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .find(|e| e["event"] == "reload" && e["ok"] == true);
    assert!(
        reload_ok.is_some(),
        "no ok reload event in the log:\n{logged}"
    );
    let kept = logged
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .find(|e| e["event"] == "reload_nodes")
        .unwrap_or_else(|| panic!("no reload_nodes event in the log:\n{logged}"));
    let halted = kept["halted"].as_array().unwrap();
    assert!(
        halted.is_empty(),
        "an edit outside the running branch halts nothing: {kept}"
    );

    // An invalid edit: the diagnostic, with its file:line:col, stays while the ticks go on.
    let broken = edited.replace(
        r#"<AlwaysSuccess name="try_again_edited"/>"#,
        r#"<AlwaysSucces name="try_again_edited"/>"#,
    );
    save(&file, &broken);
    let bad = pty.wait("the diagnostic", |s| s.contains("the old tree runs on"));
    assert!(
        bad.lines()
            .next()
            .unwrap()
            .contains(" reload rejected at tick "),
        "{bad}"
    );
    let line_no = broken
        .lines()
        .position(|l| l.contains("AlwaysSucces name"))
        .unwrap()
        + 1;
    let location = format!("pour.xml:{line_no}:");
    assert!(
        bad.contains(&location),
        "expected {location} on screen:\n{bad}"
    );
    let t_bad = header_tick(&bad).unwrap();
    pty.wait("ticks after the invalid edit", |s| {
        s.contains("the old tree runs on") && header_tick(s).is_some_and(|t| t > t_bad + 5)
    });
    // Fixing it clears the diagnostic.
    save(&file, &edited);
    pty.wait("the diagnostic cleared", |s| {
        !s.contains("the old tree runs on")
            && s.lines()
                .next()
                .is_some_and(|h| h.contains(" reloaded at tick "))
    });

    pty.keys("q");
    assert_eq!(pty.exit_code(), 0, "q exits 0");
}

#[test]
fn pour_at_80x24_shows_the_tree_beside_tabs_and_quits_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let file = copy_pour_tree(dir.path());
    let log = dir.path().join("inspector.log");
    let (tree_arg, log_arg) = (file.display().to_string(), log.display().to_string());
    let mut pty = Pty::spawn(&pour_args(&tree_arg, &log_arg, "1"), 80, 24, &[]);
    let s = pty.wait("the tree and the tabs", |s| {
        s.contains("KeepRunningUntilFailure") && s.contains("1 BB") && s.contains("3 Robot")
    });
    let t = header_tick(&s).unwrap();
    pty.keys("3");
    pty.wait("the robot tab", |s| tcp(s).is_some());
    pty.wait("ticks", |s| header_tick(s).is_some_and(|x| x > t + 2));
    pty.keys("q");
    assert_eq!(pty.exit_code(), 0, "q exits 0");
}

#[test]
fn toy_tree_breakpoint_edits_and_the_log_file() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("tree.xml");
    std::fs::write(&file, toy_tree()).unwrap();
    let log = dir.path().join("inspector.log");
    let (tree_arg, log_arg) = (file.display().to_string(), log.display().to_string());
    let mut pty = Pty::spawn(&["run", &tree_arg, "--log", &log_arg], 100, 30, &[]);
    pty.wait("the tree", |s| {
        s.contains("ReactiveSequence root") && s.contains("TestAction") && s.contains("RUNNING")
    });
    // A breakpoint on the followed node (the running action).
    pty.keys("b");
    let at_break = pty.wait("the breakpoint", |s| s.contains(" BREAK before "));
    assert!(at_break.contains("TestAction"), "{at_break}");
    let t_break = header_tick(&at_break).unwrap();
    pty.keys("B");
    pty.keys("c");
    pty.wait("ticks after the breakpoint", |s| {
        !s.contains(" BREAK before ") && header_tick(s).is_some_and(|t| t > t_break + 2)
    });
    // An invalid edit, then a valid one that shows the new node.
    let bad = toy_tree().replace(
        r#"AlwaysSuccess name="check""#,
        r#"AlwaysSucces name="check""#,
    );
    save(&file, &bad);
    let shown = pty.wait("the diagnostic", |s| s.contains("the old tree runs on"));
    assert!(shown.contains("AlwaysSucces"), "{shown}");
    assert!(shown.contains("tree.xml:4:"), "{shown}");
    let good = toy_tree().replace(r#"name="check""#, r#"name="check_two""#);
    save(&file, &good);
    pty.wait("the valid edit", |s| {
        s.contains("check_two") && !s.contains("the old tree runs on")
    });
    pty.keys("q");
    assert_eq!(pty.exit_code(), 0, "q exits 0");
    let logged = std::fs::read_to_string(&log).unwrap();
    assert!(logged.contains("\"reload\""), "{logged}");
    assert!(logged.contains("breakpoint set on"), "{logged}");
}

#[test]
fn toy_tree_no_color_help_and_search() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("tree.xml");
    std::fs::write(&file, toy_tree()).unwrap();
    let log = dir.path().join("inspector.log");
    let (tree_arg, log_arg) = (file.display().to_string(), log.display().to_string());
    let mut pty = Pty::spawn(
        &["run", &tree_arg, "--log", &log_arg],
        100,
        30,
        &[("NO_COLOR", "1")],
    );
    pty.wait("the tree", |s| {
        s.contains("TestAction") && s.contains("RUNNING")
    });
    {
        let parser = pty.screen.lock().unwrap();
        let screen = parser.screen();
        let (rows, cols) = screen.size();
        let (rows, cols) = (rows.get(), cols.get());
        for r in 0..rows {
            for c in 0..cols {
                let cell = screen.cell(r, c).unwrap();
                assert!(
                    cell.fgcolor() == vt100::Color::Default
                        && cell.bgcolor() == vt100::Color::Default,
                    "NO_COLOR=1 but ({r}, {c}) `{}` has a colour",
                    cell.contents()
                );
            }
        }
    }
    // `?` lists the keys.
    pty.keys("?");
    let help = pty.wait("the keys", |s| s.contains("keys (? to close)"));
    for k in ["pause / resume", "breakpoint", "search by name", "quit"] {
        assert!(help.contains(k), "{k}:\n{help}");
    }
    pty.keys("?");
    // Search by name.
    pty.keys("/check\r");
    pty.wait("the search result", |s| s.contains("found `check`"));
    pty.keys("q");
    assert_eq!(pty.exit_code(), 0, "q exits 0");
}

/// `hoi-bt monitor` in a terminal over a served run (issue 21's client): the remote tree
/// appears with its statuses, the header says connected; when the run goes away it says so
/// and keeps the last view; `q` exits 0.
#[cfg(feature = "groot2")]
#[test]
fn monitor_in_a_pty_follows_a_served_run_and_its_end() {
    use std::io::BufReader;
    use std::process::{Command, Stdio};
    let mut run = Command::new(BIN)
        .current_dir(root())
        .args(["run", "trees/pour.xml", "--headless", "--speed", "1"])
        .args(["--particles", "20", "--seconds", "120"])
        .args(["--groot", "127.0.0.1:0"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stderr = BufReader::new(run.stderr.take().unwrap());
    let port = super::util::groot_port(&mut stderr);
    let mut pty = Pty::spawn(&["monitor", &port.to_string()], 120, 40, &[]);
    pty.wait("the remote tree, running", |s| {
        s.contains("MONITOR ● connected") && s.contains("? Fallback serve")
    });
    pty.wait("status changes in the events", |s| {
        s.contains("IDLE → RUNNING")
    });
    let _ = run.kill();
    let _ = run.wait();
    pty.wait("the lost publisher", |s| s.contains("not connected"));
    assert!(
        pty.screen().contains("Fallback serve"),
        "the last view stays"
    );
    pty.keys("q");
    assert_eq!(pty.exit_code(), 0);
}

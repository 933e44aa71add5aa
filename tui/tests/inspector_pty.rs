//! End-to-end: the real binary's inspector in a pseudo-terminal (tmux). The tree appears,
//! pause, step and breakpoints work, an invalid edit shows its diagnostic while ticks go on,
//! a valid edit is applied, and `q` exits 0. Skipped (with a note) where tmux is not installed.

#![allow(clippy::unwrap_used)] // helpers outside #[test] fns; clippy.toml allows it in those only

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

const TREE: &str = r#"<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <ReactiveSequence name="root">
      <AlwaysSuccess name="check"/>
      <Sequence name="job">
        <TestAction id="work" running="-1"/>
      </Sequence>
    </ReactiveSequence>
  </BehaviorTree>
</root>
"#;

struct Tmux {
    socket: String,
}

impl Tmux {
    fn cmd(&self, args: &[&str]) -> std::process::Output {
        Command::new("tmux")
            .arg("-L")
            .arg(&self.socket)
            .args(args)
            .output()
            .unwrap()
    }

    fn screen(&self) -> String {
        String::from_utf8_lossy(&self.cmd(&["capture-pane", "-p", "-t", "inspector"]).stdout)
            .into_owned()
    }

    fn keys(&self, keys: &str) {
        self.cmd(&["send-keys", "-t", "inspector", keys]);
    }

    /// Waits (a generous limit, never asserting on speed) until the screen satisfies `done`.
    fn wait_screen(&self, what: &str, done: impl Fn(&str) -> bool) -> String {
        let start = Instant::now();
        loop {
            let s = self.screen();
            if done(&s) {
                return s;
            }
            assert!(
                start.elapsed() < Duration::from_secs(60),
                "timed out waiting for {what}; the screen:\n{s}"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

impl Drop for Tmux {
    fn drop(&mut self) {
        let _ = self.cmd(&["kill-server"]);
    }
}

/// The tick number in the header (`tick 123`).
fn header_tick(screen: &str) -> Option<u64> {
    let line = screen.lines().next()?;
    let at = line.find("tick ")? + 5;
    line[at..]
        .split(|c: char| !c.is_ascii_digit())
        .next()?
        .parse()
        .ok()
}

/// Saves like an editor does: a new file renamed over the old one.
fn save(path: &Path, text: &str) {
    let tmp = path.with_extension("xml.swp");
    std::fs::write(&tmp, text).unwrap();
    std::fs::rename(&tmp, path).unwrap();
}

fn wait_file(path: &Path) -> String {
    let start = Instant::now();
    loop {
        if let Ok(s) = std::fs::read_to_string(path) {
            if s.contains('\n') {
                return s;
            }
        }
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "the inspector did not exit"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn inspector_shows_the_tree_pauses_steps_breaks_reloads_and_quits_cleanly() {
    if Command::new("tmux").arg("-V").output().is_err() {
        eprintln!("note: tmux is not installed; the pseudo-terminal test is skipped");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("tree.xml");
    std::fs::write(&file, TREE).unwrap();
    let exit = dir.path().join("exit");
    let log = dir.path().join("inspector.log");
    let shell = format!(
        "{} run {} --log {}; echo EXIT=$? > {}",
        env!("CARGO_BIN_EXE_hoi-bt"),
        file.display(),
        log.display(),
        exit.display()
    );
    let tmux = Tmux {
        socket: format!("hoi-bt-test-{}", std::process::id()),
    };
    let out = tmux.cmd(&[
        "new-session",
        "-d",
        "-s",
        "inspector",
        "-x",
        "100",
        "-y",
        "30",
        &shell,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    tmux.wait_screen("the tree", |s| {
        s.contains("ReactiveSequence root") && s.contains("TestAction") && s.contains("RUNNING")
    });
    tmux.keys("Space");
    let paused = tmux.wait_screen("PAUSED", |s| s.contains("PAUSED"));
    // Paused: the tick number holds still.
    std::thread::sleep(Duration::from_millis(300));
    let t0 = header_tick(&tmux.screen()).unwrap();
    assert!(header_tick(&paused).is_some());
    std::thread::sleep(Duration::from_millis(300));
    assert_eq!(
        header_tick(&tmux.screen()),
        Some(t0),
        "paused means no ticks"
    );
    tmux.keys("s");
    tmux.wait_screen("one step", |s| header_tick(s) == Some(t0 + 1));
    std::thread::sleep(Duration::from_millis(300));
    assert_eq!(
        header_tick(&tmux.screen()),
        Some(t0 + 1),
        "a step is one tick"
    );

    // A breakpoint on the selected node (the inspector follows the running action).
    tmux.keys("b");
    tmux.keys("Space");
    let at_break = tmux.wait_screen("the breakpoint", |s| s.contains("BREAK before"));
    assert!(at_break.contains("TestAction"), "{at_break}");
    let t_break = header_tick(&at_break).unwrap();
    std::thread::sleep(Duration::from_millis(300));
    assert!(
        tmux.screen().contains("BREAK before"),
        "the tree waits at the breakpoint"
    );
    // Clear the breakpoints, continue, and the ticks go on.
    tmux.keys("B");
    tmux.keys("c");
    tmux.wait_screen("ticks after the breakpoint", |s| {
        !s.contains("BREAK before") && header_tick(s).is_some_and(|t| t > t_break + 2)
    });

    // An invalid edit: its diagnostic stays on screen while the ticks continue.
    let bad = TREE.replace(
        "AlwaysSuccess name=\"check\"",
        "AlwaysSucces name=\"check\"",
    );
    save(&file, &bad);
    let shown = tmux.wait_screen("the diagnostic", |s| s.contains("reload rejected"));
    assert!(shown.contains("AlwaysSucces"), "{shown}");
    let t_bad = header_tick(&shown).unwrap();
    tmux.wait_screen("ticks after the invalid edit", |s| {
        s.contains("reload rejected") && header_tick(s).is_some_and(|t| t > t_bad + 2)
    });
    // A valid edit replaces the diagnostic and shows the new node.
    let good = TREE.replace(
        "AlwaysSuccess name=\"check\"",
        "AlwaysSuccess name=\"check_two\"",
    );
    save(&file, &good);
    tmux.wait_screen("the valid edit", |s| {
        s.contains("check_two") && !s.contains("reload rejected")
    });

    tmux.keys("q");
    let status = wait_file(&exit);
    assert_eq!(status.trim(), "EXIT=0");
    // The log file got the engine's log and reload events meanwhile.
    let logged = std::fs::read_to_string(&log).unwrap();
    assert!(logged.contains("\"reload\""), "{logged}");
    assert!(logged.contains("breakpoint set on"), "{logged}");
}

/// SGR parameters that set a foreground or background colour (not the defaults 39/49).
fn colour_codes(screen_with_escapes: &str) -> Vec<String> {
    let mut found = Vec::new();
    for part in screen_with_escapes.split("\x1b[").skip(1) {
        let Some(end) = part.find(|c: char| c.is_ascii_alphabetic()) else {
            continue;
        };
        if !part[end..].starts_with('m') {
            continue;
        }
        let params: Vec<u32> = part[..end]
            .split(';')
            .filter_map(|p| p.parse().ok())
            .collect();
        if params
            .iter()
            .any(|p| matches!(p, 30..=38 | 40..=48 | 90..=97 | 100..=107))
        {
            found.push(part[..end].to_string());
        }
    }
    found
}

#[test]
fn no_color_help_and_search_in_the_real_terminal() {
    if Command::new("tmux").arg("-V").output().is_err() {
        eprintln!("note: tmux is not installed; the pseudo-terminal test is skipped");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("tree.xml");
    std::fs::write(&file, TREE).unwrap();
    let exit = dir.path().join("exit");
    let log = dir.path().join("inspector.log");
    let shell = format!(
        "NO_COLOR=1 {} run {} --log {}; echo EXIT=$? > {}",
        env!("CARGO_BIN_EXE_hoi-bt"),
        file.display(),
        log.display(),
        exit.display()
    );
    let tmux = Tmux {
        socket: format!("hoi-bt-test-nc-{}", std::process::id()),
    };
    let out = tmux.cmd(&[
        "new-session",
        "-d",
        "-s",
        "inspector",
        "-x",
        "100",
        "-y",
        "30",
        &shell,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    tmux.wait_screen("the tree", |s| {
        s.contains("TestAction") && s.contains("RUNNING")
    });
    let escaped = String::from_utf8_lossy(
        &tmux
            .cmd(&["capture-pane", "-e", "-p", "-t", "inspector"])
            .stdout,
    )
    .into_owned();
    assert!(
        colour_codes(&escaped).is_empty(),
        "NO_COLOR=1 but colours were drawn: {:?}",
        colour_codes(&escaped)
    );
    // `?` lists the keys.
    tmux.keys("?");
    let help = tmux.wait_screen("the keys", |s| s.contains("keys (? to close)"));
    for k in ["pause / resume", "breakpoint", "search by name", "quit"] {
        assert!(help.contains(k), "{k}:\n{help}");
    }
    tmux.keys("?");
    // Search by name.
    tmux.keys("/");
    tmux.keys("check");
    tmux.keys("Enter");
    tmux.wait_screen("the search result", |s| s.contains("found `check`"));
    tmux.keys("q");
    assert_eq!(wait_file(&exit).trim(), "EXIT=0");
}

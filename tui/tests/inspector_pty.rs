//! End-to-end: the real binary's inspector in a pseudo-terminal (tmux). The tree appears,
//! pause and step work, and `q` exits 0. Skipped (with a note) where tmux is not installed.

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
fn inspector_shows_the_tree_pauses_steps_and_quits_cleanly() {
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
    tmux.keys("q");
    let status = wait_file(&exit);
    assert_eq!(status.trim(), "EXIT=0");
}

//! Helpers and fixtures shared by the test modules.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_hoi-bt");

/// The workspace root (the default `trees/`, `skills/` and `scenarios/` are found from there).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A fixture under `tui/tests/data/`.
pub fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// The text of a fixture under `tui/tests/data/`.
pub fn data_text(name: &str) -> String {
    std::fs::read_to_string(data(name)).unwrap()
}

/// Runs `hoi-bt ARGS…` in the `tui/` directory and waits for it.
pub fn hoi_bt(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the hoi-bt binary runs")
}

/// A fresh scratch directory per test: `target/tmp/GROUP/TEST`.
pub fn scratch(group: &str, test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(group)
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Saves like an editor does: a new file renamed over the old one.
pub fn save(path: &Path, text: &str) {
    let tmp = path.with_extension("xml.swp");
    std::fs::write(&tmp, text).unwrap();
    std::fs::rename(&tmp, path).unwrap();
}

/// The toy tree of built-in nodes (no world) that the reload and inspector tests edit: one
/// action running for ever under a reactive guard, `<AlwaysSuccess name="check"/>`.
pub fn toy_tree() -> String {
    data_text("toy_reactive.xml")
}

/// The port a `hoi-bt run --groot 127.0.0.1:0` child serves on, read from its stderr's
/// `Groot2 monitor on 127.0.0.1:PORT` line (port 0 picks a free pair).
pub fn groot_port(stderr: &mut impl std::io::BufRead) -> u16 {
    let mut seen = String::new();
    for _ in 0..20 {
        let mut line = String::new();
        if stderr.read_line(&mut line).unwrap() == 0 {
            break;
        }
        if let Some(port) = line
            .split("Groot2 monitor on 127.0.0.1:")
            .nth(1)
            .and_then(|rest| rest.split(|c: char| !c.is_ascii_digit()).next())
            .and_then(|p| p.parse::<u16>().ok())
        {
            return port;
        }
        seen.push_str(&line);
    }
    panic!("no Groot2 line on stderr: {seen}");
}

/// The `bin/` of the Python venv under the target directory (`groot2-venv`) with PyPI's
/// `btview==0.2.0` and `behaviortreepy==0.1.4` (and so pyzmq and msgpack), made on first use;
/// `Err` (the test then skips, saying why) only when PyPI cannot be reached.
pub fn venv_bin() -> Result<PathBuf, String> {
    // One installer at a time: tests of this binary run in parallel.
    static LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());
    let _one = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target"))
        .join("groot2-venv");
    let bin = dir.join("bin");
    let ready = Command::new(bin.join("python"))
        .args(["-c", "import zmq, msgpack, btview, behaviortreepy"])
        .status()
        .is_ok_and(|s| s.success());
    if ready {
        return Ok(bin);
    }
    let made = Command::new("python3")
        .args(["-m", "venv"])
        .arg(&dir)
        .status()
        .unwrap();
    assert!(made.success(), "python3 -m venv failed");
    let out = Command::new(bin.join("pip"))
        .args(["install", "-q", "btview==0.2.0", "behaviortreepy==0.1.4"])
        .output()
        .unwrap();
    if out.status.success() {
        return Ok(bin);
    }
    let reachable = Command::new("python3")
        .args([
            "-c",
            "import urllib.request; urllib.request.urlopen('https://pypi.org/simple/btview/', timeout=15)",
        ])
        .status()
        .is_ok_and(|s| s.success());
    assert!(
        !reachable,
        "pip install btview==0.2.0 behaviortreepy==0.1.4 failed with PyPI reachable:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    Err("PyPI cannot be reached".to_string())
}

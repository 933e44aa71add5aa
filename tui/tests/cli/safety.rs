//! A run stays safe whatever happens to the process (issue 23): SIGINT and SIGTERM halt the
//! tree, hold the robot and flush the trace and summary before exiting 130/143; numeric flags
//! that would overflow are errors (exit 2), not panics; a lost trace stops the run (exit 2)
//! unless `--trace-best-effort`; an unwritable `--summary-json` is found before the run.

use std::io::BufRead;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

use crate::util::{BIN, root, scratch};

/// The trace's events so far (complete lines only).
fn events(trace: &Path) -> Vec<Value> {
    let Ok(f) = std::fs::File::open(trace) else {
        return Vec::new();
    };
    std::io::BufReader::new(f)
        .lines()
        .map_while(Result::ok)
        .filter_map(|l| serde_json::from_str(&l).ok())
        .collect()
}

/// Runs `trees/pour.xml` paced, sends `signal` once `grab_bottle` is moving, and checks the
/// safe stop: exit `code`, the hold on stderr and in the trace, the summary and its JSON.
fn stop_mid_motion(signal: &str, name: &str, code: i32) {
    let dir = scratch("safety", name);
    let trace = dir.join("trace.jsonl");
    let summary = dir.join("summary.json");
    let mut child = Command::new(BIN)
        .current_dir(root())
        .args(["run", "trees/pour.xml", "--headless", "--speed", "2"])
        .args(["--particles", "20", "--seed", "1"])
        .arg("--trace")
        .arg(&trace)
        .arg("--summary-json")
        .arg(&summary)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    let moving = |e: &Value| {
        e["event"] == "status" && e["name"] == "grab_bottle" && e["status"] == "RUNNING"
    };
    while !events(&trace).iter().any(moving) {
        assert!(
            started.elapsed() < Duration::from_secs(180),
            "grab_bottle never started"
        );
        assert!(child.try_wait().unwrap().is_none(), "the run ended early");
        std::thread::sleep(Duration::from_millis(50));
    }
    // Into the motion: a few ticks later the arm is moving.
    std::thread::sleep(Duration::from_millis(300));
    let killed = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let out = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "{stdout}\n{stderr}");
    assert!(
        stderr.contains(&format!("robot brought to a safe hold: {name}")),
        "{stderr}"
    );
    assert!(
        stdout.contains(&format!("was stopped by {name}")),
        "the summary is printed: {stdout}"
    );
    let json: Value = serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert_eq!(json["exit_code"], code);
    let all = events(&trace);
    assert!(
        all.iter().any(|e| e["event"] == "log"
            && e["message"] == format!("robot brought to a safe hold: {name}")),
        "the hold is in the trace"
    );
    // The trace is flushed to its last line, and the arm ends held, nearly still.
    let last_robot = all.iter().rev().find(|e| e["event"] == "robot").unwrap();
    assert_eq!(last_robot["safety"], "hold", "{last_robot}");
    assert!(
        last_robot["tcp_speed"].as_f64().unwrap() < 0.02,
        "decelerated: {last_robot}"
    );
    assert!(
        last_robot["grasped"].is_null() || last_robot["grasped"].is_string(),
        "{last_robot}"
    );
}

#[test]
fn sigint_mid_motion_holds_the_robot_flushes_and_exits_130() {
    stop_mid_motion("-INT", "SIGINT", 130);
}

#[test]
fn sigterm_mid_motion_holds_the_robot_flushes_and_exits_143() {
    stop_mid_motion("-TERM", "SIGTERM", 143);
}

fn run(args: &[&str]) -> std::process::Output {
    Command::new(BIN)
        .current_dir(root())
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn overflowing_durations_are_errors_not_panics() {
    let cases: [&[&str]; 8] = [
        &["--seconds", "1e20"],
        &["--seconds", "inf"],
        &["--tick-ms", "1e300"],
        &["--tick-ms", "0"],
        &["--oracle-latency", "1e300"],
        &["--model-latency", "1e300"],
        &["--perception-hz", "0"],
        &["--scene-hz=-1"],
    ];
    for args in cases {
        let out = run(&[&["run", "trees/demo.xml", "--headless"][..], args].concat());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        let flag = args[0].split('=').next().unwrap();
        assert!(stderr.contains(flag), "{args:?} names the flag: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

#[test]
fn a_full_stdout_is_an_error_not_a_panic() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        eprintln!("skipped: this system has no /dev/full");
        return;
    };
    let out = Command::new(BIN)
        .current_dir(root())
        .args(["run", "trees/demo.xml", "--headless", "--ticks", "5"])
        .stdout(full)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("cannot print"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn a_lost_trace_stops_the_run_with_exit_2_unless_best_effort() {
    if !Path::new("/dev/full").exists() {
        eprintln!("skipped: this system has no /dev/full");
        return;
    }
    let out = run(&[
        "run",
        "trees/pour.xml",
        "--headless",
        "--particles",
        "20",
        "--trace",
        "/dev/full",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stdout}\n{stderr}");
    assert!(stdout.contains("writing the trace failed"), "{stdout}");
    let ticks: u64 = stdout
        .split("after ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap();
    assert!(ticks <= 3, "stopped at once: {stdout}");

    let toy = crate::util::data("toy_reactive.xml");
    let out = run(&[
        "run",
        toy.to_str().unwrap(),
        "--headless",
        "--ticks",
        "50",
        "--trace",
        "/dev/full",
        "--trace-best-effort",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(stderr.contains("writing the trace failed"), "{stderr}");
}

#[test]
fn an_unwritable_summary_json_is_found_before_the_run() {
    let dir = scratch("safety", "summary_json");
    let missing = dir.join("no-such-dir").join("summary.json");
    let out = run(&[
        "run",
        "trees/pour.xml",
        "--headless",
        "--summary-json",
        missing.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(!stdout.contains("ticks"), "nothing ran: {stdout}");
    assert!(stderr.contains("cannot write the summary"), "{stderr}");
}

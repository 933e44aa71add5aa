//! SIGINT and SIGTERM sent to every long-running command but `run` (whose tests are in
//! `safety`): each stops what runs (a robot, if any, to a safe hold), keeps only whole output
//! (partial output says so), and exits 130 or 143; a second signal exits the same way.

use std::io::Read;
use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

use crate::util::{BIN, root, scratch};

/// Spawns `hoi-bt ARGS…` in the workspace root, stdout and stderr piped.
fn spawn(args: &[&str]) -> Child {
    Command::new(BIN)
        .current_dir(root())
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Waits (at most 4 minutes: debug builds on a shared machine) until `ready`, failing if the
/// child ends first.
fn wait_until(child: &mut Child, what: &str, ready: impl Fn() -> bool) {
    let started = Instant::now();
    while !ready() {
        assert!(
            started.elapsed() < Duration::from_secs(240),
            "never saw {what}"
        );
        if let Some(status) = child.try_wait().unwrap() {
            let mut stderr = String::new();
            if let Some(mut e) = child.stderr.take() {
                let _ = e.read_to_string(&mut stderr);
            }
            panic!("ended ({status}) before {what}: {stderr}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Sends `signal` (`-INT`, `-TERM`) to the child.
fn kill(child: &Child, signal: &str) {
    let sent = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
}

/// The child's output, with its stdout and stderr as text.
fn finish(child: Child) -> (Output, String, String) {
    let out = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!stderr.contains("panicked"), "{stderr}");
    (out, stdout, stderr)
}

fn lines(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap_or_default()
        .lines()
        .map(str::to_owned)
        .collect()
}

#[test]
fn sim_recording_stops_at_a_frame_keeps_whole_lines_and_exits_130() {
    let dir = scratch("stop_signals", "sim");
    let record = dir.join("frames.jsonl");
    let mut child = spawn(&[
        "sim",
        "--scenario",
        "scenarios/approach-grab.yaml",
        "--seconds",
        "600",
        "--record",
        record.to_str().unwrap(),
    ]);
    // Written a BufWriter's worth at a time: wait for the first block.
    wait_until(&mut child, "frames on disk", || {
        std::fs::metadata(&record).is_ok_and(|m| m.len() > 0)
    });
    kill(&child, "-INT");
    let (out, stdout, stderr) = finish(child);
    assert_eq!(out.status.code(), Some(130), "{stdout}\n{stderr}");
    assert!(stderr.contains("stopped by SIGINT"), "{stderr}");
    let summary: Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(summary["partial"], true, "{summary}");
    assert_eq!(summary["stopped_by"], "SIGINT");
    assert!(summary["seconds"].as_f64().unwrap() < 600.0, "{summary}");
    // Every line is a whole frame, and the summary counts them.
    let frames = lines(&record);
    assert!(!frames.is_empty());
    for (i, l) in frames.iter().enumerate() {
        let frame: Value = serde_json::from_str(l).unwrap_or_else(|e| panic!("line {i}: {e}"));
        assert_eq!(frame["frame"], i as u64);
    }
    assert_eq!(summary["frames"], frames.len() as u64);
}

#[test]
fn a_complete_sim_recording_says_it_is_not_partial() {
    let dir = scratch("stop_signals", "sim_complete");
    let record = dir.join("frames.jsonl");
    let child = spawn(&[
        "sim",
        "--seconds",
        "0.5",
        "--record",
        record.to_str().unwrap(),
    ]);
    let (out, stdout, stderr) = finish(child);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    let summary: Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(summary["partial"], false, "{summary}");
    assert!(summary["stopped_by"].is_null());
}

#[test]
fn experiment_halts_its_trials_keeps_whole_rows_writes_no_summary_and_exits_143() {
    let dir = scratch("stop_signals", "experiment");
    let out_dir = dir.join("sweep");
    let mut child = spawn(&[
        "experiment",
        "--taus",
        "3",
        "--thresholds",
        "0.5",
        "--trials",
        "40",
        "--scenarios",
        "approach-grab",
        "--jobs",
        "2",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    let trials = out_dir.join("trials.csv");
    // The file is rewritten (its header) just before the trials start.
    wait_until(&mut child, "the trials start", || {
        !lines(&trials).is_empty()
    });
    // Into the trials: the robots are moving.
    std::thread::sleep(Duration::from_millis(1500));
    kill(&child, "-TERM");
    let (out, stdout, stderr) = finish(child);
    assert_eq!(out.status.code(), Some(143), "{stdout}\n{stderr}");
    assert!(stderr.contains("stopped by SIGTERM"), "{stderr}");
    assert!(stderr.contains("the same command resumes"), "{stderr}");
    assert!(
        stderr.contains("robot brought to a safe hold"),
        "a running trial was halted: {stderr}"
    );
    // Whole rows only (each as many fields as the header), and no summary of a partial sweep.
    let rows = lines(&trials);
    let fields = rows[0].split(',').count();
    for r in &rows {
        assert_eq!(r.split(',').count(), fields, "{r}");
    }
    assert!(rows.len() < 41, "stopped early: {} rows", rows.len() - 1);
    assert!(!out_dir.join("summary.md").exists());
    assert!(!out_dir.join("summary.csv").exists());
}

#[test]
fn skill_eval_halts_its_arrangements_prints_a_partial_summary_and_exits_130() {
    let dir = scratch("stop_signals", "skill_eval");
    let progress = dir.join("progress.jsonl");
    let mut child = spawn(&[
        "skill",
        "eval",
        "--arrangements",
        "20",
        "--particles",
        "20",
        "--jobs",
        "1",
        "--progress",
        progress.to_str().unwrap(),
    ]);
    // The arm is moving in the first arrangement by then (its look phase is 0.5 s).
    std::thread::sleep(Duration::from_millis(2500));
    assert!(child.try_wait().unwrap().is_none(), "ended early");
    kill(&child, "-INT");
    // A second signal during the deceleration: the same exit, at once.
    std::thread::sleep(Duration::from_millis(20));
    kill(&child, "-INT");
    let (out, stdout, stderr) = finish(child);
    assert_eq!(out.status.code(), Some(130), "{stdout}\n{stderr}");
    assert!(stderr.contains("stopped by SIGINT"), "{stderr}");
    let summary: Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(summary["partial"], true);
    assert_eq!(summary["stopped_by"], "SIGINT");
    let done = summary["results"].as_array().unwrap().len();
    assert!(done < 20, "{done}");
    assert_eq!(summary["arrangements"], done as u64);
    // Every finished arrangement is in the progress file, whole.
    assert_eq!(lines(&progress).len(), done);
    for l in lines(&progress) {
        serde_json::from_str::<Value>(&l).unwrap();
    }
}

#[test]
fn train_generate_removes_the_cut_episode_lists_the_finished_ones_and_exits_143() {
    let dir = scratch("stop_signals", "generate");
    let data = dir.join("data");
    let mut child = spawn(&[
        "train",
        "--generate",
        data.to_str().unwrap(),
        "--episodes",
        "200",
    ]);
    // Into the second episode at least.
    wait_until(&mut child, "an episode file", || {
        std::fs::read_dir(&data).is_ok_and(|d| d.count() >= 2)
    });
    kill(&child, "-TERM");
    let (out, stdout, stderr) = finish(child);
    assert_eq!(out.status.code(), Some(143), "{stdout}\n{stderr}");
    let summary: Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(summary["partial"], true);
    assert_eq!(summary["stopped_by"], "SIGTERM");
    let listed: Vec<Value> =
        serde_json::from_str(&std::fs::read_to_string(data.join("episodes.json")).unwrap())
            .unwrap();
    assert_eq!(summary["generated"], listed.len() as u64);
    assert!(listed.len() < 200);
    // The folder holds exactly the listed episodes, each whole.
    let mut files: Vec<String> = std::fs::read_dir(&data)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".jsonl"))
        .collect();
    files.sort();
    let mut names: Vec<String> = listed
        .iter()
        .map(|e| e["file"].as_str().unwrap().to_owned())
        .collect();
    names.sort();
    assert_eq!(files, names, "{stderr}");
    for f in &files {
        for l in lines(&data.join(f)) {
            serde_json::from_str::<Value>(&l).unwrap();
        }
    }
}

#[test]
fn training_stops_between_batches_without_writing_weights_and_exits_130() {
    let dir = scratch("stop_signals", "train");
    let data = dir.join("data");
    let made = spawn(&[
        "train",
        "--generate",
        data.to_str().unwrap(),
        "--episodes",
        "2",
    ]);
    let (out, _, stderr) = finish(made);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    let weights = dir.join("w.safetensors");
    let mut child = spawn(&[
        "train",
        "--data",
        data.to_str().unwrap(),
        "--config",
        "tiny",
        "--detection-epochs",
        "1000",
        "--epoch-size",
        "64",
        "--batch-size",
        "4",
        "--out",
        weights.to_str().unwrap(),
    ]);
    // The episodes are read and the batches run by then.
    std::thread::sleep(Duration::from_millis(3000));
    assert!(child.try_wait().unwrap().is_none(), "ended early");
    kill(&child, "-INT");
    let (out, stdout, stderr) = finish(child);
    assert_eq!(out.status.code(), Some(130), "{stdout}\n{stderr}");
    assert!(stderr.contains("stopped by SIGINT"), "{stderr}");
    assert!(stderr.contains("no weights written"), "{stderr}");
    assert!(!weights.exists());
}

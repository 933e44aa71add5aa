//! `hoi-bt bench inspector` with the real binary, briefly: it runs the tree headless and in
//! the inspector in a pseudo-terminal (tmux) and prints one JSON line. Skipped (with a note)
//! where tmux is not installed. No speed is asserted here.

use std::process::Command;

#[test]
fn bench_inspector_prints_one_json_line() {
    if Command::new("tmux").arg("-V").output().is_err() {
        eprintln!("note: tmux is not installed; the inspector benchmark test is skipped");
        return;
    }
    let out = Command::new(super::util::BIN)
        .args([
            "bench",
            "inspector",
            "../trees/demo.xml",
            "--forever",
            "--seconds",
            "20",
            "--runs",
            "1",
            "--",
            "--bb",
            "human_present=true",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let line: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(line["sim_seconds"], 20.0);
    assert_eq!(line["forever"], true);
    for k in [
        "headless_ms_per_sim_s",
        "inspector_ms_per_sim_s",
        "overhead_pct",
        "cpu_overhead_pct",
        "headless_cpu_ms_per_sim_s",
        "inspector_cpu_ms_per_sim_s",
        "frame_ms",
    ] {
        assert!(line.get(k).is_some(), "{k} missing: {line}");
    }
}

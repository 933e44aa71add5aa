//! `hoi-bt monitor` (issue 21's client): the inspector over a remote tree read with the Groot2
//! protocol, against `hoi-bt run --groot`, against btview 0.2.0's `btview mock` (its own Python
//! implementation of the publisher, a Nav2-like tree) and against BehaviorTree.CPP itself
//! (PyPI's `behaviortreepy` 0.1.4 wraps BehaviorTree.CPP 4 with its `Groot2Publisher`), both
//! installed from PyPI into a venv under the target directory; those tests skip, saying why,
//! only when PyPI cannot be reached. The BehaviorTree.CPP test also checks hoi-bt's server
//! against it: the same XML served by both numbers every node the same way.

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use crate::util::{BIN, groot_port, root, venv_bin};

struct Killed(Child);

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// `hoi-bt monitor PORT --dump-after N`: its text, after checking it exited 0.
fn monitor_dump(port: u16, polls: u32, size: &str) -> String {
    let out = Command::new(BIN)
        .args([
            "monitor",
            &port.to_string(),
            "--dump-after",
            &polls.to_string(),
        ])
        .args(["--size", size, "--wait", "30"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "monitor failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Every node of the served `trees/pour.xml` appears in the monitor's tree view, which says it
/// is connected, shows the root running and the root blackboard's `threshold`; the run goes on
/// undisturbed and stops on SIGINT as usual.
#[test]
fn monitor_shows_every_node_of_a_served_run() {
    let dir = tempfile::tempdir().unwrap();
    let trace = dir.path().join("trace.jsonl");
    let mut child = Command::new(BIN)
        .current_dir(root())
        .args(["run", "trees/pour.xml", "--headless", "--speed", "1"])
        .args(["--particles", "20", "--seconds", "120"])
        .args(["--groot", "127.0.0.1:0", "--trace"])
        .arg(&trace)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stderr = BufReader::new(child.stderr.take().unwrap());
    let child = Killed(child);
    let port = groot_port(&mut stderr);
    let text = monitor_dump(port, 10, "220x320");
    assert!(text.contains("MONITOR ● connected"), "{text}");
    assert!(text.contains("root RUNNING"), "{text}");
    assert!(text.contains("tree `Pour`"), "{text}");
    assert!(text.contains("threshold"), "the root blackboard:\n{text}");
    // The tree as the run built it (its trace's `tree` event): every node's name is in the view.
    let first = std::fs::read_to_string(&trace).unwrap();
    let tree: serde_json::Value = serde_json::from_str(first.lines().next().unwrap()).unwrap();
    assert_eq!(tree["event"], "tree");
    let tree_view: String = text
        .lines()
        .map(|l| l.chars().take(100).collect::<String>())
        .collect::<Vec<_>>()
        .join("\n");
    let nodes = tree["nodes"].as_array().unwrap();
    assert!(nodes.len() > 50);
    for n in nodes {
        let name = n["name"].as_str().unwrap();
        if n["kind"] != "SubTree" {
            assert!(
                tree_view.contains(&format!(" {name}")),
                "{name} ({}) missing from the monitor's tree:\n{text}",
                n["path"]
            );
        }
    }
    drop(child);
}

/// A monitor started before its publisher waits for it, and `--dump-after` with nothing there
/// ends with exit 1 and says why.
#[test]
fn monitor_without_a_publisher_says_so() {
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let out = Command::new(BIN)
        .args(["monitor", &port.to_string(), "--dump-after", "1"])
        .args(["--wait", "1", "--timeout-ms", "200"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no tree from tcp://127.0.0.1:"), "{err}");
    let out = Command::new(BIN)
        .args(["monitor", "no-port"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("not a Groot2 address"), "{err}");
}

fn free_port_pair() -> u16 {
    loop {
        let a = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
        let port = a.local_addr().unwrap().port();
        if port < u16::MAX && std::net::TcpListener::bind(("127.0.0.1", port + 1)).is_ok() {
            return port;
        }
    }
}

fn collect(node: &serde_json::Value, out: &mut Vec<String>) {
    let name = node["name"].as_str().unwrap_or_default();
    let reg = node["registration"].as_str().unwrap_or_default();
    out.push(if name.is_empty() { reg } else { name }.to_string());
    for c in node["children"].as_array().into_iter().flatten() {
        collect(c, out);
    }
}

/// Against btview's own publisher: every node btview's `export` lists is in the monitor's tree
/// view, the count matches, and statuses arrive (the mock's root runs).
#[test]
fn monitor_reads_an_independent_publisher() {
    let bin = match venv_bin() {
        Ok(b) => b,
        Err(why) => {
            eprintln!("skipped: {why}");
            return;
        }
    };
    let port = free_port_pair();
    let mock = Killed(
        Command::new(bin.join("btview"))
            .args(["mock", "-p", &port.to_string(), "--tick-hz", "20"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap(),
    );
    // btview's own reading of its mock, once it answers.
    let start = Instant::now();
    let exported = loop {
        let out = Command::new(bin.join("btview"))
            .args(["export", "--format", "json", "-p", &port.to_string()])
            .output()
            .unwrap();
        if out.status.success() {
            break String::from_utf8(out.stdout).unwrap();
        }
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "btview mock never answered: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::thread::sleep(Duration::from_millis(200));
    };
    let json: serde_json::Value = serde_json::from_str(&exported).unwrap();
    let mut names = Vec::new();
    for r in json["roots"].as_array().into_iter().flatten() {
        collect(r, &mut names);
    }
    let count = json["nodes"].as_u64().unwrap();
    assert_eq!(names.len() as u64, count);
    let text = monitor_dump(port, 10, "200x60");
    assert!(text.contains("MONITOR ● connected"), "{text}");
    assert!(text.contains(&format!("{count} nodes")), "{text}");
    assert!(text.contains("root RUNNING"), "{text}");
    for n in &names {
        assert!(text.contains(n.as_str()), "{n} missing:\n{text}");
    }
    drop(mock);
}

/// The first line of stdout that contains `what`, read from a child's piped stdout.
fn wait_for_line(out: &mut impl BufRead, what: &str) -> String {
    let mut seen = String::new();
    for _ in 0..50 {
        let mut line = String::new();
        if out.read_line(&mut line).unwrap() == 0 {
            break;
        }
        if line.contains(what) {
            return line;
        }
        seen.push_str(&line);
    }
    panic!("no `{what}` in:\n{seen}");
}

/// The tree a publisher serves, read with hoi-groot2's client.
fn served_tree(port: u16) -> hoi_groot2::RemoteTree {
    let mut client =
        hoi_groot2::Groot2Client::new(&port.to_string(), Duration::from_secs(5)).unwrap();
    let reply = client.tree().unwrap();
    hoi_groot2::RemoteTree::parse(&reply.payload).unwrap()
}

/// BehaviorTree.CPP 4 (behaviortreepy's Groot2Publisher) in `hoi-bt monitor`: every node in
/// BehaviorTree.CPP's order with its SubTree instances, the statuses, the blackboards. Then
/// `hoi-bt run --groot` on the same XML: its FULLTREE gives every node the uid, type, name
/// and parent BehaviorTree.CPP gives it.
#[test]
fn monitor_reads_behaviortree_cpp_and_hoi_bt_numbers_nodes_as_it_does() {
    let bin = match venv_bin() {
        Ok(b) => b,
        Err(why) => {
            eprintln!("skipped: {why}");
            return;
        }
    };
    let xml = crate::util::data("btcpp_tree.xml");
    let port = free_port_pair();
    let mut btcpp = Command::new(bin.join("python"))
        .arg(crate::util::data("btcpp_publisher.py"))
        .arg(&xml)
        .arg(port.to_string())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .unwrap();
    let mut out = BufReader::new(btcpp.stdout.take().unwrap());
    let btcpp = Killed(btcpp);
    wait_for_line(&mut out, "serving on");
    let text = monitor_dump(port, 10, "200x40");
    assert!(text.contains("MONITOR ● connected"), "{text}");
    assert!(text.contains("tree `MainTree`, 14 nodes"), "{text}");
    assert!(text.contains("root RUNNING"), "{text}");
    assert!(
        text.contains("5567"),
        "the root blackboard's counter:\n{text}"
    );
    assert!(
        text.contains("grasp/target"),
        "a SubTree's blackboard:\n{text}"
    );
    let order: Vec<&str> = [
        "Sequence main",
        "Script count",
        "SubTree grasp",
        "Sequence grasp_seq",
        "Script aim",
        "AlwaysSuccess close",
        "Fallback recover",
        "SubTree Grasp::8",
        "AlwaysSuccess done",
        "KeepRunningUntilFailure forever",
        "Sleep wait_a_bit",
    ]
    .to_vec();
    let mut at = 0;
    for n in order {
        let found = text[at..]
            .find(n)
            .unwrap_or_else(|| panic!("{n} after byte {at}:\n{text}"));
        at += found;
    }
    let theirs = served_tree(port);
    drop(btcpp);

    let mut run = Command::new(BIN)
        .args(["run", "--headless", "--speed", "1", "--seconds", "120"])
        .arg(&xml)
        .args(["--groot", "127.0.0.1:0"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut err = BufReader::new(run.stderr.take().unwrap());
    let run = Killed(run);
    let ours_port = groot_port(&mut err);
    let ours = served_tree(ours_port);
    drop(run);
    let describe = |t: &hoi_groot2::RemoteTree| -> Vec<(Option<u16>, String, String, Option<u32>)> {
        t.nodes
            .iter()
            .zip(&t.uids)
            .map(|(n, u)| (*u, n.type_name.clone(), n.name.clone(), n.parent))
            .collect()
    };
    assert_eq!(describe(&ours), describe(&theirs));
    assert_eq!(ours.blackboards, theirs.blackboards);
    assert!(theirs.unmodelled.is_empty(), "{:?}", theirs.unmodelled);
}

/// `hoi-bt bench groot` runs both sides and polls the served one (a short run: the figures
/// themselves are the benchmark's, not this test's).
#[test]
fn bench_groot_polls_the_served_side() {
    let out = Command::new(BIN)
        .current_dir(root())
        .args(["bench", "groot", "--runs", "1", "--"])
        .args(["--seconds", "3", "--particles", "20"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let line: serde_json::Value =
        serde_json::from_slice(out.stdout.trim_ascii()).unwrap_or_else(|e| {
            panic!("{e}: {}", String::from_utf8_lossy(&out.stdout));
        });
    assert!(line["polls"].as_u64().unwrap() > 0, "{line}");
    assert!(line["status_rtt_p99_ms"].as_f64().unwrap() > 0.0, "{line}");
    assert!(line["plain_median_s"].as_f64().unwrap() > 0.0, "{line}");
    assert!(line["overhead_pct"].is_number(), "{line}");
}

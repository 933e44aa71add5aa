//! `hoi-bt run … --groot`: the running tree over Groot2's monitor protocol (issue 21), asked
//! as a Groot2 client asks: FULLTREE names every node of `trees/pour.xml` with a `_uid`,
//! STATUS has a record for each, BLACKBOARD of the main tree (`Pour`) shows `threshold`;
//! SIGINT then stops the served run safely (exit 130). An independent client (pyzmq over
//! libzmq, `groot2/tests/groot2_client.py`, in the venv of PyPI's btview) sets a breakpoint on
//! `pour` and forces a FAILURE on `hold_detected`.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use serde_json::Value;

use zeromq::{ReqSocket, Socket, SocketRecv, SocketSend, ZmqMessage};

use crate::util::{BIN, groot_port, root, scratch, venv_bin};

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
    let reply = tokio::time::timeout(Duration::from_secs(10), req.recv())
        .await
        .expect("a reply within 10 s")
        .unwrap();
    reply.iter().map(|b| b.to_vec()).collect()
}

#[test]
fn a_groot2_client_sees_every_node_its_status_and_the_blackboard() {
    let mut child = Command::new(BIN)
        .current_dir(root())
        .args(["run", "trees/pour.xml", "--headless", "--speed", "1"])
        .args(["--particles", "20"])
        .args(["--groot", "127.0.0.1:0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The server says where it listens (port 0: a free pair).
    let mut stderr = BufReader::new(child.stderr.take().unwrap());
    let port = groot_port(&mut stderr);
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let (xml, status, bb) = rt.block_on(async {
        let mut req = ReqSocket::new();
        req.connect(&format!("tcp://127.0.0.1:{port}"))
            .await
            .unwrap();
        let t = ask(&mut req, vec![header(b'T', 1)]).await;
        // Poll until the tree has ticked (something RUNNING), as a monitor polls.
        let mut s = Vec::new();
        for id in 2..200 {
            s = ask(&mut req, vec![header(b'S', id)]).await;
            if s[1].chunks(3).any(|r| r[2] == 1) {
                break;
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
        let b = ask(&mut req, vec![header(b'B', 300), b"Pour".to_vec()]).await;
        (t, s, b)
    });
    assert_eq!(xml[0].len(), 22, "header echoed with the tree's UUID");
    assert_eq!(&xml[0][..6], &header(b'T', 1)[..]);
    let text = String::from_utf8(xml[1].clone()).unwrap();
    for name in ["pour", "hold_detected", "grab_bottle", "bartender"] {
        assert!(
            text.contains(&format!("name=\"{name}\"")),
            "{name} in the tree"
        );
    }
    assert!(text.contains("<TreeNodesModel>"), "models are sent");
    let uids = text.matches(" _uid=\"").count();
    assert!(uids > 50, "every node has a uid ({uids})");
    assert_eq!(status[1].len() % 3, 0);
    assert_eq!(status[1].len() / 3, uids, "one status record per node");
    assert!(
        status[1].chunks(3).any(|r| r[2] == 1),
        "something is RUNNING"
    );
    let blackboard = String::from_utf8_lossy(&bb[1]);
    assert!(blackboard.contains("Pour"), "{blackboard}");
    assert!(blackboard.contains("threshold"), "{blackboard}");

    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let rest: String = stderr
        .lines()
        .map_while(Result::ok)
        .collect::<Vec<_>>()
        .join("\n");
    let out = child.wait().unwrap();
    assert_eq!(out.code(), Some(130), "{rest}");
}

/// `hoi-bt run trees/pour.xml --headless --speed 2 --groot 127.0.0.1:0 --trace T …`, its
/// Groot2 port and the stderr it still writes (drained on a thread, so the child never blocks
/// on a full pipe).
fn served_pour_run(test: &str, extra: &[&str]) -> (std::process::Child, u16, PathBuf, PathBuf) {
    let dir = scratch("groot", test);
    let (trace, summary) = (dir.join("trace.jsonl"), dir.join("summary.json"));
    let mut child = Command::new(BIN)
        .current_dir(root())
        .args(["run", "trees/pour.xml", "--headless", "--speed", "2"])
        .args(["--particles", "100", "--groot", "127.0.0.1:0"])
        .args(extra)
        .arg("--trace")
        .arg(&trace)
        .arg("--summary-json")
        .arg(&summary)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stderr = BufReader::new(child.stderr.take().unwrap());
    let port = groot_port(&mut stderr);
    std::thread::spawn(move || std::io::copy(&mut stderr, &mut std::io::sink()));
    (child, port, trace, summary)
}

/// The pyzmq (libzmq) client `groot2/tests/groot2_client.py` with `args`.
fn pyzmq_client(bin: &Path, args: &[&str]) -> Command {
    let mut c = Command::new(bin.join("python"));
    c.arg(root().join("groot2/tests/groot2_client.py"))
        .args(args);
    c
}

/// A breakpoint on the node named `pour` of the served bartender tree, set by an independent
/// client (pyzmq over libzmq): the client receives the `N` when the pour is about to start,
/// the trace's tick count holds while it waits, `U` releases it and the ticks resume; the
/// pour then runs and the human is served.
#[test]
fn a_pyzmq_breakpoint_on_pour_holds_the_tick_until_unlocked() {
    let bin = match venv_bin() {
        Ok(bin) => bin,
        Err(why) => {
            eprintln!("skipped: {why}");
            return;
        }
    };
    let (mut child, port, trace, summary) = served_pour_run("breakpoint", &["--seconds", "40"]);
    let trace_arg = trace.display().to_string();
    let out = pyzmq_client(
        &bin,
        &[
            &port.to_string(),
            "breakpoint",
            "pour",
            "--trace",
            &trace_arg,
            "--wait",
            "60",
        ],
    )
    .output()
    .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    let status = child.wait().unwrap();
    assert!(
        out.status.success(),
        "{text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: Value = serde_json::from_str(text.trim()).unwrap();
    let held = &report["held"];
    assert!(held[0].as_u64().unwrap() > report["inserted_at_tick"].as_u64().unwrap_or(0));
    assert_eq!(
        held[0], held[1],
        "the tick holds at the breakpoint: {report}"
    );
    assert!(report["resumed"].as_u64() > held[1].as_u64(), "{report}");
    assert_eq!(status.code(), Some(0));
    let s: Value = serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    let e = &s["episode"];
    assert_eq!(e["pour_starts_s"].as_array().map(Vec::len), Some(1), "{e}");
    // The pour starts well before the 24 s the forced-failure test below runs for.
    assert!(e["pour_starts_s"][0].as_f64().unwrap() < 20.0, "{e}");
    assert_eq!(e["humans"][0]["served"], true, "{e}");
}

/// A forced FAILURE on `hold_detected` (allowed by `--groot-hooks`), kept by the client's
/// requests for the whole run: the human holds the cup but the robot never pours (no pour
/// start, nothing leaves the bottle), and the hook is in the trace's log.
#[test]
fn a_pyzmq_forced_failure_on_hold_detected_keeps_the_robot_from_pouring() {
    let bin = match venv_bin() {
        Ok(bin) => bin,
        Err(why) => {
            eprintln!("skipped: {why}");
            return;
        }
    };
    let (mut child, port, trace, summary) =
        served_pour_run("force", &["--seconds", "24", "--groot-hooks"]);
    let trace_arg = trace.display().to_string();
    let mut client = pyzmq_client(
        &bin,
        &[
            &port.to_string(),
            "force-until-gone",
            "hold_detected",
            "--trace",
            &trace_arg,
        ],
    )
    .stdout(Stdio::piped())
    .spawn()
    .unwrap();
    let mut first = String::new();
    BufReader::new(client.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    let report: Value =
        serde_json::from_str(first.trim()).unwrap_or_else(|e| panic!("{e}: {first}"));
    let status = child.wait().unwrap();
    let _ = client.wait();
    // Inserted before the hold could be detected (the hold starts at about 12 s, 600 ticks).
    assert!(
        report["inserted_at_tick"].as_u64().unwrap_or(0) < 400,
        "{report}"
    );
    assert_eq!(status.code(), Some(0), "the run reached its time limit");
    let s: Value = serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    let e = &s["episode"];
    let hold = e["hold_onsets"][0][2].as_f64().unwrap();
    assert!(hold < 16.0, "the human held the cup: {e}");
    assert_eq!(e["pour_starts_s"], serde_json::json!([]), "{e}");
    assert_eq!(e["pour"]["poured"], 0, "{e}");
    assert_eq!(e["humans"][0]["served"], false, "{e}");
    let log = std::fs::read_to_string(&trace).unwrap();
    assert!(log.contains("forced FAILURE"), "the hook is logged");
}

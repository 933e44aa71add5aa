//! `hoi-bt run … --groot`: the running tree over Groot2's monitor protocol (issue 21), asked
//! as a Groot2 client asks: FULLTREE names every node of `trees/pour.xml` with a `_uid`,
//! STATUS has a record for each, BLACKBOARD of the main tree (`Pour`) shows `threshold`;
//! SIGINT then stops the served run safely (exit 130).

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::time::Duration;

use zeromq::{ReqSocket, Socket, SocketRecv, SocketSend, ZmqMessage};

use crate::util::{BIN, groot_port, root};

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

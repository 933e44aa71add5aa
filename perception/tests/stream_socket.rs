//! The stream source over real local sockets: malformed lines, a disconnect, a reconnect.
#![allow(clippy::unwrap_used)] // test helpers, outside `#[test]` functions

use std::io::Write;
use std::time::{Duration, Instant};

use hoi_perception::stream::StreamConfig;
use hoi_perception::{Health, Perception, StreamAddr, StreamSource};

const GOOD_1: &str = r#"{"v":1,"t":100.0,"predictions":[{"human":1,"object":"cup#1","interaction":"next_to","horizon_s":3,"confidence":0.8}],"objects":[{"id":"cup#1","position":[0.5,0.1,0.8],"orientation":[1,0,0,0]}]}"#;
const GOOD_2: &str = r#"{"v":1,"t":100.1,"predictions":[{"human":1,"object":"cup#1","interaction":"hold","horizon_s":0,"confidence":0.9}]}"#;

fn s(x: f64) -> Duration {
    Duration::from_secs_f64(x)
}

/// Steps `src` at the simulated time `now` until `done` holds (at most 5 s of wall time).
fn step_until(src: &mut StreamSource, now: Duration, done: impl Fn(&StreamSource) -> bool) {
    let start = Instant::now();
    loop {
        src.step(now);
        if done(src) {
            return;
        }
        assert!(
            start.elapsed() < Duration::from_secs(5),
            "timed out: {:?}",
            src.stats()
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn config() -> StreamConfig {
    StreamConfig {
        reconnect_interval: Duration::from_millis(50),
        ..StreamConfig::default()
    }
}

/// Writes two good lines around three bad ones, then closes the connection.
fn feed(mut w: impl Write) {
    let mut bytes = Vec::new();
    bytes.extend_from_slice(GOOD_1.as_bytes());
    bytes.extend_from_slice(b"\n{\"v\":1,\"predictions\":[{\"human\":1}]}\n");
    bytes.extend_from_slice(b"\xff\xfe not utf-8\n\n   \nnot json at all\n");
    bytes.extend_from_slice(GOOD_2.as_bytes());
    bytes.push(b'\n');
    w.write_all(&bytes).unwrap();
    w.flush().unwrap();
}

fn check_feed_then_disconnect(src: &mut StreamSource) {
    let t0 = s(1.0);
    step_until(src, t0, |s| {
        s.stats().messages == 2 && s.stats().disconnects >= 1
    });
    let stats = src.stats();
    assert_eq!(stats.malformed, 3, "{:?}", stats.recent_problems);
    assert!(
        stats
            .recent_problems
            .iter()
            .any(|p| p.starts_with("line 2:"))
    );
    assert!(
        stats
            .recent_problems
            .iter()
            .any(|p| p == "line 3: not UTF-8")
    );
    assert!(
        stats
            .recent_problems
            .iter()
            .any(|p| p.starts_with("line 6: not JSON"))
    );
    let f = src.step(t0);
    assert_eq!(f.predictions.len(), 2);
    assert!(
        f.predictions.iter().all(|p| p.time == t0),
        "stamped on arrival"
    );
    assert_eq!(f.objects.len(), 1);
    // Disconnected: stale at once, lost after `lost_after` without data; the run goes on.
    assert!(!src.is_connected());
    assert_eq!(src.health(t0), Health::Stale);
    assert_eq!(src.health(s(2.9)), Health::Stale);
    assert_eq!(src.health(s(3.1)), Health::Lost);
    assert!(
        src.step(s(3.1)).predictions.is_empty(),
        "old entries are dropped"
    );
}

#[test]
fn tcp_stream_survives_bad_lines_and_reconnects() {
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap();
    let mut src = StreamSource::connect(format!("tcp:{addr}").parse().unwrap(), config());
    let (conn, _) = listener.accept().unwrap();
    feed(conn);
    check_feed_then_disconnect(&mut src);
    // The reader reconnects; new data makes the source fresh again.
    let (mut conn, _) = listener.accept().unwrap();
    writeln!(conn, "{GOOD_2}").unwrap();
    step_until(&mut src, s(4.0), |s| s.stats().messages == 3);
    assert!(src.is_connected());
    assert_eq!(src.health(s(4.0)), Health::Fresh);
    assert_eq!(src.stats().connects, 2);
    drop(src); // joins the reader thread
}

#[cfg(unix)]
#[test]
fn unix_stream_survives_bad_lines() {
    let dir = std::env::temp_dir().join(format!("hoi-perception-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("hoi.sock");
    let _ = std::fs::remove_file(&path);
    let listener = std::os::unix::net::UnixListener::bind(&path).unwrap();
    let mut src = StreamSource::connect(StreamAddr::Unix(path.clone()), config());
    let (conn, _) = listener.accept().unwrap();
    feed(conn);
    check_feed_then_disconnect(&mut src);
    drop(src);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_reader_stream_and_an_unreachable_server() {
    let mut bytes = Vec::new();
    feed(&mut bytes);
    let mut src = StreamSource::from_reader("pipe", std::io::Cursor::new(bytes), config());
    check_feed_then_disconnect(&mut src);

    // Nobody listens: the failure is reported once, the source stays lost, nothing panics.
    let port = {
        let l = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
        l.local_addr().unwrap().port()
    };
    let mut src = StreamSource::connect(StreamAddr::Tcp(format!("127.0.0.1:{port}")), config());
    step_until(&mut src, s(0.5), |s| !s.stats().recent_problems.is_empty());
    assert!(src.stats().recent_problems[0].starts_with("cannot connect"));
    assert_eq!(src.health(s(0.5)), Health::Lost);
}

//! What serving costs (`cargo bench -p hoi-groot2 --bench serve`): a tick with and without a
//! server attached and `publish` after it (nobody asking, then a client polling STATUS at
//! 50 Hz), and the STATUS round trip over loopback from a zeromq REQ client.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use bt_engine::{Registry, TickMode, Tree, Value, format};
use criterion::{Criterion, black_box, criterion_group, criterion_main};
use hoi_groot2::{Groot2Server, ServerOptions};
use zeromq::{ReqSocket, Socket, SocketRecv, SocketSend, ZmqMessage};

fn tree_from(path: &str) -> Tree {
    let full = format!("{}/../{path}", env!("CARGO_MANIFEST_DIR"));
    let set = format::load_file(std::path::Path::new(&full)).expect("benchmark tree loads");
    Tree::builder(Arc::new(Registry::with_builtins()))
        .entry("human_present", Value::Bool(true))
        .build(set)
        .expect("benchmark tree builds")
}

fn status_request() -> ZmqMessage {
    ZmqMessage::from(vec![2u8, b'S', 1, 0, 0, 0])
}

/// Polls STATUS every `period` until `stop`.
fn poller(port: u16, period: Duration, stop: Arc<AtomicBool>) -> std::thread::JoinHandle<()> {
    std::thread::spawn(move || {
        let rt = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .expect("a runtime");
        rt.block_on(async {
            let mut req = ReqSocket::new();
            req.connect(&format!("tcp://127.0.0.1:{port}"))
                .await
                .expect("connects");
            while !stop.load(Ordering::Acquire) {
                if req.send(status_request()).await.is_err() || req.recv().await.is_err() {
                    break;
                }
                tokio::time::sleep(period).await;
            }
        });
    })
}

fn ticks(c: &mut Criterion) {
    for file in ["trees/demo.xml", "trees/bench/mixed-1000.xml"] {
        let mut tree = tree_from(file);
        c.bench_function(&format!("tick {file}"), |b| {
            b.iter(|| black_box(tree.tick(TickMode::ExactlyOnce).ok()))
        });
        let mut tree = tree_from(file);
        let mut server = Groot2Server::start("127.0.0.1:0", ServerOptions::default())
            .expect("the server starts");
        server.attach(&mut tree).expect("the tree is served");
        c.bench_function(&format!("tick + publish {file} (no client)"), |b| {
            b.iter(|| {
                let s = tree.tick(TickMode::ExactlyOnce).ok();
                black_box(server.publish(&mut tree));
                black_box(s)
            })
        });
        let stop = Arc::new(AtomicBool::new(false));
        let polling = poller(server.port(), Duration::from_millis(20), stop.clone());
        c.bench_function(
            &format!("tick + publish {file} (STATUS polled at 50 Hz)"),
            |b| {
                b.iter(|| {
                    let s = tree.tick(TickMode::ExactlyOnce).ok();
                    black_box(server.publish(&mut tree));
                    black_box(s)
                })
            },
        );
        stop.store(true, Ordering::Release);
        let _ = polling.join();
    }
}

fn round_trip(c: &mut Criterion) {
    let mut tree = tree_from("trees/demo.xml");
    let mut server =
        Groot2Server::start("127.0.0.1:0", ServerOptions::default()).expect("the server starts");
    server.attach(&mut tree).expect("the tree is served");
    let _ = tree.tick(TickMode::ExactlyOnce);
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .expect("a runtime");
    let mut req = rt.block_on(async {
        let mut req = ReqSocket::new();
        req.connect(&format!("tcp://127.0.0.1:{}", server.port()))
            .await
            .expect("connects");
        req
    });
    c.bench_function("STATUS round trip (loopback, trees/demo.xml)", |b| {
        b.iter(|| {
            rt.block_on(async {
                req.send(status_request()).await.expect("sent");
                black_box(req.recv().await.expect("a reply"))
            })
        })
    });
}

criterion_group!(benches, ticks, round_trip);
criterion_main!(benches);

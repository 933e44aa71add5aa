//! Tick cost and blackboard access (`cargo bench -p bt-engine --bench tick`).
//! Figures go in README as ratios to the 100-leaf Sequence measured in the same run.

use std::sync::Arc;

use bt_engine::blackboard::{Blackboard, ScopeId, WriteStamp};
use bt_engine::{Registry, TickMode, Tree, Value, format};
use criterion::{Criterion, black_box, criterion_group, criterion_main};

fn tree_from(path: &str) -> Tree {
    let full = format!("{}/../{path}", env!("CARGO_MANIFEST_DIR"));
    let set = format::load_file(std::path::Path::new(&full)).expect("benchmark tree loads");
    Tree::builder(Arc::new(Registry::with_builtins()))
        .build(set)
        .expect("benchmark tree builds")
}

fn ticks(c: &mut Criterion) {
    for file in ["trees/bench/sequence-100.xml", "trees/bench/mixed-1000.xml"] {
        let mut tree = tree_from(file);
        c.bench_function(&format!("tick {file}"), |b| {
            b.iter(|| black_box(tree.tick(TickMode::ExactlyOnce).ok()))
        });
    }
}

fn blackboard(c: &mut Criterion) {
    let mut bb = Blackboard::new();
    for i in 0..100 {
        let _ = bb.set(
            ScopeId::ROOT,
            &format!("key{i}"),
            Value::Int(i),
            WriteStamp::default(),
        );
    }
    c.bench_function("blackboard get (100 entries)", |b| {
        b.iter(|| black_box(bb.get(ScopeId::ROOT, black_box("key42"))))
    });
    c.bench_function("blackboard set existing int", |b| {
        b.iter(|| {
            let _ = bb.set(
                ScopeId::ROOT,
                black_box("key42"),
                Value::Int(7),
                WriteStamp::default(),
            );
        })
    });
}

criterion_group!(benches, ticks, blackboard);
criterion_main!(benches);

//! Tick cost and blackboard access (`cargo bench -p bt-engine --bench tick`).
//! The three tree shapes of docs/performance.md ("Ticks"): a Sequence of 100 leaves, a
//! 1,000-node mix whose ticks visit 885 nodes, a chain of 100 nested decorators; plus the
//! 1,000-node mix whose ticks stop early (66 visited). Divide by the visited count for the
//! figure per visited node (`hoi-bt bench tree FILE` prints it directly).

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
    for file in [
        "trees/bench/sequence-100.xml",
        "trees/bench/mixed-1000-visited.xml",
        "trees/bench/decorators-100.xml",
        "trees/bench/mixed-1000.xml",
    ] {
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

struct MapEnv(std::collections::HashMap<String, Value>);

impl bt_engine::script::ScriptEnv for MapEnv {
    fn get(&self, key: &str) -> Option<Value> {
        self.0.get(key).cloned()
    }
    fn exists(&self, key: &str) -> bool {
        self.0.contains_key(key)
    }
    fn set(&mut self, key: &str, value: Value) -> Result<(), String> {
        self.0.insert(key.to_string(), value);
        Ok(())
    }
    fn enum_value(&self, _: &str) -> Option<i64> {
        None
    }
}

fn scripts(c: &mut Criterion) {
    let script = bt_engine::script::Script::parse("a := a + 1; a > 3 && b == 'x'")
        .expect("benchmark script parses");
    let mut env = MapEnv(
        [
            ("a".to_string(), Value::Int(0)),
            ("b".to_string(), Value::str("x")),
        ]
        .into_iter()
        .collect(),
    );
    c.bench_function("script eval (2 statements)", |b| {
        b.iter(|| black_box(script.eval(&mut env).ok()))
    });
    let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="a := 1"/>
          <ScriptCondition code="a == 1 &amp;&amp; b != 'y'"/>
        </Sequence></BehaviorTree></root>"#;
    let set = format::load_text("bench.xml", None, xml).expect("loads");
    let mut tree = Tree::builder(Arc::new(Registry::with_builtins()))
        .entry("b", Value::str("x"))
        .build(set)
        .expect("builds");
    c.bench_function("tick Script + ScriptCondition", |b| {
        b.iter(|| black_box(tree.tick(TickMode::ExactlyOnce).ok()))
    });
}

criterion_group!(benches, ticks, blackboard, scripts);
criterion_main!(benches);

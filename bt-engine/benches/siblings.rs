//! Load, validate and build of a tree whose root has N named siblings (10k / 40k / 160k):
//! linear in N (each child's path component used to count its name among all siblings).
//! Run with `cargo bench -p bt-engine --bench siblings`.

#![allow(clippy::unwrap_used)] // bench helpers; clippy.toml allows it inside #[test] fns only

use std::hint::black_box;
use std::sync::Arc;

use bt_engine::{Registry, Tree, format};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

/// `<Sequence>` of `n` uniquely named `AlwaysSuccess` leaves, one XML line per leaf.
fn siblings_xml(n: usize) -> String {
    let mut xml = String::with_capacity(n * 40 + 200);
    xml.push_str(r#"<root BTCPP_format="4"><BehaviorTree ID="Main"><Sequence name="root">"#);
    for i in 0..n {
        xml.push_str(&format!("\n<AlwaysSuccess name=\"leaf_{i}\"/>"));
    }
    xml.push_str("\n</Sequence></BehaviorTree></root>\n");
    xml
}

fn siblings(c: &mut Criterion) {
    let registry = Arc::new(Registry::with_builtins());
    let mut group = c.benchmark_group("load_build_siblings");
    group.sample_size(10);
    for n in [10_000, 40_000, 160_000] {
        let xml = siblings_xml(n);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &xml, |b, xml| {
            b.iter(|| {
                let set = format::load_text("siblings.xml", None, xml).unwrap();
                let tree = Tree::builder(registry.clone()).build(set).unwrap();
                black_box(tree)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, siblings);
criterion_main!(benches);

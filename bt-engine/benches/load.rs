//! Load + validate of a generated 1,000-node tree, in both formats (target: < 1 ms), and
//! marked-yaml's parse of the same YAML for scale. Run with
//! `cargo bench -p bt-engine --bench load`.

#![allow(clippy::unwrap_used)] // test helpers; clippy.toml allows it inside #[test] fns only

use std::hint::black_box;

use bt_engine::Registry;
use bt_engine::def::{BehaviorTreeDef, NodeDef, Span, TreeDef};
use bt_engine::format::{self, Format};
use criterion::{Criterion, criterion_group, criterion_main};

/// A tree of exactly `n` nodes: Sequences of ten children, leaves are TestActions with ports.
fn generated(n: usize) -> TreeDef {
    fn build(budget: &mut usize, depth: usize, i: &mut usize) -> NodeDef {
        *budget -= 1;
        *i += 1;
        if *budget == 0 || depth == 3 {
            return NodeDef::new("TestAction")
                .with_attr("id", format!("a{i}"))
                .with_attr("running", "1")
                .with_attr("result", "SUCCESS");
        }
        let mut seq = NodeDef::new("Sequence").named(format!("s{i}"));
        while *budget > 0 && seq.children.len() < 10 {
            let child = build(budget, depth + 1, i);
            seq.children.push(child);
        }
        seq
    }
    let mut budget = n;
    let mut i = 0;
    let mut root = NodeDef::new("Sequence").named("root");
    budget -= 1;
    while budget > 0 {
        root.children.push(build(&mut budget, 1, &mut i));
    }
    TreeDef {
        main_tree: Some("Main".into()),
        trees: vec![BehaviorTreeDef {
            id: "Main".into(),
            root,
            span: Span::default(),
        }],
        ..TreeDef::default()
    }
}

fn bench(c: &mut Criterion) {
    let def = generated(1000);
    assert_eq!(def.trees[0].root.count(), 1000);
    let registry = Registry::with_builtins();
    for fmt in [Format::Xml, Format::Yaml] {
        let text = fmt.print(&def);
        let name = format!("load+validate 1000 nodes ({fmt:?})");
        c.bench_function(&name, |b| {
            b.iter(|| {
                let set = format::load_text_as(fmt, "bench", None, black_box(&text))
                    .map_err(|d| d.to_plain());
                let set = match set {
                    Ok(s) => s,
                    Err(e) => panic!("{e}"),
                };
                black_box(bt_engine::validate(&registry, &set, None, None).is_ok())
            })
        });
        c.bench_function(&format!("parse only 1000 nodes ({fmt:?})"), |b| {
            let mut sm = bt_engine::SourceMap::new();
            let f = sm.add_text("bench", None, text.as_str());
            b.iter(|| black_box(fmt.parse(black_box(&text), f, &sm).is_ok()))
        });
        if fmt == Format::Yaml {
            // The general YAML parser the reader falls back to, on the same text, for scale.
            c.bench_function("marked-yaml parse only 1000 nodes (Yaml)", |b| {
                b.iter(|| black_box(marked_yaml::parse_yaml(0, black_box(&text)).is_ok()))
            });
        }
    }
    let set = match format::load_text_as(Format::Xml, "bench", None, &Format::Xml.print(&def)) {
        Ok(s) => s,
        Err(d) => panic!("{}", d.to_plain()),
    };
    c.bench_function("validate only 1000 nodes", |b| {
        b.iter(|| black_box(bt_engine::validate(&registry, black_box(&set), None, None).is_ok()))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);

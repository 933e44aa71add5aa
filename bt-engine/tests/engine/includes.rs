//! `<include path>`: relative to the including file, recursive, each file once.

use std::path::PathBuf;
use std::sync::Arc;

use bt_engine::{Registry, Status, TickMode, Tree, format};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/include")
        .join(name)
}

#[test]
fn includes_resolve_relative_to_the_including_file_recursively() {
    let set = format::load_file(&data("main.xml")).unwrap();
    assert_eq!(set.docs.len(), 3);
    let mut tree = Tree::builder(Arc::new(Registry::with_builtins()))
        .entry("cup", true.into())
        .build(set)
        .unwrap();
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Running);
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Success);
    assert!(
        tree.node_by_path("Main/Sequence[0]/SubTree[0]/Sequence[0]/SubTree[0]/TestAction[0]")
            .is_some()
    );
}

#[test]
fn a_file_included_twice_or_recursively_is_an_error_at_the_include() {
    let err = format::load_file(&data("cycle_a.xml")).unwrap_err();
    let header = err.header(&err.items[0]);
    assert!(header.contains("cycle_b.xml:3:3:"), "{header}");
    assert!(header.contains("included more than once or recursively"));
}

#[test]
fn a_missing_include_names_the_path_and_the_include_position() {
    let err = format::load_file(&data("missing.xml")).unwrap_err();
    let header = err.header(&err.items[0]);
    assert!(header.contains("missing.xml:3:3: cannot read"), "{header}");
    assert!(header.contains("none.xml"));
}

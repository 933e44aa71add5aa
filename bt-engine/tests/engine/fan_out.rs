//! SubTree fan-out is counted before anything is allocated (issue 23 #3): 40 trees, each a
//! Sequence of two SubTrees of the next, would be 2^41 nodes; `validate` and the builder
//! report the chain that explodes instead of allocating.

use std::sync::Arc;

use bt_engine::{DEFAULT_MAX_NODES, Registry, Tree, format, validate, validate_with};

/// `depth` trees `T0 … T{depth-1}`, each `Sequence[SubTree T{i+1}] × fan`, then a leaf.
fn bomb(depth: usize, fan: usize) -> String {
    let mut xml = String::from(r#"<root BTCPP_format="4" main_tree_to_execute="T0">"#);
    for i in 0..depth {
        let subs = format!(r#"<SubTree ID="T{}"/>"#, i + 1).repeat(fan);
        xml.push_str(&format!(
            "\n<BehaviorTree ID=\"T{i}\"><Sequence>{subs}</Sequence></BehaviorTree>"
        ));
    }
    xml.push_str(&format!(
        "\n<BehaviorTree ID=\"T{depth}\"><AlwaysSuccess/></BehaviorTree>\n</root>"
    ));
    xml
}

#[test]
fn an_exponential_subtree_fan_out_is_a_diagnostic_with_the_chain() {
    let set = format::load_text("bomb.xml", None, &bomb(40, 2)).unwrap();
    let registry = Registry::with_builtins();
    let err = validate(&registry, &set, None, None).unwrap_err();
    assert_eq!(err.items.len(), 1, "{err}");
    let header = err.header(&err.items[0]);
    assert!(header.starts_with("bomb.xml:2:"), "{header}");
    assert!(
        header.contains("more than the limit of 1000000"),
        "{header}"
    );
    let help = err.items[0].help.clone().unwrap_or_default();
    assert!(help.contains("`T0` runs `T1` ×2 (bomb.xml:2:"), "{help}");
    assert!(help.contains("`T1` runs `T2` ×2 (bomb.xml:3:"), "{help}");
    assert!(help.contains("more)"), "{help}");
    // The builder refuses it the same way, without allocating the nodes.
    let err = Tree::builder(Arc::new(Registry::with_builtins()))
        .build(set)
        .unwrap_err();
    assert!(err.to_string().contains("more than the limit"), "{err}");
}

#[test]
fn the_limit_can_be_raised_and_counts_every_copy() {
    // T_i expands to 2·T_{i+1} + 3 nodes: 17 levels are 524,285 nodes, 19 are 2,097,149.
    let xml = bomb(17, 2);
    let set = format::load_text("fan.xml", None, &xml).unwrap();
    let registry = Registry::with_builtins();
    assert!(validate(&registry, &set, None, None).is_ok());
    let set = format::load_text("fan.xml", None, &bomb(19, 2)).unwrap();
    assert!(validate(&registry, &set, None, None).is_err());
    assert!(validate_with(&registry, &set, None, None, 4 * DEFAULT_MAX_NODES).is_ok());
    // Wide rather than deep: 1,001 copies of a 1,000-node tree.
    let big_leaf = "<AlwaysSuccess/>".repeat(999);
    let xml = format!(
        r#"<root BTCPP_format="4" main_tree_to_execute="Main"><BehaviorTree ID="Main"><Sequence>{}</Sequence></BehaviorTree><BehaviorTree ID="Big"><Sequence>{big_leaf}</Sequence></BehaviorTree></root>"#,
        r#"<SubTree ID="Big"/>"#.repeat(1001)
    );
    let set = format::load_text("wide.xml", None, &xml).unwrap();
    let err = validate(&registry, &set, None, None).unwrap_err();
    assert!(
        err.to_string().contains("expands to 1002002 nodes"),
        "{err}"
    );
    let tree = Tree::builder(Arc::new(Registry::with_builtins()))
        .max_nodes(2_000_000)
        .build(set)
        .unwrap();
    assert_eq!(tree.snapshot().nodes.len(), 1_002_002);
}

#[test]
fn a_long_chain_of_subtrees_is_a_diagnostic_not_a_stack_overflow() {
    // 100,000 trees, each running the next: 200,000 nodes, nested 200,000 deep.
    let n = 100_000;
    let mut xml = String::from(r#"<root BTCPP_format="4" main_tree_to_execute="T0">"#);
    for i in 0..n {
        xml.push_str(&format!(
            "<BehaviorTree ID=\"T{i}\"><SubTree ID=\"T{}\"/></BehaviorTree>",
            i + 1
        ));
    }
    xml.push_str(&format!(
        "<BehaviorTree ID=\"T{n}\"><AlwaysSuccess/></BehaviorTree></root>"
    ));
    let set = format::load_text("chain.xml", None, &xml).unwrap();
    let err = validate(&Registry::with_builtins(), &set, None, None).unwrap_err();
    assert!(
        err.to_string().contains("nests more than 512 levels deep"),
        "{err}"
    );
}

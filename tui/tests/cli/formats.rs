//! `hoi-bt convert`, `hoi-bt nodes` and `hoi-bt validate` on YAML: the binary, its output and
//! its exit status; the JSON Schema against every `trees/*.yaml`; `docs/nodes.md` is current.

use bt_engine::def::SourceMap;
use bt_engine::format::{self, Format};
use hoi_bt::App;
use hoi_bt::commands::nodes::{NodesFormat, render};

use super::util::{hoi_bt, root};

fn path(rel: &str) -> String {
    root().join(rel).to_string_lossy().into_owned()
}

fn parse(fmt: Format, text: &str) -> bt_engine::TreeDef {
    let mut sm = SourceMap::new();
    let f = sm.add_text("out", None, text);
    fmt.parse(text, f, &sm)
        .unwrap_or_else(|e| panic!("{e:?}\n{text}"))
}

#[test]
fn convert_round_trips_both_ways() {
    let (xml, _) = format::parse_file(&root().join("trees/demo.xml")).unwrap();
    let dir = std::env::temp_dir().join(format!("hoi-bt-convert-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let yaml_out = dir.join("demo.yaml");
    let out = hoi_bt(&[
        "convert",
        &path("trees/demo.xml"),
        &yaml_out.to_string_lossy(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (yaml, fmt) = format::parse_file(&yaml_out).unwrap();
    assert_eq!((fmt, &yaml), (Format::Yaml, &xml));
    let out = hoi_bt(&["convert", &yaml_out.to_string_lossy(), "-", "--to", "xml"]);
    assert!(out.status.success());
    assert_eq!(
        parse(Format::Xml, &String::from_utf8(out.stdout).unwrap()),
        xml
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn convert_to_stdout_needs_a_format_and_bad_input_exits_2() {
    let out = hoi_bt(&["convert", &path("trees/demo.xml"), "-"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--to"));
    let bad = path("bt-engine/tests/data/diagnostics/malformed.yaml");
    let out = hoi_bt(&["convert", &bad, "-", "--to", "xml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("malformed.yaml:6:8: malformed YAML"));
}

#[test]
fn validate_reports_yaml_positions_and_exits_2() {
    let bad = path("bt-engine/tests/data/diagnostics/unknown_node.yaml");
    let out = hoi_bt(&["validate", &bad]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("unknown_node.yaml:7:11: unknown node `Fallbak`"),
        "{err}"
    );
    assert!(err.contains("did you mean `Fallback`?"), "{err}");
    let out = hoi_bt(&["validate", &path("trees/demo.yaml")]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn nodes_xml_loads_back_through_our_model_reader() {
    let out = hoi_bt(&["nodes", "--format", "xml", "--builtins"]);
    assert!(out.status.success());
    let def = parse(Format::Xml, &String::from_utf8(out.stdout).unwrap());
    let registry = App::new().registry().unwrap();
    let expected: Vec<_> = registry
        .manifests()
        .filter(|m| m.kind != bt_engine::def::NodeKind::SubTree)
        .map(bt_engine::export::model_of)
        .collect();
    assert_eq!(def.models, expected);
}

fn schema_validator() -> jsonschema::Validator {
    let text = render(&App::new(), NodesFormat::JsonSchema, false).unwrap();
    let schema: serde_json::Value = serde_json::from_str(&text).unwrap();
    jsonschema::validator_for(&schema).expect("a valid JSON Schema")
}

fn yaml_json(text: &str) -> serde_json::Value {
    serde_yaml::from_str(text).unwrap()
}

#[test]
fn json_schema_accepts_every_yaml_tree_and_rejects_unknown_nodes() {
    let v = schema_validator();
    let mut checked = 0;
    for e in std::fs::read_dir(root().join("trees")).unwrap() {
        let p = e.unwrap().path();
        // Tree-test files (`*.test.yaml`, e.g. trees/pour.test.yaml) are not trees.
        let tree_test = p.to_str().is_some_and(|s| s.ends_with(".test.yaml"));
        if Format::from_path(&p) == Some(Format::Yaml) && !tree_test {
            let doc = yaml_json(&std::fs::read_to_string(&p).unwrap());
            let errors: Vec<String> = v.iter_errors(&doc).map(|e| e.to_string()).collect();
            assert!(errors.is_empty(), "{}: {errors:?}", p.display());
            checked += 1;
        }
    }
    assert!(checked >= 1);
    let unknown = yaml_json("trees:\n  Main:\n    Sequenc:\n      children: [AlwaysSuccess]\n");
    assert!(!v.is_valid(&unknown));
    let unknown_leaf = yaml_json("trees:\n  Main: AlwaysSucces\n");
    assert!(!v.is_valid(&unknown_leaf));
    let missing_port = yaml_json("trees:\n  Main:\n    TestAction: { running: 2 }\n");
    assert!(!v.is_valid(&missing_port));
    let too_many = yaml_json(
        "trees:\n  Main:\n    Inverter:\n      children: [AlwaysSuccess, AlwaysFailure]\n",
    );
    assert!(!v.is_valid(&too_many));
    let ok =
        yaml_json("trees:\n  Main:\n    Repeat: { num_cycles: 2, children: [AlwaysSuccess] }\n");
    assert!(v.is_valid(&ok));
}

#[test]
fn docs_nodes_md_is_current() {
    let expected = render(&App::new(), NodesFormat::Markdown, false).unwrap();
    let committed = std::fs::read_to_string(root().join("docs/nodes.md")).unwrap_or_default();
    assert!(
        committed == expected,
        "docs/nodes.md is stale: regenerate it with `cargo run -- nodes --format markdown > docs/nodes.md`"
    );
}

#[test]
fn nodes_text_lists_ports() {
    let out = hoi_bt(&["nodes"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("Repeat (decorator, exactly 1 child)"),
        "{text}"
    );
    assert!(text.contains("num_cycles input int"), "{text}");
    assert!(text.contains("id input string required"), "{text}");
}

//! The JSON-lines trace is complete: it starts with the structure and every tick ends once.

use std::sync::Arc;

use bt_engine::{Registry, SimClock, TickMode, TraceWriter, Tree, format};

use crate::support::SharedBuf;

#[test]
fn every_tick_number_appears_once_in_tick_end_in_order() {
    let xml = r#"
<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Repeat num_cycles="-1">
      <Sequence>
        <TestAction id="a" running="2"/>
        <TestCondition id="c" value="{flag}"/>
      </Sequence>
    </Repeat>
  </BehaviorTree>
</root>"#;
    let set = format::load_text("t.xml", None, xml).unwrap();
    let clock = SimClock::new();
    let mut tree = Tree::builder(Arc::new(Registry::with_builtins()))
        .clock(Arc::new(clock.clone()))
        .entry("flag", true.into())
        .build(set.clone())
        .unwrap();
    let buf = SharedBuf::default();
    tree.add_sink(Box::new(TraceWriter::new(buf.clone())));
    for i in 0..40 {
        if i == 20 {
            tree.replace(set.clone()).unwrap();
        }
        tree.tick(TickMode::Once).unwrap();
        clock.advance(std::time::Duration::from_millis(20));
    }
    assert!(tree.finish_sinks().is_empty());
    let text = String::from_utf8(buf.0.lock().unwrap().clone()).unwrap();
    let events: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(events[0]["event"], "tree");
    let ticks: Vec<u64> = events
        .iter()
        .filter(|e| e["event"] == "tick_end")
        .map(|e| e["tick"].as_u64().unwrap())
        .collect();
    assert_eq!(ticks, (1..=40).collect::<Vec<_>>());
    // Statuses are upper case and every status event names its node.
    for e in events.iter().filter(|e| e["event"] == "status") {
        assert!(e["path"].as_str().unwrap().starts_with("Main/"));
        assert!(matches!(
            e["status"].as_str().unwrap(),
            "IDLE" | "RUNNING" | "SUCCESS" | "FAILURE"
        ));
    }
    // The reload is applied at the boundary: after tick 20 ended, as part of tick 21.
    let at = |pred: &dyn Fn(&serde_json::Value) -> bool| events.iter().position(pred).unwrap();
    let reload = at(&|e| e["event"] == "reload");
    assert_eq!(events[reload]["tick"], 21);
    assert!(at(&|e| e["event"] == "tick_end" && e["tick"] == 20) < reload);
    assert_eq!(events[reload + 1]["event"], "tree");
}

/// Non-finite blackboard numbers survive the trace (issue 23 #8): written as `"NaN"`,
/// `"Infinity"`, `"-Infinity"` with type `double`, read back as those numbers; a string
/// entry that happens to read "NaN" stays a string.
#[test]
fn non_finite_numbers_round_trip_through_the_trace() {
    use bt_engine::Value;
    use bt_engine::event::value_from_trace;
    let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="Main">
      <Script code="fine := 0.5; text := 'NaN'"/>
    </BehaviorTree></root>"#;
    let set = format::load_text("t.xml", None, xml).unwrap();
    let mut tree = Tree::builder(Arc::new(Registry::with_builtins()))
        .entry("pos", Value::Double(f64::INFINITY))
        .entry("neg", Value::Double(f64::NEG_INFINITY))
        .build(set)
        .unwrap();
    let buf = SharedBuf::default();
    tree.add_sink(Box::new(TraceWriter::new(buf.clone())));
    tree.set_entry("nan", Value::Double(f64::NAN)).unwrap();
    tree.tick(TickMode::Once).unwrap();
    assert!(tree.finish_sinks().is_empty());
    let text = String::from_utf8(buf.0.lock().unwrap().clone()).unwrap();
    let mut read = std::collections::BTreeMap::new();
    for line in text.lines() {
        let e: serde_json::Value = serde_json::from_str(line).unwrap();
        if e["event"] == "blackboard" {
            assert!(!e["value"].is_null(), "lossy: {line}");
            let v = value_from_trace(&e["value"], e["type"].as_str().unwrap());
            read.insert(e["key"].as_str().unwrap().to_string(), v);
        }
    }
    assert!(
        matches!(read["pos"], Value::Double(d) if d == f64::INFINITY),
        "{read:?}"
    );
    assert!(
        matches!(read["neg"], Value::Double(d) if d == f64::NEG_INFINITY),
        "{read:?}"
    );
    assert!(
        matches!(read["nan"], Value::Double(d) if d.is_nan()),
        "{read:?}"
    );
    assert!(
        matches!(read["fine"], Value::Double(d) if d == 0.5),
        "{read:?}"
    );
    assert!(
        matches!(&read["text"], Value::Str(s) if &**s == "NaN"),
        "{read:?}"
    );
    assert!(text.contains(r#""value":"Infinity""#), "{text}");
}

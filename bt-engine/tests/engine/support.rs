//! Helpers shared by the engine tests.

use std::sync::{Arc, Mutex};

use bt_engine::actions::TestCounters;
use bt_engine::event::EventLog;
use bt_engine::{Registry, SimClock, Tree, format};

/// Builds a tree from XML text with the built-in registry (plus `extra` nodes).
pub fn build(xml: &str, registry: Registry) -> (Tree, SimClock, EventLog) {
    let set = format::load_text("test.xml", None, xml).unwrap();
    let clock = SimClock::new();
    let mut tree = Tree::builder(Arc::new(registry))
        .clock(Arc::new(clock.clone()))
        .build(set)
        .unwrap();
    let log = EventLog::default();
    tree.add_sink(Box::new(log.clone()));
    (tree, clock, log)
}

/// Builds with the built-ins only.
pub fn builtin(xml: &str) -> (Tree, SimClock, EventLog) {
    build(xml, Registry::with_builtins())
}

/// A test-node counter.
pub fn counter(tree: &Tree, key: &str) -> i64 {
    tree.resources().get::<TestCounters>().unwrap().get(key)
}

/// The events of `kind`.
pub fn events(log: &EventLog, kind: &str) -> Vec<serde_json::Value> {
    log.snapshot()
        .into_iter()
        .filter(|e| e["event"] == kind)
        .collect()
}

/// The index of the first event matching `pred`.
pub fn position(log: &EventLog, pred: impl Fn(&serde_json::Value) -> bool) -> Option<usize> {
    log.snapshot().iter().position(pred)
}

/// A `Write` into shared memory, for trace tests.
#[derive(Clone, Default)]
pub struct SharedBuf(pub Arc<Mutex<Vec<u8>>>);

impl std::io::Write for SharedBuf {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.lock().unwrap().extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

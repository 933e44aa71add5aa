//! A stream over a local socket feeding `HoiCondition` through `PerceptionState`: malformed
//! lines and a disconnect never stop the tree, and stale evidence never starts the pour.
#![allow(clippy::unwrap_used)] // test helpers, outside `#[test]` functions

use std::io::Write;
use std::net::TcpListener;
use std::sync::Arc;
use std::time::{Duration, Instant};

use bt_engine::actions::TestCounters;
use bt_engine::{Registry, Resources, SimClock, Status, TickMode, Tree, format};
use hoi_nodes::PerceptionState;
use hoi_perception::stream::StreamConfig;
use hoi_perception::{Health, Perception, StreamSource};

const TREE: &str = r#"<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <HoiCondition object="cup" interaction="hold" threshold="0.5" max_age="0.3" dwell="0.5" instance="{cup}"/>
      <TestAction id="pour"/>
    </Sequence>
  </BehaviorTree>
</root>"#;

fn hold(confidence: f64) -> String {
    format!(
        r#"{{"v":1,"predictions":[{{"human":1,"object":"cup#1","interaction":"hold","horizon_s":0,"confidence":{confidence}}}]}}"#
    )
}

struct Run {
    tree: Tree,
    clock: SimClock,
    source: StreamSource,
}

impl Run {
    /// One 100 ms step: perception, then a tick. Waits (bounded) until the source has taken
    /// `messages` messages, so the test does not depend on thread timing.
    fn step(&mut self, messages: u64) -> Status {
        self.clock.advance(Duration::from_millis(100));
        let now = self.clock.now_duration();
        let start = Instant::now();
        loop {
            let frame = self.source.step(now);
            let health = self.source.health(now);
            if self.source.stats().messages >= messages {
                let state = self
                    .tree
                    .resources_mut()
                    .get_mut::<PerceptionState>()
                    .unwrap();
                state.update(frame, health);
                break;
            }
            assert!(
                start.elapsed() < Duration::from_secs(5),
                "{:?}",
                self.source.stats()
            );
            std::thread::sleep(Duration::from_millis(2));
        }
        self.tree.tick(TickMode::ExactlyOnce).unwrap()
    }

    fn pours(&self) -> i64 {
        self.tree
            .resources()
            .get::<TestCounters>()
            .map_or(0, |c| c.get("pour_starts"))
    }

    fn health(&self) -> Health {
        self.tree
            .resources()
            .get::<PerceptionState>()
            .unwrap()
            .health
    }
}

#[test]
fn stale_evidence_never_starts_the_pour_and_the_run_goes_on() {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap();
    let config = StreamConfig {
        reconnect_interval: Duration::from_millis(20),
        ..StreamConfig::default()
    };
    let source = StreamSource::connect(format!("tcp:{addr}").parse().unwrap(), config);
    let mut registry = Registry::with_builtins();
    registry.add_plugin(hoi_nodes::plugin).unwrap();
    let mut resources = Resources::new();
    resources.insert(PerceptionState::new());
    let clock = SimClock::new();
    let tree = Tree::builder(Arc::new(registry))
        .resources(resources)
        .clock(Arc::new(clock.clone()))
        .build(format::load_text("pour.xml", None, TREE).unwrap())
        .unwrap();
    let mut run = Run {
        tree,
        clock,
        source,
    };

    // A confident `hold` arrives once, between malformed lines, then the sender vanishes.
    let (mut conn, _) = listener.accept().unwrap();
    writeln!(conn, "garbage\n{}\n{{\"v\":7}}", hold(0.9)).unwrap();
    drop(conn);
    let mut statuses = Vec::new();
    for _ in 0..30 {
        statuses.push(run.step(1));
    }
    assert_eq!(run.source.stats().malformed, 2);
    assert_eq!(
        run.pours(),
        0,
        "the evidence went stale before the dwell: {statuses:?}"
    );
    assert!(statuses.iter().all(|s| *s == Status::Failure));
    assert_eq!(run.health(), Health::Lost, "3 s without data");

    // The sender comes back and keeps the evidence fresh: the pour starts after the dwell.
    let (mut conn, _) = listener.accept().unwrap();
    let mut first_pour = None;
    for i in 0..10u64 {
        writeln!(conn, "{}", hold(0.9)).unwrap();
        let status = run.step(2 + i);
        if run.pours() > 0 && first_pour.is_none() {
            first_pour = Some((i, status));
        }
    }
    // On at the first fresh step (i = 0), 0.5 s of dwell later (i = 5) the pour starts.
    assert_eq!(first_pour, Some((5, Status::Success)));
    assert_eq!(run.health(), Health::Fresh);
    assert_eq!(
        run.tree
            .blackboard()
            .get(bt_engine::ScopeId::ROOT, "cup")
            .and_then(|v| v.as_str().map(String::from)),
        Some("cup#1".to_string())
    );
}

//! `HoiCondition` in built trees: matching, hysteresis, `max_age`, dwell, outputs, checks.
#![allow(clippy::unwrap_used)] // test helpers, outside `#[test]` functions

use std::sync::Arc;
use std::time::Duration;

use bt_engine::{Registry, Resources, ScopeId, SimClock, Status, TickMode, Tree, Value, format};
use hoi_nodes::{PerceptionState, PoseValue};
use hoi_perception::{
    Health, HoiPrediction, Interaction, ObjectInstance, ObjectPose, TrackId, TrackedObject,
};

fn registry() -> Registry {
    let mut r = Registry::with_builtins();
    r.add_plugin(hoi_nodes::plugin).unwrap();
    r
}

/// A tree whose root is one `HoiCondition` with these attributes.
struct Rig {
    tree: Tree,
    clock: SimClock,
}

impl Rig {
    fn new(attrs: &str) -> Self {
        let xml = format!(
            r#"<root BTCPP_format="4" main_tree_to_execute="Main">
                 <BehaviorTree ID="Main"><HoiCondition {attrs}/></BehaviorTree>
               </root>"#
        );
        let set = format::load_text("test.xml", None, &xml).unwrap();
        let mut res = Resources::new();
        res.insert(PerceptionState::new());
        let clock = SimClock::new();
        let tree = Tree::builder(Arc::new(registry()))
            .resources(res)
            .clock(Arc::new(clock.clone()))
            .build(set)
            .unwrap_or_else(|d| panic!("{}", d.to_plain()));
        Rig { tree, clock }
    }

    fn now(&self) -> Duration {
        self.clock.now_duration()
    }

    fn state(&mut self) -> &mut PerceptionState {
        self.tree
            .resources_mut()
            .get_mut::<PerceptionState>()
            .unwrap()
    }

    /// Publishes `predictions` observed now, then advances `dt_ms` and ticks.
    fn feed(&mut self, predictions: Vec<HoiPrediction>) {
        let now = self.now();
        self.state().set_predictions(now, predictions);
    }

    fn tick_after(&mut self, dt_ms: u64) -> Status {
        self.clock.advance(Duration::from_millis(dt_ms));
        self.tree.tick(TickMode::ExactlyOnce).unwrap()
    }

    fn bb(&self, key: &str) -> Option<Value> {
        self.tree.blackboard().get(ScopeId::ROOT, key).cloned()
    }
}

fn pred(
    human: u32,
    object: &str,
    interaction: &str,
    horizon_s: f64,
    confidence: f64,
) -> HoiPrediction {
    let o: ObjectInstance = object.parse().unwrap();
    HoiPrediction {
        time: Duration::ZERO,
        human: TrackId(human),
        object: o.track,
        object_class: o.class,
        interaction: Interaction::from_name(interaction),
        horizon_s,
        confidence,
    }
}

/// Stamps predictions with the rig's current time.
fn at(rig: &Rig, mut ps: Vec<HoiPrediction>) -> Vec<HoiPrediction> {
    for p in &mut ps {
        p.time = rig.now();
    }
    ps
}

#[test]
fn matching_by_class_instance_human_interaction_and_horizon() {
    let cases: &[(&str, Status)] = &[
        (
            r#"object="cup" interaction="next_to" horizon="3""#,
            Status::Success,
        ),
        (
            r#"object="cup#2" interaction="next_to" horizon="3""#,
            Status::Success,
        ),
        (
            r#"object="cup#1" interaction="next_to" horizon="3""#,
            Status::Failure,
        ),
        (
            r#"object="*" interaction="next_to" horizon="3""#,
            Status::Success,
        ),
        (
            r#"object="bottle" interaction="next_to" horizon="3""#,
            Status::Failure,
        ),
        (
            r#"human="1" object="cup" interaction="next_to" horizon="3""#,
            Status::Failure,
        ),
        (
            r#"human="7" object="cup" interaction="next_to" horizon="3""#,
            Status::Success,
        ),
        (
            r#"object="cup" interaction="next_to" horizon="0""#,
            Status::Failure,
        ),
        (
            r#"object="cup" interaction="hold" horizon="3""#,
            Status::Failure,
        ),
        (
            r#"object="cup" interaction="next_to" horizon="3" threshold="0.8""#,
            Status::Failure,
        ),
        (
            r#"object="cup" interaction="next_to" horizon="3" compare="below" threshold="0.8""#,
            Status::Success,
        ),
        (r#"object="cup" interaction="wink_at""#, Status::Success),
    ];
    for (attrs, expected) in cases {
        let mut rig = Rig::new(attrs);
        let ps = at(
            &rig,
            vec![
                pred(1, "cup#1", "next_to", 3.0, 0.3),
                pred(7, "cup#2", "next_to", 3.0, 0.7),
                pred(7, "cup#2", "next_to", 0.0, 0.2),
                pred(7, "cup#2", "hold", 3.0, 0.1),
                pred(7, "cup#2", "wink_at", 0.0, 0.9),
            ],
        );
        rig.feed(ps);
        assert_eq!(rig.tick_after(20), *expected, "{attrs}");
    }
}

#[test]
fn outputs_the_most_confident_instance_with_its_confidence_and_pose() {
    let mut rig = Rig::new(
        r#"object="cup" interaction="hold" instance="{cup}" confidence="{p}" pose="{cup_pose}""#,
    );
    let ps = at(
        &rig,
        vec![
            pred(1, "cup#1", "hold", 0.0, 0.6),
            pred(1, "cup#2", "hold", 0.0, 0.9),
        ],
    );
    rig.feed(ps);
    let t = rig.now();
    rig.state().objects = vec![TrackedObject {
        instance: ObjectInstance::new("cup", 2),
        pose: ObjectPose::at(0.5, 0.1, 0.8),
        time: t,
    }];
    assert_eq!(rig.tick_after(20), Status::Success);
    assert_eq!(rig.bb("cup"), Some(Value::str("cup#2")));
    assert_eq!(rig.bb("p"), Some(Value::Double(0.9)));
    let pose = rig.bb("cup_pose").unwrap();
    assert_eq!(
        *pose.downcast_ref::<PoseValue>().unwrap(),
        PoseValue::from(ObjectPose::at(0.5, 0.1, 0.8))
    );
}

/// Confidence rising to 0.6, then jittering in [0.48, 0.52]: one status per 100 ms step.
fn run_jitter(attrs: &str) -> Vec<Status> {
    let rise = [0.1, 0.2, 0.3, 0.4, 0.5, 0.55, 0.6];
    let jitter = [0.49, 0.52, 0.48, 0.51, 0.50, 0.48, 0.52, 0.49, 0.51, 0.48];
    let mut rig = Rig::new(attrs);
    let mut out = Vec::new();
    for c in rise.iter().chain(jitter.iter()).chain(jitter.iter()) {
        let ps = at(&rig, vec![pred(1, "cup#1", "next_to", 3.0, *c)]);
        rig.feed(ps);
        out.push(rig.tick_after(100));
    }
    out
}

fn flips(s: &[Status]) -> usize {
    s.windows(2).filter(|w| w[0] != w[1]).count()
}

#[test]
fn hysteresis_holds_where_a_plain_threshold_flaps() {
    let base = r#"object="cup" interaction="next_to" horizon="3""#;
    let with = run_jitter(&format!(r#"{base} enter="0.55" exit="0.45""#));
    let plain = run_jitter(&format!(r#"{base} threshold="0.5""#));
    // Rising: 0.6 is the first value above enter = 0.55 (index 6); then true throughout.
    assert!(with[..6].iter().all(|s| *s == Status::Failure), "{with:?}");
    assert!(with[6..].iter().all(|s| *s == Status::Success), "{with:?}");
    assert_eq!(flips(&with), 1);
    // The plain threshold follows every crossing of 0.5.
    let after_rise = &plain[7..];
    assert!(after_rise.contains(&Status::Success) && after_rise.contains(&Status::Failure));
    assert!(flips(&plain) >= 10, "{} flips: {plain:?}", flips(&plain));
    eprintln!(
        "hysteresis: {} flip(s); plain 0.5 threshold: {} flips",
        flips(&with),
        flips(&plain)
    );
}

#[test]
fn stale_predictions_count_as_no_evidence() {
    for compare in ["above", "below"] {
        let threshold = if compare == "above" { "0.5" } else { "0.95" };
        let mut rig = Rig::new(&format!(
            r#"object="cup" interaction="hold" max_age="0.3" compare="{compare}" threshold="{threshold}""#
        ));
        let ps = at(&rig, vec![pred(1, "cup#1", "hold", 0.0, 0.9)]);
        rig.feed(ps);
        assert_eq!(rig.tick_after(100), Status::Success, "{compare}");
        assert_eq!(rig.tick_after(200), Status::Success, "{compare}: 0.3 s old");
        // The source stops updating: the prediction and the source go stale together.
        assert_eq!(rig.tick_after(50), Status::Failure, "{compare}: 0.35 s old");
        assert_eq!(rig.tick_after(1000), Status::Failure, "{compare}");
    }
}

#[test]
fn below_treats_a_fresh_source_without_the_pair_as_absence() {
    let mut rig = Rig::new(r#"object="cup" interaction="next_to" compare="below" max_age="0.5""#);
    rig.feed(Vec::new());
    assert_eq!(
        rig.tick_after(100),
        Status::Success,
        "fresh and empty: absent"
    );
    rig.state().health = Health::Stale;
    assert_eq!(
        rig.tick_after(100),
        Status::Failure,
        "a stale source says nothing"
    );
}

#[test]
fn dwell_needs_an_uninterrupted_run() {
    let mut rig = Rig::new(r#"object="cup" interaction="hold" dwell="0.3""#);
    let step = |rig: &mut Rig, c: f64| {
        let ps = at(rig, vec![pred(1, "cup#1", "hold", 0.0, c)]);
        rig.feed(ps);
        rig.tick_after(100)
    };
    assert_eq!(step(&mut rig, 0.9), Status::Failure); // on since 0.1 s
    assert_eq!(step(&mut rig, 0.9), Status::Failure); // 0.1 s
    assert_eq!(step(&mut rig, 0.9), Status::Failure); // 0.2 s
    assert_eq!(step(&mut rig, 0.9), Status::Success); // 0.3 s
    assert_eq!(step(&mut rig, 0.2), Status::Failure); // interrupted
    assert_eq!(step(&mut rig, 0.9), Status::Failure); // starts again
    assert_eq!(step(&mut rig, 0.9), Status::Failure);
    assert_eq!(step(&mut rig, 0.9), Status::Failure);
    assert_eq!(step(&mut rig, 0.9), Status::Success);
}

/// `still`: a cup taken and carried off at once never passes the dwell; one held where it
/// stands does, however much its estimate jitters within the limit.
#[test]
fn still_restarts_the_dwell_while_the_object_moves() {
    let mut rig = Rig::new(r#"object="cup" interaction="hold" dwell="0.3" still="0.03""#);
    let step = |rig: &mut Rig, x: f64| {
        let ps = at(rig, vec![pred(1, "cup#1", "hold", 0.0, 0.9)]);
        rig.feed(ps);
        let t = rig.now();
        rig.state().objects = vec![TrackedObject {
            instance: ObjectInstance::new("cup", 1),
            pose: ObjectPose::at(x, -0.2, 0.245),
            time: t,
        }];
        rig.tick_after(100)
    };
    // Carried away at 0.3 m/s: 3 cm per step, never 0.3 s within 3 cm of the start.
    for k in 0..8 {
        assert_eq!(
            step(&mut rig, 0.5 + 0.031 * k as f64),
            Status::Failure,
            "step {k}"
        );
    }
    // Put down and held still (±5 mm of estimate noise): the dwell runs from there.
    let base = 0.5 + 0.031 * 8.0;
    assert_eq!(step(&mut rig, base), Status::Failure);
    assert_eq!(step(&mut rig, base + 0.005), Status::Failure);
    assert_eq!(step(&mut rig, base - 0.005), Status::Failure);
    assert_eq!(step(&mut rig, base), Status::Success);
}

#[test]
fn ports_can_come_from_the_blackboard() {
    let mut rig = Rig::new(
        r#"object="cup" interaction="next_to" horizon="{horizon}" threshold="{threshold}""#,
    );
    rig.tree.set_entry("horizon", Value::Double(3.0)).unwrap();
    rig.tree.set_entry("threshold", Value::Double(0.7)).unwrap();
    let ps = at(&rig, vec![pred(1, "cup#1", "next_to", 3.0, 0.6)]);
    rig.feed(ps);
    assert_eq!(rig.tick_after(20), Status::Failure);
    rig.tree.set_entry("threshold", Value::Double(0.5)).unwrap();
    assert_eq!(rig.tick_after(20), Status::Success);
    rig.tree.set_entry("threshold", Value::Double(1.5)).unwrap();
    let err = rig.tree.tick(TickMode::ExactlyOnce).unwrap_err();
    assert!(format!("{err:?}").contains("not a confidence"), "{err:?}");
}

#[test]
fn bad_literals_are_load_errors() {
    let check = |attrs: &str| {
        let xml = format!(
            r#"<root BTCPP_format="4"><BehaviorTree ID="Main"><HoiCondition {attrs}/></BehaviorTree></root>"#
        );
        let set = format::load_text("bad.xml", None, &xml).unwrap();
        let mut res = Resources::new();
        res.insert(PerceptionState::new());
        match Tree::builder(Arc::new(registry()))
            .resources(res)
            .build(set)
        {
            Ok(_) => String::new(),
            Err(d) => d.to_plain(),
        }
    };
    assert!(check(r#"object="cup" interaction="next_to""#).is_empty());
    assert!(check(r#"object="cup" interaction="next_too""#).contains("did you mean `next_to`"));
    assert!(check(r#"object="cup" interaction="hold" compare="beyond""#).contains("`beyond`"));
    assert!(check(r#"object="cup#x" interaction="hold""#).contains("cup#x"));
    assert!(check(r#"human="bob" object="cup" interaction="hold""#).contains("`bob`"));
    assert!(
        check(r#"object="cup" interaction="hold" enter="0.4" exit="0.6""#)
            .contains("must not exceed")
    );
    assert!(check(r#"object="cup" interaction="hold" threshold="2""#).contains("not a confidence"));
    assert!(check(r#"object="cup" interaction="hold" max_age="-1""#).contains("non-negative"));
    assert!(check(r#"interaction="hold""#).contains("object"));
    // Without the resource the tree does not validate.
    let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="Main"><HoiCondition object="cup" interaction="hold"/></BehaviorTree></root>"#;
    let set = format::load_text("bad.xml", None, xml).unwrap();
    let err = Tree::builder(Arc::new(registry()))
        .build(set)
        .unwrap_err()
        .to_plain();
    assert!(err.contains("PerceptionState"), "{err}");
}

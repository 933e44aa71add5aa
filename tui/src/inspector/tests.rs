//! Every view rendered to ratatui's `TestBackend` from fixed states, snapshot-tested with insta.

use std::sync::Arc;
use std::time::Duration;

use bt_engine::{SimClock, TickMode, Tree, Value};
use ratatui::Terminal;
use ratatui::backend::TestBackend;

use super::state::{FeedSink, InspectorState, Tab};
use super::view;

const TREE: &str = r#"<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <ReactiveSequence name="guarded_task">
      <TestCondition id="human_present" value="{human_present}"/>
      <Fallback name="serve_or_wait">
        <SubTree ID="Serve" _autoremap="true"/>
        <TestAction id="wait" running="2"/>
      </Fallback>
    </ReactiveSequence>
  </BehaviorTree>
  <BehaviorTree ID="Serve">
    <Sequence name="serve">
      <TestAction id="grab" running="2"/>
      <AlwaysSuccess name="aim"/>
      <TestAction id="pour" running="50"/>
    </Sequence>
  </BehaviorTree>
</root>"#;

/// A state after `ticks` ticks of the fixed tree, at 20 ms a tick.
fn state_after(ticks: u32) -> InspectorState {
    let registry = crate::App::new().registry().unwrap();
    let set = bt_engine::format::load_text("pour_like.xml", None, TREE).unwrap();
    let clock = SimClock::new();
    let mut tree = Tree::builder(registry)
        .clock(Arc::new(clock.clone()))
        .entry("human_present", Value::Bool(true))
        .entry("threshold", Value::from_cli("0.5"))
        .build(set)
        .unwrap();
    let feed = FeedSink::default();
    tree.add_sink(Box::new(feed.clone()));
    for _ in 0..ticks {
        tree.tick(TickMode::Once).unwrap();
        clock.advance(Duration::from_millis(20));
    }
    // Written in the last tick: highlighted as touched.
    tree.set_entry("phase", Value::from_cli("pour")).unwrap();
    let mut state = InspectorState::new("pour_like.xml", false);
    state.set_snapshot(tree.snapshot());
    state.set_feed(&feed.feed.lock().unwrap());
    state
}

fn render(state: &InspectorState, width: u16, height: u16) -> String {
    let mut terminal = Terminal::new(TestBackend::new(width, height)).unwrap();
    terminal.draw(|f| view::draw(f, state)).unwrap();
    terminal.backend().to_string()
}

#[test]
fn small_terminal_tree_and_blackboard_tab() {
    insta::assert_snapshot!(render(&state_after(4), 80, 24));
}

#[test]
fn small_terminal_events_tab() {
    let mut s = state_after(4);
    s.tab = Tab::Events;
    insta::assert_snapshot!(render(&s, 80, 24));
}

#[test]
fn small_terminal_world_tabs_say_no_events_arrived() {
    let mut s = state_after(4);
    for (tab, kind) in [
        (Tab::Robot, "robot"),
        (Tab::Hoi, "prediction"),
        (Tab::Scene, "scene"),
    ] {
        s.tab = tab;
        let text = render(&s, 80, 24);
        assert!(text.contains(&format!("no `{kind}` events yet")), "{text}");
    }
    s.tab = Tab::Robot;
    insta::assert_snapshot!(render(&s, 80, 24));
}

/// Feeds `robot`, `scene` and `prediction` events, built per the run loop's schema
/// (docs/trace.md), through the inspector's sink, as the run loop's `emit_custom` would.
fn feed_world(state: &mut InspectorState, with_command: bool) {
    use bt_engine::{Event, EventSink};
    use serde_json::json;

    let feed = FeedSink::default();
    let mut sink = feed.clone();
    let mut emit = |kind: &str, tick: u64, time_ms: u64, fields: serde_json::Value| {
        let serde_json::Value::Object(fields) = fields else {
            unreachable!("fixtures are objects")
        };
        sink.event(&Event::Custom {
            kind,
            tick,
            time: Duration::from_millis(time_ms),
            fields: &fields,
        });
    };
    let command = if with_command {
        json!({"owner": 7, "node": "Main/guarded_task/serve_or_wait/Serve/serve/pour",
               "kind": "dmp", "progress": 0.62})
    } else {
        serde_json::Value::Null
    };
    emit(
        "robot",
        120,
        2400,
        json!({"tcp": [0.452, -0.081, 0.312, 0.707, 0.0, 0.707, 0.0], "tcp_speed": 0.134,
               "gripper_width": 0.041, "grasped": "bottle#1", "command": command,
               "safety": "ok", "q": [0.0, -0.42, 0.05, -2.1, 0.02, 1.71, 0.79]}),
    );
    emit(
        "scene",
        120,
        2400,
        json!({"objects": [
                  {"name": "cup#1", "class": "cup", "pose": [0.55, 0.20, 0.42, 1.0, 0.0, 0.0, 0.0]},
                  {"name": "cup#2", "class": "cup", "pose": [0.62, -0.25, 0.42, 1.0, 0.0, 0.0, 0.0]},
                  {"name": "bottle#1", "class": "bottle", "pose": [0.45, -0.08, 0.30, 1.0, 0.0, 0.0, 0.0]}],
               "humans": [{"id": 1, "position": [1.25, 0.10, 0.0], "heading": 3.0,
                           "hand": [0.95, 0.15, 0.9], "holding": null}],
               "liquid": {"in_bottle": 180, "in_cup": {"cup#1": 40}, "spilled": 2},
               "table": {"center": [0.6, 0.0, 0.4], "half_extents": [0.3, 0.5, 0.02]}}),
    );
    emit(
        "prediction",
        118,
        2360,
        json!({"source": "sim-oracle", "health": "fresh", "predictions": [
            {"human": 1, "object": "cup#2", "object_class": "cup", "interaction": "next_to",
             "horizon_s": 3.0, "confidence": 0.31, "time": 2.1},
            {"human": 1, "object": "cup#1", "object_class": "cup", "interaction": "next_to",
             "horizon_s": 3.0, "confidence": 0.71, "time": 2.3},
            {"human": 1, "object": "cup#1", "object_class": "cup", "interaction": "hold",
             "horizon_s": 1.5, "confidence": 0.5, "time": 2.3}]}),
    );
    state.set_feed(&feed.feed.lock().unwrap());
}

#[test]
fn small_terminal_robot_tab() {
    let mut s = state_after(4);
    feed_world(&mut s, true);
    s.tab = Tab::Robot;
    let text = render(&s, 80, 24);
    assert!(text.contains("bottle#1"), "{text}");
    assert!(text.contains("62%"), "{text}");
    insta::assert_snapshot!(text);
}

#[test]
fn robot_without_a_command_says_so() {
    let mut s = state_after(4);
    feed_world(&mut s, false);
    s.tab = Tab::Robot;
    let text = render(&s, 80, 24);
    assert!(text.contains("none (no active command)"), "{text}");
}

#[test]
fn small_terminal_hoi_tab_marks_the_threshold() {
    let mut s = state_after(4);
    feed_world(&mut s, true);
    s.tab = Tab::Hoi;
    let text = render(&s, 80, 24);
    // Default blackboard threshold 0.5: the most confident first, the mark in the 6th cell.
    assert!(text.contains("threshold 0.50"), "{text}");
    assert!(text.contains("█████┃█░░░ 0.71"), "{text}");
    insta::assert_snapshot!(text);
}

#[test]
fn the_threshold_comes_from_the_blackboard_else_half() {
    let mut s = state_after(4);
    feed_world(&mut s, true);
    assert_eq!(s.threshold(), 0.5);
    if let Some(snap) = &mut s.snapshot {
        for e in &mut snap.blackboard {
            if e.key == "threshold" {
                e.value = Some(Value::Double(0.8));
            }
        }
    }
    assert_eq!(s.threshold(), 0.8);
    s.tab = Tab::Hoi;
    let text = render(&s, 80, 24);
    assert!(text.contains("threshold 0.80"), "{text}");
    assert!(text.contains("███████░┃░ 0.71"), "{text}");
    if let Some(snap) = &mut s.snapshot {
        snap.blackboard.retain(|e| e.key != "threshold");
    }
    assert_eq!(s.threshold(), 0.5);
}

#[test]
fn small_terminal_scene_tab() {
    let mut s = state_after(4);
    feed_world(&mut s, true);
    s.tab = Tab::Scene;
    let text = render(&s, 80, 24);
    assert!(
        text.contains("c1") && text.contains("H1") && text.contains("base"),
        "{text}"
    );
    insta::assert_snapshot!(text);
}

#[test]
fn large_terminal_tiles_every_view_with_the_world() {
    let mut s = state_after(4);
    feed_world(&mut s, true);
    let text = render(&s, 160, 48);
    for title in [
        "Tree",
        "Blackboard",
        "Events",
        "Robot",
        "HOI predictions",
        "Scene",
    ] {
        assert!(text.contains(title), "{title} missing:\n{text}");
    }
    insta::assert_snapshot!(text);
}

/// A state with the entries a served-drink run writes (`{bottle#1_pose}`, a home pose) and
/// a prediction about human 101.
fn state_with_poses_and_human_101() -> InspectorState {
    use bt_engine::{Event, EventSink};
    use serde_json::json;

    let mut s = state_after(4);
    if let Some(snap) = &mut s.snapshot {
        let template = snap.blackboard[0].clone();
        for (key, value) in [
            ("bottle#1_pose", "0.452;-0.081;0.300;1;0;0;0"),
            ("bottle_home_pose", "0.450;-0.080;0.300;1;0;0;0"),
            ("cup#2_pose", "0.620;-0.250;0.420;1;0;0;0"),
        ] {
            let mut e = template.clone();
            e.key = key.into();
            e.type_name = "Pose".into();
            e.value = Some(Value::from_cli(value));
            e.writer = Some("Main/guarded_task/detect".into());
            snap.blackboard.push(e);
        }
    }
    let feed = FeedSink::default();
    let mut sink = feed.clone();
    let fields = json!({"source": "sim-model", "health": "fresh", "predictions": [
        {"human": 101, "object": "cup#2", "object_class": "cup", "interaction": "hold",
         "horizon_s": 3.0, "confidence": 0.81, "time": 2.3},
        {"human": 7, "object": "cup#2", "object_class": "cup", "interaction": "next_to",
         "horizon_s": 1.0, "confidence": 0.2, "time": 2.3}]});
    let serde_json::Value::Object(fields) = fields else {
        unreachable!("an object")
    };
    sink.event(&Event::Custom {
        kind: "prediction",
        tick: 4,
        time: Duration::from_millis(80),
        fields: &fields,
    });
    s.set_feed(&feed.feed.lock().unwrap());
    s
}

#[test]
fn at_120x40_blackboard_keys_and_human_ids_are_whole() {
    let s = state_with_poses_and_human_101();
    let text = render(&s, 120, 40);
    for key in [
        "bottle#1_pose",
        "bottle_home_pose",
        "cup#2_pose",
        "human_present",
    ] {
        assert!(text.contains(key), "{key}:\n{text}");
    }
    assert!(text.contains("H101 "), "{text}");
    assert!(text.contains("H7 "), "{text}");
    insta::assert_snapshot!(text);
}

#[test]
fn at_80x24_keys_ids_and_node_names_are_whole() {
    let mut s = state_with_poses_and_human_101();
    let text = render(&s, 80, 24);
    for key in ["bottle#1_pose", "bottle_home_pose", "human_present"] {
        assert!(text.contains(key), "{key}:\n{text}");
    }
    // Status as a symbol: no status word in the tree panel, the names whole.
    let tree: String = text
        .lines()
        .skip(2)
        .map(|l| l.split('│').nth(1).unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n");
    for word in ["RUNNING", "SUCCESS", "IDLE"] {
        assert!(!tree.contains(word), "{word}:\n{tree}");
    }
    for name in [
        "ReactiveSequence guarded_task",
        "Fallback serve_or_wait",
        "AlwaysSuccess aim",
    ] {
        assert!(tree.contains(name), "{name}:\n{tree}");
    }
    s.tab = Tab::Hoi;
    let hoi = render(&s, 80, 24);
    assert!(hoi.contains("H101 cup#2 hold"), "{hoi}");
    insta::assert_snapshot!(text);
}

#[test]
fn long_node_names_wrap_under_the_type_and_keep_the_selection_on_screen() {
    let registry = crate::App::new().registry().unwrap();
    let long = "a_very_long_node_name_that_cannot_fit_beside_its_type_in_a_small_terminal";
    let xml = format!(
        r#"<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence name="outer">
      <AlwaysSuccess name="{long}"/>
      <TestAction id="last" running="-1"/>
    </Sequence>
  </BehaviorTree>
</root>"#
    );
    let set = bt_engine::format::load_text("long.xml", None, &xml).unwrap();
    let clock = SimClock::new();
    let mut tree = Tree::builder(registry)
        .clock(Arc::new(clock.clone()))
        .build(set)
        .unwrap();
    tree.tick(TickMode::Once).unwrap();
    let mut state = InspectorState::new("long.xml", false);
    state.set_snapshot(tree.snapshot());
    let text = render(&state, 80, 24);
    let tree_text: String = text
        .lines()
        .skip(2)
        .map(|l| l.split('│').nth(1).unwrap_or("").trim())
        .collect();
    assert!(tree_text.contains(long), "{text}");
    // The running action, after the wrapped row, is on screen and selected (followed).
    assert!(text.contains("TestAction"), "{text}");
    insta::assert_snapshot!(text);
}

#[test]
fn first_row_keeps_the_selection_whole_on_screen() {
    use super::view::first_row_for_tests as first_row;
    // One line each: as before wrapping existed.
    assert_eq!(first_row(&[1; 30], 0, 10), 0);
    assert_eq!(first_row(&[1; 30], 20, 10), 14);
    assert_eq!(first_row(&[1; 30], 29, 10), 20);
    // A tall selected row: it fits whole, fewer rows above it.
    assert_eq!(first_row(&[1, 1, 1, 1, 1, 6, 1], 5, 8), 3);
    assert_eq!(first_row(&[], 0, 8), 0);
}

#[test]
fn a_sampled_feed_records_a_tick_when_enough_wall_time_passed() {
    use super::state::should_record;
    let t0 = std::time::Instant::now();
    let every = Duration::from_millis(5);
    assert!(should_record(None, t0, every));
    assert!(!should_record(
        Some(t0),
        t0 + Duration::from_millis(4),
        every
    ));
    assert!(should_record(
        Some(t0),
        t0 + Duration::from_millis(5),
        every
    ));
    // An instant before the last recorded one records nothing (and does not panic).
    assert!(!should_record(Some(t0 + every), t0, every));
}

#[test]
fn a_malformed_world_event_is_reported_not_fatal() {
    use bt_engine::{Event, EventSink};
    let feed = FeedSink::default();
    let mut sink = feed.clone();
    let fields = serde_json::Map::from_iter([("tcp".to_string(), serde_json::json!("x"))]);
    sink.event(&Event::Custom {
        kind: "robot",
        tick: 3,
        time: Duration::ZERO,
        fields: &fields,
    });
    let f = feed.feed.lock().unwrap();
    assert_eq!(f.world.rejected, 1);
    assert!(f.lines.iter().any(|l| l.text.contains("ignored")));
}

#[test]
fn large_terminal_tiles_every_view() {
    insta::assert_snapshot!(render(&state_after(4), 140, 40));
}

#[test]
fn ghosts_show_the_last_status_of_idle_nodes() {
    // After the first grab finished, the condition is back to... still ticking; the
    // grab action completed, so it shows as IDLE with its ghost SUCCESS once its parent
    // moved on and reset it.
    let mut s = state_after(4);
    s.run.paused = true;
    let text = render(&s, 100, 24);
    assert!(text.contains("PAUSED"));
    insta::assert_snapshot!(text);
}

#[test]
fn collapsed_subtree_hides_its_children() {
    let mut s = state_after(4);
    s.follow = false;
    s.selected = 3; // the SubTree node
    s.set_collapsed(true);
    insta::assert_snapshot!(render(&s, 80, 24));
}

#[test]
fn rejected_reload_keeps_its_diagnostic_on_screen() {
    let mut s = state_after(4);
    s.reload_error = Some(
        "pour_like.xml:3:5: unknown node `ReactiveSequenc`\n  help: did you mean `ReactiveSequence`?"
            .to_string(),
    );
    s.tab = Tab::Events;
    insta::assert_snapshot!(render(&s, 80, 24));
}

#[test]
fn the_header_keeps_the_last_reload() {
    let mut s = state_after(4);
    s.last_reload = Some((3, true));
    let ok = render(&s, 100, 6);
    assert!(ok.contains(" reloaded at tick 3 "), "{ok}");
    s.last_reload = Some((4, false));
    insta::assert_snapshot!(render(&s, 100, 6));
}

#[test]
fn breakpoint_and_help_overlay() {
    let mut s = state_after(4);
    s.run.at_breakpoint = Some(("Serve/serve/pour".to_string(), 5));
    s.breakpoints
        .insert("Main/guarded_task/serve_or_wait/Serve/serve/pour".to_string());
    s.show_help = true;
    insta::assert_snapshot!(render(&s, 80, 24));
}

#[test]
fn search_selects_the_matching_node() {
    let mut s = state_after(4);
    s.search = "wait".to_string();
    assert!(s.find_next());
    let path = s.selected_path().unwrap_or_default().to_string();
    assert!(path.contains("wait"), "{path}");
    s.search_input = Some("wai".to_string());
    insta::assert_snapshot!(render(&s, 80, 24));
}

#[test]
fn empty_state_waits_for_the_first_tick() {
    let s = InspectorState::new("pour_like.xml", true);
    insta::assert_snapshot!(render(&s, 80, 24));
}

#[test]
fn tiny_terminals_do_not_panic() {
    let mut s = state_after(4);
    s.show_help = true;
    s.reload_error = Some("x.xml:1:1: broken".to_string());
    for (w, h) in [(1, 1), (10, 4), (30, 8), (80, 5)] {
        let _ = render(&s, w, h);
    }
}

#[test]
fn finished_run_says_so_in_the_header() {
    let mut s = state_after(4);
    s.run.finished = Some(bt_engine::Status::Failure);
    let text = render(&s, 100, 24);
    assert!(text.contains("FINISHED: FAILURE"), "{text}");
    insta::assert_snapshot!(text);
}

fn buffer(state: &InspectorState, width: u16, height: u16) -> ratatui::buffer::Buffer {
    let mut terminal = Terminal::new(TestBackend::new(width, height)).unwrap();
    terminal.draw(|f| view::draw(f, state)).unwrap();
    terminal.backend().buffer().clone()
}

#[test]
fn no_color_means_no_colours() {
    use ratatui::style::Color;
    let mut s = state_after(4);
    s.reload_error = Some("x.xml:1:1: broken".to_string());
    let plain = buffer(&s, 140, 40);
    assert!(
        plain
            .content()
            .iter()
            .all(|c| c.fg == Color::Reset && c.bg == Color::Reset)
    );
    s.color = true;
    let coloured = buffer(&s, 140, 40);
    assert!(coloured.content().iter().any(|c| c.fg == Color::Yellow));
    assert!(coloured.content().iter().any(|c| c.fg == Color::Green));
}

#[test]
fn keys_steer_the_run_loop_and_the_view() {
    use ratatui::crossterm::event::KeyCode;

    use super::{KeyResult, handle_key};
    use crate::run_loop::Control;

    let (tx, rx) = std::sync::mpsc::channel();
    let (rtx, rrx) = std::sync::mpsc::channel();
    let mut s = state_after(4);
    let key = |s: &mut InspectorState, k: KeyCode| handle_key(s, k, &tx, &rtx);
    assert_eq!(key(&mut s, KeyCode::Char('+')), KeyResult::Continue);
    assert_eq!(
        rx.try_recv().unwrap(),
        Control::SetSpeed(bt_engine::Speed::Factor(2.0))
    );
    for _ in 0..10 {
        key(&mut s, KeyCode::Char('-'));
    }
    assert_eq!(s.run.speed, bt_engine::Speed::Factor(0.25));
    for _ in 0..10 {
        key(&mut s, KeyCode::Char('+'));
    }
    assert_eq!(s.run.speed, bt_engine::Speed::Max);
    while rx.try_recv().is_ok() {}
    key(&mut s, KeyCode::Char(' '));
    key(&mut s, KeyCode::Char('s'));
    key(&mut s, KeyCode::Char('r'));
    assert_eq!(rx.try_recv().unwrap(), Control::TogglePause);
    assert_eq!(rx.try_recv().unwrap(), Control::Step);
    assert_eq!(rx.try_recv().unwrap(), Control::ReloadNow);
    // Search by typing.
    for k in [
        KeyCode::Char('/'),
        KeyCode::Char('a'),
        KeyCode::Char('i'),
        KeyCode::Char('m'),
    ] {
        key(&mut s, k);
    }
    key(&mut s, KeyCode::Enter);
    assert!(s.selected_path().unwrap().ends_with("/aim"));
    // Breakpoint and forced result on the selection.
    key(&mut s, KeyCode::Char('b'));
    assert_eq!(rx.try_recv().unwrap(), Control::AddBreakpoint(s.selected));
    key(&mut s, KeyCode::Char('F'));
    assert_eq!(
        rx.try_recv().unwrap(),
        Control::ForceNext(s.selected, bt_engine::Status::Failure)
    );
    // At a breakpoint, space continues the tree instead of pausing it.
    s.run.at_breakpoint = Some(("Main/x".to_string(), 5));
    key(&mut s, KeyCode::Char(' '));
    assert_eq!(rrx.try_recv().unwrap(), bt_engine::hooks::Resume::Continue);
    assert!(rx.try_recv().is_err());
    assert_eq!(key(&mut s, KeyCode::Char('q')), KeyResult::Quit);
}

#[test]
fn help_lists_every_key_live_and_in_replay() {
    let mut s = state_after(4);
    s.show_help = true;
    let text = render(&s, 80, 24);
    for (k, what) in view::KEYS {
        assert!(
            text.contains(k) && text.contains(what),
            "`{k}` missing:\n{text}"
        );
    }
    s.replay = Some(super::replay::ReplayView {
        at: Duration::from_secs(1),
        end: Duration::from_secs(2),
        playing: false,
    });
    let text = render(&s, 80, 24);
    for (k, what) in view::REPLAY_KEYS {
        assert!(
            text.contains(k) && text.contains(what),
            "`{k}` missing:\n{text}"
        );
    }
    insta::assert_snapshot!(text);
}

#[test]
fn every_key_the_help_names_does_something() {
    use ratatui::crossterm::event::KeyCode;

    use super::handle_key;

    // Each key of the live inspector, one per KEYS row: it changes the view state or sends
    // a control (the rows are checked against the list so a new key needs a help line).
    let (tx, rx) = std::sync::mpsc::channel();
    let (rtx, _rrx) = std::sync::mpsc::channel();
    let keys = [
        KeyCode::Char(' '),
        KeyCode::Char('s'),
        KeyCode::Char('+'),
        KeyCode::Char('r'),
        KeyCode::Char('b'),
        KeyCode::Char('f'),
        KeyCode::Char('/'),
    ];
    let mut s = state_after(4);
    for k in keys {
        while rx.try_recv().is_ok() {}
        let before = format!("{:?}", (&s.search_input, s.run.speed, &s.message));
        handle_key(&mut s, k, &tx, &rtx);
        let after = format!("{:?}", (&s.search_input, s.run.speed, &s.message));
        assert!(
            rx.try_recv().is_ok() || before != after,
            "{k:?} did nothing"
        );
        s.search_input = None;
    }
    for (k, tab) in [
        ('1', Tab::Blackboard),
        ('3', Tab::Robot),
        ('4', Tab::Hoi),
        ('5', Tab::Scene),
    ] {
        handle_key(&mut s, KeyCode::Char(k), &tx, &rtx);
        assert_eq!(s.tab, tab);
    }
    handle_key(&mut s, KeyCode::Tab, &tx, &rtx);
    assert_eq!(s.tab, Tab::Blackboard);
    handle_key(&mut s, KeyCode::Char('?'), &tx, &rtx);
    assert!(s.show_help);
    assert_eq!(
        view::KEYS.len(),
        14,
        "a key was added or removed: update this test"
    );
}

#[test]
fn a_reload_names_the_changed_file_and_the_nodes_kept_and_halted() {
    use bt_engine::{Event, EventSink};
    let feed = FeedSink::default();
    let mut sink = feed.clone();
    sink.event(&Event::Reload {
        tick: 40,
        ok: true,
        file: "trees/inc/grasp.xml",
        diagnostic: None,
    });
    let kept = ["Main/serve".to_string(), "Main/serve/pour".to_string()];
    let halted = ["Main/serve/wait".to_string()];
    sink.event(&Event::ReloadNodes {
        tick: 40,
        file: "trees/inc/grasp.xml",
        kept: &kept,
        restarted: &[],
        halted: &halted,
    });
    let mut s = state_after(4);
    s.set_feed(&feed.feed.lock().unwrap());
    s.tab = Tab::Events;
    let text = render(&s, 80, 24);
    assert!(text.contains("reloaded trees/inc/grasp.xml"), "{text}");
    assert!(text.contains("kept running: serve, pour"), "{text}");
    assert!(text.contains("halted: wait"), "{text}");
}

#[test]
fn a_gated_feed_records_only_ticks_that_began_with_the_gate_open() {
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};

    use bt_engine::{Event, EventSink};

    let gate = Arc::new(AtomicBool::new(false));
    let feed = FeedSink::gated(gate.clone());
    let mut sink = feed.clone();
    let info = bt_engine::NodeInfo {
        uid: 0,
        path: "Main/work".to_string(),
        type_name: "TestAction".to_string(),
        name: "work".to_string(),
        parent: None,
        children: Vec::new(),
        kind: bt_engine::def::NodeKind::Action,
        span: bt_engine::Span::default(),
        def_hash: 0,
    };
    let status = |tick: u64| Event::Status {
        tick,
        time: Duration::ZERO,
        node: &info,
        status: bt_engine::Status::Running,
        prev: bt_engine::Status::Idle,
    };
    sink.event(&status(1)); // closed: skipped
    gate.store(true, Ordering::Relaxed);
    // A world event between ticks is recorded while the gate is open, and leaves it open.
    let robot = serde_json::json!({"tcp": [0.4, 0.0, 0.3, 1.0, 0.0, 0.0, 0.0]});
    let serde_json::Value::Object(robot) = robot else {
        unreachable!("an object")
    };
    sink.event(&Event::Custom {
        kind: "robot",
        tick: 1,
        time: Duration::ZERO,
        fields: &robot,
    });
    assert!(gate.load(Ordering::Relaxed));
    sink.event(&status(2)); // opened before tick 2: recorded, and the gate closes
    sink.event(&status(2)); // the same tick: recorded too
    assert!(!gate.load(Ordering::Relaxed));
    sink.event(&status(3)); // closed again: skipped
    sink.event(&Event::Log {
        tick: 3,
        time: Duration::ZERO,
        level: bt_engine::event::LogLevel::Warn,
        message: "always recorded",
        path: None,
    });
    let f = feed.feed.lock().unwrap();
    let ticks: Vec<u64> = f.lines.iter().map(|l| l.tick).collect();
    assert_eq!(ticks, vec![2, 2, 3]);
    assert_eq!(f.world.robot.as_ref().map(|r| r.tick), Some(1));
    // Skips are handed over with the next recorded event: ticks 1 and 3.
    assert_eq!(f.skipped, 2);
}

#[test]
fn the_feed_is_copied_incrementally_and_matches_a_full_copy() {
    use super::state::{EventKind, EventLine, FEED_CAPACITY, Feed};
    let line = |i: u64| EventLine {
        tick: i,
        kind: EventKind::Reloaded,
        text: format!("line {i}"),
    };
    let mut feed = Feed::default();
    let mut incremental = InspectorState::new("x.xml", false);
    // Copied after every few pushes, past the feed's capacity (the oldest are dropped).
    for i in 0..(FEED_CAPACITY as u64 * 2 + 7) {
        feed.push(line(i));
        feed.version += 1;
        if i % 3 == 0 || i % 97 == 0 {
            incremental.set_feed(&feed);
        }
    }
    incremental.set_feed(&feed);
    let mut full = InspectorState::new("x.xml", false);
    full.set_feed(&feed);
    assert_eq!(incremental.events, full.events);
    assert_eq!(incremental.events.len(), FEED_CAPACITY);
    assert_eq!(
        incremental.events.last().map(|e| e.tick),
        Some(FEED_CAPACITY as u64 * 2 + 6)
    );
    // A far-behind reader (more pushed than the feed holds) gets the whole feed again.
    let mut late = InspectorState::new("x.xml", false);
    late.set_feed(&feed);
    for i in 0..(FEED_CAPACITY as u64 + 1) {
        feed.push(line(10_000 + i));
    }
    feed.version += 1;
    late.set_feed(&feed);
    assert_eq!(late.events, feed.lines.iter().cloned().collect::<Vec<_>>());
    // Another feed (a replay rebuilt after seeking back) replaces the lines.
    let mut rebuilt = Feed::default();
    rebuilt.push(line(1));
    rebuilt.version += 1;
    late.set_feed(&rebuilt);
    assert_eq!(late.events, vec![line(1)]);
}

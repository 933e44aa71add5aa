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
fn small_terminal_world_tab_says_nothing_is_connected() {
    let mut s = state_after(4);
    s.tab = Tab::World;
    insta::assert_snapshot!(render(&s, 80, 24));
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

//! Drawing the inspector from an [`InspectorState`]: the header, the tree (always visible),
//! the blackboard, events and robot/HOI/scene panels — tiled on large terminals, tabs beside
//! the tree at 80×24 — the footer, the search prompt and the keys (`?`).

use bt_engine::def::NodeKind;
use bt_engine::{Speed, Status, Value};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Cell, Clear, Paragraph, Row, Table, Tabs, Wrap};

use super::panels;
use super::state::{EventKind, InspectorState, Tab};

/// Terminals at least this wide and tall tile every view; smaller ones use tabs.
pub const TILE_MIN: (u16, u16) = (120, 32);

/// The keys, as `?` shows them.
pub const KEYS: &[(&str, &str)] = &[
    ("space / p", "pause / resume"),
    ("s", "step one tick (continue at a breakpoint)"),
    ("+ / -", "speed ×0.25 … ×8 … max"),
    ("r", "reload the tree file now"),
    ("b / B", "breakpoint on the selected node / clear all"),
    ("c", "continue from a breakpoint"),
    (
        "f / F",
        "force the selected node's next result SUCCESS / FAILURE",
    ),
    ("/ , n", "search by name / next match"),
    ("↑ ↓ / j k", "select"),
    ("← → / h l", "collapse / expand"),
    ("a", "follow the running node"),
    (
        "tab / 1…5",
        "switch the side view (80×24: board, events, robot, HOI, scene)",
    ),
    ("?", "show / hide these keys"),
    ("q", "quit (halts the tree safely)"),
];

/// The keys of `hoi-bt monitor` (a remote tree: nothing to pause or step from here).
pub const MONITOR_KEYS: &[(&str, &str)] = &[
    ("r", "fetch the tree again"),
    ("/ , n", "search by name / next match"),
    ("↑ ↓ / j k", "select"),
    ("h / l", "collapse / expand"),
    ("a", "follow the running node"),
    (
        "tab / 1…5",
        "switch the side view (80×24: board, events, robot, HOI, scene)",
    ),
    ("?", "show / hide these keys"),
    ("q / Ctrl-C", "quit (the remote tree runs on)"),
];

/// The keys of `hoi-bt replay`, as `?` shows them there.
pub const REPLAY_KEYS: &[(&str, &str)] = &[
    ("space / p", "play / pause"),
    ("s / S", "step one tick forward / back"),
    ("← / →", "seek 1 s back / forward"),
    ("PgUp / PgDn", "seek 10 s back / forward"),
    ("Home / End", "the start / the end of the trace"),
    ("+ / -", "playback speed ×0.25 … ×8 … max (×64)"),
    ("/ , n", "search by name / next match"),
    ("↑ ↓ / j k", "select"),
    ("h / l", "collapse / expand"),
    ("a", "follow the running node"),
    (
        "tab / 1…5",
        "switch the side view (80×24: board, events, robot, HOI, scene)",
    ),
    ("?", "show / hide these keys"),
    ("q", "quit"),
];

fn fg(state: &InspectorState, c: Color) -> Style {
    if state.color {
        Style::default().fg(c)
    } else {
        Style::default()
    }
}

/// The colour of a status word.
fn status_style(state: &InspectorState, s: Status) -> Style {
    let c = match s {
        Status::Running => Color::Yellow,
        Status::Success => Color::Green,
        Status::Failure => Color::Red,
        Status::Skipped => Color::Blue,
        Status::Idle => Color::DarkGray,
    };
    fg(state, c).add_modifier(if s == Status::Idle {
        Modifier::empty()
    } else {
        Modifier::BOLD
    })
}

/// The glyph of a node's kind.
fn glyph(kind: NodeKind, type_name: &str) -> &'static str {
    match kind {
        NodeKind::Control => match type_name {
            t if t.contains("Sequence") => "→",
            t if t.contains("Fallback") => "?",
            t if t.contains("Parallel") => "⇉",
            _ => "◇",
        },
        NodeKind::Decorator => "◈",
        NodeKind::Action => "●",
        NodeKind::Condition => "◆",
        NodeKind::SubTree => "⎘",
    }
}

fn speed_text(s: Speed) -> String {
    match s {
        Speed::Max => "max".to_string(),
        Speed::Factor(x) => format!("×{x}"),
    }
}

/// The inspector drawn on a `width × height` off-screen buffer, as plain text: one line per
/// row, trailing blanks trimmed (`hoi-bt replay --dump-at`).
pub fn render_text(state: &InspectorState, width: u16, height: u16) -> String {
    let mut terminal =
        match ratatui::Terminal::new(ratatui::backend::TestBackend::new(width, height)) {
            Ok(t) => t,
            Err(never) => match never {},
        };
    if let Err(never) = terminal.draw(|f| draw(f, state)) {
        match never {}
    }
    let buffer = terminal.backend().buffer();
    let mut out = String::new();
    for y in 0..buffer.area.height {
        let mut row = String::new();
        let mut skip = 0usize;
        for x in 0..buffer.area.width {
            if skip > 0 {
                skip -= 1;
                continue;
            }
            let sym = buffer[(x, y)].symbol();
            row.push_str(sym);
            skip = unicode_width(sym).saturating_sub(1);
        }
        out.push_str(row.trim_end());
        out.push('\n');
    }
    out
}

/// Columns a cell's symbol takes (wide characters fill the next cell with a blank).
fn unicode_width(s: &str) -> usize {
    use ratatui::text::Span;
    Span::raw(s).width().max(1)
}

/// Draws the whole inspector.
pub fn draw(frame: &mut Frame<'_>, state: &InspectorState) {
    let area = frame.area();
    let [header, body, footer] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(3),
        Constraint::Length(1),
    ])
    .areas(area);
    draw_header(frame, header, state);
    let body = match &state.reload_error {
        Some(text) => {
            let wanted = text.lines().count() as u16 + 2;
            let [views, diag] = Layout::vertical([
                Constraint::Min(3),
                Constraint::Length(wanted.min(body.height / 2)),
            ])
            .areas(body);
            draw_reload_error(frame, diag, state, text);
            views
        }
        None => body,
    };
    if area.width >= TILE_MIN.0 && area.height >= TILE_MIN.1 {
        // Tiled: the tree over the events on the left; blackboard and robot, then HOI
        // predictions and the scene on the right.
        let [left, right] =
            Layout::horizontal([Constraint::Percentage(45), Constraint::Percentage(55)])
                .areas(body);
        let [tree, ev] =
            Layout::vertical([Constraint::Percentage(62), Constraint::Percentage(38)]).areas(left);
        draw_tree_column(frame, tree, state);
        draw_events(frame, ev, state);
        let [top, bottom] =
            Layout::vertical([Constraint::Percentage(45), Constraint::Percentage(55)]).areas(right);
        let [bb, robot] =
            Layout::horizontal([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(top);
        let [hoi, scene] =
            Layout::horizontal([Constraint::Percentage(55), Constraint::Percentage(45)])
                .areas(bottom);
        draw_blackboard(frame, bb, state);
        panels::draw_robot(frame, robot, state);
        panels::draw_predictions(frame, hoi, state);
        panels::draw_scene(frame, scene, state);
    } else {
        let [left, right] =
            Layout::horizontal([Constraint::Percentage(55), Constraint::Percentage(45)])
                .areas(body);
        draw_tree_column(frame, left, state);
        let [tabs, content] =
            Layout::vertical([Constraint::Length(1), Constraint::Min(1)]).areas(right);
        let titles: Vec<String> = Tab::ALL
            .iter()
            .enumerate()
            .map(|(i, t)| format!("{} {}", i + 1, t.title()))
            .collect();
        let selected = Tab::ALL.iter().position(|t| *t == state.tab).unwrap_or(0);
        frame.render_widget(
            Tabs::new(titles)
                .select(selected)
                .padding("", "")
                .divider(" ")
                .highlight_style(Style::default().add_modifier(Modifier::REVERSED)),
            tabs,
        );
        match state.tab {
            Tab::Blackboard => draw_blackboard(frame, content, state),
            Tab::Events => draw_events(frame, content, state),
            Tab::Robot => panels::draw_robot(frame, content, state),
            Tab::Hoi => panels::draw_predictions(frame, content, state),
            Tab::Scene => panels::draw_scene(frame, content, state),
        }
    }
    draw_footer(frame, footer, state);
    if state.show_help {
        draw_help(frame, area, state);
    }
}

fn draw_header(frame: &mut Frame<'_>, area: Rect, state: &InspectorState) {
    let (tick, time, root) = match &state.snapshot {
        Some(s) => (
            s.tick,
            s.time.as_secs_f64(),
            s.stats.first().map(|x| x.status).unwrap_or(Status::Idle),
        ),
        None => (0, 0.0, Status::Idle),
    };
    let root_shown = match (root, state.run.finished) {
        (Status::Idle, Some(done)) => done,
        _ => root,
    };
    let mode = if let Some(r) = &state.replay {
        Span::styled(
            format!(
                " REPLAY {} {:.2} / {:.2} s ",
                if r.playing { "▶" } else { "⏸" },
                r.at.as_secs_f64(),
                r.end.as_secs_f64()
            ),
            Style::default().add_modifier(Modifier::BOLD | Modifier::REVERSED),
        )
    } else if let Some(r) = &state.remote {
        match (&r.error, r.connected) {
            (None, true) => Span::styled(
                " MONITOR ● connected ",
                fg(state, Color::Green).add_modifier(Modifier::BOLD),
            ),
            (Some(e), true) => Span::styled(
                format!(" MONITOR ● connected ({e}) "),
                fg(state, Color::Yellow).add_modifier(Modifier::BOLD),
            ),
            (e, false) => Span::styled(
                format!(
                    " MONITOR ✗ not connected: {} ",
                    e.as_deref().unwrap_or("waiting for the publisher")
                ),
                fg(state, Color::Red).add_modifier(Modifier::BOLD | Modifier::REVERSED),
            ),
        }
    } else if let Some((path, _)) = &state.run.at_breakpoint {
        Span::styled(
            format!(" BREAK before {path} "),
            fg(state, Color::Magenta).add_modifier(Modifier::BOLD | Modifier::REVERSED),
        )
    } else if let Some(e) = &state.run.ended {
        Span::styled(
            format!(" ENDED: {e} "),
            Style::default().add_modifier(Modifier::BOLD),
        )
    } else if let Some(done) = state.run.finished {
        Span::styled(
            format!(" FINISHED: {done} (space: run again) "),
            Style::default().add_modifier(Modifier::BOLD),
        )
    } else if state.run.paused {
        Span::styled(
            " PAUSED ",
            Style::default().add_modifier(Modifier::REVERSED),
        )
    } else {
        Span::raw(" ▶ ")
    };
    let mut spans = vec![
        Span::styled(" hoi-bt ", Style::default().add_modifier(Modifier::BOLD)),
        Span::raw(format!("{} ", state.file)),
        Span::raw("root "),
        Span::styled(root_shown.as_str(), status_style(state, root_shown)),
        Span::raw(if state.remote.is_some() {
            // A remote tree's tick and clock are not on the wire: polls and wall time.
            format!("  poll {tick}  watched {time:.1} s ")
        } else {
            format!(
                "  tick {tick}  t {time:.3} s  {}",
                speed_text(state.run.speed)
            )
        }),
        mode,
    ];
    match state.last_reload {
        Some((tick, true)) => spans.push(Span::styled(
            format!(" reloaded at tick {tick} "),
            fg(state, Color::Green),
        )),
        Some((tick, false)) => spans.push(Span::styled(
            format!(" reload rejected at tick {tick} "),
            fg(state, Color::Red),
        )),
        None => {}
    }
    let line = Line::from(spans);
    frame.render_widget(Paragraph::new(line), area);
}

fn draw_tree_column(frame: &mut Frame<'_>, area: Rect, state: &InspectorState) {
    draw_tree(frame, area, state);
}

/// The rejected reload's diagnostic, full width under the views, until a reload succeeds.
fn draw_reload_error(frame: &mut Frame<'_>, area: Rect, state: &InspectorState, text: &str) {
    let block = Block::bordered()
        .title(" reload rejected — the old tree runs on ")
        .border_style(fg(state, Color::Red));
    frame.render_widget(
        Paragraph::new(text).block(block).wrap(Wrap { trim: false }),
        area,
    );
}

/// The symbol of a node's status in the tree view; its colour says the same where colour is
/// on, and `NO_COLOR` keeps the symbol.
pub fn status_symbol(s: Status) -> &'static str {
    match s {
        Status::Running => "▶",
        Status::Success => "✓",
        Status::Failure => "✗",
        Status::Skipped => "↷",
        Status::Idle => "·",
    }
}

/// `spans` as lines of at most `width` columns: whole words where they fit, a word longer
/// than a line cut where the line ends; every line after the first starts with `indent`
/// blanks. Nothing is dropped.
fn wrap_spans(spans: Vec<Span<'static>>, width: usize, indent: usize) -> Vec<Line<'static>> {
    let width = width.max(1);
    let indent = indent.min(width / 2);
    let mut lines: Vec<Vec<Span<'static>>> = vec![Vec::new()];
    let mut used = 0usize;
    for span in spans {
        let style = span.style;
        // Words with the blanks before them, so a line break can fall on a blank.
        let mut words: Vec<String> = Vec::new();
        for (i, part) in span.content.split(' ').enumerate() {
            if i == 0 {
                words.push(part.to_string());
            } else {
                words.push(format!(" {part}"));
            }
        }
        for word in words.into_iter().filter(|w| !w.is_empty()) {
            let w = Span::raw(word.as_str()).width();
            if used + w > width && used > indent {
                // Start a new line; the blank that led the word is not carried over.
                lines.push(vec![Span::raw(" ".repeat(indent))]);
                used = indent;
                let word = word.strip_prefix(' ').unwrap_or(&word).to_string();
                push_cut(&mut lines, &mut used, word, style, width, indent);
            } else {
                push_cut(&mut lines, &mut used, word, style, width, indent);
            }
        }
    }
    lines.into_iter().map(Line::from).collect()
}

/// Appends `word` to the last line, cutting it onto new lines where it does not fit.
fn push_cut(
    lines: &mut Vec<Vec<Span<'static>>>,
    used: &mut usize,
    word: String,
    style: Style,
    width: usize,
    indent: usize,
) {
    let mut piece = String::new();
    for c in word.chars() {
        let w = Span::raw(c.to_string()).width();
        if *used + w > width && *used > indent {
            if let Some(line) = lines.last_mut() {
                line.push(Span::styled(std::mem::take(&mut piece), style));
            }
            lines.push(vec![Span::raw(" ".repeat(indent))]);
            *used = indent;
        }
        piece.push(c);
        *used += w;
    }
    if !piece.is_empty()
        && let Some(line) = lines.last_mut()
    {
        line.push(Span::styled(piece, style));
    }
}

/// The tree view: one row per visible node — breakpoint mark, status symbol, indentation,
/// fold mark, kind glyph, type and name (a long row wraps under its name, nothing is cut),
/// the last status of an idle node, tick counts.
pub fn draw_tree(frame: &mut Frame<'_>, area: Rect, state: &InspectorState) {
    let title = format!(" Tree{} ", if state.follow { " · following" } else { "" });
    let block = Block::bordered().title(title);
    let inner_height = area.height.saturating_sub(2) as usize;
    let inner_width = area.width.saturating_sub(2) as usize;
    let Some(snap) = &state.snapshot else {
        frame.render_widget(
            Paragraph::new("waiting for the first tick…").block(block),
            area,
        );
        return;
    };
    let rows = state.visible_rows();
    let sel_at = rows
        .iter()
        .position(|(u, _)| *u == state.selected)
        .unwrap_or(0);
    let row_lines: Vec<Vec<Line<'static>>> = rows
        .iter()
        .map(|(uid, depth)| tree_row(state, snap, *uid, *depth, inner_width))
        .collect();
    let first = first_row(
        &row_lines.iter().map(Vec::len).collect::<Vec<_>>(),
        sel_at,
        inner_height,
    );
    let lines: Vec<Line> = row_lines
        .into_iter()
        .skip(first)
        .flatten()
        .take(inner_height.max(1))
        .collect();
    frame.render_widget(Paragraph::new(lines).block(block), area);
}

/// The first row to draw so that the selected row is on screen, whole, with up to half a
/// screen of rows above it, and the screen filled to the end of the tree.
fn first_row(heights: &[usize], selected: usize, screen: usize) -> usize {
    let Some(&sel_height) = heights.get(selected) else {
        return 0;
    };
    let want_above = (screen / 2 + 1).min(screen.saturating_sub(sel_height));
    let (mut first, mut above) = (selected, 0usize);
    while first > 0 && above + heights[first - 1] <= want_above {
        first -= 1;
        above += heights[first];
    }
    let mut total: usize = heights[first..].iter().sum();
    while first > 0 && total + heights[first - 1] <= screen {
        first -= 1;
        total += heights[first];
    }
    first
}

/// [`first_row`], for the unit tests.
#[cfg(test)]
pub fn first_row_for_tests(heights: &[usize], selected: usize, screen: usize) -> usize {
    first_row(heights, selected, screen)
}

/// The lines of one node's row.
fn tree_row(
    state: &InspectorState,
    snap: &bt_engine::TreeSnapshot,
    uid: u32,
    depth: usize,
    width: usize,
) -> Vec<Line<'static>> {
    let Some(node) = snap.nodes.get(uid as usize) else {
        return Vec::new();
    };
    let stats = snap.stats.get(uid as usize).copied().unwrap_or_default();
    let fold = if node.children.is_empty() {
        "  "
    } else if state.collapsed.contains(&uid) {
        "▸ "
    } else {
        "▾ "
    };
    let bp = if state.breakpoints.contains(&node.path) {
        "●"
    } else {
        " "
    };
    let lead = format!(
        "{}{fold}{} ",
        "  ".repeat(depth),
        glyph(node.kind, &node.type_name)
    );
    // The continuation lines start under the type name.
    let indent = 3 + Span::raw(lead.as_str()).width();
    let mut spans = vec![
        Span::styled(bp, fg(state, Color::Magenta)),
        Span::styled(
            status_symbol(stats.status),
            status_style(state, stats.status),
        ),
        Span::raw(" "),
        Span::raw(lead),
        Span::styled(
            node.type_name.clone(),
            Style::default().add_modifier(Modifier::BOLD),
        ),
    ];
    if node.name != node.type_name {
        spans.push(Span::raw(format!(" {}", node.name)));
    }
    if stats.status == Status::Idle && stats.last_status != Status::Idle {
        spans.push(Span::styled(
            format!(" (was {})", status_symbol(stats.last_status)),
            status_style(state, stats.last_status).add_modifier(Modifier::DIM),
        ));
    }
    if state.tick_counts {
        spans.push(Span::styled(
            format!(" ×{}", stats.ticks),
            Style::default().add_modifier(Modifier::DIM),
        ));
    }
    let mut style = Style::default();
    if stats.status == Status::Running {
        style = style.add_modifier(Modifier::BOLD);
        if state.color {
            style = style.bg(Color::Rgb(40, 40, 0));
        }
    }
    if uid == state.selected {
        style = style.add_modifier(Modifier::REVERSED);
    }
    wrap_spans(spans, width, indent)
        .into_iter()
        .map(|l| l.style(style))
        .collect()
}

fn value_text(v: &Option<Value>) -> String {
    match v {
        Some(v) => v.to_string(),
        None => "—".to_string(),
    }
}

/// Columns of the blackboard's value (and writer) below which a row takes two lines.
const BB_VALUE_MIN: usize = 24;

/// The blackboard view: key, type, value, last writer and tick; keys written in the last
/// tick highlighted. Keys are shown whole: where the panel is too narrow for key, type,
/// value and writer on one line, each entry takes two — key, type and tick, then the value
/// indented below (the writer is left out).
pub fn draw_blackboard(frame: &mut Frame<'_>, area: Rect, state: &InspectorState) {
    let block = Block::bordered().title(" Blackboard ");
    let Some(snap) = &state.snapshot else {
        frame.render_widget(Paragraph::new("no snapshot yet").block(block), area);
        return;
    };
    if snap.blackboard.is_empty() {
        frame.render_widget(Paragraph::new("the blackboard is empty").block(block), area);
        return;
    }
    struct Entry {
        key: String,
        type_name: String,
        value: String,
        writer: String,
        tick: String,
        style: Style,
    }
    let entries: Vec<Entry> = snap
        .blackboard
        .iter()
        .map(|e| {
            let key = if e.scope.is_empty() {
                e.key.clone()
            } else {
                format!("{}/{}", e.scope, e.key)
            };
            let touched = e.tick == snap.tick && snap.tick > 0;
            Entry {
                key,
                type_name: e.type_name.clone(),
                value: value_text(&e.value),
                writer: e.writer.clone().unwrap_or_else(|| "(outside)".to_string()),
                tick: e.tick.to_string(),
                style: if touched {
                    fg(state, Color::Yellow).add_modifier(Modifier::BOLD)
                } else {
                    Style::default()
                },
            }
        })
        .collect();
    fn widest<'a>(values: impl Iterator<Item = &'a str>, header: &str) -> usize {
        values
            .map(|v| Span::raw(v).width())
            .chain([header.len()])
            .max()
            .unwrap_or(0)
    }
    let inner = block.inner(area).width as usize;
    let key_w = widest(entries.iter().map(|e| e.key.as_str()), "key");
    let type_w = widest(entries.iter().map(|e| e.type_name.as_str()), "type").min(12);
    let tick_w = widest(entries.iter().map(|e| e.tick.as_str()), "tick");
    let writer_w = widest(entries.iter().map(|e| e.writer.as_str()), "writer").min(24);
    let header_style = Style::default().add_modifier(Modifier::UNDERLINED);
    let one_line = key_w + type_w + tick_w + writer_w + BB_VALUE_MIN + 4 <= inner;
    let table = if one_line {
        let rows: Vec<Row> = entries
            .iter()
            .map(|e| {
                Row::new(vec![
                    Cell::from(e.key.clone()),
                    Cell::from(e.type_name.clone()),
                    Cell::from(e.value.clone()),
                    Cell::from(e.writer.clone()),
                    Cell::from(e.tick.clone()),
                ])
                .style(e.style)
            })
            .collect();
        Table::new(
            rows,
            [
                Constraint::Length(key_w as u16),
                Constraint::Length(type_w as u16),
                Constraint::Fill(2),
                Constraint::Length(writer_w as u16),
                Constraint::Length(tick_w as u16),
            ],
        )
        .header(Row::new(vec!["key", "type", "value", "writer", "tick"]).style(header_style))
    } else {
        // One column: key (wrapped where longer than type and tick leave), type and tick on
        // the first line, the value on the lines below across the whole width.
        let key_room = inner.saturating_sub(type_w + tick_w + 2).max(1);
        let head = |key: &str, type_name: &str, tick: &str| {
            format!("{key:<key_room$} {type_name:<type_w$} {tick}")
        };
        let rows: Vec<Row> = entries
            .iter()
            .map(|e| {
                let mut keys = wrap_spans(vec![Span::raw(e.key.clone())], key_room, 0);
                let first = keys.remove(0).to_string();
                let mut lines = vec![Line::from(head(&first, &e.type_name, &e.tick))];
                lines.extend(keys);
                lines.extend(wrap_spans(
                    vec![Span::styled(format!("  {}", e.value), dim())],
                    inner,
                    2,
                ));
                let height = lines.len() as u16;
                Row::new(vec![Cell::from(ratatui::text::Text::from(lines))])
                    .height(height)
                    .style(e.style)
            })
            .collect();
        Table::new(rows, [Constraint::Fill(1)])
            .header(Row::new(vec![head("key / value", "type", "tick")]).style(header_style))
    };
    frame.render_widget(table.block(block), area);
}

fn dim() -> Style {
    Style::default().add_modifier(Modifier::DIM)
}

/// The events view: the newest lines at the bottom; a rejected reload shows its diagnostic.
pub fn draw_events(frame: &mut Frame<'_>, area: Rect, state: &InspectorState) {
    let mut notes = Vec::new();
    if state.dropped > 0 {
        notes.push(format!("{} older dropped", state.dropped));
    }
    if state.skipped > 0 {
        notes.push(format!("{} skipped at speed", state.skipped));
    }
    let title = if notes.is_empty() {
        " Events ".to_string()
    } else {
        format!(" Events ({}) ", notes.join(", "))
    };
    let block = Block::bordered().title(title);
    let height = area.height.saturating_sub(2) as usize;
    let mut lines: Vec<Line> = Vec::new();
    for e in state.events.iter().rev() {
        let style = match e.kind {
            EventKind::Status(s) => status_style(state, s).remove_modifier(Modifier::BOLD),
            EventKind::Reloaded => fg(state, Color::Cyan),
            EventKind::ReloadFailed => fg(state, Color::Red).add_modifier(Modifier::BOLD),
            EventKind::Log(bt_engine::event::LogLevel::Error) => fg(state, Color::Red),
            EventKind::Log(bt_engine::event::LogLevel::Warn) => fg(state, Color::Magenta),
            EventKind::Log(bt_engine::event::LogLevel::Info) => Style::default(),
        };
        let mut block_lines: Vec<Line> = e
            .text
            .lines()
            .enumerate()
            .map(|(i, t)| {
                if i == 0 {
                    Line::from(format!("{:>5} {t}", e.tick)).style(style)
                } else {
                    Line::from(format!("      {t}")).style(style)
                }
            })
            .collect();
        block_lines.reverse();
        lines.extend(block_lines);
        if lines.len() >= height {
            break;
        }
    }
    lines.truncate(height);
    lines.reverse();
    if lines.is_empty() {
        lines.push(Line::from("no events yet"));
    }
    frame.render_widget(Paragraph::new(lines).block(block), area);
}

fn draw_footer(frame: &mut Frame<'_>, area: Rect, state: &InspectorState) {
    let line = if let Some(q) = &state.search_input {
        Line::from(format!("/{q}▏  (enter: find, esc: cancel)"))
    } else if let Some(m) = &state.message {
        Line::from(format!(" {m}"))
    } else if state.replay.is_some() {
        Line::from(" ? keys  space play  s/S step  ←/→ seek  Home/End  +/- speed  / search  q quit")
    } else if state.remote.is_some() {
        Line::from(" ? keys  r fetch the tree again  / search  a follow  tab views  q quit")
    } else {
        Line::from(
            " ? keys  space pause  s step  +/- speed  r reload  b break  f force  / search  q quit",
        )
    };
    frame.render_widget(
        Paragraph::new(line).style(Style::default().add_modifier(Modifier::DIM)),
        area,
    );
}

fn draw_help(frame: &mut Frame<'_>, area: Rect, state: &InspectorState) {
    let keys = if state.replay.is_some() {
        REPLAY_KEYS
    } else if state.remote.is_some() {
        MONITOR_KEYS
    } else {
        KEYS
    };
    let width = area.width.min(78);
    let height = (keys.len() as u16 + 2).min(area.height);
    let x = area.x + (area.width - width) / 2;
    let y = area.y + (area.height - height) / 2;
    let popup = Rect::new(x, y, width, height);
    let lines: Vec<Line> = keys
        .iter()
        .map(|(k, what)| {
            Line::from(vec![
                Span::styled(
                    format!("{k:>12}  "),
                    Style::default().add_modifier(Modifier::BOLD),
                ),
                Span::raw(*what),
            ])
        })
        .collect();
    frame.render_widget(Clear, popup);
    frame.render_widget(
        Paragraph::new(lines).block(Block::bordered().title(" keys (? to close) ")),
        popup,
    );
}

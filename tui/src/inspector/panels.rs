//! The world panels: the robot (active skill and progress, TCP pose, gripper, grasped object,
//! safety state), the HOI predictions (human, object, interaction, τ, a confidence bar with the
//! threshold marked, age) and a top-down scene canvas (table, cups, bottle, humans, arm TCP and
//! base). Each panel says plainly when no event of its kind has arrived.

use ratatui::Frame;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Circle, Context, Line as CanvasLine, Points, Rectangle};
use ratatui::widgets::{Block, Cell, Paragraph, Row, Table, Wrap};

use super::state::InspectorState;
use super::world::{Prediction, RobotState, SceneState};

/// Cells of the confidence bar.
pub const BAR_WIDTH: usize = 10;

fn fg(state: &InspectorState, c: Color) -> Style {
    if state.color {
        Style::default().fg(c)
    } else {
        Style::default()
    }
}

fn color(state: &InspectorState, c: Color) -> Color {
    if state.color { c } else { Color::Reset }
}

fn dim() -> Style {
    Style::default().add_modifier(Modifier::DIM)
}

/// Width of the robot panel's label column.
const LABEL: usize = 8;

fn label(text: &str) -> Span<'static> {
    Span::styled(
        format!("{text:<width$}", width = LABEL),
        Style::default().add_modifier(Modifier::BOLD),
    )
}

/// A bar of `width` cells filled to `fraction` (0…1), with `mark` (0…1) drawn as `┃` when
/// given: `███▌░░┃░░░`.
pub fn bar(fraction: f64, width: usize, mark: Option<f64>) -> String {
    let f = if fraction.is_finite() {
        fraction.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let eighths = (f * width as f64 * 2.0).round() as usize; // half cells
    let mark_at = mark
        .filter(|m| m.is_finite())
        .map(|m| ((m.clamp(0.0, 1.0) * width as f64).round() as usize).min(width - 1));
    (0..width)
        .map(|i| {
            if Some(i) == mark_at {
                '┃'
            } else if eighths >= 2 * (i + 1) {
                '█'
            } else if eighths == 2 * i + 1 {
                '▌'
            } else {
                '░'
            }
        })
        .collect()
}

fn waiting(kind: &str) -> Vec<Line<'static>> {
    vec![
        Line::from(format!("no `{kind}` events yet")),
        Line::from(""),
        Line::from(Span::styled(
            "they come from a run that steps the simulated world (or a trace that holds them)",
            dim(),
        )),
    ]
}

/// The robot panel.
pub fn draw_robot(frame: &mut Frame<'_>, area: Rect, state: &InspectorState) {
    let block = Block::bordered().title(" Robot ");
    let Some(r) = &state.world.robot else {
        frame.render_widget(
            Paragraph::new(waiting("robot"))
                .block(block)
                .wrap(Wrap { trim: true }),
            area,
        );
        return;
    };
    let width = block.inner(area).width as usize;
    let lines = robot_lines(state, &r.value, r.tick, r.time, width);
    frame.render_widget(Paragraph::new(lines).block(block), area);
}

/// `text` cut to `width` characters from the left (`…/serve/pour`).
fn tail_fit(text: &str, width: usize) -> String {
    let n = text.chars().count();
    if n <= width {
        return text.to_string();
    }
    let keep = width.saturating_sub(1);
    let tail: String = text.chars().skip(n - keep).collect();
    format!("…{tail}")
}

fn robot_lines(
    state: &InspectorState,
    r: &RobotState,
    tick: u64,
    time: f64,
    width: usize,
) -> Vec<Line<'static>> {
    let room = width.saturating_sub(LABEL);
    let mut lines = Vec::new();
    match &r.command {
        Some(c) => {
            lines.push(Line::from(vec![
                label("skill"),
                Span::styled(
                    short_name(&c.node).to_string(),
                    fg(state, Color::Yellow).add_modifier(Modifier::BOLD),
                ),
                Span::raw(format!(" · {}", c.kind)),
            ]));
            if let Some(p) = c.progress {
                lines.push(Line::from(vec![
                    label(""),
                    Span::styled(bar(p, BAR_WIDTH, None), fg(state, Color::Yellow)),
                    Span::raw(format!(" {:>3.0}%", p.clamp(0.0, 1.0) * 100.0)),
                ]));
            }
            let owner = c.owner.map(|o| format!(" #{o}")).unwrap_or_default();
            let path_room = room.saturating_sub(owner.chars().count());
            lines.push(Line::from(vec![
                label(""),
                Span::styled(format!("{}{owner}", tail_fit(&c.node, path_room)), dim()),
            ]));
        }
        None => lines.push(Line::from(vec![
            label("skill"),
            Span::styled("none (no active command)", dim()),
        ])),
    }
    let [x, y, z, qw, qx, qy, qz] = r.tcp;
    lines.push(Line::from(vec![
        label("TCP"),
        Span::raw(format!("x {x:.3} y {y:.3} z {z:.3}")),
    ]));
    lines.push(Line::from(vec![
        label(""),
        Span::raw(format!("q {qw:.3} {qx:.3} {qy:.3} {qz:.3}")),
    ]));
    lines.push(Line::from(vec![
        label("speed"),
        Span::raw(format!("{:.3} m/s", r.tcp_speed)),
    ]));
    lines.push(Line::from(vec![
        label("gripper"),
        Span::raw(format!("{:.3} m", r.gripper_width)),
    ]));
    lines.push(Line::from(vec![
        label("grasped"),
        match &r.grasped {
            Some(g) => Span::styled(
                g.clone(),
                fg(state, Color::Cyan).add_modifier(Modifier::BOLD),
            ),
            None => Span::styled("nothing", dim()),
        },
    ]));
    let safety = match r.safety.as_str() {
        "ok" => Span::styled("ok", fg(state, Color::Green)),
        "hold" => Span::styled(
            "HOLD",
            fg(state, Color::Yellow).add_modifier(Modifier::BOLD),
        ),
        "" => Span::styled("—", dim()),
        other => Span::styled(
            tail_fit(other, room.max(8)),
            fg(state, Color::Red).add_modifier(Modifier::BOLD),
        ),
    };
    lines.push(Line::from(vec![label("safety"), safety]));
    if !r.q.is_empty() {
        // Joint angles, as many per line as fit.
        let per_line = (room / 6).max(1);
        for (i, chunk) in r.q.chunks(per_line).enumerate() {
            let q: Vec<String> = chunk.iter().map(|a| format!("{a:>5.2}")).collect();
            lines.push(Line::from(vec![
                label(if i == 0 { "joints" } else { "" }),
                Span::raw(q.join(" ")),
            ]));
        }
    }
    lines.push(Line::from(Span::styled(
        format!("tick {tick} · t {time:.3} s"),
        dim(),
    )));
    lines
}

/// `Main/serve/pour` → `pour`.
fn short_name(path: &str) -> &str {
    path.rsplit('/').next().unwrap_or(path)
}

/// The HOI predictions panel, most confident first.
pub fn draw_predictions(frame: &mut Frame<'_>, area: Rect, state: &InspectorState) {
    let threshold = state.threshold();
    let block = Block::bordered().title(" HOI predictions ");
    let Some(p) = &state.world.prediction else {
        frame.render_widget(
            Paragraph::new(waiting("prediction"))
                .block(block)
                .wrap(Wrap { trim: true }),
            area,
        );
        return;
    };
    let health = match p.value.health.as_str() {
        "fresh" => fg(state, Color::Green),
        "stale" => fg(state, Color::Yellow),
        _ => fg(state, Color::Red).add_modifier(Modifier::BOLD),
    };
    let inner = block.inner(area);
    frame.render_widget(block, area);
    if inner.height == 0 {
        return;
    }
    let narrow = inner.width < 44;
    let summary = if narrow {
        vec![
            Line::from(vec![
                Span::raw(format!("{} · ", p.value.source)),
                Span::styled(p.value.health.clone(), health),
            ]),
            Line::from(format!("threshold {threshold:.2} (┃ on the bars)")),
        ]
    } else {
        vec![Line::from(vec![
            Span::raw(format!("{} · ", p.value.source)),
            Span::styled(p.value.health.clone(), health),
            Span::raw(format!(" · threshold {threshold:.2} (┃)")),
        ])]
    };
    let [head, body] = ratatui::layout::Layout::vertical([
        Constraint::Length(summary.len() as u16),
        Constraint::Min(0),
    ])
    .areas(inner);
    frame.render_widget(Paragraph::new(summary), head);
    if p.value.predictions.is_empty() {
        frame.render_widget(Paragraph::new(Span::styled("no predictions", dim())), body);
        return;
    }
    let mut sorted: Vec<&Prediction> = p.value.predictions.iter().collect();
    sorted.sort_by(|a, b| b.confidence.total_cmp(&a.confidence));
    let now = state.now_s();
    if narrow {
        // Two lines a prediction: who, what, τ and age; then the bar.
        let mut lines = Vec::new();
        for x in sorted {
            let style = if x.confidence >= threshold {
                fg(state, Color::Green).add_modifier(Modifier::BOLD)
            } else {
                Style::default()
            };
            let age = (now - x.time).max(0.0);
            lines.push(
                Line::from(format!(
                    "H{} {} {} τ{:.1}s age {age:.1}s",
                    x.human, x.object, x.interaction, x.horizon_s
                ))
                .style(style),
            );
            lines.push(
                Line::from(format!(
                    "   {} {:.2}",
                    bar(x.confidence, BAR_WIDTH, Some(threshold)),
                    x.confidence
                ))
                .style(style),
            );
        }
        frame.render_widget(Paragraph::new(lines), body);
        return;
    }
    // Human ids whole (`H101`), however many digits.
    let who_width = sorted
        .iter()
        .map(|x| format!("H{}", x.human).len())
        .chain(["who".len()])
        .max()
        .unwrap_or(3);
    let rows: Vec<Row> = sorted
        .into_iter()
        .map(|x| {
            let above = x.confidence >= threshold;
            let style = if above {
                fg(state, Color::Green).add_modifier(Modifier::BOLD)
            } else {
                Style::default()
            };
            let age = (now - x.time).max(0.0);
            Row::new(vec![
                Cell::from(format!("H{}", x.human)),
                Cell::from(x.object.clone()),
                Cell::from(x.interaction.clone()),
                Cell::from(format!("{:.1}", x.horizon_s)),
                Cell::from(format!(
                    "{} {:.2}",
                    bar(x.confidence, BAR_WIDTH, Some(threshold)),
                    x.confidence
                )),
                Cell::from(format!("{age:.1}s")),
            ])
            .style(style)
        })
        .collect();
    let table = Table::new(
        rows,
        [
            Constraint::Length(who_width as u16),
            Constraint::Fill(1),
            Constraint::Fill(1),
            Constraint::Length(4),
            Constraint::Length(BAR_WIDTH as u16 + 5),
            Constraint::Length(5),
        ],
    )
    .column_spacing(1)
    .header(
        Row::new(vec![
            "who",
            "object",
            "interaction",
            "τ s",
            "confidence",
            "age",
        ])
        .style(Style::default().add_modifier(Modifier::UNDERLINED)),
    );
    frame.render_widget(table, body);
}

/// World-frame bounds `[x0, x1], [y0, y1]` that hold the scene and the arm, padded, widened so
/// that one metre is as long across as up and down on a terminal of `cols × rows` cells (a
/// cell is about twice as tall as wide).
pub fn scene_bounds(
    scene: Option<&SceneState>,
    robot: Option<&RobotState>,
    cols: u16,
    rows: u16,
) -> ([f64; 2], [f64; 2]) {
    let mut pts: Vec<(f64, f64)> = vec![(0.0, 0.0)];
    if let Some(s) = scene {
        if let Some(t) = &s.table {
            pts.push((
                t.center[0] - t.half_extents[0],
                t.center[1] - t.half_extents[1],
            ));
            pts.push((
                t.center[0] + t.half_extents[0],
                t.center[1] + t.half_extents[1],
            ));
        }
        pts.extend(s.objects.iter().map(|o| (o.pose[0], o.pose[1])));
        for h in &s.humans {
            pts.push((h.position[0], h.position[1]));
            if let Some(hand) = h.hand {
                pts.push((hand[0], hand[1]));
            }
        }
    }
    if let Some(r) = robot {
        pts.push((r.tcp[0], r.tcp[1]));
    }
    let pts: Vec<(f64, f64)> = pts
        .into_iter()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) = pts.iter().fold(
        (f64::MAX, f64::MIN, f64::MAX, f64::MIN),
        |(a, b, c, d), (x, y)| (a.min(*x), b.max(*x), c.min(*y), d.max(*y)),
    );
    let pad = 0.2;
    x0 -= pad;
    x1 += pad;
    y0 -= pad;
    y1 += pad;
    // Equal scale: metres per cell across = half the metres per cell down.
    let (cols, rows) = (f64::from(cols.max(1)), f64::from(rows.max(1)));
    let (w, h) = (x1 - x0, y1 - y0);
    let want_w = h * cols / (2.0 * rows);
    if want_w > w {
        let grow = (want_w - w) / 2.0;
        x0 -= grow;
        x1 += grow;
    } else {
        let want_h = w * 2.0 * rows / cols;
        let grow = (want_h - h) / 2.0;
        y0 -= grow;
        y1 += grow;
    }
    ([x0, x1], [y0, y1])
}

/// A short label for an object instance: `cup#2` → `c2`, `bottle#1` → `b1`.
fn object_label(name: &str, class: &str) -> String {
    let first = class
        .chars()
        .next()
        .or_else(|| name.chars().next())
        .unwrap_or('?');
    let num = name.rsplit('#').next().filter(|n| *n != name).unwrap_or("");
    format!("{first}{num}")
}

/// The top-down scene: x to the right, y up, the robot base at the origin.
pub fn draw_scene(frame: &mut Frame<'_>, area: Rect, state: &InspectorState) {
    let scene = state.world.scene.as_ref().map(|s| &s.value);
    let robot = state.world.robot.as_ref().map(|r| &r.value);
    let mut block = Block::bordered().title(" Scene (top-down, x → y ↑) ");
    if scene.is_none() && robot.is_none() {
        frame.render_widget(
            Paragraph::new(waiting("scene"))
                .block(block)
                .wrap(Wrap { trim: true }),
            area,
        );
        return;
    }
    if let Some(l) = scene.and_then(|s| s.liquid.as_ref()) {
        let cups: f64 = l.in_cup.values().sum();
        block = block.title_bottom(format!(
            " bottle {:.0} · cups {:.0} · spilled {:.0} ",
            l.in_bottle, cups, l.spilled
        ));
    }
    let inner = block.inner(area);
    let (xb, yb) = scene_bounds(scene, robot, inner.width, inner.height);
    let table_c = color(state, Color::DarkGray);
    let cup_c = color(state, Color::Cyan);
    let bottle_c = color(state, Color::Blue);
    let human_c = color(state, Color::Magenta);
    let arm_c = color(state, Color::Yellow);
    let canvas = Canvas::default()
        .block(block)
        .marker(Marker::Braille)
        .x_bounds(xb)
        .y_bounds(yb)
        .paint(move |ctx: &mut Context<'_>| {
            if let Some(t) = scene.and_then(|s| s.table.as_ref()) {
                ctx.draw(&Rectangle {
                    x: t.center[0] - t.half_extents[0],
                    y: t.center[1] - t.half_extents[1],
                    width: 2.0 * t.half_extents[0],
                    height: 2.0 * t.half_extents[1],
                    color: table_c,
                });
                ctx.layer();
            }
            // The arm: base square at the origin, a line to the TCP.
            ctx.draw(&Rectangle {
                x: -0.06,
                y: -0.06,
                width: 0.12,
                height: 0.12,
                color: arm_c,
            });
            if let Some(r) = robot {
                ctx.draw(&CanvasLine {
                    x1: 0.0,
                    y1: 0.0,
                    x2: r.tcp[0],
                    y2: r.tcp[1],
                    color: arm_c,
                });
                ctx.draw(&Circle {
                    x: r.tcp[0],
                    y: r.tcp[1],
                    radius: 0.025,
                    color: arm_c,
                });
            }
            ctx.layer();
            if let Some(s) = scene {
                for o in &s.objects {
                    let (c, radius) = if o.class == "bottle" {
                        (bottle_c, 0.035)
                    } else {
                        (cup_c, 0.04)
                    };
                    ctx.draw(&Circle {
                        x: o.pose[0],
                        y: o.pose[1],
                        radius,
                        color: c,
                    });
                    ctx.print(
                        o.pose[0] + 0.05,
                        o.pose[1],
                        Span::styled(object_label(&o.name, &o.class), Style::default().fg(c)),
                    );
                }
                for h in &s.humans {
                    let [x, y, _] = h.position;
                    ctx.draw(&Circle {
                        x,
                        y,
                        radius: 0.15,
                        color: human_c,
                    });
                    ctx.draw(&CanvasLine {
                        x1: x,
                        y1: y,
                        x2: x + 0.3 * h.heading.cos(),
                        y2: y + 0.3 * h.heading.sin(),
                        color: human_c,
                    });
                    if let Some(hand) = h.hand {
                        ctx.draw(&Points {
                            coords: &[(hand[0], hand[1])],
                            color: human_c,
                        });
                    }
                    let held = h
                        .holding
                        .as_deref()
                        .map(|o| format!("·{o}"))
                        .unwrap_or_default();
                    ctx.print(
                        x + 0.17,
                        y,
                        Span::styled(format!("H{}{held}", h.id), Style::default().fg(human_c)),
                    );
                }
            }
            ctx.print(
                0.08,
                -0.08,
                Span::styled("base", Style::default().fg(arm_c)),
            );
            if let Some(r) = robot {
                ctx.print(
                    r.tcp[0] + 0.04,
                    r.tcp[1] - 0.06,
                    Span::styled("tcp", Style::default().fg(arm_c)),
                );
            }
        });
    frame.render_widget(canvas, area);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bars_fill_by_half_cells_and_mark_the_threshold() {
        assert_eq!(bar(0.0, 10, None), "░░░░░░░░░░");
        assert_eq!(bar(1.0, 10, None), "██████████");
        assert_eq!(bar(0.35, 10, None), "███▌░░░░░░");
        assert_eq!(bar(0.71, 10, Some(0.5)), "█████┃█░░░");
        assert_eq!(bar(0.2, 10, Some(1.0)), "██░░░░░░░┃");
        assert_eq!(bar(f64::NAN, 4, Some(f64::NAN)), "░░░░");
    }

    #[test]
    fn labels_are_short() {
        assert_eq!(object_label("cup#2", "cup"), "c2");
        assert_eq!(object_label("bottle#1", "bottle"), "b1");
        assert_eq!(object_label("plate", ""), "p");
    }

    #[test]
    fn bounds_keep_one_scale_both_ways() {
        let ([x0, x1], [y0, y1]) = scene_bounds(None, None, 40, 10);
        // 40 cells across, 10 down: the x range is twice the y range.
        assert!(((x1 - x0) - 2.0 * (y1 - y0)).abs() < 1e-9);
        assert!(x0 < 0.0 && x1 > 0.0 && y0 < 0.0 && y1 > 0.0);
    }
}

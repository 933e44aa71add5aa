//! Line plots as hand-written SVG: one metric against τ, a line per θ, each point with its 95 %
//! confidence interval as an error bar (the series are nudged apart sideways so the bars do not
//! cover each other), as the paper's figures draw them. Coordinates are printed to 0.1 px, so
//! the same data gives the same file.

use std::fmt::Write as _;

/// Plot size and margins (px).
const WIDTH: f64 = 520.0;
const HEIGHT: f64 = 340.0;
const LEFT: f64 = 64.0;
const RIGHT: f64 = 104.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 52.0;
/// Sideways offset between neighbouring series (px).
const NUDGE: f64 = 7.0;
/// Line colours, in series order (the paper's red, dark cyan and dark purple first).
const COLOURS: [&str; 6] = [
    "#d62728", "#008b8b", "#6a3d9a", "#ff7f0e", "#2ca02c", "#1f77b4",
];

/// One line: a label and its points `(x, y, 95 % half-width)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The legend's text.
    pub label: String,
    /// The points, in x order; a missing y breaks the line.
    pub points: Vec<(f64, Option<f64>, Option<f64>)>,
}

/// A plot of several series against one x axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    /// Above the plot.
    pub title: String,
    /// Under the x axis.
    pub x_label: String,
    /// Beside the y axis.
    pub y_label: String,
    /// Where the x ticks are (the τ values).
    pub x_ticks: Vec<f64>,
    /// The lines.
    pub series: Vec<Series>,
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A "nice" tick step (1, 2 or 5 × 10^k) for about five ticks over `span`.
fn tick_step(span: f64) -> f64 {
    let raw = span / 5.0;
    let magnitude = 10f64.powf(raw.log10().floor());
    let unit = raw / magnitude;
    let nice = if unit <= 1.0 {
        1.0
    } else if unit <= 2.0 {
        2.0
    } else if unit <= 5.0 {
        5.0
    } else {
        10.0
    };
    nice * magnitude
}

fn label(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-')
        .bytes()
        .all(|b| b == b'0' || b == b'.')
    {
        s.trim_start_matches('-').to_owned()
    } else {
        s
    }
}

/// The plot as an SVG document.
pub fn svg(plot: &Plot) -> String {
    let xs: Vec<f64> = plot
        .x_ticks
        .iter()
        .copied()
        .chain(
            plot.series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.0)),
        )
        .collect();
    let (x_min, x_max) = bounds(xs.iter().copied()).unwrap_or((0.0, 1.0));
    let x_pad = ((x_max - x_min) * 0.08).max(0.5);
    let (x_lo, x_hi) = (x_min - x_pad, x_max + x_pad);
    let ys = plot.series.iter().flat_map(|s| {
        s.points.iter().flat_map(|&(_, y, ci)| match (y, ci) {
            (Some(y), Some(c)) => vec![y - c, y + c],
            (Some(y), None) => vec![y],
            _ => vec![],
        })
    });
    let (mut y_min, mut y_max) = bounds(ys).unwrap_or((0.0, 1.0));
    if y_max - y_min < 1e-9 {
        y_min -= 1.0;
        y_max += 1.0;
    }
    let step = tick_step(y_max - y_min);
    let y_lo = (y_min / step).floor() * step;
    let y_hi = (y_max / step).ceil() * step;
    let plot_w = WIDTH - LEFT - RIGHT;
    let plot_h = HEIGHT - TOP - BOTTOM;
    let px = |x: f64| LEFT + (x - x_lo) / (x_hi - x_lo) * plot_w;
    let py = |y: f64| TOP + (y_hi - y) / (y_hi - y_lo) * plot_h;

    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(
        out,
        r#"<rect x="0" y="0" width="{WIDTH}" height="{HEIGHT}" fill="white"/>"#
    );
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="22" text-anchor="middle" font-size="14" font-weight="bold">{}</text>"#,
        LEFT + plot_w / 2.0,
        escape(&plot.title)
    );
    // Grid and y ticks.
    let ticks = ((y_hi - y_lo) / step).round() as i64;
    for k in 0..=ticks {
        let v = y_lo + step * k as f64;
        let y = py(v);
        let _ = writeln!(
            out,
            r##"<line x1="{LEFT:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#dddddd"/>"##,
            LEFT + plot_w
        );
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#,
            LEFT - 6.0,
            y + 4.0,
            label(v, step)
        );
    }
    if y_lo < 0.0 && y_hi > 0.0 {
        let y = py(0.0);
        let _ = writeln!(
            out,
            r##"<line x1="{LEFT:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#888888"/>"##,
            LEFT + plot_w
        );
    }
    // x ticks.
    for &t in &plot.x_ticks {
        let x = px(t);
        let _ = writeln!(
            out,
            r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="#444444"/>"##,
            TOP + plot_h,
            TOP + plot_h + 5.0
        );
        let _ = writeln!(
            out,
            r#"<text x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            TOP + plot_h + 18.0,
            label(t, 1.0_f64.min(tick_step_of(&plot.x_ticks)))
        );
    }
    // Frame and axis labels.
    let _ = writeln!(
        out,
        r##"<rect x="{LEFT:.1}" y="{TOP:.1}" width="{plot_w:.1}" height="{plot_h:.1}" fill="none" stroke="#444444"/>"##
    );
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
        LEFT + plot_w / 2.0,
        HEIGHT - 12.0,
        escape(&plot.x_label)
    );
    let _ = writeln!(
        out,
        r#"<text x="16" y="{:.1}" text-anchor="middle" transform="rotate(-90 16 {:.1})">{}</text>"#,
        TOP + plot_h / 2.0,
        TOP + plot_h / 2.0,
        escape(&plot.y_label)
    );
    // Series.
    let n = plot.series.len();
    for (i, s) in plot.series.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let dx = (i as f64 - (n as f64 - 1.0) / 2.0) * NUDGE;
        let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for &(x, y, ci) in &s.points {
            let Some(y) = y else {
                runs.push(Vec::new());
                continue;
            };
            let (cx, cy) = (px(x) + dx, py(y));
            if let Some(c) = ci {
                let (top, bottom) = (py(y + c), py(y - c));
                let _ = writeln!(
                    out,
                    r#"<path d="M{:.1} {top:.1}H{:.1}M{cx:.1} {top:.1}V{bottom:.1}M{:.1} {bottom:.1}H{:.1}" stroke="{colour}" fill="none"/>"#,
                    cx - 3.0,
                    cx + 3.0,
                    cx - 3.0,
                    cx + 3.0
                );
            }
            let _ = writeln!(
                out,
                r#"<rect x="{:.1}" y="{:.1}" width="7" height="7" fill="white" stroke="{colour}" stroke-width="1.5"/>"#,
                cx - 3.5,
                cy - 3.5
            );
            if let Some(run) = runs.last_mut() {
                run.push((cx, cy));
            }
        }
        for run in runs.iter().filter(|r| r.len() > 1) {
            let points: Vec<String> = run.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
            let _ = writeln!(
                out,
                r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="1.5"/>"#,
                points.join(" ")
            );
        }
        let ly = TOP + 10.0 + 18.0 * i as f64;
        let lx = LEFT + plot_w + 12.0;
        let _ = writeln!(
            out,
            r#"<line x1="{lx:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{colour}" stroke-width="1.5"/>"#,
            lx + 20.0
        );
        let _ = writeln!(
            out,
            r#"<rect x="{:.1}" y="{:.1}" width="7" height="7" fill="white" stroke="{colour}" stroke-width="1.5"/>"#,
            lx + 6.5,
            ly - 3.5
        );
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{:.1}">{}</text>"#,
            lx + 26.0,
            ly + 4.0,
            escape(&s.label)
        );
    }
    out.push_str("</svg>\n");
    out
}

fn tick_step_of(ticks: &[f64]) -> f64 {
    if ticks.iter().all(|t| t.fract() == 0.0) {
        1.0
    } else {
        0.1
    }
}

fn bounds(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plot() -> Plot {
        Plot {
            title: "Serving time".into(),
            x_label: "τ (s)".into(),
            y_label: "s".into(),
            x_ticks: vec![0.0, 1.0, 3.0, 5.0],
            series: vec![
                Series {
                    label: "θ = 0.3".into(),
                    points: vec![
                        (0.0, Some(3.0), Some(0.5)),
                        (1.0, Some(2.0), None),
                        (3.0, None, None),
                        (5.0, Some(1.0), Some(0.2)),
                    ],
                },
                Series {
                    label: "θ = 0.7 <&>".into(),
                    points: vec![(0.0, Some(3.5), Some(0.4)), (5.0, Some(1.5), Some(0.1))],
                },
            ],
        }
    }

    #[test]
    fn draws_every_point_bar_and_legend_entry() {
        let s = svg(&plot());
        assert!(s.starts_with("<svg "));
        assert!(s.ends_with("</svg>\n"));
        // Markers: 3 + 2 points, plus 2 legend markers.
        assert_eq!(s.matches("<rect x=").count() - 2, 5 + 2);
        // Error bars where a half-width is given.
        assert_eq!(s.matches("<path ").count(), 4);
        // The missing point at τ = 3 breaks the first line: runs (0,1) and (5) → one polyline,
        // and the second series' one.
        assert_eq!(s.matches("<polyline").count(), 2);
        assert!(s.contains("θ = 0.7 &lt;&amp;&gt;"));
        assert_eq!(s, svg(&plot()));
    }

    #[test]
    fn nice_ticks() {
        assert_eq!(tick_step(10.0), 2.0);
        assert_eq!(tick_step(3.0), 1.0);
        assert_eq!(tick_step(0.4), 0.1);
        assert_eq!(tick_step(70.0), 20.0);
        assert_eq!(label(-0.0, 1.0), "0");
        assert_eq!(label(0.25, 0.05), "0.25");
    }
}

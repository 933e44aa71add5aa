//! Line plots as SVG, drawn with `plotters` (its SVG backend: text as SVG `<text>`, no font
//! files): one metric against τ, a line per θ, each point a hollow square with its 95 %
//! confidence interval as an error bar (the series nudged apart sideways so the bars do not
//! cover each other), as the paper's figures draw them. The same data gives the same file.

use plotters::prelude::*;

/// Plot size (px).
const SIZE: (u32, u32) = (520, 340);
/// Sideways offset between neighbouring series (px).
const NUDGE_PX: f64 = 7.0;
/// Line colours, in series order (the paper's red, dark cyan and dark purple first).
const COLOURS: [RGBColor; 6] = [
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x00, 0x8b, 0x8b),
    RGBColor(0x6a, 0x3d, 0x9a),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0x1f, 0x77, 0xb4),
];
/// Grid lines.
const GRID: RGBColor = RGBColor(0xdd, 0xdd, 0xdd);
/// Frame, ticks and the zero line.
const INK: RGBColor = RGBColor(0x44, 0x44, 0x44);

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
    /// The τ values: they set the x range and whether tick labels need decimals.
    pub x_ticks: Vec<f64>,
    /// The lines.
    pub series: Vec<Series>,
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

/// `v` with as many decimals as `step` needs, never `-0`.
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

/// The plot as an SVG document. Should drawing fail (it draws into memory with no font files,
/// so it does not), the document says so in its one line of text instead.
pub fn svg(plot: &Plot) -> String {
    let mut out = String::new();
    let drawn = draw(plot, &mut out);
    match drawn {
        Ok(()) => out,
        Err(e) => format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\"><text x=\"10\" y=\"20\">the plot could not be drawn: {}</text></svg>\n",
            SIZE.0,
            SIZE.1,
            escape(&e)
        ),
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The x and y ranges: the ticks and points padded 8 % (at least 0.5) sideways; the values
/// with their intervals, out to whole tick steps, up and down. Also the y tick step.
fn ranges(plot: &Plot) -> ((f64, f64), (f64, f64), f64) {
    let xs = plot.x_ticks.iter().copied().chain(
        plot.series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0)),
    );
    let (x_min, x_max) = bounds(xs).unwrap_or((0.0, 1.0));
    let x_pad = ((x_max - x_min) * 0.08).max(0.5);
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
    ((x_min - x_pad, x_max + x_pad), (y_lo, y_hi), step)
}

fn draw(plot: &Plot, out: &mut String) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let ((x_lo, x_hi), (y_lo, y_hi), step) = ranges(plot);
    let root = SVGBackend::with_string(out, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let y_ticks = ((y_hi - y_lo) / step).round() as usize + 1;
    let x_step = if plot.x_ticks.iter().all(|t| t.fract() == 0.0) {
        1.0
    } else {
        0.1
    };
    // At most one x tick per `x_step`: plotters puts them on multiples of a 1-2-5 step.
    let x_ticks = ((x_hi - x_lo) / x_step).floor() as usize + 1;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            &plot.title,
            ("sans-serif", 17).into_font().style(FontStyle::Bold),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(52)
        .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(x_ticks)
        .y_labels(y_ticks)
        .light_line_style(TRANSPARENT)
        .bold_line_style(GRID)
        .axis_style(INK)
        .x_desc(&plot.x_label)
        .y_desc(&plot.y_label)
        .x_label_formatter(&|v| label(*v, x_step))
        .y_label_formatter(&|v| label(*v, step))
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 15))
        .draw()
        .map_err(|e| err(&e))?;
    if y_lo < 0.0 && y_hi > 0.0 {
        chart
            .draw_series(LineSeries::new([(x_lo, 0.0), (x_hi, 0.0)], INK))
            .map_err(|e| err(&e))?;
    }
    // The nudge, from pixels to x units.
    let (width_px, _) = chart.plotting_area().dim_in_pixel();
    let px = (x_hi - x_lo) / f64::from(width_px.max(1));
    let n = plot.series.len();
    for (i, s) in plot.series.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let line = colour.stroke_width(2);
        let dx = (i as f64 - (n as f64 - 1.0) / 2.0) * NUDGE_PX * px;
        let points: Vec<(f64, f64, Option<f64>)> = s
            .points
            .iter()
            .filter_map(|&(x, y, ci)| y.map(|y| (x + dx, y, ci)))
            .collect();
        chart
            .draw_series(points.iter().filter_map(|&(x, y, ci)| {
                ci.map(|c| ErrorBar::new_vertical(x, y - c, y, y + c, colour.stroke_width(1), 6))
            }))
            .map_err(|e| err(&e))?;
        // One polyline per run of points without a gap; the legend entry on the first.
        let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for &(x, y, _) in &s.points {
            match y {
                Some(y) => {
                    if let Some(run) = runs.last_mut() {
                        run.push((x + dx, y));
                    }
                }
                None => runs.push(Vec::new()),
            }
        }
        let mut labelled = false;
        for run in runs.iter().filter(|r| r.len() > 1) {
            let drawn = chart
                .draw_series(LineSeries::new(run.iter().copied(), line))
                .map_err(|e| err(&e))?;
            if !labelled {
                labelled = true;
                drawn.label(&s.label).legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new([(0, 0), (20, 0)], line)
                        + Rectangle::new([(7, -3), (13, 3)], WHITE.filled())
                        + Rectangle::new([(7, -3), (13, 3)], line)
                });
            }
        }
        let markers = chart
            .draw_series(points.iter().map(|&(x, y, _)| {
                EmptyElement::at((x, y))
                    + Rectangle::new([(-3, -3), (4, 4)], WHITE.filled())
                    + Rectangle::new([(-3, -3), (4, 4)], line)
            }))
            .map_err(|e| err(&e))?;
        if !labelled {
            // A series of single points still gets its legend entry.
            markers.label(&s.label).legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + Rectangle::new([(7, -3), (13, 3)], WHITE.filled())
                    + Rectangle::new([(7, -3), (13, 3)], line)
            });
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(INK)
        .label_font(("sans-serif", 15))
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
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

    /// The lines of `svg` that draw element `tag` in `colour`.
    fn drawn<'a>(svg: &'a str, tag: &str, colour: &str) -> Vec<&'a str> {
        svg.lines()
            .filter(|l| l.starts_with(tag) && l.contains(&format!("stroke=\"{colour}\"")))
            .collect()
    }

    #[test]
    fn draws_title_axes_ticks_lines_bars_markers_and_legend() {
        let s = svg(&plot());
        assert!(s.starts_with("<svg "), "{s}");
        assert!(s.trim_end().ends_with("</svg>"), "{s}");
        // Texts (plotters writes each on its own line, escaped).
        for text in [
            "Serving time",
            "τ (s)",
            "s",
            "θ = 0.3",
            "θ = 0.7 &lt;&amp;&gt;",
        ] {
            assert!(s.contains(&format!("\n{text}\n</text>")), "{text}:\n{s}");
        }
        // x tick labels at whole τ values; y tick labels.
        for tick in ["0", "1", "3", "5"] {
            assert!(s.contains(&format!("\n{tick}\n</text>")), "{tick}:\n{s}");
        }
        let (red, cyan) = ("#D62728", "#008B8B");
        // The missing point at τ = 3 breaks the first line: runs (0, 1) and (5) → one
        // polyline; the second series' one; each with its legend line.
        assert_eq!(drawn(&s, "<polyline", red).len(), 1 + 1, "{s}");
        assert_eq!(drawn(&s, "<polyline", cyan).len(), 1 + 1, "{s}");
        // Error bars (a stem and two caps) where a half-width is given: 2 and 2.
        assert_eq!(drawn(&s, "<line", red).len(), 2 * 3, "{s}");
        assert_eq!(drawn(&s, "<line", cyan).len(), 2 * 3, "{s}");
        // Hollow square markers: 3 and 2 points, and one in each legend entry.
        assert_eq!(drawn(&s, "<rect", red).len(), 3 + 1, "{s}");
        assert_eq!(drawn(&s, "<rect", cyan).len(), 2 + 1, "{s}");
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

    #[test]
    fn ranges_hold_every_interval_and_end_on_ticks() {
        let ((x_lo, x_hi), (y_lo, y_hi), step) = ranges(&plot());
        assert!(x_lo < 0.0 && x_hi > 5.0);
        assert!(y_lo <= 0.8 && y_hi >= 3.9);
        assert_eq!(step, 1.0);
        assert_eq!((y_lo, y_hi), (0.0, 4.0));
    }
}

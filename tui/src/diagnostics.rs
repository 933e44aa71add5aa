//! Rendering engine diagnostics on the terminal: the `file:line:column: message` line first,
//! then miette's snippet with its label and help.

use bt_engine::Diagnostics;

/// Writes every diagnostic to stderr.
pub fn eprint_diagnostics(diags: &Diagnostics) {
    eprint!("{}", render(diags));
}

/// Every diagnostic as text: header line, then the rendered snippet.
pub fn render(diags: &Diagnostics) -> String {
    let mut out = String::new();
    for (d, report) in diags.items.iter().zip(diags.reports()) {
        out.push_str(&diags.header(d));
        out.push('\n');
        out.push_str(&format!("{report:?}"));
        out.push('\n');
    }
    out
}

/// Every diagnostic as plain text without colours or links (the inspector's panel): header
/// line, then miette's snippet with its label and help, drawn `width` columns wide.
pub fn render_plain(diags: &Diagnostics, width: usize) -> String {
    let handler =
        miette::GraphicalReportHandler::new_themed(miette::GraphicalTheme::unicode_nocolor())
            .with_links(false)
            .with_width(width.max(20));
    let mut out = String::new();
    for (d, report) in diags.items.iter().zip(diags.reports()) {
        out.push_str(&diags.header(d));
        out.push('\n');
        let diagnostic: &dyn miette::Diagnostic = report.as_ref();
        if handler.render_report(&mut out, diagnostic).is_err() {
            out.push_str(&d.message);
        }
        out.push('\n');
    }
    out
}

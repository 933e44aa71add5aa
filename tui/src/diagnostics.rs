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

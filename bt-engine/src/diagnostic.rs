//! Problems found in tree files, with the spans that locate them.
//!
//! Each diagnostic renders as a first line `file:line:column: message` (what editors and
//! `grep` understand) followed by miette's source snippet with a label and a help line.

use std::fmt;

use miette::{LabeledSpan, MietteError, MietteSpanContents, SourceCode, SourceSpan, SpanContents};

use crate::def::{SourceFile, SourceMap, Span};

/// Lines longer than this (in bytes) are cut to a window around the label.
const MAX_SNIPPET_LINE: usize = 240;
/// Bytes kept on each side of the label on a cut line.
const SNIPPET_MARGIN: usize = 80;
/// At most this many bytes of a long label are shown.
const MAX_LABEL: usize = 160;
/// Context lines shown above and below the label (short lines only).
const CONTEXT_LINES: usize = 2;

/// One problem in a tree file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostic {
    /// Where it is; `None` for problems without a place (e.g. an unreadable file).
    pub span: Option<Span>,
    /// What is wrong, in one line.
    pub message: String,
    /// The short label under the snippet.
    pub label: String,
    /// A suggestion ("did you mean `Sequence`?"), if there is one.
    pub help: Option<String>,
}

impl Diagnostic {
    /// A diagnostic at `span`.
    pub fn at(span: Span, message: impl Into<String>, label: impl Into<String>) -> Self {
        Diagnostic {
            span: Some(span),
            message: message.into(),
            label: label.into(),
            help: None,
        }
    }

    /// A diagnostic without a place.
    pub fn bare(message: impl Into<String>) -> Self {
        Diagnostic {
            span: None,
            message: message.into(),
            label: String::new(),
            help: None,
        }
    }

    /// Adds a suggestion.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// Adds "did you mean `x`?" when a candidate is close to `wrong`.
    pub fn suggest<'a>(self, wrong: &str, candidates: impl IntoIterator<Item = &'a str>) -> Self {
        match closest(wrong, candidates) {
            Some(c) => self.with_help(format!("did you mean `{c}`?")),
            None => self,
        }
    }
}

/// The candidate closest to `wrong`, if it is close enough to be a likely typo.
pub fn closest<'a>(wrong: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lower = wrong.to_lowercase();
    candidates
        .into_iter()
        .map(|c| {
            let d = strsim::damerau_levenshtein(&lower, &c.to_lowercase());
            (d, c)
        })
        .filter(|(d, c)| *d <= (c.chars().count().max(wrong.chars().count()) / 3).max(1))
        .min_by_key(|(d, c)| (*d, c.len()))
        .map(|(_, c)| c)
}

/// All problems found in one load or validation, with the sources to render them.
#[derive(Debug, Clone, Default)]
pub struct Diagnostics {
    /// The problems, in the order found.
    pub items: Vec<Diagnostic>,
    /// The files they point into.
    pub sources: SourceMap,
}

impl Diagnostics {
    /// Diagnostics over `sources`.
    pub fn new(sources: SourceMap) -> Self {
        Diagnostics {
            items: Vec::new(),
            sources,
        }
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// The number of problems.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// Adds one.
    pub fn push(&mut self, d: Diagnostic) {
        self.items.push(d);
    }

    /// The first line of a diagnostic: `file:line:column: message`.
    pub fn header(&self, d: &Diagnostic) -> String {
        match d.span.and_then(|s| Some((s, self.sources.get(s.file)?))) {
            Some((s, f)) => format!("{}:{}:{}: {}", f.name, s.line, s.col, d.message),
            None => d.message.clone(),
        }
    }

    /// Every diagnostic as a miette report (header as the message, snippet and label).
    pub fn reports(&self) -> Vec<miette::Report> {
        self.items
            .iter()
            .map(|d| {
                let rendered = RenderedDiagnostic::new(self, d);
                miette::Report::new(rendered)
            })
            .collect()
    }

    /// Plain-text rendering: each header, then its help, one per line.
    pub fn to_plain(&self) -> String {
        let mut out = String::new();
        for d in &self.items {
            out.push_str(&self.header(d));
            out.push('\n');
            if let Some(h) = &d.help {
                out.push_str("  help: ");
                out.push_str(h);
                out.push('\n');
            }
        }
        out
    }
}

impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let headers: Vec<_> = self.items.iter().map(|d| self.header(d)).collect();
        f.write_str(&headers.join("\n"))
    }
}

impl std::error::Error for Diagnostics {}

/// One diagnostic in the shape miette renders.
#[derive(Debug)]
pub struct RenderedDiagnostic {
    /// The message (the `file:line:column` header is printed separately, first).
    header: String,
    label: String,
    help: Option<String>,
    source: Option<SnippetSource>,
    span: Option<SourceSpan>,
}

/// The part of a file a diagnostic shows: a few short lines around the label, or a window of
/// a long line around the label's column — never the whole file (a one-line file of 100k
/// nodes would otherwise print its whole line for every diagnostic).
#[derive(Debug)]
struct SnippetSource {
    name: String,
    /// The window's text.
    text: String,
    /// Its byte offset in the file.
    offset: usize,
    /// The 0-based line and column (in characters) where it starts.
    line: usize,
    column: usize,
}

impl SnippetSource {
    /// The window of `file` around the label `start..end`; returns it and the label's span
    /// (clamped to the window).
    fn around(file: &SourceFile, start: usize, end: usize) -> (SnippetSource, SourceSpan) {
        let text: &str = &file.text;
        let floor = |mut i: usize| {
            i = i.min(text.len());
            while !text.is_char_boundary(i) {
                i -= 1;
            }
            i
        };
        let ceil = |mut i: usize| {
            i = i.min(text.len());
            while !text.is_char_boundary(i) {
                i += 1;
            }
            i
        };
        let start = floor(start);
        let end = ceil(end.max(start)).min(ceil(start + MAX_LABEL));
        let (line, bounds) = file.line_bounds(start);
        let (from, to) = if bounds.len() > MAX_SNIPPET_LINE {
            let from = floor(start.saturating_sub(SNIPPET_MARGIN).max(bounds.start));
            let to = ceil((end.max(start + 1) + SNIPPET_MARGIN).min(bounds.end.max(end)));
            (from, to)
        } else {
            // Short lines: up to CONTEXT_LINES short lines around the label's lines.
            let (last_line, last_bounds) = file.line_bounds(end.saturating_sub(1).max(start));
            let mut first = line;
            while first > 0
                && line - first < CONTEXT_LINES
                && file.bounds_of_line(first - 1).len() <= MAX_SNIPPET_LINE
            {
                first -= 1;
            }
            let mut last = last_line;
            let mut to = last_bounds.end.max(end);
            if last_bounds.len() > MAX_SNIPPET_LINE {
                to = ceil((end + SNIPPET_MARGIN).min(last_bounds.end));
            } else {
                while last + 1 < file.line_count()
                    && last - last_line < CONTEXT_LINES
                    && file.bounds_of_line(last + 1).len() <= MAX_SNIPPET_LINE
                {
                    last += 1;
                }
                to = to.max(file.bounds_of_line(last).end);
            }
            (file.bounds_of_line(first).start, to)
        };
        let (wline, wcol) = file.line_col(from);
        let snippet = SnippetSource {
            name: file.name.clone(),
            text: text.get(from..to).unwrap_or("").to_string(),
            offset: from,
            line: wline as usize - 1,
            column: wcol as usize - 1,
        };
        let span = SourceSpan::new(start.into(), end.min(to).saturating_sub(start));
        (snippet, span)
    }
}

impl SourceCode for SnippetSource {
    fn read_span<'a>(
        &'a self,
        span: &SourceSpan,
        context_lines_before: usize,
        context_lines_after: usize,
    ) -> Result<Box<dyn SpanContents<'a> + 'a>, MietteError> {
        let rel_start = span
            .offset()
            .saturating_sub(self.offset)
            .min(self.text.len());
        let rel_len = span.len().min(self.text.len() - rel_start);
        let inner = self.text.as_str().read_span(
            &SourceSpan::new(rel_start.into(), rel_len),
            context_lines_before,
            context_lines_after,
        )?;
        let line = inner.line();
        Ok(Box::new(MietteSpanContents::new_named(
            self.name.clone(),
            inner.data(),
            SourceSpan::new(
                (inner.span().offset() + self.offset).into(),
                inner.span().len(),
            ),
            line + self.line,
            if line == 0 {
                inner.column() + self.column
            } else {
                inner.column()
            },
            inner.line_count(),
        )))
    }
}

impl RenderedDiagnostic {
    /// Prepares `d` (from `all`) for rendering.
    pub fn new(all: &Diagnostics, d: &Diagnostic) -> Self {
        let file = d.span.and_then(|s| Some((s, all.sources.get(s.file)?)));
        let (source, span) = match file {
            Some((s, f)) => {
                let (snippet, span) = SnippetSource::around(f, s.start as usize, s.end as usize);
                (Some(snippet), Some(span))
            }
            None => (None, None),
        };
        RenderedDiagnostic {
            header: d.message.clone(),
            label: d.label.clone(),
            help: d.help.clone(),
            source,
            span,
        }
    }
}

impl fmt::Display for RenderedDiagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.header)
    }
}

impl std::error::Error for RenderedDiagnostic {}

impl miette::Diagnostic for RenderedDiagnostic {
    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        self.help
            .as_ref()
            .map(|h| Box::new(h) as Box<dyn fmt::Display>)
    }

    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        self.source.as_ref().map(|s| s as &dyn miette::SourceCode)
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        let span = self.span?;
        let label = (!self.label.is_empty()).then(|| self.label.clone());
        Some(Box::new(std::iter::once(LabeledSpan::new_with_span(
            label, span,
        ))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_close_names_only() {
        let names = ["Sequence", "Fallback", "ReactiveSequence"];
        assert_eq!(closest("Sequenc", names), Some("Sequence"));
        assert_eq!(closest("sequence", names), Some("Sequence"));
        assert_eq!(closest("Banana", names), None);
    }

    #[test]
    fn header_is_file_line_column_message() {
        let mut sm = SourceMap::new();
        let f = sm.add_text("trees/x.xml", None, "<root>\n    <Sequenc/>\n</root>");
        let span = sm.span(f, 11, 19);
        let mut ds = Diagnostics::new(sm);
        ds.push(Diagnostic::at(
            span,
            "unknown node `Sequenc`",
            "not registered",
        ));
        assert_eq!(
            ds.header(&ds.items[0]),
            "trees/x.xml:2:5: unknown node `Sequenc`"
        );
        assert_eq!(ds.reports().len(), 1);
    }

    fn render(ds: &Diagnostics) -> String {
        let handler =
            miette::GraphicalReportHandler::new_themed(miette::GraphicalTheme::unicode_nocolor())
                .with_width(200);
        let mut out = String::new();
        for r in ds.reports() {
            handler
                .render_report(&mut out, r.as_ref())
                .unwrap_or_default();
        }
        out
    }

    /// A diagnostic on a very long line shows a window around the column, not the line
    /// (issue 23 #11: a one-line 100k-deep file printed 2.1 MB).
    #[test]
    fn a_snippet_on_a_long_line_is_a_window_around_the_column() {
        let line = format!("{}<Bad/>{}", "<A>".repeat(100_000), "</A>".repeat(100_000));
        let mut sm = SourceMap::new();
        let f = sm.add_text("long.xml", None, format!("<root>\n{line}\n</root>"));
        let at = 7 + 300_000;
        let span = sm.span(f, at, at + 4);
        let mut ds = Diagnostics::new(sm);
        for _ in 0..3 {
            ds.push(Diagnostic::at(span, "unknown node `Bad`", "here"));
        }
        let out = render(&ds);
        assert!(out.len() < 3 * 1500, "{} bytes:\n{out}", out.len());
        assert!(out.contains("<Bad/>"), "{out}");
        assert!(out.contains("long.xml:2:300001"), "{out}");
        // A label spanning the whole long line is cut too.
        let mut sm = SourceMap::new();
        let f = sm.add_text("long.xml", None, line.clone());
        let span = sm.span(f, 0, line.len());
        let mut ds = Diagnostics::new(sm);
        ds.push(Diagnostic::at(span, "too deep", "here"));
        let out = render(&ds);
        assert!(out.len() < 1500, "{} bytes", out.len());
    }

    /// Short lines keep their context, and line and column stay those of the file.
    #[test]
    fn a_snippet_on_short_lines_shows_the_context_with_true_positions() {
        let text: String = (1..=40).map(|i| format!("line {i}\n")).collect();
        let mut sm = SourceMap::new();
        let f = sm.add_text("t.txt", None, text.clone());
        let at = text.find("line 20").unwrap_or(0) + 5;
        let span = sm.span(f, at, at + 2);
        let mut ds = Diagnostics::new(sm);
        ds.push(Diagnostic::at(span, "here it is", "this"));
        let out = render(&ds);
        assert!(out.contains("t.txt:20:6"), "{out}");
        assert!(out.contains("line 19") && out.contains("line 21"), "{out}");
        assert!(
            !out.contains("line 10\n") && !out.contains("line 30"),
            "{out}"
        );
    }
}

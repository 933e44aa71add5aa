//! Problems found in tree files, with the spans that locate them.
//!
//! Each diagnostic renders as a first line `file:line:column: message` (what editors and
//! `grep` understand) followed by miette's source snippet with a label and a help line.

use std::fmt;

use miette::{LabeledSpan, NamedSource, SourceSpan};

use crate::def::{SourceMap, Span};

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
    source: Option<NamedSource<String>>,
    span: Option<SourceSpan>,
}

impl RenderedDiagnostic {
    /// Prepares `d` (from `all`) for rendering.
    pub fn new(all: &Diagnostics, d: &Diagnostic) -> Self {
        let file = d.span.and_then(|s| Some((s, all.sources.get(s.file)?)));
        RenderedDiagnostic {
            header: d.message.clone(),
            label: d.label.clone(),
            help: d.help.clone(),
            source: file.map(|(_, f)| NamedSource::new(f.name.clone(), f.text.to_string())),
            span: file.map(|(s, f)| {
                let start = (s.start as usize).min(f.text.len());
                let len = (s.end.saturating_sub(s.start) as usize).min(f.text.len() - start);
                SourceSpan::new(start.into(), len)
            }),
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
}

//! Tree file formats. Today: BehaviorTree.CPP v4 XML (`xml`). Loading a file also loads
//! what it includes, recursively, relative to the including file.

pub mod xml;

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use crate::def::{FileId, TreeDef, TreeSet};
use crate::diagnostic::{Diagnostic, Diagnostics};

/// Loads a tree file and everything it includes.
pub fn load_file(path: &Path) -> Result<TreeSet, Diagnostics> {
    let mut set = TreeSet::default();
    let mut diags = Vec::new();
    let mut seen = HashSet::new();
    load_recursive(path, None, &mut set, &mut diags, &mut seen);
    finish(set, diags)
}

/// Loads tree text held in memory (`name` is shown in diagnostics; includes resolve against
/// `dir`).
pub fn load_text(name: &str, dir: Option<&Path>, text: &str) -> Result<TreeSet, Diagnostics> {
    let mut set = TreeSet::default();
    let mut diags = Vec::new();
    let file = set.sources.add_text(name, dir.map(Path::to_path_buf), text);
    let mut seen = HashSet::new();
    parse_and_follow(file, &mut set, &mut diags, &mut seen);
    finish(set, diags)
}

fn finish(set: TreeSet, diags: Vec<Diagnostic>) -> Result<TreeSet, Diagnostics> {
    if diags.is_empty() {
        Ok(set)
    } else {
        Err(Diagnostics {
            items: diags,
            sources: set.sources,
        })
    }
}

fn canonical(path: &Path) -> PathBuf {
    path.canonicalize().unwrap_or_else(|_| path.to_path_buf())
}

fn load_recursive(
    path: &Path,
    from: Option<crate::def::Span>,
    set: &mut TreeSet,
    diags: &mut Vec<Diagnostic>,
    seen: &mut HashSet<PathBuf>,
) {
    let key = canonical(path);
    if !seen.insert(key) {
        if let Some(span) = from {
            diags.push(
                Diagnostic::at(
                    span,
                    format!(
                        "`{}` is included more than once or recursively",
                        path.display()
                    ),
                    "included again here",
                )
                .with_help("each file may be included once; remove this <include>"),
            );
        }
        return;
    }
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => {
            let msg = format!("cannot read `{}`: {e}", path.display());
            diags.push(match from {
                Some(span) => Diagnostic::at(span, msg, "included here")
                    .with_help("include paths are relative to the including file"),
                None => Diagnostic::bare(msg),
            });
            return;
        }
    };
    let file = set.sources.add_file(path, text);
    parse_and_follow(file, set, diags, seen);
}

fn parse_and_follow(
    file: FileId,
    set: &mut TreeSet,
    diags: &mut Vec<Diagnostic>,
    seen: &mut HashSet<PathBuf>,
) {
    let Some(src) = set.sources.get(file) else {
        return;
    };
    let text = src.text.clone();
    let dir = src.dir.clone();
    if let Some(d) = &dir {
        if let Some(name) = Path::new(&src.name).file_name() {
            seen.insert(canonical(&d.join(name)));
        }
    }
    let doc: TreeDef = match xml::parse(&text, file, &set.sources) {
        Ok(d) => d,
        Err(mut e) => {
            diags.append(&mut e);
            return;
        }
    };
    let includes = doc.includes.clone();
    set.docs.push(doc);
    for inc in includes {
        let base = dir.clone().unwrap_or_default();
        load_recursive(&base.join(&inc.path), Some(inc.span), set, diags, seen);
    }
}

//! Tree file formats: BehaviorTree.CPP v4 XML (`xml`) and the hoi-bt/1 YAML form (`yaml`).
//! Loading a file also loads what it includes, recursively, relative to the including file;
//! each file's format comes from its extension, so includes may mix formats.

pub mod xml;
pub mod yaml;

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use crate::def::{FileId, TreeDef, TreeSet};
use crate::diagnostic::{Diagnostic, Diagnostics};

/// A tree file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// BehaviorTree.CPP v4 XML.
    Xml,
    /// The hoi-bt/1 YAML form.
    Yaml,
}

impl Format {
    /// The format named by a path's extension (`.xml`, `.yaml`, `.yml`), if any.
    pub fn from_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "xml" => Some(Format::Xml),
            "yaml" | "yml" => Some(Format::Yaml),
            _ => None,
        }
    }

    /// The format of text without a telling extension: XML if it starts with `<`.
    pub fn sniff(text: &str) -> Format {
        if text
            .trim_start_matches('\u{feff}')
            .trim_start()
            .starts_with('<')
        {
            Format::Xml
        } else {
            Format::Yaml
        }
    }

    /// The format named `xml` or `yaml`/`yml`.
    pub fn from_name(name: &str) -> Option<Format> {
        match name.to_ascii_lowercase().as_str() {
            "xml" => Some(Format::Xml),
            "yaml" | "yml" => Some(Format::Yaml),
            _ => None,
        }
    }

    /// Parses one document of this format (no includes are followed).
    pub fn parse(
        self,
        text: &str,
        file: FileId,
        sources: &crate::def::SourceMap,
    ) -> Result<TreeDef, Vec<Diagnostic>> {
        match self {
            Format::Xml => xml::parse(text, file, sources),
            Format::Yaml => yaml::parse(text, file, sources),
        }
    }

    /// Prints a definition in this format.
    pub fn print(self, def: &TreeDef) -> String {
        match self {
            Format::Xml => xml::print(def),
            Format::Yaml => yaml::print(def),
        }
    }
}

/// Loads a tree file and everything it includes.
pub fn load_file(path: &Path) -> Result<TreeSet, Diagnostics> {
    let mut set = TreeSet::default();
    let mut diags = Vec::new();
    let mut seen = HashSet::new();
    load_recursive(path, None, &mut set, &mut diags, &mut seen);
    finish(set, diags)
}

/// Loads XML tree text held in memory (`name` is shown in diagnostics; includes resolve
/// against `dir`).
pub fn load_text(name: &str, dir: Option<&Path>, text: &str) -> Result<TreeSet, Diagnostics> {
    load_text_as(Format::Xml, name, dir, text)
}

/// Loads tree text of `format` held in memory (`name` is shown in diagnostics; includes
/// resolve against `dir`).
pub fn load_text_as(
    format: Format,
    name: &str,
    dir: Option<&Path>,
    text: &str,
) -> Result<TreeSet, Diagnostics> {
    let mut set = TreeSet::default();
    let mut diags = Vec::new();
    let file = set.sources.add_text(name, dir.map(Path::to_path_buf), text);
    let mut seen = HashSet::new();
    parse_and_follow(file, format, &mut set, &mut diags, &mut seen);
    finish(set, diags)
}

/// Reads and parses one file without following its includes (what `hoi-bt convert` needs).
pub fn parse_file(path: &Path) -> Result<(TreeDef, Format), Diagnostics> {
    let mut sources = crate::def::SourceMap::new();
    let text = std::fs::read_to_string(path).map_err(|e| Diagnostics {
        items: vec![Diagnostic::bare(format!(
            "cannot read `{}`: {e}",
            path.display()
        ))],
        sources: sources.clone(),
    })?;
    let format = Format::from_path(path).unwrap_or_else(|| Format::sniff(&text));
    let file = sources.add_file(path, text.as_str());
    format
        .parse(&text, file, &sources)
        .map(|d| (d, format))
        .map_err(|items| Diagnostics { items, sources })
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
    let format = Format::from_path(path).unwrap_or_else(|| Format::sniff(&text));
    let file = set.sources.add_file(path, text);
    parse_and_follow(file, format, set, diags, seen);
}

fn parse_and_follow(
    file: FileId,
    format: Format,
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
    let doc: TreeDef = match format.parse(&text, file, &set.sources) {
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

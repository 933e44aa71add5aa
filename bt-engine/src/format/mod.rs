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

/// The largest tree file read by default (16 MiB): the main file and every include.
pub const DEFAULT_MAX_FILE_BYTES: u64 = 16 * 1024 * 1024;

/// Limits on what loading reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LoadOptions {
    /// The largest file read, in bytes ([`DEFAULT_MAX_FILE_BYTES`]).
    pub max_file_bytes: u64,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions {
            max_file_bytes: DEFAULT_MAX_FILE_BYTES,
        }
    }
}

/// Why a tree file was not read. The messages never quote the file's contents.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// Not a regular file (a directory, a device such as `/dev/zero`, a FIFO, a socket).
    #[error("`{path}` is not a regular file ({what})")]
    NotAFile {
        /// The path.
        path: String,
        /// What it is instead.
        what: &'static str,
    },
    /// Larger than the limit (or it grew past it while being read).
    #[error("`{path}` is larger than the {limit}-byte limit for tree files")]
    TooLarge {
        /// The path.
        path: String,
        /// The limit.
        limit: u64,
    },
    /// Not UTF-8 text.
    #[error("`{path}` is not a BehaviorTree XML/YAML file (it is not UTF-8 text)")]
    NotText {
        /// The path.
        path: String,
    },
    /// The operating system refused.
    #[error("cannot read `{path}`: {source}")]
    Io {
        /// The path.
        path: String,
        /// Its error.
        #[source]
        source: std::io::Error,
    },
}

fn file_kind(ft: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if ft.is_fifo() {
            return "a FIFO";
        }
        if ft.is_char_device() || ft.is_block_device() {
            return "a device";
        }
        if ft.is_socket() {
            return "a socket";
        }
    }
    if ft.is_dir() {
        "a directory"
    } else {
        "not a file"
    }
}

/// Reads a tree file: only a regular file, only up to `max_bytes`, only UTF-8 text. A FIFO
/// or a device is refused before it is read (and, on Linux, opened without blocking, so
/// one swapped in meanwhile cannot hang the load).
pub fn read_tree_file(path: &Path, max_bytes: u64) -> Result<String, ReadError> {
    use std::io::Read;
    let name = || path.display().to_string();
    let io = |source| ReadError::Io {
        path: name(),
        source,
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(ReadError::NotAFile {
            path: name(),
            what: file_kind(&meta.file_type()),
        });
    }
    let too_large = || ReadError::TooLarge {
        path: name(),
        limit: max_bytes,
    };
    if meta.len() > max_bytes {
        return Err(too_large());
    }
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::fs::OpenOptionsExt;
        // O_NONBLOCK: opening a FIFO must not wait for a writer.
        options.custom_flags(0o4000);
    }
    let file = options.open(path).map_err(io)?;
    let meta = file.metadata().map_err(io)?;
    if !meta.is_file() {
        return Err(ReadError::NotAFile {
            path: name(),
            what: file_kind(&meta.file_type()),
        });
    }
    let mut bytes = Vec::with_capacity(meta.len().min(max_bytes) as usize);
    file.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_large());
    }
    String::from_utf8(bytes).map_err(|_| ReadError::NotText { path: name() })
}

/// Whether text that failed to parse is plausibly a tree file with a mistake in it (then
/// its diagnostics, with snippets, are shown) rather than some other file (then only "not a
/// tree file" is said, so that nothing of it is echoed).
fn looks_like_a_tree(text: &str, format: Format) -> bool {
    match format {
        Format::Xml => ["<root", "<BehaviorTree", "BTCPP_format", "<TreeNodesModel"]
            .iter()
            .any(|tag| text.contains(tag)),
        Format::Yaml => text.lines().any(|l| {
            let l = l.trim_end();
            ["trees:", "main_tree:", "include:", "models:"]
                .iter()
                .any(|k| l.starts_with(k))
                || l.starts_with('{')
        }),
    }
}

/// Loads a tree file and everything it includes.
pub fn load_file(path: &Path) -> Result<TreeSet, Diagnostics> {
    load_file_with(path, &LoadOptions::default())
}

/// [`load_file`] with explicit limits.
pub fn load_file_with(path: &Path, options: &LoadOptions) -> Result<TreeSet, Diagnostics> {
    let mut set = TreeSet::default();
    let mut diags = Vec::new();
    let mut seen = HashSet::new();
    let mut cx = LoadCx {
        set: &mut set,
        diags: &mut diags,
        seen: &mut seen,
        options: *options,
    };
    cx.load_recursive(path, None);
    finish(set, diags)
}

struct LoadCx<'a> {
    set: &'a mut TreeSet,
    diags: &'a mut Vec<Diagnostic>,
    seen: &'a mut HashSet<PathBuf>,
    options: LoadOptions,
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
    let mut cx = LoadCx {
        set: &mut set,
        diags: &mut diags,
        seen: &mut seen,
        options: LoadOptions::default(),
    };
    cx.parse_and_follow(file, format, None);
    finish(set, diags)
}

/// Reads and parses one file without following its includes (what `hoi-bt convert` needs).
pub fn parse_file(path: &Path) -> Result<(TreeDef, Format), Diagnostics> {
    let mut sources = crate::def::SourceMap::new();
    let text = read_tree_file(path, DEFAULT_MAX_FILE_BYTES).map_err(|e| Diagnostics {
        items: vec![Diagnostic::bare(e.to_string())],
        sources: sources.clone(),
    })?;
    let format = Format::from_path(path).unwrap_or_else(|| Format::sniff(&text));
    let file = sources.add_file(path, text.as_str());
    format
        .parse(&text, file, &sources)
        .map(|d| (d, format))
        .map_err(|items| {
            if looks_like_a_tree(&text, format) {
                Diagnostics { items, sources }
            } else {
                Diagnostics {
                    items: vec![not_a_tree(path, None)],
                    sources: crate::def::SourceMap::new(),
                }
            }
        })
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

/// "`path` is not a BehaviorTree XML/YAML file", at the `<include>` that named it.
fn not_a_tree(path: &Path, from: Option<crate::def::Span>) -> Diagnostic {
    let msg = format!("`{}` is not a BehaviorTree XML/YAML file", path.display());
    let help = "a tree file is XML with a <root> element (BehaviorTree.CPP v4) or hoi-bt/1 YAML \
                with `trees:`";
    match from {
        Some(span) => Diagnostic::at(span, msg, "included here").with_help(help),
        None => Diagnostic::bare(msg).with_help(help),
    }
}

impl LoadCx<'_> {
    fn load_recursive(&mut self, path: &Path, from: Option<crate::def::Span>) {
        let key = canonical(path);
        if !self.seen.insert(key) {
            if let Some(span) = from {
                self.diags.push(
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
        let text = match read_tree_file(path, self.options.max_file_bytes) {
            Ok(t) => t,
            Err(e) => {
                let msg = e.to_string();
                self.diags.push(match from {
                    Some(span) => Diagnostic::at(span, msg, "included here")
                        .with_help("include paths are relative to the including file"),
                    None => Diagnostic::bare(msg),
                });
                return;
            }
        };
        let format = Format::from_path(path).unwrap_or_else(|| Format::sniff(&text));
        let file = self.set.sources.add_file(path, text);
        self.parse_and_follow(file, format, Some((path, from)));
    }

    /// Parses `file` and loads its includes. `origin` is the path it was read from and the
    /// `<include>` that named it (none for in-memory text, which is always shown).
    fn parse_and_follow(
        &mut self,
        file: FileId,
        format: Format,
        origin: Option<(&Path, Option<crate::def::Span>)>,
    ) {
        let Some(src) = self.set.sources.get(file) else {
            return;
        };
        let text = src.text.clone();
        let dir = src.dir.clone();
        if let Some(d) = &dir {
            if let Some(name) = Path::new(&src.name).file_name() {
                self.seen.insert(canonical(&d.join(name)));
            }
        }
        let doc: TreeDef = match format.parse(&text, file, &self.set.sources) {
            Ok(d) => d,
            Err(mut e) => {
                match origin {
                    Some((path, from)) if !looks_like_a_tree(&text, format) => {
                        self.diags.push(not_a_tree(path, from));
                    }
                    _ => self.diags.append(&mut e),
                }
                return;
            }
        };
        let includes = doc.includes.clone();
        self.set.docs.push(doc);
        for inc in includes {
            // As BehaviorTree.CPP: relative to the including file's directory (to the
            // working directory for text without one); absolute paths as they are.
            let base = dir.clone().unwrap_or_default();
            self.load_recursive(&base.join(&inc.path), Some(inc.span));
        }
    }
}

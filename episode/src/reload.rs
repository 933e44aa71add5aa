//! Hot reload, the harness's half: a file watcher (notify, debounced by
//! notify-debouncer-full) over the *directories* of the tree file and its includes — editors
//! save by writing a new file and renaming it over the old one — and the re-load that hands a
//! re-parsed, re-validated definition to the engine's [`Tree::replace`].
//!
//! A valid edit is swapped in at the next tick boundary (the engine emits `reload` with
//! `ok:true`, then a new `tree` event). An invalid one leaves the old tree running and is
//! reported through [`Tree::report_reload_failure`] (a `reload` event with `ok:false` and the
//! diagnostic).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::mpsc::Sender;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use bt_engine::{SourceMap, Tree, TreeSet};
use notify_debouncer_full::notify::{RecommendedWatcher, RecursiveMode};
use notify_debouncer_full::{DebounceEventResult, Debouncer, RecommendedCache, new_debouncer};

use crate::run_loop::Control;

/// How long the watcher waits for a burst of file events (an editor's save) to settle.
pub const DEBOUNCE: Duration = Duration::from_millis(50);

/// Why the file watcher could not start.
#[derive(Debug, thiserror::Error)]
pub enum ReloadError {
    /// The operating system's watcher refused.
    #[error("cannot watch `{dir}` for changes: {source}")]
    Watch {
        /// The directory.
        dir: String,
        /// The watcher's error.
        #[source]
        source: notify_debouncer_full::notify::Error,
    },
}

/// Every diagnostic as plain text without colours or links (the inspector's panel): header
/// line, then miette's snippet with its label and help, drawn `width` columns wide.
pub fn render_plain(diags: &bt_engine::Diagnostics, width: usize) -> String {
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

/// The result of one re-load.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ReloadOutcome {
    /// Validated and built; swapped in at the next tick.
    Accepted,
    /// Invalid; the old tree runs on. Holds the diagnostic as plain text.
    Rejected(String),
}

type FileSet = Arc<Mutex<BTreeSet<PathBuf>>>;
type FileList = Arc<Mutex<Vec<PathBuf>>>;

/// Re-loads a tree file into a running [`Tree`], optionally whenever it changes on disk.
pub struct Reloader {
    file: PathBuf,
    /// Watched files that changed since the last re-load (absolute), in the order seen.
    changed: FileList,
    /// How the definition names each source file, by absolute path.
    names: std::collections::BTreeMap<PathBuf, String>,
    rejected: Arc<Mutex<Option<String>>>,
    watched_files: FileSet,
    watched_dirs: BTreeSet<PathBuf>,
    debouncer: Option<Debouncer<RecommendedWatcher, RecommendedCache>>,
}

impl std::fmt::Debug for Reloader {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Reloader")
            .field("file", &self.file)
            .field("watched_dirs", &self.watched_dirs)
            .finish_non_exhaustive()
    }
}

/// The absolute path of `p`, resolving symbolic links when the file exists.
fn absolute(p: &Path) -> PathBuf {
    if let Ok(c) = p.canonicalize() {
        return c;
    }
    match (p.parent(), p.file_name()) {
        (Some(dir), Some(name)) => {
            let dir = if dir.as_os_str().is_empty() {
                Path::new(".")
            } else {
                dir
            };
            dir.canonicalize()
                .map(|d| d.join(name))
                .unwrap_or_else(|_| p.to_path_buf())
        }
        _ => p.to_path_buf(),
    }
}

/// Every file a definition was read from (the tree file and its includes), absolute.
pub fn source_files(set: &TreeSet) -> BTreeSet<PathBuf> {
    files_of(&set.sources)
}

fn files_of(sources: &SourceMap) -> BTreeSet<PathBuf> {
    sources
        .files()
        .filter(|(_, f)| f.dir.is_some())
        .map(|(_, f)| absolute(Path::new(&f.name)))
        .collect()
}

impl Reloader {
    /// A reloader for `file` (nothing watched yet).
    pub fn new(file: PathBuf) -> Self {
        Reloader {
            file,
            changed: Arc::new(Mutex::new(Vec::new())),
            names: std::collections::BTreeMap::new(),
            rejected: Arc::new(Mutex::new(None)),
            watched_files: Arc::new(Mutex::new(BTreeSet::new())),
            watched_dirs: BTreeSet::new(),
            debouncer: None,
        }
    }

    /// The last rejected reload's diagnostic, rendered in full (snippet and help, no
    /// colours), until a reload succeeds; shared so an inspector can show it.
    pub fn rejected(&self) -> Arc<Mutex<Option<String>>> {
        self.rejected.clone()
    }

    /// The tree file.
    pub fn file(&self) -> &Path {
        &self.file
    }

    /// Starts watching the directories of the files `current` was read from; each settled
    /// change to one of those files sends [`Control::FilesChanged`] on `controls`.
    pub fn watch(
        &mut self,
        controls: Sender<Control>,
        current: &TreeSet,
    ) -> Result<(), ReloadError> {
        let files = self.watched_files.clone();
        let changed = self.changed.clone();
        let handler = move |result: DebounceEventResult| {
            let Ok(events) = result else { return };
            let hits: Vec<PathBuf> = match files.lock() {
                Ok(watched) => events
                    .iter()
                    .flat_map(|e| e.paths.iter())
                    .filter_map(|p| {
                        if watched.contains(p) {
                            Some(p.clone())
                        } else {
                            let a = absolute(p);
                            watched.contains(&a).then_some(a)
                        }
                    })
                    .collect(),
                Err(_) => Vec::new(),
            };
            if !hits.is_empty() {
                if let Ok(mut c) = changed.lock() {
                    for h in hits {
                        if !c.contains(&h) {
                            c.push(h);
                        }
                    }
                }
                let _ = controls.send(Control::FilesChanged);
            }
        };
        let debouncer =
            new_debouncer(DEBOUNCE, None, handler).map_err(|source| ReloadError::Watch {
                dir: self.file.display().to_string(),
                source,
            })?;
        self.debouncer = Some(debouncer);
        self.remember_names(&current.sources);
        let mut files = source_files(current);
        files.insert(absolute(&self.file));
        self.set_watched(files)
    }

    /// Watches the directories of `files` (and stops watching directories no longer needed).
    fn set_watched(&mut self, files: BTreeSet<PathBuf>) -> Result<(), ReloadError> {
        let dirs: BTreeSet<PathBuf> = files
            .iter()
            .filter_map(|f| f.parent().map(Path::to_path_buf))
            .collect();
        if let Ok(mut w) = self.watched_files.lock() {
            *w = files;
        }
        let Some(debouncer) = &mut self.debouncer else {
            return Ok(());
        };
        for old in self.watched_dirs.difference(&dirs) {
            let _ = debouncer.unwatch(old);
        }
        for new in dirs.difference(&self.watched_dirs) {
            debouncer
                .watch(new, RecursiveMode::NonRecursive)
                .map_err(|source| ReloadError::Watch {
                    dir: new.display().to_string(),
                    source,
                })?;
        }
        self.watched_dirs = dirs;
        Ok(())
    }

    fn remember_names(&mut self, sources: &SourceMap) {
        for (_, f) in sources.files().filter(|(_, f)| f.dir.is_some()) {
            self.names
                .insert(absolute(Path::new(&f.name)), f.name.clone());
        }
    }

    /// The name for the `reload` event: the watched files that changed since the last
    /// re-load, as the definition names them (an include, not always the main file), or the
    /// tree file when nothing changed on disk (a reload asked for by hand).
    pub fn changed_name(&self) -> String {
        let changed: Vec<PathBuf> = self
            .changed
            .lock()
            .map(|mut c| std::mem::take(&mut *c))
            .unwrap_or_default();
        if changed.is_empty() {
            return self.file.display().to_string();
        }
        let names: Vec<String> = changed
            .iter()
            .map(|p| {
                self.names
                    .get(p)
                    .cloned()
                    .unwrap_or_else(|| p.display().to_string())
            })
            .collect();
        names.join(", ")
    }

    /// Re-loads the file into `tree`: on success the new definition is swapped in at the next
    /// tick; on error the old tree keeps running and a `reload` event with `ok:false` carries
    /// the diagnostic. Either event names the file that changed (see
    /// [`Reloader::changed_name`]).
    pub fn reload(&mut self, tree: &mut Tree) -> ReloadOutcome {
        let name = self.changed_name();
        let result = bt_engine::format::load_file(&self.file).and_then(|set| {
            let files = source_files(&set);
            let sources = set.sources.clone();
            tree.replace_from(set, &name).map(|()| (files, sources))
        });
        match result {
            Ok((mut files, sources)) => {
                self.remember_names(&sources);
                files.insert(absolute(&self.file));
                if let Err(e) = self.set_watched(files) {
                    tree.log(bt_engine::event::LogLevel::Warn, &e.to_string());
                }
                if let Ok(mut r) = self.rejected.lock() {
                    *r = None;
                }
                ReloadOutcome::Accepted
            }
            Err(d) => {
                // Also watch what the broken version reads (a new include being written),
                // so saving the fix is noticed.
                let mut files = self
                    .watched_files
                    .lock()
                    .map(|w| w.clone())
                    .unwrap_or_default();
                files.extend(files_of(&d.sources));
                self.remember_names(&d.sources);
                if let Err(e) = self.set_watched(files) {
                    tree.log(bt_engine::event::LogLevel::Warn, &e.to_string());
                }
                if let Ok(mut r) = self.rejected.lock() {
                    *r = Some(render_plain(&d, 76));
                }
                let text = d.to_plain();
                let text = text.trim_end();
                tree.report_reload_failure(&name, text);
                ReloadOutcome::Rejected(text.to_string())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use std::sync::mpsc::channel;

    use super::*;

    #[test]
    fn saving_an_include_in_another_directory_is_noticed() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("sub")).unwrap();
        let main = dir.path().join("main.xml");
        let inc = dir.path().join("sub/inc.xml");
        let inc_text = r#"<root BTCPP_format="4"><BehaviorTree ID="Inc"><AlwaysSuccess/></BehaviorTree></root>"#;
        std::fs::write(&inc, inc_text).unwrap();
        std::fs::write(
            &main,
            r#"<root BTCPP_format="4" main_tree_to_execute="Main"><include path="sub/inc.xml"/>
<BehaviorTree ID="Main"><SubTree ID="Inc"/></BehaviorTree></root>"#,
        )
        .unwrap();
        let set = bt_engine::format::load_file(&main).unwrap();
        assert_eq!(source_files(&set).len(), 2);
        let (tx, rx) = channel();
        let mut reloader = Reloader::new(main.clone());
        reloader.watch(tx, &set).unwrap();
        assert_eq!(reloader.watched_dirs.len(), 2);
        // Saving the include (in a subdirectory of its own) is noticed.
        std::fs::write(dir.path().join("sub/notes.txt"), "x").unwrap();
        std::fs::write(&inc, inc_text.replace("AlwaysSuccess", "AlwaysFailure")).unwrap();
        let got = rx.recv_timeout(Duration::from_secs(20)).unwrap();
        assert_eq!(got, Control::FilesChanged);
        // The reload names the include that changed, not the main file.
        let registry = std::sync::Arc::new(bt_engine::Registry::with_builtins());
        let mut tree = bt_engine::Tree::builder(registry).build(set).unwrap();
        let log = bt_engine::event::EventLog::default();
        tree.add_sink(Box::new(log.clone()));
        tree.tick(bt_engine::TickMode::Once).unwrap();
        assert_eq!(reloader.reload(&mut tree), ReloadOutcome::Accepted);
        tree.tick(bt_engine::TickMode::Once).unwrap();
        let events = log.snapshot();
        let reload = events.iter().find(|e| e["event"] == "reload").unwrap();
        let file = reload["file"].as_str().unwrap();
        assert!(file.ends_with("sub/inc.xml"), "{file}");
        assert!(events.iter().any(|e| e["event"] == "reload_nodes"));
        // Asked for by hand (nothing changed since): the main file.
        assert!(reloader.changed_name().ends_with("main.xml"));
    }
}

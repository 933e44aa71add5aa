//! `hoi-bt monitor [HOST:]PORT`: the terminal inspector over a remote tree, read with the
//! Groot2 monitor protocol from any `Groot2Publisher` — `hoi-bt run --groot PORT`, or a
//! BehaviorTree.CPP 4 process (a Nav2 robot, say). It fetches the tree (`T`), polls the
//! statuses (`S`) and, once a second, the blackboards of every SubTree instance (`B`); status
//! changes between two polls become the events view. A tree with a new UUID (a reload, a new
//! process) is fetched again; a publisher that goes away is retried every poll until it comes
//! back, the last view kept meanwhile. `--dump-after N` prints the views after N polls as text
//! (no terminal needed).
//!
//! Read-only: breakpoints and forced results are not sent from here (the protocol has them;
//! `hoi-bt run`'s own inspector sets breakpoints on a local tree).

use std::io::IsTerminal;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use bt_engine::event::{EntrySnapshot, LogLevel};
use hoi_groot2::{Groot2Client, RemoteTree};
use ratatui::crossterm::event::{self, Event as TermEvent, KeyCode, KeyEventKind, KeyModifiers};

use crate::inspector::state::{EventKind, EventLine, Feed, InspectorState, RemoteView};

/// Arguments of `hoi-bt monitor`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The publisher, `[HOST:]PORT` (its REQ/REP port; default host 127.0.0.1). BehaviorTree.CPP's
    /// and Nav2's default is 1667.
    #[arg(default_value = "1667")]
    pub address: String,
    /// STATUS polls per second.
    #[arg(long, default_value_t = 20.0)]
    pub poll_hz: f64,
    /// How long one request may wait for its reply, in milliseconds.
    #[arg(long, default_value_t = 1000)]
    pub timeout_ms: u64,
    /// Print the views as text after this many STATUS polls of a fetched tree, then exit
    /// (exit 1 when no tree could be read within `--wait`); needs no terminal.
    #[arg(long, value_name = "N")]
    pub dump_after: Option<u64>,
    /// With `--dump-after`: give up after this many seconds without a tree.
    #[arg(long, value_name = "SECONDS", default_value_t = 10.0)]
    pub wait: f64,
    /// The size `--dump-after` draws at, `COLSxROWS`.
    #[arg(long, default_value = "160x48", value_parser = super::replay::parse_size)]
    pub size: (u16, u16),
}

/// What the monitor knows of the remote tree, and the client that asks for it.
struct Monitor {
    client: Groot2Client,
    tree: Option<([u8; 16], RemoteTree)>,
    feed: Feed,
    entries: Vec<EntrySnapshot>,
    started: Instant,
    last_blackboard: Option<Instant>,
    connected: bool,
    error: Option<String>,
    /// Tree fetches so far (the first is a connect, later ones a new UUID or a reconnect).
    fetches: u64,
}

/// How often the blackboards are asked for (they change slower than statuses, and a
/// BLACKBOARD reply is bigger).
const BLACKBOARD_EVERY: Duration = Duration::from_secs(1);

fn uuid_text(u: &[u8; 16]) -> String {
    u.iter().take(4).map(|b| format!("{b:02x}")).collect()
}

impl Monitor {
    fn new(client: Groot2Client) -> Self {
        Monitor {
            client,
            tree: None,
            feed: Feed::default(),
            entries: Vec::new(),
            started: Instant::now(),
            last_blackboard: None,
            connected: false,
            error: None,
            fetches: 0,
        }
    }

    fn polls(&self) -> u64 {
        self.tree.as_ref().map_or(0, |(_, t)| t.polls)
    }

    fn log(&mut self, level: LogLevel, text: String) {
        let tick = self.polls();
        self.feed.version += 1;
        self.feed.push(EventLine {
            tick,
            kind: EventKind::Log(level),
            text,
        });
    }

    fn lost(&mut self, e: impl std::fmt::Display) {
        let text = e.to_string();
        if self.connected {
            self.log(
                LogLevel::Warn,
                format!("lost the publisher: {text}; retrying"),
            );
        }
        self.connected = false;
        self.error = Some(text);
    }

    /// One round: the tree when there is none, else a STATUS poll (and the blackboards when
    /// due). Errors are kept for the header, never fatal.
    fn poll(&mut self) {
        let Some((uuid, _)) = &self.tree else {
            self.fetch();
            return;
        };
        let uuid = *uuid;
        let reply = match self.client.statuses() {
            Ok(r) => r,
            Err(e) => return self.lost(e),
        };
        if !self.connected {
            self.log(LogLevel::Info, "the publisher answers again".to_string());
        }
        self.connected = true;
        self.error = None;
        if reply.uuid != uuid {
            self.log(
                LogLevel::Info,
                format!(
                    "the tree changed (UUID {} → {}): fetching it again",
                    uuid_text(&uuid),
                    uuid_text(&reply.uuid)
                ),
            );
            self.tree = None;
            self.fetch();
            return;
        }
        let Some((_, tree)) = &mut self.tree else {
            return;
        };
        let changes = tree.apply_statuses(&reply.payload);
        let tick = tree.polls;
        let lines: Vec<EventLine> = changes
            .iter()
            .map(|c| EventLine {
                tick,
                kind: EventKind::Status(c.status),
                text: format!(
                    "{} {} → {}",
                    tree.nodes
                        .get(c.index as usize)
                        .map_or("?", |n| n.name.as_str()),
                    c.prev,
                    c.status
                ),
            })
            .collect();
        if !lines.is_empty() {
            self.feed.version += 1;
        }
        for l in lines {
            self.feed.push(l);
        }
        let due = self
            .last_blackboard
            .is_none_or(|t| t.elapsed() >= BLACKBOARD_EVERY);
        if due {
            self.last_blackboard = Some(Instant::now());
            self.blackboards();
        }
    }

    fn fetch(&mut self) {
        let reply = match self.client.tree() {
            Ok(r) => r,
            Err(e) => return self.lost(e),
        };
        self.connected = true;
        self.error = None;
        match RemoteTree::parse(&reply.payload) {
            Ok(tree) => {
                self.fetches += 1;
                self.log(
                    LogLevel::Info,
                    format!(
                        "{} {}: tree `{}`, {} nodes (UUID {})",
                        if self.fetches == 1 {
                            "connected to"
                        } else {
                            "fetched again from"
                        },
                        self.client.endpoint(),
                        tree.main_tree,
                        tree.nodes.len(),
                        uuid_text(&reply.uuid)
                    ),
                );
                if !tree.unmodelled.is_empty() {
                    self.log(
                        LogLevel::Warn,
                        format!(
                            "node types without a model in the tree XML (kinds inferred): {}",
                            tree.unmodelled.join(", ")
                        ),
                    );
                }
                if tree.without_uid > 0 {
                    self.log(
                        LogLevel::Warn,
                        format!(
                            "{} nodes have no `_uid`: they show no status",
                            tree.without_uid
                        ),
                    );
                }
                self.entries.clear();
                self.last_blackboard = None;
                self.tree = Some((reply.uuid, tree));
            }
            Err(e) => {
                // Not a tree this inspector can read: say so, and try again later.
                self.error = Some(e.to_string());
                self.log(LogLevel::Error, e.to_string());
            }
        }
    }

    fn blackboards(&mut self) {
        let Some((_, tree)) = &self.tree else {
            return;
        };
        let names = tree.blackboards.clone();
        match self.client.blackboards(&names) {
            Ok(r) => {
                if let Some((_, tree)) = &self.tree {
                    self.entries = tree.entries(&r.payload);
                }
            }
            // A publisher without blackboard support (or refusing a name) keeps the tree view.
            Err(hoi_groot2::Groot2Error::Refused(text)) => {
                self.error = Some(format!("blackboard: {text}"));
            }
            Err(e) => self.lost(e),
        }
    }

    /// Copies what the monitor knows into the inspector's state.
    fn show(&self, ui: &mut InspectorState) {
        if let Some((_, tree)) = &self.tree {
            ui.set_snapshot(tree.snapshot(self.started.elapsed(), self.entries.clone()));
        }
        ui.set_feed(&self.feed);
        ui.remote = Some(RemoteView {
            endpoint: self.client.endpoint().to_string(),
            connected: self.connected,
            error: self.error.clone(),
        });
    }
}

/// Watches the publisher until `q` (or prints it, with `--dump-after`).
pub fn run(args: Args) -> miette::Result<ExitCode> {
    if !(args.poll_hz.is_finite() && args.poll_hz > 0.0 && args.poll_hz <= 1000.0) {
        return Err(miette::miette!(
            help = "e.g. --poll-hz 20",
            "--poll-hz must be a number of polls per second in (0, 1000], not {}",
            args.poll_hz
        ));
    }
    if !(args.wait.is_finite() && args.wait >= 0.0) {
        return Err(miette::miette!(
            "--wait must be a non-negative number of seconds"
        ));
    }
    let client = Groot2Client::new(&args.address, Duration::from_millis(args.timeout_ms.max(1)))
        .map_err(|e| miette::miette!(help = "write PORT or HOST:PORT, e.g. 1667", "{e}"))?;
    let period = Duration::from_secs_f64(1.0 / args.poll_hz);
    let mut monitor = Monitor::new(client);
    let name = format!("monitor {}", monitor.client.endpoint());
    let mut ui = InspectorState::new(name, crate::inspector::color_wanted());
    // A remote tree reports no tick counts.
    ui.tick_counts = false;
    if let Some(n) = args.dump_after {
        ui.color = false;
        let deadline = Instant::now() + Duration::from_secs_f64(args.wait);
        let mut polled = 0;
        loop {
            let had_tree = monitor.tree.is_some();
            monitor.poll();
            if had_tree && monitor.tree.is_some() && monitor.connected {
                polled += 1;
            }
            if polled >= n {
                break;
            }
            if monitor.tree.is_none() && Instant::now() >= deadline {
                eprintln!(
                    "hoi-bt: no tree from {} within {} s: {}",
                    monitor.client.endpoint(),
                    args.wait,
                    monitor.error.as_deref().unwrap_or("no answer")
                );
                return Ok(ExitCode::from(1));
            }
            std::thread::sleep(period);
        }
        // The blackboards as of the last poll.
        monitor.blackboards();
        monitor.show(&mut ui);
        let (cols, rows) = args.size;
        print!("{}", crate::inspector::view::render_text(&ui, cols, rows));
        return Ok(ExitCode::SUCCESS);
    }
    if !std::io::stdout().is_terminal() {
        return Err(miette::miette!(
            help = "use --dump-after N to print the views as text",
            "hoi-bt monitor needs a terminal"
        ));
    }
    let mut terminal = ratatui::try_init().map_err(|e| miette::miette!("{e}"))?;
    let result = (|| -> std::io::Result<()> {
        let mut next = Instant::now();
        loop {
            if Instant::now() >= next {
                monitor.poll();
                next = Instant::now() + period;
            }
            monitor.show(&mut ui);
            terminal.draw(|frame| crate::inspector::view::draw(frame, &ui))?;
            let wait = next
                .saturating_duration_since(Instant::now())
                .min(crate::inspector::FRAME);
            if event::poll(wait)?
                && let TermEvent::Key(key) = event::read()?
                && key.kind == KeyEventKind::Press
            {
                let ctrl_c =
                    key.modifiers.contains(KeyModifiers::CONTROL) && key.code == KeyCode::Char('c');
                if ctrl_c || key.code == KeyCode::Char('q') {
                    return Ok(());
                }
                match key.code {
                    KeyCode::Char('r') => {
                        monitor.tree = None;
                        monitor.log(LogLevel::Info, "fetching the tree again (r)".to_string());
                    }
                    KeyCode::Char('?') => ui.show_help = !ui.show_help,
                    code => {
                        if !ui.search_key(code) {
                            ui.view_key(code);
                        }
                    }
                }
            }
        }
    })();
    ratatui::restore();
    result.map_err(|e| miette::miette!("the terminal failed: {e}"))?;
    Ok(ExitCode::SUCCESS)
}

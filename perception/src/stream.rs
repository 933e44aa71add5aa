//! `stream`: newline-delimited JSON (schema: `docs/perception-stream.md`) from a TCP socket,
//! a Unix socket or stdin.
//!
//! A background thread connects (and reconnects after a disconnect), reads lines, parses
//! them and sends the results over a channel; [`Perception::step`] only drains the channel,
//! so ticks never block on I/O. Malformed lines are counted and reported in
//! [`SourceStats`], never fatal. Each prediction is stamped with the local (simulated) time
//! of the step that received it; a disconnected source is at least [`Health::Stale`] and
//! turns [`Health::Lost`] once its last message is older than `lost_after`.

use std::fmt;
use std::io::{BufRead, BufReader, ErrorKind, Read};
use std::net::{TcpStream, ToSocketAddrs};
use std::path::PathBuf;
use std::str::FromStr;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, Sender};
use std::thread::JoinHandle;
use std::time::Duration;

use crate::health::{Health, HealthThresholds};
use crate::prediction::{LatestTable, PerceptionFrame};
use crate::wire::StreamMessage;
use crate::{Perception, SourceStats};

/// Where a stream comes from: `tcp:HOST:PORT` (or just `HOST:PORT`), `unix:PATH`, or
/// `stdin` / `-`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum StreamAddr {
    /// Connect to a TCP server (`host:port`).
    Tcp(String),
    /// Connect to a Unix socket.
    Unix(PathBuf),
    /// Read the process's standard input (no reconnect after its end).
    Stdin,
}

/// A stream address that does not parse.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{0}` is not a stream address (expected tcp:HOST:PORT, HOST:PORT, unix:PATH or stdin)")]
pub struct StreamAddrError(pub String);

impl FromStr for StreamAddr {
    type Err = StreamAddrError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim();
        let bad = || StreamAddrError(s.to_string());
        if t == "stdin" || t == "-" {
            return Ok(StreamAddr::Stdin);
        }
        if let Some(p) = t.strip_prefix("unix:") {
            return if p.is_empty() {
                Err(bad())
            } else {
                Ok(StreamAddr::Unix(PathBuf::from(p)))
            };
        }
        let hp = t.strip_prefix("tcp:").unwrap_or(t);
        match hp.rsplit_once(':') {
            Some((h, p)) if !h.is_empty() && p.parse::<u16>().is_ok() => {
                Ok(StreamAddr::Tcp(hp.to_string()))
            }
            _ => Err(bad()),
        }
    }
}

impl fmt::Display for StreamAddr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StreamAddr::Tcp(a) => write!(f, "tcp:{a}"),
            StreamAddr::Unix(p) => write!(f, "unix:{}", p.display()),
            StreamAddr::Stdin => f.write_str("stdin"),
        }
    }
}

/// Settings of a stream source.
#[derive(Debug, Clone, PartialEq)]
pub struct StreamConfig {
    /// When the source turns stale and lost.
    pub health: HealthThresholds,
    /// Wall-clock pause between connection attempts (default 0.5 s).
    pub reconnect_interval: Duration,
    /// Longer lines are malformed and skipped (default 1 MiB).
    pub max_line_bytes: usize,
}

impl Default for StreamConfig {
    fn default() -> Self {
        StreamConfig {
            health: HealthThresholds::default(),
            reconnect_interval: Duration::from_millis(500),
            max_line_bytes: 1 << 20,
        }
    }
}

/// What the reader thread reports.
enum ReaderEvent {
    Connected,
    Disconnected(String),
    ConnectFailed(String),
    Message(StreamMessage),
    Malformed { line: u64, error: String },
}

/// How long a blocking socket read waits before checking the stop flag.
const POLL: Duration = Duration::from_millis(50);

/// A [`Perception`] source reading newline-delimited JSON on a background thread.
pub struct StreamSource {
    name: String,
    config: StreamConfig,
    rx: Receiver<ReaderEvent>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
    join_on_drop: bool,
    table: LatestTable,
    last_update: Option<Duration>,
    connected: bool,
    stats: SourceStats,
}

impl fmt::Debug for StreamSource {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("StreamSource")
            .field("name", &self.name)
            .field("connected", &self.connected)
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

impl StreamSource {
    /// A source reading `addr`. Never fails: connecting happens on the background thread,
    /// which retries every `reconnect_interval` and reports failures in [`SourceStats`].
    pub fn connect(addr: StreamAddr, config: StreamConfig) -> Self {
        let name = format!("stream:{addr}");
        let (tx, rx) = mpsc::channel();
        let stop = Arc::new(AtomicBool::new(false));
        let join_on_drop = !matches!(addr, StreamAddr::Stdin);
        let thread = {
            let stop = stop.clone();
            let config = config.clone();
            std::thread::Builder::new()
                .name(name.clone())
                .spawn(move || run_reader(addr, &config, &stop, &tx))
                .ok()
        };
        let mut s = Self::with_parts(name, config, rx, stop, thread, join_on_drop);
        if s.thread.is_none() {
            s.stats.problem("could not start the reader thread".into());
        }
        s
    }

    /// A source reading one reader to its end (no reconnect); for tests and pipes. The
    /// thread is detached on drop, as a blocking read cannot be interrupted.
    pub fn from_reader<R: Read + Send + 'static>(
        name: impl Into<String>,
        reader: R,
        config: StreamConfig,
    ) -> Self {
        let name = name.into();
        let (tx, rx) = mpsc::channel();
        let stop = Arc::new(AtomicBool::new(false));
        let thread = {
            let stop = stop.clone();
            let max = config.max_line_bytes;
            std::thread::Builder::new()
                .name(name.clone())
                .spawn(move || {
                    let _ = tx.send(ReaderEvent::Connected);
                    let why = read_lines(reader, max, &stop, &tx);
                    let _ = tx.send(ReaderEvent::Disconnected(why));
                })
                .ok()
        };
        Self::with_parts(name, config, rx, stop, thread, false)
    }

    fn with_parts(
        name: String,
        config: StreamConfig,
        rx: Receiver<ReaderEvent>,
        stop: Arc<AtomicBool>,
        thread: Option<JoinHandle<()>>,
        join_on_drop: bool,
    ) -> Self {
        StreamSource {
            name,
            config,
            rx,
            stop,
            thread,
            join_on_drop,
            table: LatestTable::default(),
            last_update: None,
            connected: false,
            stats: SourceStats::default(),
        }
    }

    /// Whether the source is connected as of the last step.
    pub fn is_connected(&self) -> bool {
        self.connected
    }

    fn apply(&mut self, ev: ReaderEvent, now: Duration) {
        match ev {
            ReaderEvent::Connected => {
                self.connected = true;
                self.stats.connects += 1;
            }
            ReaderEvent::Disconnected(why) => {
                self.connected = false;
                self.stats.disconnects += 1;
                self.stats.problem(format!("disconnected: {why}"));
            }
            ReaderEvent::ConnectFailed(why) => {
                self.stats.problem(format!("cannot connect: {why}"));
            }
            ReaderEvent::Malformed { line, error } => {
                self.stats.malformed += 1;
                self.stats.problem(format!("line {line}: {error}"));
            }
            ReaderEvent::Message(m) => {
                self.stats.messages += 1;
                self.stats.predictions += m.predictions.len() as u64;
                for mut p in m.predictions {
                    p.time = now;
                    self.table.put_prediction(p);
                }
                for mut o in m.objects {
                    o.time = now;
                    self.table.put_object(o);
                }
                self.last_update = Some(now);
            }
        }
    }
}

impl Perception for StreamSource {
    fn name(&self) -> String {
        self.name.clone()
    }

    fn step(&mut self, now: Duration) -> PerceptionFrame {
        while let Ok(ev) = self.rx.try_recv() {
            self.apply(ev, now);
        }
        if let Some(cutoff) = now.checked_sub(self.config.health.lost_after) {
            self.table.prune_before(cutoff);
        }
        self.table.frame(now)
    }

    fn health(&self, now: Duration) -> Health {
        let h = self.config.health.classify(self.last_update, now);
        if self.connected {
            h
        } else {
            h.max(Health::Stale)
        }
    }

    fn stats(&self) -> SourceStats {
        self.stats.clone()
    }
}

impl Drop for StreamSource {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            if self.join_on_drop {
                let _ = t.join();
            }
        }
    }
}

/// Sleeps `total` in slices, returning early when asked to stop.
fn sleep_unless_stopped(total: Duration, stop: &AtomicBool) {
    let mut left = total;
    while !left.is_zero() && !stop.load(Ordering::SeqCst) {
        let d = left.min(POLL);
        std::thread::sleep(d);
        left = left.saturating_sub(d);
    }
}

/// How long one TCP connection attempt may take (so dropping the source stays quick).
const CONNECT_TIMEOUT: Duration = Duration::from_secs(1);

fn connect_tcp(addr: &str) -> std::io::Result<TcpStream> {
    let mut last = std::io::Error::new(
        ErrorKind::NotFound,
        format!("`{addr}` resolves to no address"),
    );
    for a in addr.to_socket_addrs()? {
        match TcpStream::connect_timeout(&a, CONNECT_TIMEOUT) {
            Ok(s) => return Ok(s),
            Err(e) => last = e,
        }
    }
    Err(last)
}

fn open(addr: &StreamAddr) -> std::io::Result<Box<dyn Read + Send>> {
    match addr {
        StreamAddr::Tcp(a) => {
            let s = connect_tcp(a)?;
            s.set_read_timeout(Some(POLL))?;
            Ok(Box::new(s))
        }
        #[cfg(unix)]
        StreamAddr::Unix(p) => {
            let s = std::os::unix::net::UnixStream::connect(p)?;
            s.set_read_timeout(Some(POLL))?;
            Ok(Box::new(s))
        }
        #[cfg(not(unix))]
        StreamAddr::Unix(_) => Err(std::io::Error::new(
            ErrorKind::Unsupported,
            "Unix sockets are not available on this platform",
        )),
        StreamAddr::Stdin => Ok(Box::new(std::io::stdin())),
    }
}

fn run_reader(
    addr: StreamAddr,
    config: &StreamConfig,
    stop: &AtomicBool,
    tx: &Sender<ReaderEvent>,
) {
    let mut last_failure: Option<String> = None;
    while !stop.load(Ordering::SeqCst) {
        match open(&addr) {
            Ok(reader) => {
                last_failure = None;
                if tx.send(ReaderEvent::Connected).is_err() {
                    return;
                }
                let why = read_lines(reader, config.max_line_bytes, stop, tx);
                if tx.send(ReaderEvent::Disconnected(why)).is_err() {
                    return;
                }
            }
            Err(e) => {
                let why = e.to_string();
                // Report a failure once, not at every retry.
                if last_failure.as_deref() != Some(why.as_str()) {
                    if tx.send(ReaderEvent::ConnectFailed(why.clone())).is_err() {
                        return;
                    }
                    last_failure = Some(why);
                }
            }
        }
        if addr == StreamAddr::Stdin {
            return;
        }
        sleep_unless_stopped(config.reconnect_interval, stop);
    }
}

/// Reads lines until the end of the stream, an error or a stop request; returns why it
/// ended. Blank lines are ignored.
fn read_lines(
    reader: impl Read,
    max: usize,
    stop: &AtomicBool,
    tx: &Sender<ReaderEvent>,
) -> String {
    let mut r = BufReader::new(reader);
    let mut line: Vec<u8> = Vec::new();
    let mut overlong = false;
    let mut line_no: u64 = 0;
    loop {
        if stop.load(Ordering::SeqCst) {
            return "stopped".into();
        }
        let buf = match r.fill_buf() {
            Ok(b) => b,
            Err(e)
                if matches!(
                    e.kind(),
                    ErrorKind::WouldBlock | ErrorKind::TimedOut | ErrorKind::Interrupted
                ) =>
            {
                continue;
            }
            Err(e) => return e.to_string(),
        };
        if buf.is_empty() {
            if !line.is_empty() || overlong {
                line_no += 1;
                if !emit(&line, overlong, max, line_no, tx) {
                    return "receiver gone".into();
                }
            }
            return "end of stream".into();
        }
        let (chunk, done) = match buf.iter().position(|&b| b == b'\n') {
            Some(i) => (&buf[..i], Some(i + 1)),
            None => (buf, None),
        };
        if !overlong {
            if line.len() + chunk.len() > max {
                overlong = true;
                line.clear();
            } else {
                line.extend_from_slice(chunk);
            }
        }
        let used = done.unwrap_or(buf.len());
        r.consume(used);
        if done.is_some() {
            line_no += 1;
            if !emit(&line, overlong, max, line_no, tx) {
                return "receiver gone".into();
            }
            line.clear();
            overlong = false;
        }
    }
}

/// Parses one complete line and sends the result; `false` when the receiver is gone.
fn emit(line: &[u8], overlong: bool, max: usize, line_no: u64, tx: &Sender<ReaderEvent>) -> bool {
    let ev = if overlong {
        ReaderEvent::Malformed {
            line: line_no,
            error: format!("line longer than {max} bytes"),
        }
    } else {
        match std::str::from_utf8(line) {
            Err(_) => ReaderEvent::Malformed {
                line: line_no,
                error: "not UTF-8".into(),
            },
            Ok(text) if text.trim().is_empty() => return true,
            Ok(text) => match StreamMessage::parse_line(text.trim()) {
                Ok(m) => ReaderEvent::Message(m),
                Err(e) => ReaderEvent::Malformed {
                    line: line_no,
                    error: e.to_string(),
                },
            },
        }
    };
    tx.send(ev).is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn addresses_parse() {
        assert_eq!("stdin".parse(), Ok(StreamAddr::Stdin));
        assert_eq!("-".parse(), Ok(StreamAddr::Stdin));
        assert_eq!(
            "127.0.0.1:7000".parse(),
            Ok(StreamAddr::Tcp("127.0.0.1:7000".into()))
        );
        assert_eq!(
            "tcp:gpu-host:7000".parse(),
            Ok(StreamAddr::Tcp("gpu-host:7000".into()))
        );
        assert_eq!(
            "unix:/tmp/hoi.sock".parse(),
            Ok(StreamAddr::Unix("/tmp/hoi.sock".into()))
        );
        for bad in ["", "unix:", "host", "host:port", ":7000", "host:70000"] {
            assert!(bad.parse::<StreamAddr>().is_err(), "{bad}");
        }
    }
}

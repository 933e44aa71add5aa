//! Serves a tree of built-in nodes over the Groot2 protocol, ticking it forever at a wall-clock
//! pace, and exits after a given time: the end-to-end check for btview, pyzmq and Groot2 before
//! `hoi-bt run --groot` exists.
//!
//! ```text
//! cargo run -p hoi-groot2 --example serve -- trees/demo.xml --port 1667 --seconds 30 \
//!     [--host 0.0.0.0] [--hz 50] [--hooks] [--bb human_present=true] [--trace]
//! ```
//!
//! The tree restarts whenever it finishes (`--forever`). Hook changes and the tree's log events
//! are printed on stderr (with `--trace`, every event as a JSON line on stdout); on start it
//! prints `groot2: serving on HOST:PORT` once bound.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::{Duration, Instant};

use bt_engine::{Registry, SimClock, TickMode, TraceWriter, Tree, Value};
use hoi_groot2::{Groot2Server, ServerOptions};

struct Args {
    file: PathBuf,
    address: String,
    seconds: f64,
    hz: f64,
    hooks: bool,
    trace: bool,
    entries: Vec<(String, String)>,
}

const USAGE: &str = "usage: serve TREE.xml [--port PORT | --address HOST:PORT] [--host HOST] \
                     [--seconds N] [--hz HZ] [--hooks] [--trace] [--bb KEY=VALUE]...";

fn parse_args() -> Result<Args, String> {
    let mut it = std::env::args().skip(1);
    let mut file = None;
    let mut port = "1667".to_string();
    let mut host = None;
    let mut address = None;
    let mut args = Args {
        file: PathBuf::new(),
        address: String::new(),
        seconds: 10.0,
        hz: 50.0,
        hooks: false,
        trace: false,
        entries: Vec::new(),
    };
    while let Some(a) = it.next() {
        let mut value = |name: &str| it.next().ok_or_else(|| format!("{name} needs a value"));
        match a.as_str() {
            "--port" => port = value("--port")?,
            "--host" => host = Some(value("--host")?),
            "--address" => address = Some(value("--address")?),
            "--seconds" => {
                args.seconds = value("--seconds")?
                    .parse()
                    .map_err(|_| "--seconds: expected a number".to_string())?
            }
            "--hz" => {
                args.hz = value("--hz")?
                    .parse()
                    .map_err(|_| "--hz: expected a number".to_string())?
            }
            "--hooks" => args.hooks = true,
            "--trace" => args.trace = true,
            "--bb" => {
                let kv = value("--bb")?;
                let (k, v) = kv
                    .split_once('=')
                    .ok_or_else(|| format!("--bb {kv}: expected KEY=VALUE"))?;
                args.entries.push((k.to_string(), v.to_string()));
            }
            "-h" | "--help" => return Err(USAGE.to_string()),
            other if other.starts_with('-') => return Err(format!("unknown option {other}")),
            other => file = Some(PathBuf::from(other)),
        }
    }
    args.file = file.ok_or_else(|| "no tree file given".to_string())?;
    if args.hz.is_nan() || args.hz <= 0.0 {
        return Err("--hz must be positive".to_string());
    }
    args.address = match (address, host) {
        (Some(a), _) => a,
        (None, Some(h)) => format!("{h}:{port}"),
        (None, None) => port,
    };
    Ok(args)
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("serve: {e}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    let set = match bt_engine::format::load_file(&args.file) {
        Ok(s) => s,
        Err(d) => {
            eprintln!("{d}");
            return ExitCode::from(2);
        }
    };
    let clock = Arc::new(SimClock::new());
    let mut builder = Tree::builder(Arc::new(Registry::with_builtins())).clock(clock.clone());
    for (k, v) in &args.entries {
        builder = builder.entry(k, Value::from_cli(v));
    }
    let mut tree = match builder.build(set) {
        Ok(t) => t,
        Err(d) => {
            eprintln!("{d}");
            return ExitCode::from(2);
        }
    };
    if args.trace {
        tree.add_sink(Box::new(TraceWriter::new(std::io::stdout())));
    }
    let options = ServerOptions {
        allow_result_hooks: args.hooks,
        ..ServerOptions::default()
    };
    let mut server = match Groot2Server::start(&args.address, options) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("serve: {e}");
            return ExitCode::from(1);
        }
    };
    if let Err(e) = server.attach(&mut tree) {
        eprintln!("serve: {e}");
        return ExitCode::from(1);
    }
    eprintln!(
        "groot2: serving {} on {}:{} (PUB {}), result hooks {}",
        args.file.display(),
        server.host(),
        server.port(),
        server.port() + 1,
        if args.hooks { "allowed" } else { "refused" }
    );
    let period = Duration::from_secs_f64(1.0 / args.hz);
    let start = Instant::now();
    let end = Duration::from_secs_f64(args.seconds.max(0.0));
    let mut next = start;
    while start.elapsed() < end {
        if let Err(e) = tree.tick(TickMode::Once) {
            eprintln!("serve: tick {}: {e}", tree.tick_number());
            return ExitCode::from(1);
        }
        for line in server.publish(&mut tree) {
            eprintln!("{line}");
        }
        clock.advance(period);
        next += period;
        let now = Instant::now();
        if next > now {
            std::thread::sleep(next - now);
        } else {
            next = now;
        }
    }
    tree.halt();
    let _ = tree.finish_sinks();
    eprintln!("groot2: done after {} ticks", tree.tick_number());
    ExitCode::SUCCESS
}

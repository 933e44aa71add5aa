//! `hoi-bt bench inspector TREE [-- RUN_ARGS…]`: what the inspector costs the run, as wall
//! time per simulated second of `hoi-bt run TREE --speed max --seconds S RUN_ARGS…` with the
//! inspector drawing at its frame rate in a pseudo-terminal (tmux) against the same run
//! `--headless`. Each side is also run with `--seconds 0`, and that start-up time (process
//! start, registry, terminal set-up, and noticing the end on the screen) is subtracted, so the
//! figure is the cost per simulated second of ticking alone. Same tree, same arguments (pass the
//! seed there), runs alternated; the median of `--runs` is reported.
//!
//! Besides wall time, each side's CPU time (user + system, every thread of the `hoi-bt`
//! process, from Linux's `/proc`) is reported the same way: on a loaded machine the wall
//! clock measures the other processes too, CPU time only this run. `cpu_overhead_pct` is the
//! figure to quote there.
//!
//! Until the run loop steps the simulated world, measure on trees/demo.xml (`--forever -- --bb
//! human_present=true`): a tree of microsecond ticks, so the figure is the observation cost per
//! tick itself; on trees/pour.xml, with 1 kHz physics per simulated second, the same absolute
//! cost is a far smaller share.
//!
//! `--forever` wraps the tree's main tree in `KeepRunningUntilFailure(ForceSuccess(…))` so a
//! short tree (trees/demo.xml finishes in about thirty ticks) runs for the whole `--seconds`.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::{Duration, Instant};

/// Arguments of `hoi-bt bench inspector`.
#[derive(Debug, clap::Args)]
pub struct InspectorArgs {
    /// The tree file.
    pub file: PathBuf,
    /// Simulated seconds per run.
    #[arg(long, default_value_t = 2000.0)]
    pub seconds: f64,
    /// Runs per side (the median is reported).
    #[arg(long, default_value_t = 3)]
    pub runs: u32,
    /// Repeat the tree until `--seconds` (for trees that finish early, such as trees/demo.xml).
    #[arg(long)]
    pub forever: bool,
    /// The pseudo-terminal's size, `COLSxROWS`.
    #[arg(long, default_value = "120x40")]
    pub size: String,
    /// More arguments for `hoi-bt run` (after `--`), the same on both sides.
    #[arg(last = true)]
    pub run_args: Vec<String>,
}

/// The median (the mean of the middle two for an even count; NaN for none).
pub(crate) fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => (v[n / 2 - 1] + v[n / 2]) / 2.0,
    }
}

/// The wrapper tree for `--forever`.
fn forever_tree(file: &Path, dir: &Path) -> miette::Result<PathBuf> {
    let set = bt_engine::format::load_file(file)
        .map_err(|d| miette::miette!("{}", crate::diagnostics::render(&d)))?;
    let main = set
        .main_doc()
        .and_then(|d| d.main_tree.clone())
        .ok_or_else(|| miette::miette!("`{}` names no main_tree_to_execute", file.display()))?;
    let abs = file
        .canonicalize()
        .map_err(|e| miette::miette!("cannot resolve `{}`: {e}", file.display()))?;
    let text = format!(
        r#"<root BTCPP_format="4" main_tree_to_execute="BenchForever">
  <include path="{}"/>
  <BehaviorTree ID="BenchForever">
    <KeepRunningUntilFailure><ForceSuccess><SubTree ID="{main}" _autoremap="true"/></ForceSuccess></KeepRunningUntilFailure>
  </BehaviorTree>
</root>
"#,
        abs.display()
    );
    let out = dir.join("bench-forever.xml");
    std::fs::write(&out, text)
        .map_err(|e| miette::miette!("cannot write {}: {e}", out.display()))?;
    Ok(out)
}

struct Side<'a> {
    exe: &'a Path,
    tree: &'a Path,
    run_args: &'a [String],
    size: (u16, u16),
    socket: String,
    log: PathBuf,
}

impl Side<'_> {
    fn args(&self, seconds: f64, headless: bool) -> Vec<String> {
        let mut a = vec![
            "run".to_string(),
            self.tree.display().to_string(),
            "--speed".into(),
            "max".into(),
            "--seconds".into(),
            format!("{seconds}"),
        ];
        if headless {
            a.push("--headless".into());
        } else {
            a.push("--log".into());
            a.push(self.log.display().to_string());
        }
        a.extend(self.run_args.iter().cloned());
        a
    }

    /// Wall seconds of a headless run, its CPU seconds (when `/proc` tells) and its simulated
    /// seconds.
    fn headless(&self, seconds: f64) -> miette::Result<(f64, Option<f64>, f64)> {
        let cpu_before = children_cpu_s();
        let start = Instant::now();
        let out = Command::new(self.exe)
            .args(self.args(seconds, true))
            .output()
            .map_err(|e| miette::miette!("cannot start {}: {e}", self.exe.display()))?;
        let wall = start.elapsed().as_secs_f64();
        let cpu = children_cpu_s().zip(cpu_before).map(|(a, b)| a - b);
        let stdout = String::from_utf8_lossy(&out.stdout);
        if !out.status.success() && out.status.code() != Some(1) {
            return Err(miette::miette!(
                "the headless run failed: {}",
                String::from_utf8_lossy(&out.stderr)
            ));
        }
        // "… after N ticks (X s simulated[, then Y s settling after the halt])", the summary's
        // first line (the episode's follow): the simulated time is X + Y.
        let sim = stdout
            .lines()
            .find(|l| l.starts_with("hoi-bt: tree ") && l.contains(" s simulated"))
            .and_then(|l| l.rsplit_once(" ticks ("))
            .map(|(_, r)| {
                r.split_whitespace()
                    .filter_map(|w| w.parse::<f64>().ok())
                    .sum::<f64>()
            })
            .unwrap_or(f64::NAN);
        Ok((wall, cpu, sim))
    }

    fn tmux(&self, args: &[&str]) -> miette::Result<std::process::Output> {
        Command::new("tmux")
            .arg("-L")
            .arg(&self.socket)
            .args(args)
            .output()
            .map_err(|e| miette::miette!("tmux is needed for the pseudo-terminal: {e}"))
    }

    /// Wall seconds from starting the inspector until its header says the run ended, and the
    /// inspector's CPU seconds by then (when `/proc` tells).
    fn inspector(&self, seconds: f64) -> miette::Result<(f64, Option<f64>)> {
        // `exec`: the pane's process is the inspector itself, whose CPU time is read below.
        let mut cmd = vec!["exec".to_string(), self.exe.display().to_string()];
        cmd.extend(self.args(seconds, false));
        let quoted: Vec<String> = cmd
            .iter()
            .enumerate()
            .map(|(i, a)| {
                if i == 0 {
                    a.clone()
                } else {
                    format!("'{}'", a.replace('\'', r"'\''"))
                }
            })
            .collect();
        let (cols, rows) = (self.size.0.to_string(), self.size.1.to_string());
        let start = Instant::now();
        let out = self.tmux(&[
            "new-session",
            "-d",
            "-s",
            "bench",
            "-x",
            &cols,
            "-y",
            &rows,
            &quoted.join(" "),
        ])?;
        if !out.status.success() {
            return Err(miette::miette!(
                "tmux could not start the inspector: {}",
                String::from_utf8_lossy(&out.stderr)
            ));
        }
        let pid = self
            .tmux(&["list-panes", "-t", "bench", "-F", "#{pane_pid}"])
            .ok()
            .and_then(|o| {
                String::from_utf8_lossy(&o.stdout)
                    .trim()
                    .parse::<u32>()
                    .ok()
            });
        let limit = Duration::from_secs_f64(600.0 + seconds);
        let (wall, cpu) = loop {
            let screen = self.tmux(&["capture-pane", "-p", "-t", "bench"])?;
            let text = String::from_utf8_lossy(&screen.stdout);
            let head = text.lines().next().unwrap_or("");
            if head.contains("ENDED") || head.contains("FINISHED") {
                break (start.elapsed().as_secs_f64(), pid.and_then(process_cpu_s));
            }
            if !screen.status.success() {
                return Err(miette::miette!(
                    "the inspector exited before its run ended: {}",
                    String::from_utf8_lossy(&screen.stderr)
                ));
            }
            if start.elapsed() > limit {
                let _ = self.tmux(&["kill-server"]);
                return Err(miette::miette!(
                    "the inspector's run did not end; screen:\n{text}"
                ));
            }
            std::thread::sleep(Duration::from_millis(5));
        };
        let _ = self.tmux(&["send-keys", "-t", "bench", "q"]);
        let quit = Instant::now();
        while self
            .tmux(&["has-session", "-t", "bench"])
            .map(|o| o.status.success())
            .unwrap_or(false)
            && quit.elapsed() < Duration::from_secs(10)
        {
            std::thread::sleep(Duration::from_millis(10));
        }
        let _ = self.tmux(&["kill-server"]);
        Ok((wall, cpu))
    }
}

/// User + system CPU seconds in `/proc/…/stat`'s fields from `first` (1-based, as in proc(5))
/// and the next one; Linux's clock tick is 100 Hz for these fields.
fn stat_cpu_s(stat: &str, first: usize) -> Option<f64> {
    // The command name (field 2) is in parentheses and may hold spaces: count after it.
    let rest = &stat[stat.rfind(')')? + 1..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let at = first.checked_sub(3)?;
    let a: f64 = fields.get(at)?.parse().ok()?;
    let b: f64 = fields.get(at + 1)?.parse().ok()?;
    Some((a + b) / 100.0)
}

/// CPU seconds of process `pid` so far, every thread (utime + stime).
fn process_cpu_s(pid: u32) -> Option<f64> {
    stat_cpu_s(
        &std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?,
        14,
    )
}

/// CPU seconds of this process's waited-for children (cutime + cstime).
pub(crate) fn children_cpu_s() -> Option<f64> {
    stat_cpu_s(&std::fs::read_to_string("/proc/self/stat").ok()?, 16)
}

/// The median of the values present, when all are.
fn median_cpu(v: &[Option<f64>]) -> Option<f64> {
    v.iter().copied().collect::<Option<Vec<f64>>>().map(median)
}

/// Runs the benchmark; prints one JSON line.
pub fn run(args: InspectorArgs) -> miette::Result<ExitCode> {
    if !(args.seconds.is_finite() && args.seconds > 0.0) {
        return Err(miette::miette!("--seconds must be a positive number"));
    }
    if args.runs == 0 {
        return Err(miette::miette!("--runs must be at least 1"));
    }
    let size = super::replay::parse_size(&args.size).map_err(|e| miette::miette!("{e}"))?;
    let exe = std::env::current_exe().map_err(|e| miette::miette!("cannot find hoi-bt: {e}"))?;
    let dir = std::env::temp_dir().join(format!("hoi-bt-bench-inspector-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| miette::miette!("{}: {e}", dir.display()))?;
    let tree = if args.forever {
        forever_tree(&args.file, &dir)?
    } else {
        args.file.clone()
    };
    let side = Side {
        exe: &exe,
        tree: &tree,
        run_args: &args.run_args,
        size,
        socket: format!("hoi-bt-bench-{}", std::process::id()),
        log: dir.join("inspector.log"),
    };
    let mut headless = Vec::new();
    let mut inspector = Vec::new();
    let mut headless_0 = Vec::new();
    let mut inspector_0 = Vec::new();
    let mut cpu = [Vec::new(), Vec::new(), Vec::new(), Vec::new()];
    let mut sim = f64::NAN;
    for _ in 0..args.runs {
        let (w0, c0, _) = side.headless(0.0)?;
        headless_0.push(w0);
        cpu[0].push(c0);
        let (w, c, s) = side.headless(args.seconds)?;
        headless.push(w);
        cpu[1].push(c);
        sim = s;
        let (w0, c0) = side.inspector(0.0)?;
        inspector_0.push(w0);
        cpu[2].push(c0);
        let (w, c) = side.inspector(args.seconds)?;
        inspector.push(w);
        cpu[3].push(c);
    }
    let _ = std::fs::remove_dir_all(&dir);
    if !(sim.is_finite() && sim > 0.0) {
        return Err(miette::miette!(
            "the run simulated no time; is the tree finishing at once? (try --forever)"
        ));
    }
    let h = (median(headless.clone()) - median(headless_0.clone())).max(0.0) / sim;
    let i = (median(inspector.clone()) - median(inspector_0.clone())).max(0.0) / sim;
    let [h0_cpu, h_cpu, i0_cpu, i_cpu] = cpu.map(|v| median_cpu(&v));
    let per_sim =
        |run: Option<f64>, start: Option<f64>| run.zip(start).map(|(r, s)| (r - s).max(0.0) / sim);
    let h_cpu_rate = per_sim(h_cpu, h0_cpu);
    let i_cpu_rate = per_sim(i_cpu, i0_cpu);
    let cpu_overhead = h_cpu_rate
        .zip(i_cpu_rate)
        .filter(|(h, _)| *h > 0.0)
        .map(|(h, i)| (i / h - 1.0) * 100.0);
    let line = serde_json::json!({
        "tree": args.file.display().to_string(),
        "forever": args.forever,
        "run_args": args.run_args,
        "sim_seconds": sim,
        "runs": args.runs,
        "frame_ms": crate::inspector::FRAME.as_secs_f64() * 1000.0,
        "pty": format!("tmux {}x{}", size.0, size.1),
        "headless_wall_s": median(headless),
        "headless_startup_s": median(headless_0),
        "inspector_wall_s": median(inspector),
        "inspector_startup_s": median(inspector_0),
        "headless_ms_per_sim_s": h * 1000.0,
        "inspector_ms_per_sim_s": i * 1000.0,
        "overhead_pct": if h > 0.0 { (i / h - 1.0) * 100.0 } else { f64::NAN },
        "headless_cpu_s": h_cpu,
        "headless_startup_cpu_s": h0_cpu,
        "inspector_cpu_s": i_cpu,
        "inspector_startup_cpu_s": i0_cpu,
        "headless_cpu_ms_per_sim_s": h_cpu_rate.map(|x| x * 1000.0),
        "inspector_cpu_ms_per_sim_s": i_cpu_rate.map(|x| x * 1000.0),
        "cpu_overhead_pct": cpu_overhead,
    });
    println!("{line}");
    Ok(ExitCode::SUCCESS)
}

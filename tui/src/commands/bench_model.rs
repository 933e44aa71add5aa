//! `hoi-bt bench model`: speed of one HOI4ABOT forward pass (candle, CPU), one JSON line
//! `{"config","variant","frames","humans","threads","reps","results":[{"pairs","median_ms","min_ms","max_ms","cpu_ms_per_call"},…]}`
//! (`cpu_ms_per_call`: the process's CPU time over the timed calls / calls, `null` off Linux).
//!
//! Each call scores `pairs` human–object pairs (`humans` humans, the objects spread over them)
//! over `frames` frames of random frame-encoder features, from patch tokens and boxes to the
//! Hydra logits (the frame encoder itself is not timed). The weights are random (candle's CPU
//! generator cannot be seeded): speed does not depend on them. `--threads N` reruns the command with `RAYON_NUM_THREADS=N`, which
//! candle's matmul (gemm) and its other parallel kernels read. Progress goes to stderr.
//!
//! `--torch PYTHON` times the PyTorch reference as well (`scripts/bench_hoi4abot_torch.py
//! --last-token-only --serve` under that interpreter, same shapes and thread count): one candle
//! call, then one PyTorch call, `reps` times per pair count, so both see the same machine load;
//! it prints one JSON line per pair count, `{"pairs","threads","candle_ms","torch_ms","ratio",
//! "candle_cpu_ms","torch_cpu_ms"}` (wall medians; `ratio` = candle ÷ PyTorch, below 1 when
//! candle is faster; the CPU time per call, all threads, as each process counts it: on a
//! shared machine the share of a call's wall time that was its own work).

use std::io::{BufRead, BufReader, Write};
use std::path::PathBuf;
use std::process::{Child, ChildStdin, ChildStdout, Command, ExitCode, Stdio};
use std::time::Instant;

use candle_core::{DType, Device, Tensor};
use candle_nn::{VarBuilder, VarMap};
use hoi_perception::model::{Config, Model, Pair, PairBatch, Variant};
use miette::{IntoDiagnostic, miette};
use serde_json::json;

/// Arguments of `hoi-bt bench model`.
#[derive(Debug, clap::Args)]
pub struct ModelArgs {
    /// The preset: `paper` (58 M parameters), `small` (trained here) or `tiny`.
    #[arg(long, default_value = "paper")]
    pub config: String,
    /// The variant: `dual` (the paper's), `stacked` or `single`.
    #[arg(long, default_value = "dual")]
    pub variant: String,
    /// Pair counts to measure, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1,8,32,128")]
    pub pairs: Vec<usize>,
    /// Observed frames per window (T).
    #[arg(long, default_value_t = 6)]
    pub frames: usize,
    /// Humans the pairs are spread over (the Object Blender's human keys/values are computed
    /// once per human).
    #[arg(long, default_value_t = 1)]
    pub humans: usize,
    /// Worker threads (sets `RAYON_NUM_THREADS` for a rerun of this command). Default: the
    /// environment's `RAYON_NUM_THREADS`, else candle's default (physical cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Timed calls per pair count (after 2 warm-up calls); the median is reported.
    #[arg(long, default_value_t = 11)]
    pub reps: usize,
    /// Also time the PyTorch reference with this Python interpreter (which needs `torch` and
    /// `numpy`), interleaved with candle's calls; prints candle ÷ PyTorch per pair count.
    #[arg(long, value_name = "PYTHON")]
    pub torch: Option<PathBuf>,
    /// The PyTorch benchmark script `--torch` runs.
    #[arg(
        long,
        value_name = "PATH",
        default_value = "scripts/bench_hoi4abot_torch.py"
    )]
    pub torch_script: PathBuf,
    /// Time the model as built for training (no `Model::prepared_for_inference`: the weights
    /// only in their (out, in) layout), for comparison.
    #[arg(long)]
    pub unprepared: bool,
}

const THREADS_ENV: &str = "RAYON_NUM_THREADS";

/// Runs the benchmark and prints one JSON line.
pub fn run(args: ModelArgs) -> miette::Result<ExitCode> {
    let mut cfg = Config::by_name(&args.config)
        .ok_or_else(|| miette!("unknown --config {:?}: paper, small or tiny", args.config))?;
    cfg.variant = match args.variant.as_str() {
        "dual" => Variant::Dual,
        "stacked" => Variant::Stacked,
        "single" => Variant::Single,
        other => {
            return Err(miette!(
                "unknown --variant {other:?}: dual, stacked or single"
            ));
        }
    };
    if args.frames == 0 || args.humans == 0 || args.reps == 0 {
        return Err(miette!("--frames, --humans and --reps must be at least 1"));
    }
    if args.pairs.iter().any(|&p| p < args.humans) {
        return Err(miette!(
            "every --pairs count must be at least --humans ({})",
            args.humans
        ));
    }
    if let Some(threads) = args.threads {
        if threads == 0 {
            return Err(miette!("--threads must be at least 1"));
        }
        let current = std::env::var(THREADS_ENV).ok();
        if current.as_deref() != Some(threads.to_string().as_str()) {
            // Thread counts are read from the environment by candle and rayon at first use:
            // rerun this command with it set.
            let exe = std::env::current_exe().into_diagnostic()?;
            let status = std::process::Command::new(exe)
                .args(std::env::args_os().skip(1))
                .env(THREADS_ENV, threads.to_string())
                .status()
                .into_diagnostic()?;
            return Ok(if status.success() {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            });
        }
    }
    let threads = candle_core::utils::get_num_threads();
    let device = Device::Cpu;
    let varmap = VarMap::new();
    // Timed as the application runs it (`Predictor`): prepared for inference.
    let model = Model::new(&cfg, VarBuilder::from_varmap(&varmap, DType::F32, &device))
        .into_diagnostic()?;
    let model = if args.unprepared {
        model
    } else {
        model.prepared_for_inference().into_diagnostic()?
    };
    if let Some(python) = &args.torch {
        return run_against_torch(&args, python, &cfg, &model, threads, &device);
    }
    let mut results = Vec::new();
    for &pairs in &args.pairs {
        let batch =
            random_batch(&cfg, pairs, args.humans, args.frames, &device).into_diagnostic()?;
        for _ in 0..2 {
            model.forward(&batch).into_diagnostic()?;
        }
        let mut ms = Vec::with_capacity(args.reps);
        let cpu_before = process_cpu_seconds();
        for _ in 0..args.reps {
            ms.push(timed_call(&model, &batch)?);
        }
        let cpu_ms = match (cpu_before, process_cpu_seconds()) {
            (Some(a), Some(b)) => Some((b - a) * 1e3 / args.reps as f64),
            _ => None,
        };
        ms.sort_by(f64::total_cmp);
        let median = ms[ms.len() / 2];
        eprintln!("bench model: {} pairs: median {median:.2} ms", pairs);
        results.push(json!({
            "pairs": pairs,
            "median_ms": median,
            "min_ms": ms[0],
            "max_ms": ms[ms.len() - 1],
            "cpu_ms_per_call": cpu_ms,
        }));
    }
    let line = json!({
        "config": args.config,
        "variant": args.variant,
        "parameters": cfg.parameter_count(),
        "frames": args.frames,
        "humans": args.humans,
        "threads": threads,
        "reps": args.reps,
        "results": results,
    });
    println!("{line}");
    Ok(ExitCode::SUCCESS)
}

/// One forward call, timed (ms) up to reading its result.
fn timed_call(model: &Model, batch: &PairBatch) -> miette::Result<f64> {
    let start = Instant::now();
    let out = model.forward(batch).into_diagnostic()?;
    // Force the result (candle on CPU is eager; this keeps the read in the timing).
    let _ = out
        .logits
        .sum_all()
        .and_then(|s| s.to_scalar::<f32>())
        .into_diagnostic()?;
    Ok(start.elapsed().as_secs_f64() * 1e3)
}

fn median(mut ms: Vec<f64>) -> f64 {
    ms.sort_by(f64::total_cmp);
    ms[ms.len() / 2]
}

/// `--torch`: candle and the PyTorch reference call for call, one JSON line per pair count.
fn run_against_torch(
    args: &ModelArgs,
    python: &std::path::Path,
    cfg: &Config,
    model: &Model,
    threads: usize,
    device: &Device,
) -> miette::Result<ExitCode> {
    let mut torch = TorchBench::start(python, args, threads)?;
    for &pairs in &args.pairs {
        let batch = random_batch(cfg, pairs, args.humans, args.frames, device).into_diagnostic()?;
        for _ in 0..2 {
            model.forward(&batch).into_diagnostic()?;
        }
        let mut candle = Vec::with_capacity(args.reps);
        let mut pytorch = Vec::with_capacity(args.reps);
        let mut torch_cpu_ms = 0.0;
        // This process's CPU time only advances during candle's calls (PyTorch runs in its own).
        let cpu_before = process_cpu_seconds();
        for _ in 0..args.reps {
            candle.push(timed_call(model, &batch)?);
            let (ms, cpu_ms) = torch.time(pairs, 1)?;
            pytorch.extend(ms);
            torch_cpu_ms += cpu_ms;
        }
        let candle_cpu_ms = match (cpu_before, process_cpu_seconds()) {
            (Some(a), Some(b)) => Some((b - a) * 1e3 / args.reps as f64),
            _ => None,
        };
        let torch_cpu_ms = torch_cpu_ms / args.reps as f64;
        let (candle_ms, torch_ms) = (median(candle), median(pytorch));
        eprintln!(
            "bench model: {pairs} pairs: candle {candle_ms:.2} ms, {} {torch_ms:.2} ms",
            torch.implementation
        );
        let line = json!({
            "pairs": pairs,
            "threads": threads,
            "candle_ms": candle_ms,
            "torch_ms": torch_ms,
            "ratio": candle_ms / torch_ms,
            "candle_cpu_ms": candle_cpu_ms,
            "torch_cpu_ms": torch_cpu_ms,
        });
        println!("{line}");
    }
    torch.finish()?;
    Ok(ExitCode::SUCCESS)
}

/// The PyTorch benchmark script in its `--serve` mode: timing requests in, per-call ms out.
struct TorchBench {
    child: Child,
    stdin: Option<ChildStdin>,
    stdout: BufReader<ChildStdout>,
    /// What the script reports it runs, e.g. `pytorch 2.16.0`.
    implementation: String,
}

impl TorchBench {
    fn start(python: &std::path::Path, args: &ModelArgs, threads: usize) -> miette::Result<Self> {
        if !args.torch_script.is_file() {
            return Err(miette!(
                help = "run from the workspace root, or give the script with --torch-script",
                "{}: no such file (the PyTorch benchmark script)",
                args.torch_script.display()
            ));
        }
        let mut child = Command::new(python)
            .arg(&args.torch_script)
            .args(["--config", &args.config, "--variant", &args.variant])
            .args(["--frames", &args.frames.to_string()])
            .args(["--humans", &args.humans.to_string()])
            .args(["--threads", &threads.to_string()])
            .args(["--last-token-only", "--serve"])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .map_err(|e| {
                miette!(
                    help = "give a Python interpreter with torch and numpy installed",
                    "--torch {}: cannot start it: {e}",
                    python.display()
                )
            })?;
        let (Some(stdin), Some(stdout)) = (child.stdin.take(), child.stdout.take()) else {
            return Err(miette!("--torch: the script's pipes were not opened"));
        };
        let mut bench = Self {
            child,
            stdin: Some(stdin),
            stdout: BufReader::new(stdout),
            implementation: String::new(),
        };
        let hello = bench.read_line()?;
        bench.implementation = hello["impl"].as_str().unwrap_or("pytorch").to_string();
        if hello["threads"].as_u64() != Some(threads as u64) {
            return Err(miette!(
                "--torch: the script runs {} threads, candle {threads}",
                hello["threads"]
            ));
        }
        Ok(bench)
    }

    fn read_line(&mut self) -> miette::Result<serde_json::Value> {
        let mut line = String::new();
        let read = self.stdout.read_line(&mut line).into_diagnostic()?;
        if read == 0 {
            return Err(miette!(
                help = "its error is above; does the interpreter have torch and numpy?",
                "--torch: the PyTorch benchmark script ended early"
            ));
        }
        serde_json::from_str(&line)
            .map_err(|e| miette!("--torch: the script answered {:?}: {e}", line.trim_end()))
    }

    /// `calls` timed calls at `pairs` pairs: their ms, and their CPU ms in all.
    fn time(&mut self, pairs: usize, calls: usize) -> miette::Result<(Vec<f64>, f64)> {
        let stdin = self
            .stdin
            .as_mut()
            .ok_or_else(|| miette!("--torch: the script's input is closed"))?;
        writeln!(stdin, "{}", json!({"pairs": pairs, "calls": calls})).into_diagnostic()?;
        stdin.flush().into_diagnostic()?;
        let answer = self.read_line()?;
        let ms: Vec<f64> = answer["ms"]
            .as_array()
            .map(|v| v.iter().filter_map(serde_json::Value::as_f64).collect())
            .unwrap_or_default();
        let cpu_ms = answer["cpu_ms"].as_f64();
        match cpu_ms {
            Some(cpu_ms) if answer["pairs"].as_u64() == Some(pairs as u64) && ms.len() == calls => {
                Ok((ms, cpu_ms))
            }
            _ => Err(miette!("--torch: unexpected answer {answer}")),
        }
    }

    /// Closes the script's input and waits for it to end.
    fn finish(mut self) -> miette::Result<()> {
        drop(self.stdin.take());
        let status = self.child.wait().into_diagnostic()?;
        if status.success() {
            Ok(())
        } else {
            Err(miette!(
                "--torch: the PyTorch benchmark script ended with {status}"
            ))
        }
    }
}

/// CPU time (user + system, all threads) of this process so far, from `/proc/self/stat`
/// (Linux; 10 ms resolution, so only meaningful summed over many calls). On a loaded machine
/// it tells how much of a call's wall time was the call's own work.
fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesised command name; utime and stime are fields 14 and 15.
    let rest = stat.rsplit_once(')')?.1;
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    // USER_HZ is 100 on Linux.
    Some((utime + stime) / 100.0)
}

/// `pairs` pairs: objects spread round-robin over `humans` humans, one clip, random features.
fn random_batch(
    cfg: &Config,
    pairs: usize,
    humans: usize,
    frames: usize,
    device: &Device,
) -> candle_core::Result<PairBatch> {
    let d = cfg.feature_dim;
    let boxes = |n: usize| -> candle_core::Result<Tensor> {
        let corner = Tensor::rand(0f32, 0.6, (n, frames, 2), device)?;
        let size = Tensor::rand(0.1f32, 0.4, (n, frames, 2), device)?;
        Tensor::cat(&[&corner, &(&corner + &size)?], 2)
    };
    let objects = pairs;
    Ok(PairBatch {
        patch_tokens: Tensor::randn(0f32, 1.0, (1, frames, cfg.patches(), d), device)?,
        cls_tokens: Tensor::randn(0f32, 1.0, (1, frames, d), device)?,
        human_boxes: boxes(humans)?,
        human_clips: vec![0; humans],
        object_boxes: boxes(objects)?,
        object_semantics: Tensor::randn(0f32, 1.0, (objects, cfg.semantic_dim), device)?,
        object_clips: vec![0; objects],
        pairs: (0..pairs)
            .map(|i| Pair {
                human: i % humans,
                object: i,
            })
            .collect(),
    })
}

//! `hoi-bt bench model`: speed of one HOI4ABOT forward pass (candle, CPU), one JSON line
//! `{"config","variant","frames","humans","threads","reps","results":[{"pairs","median_ms","min_ms","max_ms","cpu_ms_per_call"},…]}`
//! (`cpu_ms_per_call`: the process's CPU time over the timed calls / calls, `null` off Linux).
//!
//! Each call scores `pairs` human–object pairs (`humans` humans, the objects spread over them)
//! over `frames` frames of random frame-encoder features, from patch tokens and boxes to the
//! Hydra logits (the frame encoder itself is not timed). The weights are random (candle's CPU
//! generator cannot be seeded): speed does not depend on them. `--threads N` reruns the command with `RAYON_NUM_THREADS=N`, which
//! candle's matmul (gemm) and its other parallel kernels read. Progress goes to stderr.

use std::process::ExitCode;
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
    let model = Model::new(&cfg, VarBuilder::from_varmap(&varmap, DType::F32, &device))
        .into_diagnostic()?;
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
            let start = Instant::now();
            let out = model.forward(&batch).into_diagnostic()?;
            // Force the result (candle on CPU is eager; this keeps the read in the timing).
            let _ = out
                .logits
                .sum_all()
                .and_then(|s| s.to_scalar::<f32>())
                .into_diagnostic()?;
            ms.push(start.elapsed().as_secs_f64() * 1e3);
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

//! Why `Model::prepared_for_inference` keeps the Linear weights transposed: candle's matmul
//! (gemm) of few rows against a weight in its (out, in) layout (`x.matmul(&w.t())`, what
//! `candle_nn::Linear` does) and against the same weight stored (in, out) contiguous, at the
//! paper config's MLP and projection shapes. Prints one line per shape: median ms of each
//! layout over 30 calls. `RAYON_NUM_THREADS` sets candle's threads.
//!
//!     cargo bench -p hoi-perception --features model --bench matmul_layout

use std::time::Instant;

use candle_core::{Device, Tensor};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> candle_core::Result<()> {
    let dev = Device::Cpu;
    for (k, n) in [(768usize, 3072usize), (3072, 768), (768, 768)] {
        let w = Tensor::randn(0f32, 1.0, (n, k), &dev)?;
        let wt = w.t()?.contiguous()?;
        // Rows: 1 pair's last token, 1 pair's object window (7), 8 and 32 pairs' windows.
        for m in [1usize, 7, 56, 224] {
            let x = Tensor::randn(0f32, 1.0, (m, k), &dev)?;
            let mut view = Vec::new();
            let mut contiguous = Vec::new();
            for _ in 0..30 {
                let start = Instant::now();
                x.matmul(&w.t()?)?;
                view.push(start.elapsed().as_secs_f64() * 1e3);
                let start = Instant::now();
                x.matmul(&wt)?;
                contiguous.push(start.elapsed().as_secs_f64() * 1e3);
            }
            println!(
                "({m} × {k}) · ({k} × {n}): weight (out, in) {:.3} ms, (in, out) {:.3} ms",
                median(view),
                median(contiguous)
            );
        }
    }
    Ok(())
}

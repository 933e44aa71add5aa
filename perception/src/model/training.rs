//! The training objective and optimiser settings of HOI4ABOT (ST-Gaze's, which the paper
//! reuses): class-balanced focal binary cross-entropy, ST-Gaze's per-epoch learning-rate
//! schedule and gradient clipping by global L2 norm.

use candle_core::backprop::GradStore;
use candle_core::{D, Tensor, Var};

/// ST-Gaze's focal exponent γ.
pub const FOCAL_GAMMA: f64 = 0.5;

/// ST-Gaze's β of the class-balanced ("effective number") weights.
pub const CLASS_BALANCE_BETA: f64 = 0.9999;

/// ST-Gaze's peak learning rate.
pub const PEAK_LEARNING_RATE: f64 = 1e-4;

/// ST-Gaze's gradient clipping threshold (global L2 norm).
pub const GRADIENT_CLIP_NORM: f64 = 0.01;

/// Class-balanced weights: `n_c = max(5, positives_c)`, `w_c = (1 − β) / (1 − β^{n_c})`,
/// normalised to sum to the number of classes C.
pub fn class_balanced_weights(positives: &[usize], beta: f64) -> Vec<f32> {
    let raw: Vec<f64> = positives
        .iter()
        .map(|&n| {
            let n = n.max(5) as f64;
            (1.0 - beta) / (1.0 - beta.powf(n))
        })
        .collect();
    let total: f64 = raw.iter().sum();
    let c = raw.len() as f64;
    raw.iter().map(|w| (w / total * c) as f32).collect()
}

/// ST-Gaze's learning rate for epoch `epoch` at peak `peak` (1e-4 in ST-Gaze): `peak · 1e-4`
/// at epoch 0, a linear warm-up `e · peak / 3` for epochs 1–2, then `peak · 10^{−(e − 3)/20}`
/// for epochs 3–22 (reaching peak/10), and peak/100 from epoch 23 on.
pub fn learning_rate(epoch: usize, peak: f64) -> f64 {
    match epoch {
        0 => peak * 1e-4,
        1 | 2 => epoch as f64 * peak / 3.0,
        3..=22 => peak * (-(10f64.ln()) * (epoch as f64 - 3.0) / 20.0).exp(),
        _ => peak / 100.0,
    }
}

/// The learning rate of epoch `epoch` of the fine-tuning stage (stage 3, an addition to the
/// paper's two Hydra stages): a tenth of the decaying part of ST-Gaze's schedule, without its
/// warm-up (the weights are trained already): `learning_rate(epoch + 3, peak) / 10`.
pub fn fine_tune_learning_rate(epoch: usize, peak: f64) -> f64 {
    learning_rate(epoch + 3, peak) / 10.0
}

/// The class-balanced focal BCE of logits `x` `(N, C)` against 0/1 targets `y` `(N, C)`, with
/// rows masked by `mask` `(N)` (1 keeps a row, 0 drops it) and class weights `weights` `(C)`:
/// the mean over kept rows × classes of `w_c · (1 − p_t)^γ · BCE`, the BCE in its stable form
/// `max(x, 0) − x·y + ln(1 + e^{−|x|})`, `p = (1 + tanh(x/2))/2` (a sigmoid with a backward
/// pass that cannot overflow). Zero when no row is kept.
pub fn focal_bce(
    x: &Tensor,
    y: &Tensor,
    mask: &Tensor,
    weights: &Tensor,
    gamma: f64,
) -> candle_core::Result<Tensor> {
    let ce = ((x.relu()? - (x * y)?)? + (x.abs()?.neg()?.exp()? + 1.0)?.log()?)?;
    let p = ((x * 0.5)?.tanh()? + 1.0)? * 0.5;
    let p = p?;
    // p_t = p·y + (1 − p)(1 − y) ⇒ 1 − p_t = p + y − 2py.
    let one_minus_pt = ((&p + y)? - ((&p * y)? * 2.0)?)?;
    let modulation = one_minus_pt.clamp(1e-12, 1.0)?.powf(gamma)?;
    let element = (ce * modulation)?.broadcast_mul(&weights.unsqueeze(0)?)?;
    let kept = element.broadcast_mul(&mask.unsqueeze(D::Minus1)?)?;
    let classes = x.dim(D::Minus1)? as f64;
    let rows = mask.sum_all()?.to_scalar::<f32>()? as f64;
    if rows == 0.0 {
        return kept.sum_all()? * 0.0;
    }
    kept.sum_all()? / (rows * classes)
}

/// Scales the gradients of `vars` in `grads` so that their global L2 norm is at most
/// `max_norm` (PyTorch's `clip_grad_norm_`); returns the norm before clipping.
pub fn clip_gradients(
    grads: &mut GradStore,
    vars: &[Var],
    max_norm: f64,
) -> candle_core::Result<f64> {
    let mut total = 0f64;
    for v in vars {
        if let Some(g) = grads.get(v.as_tensor()) {
            total += g
                .sqr()?
                .sum_all()?
                .to_dtype(candle_core::DType::F64)?
                .to_scalar::<f64>()?;
        }
    }
    let norm = total.sqrt();
    if norm > max_norm && norm.is_finite() {
        let scale = max_norm / (norm + 1e-6);
        for v in vars {
            if let Some(g) = grads.get(v.as_tensor()) {
                let scaled = (g * scale)?;
                grads.insert(v.as_tensor(), scaled);
            }
        }
    }
    Ok(norm)
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::Device;

    #[test]
    fn class_weights_follow_the_effective_number_and_sum_to_c() {
        let w = class_balanced_weights(&[1000, 10, 0], 0.9999);
        assert!((w.iter().sum::<f32>() - 3.0).abs() < 1e-5);
        // Rarer classes weigh more; 0 positives count as 5.
        assert!(w[0] < w[1] && w[1] < w[2]);
        let raw = |n: f64| (1.0 - 0.9999) / (1.0 - 0.9999f64.powf(n));
        let expected = raw(10.0) / (raw(1000.0) + raw(10.0) + raw(5.0)) * 3.0;
        assert!((f64::from(w[1]) - expected).abs() < 1e-5);
    }

    #[test]
    fn the_schedule_is_st_gazes() {
        assert_eq!(learning_rate(0, 1e-4), 1e-8);
        assert!((learning_rate(1, 1e-4) - 1e-4 / 3.0).abs() < 1e-15);
        assert!((learning_rate(3, 1e-4) - 1e-4).abs() < 1e-15);
        assert!((learning_rate(22, 1e-4) - 1e-4 * 10f64.powf(-19.0 / 20.0)).abs() < 1e-12);
        assert_eq!(learning_rate(23, 1e-4), 1e-6);
        assert_eq!(learning_rate(39, 1e-4), 1e-6);
        assert!((fine_tune_learning_rate(0, 1e-3) - 1e-4).abs() < 1e-15);
        assert!(fine_tune_learning_rate(5, 1e-3) < fine_tune_learning_rate(4, 1e-3));
    }

    #[test]
    fn focal_bce_matches_the_formula_and_ignores_masked_rows() {
        let dev = Device::Cpu;
        let x = Tensor::new(&[[2.0f32, -1.0], [30.0, -40.0], [0.5, 0.5]], &dev).unwrap();
        let y = Tensor::new(&[[1.0f32, 1.0], [0.0, 0.0], [1.0, 0.0]], &dev).unwrap();
        let mask = Tensor::new(&[1.0f32, 1.0, 0.0], &dev).unwrap();
        let w = Tensor::new(&[1.5f32, 0.5], &dev).unwrap();
        let got = focal_bce(&x, &y, &mask, &w, 0.5)
            .unwrap()
            .to_scalar::<f32>()
            .unwrap();
        let element = |x: f64, y: f64, w: f64| {
            let p = 1.0 / (1.0 + (-x).exp());
            let ce = x.max(0.0) - x * y + (1.0 + (-x.abs()).exp()).ln();
            let pt = p * y + (1.0 - p) * (1.0 - y);
            w * (1.0 - pt).max(1e-12).powf(0.5) * ce
        };
        let expected = (element(2.0, 1.0, 1.5)
            + element(-1.0, 1.0, 0.5)
            + element(30.0, 0.0, 1.5)
            + element(-40.0, 0.0, 0.5))
            / 4.0;
        assert!(got.is_finite());
        assert!(
            (f64::from(got) - expected).abs() < 1e-4,
            "{got} vs {expected}"
        );
    }

    #[test]
    fn clipping_scales_the_global_norm_down_to_the_threshold() {
        let dev = Device::Cpu;
        let a = Var::new(&[3.0f32, 0.0], &dev).unwrap();
        let b = Var::new(&[4.0f32], &dev).unwrap();
        // loss = 3·a₀ + 4·b₀ ⇒ gradients (3, 0) and (4): norm 5.
        let c = Tensor::new(&[3.0f32, 0.0], &dev).unwrap();
        let loss = ((a.as_tensor() * &c).unwrap().sum_all().unwrap()
            + (b.as_tensor() * 4.0).unwrap().sum_all().unwrap())
        .unwrap();
        let mut grads = loss.backward().unwrap();
        let vars = vec![a.clone(), b.clone()];
        let norm = clip_gradients(&mut grads, &vars, 1.0).unwrap();
        assert!((norm - 5.0).abs() < 1e-4);
        let ga = grads.get(a.as_tensor()).unwrap().to_vec1::<f32>().unwrap();
        let gb = grads.get(b.as_tensor()).unwrap().to_vec1::<f32>().unwrap();
        assert!((ga[0] - 0.6).abs() < 1e-4 && (gb[0] - 0.8).abs() < 1e-4);
        assert!(clip_gradients(&mut grads, &vars, 10.0).unwrap() < 1.01);
    }
}

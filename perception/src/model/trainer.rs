//! The Hydra training loop: stage 1 trains the backbone and the τ = 0 head on detection, stage 2
//! freezes the backbone and trains the τ > 0 heads on anticipation. Stages 1 and 2 each run
//! ST-Gaze's per-epoch learning-rate schedule ([`learning_rate`]) with AdamW (weight decay
//! 1e-2), the class-balanced focal BCE ([`focal_bce`]) over the simulator's predicates, and
//! gradient clipping by global norm. An optional stage 3 (an addition to the paper's two
//! stages) fine-tunes everything — backbone and every head, on the mean loss over all horizons —
//! at a tenth of the schedule's decaying part ([`fine_tune_learning_rate`]), so that the
//! backbone's features can learn what the anticipation heads need. An epoch is `epoch_size`
//! windows drawn by the [`ChangeFocusedSampler`], in batches of `batch_size` windows.

use candle_core::{DType, Device, Tensor};
use candle_nn::{AdamW, Optimizer, ParamsAdamW, VarBuilder, VarMap};

use crate::model::batch::{predicate_columns, training_batch};
use crate::model::dataset::{ChangeFocusedSampler, Episode, WindowSample, positives};
use crate::model::hoi4abot::{Model, TrainStage, trainable_vars};
use crate::model::training::{
    CLASS_BALANCE_BETA, FOCAL_GAMMA, class_balanced_weights, clip_gradients,
    fine_tune_learning_rate, focal_bce, learning_rate,
};
use crate::model::weights::{ModelSetup, WeightsError};
use crate::rng::{fnv1a, unit};

/// Settings of a training run.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainOptions {
    /// Epochs of stage 1 (backbone + τ = 0 head).
    pub detection_epochs: usize,
    /// Epochs of stage 2 (τ > 0 heads).
    pub anticipation_epochs: usize,
    /// Epochs of stage 3 (everything, all horizons; 0 skips it).
    pub fine_tune_epochs: usize,
    /// Windows per epoch.
    pub epoch_size: usize,
    /// Windows per batch.
    pub batch_size: usize,
    /// Peak learning rate of the schedule (ST-Gaze: 1e-4).
    pub peak_learning_rate: f64,
    /// AdamW weight decay (ST-Gaze: 1e-2).
    pub weight_decay: f64,
    /// Global gradient-norm threshold (ST-Gaze: 0.01).
    pub clip_norm: f64,
    /// Seed of the initial weights' draw order and of the sampler.
    pub seed: u64,
    /// Start from these weights (a safetensors file of the same config, e.g. the shipped
    /// model) instead of the seeded draw: a warm start, fine-tuning on new data.
    pub init: Option<std::path::PathBuf>,
}

impl Default for TrainOptions {
    fn default() -> Self {
        Self {
            detection_epochs: 24,
            anticipation_epochs: 12,
            fine_tune_epochs: 0,
            epoch_size: 1024,
            batch_size: 16,
            peak_learning_rate: crate::model::training::PEAK_LEARNING_RATE,
            weight_decay: 1e-2,
            clip_norm: crate::model::training::GRADIENT_CLIP_NORM,
            seed: 0,
            init: None,
        }
    }
}

/// What the loop reports after each batch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// 1 (detection), 2 (anticipation) or 3 (fine-tuning).
    pub stage: u8,
    /// Epoch within the stage.
    pub epoch: usize,
    /// Batch within the epoch.
    pub batch: usize,
    /// Batches per epoch.
    pub batches: usize,
    /// The batch's loss.
    pub loss: f32,
    /// Gradient norm before clipping.
    pub grad_norm: f64,
    /// Learning rate of the epoch.
    pub learning_rate: f64,
}

/// A trained model and its loss history.
pub struct Trained {
    /// The variables.
    pub varmap: VarMap,
    /// The model over them.
    pub model: Model,
    /// Mean loss per epoch, stage 1, then 2, then 3.
    pub epoch_losses: Vec<(u8, f32)>,
}

/// Trains a fresh model of `setup` on `windows` of `episodes`; `progress` is called after every
/// batch.
pub fn train(
    setup: &ModelSetup,
    episodes: &[Episode],
    windows: &[WindowSample],
    options: &TrainOptions,
    mut progress: impl FnMut(&Progress),
) -> Result<Trained, WeightsError> {
    let device = Device::Cpu;
    let mut varmap = VarMap::new();
    let model = Model::new(
        &setup.config,
        VarBuilder::from_varmap(&varmap, DType::F32, &device),
    )?;
    reseed(&varmap, options.seed, setup.config.fourier_scale)?;
    if let Some(init) = &options.init {
        // Every variable of the config must be in the file (candle names the missing one).
        varmap.load(init)?;
    }
    let encoder = setup.frame_encoder();
    let column_list = predicate_columns(setup.config.classes);
    let predicates = column_list.len();
    let columns = Tensor::new(column_list.as_slice(), &device)?;
    let sampler = ChangeFocusedSampler::new(windows, options.seed);
    let heads = setup.config.horizons_s.len();
    let weights: Vec<Tensor> = (0..heads)
        .map(|h| {
            let counts = positives(windows, h);
            let w = class_balanced_weights(&counts[..predicates], CLASS_BALANCE_BETA);
            Tensor::new(w.as_slice(), &device)
        })
        .collect::<candle_core::Result<_>>()?;
    let mut epoch_losses = Vec::new();
    let batches = options.epoch_size.div_ceil(options.batch_size.max(1));
    for (stage, epochs, train_stage) in [
        (1u8, options.detection_epochs, TrainStage::Detection),
        (2u8, options.anticipation_epochs, TrainStage::Anticipation),
        (3u8, options.fine_tune_epochs, TrainStage::All),
    ] {
        if epochs == 0 {
            continue;
        }
        let vars = trainable_vars(&varmap, train_stage);
        let stage_lr = |epoch: usize| match stage {
            3 => fine_tune_learning_rate(epoch, options.peak_learning_rate),
            _ => learning_rate(epoch, options.peak_learning_rate),
        };
        let mut optimizer = AdamW::new(
            vars.clone(),
            ParamsAdamW {
                lr: stage_lr(0),
                weight_decay: options.weight_decay,
                ..ParamsAdamW::default()
            },
        )?;
        let horizon_range = match stage {
            1 => 0..1,
            2 => 1..heads,
            _ => 0..heads,
        };
        for epoch in 0..epochs {
            let lr = stage_lr(epoch);
            optimizer.set_learning_rate(lr);
            let order = sampler.epoch((u64::from(stage) << 32) | epoch as u64, options.epoch_size);
            let mut total = 0f32;
            for (batch, chunk) in order.chunks(options.batch_size.max(1)).enumerate() {
                let chosen: Vec<&WindowSample> = chunk.iter().map(|&i| &windows[i]).collect();
                let tb = training_batch(episodes, &chosen, &encoder, &setup.classes, &device)?;
                let out = model.forward_t(&tb.input, true)?;
                let mut loss = Tensor::zeros((), DType::F32, &device)?;
                for h in horizon_range.clone() {
                    let logits = out.logits.get(h)?.index_select(&columns, 1)?;
                    let targets = tb.targets[h].narrow(1, 0, predicates)?;
                    let l = focal_bce(&logits, &targets, &tb.masks[h], &weights[h], FOCAL_GAMMA)?;
                    loss = (loss + l)?;
                }
                let loss = (loss / horizon_range.len() as f64)?;
                let mut grads = loss.backward()?;
                let grad_norm = clip_gradients(&mut grads, &vars, options.clip_norm)?;
                optimizer.step(&grads)?;
                let value = loss.to_scalar::<f32>()?;
                total += value;
                progress(&Progress {
                    stage,
                    epoch,
                    batch,
                    batches,
                    loss: value,
                    grad_norm,
                    learning_rate: lr,
                });
            }
            epoch_losses.push((stage, total / batches as f32));
        }
    }
    Ok(Trained {
        varmap,
        model,
        epoch_losses,
    })
}

/// Redraws every randomly initialised variable of `varmap` from `seed` (candle's CPU generator
/// cannot be seeded), with the distributions candle-nn and the model use: Linear weights
/// (out, in) Kaiming-normal `N(0, 2/in)`, Linear biases `U(±1/√in)`, the learned query tokens
/// `N(0, 0.02²)`, the Fourier Gaussian `N(0, scale²)`. Constant initialisations (LayerNorm) stay.
pub fn reseed(varmap: &VarMap, seed: u64, fourier_scale: f64) -> candle_core::Result<()> {
    let data = varmap
        .data()
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let mut names: Vec<&String> = data.keys().collect();
    names.sort();
    for name in names {
        let var = &data[name];
        let values = var.as_tensor().flatten_all()?.to_vec1::<f32>()?;
        if values.windows(2).all(|w| w[0] == w[1]) {
            continue;
        }
        let dims = var.as_tensor().dims().to_vec();
        let key = fnv1a(name.as_bytes());
        let normal = |i: usize, std: f64| {
            let u1 = unit(seed, key, 2 * i as u64, 11).max(1e-12);
            let u2 = unit(seed, key, 2 * i as u64 + 1, 11);
            ((-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos() * std) as f32
        };
        let n = values.len();
        let fresh: Vec<f32> = if name.ends_with("box_gaussian") {
            (0..n).map(|i| normal(i, fourier_scale)).collect()
        } else if name.ends_with(".weight") && dims.len() == 2 {
            let std = (2.0 / dims[1] as f64).sqrt();
            (0..n).map(|i| normal(i, std)).collect()
        } else if let Some(prefix) = name.strip_suffix(".bias") {
            let fan_in = data
                .get(&format!("{prefix}.weight"))
                .and_then(|w| w.as_tensor().dims().get(1).copied())
                .unwrap_or(n);
            let bound = 1.0 / (fan_in as f64).sqrt();
            (0..n)
                .map(|i| ((2.0 * unit(seed, key, i as u64, 12) - 1.0) * bound) as f32)
                .collect()
        } else {
            (0..n).map(|i| normal(i, 0.02)).collect()
        };
        var.set(&Tensor::from_vec(fresh, dims, var.as_tensor().device())?)?;
    }
    Ok(())
}

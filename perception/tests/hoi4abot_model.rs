//! HOI4ABOT in candle: parameter counts, input validation, gradients and Hydra freezing.
#![cfg(feature = "model")]

use candle_core::{DType, Device, Tensor};
use candle_nn::{AdamW, Optimizer, ParamsAdamW, VarBuilder, VarMap};
use hoi_perception::model::{
    Config, Model, ModelError, PairBatch, TrainStage, VarRole, Variant, trainable_vars, var_role,
};

/// A seeded uniform generator (candle's CPU generator cannot be seeded).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((self.0 >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
    }

    /// Uniform in [lo, hi), shape `dims`.
    fn tensor(&mut self, dims: &[usize], lo: f32, hi: f32) -> Tensor {
        let n = dims.iter().product();
        let v: Vec<f32> = (0..n)
            .map(|_| lo + (self.next() + 1.0) * 0.5 * (hi - lo))
            .collect();
        Tensor::from_vec(v, dims, &Device::Cpu).expect("tensor")
    }
}

/// A model whose variables are overwritten with seeded values (tests stay deterministic).
fn build(cfg: &Config) -> (VarMap, Model) {
    let varmap = VarMap::new();
    let vb = VarBuilder::from_varmap(&varmap, DType::F32, &Device::Cpu);
    let model = Model::new(cfg, vb).expect("model builds");
    let mut rng = Lcg(9);
    {
        let data = varmap.data().lock().expect("lock");
        let mut names: Vec<&String> = data.keys().collect();
        names.sort();
        for name in names {
            let var = &data[name];
            let dims = var.dims().to_vec();
            let value = if name.contains("norm") && name.ends_with("weight") {
                rng.tensor(&dims, 0.9, 1.1)
            } else {
                let fan_in = if dims.len() == 2 { dims[1] } else { 4 };
                let bound = 1.0 / (fan_in as f32).sqrt();
                rng.tensor(&dims, -bound, bound)
            };
            var.set(&value).expect("set");
        }
    }
    (varmap, model)
}

fn counts(varmap: &VarMap) -> (usize, usize) {
    let data = varmap.data().lock().expect("varmap lock");
    let mut trainable = 0;
    let mut buffers = 0;
    for (name, var) in data.iter() {
        match var_role(name) {
            VarRole::Backbone | VarRole::Head(_) => trainable += var.elem_count(),
            VarRole::Buffer => buffers += var.elem_count(),
            VarRole::Unknown => panic!("unexpected variable {name}"),
        }
    }
    (trainable, buffers)
}

#[test]
fn the_paper_config_has_58_052_936_parameters() {
    let cfg = Config::paper();
    assert_eq!(cfg.parameter_count(), 58_052_936);
    let (varmap, _model) = build(&cfg);
    // The Fourier Gaussian (2 × 192) is a buffer.
    assert_eq!(counts(&varmap), (58_052_936, 384));
}

#[test]
fn counted_parameters_match_the_built_variables_for_every_preset_and_variant() {
    for cfg in [Config::small(), Config::tiny()] {
        for variant in [Variant::Dual, Variant::Stacked, Variant::Single] {
            let cfg = cfg.clone().with_variant(variant);
            let (varmap, _) = build(&cfg);
            assert_eq!(counts(&varmap).0, cfg.parameter_count(), "{variant:?}");
        }
    }
}

fn random_batch(cfg: &Config, humans: usize, objects: usize, frames: usize) -> PairBatch {
    let mut rng = Lcg(7 + humans as u64 * 31 + objects as u64);
    let d = cfg.feature_dim;
    let mut boxes = |n: usize| {
        let corner = rng.tensor(&[n, frames, 2], 0.0, 0.5);
        let size = rng.tensor(&[n, frames, 2], 0.1, 0.5);
        Tensor::cat(&[&corner, &(&corner + &size).expect("add")], 2).expect("cat")
    };
    let human_boxes = boxes(humans);
    let object_boxes = boxes(objects);
    PairBatch::single_clip(
        rng.tensor(&[frames, cfg.patches(), d], -1.5, 1.5),
        rng.tensor(&[frames, d], -1.5, 1.5),
        human_boxes,
        object_boxes,
        rng.tensor(&[objects, cfg.semantic_dim], -1.5, 1.5),
    )
    .expect("batch")
}

#[test]
fn inconsistent_inputs_are_rejected() {
    let cfg = Config::tiny();
    let (_, model) = build(&cfg);
    let mut batch = random_batch(&cfg, 1, 2, 3);
    batch.pairs[0].object = 5;
    assert!(matches!(
        model.forward(&batch),
        Err(ModelError::InvalidInput(_))
    ));
    let mut batch = random_batch(&cfg, 1, 2, 3);
    batch.object_clips[1] = 1;
    assert!(matches!(
        model.forward(&batch),
        Err(ModelError::InvalidInput(_))
    ));
    let wrong = Config {
        feature_dim: 10,
        ..Config::tiny()
    };
    let batch = random_batch(&wrong, 1, 1, 3);
    assert!(matches!(
        model.forward(&batch),
        Err(ModelError::InvalidInput(_))
    ));
}

#[test]
fn an_unusable_config_is_rejected() {
    let cfg = Config {
        heads: 3,
        ..Config::tiny()
    };
    let vb = VarBuilder::zeros(DType::F32, &Device::Cpu);
    assert!(matches!(
        Model::new(&cfg, vb),
        Err(ModelError::InvalidConfig(_))
    ));
}

fn loss(model: &Model, batch: &PairBatch, target: &Tensor) -> Tensor {
    let logits = model.forward_t(batch, true).expect("forward").logits;
    (logits - target)
        .expect("sub")
        .sqr()
        .expect("sqr")
        .mean_all()
        .expect("mean")
}

#[test]
fn every_trainable_variable_gets_a_gradient() {
    for variant in [Variant::Dual, Variant::Stacked, Variant::Single] {
        let cfg = Config {
            dropout: 0.0,
            ..Config::tiny().with_variant(variant)
        };
        let (varmap, model) = build(&cfg);
        let batch = random_batch(&cfg, 2, 2, 3);
        let target = Tensor::ones(
            (cfg.horizons_s.len(), 4, cfg.classes),
            DType::F32,
            &Device::Cpu,
        )
        .expect("target");
        let grads = loss(&model, &batch, &target).backward().expect("backward");
        let data = varmap.data().lock().expect("lock");
        for (name, var) in data.iter() {
            let grad = grads.get(var.as_tensor());
            // Single: the human window's q and cls tokens never reach the classified last token
            // (no self-attention), so they are inert.
            let inert = variant == Variant::Single
                && (name.contains("human_query") || name.contains("cls_proj"));
            match var_role(name) {
                VarRole::Buffer => assert!(grad.is_none() || name.starts_with("buffers.")),
                _ if inert => {}
                _ => {
                    let norm = grad
                        .unwrap_or_else(|| panic!("{variant:?}: no gradient for {name}"))
                        .sqr()
                        .and_then(|g| g.sum_all())
                        .and_then(|g| g.to_scalar::<f32>())
                        .expect("norm");
                    assert!(norm > 0.0, "{variant:?}: zero gradient for {name}");
                }
            }
        }
    }
}

#[test]
fn hydra_stage_two_trains_the_heads_and_leaves_the_backbone_frozen() {
    let cfg = Config::tiny();
    let (varmap, model) = build(&cfg);
    let batch = random_batch(&cfg, 1, 3, 3);
    let target = Tensor::ones(
        (cfg.horizons_s.len(), 3, cfg.classes),
        DType::F32,
        &Device::Cpu,
    )
    .expect("target");
    let backbone_before: Vec<Vec<f32>> = trainable_vars(&varmap, TrainStage::Detection)
        .iter()
        .map(|v| v.flatten_all().and_then(|t| t.to_vec1()).expect("values"))
        .collect();
    let heads = trainable_vars(&varmap, TrainStage::Anticipation);
    assert_eq!(
        heads.len(),
        2 * (cfg.horizons_s.len() - 1),
        "weight and bias per τ > 0 head"
    );
    let mut opt = AdamW::new(
        heads,
        ParamsAdamW {
            lr: 1e-2,
            ..Default::default()
        },
    )
    .expect("adamw");
    let first = loss(&model, &batch, &target)
        .to_scalar::<f32>()
        .expect("loss");
    for _ in 0..20 {
        opt.backward_step(&loss(&model, &batch, &target))
            .expect("step");
    }
    let last = loss(&model, &batch, &target)
        .to_scalar::<f32>()
        .expect("loss");
    assert!(last < first, "loss fell: {first} → {last}");
    let backbone_after: Vec<Vec<f32>> = trainable_vars(&varmap, TrainStage::Detection)
        .iter()
        .map(|v| v.flatten_all().and_then(|t| t.to_vec1()).expect("values"))
        .collect();
    assert_eq!(backbone_before, backbone_after);
}

#[test]
fn pair_order_does_not_change_a_pairs_logits() {
    // Pairs are regrouped by human inside (Object Blender); the output keeps the batch order.
    let cfg = Config::tiny();
    let (_, model) = build(&cfg);
    let mut batch = random_batch(&cfg, 2, 3, 3);
    let forward = model.forward(&batch).expect("forward").logits;
    batch.pairs.reverse();
    let reversed = model.forward(&batch).expect("forward").logits;
    let p = batch.pairs.len();
    let back: Vec<u32> = (0..p as u32).rev().collect();
    let back = Tensor::from_vec(back, p, &Device::Cpu).expect("index");
    let restored = reversed.index_select(&back, 1).expect("select");
    let diff = (forward - restored)
        .and_then(|d| d.abs())
        .and_then(|d| d.max_all())
        .and_then(|d| d.to_scalar::<f32>())
        .expect("diff");
    assert!(diff < 1e-6, "max |Δ| = {diff}");
    let (_, trace) = model.forward_traced(&batch).expect("traced");
    let diff = (&trace["logits"] - &reversed)
        .and_then(|d| d.abs())
        .and_then(|d| d.max_all())
        .and_then(|d| d.to_scalar::<f32>())
        .expect("diff");
    assert!(
        diff < 1e-6,
        "traced vs fast, unsorted pairs: max |Δ| = {diff}"
    );
}

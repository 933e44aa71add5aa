//! The candle HOI4ABOT against golden tensors of the PyTorch reference
//! (`scripts/hoi4abot_reference.py`, tiny config): weights, inputs and every intermediate.
#![cfg(feature = "model")]

use std::collections::HashMap;

use candle_core::{DType, Device, Tensor};
use candle_nn::VarBuilder;
use hoi_perception::model::{Config, Model, Pair, PairBatch, Variant};

const GOLDEN: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/hoi4abot_golden.safetensors"
);
const TOLERANCE: f32 = 1e-5;

fn golden() -> HashMap<String, Tensor> {
    candle_core::safetensors::load(GOLDEN, &Device::Cpu).expect("golden file loads")
}

fn section(all: &HashMap<String, Tensor>, prefix: &str) -> HashMap<String, Tensor> {
    all.iter()
        .filter_map(|(k, v)| {
            k.strip_prefix(prefix)
                .map(|name| (name.to_string(), v.clone()))
        })
        .collect()
}

fn indices(t: &Tensor) -> Vec<usize> {
    t.to_vec1::<i64>()
        .expect("index vector")
        .into_iter()
        .map(|i| i as usize)
        .collect()
}

fn batch(input: &HashMap<String, Tensor>) -> PairBatch {
    let pairs = input["pairs"]
        .to_vec2::<i64>()
        .expect("pairs")
        .into_iter()
        .map(|p| Pair {
            human: p[0] as usize,
            object: p[1] as usize,
        })
        .collect();
    PairBatch {
        patch_tokens: input["patch_tokens"].clone(),
        cls_tokens: input["cls_tokens"].clone(),
        human_boxes: input["human_boxes"].clone(),
        human_clips: indices(&input["human_clips"]),
        object_boxes: input["object_boxes"].clone(),
        object_semantics: input["object_semantics"].clone(),
        object_clips: indices(&input["object_clips"]),
        pairs,
    }
}

fn max_abs_diff(a: &Tensor, b: &Tensor) -> f32 {
    assert_eq!(a.dims(), b.dims(), "shapes differ");
    (a - b)
        .and_then(|d| d.abs())
        .and_then(|d| d.flatten_all())
        .and_then(|d| d.max(0))
        .and_then(|d| d.to_scalar::<f32>())
        .expect("difference")
}

fn check(name: &str, variant: Variant) {
    let all = golden();
    let weights = section(&all, &format!("{name}/weights/"));
    let input = section(&all, &format!("{name}/input/"));
    let expected = section(&all, &format!("{name}/trace/"));
    assert!(
        !weights.is_empty() && !expected.is_empty(),
        "{name}: golden sections present"
    );
    let cfg = Config::tiny().with_variant(variant);
    let vb = VarBuilder::from_tensors(weights, DType::F32, &Device::Cpu);
    let model = Model::new(&cfg, vb).expect("model loads the reference weights");
    let batch = batch(&input);
    let (out, trace) = model.forward_traced(&batch).expect("traced forward");
    assert_eq!(
        out.logits.dims(),
        [cfg.horizons_s.len(), batch.pairs.len(), cfg.classes]
    );
    let mut expected_names: Vec<&String> = expected.keys().collect();
    expected_names.sort();
    let mut names: Vec<&String> = trace.keys().collect();
    names.sort();
    assert_eq!(names, expected_names, "{name}: the same intermediates");
    for (key, want) in &expected {
        let diff = max_abs_diff(&trace[key], want);
        assert!(diff <= TOLERANCE, "{name}/{key}: max |Δ| = {diff}");
    }
    // The fast path (Human Blender over the last token only) gives the same logits.
    let fast = model.forward(&batch).expect("forward");
    let diff = max_abs_diff(&fast.logits, &expected["logits"]);
    assert!(diff <= TOLERANCE, "{name}: fast logits max |Δ| = {diff}");
    // So does the training path (differentiable LayerNorm and softmax; tiny has no dropout).
    let train = model.forward_t(&batch, true).expect("training forward");
    let diff = max_abs_diff(&train.logits, &expected["logits"]);
    assert!(
        diff <= TOLERANCE,
        "{name}: training-path logits max |Δ| = {diff}"
    );
    assert_eq!(
        fast.logits.dims(),
        [cfg.horizons_s.len(), batch.pairs.len(), cfg.classes]
    );
    // Prepared for inference (transposed weight copies): every intermediate and the fast
    // path's logits still match; the training path still uses the variables.
    let prepared = model
        .prepared_for_inference()
        .expect("prepare for inference");
    assert!(prepared.is_prepared_for_inference());
    let (_, trace) = prepared.forward_traced(&batch).expect("prepared traced");
    for (key, want) in &expected {
        let diff = max_abs_diff(&trace[key], want);
        assert!(diff <= TOLERANCE, "{name}/prepared/{key}: max |Δ| = {diff}");
    }
    let fast = prepared.forward(&batch).expect("prepared forward");
    let diff = max_abs_diff(&fast.logits, &expected["logits"]);
    assert!(
        diff <= TOLERANCE,
        "{name}: prepared logits max |Δ| = {diff}"
    );
    let train = prepared.forward_t(&batch, true).expect("prepared training");
    let diff = max_abs_diff(&train.logits, &expected["logits"]);
    assert!(
        diff <= TOLERANCE,
        "{name}: prepared training logits max |Δ| = {diff}"
    );
}

#[test]
fn dual_matches_the_pytorch_reference() {
    check("dual", Variant::Dual);
}

#[test]
fn stacked_matches_the_pytorch_reference() {
    check("stacked", Variant::Stacked);
}

#[test]
fn single_matches_the_pytorch_reference() {
    check("single", Variant::Single);
}

#[test]
fn a_wrong_weight_is_detected() {
    // The comparison can fail: perturb one weight (a uniform shift of a block output would be
    // removed by the next LayerNorm, so a projection weight) and the logits move.
    let all = golden();
    let mut weights = section(&all, "dual/weights/");
    let key = "backbone.object_blender.0.value.weight";
    weights.insert(key.to_string(), (&weights[key] + 0.01).expect("perturb"));
    let model = Model::new(
        &Config::tiny(),
        VarBuilder::from_tensors(weights, DType::F32, &Device::Cpu),
    )
    .expect("model");
    let out = model
        .forward(&batch(&section(&all, "dual/input/")))
        .expect("forward");
    assert!(max_abs_diff(&out.logits, &all["dual/trace/logits"]) > TOLERANCE);
}

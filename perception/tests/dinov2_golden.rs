//! The candle DINOv2 against HF transformers' `Dinov2Model` (`scripts/make_dinov2_goldens.py`:
//! a tiny seeded random config, two seeded images at a size that needs the position
//! embeddings interpolated): preprocessing, position embeddings, embeddings, every layer's
//! output, the final LayerNorm, the encoder's patch and cls tokens, all within 1e-5.
#![cfg(feature = "model")]

use std::collections::HashMap;

use candle_core::{DType, Device, Tensor};
use candle_nn::VarBuilder;
use hoi_perception::model::dinov2::{Config, Dinov2Encoder, Model, RgbImage, preprocess, vars_of};

const GOLDEN: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/dinov2_golden.safetensors"
);
const TOLERANCE: f32 = 1e-5;

fn golden() -> HashMap<String, Tensor> {
    candle_core::safetensors::load(GOLDEN, &Device::Cpu).expect("golden file loads")
}

/// The weights, renamed by `rename`.
fn weights(
    all: &HashMap<String, Tensor>,
    rename: impl Fn(&str) -> String,
) -> HashMap<String, Tensor> {
    all.iter()
        .filter_map(|(k, v)| k.strip_prefix("weights/").map(|n| (rename(n), v.clone())))
        .collect()
}

fn max_abs_diff(a: &Tensor, b: &Tensor) -> f32 {
    assert_eq!(a.dims(), b.dims(), "shapes differ");
    (a - b)
        .expect("same shape")
        .abs()
        .expect("abs")
        .flatten_all()
        .expect("flatten")
        .max(0)
        .expect("max")
        .to_scalar::<f32>()
        .expect("scalar")
}

fn assert_close(name: &str, ours: &Tensor, golden: &Tensor) {
    let d = max_abs_diff(ours, golden);
    assert!(d <= TOLERANCE, "{name}: max |Δ| = {d:e} > {TOLERANCE:e}");
}

fn images(all: &HashMap<String, Tensor>) -> Vec<RgbImage> {
    let u8s = &all["input/image_u8"];
    let (b, h, w, _) = u8s.dims4().expect("(B, H, W, 3)");
    (0..b)
        .map(|i| RgbImage {
            width: w,
            height: h,
            data: u8s
                .get(i)
                .expect("image")
                .flatten_all()
                .expect("flat")
                .to_vec1::<u8>()
                .expect("bytes"),
        })
        .collect()
}

#[test]
fn every_intermediate_matches_hf_transformers_dinov2() {
    let all = golden();
    let vb = VarBuilder::from_tensors(weights(&all, str::to_owned), DType::F32, &Device::Cpu);
    let model = Model::new(&Config::tiny(), vb).expect("tiny model from the Hub naming");

    // Preprocessing: bilinear resize 70 × 50 → 56 × 42, ImageNet mean/std.
    let pixels: Vec<Tensor> = images(&all)
        .iter()
        .map(|im| preprocess(im, (42, 56), &Device::Cpu).expect("preprocess"))
        .collect();
    let pixels = Tensor::stack(&pixels, 0).expect("stack");
    assert_close("pixel_values", &pixels, &all["input/pixel_values"]);

    let trace = model
        .forward_traced(&all["input/pixel_values"])
        .expect("forward");
    assert_eq!(trace.grid, (3, 4));
    assert_close(
        "position_embeddings (bicubic 2×2 → 3×4)",
        &trace.position_embeddings,
        &all["trace/position_embeddings"],
    );
    assert_close("embeddings", &trace.embeddings, &all["trace/embeddings"]);
    assert_eq!(trace.hidden.len(), 2);
    for (i, h) in trace.hidden.iter().enumerate() {
        assert_close(
            &format!("hidden.{i}"),
            h,
            &all[&format!("trace/hidden.{i}")],
        );
    }
    assert_close(
        "last_hidden_state",
        &trace.last_hidden_state,
        &all["trace/last_hidden_state"],
    );
    let (patches, cls) = model
        .patch_and_cls_tokens(&all["input/pixel_values"])
        .expect("tokens");
    assert_close("pooler_output (cls)", &cls, &all["trace/pooler_output"]);
    let golden_patches = all["trace/last_hidden_state"]
        .narrow(1, 1, 12)
        .expect("patches");
    assert_close("patch tokens", &patches, &golden_patches);

    // At the config's own size the learned position embeddings are used as they are.
    let native = model
        .forward(&all["native/pixel_values"])
        .expect("native forward");
    assert_close(
        "native last_hidden_state",
        &native,
        &all["native/last_hidden_state"],
    );
}

#[test]
fn the_encoder_reads_transformers_5_names_and_a_classifier_prefix() {
    let all = golden();
    // transformers 5's module names, under `dinov2.` as Dinov2ForImageClassification saves them.
    let renamed = weights(&all, |n| {
        format!(
            "dinov2.{}",
            n.replace("attention.attention.query", "attention.q_proj")
                .replace("attention.attention.key", "attention.k_proj")
                .replace("attention.attention.value", "attention.v_proj")
                .replace("attention.output.dense", "attention.o_proj")
        )
    });
    let model =
        Model::new(&Config::tiny(), vars_of(renamed, &Device::Cpu)).expect("renamed weights");
    let encoder = Dinov2Encoder::new(model, (42, 56)).expect("encoder");
    assert_eq!(encoder.grid(), (3, 4));
    assert_eq!(encoder.dim(), 16);
    let frames = images(&all);
    let (patches, cls) = encoder.encode_frames(&frames).expect("encode");
    assert_eq!(patches.dims(), &[2, 12, 16]);
    assert_close("encoder cls", &cls, &all["trace/pooler_output"]);
    let golden_patches = all["trace/last_hidden_state"]
        .narrow(1, 1, 12)
        .expect("patches");
    assert_close("encoder patches", &patches, &golden_patches);
    let one = encoder.encode(&frames[1]).expect("one frame");
    assert_eq!(one.patches.len(), 12 * 16);
    let golden_one: Vec<f32> = golden_patches
        .get(1)
        .expect("frame 1")
        .flatten_all()
        .expect("flat")
        .to_vec1()
        .expect("vec");
    assert!(
        one.patches
            .iter()
            .zip(&golden_one)
            .all(|(a, b)| (a - b).abs() <= TOLERANCE)
    );
}

#[test]
fn a_missing_weight_is_an_error_not_a_panic() {
    let all = golden();
    let mut w = weights(&all, str::to_owned);
    w.remove("encoder.layer.1.layer_scale2.lambda1");
    let vb = VarBuilder::from_tensors(w, DType::F32, &Device::Cpu);
    let err = Model::new(&Config::tiny(), vb).expect_err("a weight is missing");
    assert!(err.to_string().contains("lambda1"), "{err}");
}

//! DINOv2 (Oquab et al., 2023) as HF transformers' `Dinov2Model` computes it: the frame encoder
//! the paper's HOI4ABOT uses (ViT-S/14 at 224 px: a 16 × 16 grid of 384-wide patch tokens and
//! a cls token per frame), for users who have its weights.
//!
//! One forward pass over images `(B, 3, H, W)` (preprocessed: [`preprocess`]):
//!
//! 1. **Patch embedding**: non-overlapping `p × p` patches (a stride-`p` convolution; pixels
//!    past the last whole patch are dropped, as the convolution drops them), row-major over
//!    the `H/p × W/p` grid; a learned cls token in front.
//! 2. **Position embeddings**: learned for the config's `image_size` grid; for another grid
//!    they are resized as HF's `interpolate_pos_encoding` does (bicubic, `align_corners =
//!    False`, no antialias, A = −0.75, border indices clamped; the cls position is kept).
//! 3. `num_hidden_layers` pre-norm blocks: `x += γ₁ · Attn(LN₁ x)`, `x += γ₂ · MLP(LN₂ x)` with
//!    layer scale γ (`layer_scale{1,2}.lambda1`), multi-head self-attention with biased
//!    Q, K, V, O, MLP `hidden → mlp_ratio · hidden → hidden` with GELU (erf), LayerNorm ε 1e-6.
//! 4. A final LayerNorm: `last_hidden_state`; its token 0 is HF's `pooler_output`.
//!
//! [`Dinov2Encoder`] turns images into what HOI4ABOT reads: the final LayerNorm's patch tokens
//! (`(T, N, D)`, DINOv2's `x_norm_patchtokens`) and cls tokens (`(T, D)`).
//!
//! Weights: safetensors in the naming of the Hub's `Dinov2Model` checkpoints
//! (`embeddings.cls_token`, `embeddings.position_embeddings`,
//! `embeddings.patch_embeddings.projection.{weight,bias}`,
//! `encoder.layer.{i}.norm1`, `….attention.attention.{query,key,value}`,
//! `….attention.output.dense`, `….layer_scale1.lambda1`, `….norm2`, `….mlp.fc1`, `….mlp.fc2`,
//! `….layer_scale2.lambda1`, `layernorm`); transformers 5's module names
//! (`….attention.{q,k,v,o}_proj`) are read as well, and a `dinov2.` prefix (the checkpoints of
//! `Dinov2ForImageClassification`) is skipped by [`Dinov2Encoder::from_safetensors`]. The
//! SwiGLU MLP of the ViT-g checkpoints and register tokens are not supported.
//!
//! Checked against `Dinov2Model` on a tiny seeded random config (`scripts/make_dinov2_goldens.py`,
//! `perception/tests/dinov2_golden.rs`): every intermediate within 1e-5.

use std::collections::HashMap;
use std::path::Path;

use candle_core::{DType, Device, Module, Tensor};
use candle_nn::{LayerNorm, Linear, VarBuilder};
use serde::Deserialize;

use crate::model::synthetic_encoder::EncodedFrame;

/// ImageNet's per-channel mean (RGB), which DINOv2 was trained with.
pub const IMAGENET_MEAN: [f32; 3] = [0.485, 0.456, 0.406];
/// ImageNet's per-channel standard deviation (RGB).
pub const IMAGENET_STD: [f32; 3] = [0.229, 0.224, 0.225];

/// What can go wrong building or running DINOv2.
#[derive(Debug, thiserror::Error)]
pub enum Dinov2Error {
    /// A tensor operation, or a weight missing or of the wrong shape.
    #[error(transparent)]
    Candle(#[from] candle_core::Error),
    /// The configuration is not one this implementation supports.
    #[error("DINOv2 config: {0}")]
    Config(String),
    /// An image's size does not fit.
    #[error("image: {0}")]
    Image(String),
    /// A `config.json` that cannot be read.
    #[error("DINOv2 config.json: {0}")]
    ConfigJson(#[from] serde_json::Error),
}

/// Hyper-parameters, with the field names (and defaults) of HF's `Dinov2Config`, so a
/// checkpoint's `config.json` deserialises into it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default)]
pub struct Config {
    /// Token width D.
    pub hidden_size: usize,
    /// Transformer blocks.
    pub num_hidden_layers: usize,
    /// Attention heads (D must be a multiple).
    pub num_attention_heads: usize,
    /// MLP hidden width as a multiple of D.
    pub mlp_ratio: f64,
    /// Patch side p (px).
    pub patch_size: usize,
    /// The square image side the position embeddings were learned for (px).
    pub image_size: usize,
    /// Input channels.
    pub num_channels: usize,
    /// LayerNorm epsilon.
    pub layer_norm_eps: f64,
    /// Whether Q, K, V have biases.
    pub qkv_bias: bool,
    /// The MLP's activation (only `gelu`, the erf form, is supported).
    pub hidden_act: String,
    /// SwiGLU MLP (ViT-g): not supported.
    pub use_swiglu_ffn: bool,
}

impl Default for Config {
    /// HF's `Dinov2Config()` defaults (ViT-B/14 at 224 px).
    fn default() -> Self {
        Self {
            hidden_size: 768,
            num_hidden_layers: 12,
            num_attention_heads: 12,
            mlp_ratio: 4.0,
            patch_size: 14,
            image_size: 224,
            num_channels: 3,
            layer_norm_eps: 1e-6,
            qkv_bias: true,
            hidden_act: "gelu".into(),
            use_swiglu_ffn: false,
        }
    }
}

impl Config {
    /// ViT-S/14 (`facebook/dinov2-small`): 384 wide, 12 blocks, 6 heads, position embeddings
    /// for 518 px (a 37 × 37 grid); ≈ 22.06 M parameters.
    pub fn vit_small_14() -> Self {
        Self {
            hidden_size: 384,
            num_hidden_layers: 12,
            num_attention_heads: 6,
            image_size: 518,
            ..Self::default()
        }
    }

    /// The golden-tensor config (`scripts/make_dinov2_goldens.py`): 16 wide, 2 blocks, 2 heads,
    /// patch 14, position embeddings for 28 px (a 2 × 2 grid).
    pub fn tiny() -> Self {
        Self {
            hidden_size: 16,
            num_hidden_layers: 2,
            num_attention_heads: 2,
            image_size: 28,
            ..Self::default()
        }
    }

    /// Reads a checkpoint's `config.json`.
    pub fn from_json(text: &str) -> Result<Self, Dinov2Error> {
        Ok(serde_json::from_str(text)?)
    }

    /// The side of the learned position-embedding grid.
    pub fn position_grid(&self) -> usize {
        self.image_size / self.patch_size
    }

    /// The MLP's hidden width (`int(hidden_size · mlp_ratio)`, as HF truncates it).
    pub fn mlp_hidden(&self) -> usize {
        (self.hidden_size as f64 * self.mlp_ratio) as usize
    }

    /// The parameters [`Model::new`] loads: HF's count less the mask token (pre-training
    /// only). ViT-S/14: 22,056,192 (HF: 22,056,576 with the 384-wide mask token).
    pub fn parameter_count(&self) -> usize {
        let (d, m, p, g) = (
            self.hidden_size,
            self.mlp_hidden(),
            self.patch_size,
            self.position_grid(),
        );
        let embeddings = d * self.num_channels * p * p + d + d + (1 + g * g) * d;
        let qkv_bias = if self.qkv_bias { 3 * d } else { 0 };
        // Two LayerNorms, Q/K/V/O, two layer scales, the MLP.
        let block = 4 * d + 4 * d * d + qkv_bias + d + 2 * d + d * m + m + m * d + d;
        embeddings + self.num_hidden_layers * block + 2 * d
    }

    fn check(&self) -> Result<(), Dinov2Error> {
        let bad = |m: String| Err(Dinov2Error::Config(m));
        if self.use_swiglu_ffn {
            return bad("the SwiGLU MLP (use_swiglu_ffn) is not supported".into());
        }
        if self.hidden_act != "gelu" {
            return bad(format!(
                "activation `{}` is not supported (only gelu)",
                self.hidden_act
            ));
        }
        if self.num_attention_heads == 0 || self.hidden_size % self.num_attention_heads != 0 {
            return bad(format!(
                "hidden_size {} is not a multiple of num_attention_heads {}",
                self.hidden_size, self.num_attention_heads
            ));
        }
        if self.patch_size == 0 || self.position_grid() == 0 {
            return bad(format!(
                "image_size {} holds no patch of {}",
                self.image_size, self.patch_size
            ));
        }
        Ok(())
    }
}

/// Every intermediate of one forward pass ([`Model::forward_traced`]).
#[derive(Debug, Clone)]
pub struct Trace {
    /// The position embeddings added, interpolated to the input's grid: `(1, 1 + N, D)`.
    pub position_embeddings: Tensor,
    /// The embeddings' output (cls + patches + positions): `(B, 1 + N, D)`.
    pub embeddings: Tensor,
    /// Each block's output, before the final LayerNorm: `(B, 1 + N, D)` each.
    pub hidden: Vec<Tensor>,
    /// The final LayerNorm's output: `(B, 1 + N, D)`.
    pub last_hidden_state: Tensor,
    /// The patch grid of the input, (rows, columns).
    pub grid: (usize, usize),
}

/// A Linear under either of two names: the Hub checkpoints' or transformers 5's.
fn linear_named(
    vb: &VarBuilder,
    (input, output): (usize, usize),
    hub: &str,
    renamed: &str,
    bias: bool,
) -> candle_core::Result<Linear> {
    let name = if vb.contains_tensor(&format!("{hub}.weight"))
        || !vb.contains_tensor(&format!("{renamed}.weight"))
    {
        hub
    } else {
        renamed
    };
    let vb = vb.pp(name);
    let weight = vb.get((output, input), "weight")?;
    let bias = if bias {
        Some(vb.get(output, "bias")?)
    } else {
        None
    };
    Ok(Linear::new(weight, bias))
}

#[derive(Debug, Clone)]
struct Block {
    norm1: LayerNorm,
    query: Linear,
    key: Linear,
    value: Linear,
    output: Linear,
    lambda1: Tensor,
    norm2: LayerNorm,
    fc1: Linear,
    fc2: Linear,
    lambda2: Tensor,
    heads: usize,
}

impl Block {
    fn new(cfg: &Config, vb: VarBuilder) -> candle_core::Result<Self> {
        let d = cfg.hidden_size;
        let eps = cfg.layer_norm_eps;
        let qkv = |hub: &str, renamed: &str| linear_named(&vb, (d, d), hub, renamed, cfg.qkv_bias);
        Ok(Self {
            norm1: candle_nn::layer_norm(d, eps, vb.pp("norm1"))?,
            query: qkv("attention.attention.query", "attention.q_proj")?,
            key: qkv("attention.attention.key", "attention.k_proj")?,
            value: qkv("attention.attention.value", "attention.v_proj")?,
            output: linear_named(
                &vb,
                (d, d),
                "attention.output.dense",
                "attention.o_proj",
                true,
            )?,
            lambda1: vb.get(d, "layer_scale1.lambda1")?,
            norm2: candle_nn::layer_norm(d, eps, vb.pp("norm2"))?,
            fc1: candle_nn::linear(d, cfg.mlp_hidden(), vb.pp("mlp.fc1"))?,
            fc2: candle_nn::linear(cfg.mlp_hidden(), d, vb.pp("mlp.fc2"))?,
            lambda2: vb.get(d, "layer_scale2.lambda1")?,
            heads: cfg.num_attention_heads,
        })
    }

    /// Multi-head self-attention over `x` `(B, L, D)`.
    fn attention(&self, x: &Tensor) -> candle_core::Result<Tensor> {
        let (b, l, d) = x.dims3()?;
        let hd = d / self.heads;
        let split = |t: Tensor| -> candle_core::Result<Tensor> {
            t.reshape((b, l, self.heads, hd))?
                .transpose(1, 2)?
                .contiguous()
        };
        let q = split(self.query.forward(x)?)?;
        let k = split(self.key.forward(x)?)?;
        let v = split(self.value.forward(x)?)?;
        let scores = (q.matmul(&k.transpose(2, 3)?.contiguous()?)? * (hd as f64).powf(-0.5))?;
        let weights = candle_nn::ops::softmax_last_dim(&scores)?;
        let out = weights.matmul(&v)?.transpose(1, 2)?.reshape((b, l, d))?;
        self.output.forward(&out)
    }

    fn forward(&self, x: &Tensor) -> candle_core::Result<Tensor> {
        let a = self.attention(&self.norm1.forward(x)?)?;
        let x = (x + a.broadcast_mul(&self.lambda1)?)?;
        let m = self
            .fc2
            .forward(&self.fc1.forward(&self.norm2.forward(&x)?)?.gelu_erf()?)?;
        x + m.broadcast_mul(&self.lambda2)?
    }
}

/// The DINOv2 backbone ([module docs](self)).
#[derive(Debug, Clone)]
pub struct Model {
    cfg: Config,
    /// Patch projection as a matrix `(D, C · p · p)`.
    patch_weight: Tensor,
    patch_bias: Tensor,
    cls_token: Tensor,
    /// `(1 + G², D)` for the learned `G × G` grid.
    position_embeddings: Tensor,
    blocks: Vec<Block>,
    layernorm: LayerNorm,
}

impl Model {
    /// The model of `cfg` with the weights under `vb` (names: [module docs](self)).
    pub fn new(cfg: &Config, vb: VarBuilder) -> Result<Self, Dinov2Error> {
        cfg.check()?;
        let d = cfg.hidden_size;
        let p = cfg.patch_size;
        let g = cfg.position_grid();
        let emb = vb.pp("embeddings");
        let patch_weight = emb
            .get(
                (d, cfg.num_channels, p, p),
                "patch_embeddings.projection.weight",
            )?
            .reshape((d, cfg.num_channels * p * p))?;
        let patch_bias = emb.get(d, "patch_embeddings.projection.bias")?;
        let cls_token = emb.get((1, 1, d), "cls_token")?.reshape(d)?;
        let position_embeddings = emb
            .get((1, 1 + g * g, d), "position_embeddings")?
            .reshape((1 + g * g, d))?;
        let blocks = (0..cfg.num_hidden_layers)
            .map(|i| Block::new(cfg, vb.pp(format!("encoder.layer.{i}"))))
            .collect::<candle_core::Result<Vec<_>>>()?;
        let layernorm = candle_nn::layer_norm(d, cfg.layer_norm_eps, vb.pp("layernorm"))?;
        Ok(Self {
            cfg: cfg.clone(),
            patch_weight,
            patch_bias,
            cls_token,
            position_embeddings,
            blocks,
            layernorm,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &Config {
        &self.cfg
    }

    /// The patch grid (rows, columns) of an `height × width` input.
    pub fn grid_for(&self, height: usize, width: usize) -> (usize, usize) {
        (height / self.cfg.patch_size, width / self.cfg.patch_size)
    }

    /// The position embeddings for a `rows × columns` grid: `(1 + rows · columns, D)`, the
    /// learned ones when the grid is the learned one, else bicubically interpolated.
    pub fn position_embeddings(&self, rows: usize, columns: usize) -> Result<Tensor, Dinov2Error> {
        let g = self.cfg.position_grid();
        if (rows, columns) == (g, g) {
            return Ok(self.position_embeddings.clone());
        }
        let d = self.cfg.hidden_size;
        let cls = self.position_embeddings.narrow(0, 0, 1)?;
        let grid: Vec<f32> = self
            .position_embeddings
            .narrow(0, 1, g * g)?
            .flatten_all()?
            .to_vec1()?;
        let resized = bicubic_resize(&grid, (g, g), d, (rows, columns));
        let patches = Tensor::from_vec(resized, (rows * columns, d), cls.device())?;
        Ok(Tensor::cat(&[&cls, &patches], 0)?)
    }

    /// Patch embedding + cls token + position embeddings; returns them with the grid and
    /// the position embeddings used.
    fn embed(&self, pixels: &Tensor) -> Result<(Tensor, Tensor, (usize, usize)), Dinov2Error> {
        let (b, c, h, w) = pixels.dims4()?;
        let p = self.cfg.patch_size;
        if c != self.cfg.num_channels {
            return Err(Dinov2Error::Image(format!(
                "{c} channels, the model expects {}",
                self.cfg.num_channels
            )));
        }
        let (rows, cols) = self.grid_for(h, w);
        if rows == 0 || cols == 0 {
            return Err(Dinov2Error::Image(format!(
                "{h} × {w} px holds no {p} × {p} patch"
            )));
        }
        let d = self.cfg.hidden_size;
        // (B, C, rows·p, cols·p) → (B, rows, cols, C, p, p) → (B, N, C·p·p).
        let patches = pixels
            .narrow(2, 0, rows * p)?
            .narrow(3, 0, cols * p)?
            .reshape((b, c, rows, p, cols, p))?
            .permute((0, 2, 4, 1, 3, 5))?
            .contiguous()?
            .reshape((b, rows * cols, c * p * p))?;
        let tokens = patches
            .broadcast_matmul(&self.patch_weight.t()?)?
            .broadcast_add(&self.patch_bias)?;
        let cls = self.cls_token.reshape((1, 1, d))?.repeat((b, 1, 1))?;
        let pos = self.position_embeddings(rows, cols)?.unsqueeze(0)?;
        let x = Tensor::cat(&[&cls, &tokens], 1)?.broadcast_add(&pos)?;
        Ok((x, pos, (rows, cols)))
    }

    /// `last_hidden_state` `(B, 1 + N, D)` for preprocessed images `(B, C, H, W)`.
    pub fn forward(&self, pixels: &Tensor) -> Result<Tensor, Dinov2Error> {
        let (mut x, _, _) = self.embed(pixels)?;
        for block in &self.blocks {
            x = block.forward(&x)?;
        }
        Ok(self.layernorm.forward(&x)?)
    }

    /// [`Model::forward`] keeping every intermediate.
    pub fn forward_traced(&self, pixels: &Tensor) -> Result<Trace, Dinov2Error> {
        let (embeddings, position_embeddings, grid) = self.embed(pixels)?;
        let mut hidden = Vec::with_capacity(self.blocks.len());
        let mut x = embeddings.clone();
        for block in &self.blocks {
            x = block.forward(&x)?;
            hidden.push(x.clone());
        }
        let last_hidden_state = self.layernorm.forward(&x)?;
        Ok(Trace {
            position_embeddings,
            embeddings,
            hidden,
            last_hidden_state,
            grid,
        })
    }

    /// The final patch tokens `(B, N, D)` (row-major over the grid) and cls tokens `(B, D)`.
    pub fn patch_and_cls_tokens(&self, pixels: &Tensor) -> Result<(Tensor, Tensor), Dinov2Error> {
        let out = self.forward(pixels)?;
        let n = out.dim(1)? - 1;
        Ok((out.narrow(1, 1, n)?, out.narrow(1, 0, 1)?.squeeze(1)?))
    }
}

/// PyTorch's `interpolate(mode="bicubic", align_corners=False)` of a row-major
/// `(rows, columns, channels)` grid to `(out_rows, out_columns, channels)`: the source
/// coordinate of output index `i` is `(i + 0.5) · in/out − 0.5`, the four taps around it are
/// clamped to the border and weighted by Keys' cubic with A = −0.75.
pub fn bicubic_resize(
    grid: &[f32],
    (rows, columns): (usize, usize),
    channels: usize,
    (out_rows, out_columns): (usize, usize),
) -> Vec<f32> {
    const A: f32 = -0.75;
    let near = |x: f32| ((A + 2.0) * x - (A + 3.0)) * x * x + 1.0;
    let far = |x: f32| ((A * x - 5.0 * A) * x + 8.0 * A) * x - 4.0 * A;
    // For each output index: the four clamped source indices and their weights.
    let taps = |input: usize, output: usize| -> Vec<([usize; 4], [f32; 4])> {
        let scale = input as f32 / output as f32;
        (0..output)
            .map(|i| {
                let real = scale * (i as f32 + 0.5) - 0.5;
                let floor = real.floor();
                let t = real - floor;
                let base = floor as i64;
                let index = |k: i64| (base + k).clamp(0, input as i64 - 1) as usize;
                (
                    [index(-1), index(0), index(1), index(2)],
                    [far(t + 1.0), near(t), near(1.0 - t), far(2.0 - t)],
                )
            })
            .collect()
    };
    let (ty, tx) = (taps(rows, out_rows), taps(columns, out_columns));
    let mut out = vec![0f32; out_rows * out_columns * channels];
    for (oy, (ys, wy)) in ty.iter().enumerate() {
        for (ox, (xs, wx)) in tx.iter().enumerate() {
            let o = (oy * out_columns + ox) * channels;
            for ch in 0..channels {
                let at = |y: usize, x: usize| grid[(y * columns + x) * channels + ch];
                let row = |y: usize| {
                    at(y, xs[0]) * wx[0]
                        + at(y, xs[1]) * wx[1]
                        + at(y, xs[2]) * wx[2]
                        + at(y, xs[3]) * wx[3]
                };
                out[o + ch] = row(ys[0]) * wy[0]
                    + row(ys[1]) * wy[1]
                    + row(ys[2]) * wy[2]
                    + row(ys[3]) * wy[3];
            }
        }
    }
    out
}

/// An 8-bit RGB image, row-major, 3 bytes per pixel.
#[derive(Debug, Clone, PartialEq)]
pub struct RgbImage {
    /// Width (px).
    pub width: usize,
    /// Height (px).
    pub height: usize,
    /// `height · width · 3` bytes, R, G, B per pixel.
    pub data: Vec<u8>,
}

/// The model's input for one image: resized to `height × width` by bilinear interpolation
/// (PyTorch's `interpolate(mode="bilinear", align_corners=False, antialias=False)`), scaled to
/// [0, 1] and normalised with ImageNet's mean and std per channel: `(3, height, width)`.
///
/// CHOICE: the whole frame is resized (no centre crop, the aspect ratio not kept), so that the
/// patch grid covers the image the boxes are normalised to; HF's `BitImageProcessor` instead
/// resizes the short side to 256 with PIL's bicubic filter and crops 224.
pub fn preprocess(
    image: &RgbImage,
    (height, width): (usize, usize),
    device: &Device,
) -> Result<Tensor, Dinov2Error> {
    let (h, w) = (image.height, image.width);
    if h == 0 || w == 0 || height == 0 || width == 0 || image.data.len() != h * w * 3 {
        return Err(Dinov2Error::Image(format!(
            "{} bytes for a {w} × {h} RGB image, resized to {width} × {height}",
            image.data.len()
        )));
    }
    // Source index and weight pairs along one axis (PyTorch's linear rule, clamped at 0).
    let linear = |input: usize, output: usize| -> Vec<(usize, usize, f32)> {
        let scale = input as f32 / output as f32;
        (0..output)
            .map(|i| {
                let real = (scale * (i as f32 + 0.5) - 0.5).max(0.0);
                let i0 = real as usize;
                let i1 = if i0 + 1 < input { i0 + 1 } else { i0 };
                (i0, i1, real - i0 as f32)
            })
            .collect()
    };
    let (ly, lx) = (linear(h, height), linear(w, width));
    let mut out = vec![0f32; 3 * height * width];
    for c in 0..3 {
        let at = |y: usize, x: usize| f32::from(image.data[(y * w + x) * 3 + c]);
        for (oy, &(y0, y1, fy)) in ly.iter().enumerate() {
            for (ox, &(x0, x1, fx)) in lx.iter().enumerate() {
                let v = (1.0 - fy) * ((1.0 - fx) * at(y0, x0) + fx * at(y0, x1))
                    + fy * ((1.0 - fx) * at(y1, x0) + fx * at(y1, x1));
                out[(c * height + oy) * width + ox] =
                    (v / 255.0 - IMAGENET_MEAN[c]) / IMAGENET_STD[c];
            }
        }
    }
    Ok(Tensor::from_vec(out, (3, height, width), device)?)
}

/// DINOv2 as HOI4ABOT's frame encoder: frames in, the final LayerNorm's patch tokens and cls
/// token per frame out (the paper: ViT-S/14 at 224 px → 16 × 16 × 384 and 384).
#[derive(Debug, Clone)]
pub struct Dinov2Encoder {
    model: Model,
    input_size: (usize, usize),
}

impl Dinov2Encoder {
    /// The paper's input size, 224 × 224 px (a 16 × 16 grid with patch 14).
    pub const PAPER_INPUT: (usize, usize) = (224, 224);

    /// An encoder over `model` resizing every frame to `input_size` (height, width; px).
    pub fn new(model: Model, input_size: (usize, usize)) -> Result<Self, Dinov2Error> {
        let (rows, cols) = model.grid_for(input_size.0, input_size.1);
        if rows == 0 || cols == 0 {
            return Err(Dinov2Error::Image(format!(
                "an input of {} × {} px holds no patch",
                input_size.1, input_size.0
            )));
        }
        Ok(Self { model, input_size })
    }

    /// Loads `cfg`'s weights from a safetensors file in the Hub's `Dinov2Model` naming
    /// (a leading `dinov2.` is skipped), onto `device` in f32.
    pub fn from_safetensors(
        path: &Path,
        cfg: &Config,
        input_size: (usize, usize),
        device: &Device,
    ) -> Result<Self, Dinov2Error> {
        let tensors = candle_core::safetensors::load(path, device)?;
        Self::new(Model::new(cfg, vars_of(tensors, device))?, input_size)
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The patch grid (rows, columns).
    pub fn grid(&self) -> (usize, usize) {
        self.model.grid_for(self.input_size.0, self.input_size.1)
    }

    /// Token width.
    pub fn dim(&self) -> usize {
        self.model.cfg.hidden_size
    }

    /// Patch tokens `(T, N, D)` and cls tokens `(T, D)` of `frames` (one batch), as
    /// [`crate::model::PairBatch`] takes them per clip.
    pub fn encode_frames(&self, frames: &[RgbImage]) -> Result<(Tensor, Tensor), Dinov2Error> {
        let device = self.model.cls_token.device();
        let pixels = frames
            .iter()
            .map(|f| preprocess(f, self.input_size, device))
            .collect::<Result<Vec<_>, _>>()?;
        let pixels = Tensor::stack(&pixels, 0)?;
        self.model.patch_and_cls_tokens(&pixels)
    }

    /// The tokens of one frame, as the synthetic encoder gives them.
    pub fn encode(&self, frame: &RgbImage) -> Result<EncodedFrame, Dinov2Error> {
        let (patches, cls) = self.encode_frames(std::slice::from_ref(frame))?;
        Ok(EncodedFrame {
            patches: patches.flatten_all()?.to_vec1()?,
            cls: cls.flatten_all()?.to_vec1()?,
        })
    }
}

/// A VarBuilder over loaded tensors, skipping a `dinov2.` prefix when the file has one.
pub fn vars_of(tensors: HashMap<String, Tensor>, device: &Device) -> VarBuilder<'static> {
    let prefixed = !tensors.contains_key("embeddings.cls_token")
        && tensors.contains_key("dinov2.embeddings.cls_token");
    let vb = VarBuilder::from_tensors(tensors, DType::F32, device);
    if prefixed { vb.pp("dinov2") } else { vb }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bicubic_resize_to_the_same_size_is_the_identity_and_keeps_constants() {
        let grid: Vec<f32> = (0..2 * 3 * 2).map(|i| i as f32 * 0.5 - 1.0).collect();
        assert_eq!(bicubic_resize(&grid, (2, 3), 2, (2, 3)), grid);
        let constant = vec![0.25f32; 4 * 4];
        for v in bicubic_resize(&constant, (4, 4), 1, (7, 3)) {
            assert!((v - 0.25).abs() < 1e-6);
        }
    }

    #[test]
    fn the_presets_are_valid_and_unsupported_configs_are_refused() {
        assert!(Config::vit_small_14().check().is_ok());
        assert_eq!(Config::vit_small_14().position_grid(), 37);
        assert_eq!(Config::tiny().mlp_hidden(), 64);
        let swiglu = Config {
            use_swiglu_ffn: true,
            ..Config::tiny()
        };
        assert!(matches!(swiglu.check(), Err(Dinov2Error::Config(_))));
        let json = r#"{"hidden_size": 384, "num_attention_heads": 6, "image_size": 518, "model_type": "dinov2"}"#;
        assert_eq!(Config::from_json(json).unwrap(), Config::vit_small_14());
    }

    #[test]
    fn vit_small_14_loads_22_056_192_parameters() {
        let cfg = Config::vit_small_14();
        assert_eq!(cfg.parameter_count(), 22_056_192);
        let varmap = candle_nn::VarMap::new();
        let vb = VarBuilder::from_varmap(&varmap, DType::F32, &Device::Cpu);
        let model = Model::new(&cfg, vb).unwrap();
        let loaded: usize = varmap.all_vars().iter().map(|v| v.elem_count()).sum();
        assert_eq!(loaded, cfg.parameter_count());
        // At the paper's 224 px the 37 × 37 position grid is interpolated to 16 × 16.
        assert_eq!(model.grid_for(224, 224), (16, 16));
        assert_eq!(
            model.position_embeddings(16, 16).unwrap().dims(),
            &[257, 384]
        );
    }

    #[test]
    fn preprocessing_refuses_a_buffer_of_the_wrong_size() {
        let image = RgbImage {
            width: 4,
            height: 4,
            data: vec![0; 10],
        };
        assert!(preprocess(&image, (28, 28), &Device::Cpu).is_err());
    }
}

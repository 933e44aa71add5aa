//! HOI4ABOT (Mascaro et al., CoRL 2023): detect and anticipate human–object interactions
//! from a short window of frame features.
//!
//! One forward pass, for P human–object pairs over T frames (newest last):
//!
//! 1. **Patch Merger** (no parameters): for every box, the fraction of each patch of the
//!    frame encoder's grid that the box covers (= 2-D average pooling of the box's binary
//!    mask), normalised to sum 1 → patch weights W (E, T, N).
//! 2. Per-entity visual feature `e = Wᵀ E` from the patch tokens E (T, N, D).
//! 3. **Box embedding**: corners in [0, 1], random Fourier features
//!    `[sin 2π(2c−1)G, cos 2π(2c−1)G]` with a fixed Gaussian G (2, F) (a buffer, not a
//!    parameter), both corners concatenated and merged by a Linear(4F → D).
//! 4. Frame token = `[box embedding, visual feature]` (width 2D).
//! 5. Human window `[q, Linear(mean_t cls), human tokens…]` (T + 2 tokens), object window
//!    `[Linear(semantic vector), object tokens…]` (T + 1 tokens), each plus a sinusoidal
//!    encoding of its token index.
//! 6. **Object Blender**: `depth` pre-norm cross-attention blocks, the object window attending
//!    to the human window (whose keys and values are computed once per human, not per pair).
//! 7. **Human Blender**: `depth` blocks, the human window attending to the blended object
//!    window.
//! 8. The last human token (the newest frame) → LayerNorm → one Linear head per horizon
//!    (**Hydra**, τ ∈ {0, 1, 3, 5} s) → logits; [`Output::probabilities`] applies the sigmoid.
//!
//! Because a blender block has no self-attention, every query token is updated on its own:
//! the classified last human token depends only on itself and the blended object window, so
//! [`Model::forward`] runs the Human Blender for that one token. [`Model::forward_traced`]
//! runs the full human window (for golden tensors) and gives the same logits.
//!
//! Inference (not training) also folds projections into the short side of each attention:
//! the Object Blender's query and output projections into the human window's 8 keys/values
//! per head (per human), the Human Blender's key and value projections into its one query
//! token per pair — the same function with ≈ 27 % fewer multiply-adds at the paper's sizes.
//!
//! Variables are named `backbone.…` (trained with the τ = 0 head, then frozen),
//! `heads.{i}.…` (one per horizon) and `buffers.…` (fixed, never trained); see
//! [`trainable_vars`].

use std::collections::BTreeMap;

use candle_core::{D, DType, Device, Module, Tensor, Var};
use candle_nn::{Init, Linear, VarBuilder, VarMap};

/// The prediction horizons of the paper's Hydra heads, in seconds.
pub const HORIZONS_S: [f32; 4] = [0.0, 1.0, 3.0, 5.0];

/// How the human and object windows are combined.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    /// The paper's model: Object Blender, then Human Blender (cross-attention).
    Dual,
    /// One self-attention transformer over both windows stacked along the feature axis
    /// (width 2 × blender width); the object window gets a learned leading token so both have
    /// T + 2 tokens.
    Stacked,
    /// The Human Blender alone: the human window attends to the (unblended) object window.
    /// Without self-attention the window's `q` and cls tokens never reach the classified last
    /// token, so in this variant they are inert (kept for a uniform weights layout).
    Single,
}

/// Model hyper-parameters. The blender width is twice `feature_dim` (a frame token is a box
/// embedding and a visual feature side by side).
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// How the windows are combined.
    pub variant: Variant,
    /// Width D of the frame encoder's patch and cls tokens, and of the box embedding.
    pub feature_dim: usize,
    /// The frame encoder's patch grid, (rows, columns); patch tokens are row-major.
    pub patch_grid: (usize, usize),
    /// Number F of random Fourier frequencies per box corner (G is 2 × F).
    pub fourier_features: usize,
    /// Standard deviation of the Fourier Gaussian G at initialisation.
    pub fourier_scale: f64,
    /// Blocks in each blender (Dual, Single) or in the stacked transformer (Stacked).
    pub depth: usize,
    /// Attention heads.
    pub heads: usize,
    /// MLP hidden width as a multiple of the block width.
    pub mlp_ratio: usize,
    /// Width of an object class's semantic vector (CLIP text feature or a seeded vector).
    pub semantic_dim: usize,
    /// Number of interaction classes C per head.
    pub classes: usize,
    /// One head per horizon, in seconds (the paper: 0, 1, 3, 5).
    pub horizons_s: Vec<f32>,
    /// LayerNorm epsilon.
    pub layer_norm_eps: f64,
    /// Dropout probability used by [`Model::forward_t`] when training.
    pub dropout: f32,
}

impl Config {
    /// The paper's configuration: DINOv2 ViT-S/14 features (384-d, 16 × 16 patches at
    /// 224 px), blender width 768, depth 4, 8 heads, MLP × 4, 768-d CLIP semantics, VidHOI's
    /// 50 predicates, four horizons. 58,052,936 trainable parameters (Dual):
    ///
    /// | part | parameters |
    /// |---|---|
    /// | box Linear(768 → 384) | 295,296 |
    /// | q | 768 |
    /// | cls Linear(384 → 768) | 295,680 |
    /// | semantic Linear(768 → 768) | 590,592 |
    /// | 8 blocks × (2 × LayerNorm before attention + Q, K, V, O with biases + LayerNorm + MLP 768 → 3072 → 768) | 8 × 7,089,408 = 56,715,264 |
    /// | final LayerNorm | 1,536 |
    /// | 4 heads Linear(768 → 50) | 153,800 |
    /// | total | 58,052,936 |
    ///
    /// The Fourier Gaussian G (2 × 192) is a fixed buffer and not counted.
    pub fn paper() -> Self {
        Self {
            variant: Variant::Dual,
            feature_dim: 384,
            patch_grid: (16, 16),
            fourier_features: 192,
            fourier_scale: 1.0,
            depth: 4,
            heads: 8,
            mlp_ratio: 4,
            semantic_dim: 768,
            classes: 50,
            horizons_s: HORIZONS_S.to_vec(),
            layer_norm_eps: 1e-5,
            dropout: 0.1,
        }
    }

    /// The preset trained here on simulated episodes: 64-d synthetic frame features on a
    /// 16 × 16 grid, blender width 128, depth 2, 4 heads, 32-d seeded semantics.
    pub fn small() -> Self {
        Self {
            variant: Variant::Dual,
            feature_dim: 64,
            patch_grid: (16, 16),
            fourier_features: 32,
            fourier_scale: 1.0,
            depth: 2,
            heads: 4,
            mlp_ratio: 4,
            semantic_dim: 32,
            classes: 50,
            horizons_s: HORIZONS_S.to_vec(),
            layer_norm_eps: 1e-5,
            dropout: 0.1,
        }
    }

    /// A tiny configuration for golden tensors and CI (8-d features on a 4 × 4 grid,
    /// width 16, depth 2, 2 heads, 3 classes).
    pub fn tiny() -> Self {
        Self {
            variant: Variant::Dual,
            feature_dim: 8,
            patch_grid: (4, 4),
            fourier_features: 4,
            fourier_scale: 1.0,
            depth: 2,
            heads: 2,
            mlp_ratio: 2,
            semantic_dim: 6,
            classes: 3,
            horizons_s: HORIZONS_S.to_vec(),
            layer_norm_eps: 1e-5,
            dropout: 0.0,
        }
    }

    /// A preset by name: `paper`, `small` or `tiny`.
    pub fn by_name(name: &str) -> Option<Self> {
        match name {
            "paper" => Some(Self::paper()),
            "small" => Some(Self::small()),
            "tiny" => Some(Self::tiny()),
            _ => None,
        }
    }

    /// The same configuration with another variant.
    pub fn with_variant(mut self, variant: Variant) -> Self {
        self.variant = variant;
        self
    }

    /// Width of a frame token and of the Dual/Single blenders (2 × `feature_dim`).
    pub fn width(&self) -> usize {
        2 * self.feature_dim
    }

    /// Width of the transformer blocks: `width()`, doubled for Stacked.
    pub fn block_width(&self) -> usize {
        match self.variant {
            Variant::Stacked => 2 * self.width(),
            Variant::Dual | Variant::Single => self.width(),
        }
    }

    /// Patches per frame (rows × columns).
    pub fn patches(&self) -> usize {
        self.patch_grid.0 * self.patch_grid.1
    }

    /// Trainable parameters (buffers excluded), from the shapes alone.
    pub fn parameter_count(&self) -> usize {
        let f = self.feature_dim;
        let w = self.width();
        let linear = |i: usize, o: usize| i * o + o;
        let ln = |d: usize| 2 * d;
        let embed =
            linear(4 * self.fourier_features, f) + w + linear(f, w) + linear(self.semantic_dim, w);
        let b = self.block_width();
        let mlp = linear(b, self.mlp_ratio * b) + linear(self.mlp_ratio * b, b);
        let (blocks, block) = match self.variant {
            Variant::Dual => (2 * self.depth, 2 * ln(b) + 4 * linear(b, b) + ln(b) + mlp),
            Variant::Single => (self.depth, 2 * ln(b) + 4 * linear(b, b) + ln(b) + mlp),
            Variant::Stacked => (self.depth, ln(b) + 4 * linear(b, b) + ln(b) + mlp),
        };
        let object_query = if self.variant == Variant::Stacked {
            w
        } else {
            0
        };
        embed
            + object_query
            + blocks * block
            + ln(b)
            + self.horizons_s.len() * linear(b, self.classes)
    }

    fn validate(&self) -> Result<()> {
        let bad = |why: String| Err(ModelError::InvalidConfig(why));
        if self.feature_dim == 0 || self.depth == 0 || self.heads == 0 || self.classes == 0 {
            return bad("feature_dim, depth, heads and classes must be positive".into());
        }
        if self.block_width() % self.heads != 0 {
            return bad(format!(
                "block width {} is not a multiple of {} heads",
                self.block_width(),
                self.heads
            ));
        }
        if self.block_width() % 2 != 0 {
            return bad("the sinusoidal encoding needs an even width".into());
        }
        if self.patches() == 0 || self.fourier_features == 0 || self.semantic_dim == 0 {
            return bad("patch grid, Fourier features and semantic width must be positive".into());
        }
        if self.horizons_s.is_empty() {
            return bad("at least one horizon (head) is needed".into());
        }
        if !(0.0..1.0).contains(&self.dropout) {
            return bad(format!("dropout {} is not in [0, 1)", self.dropout));
        }
        Ok(())
    }
}

/// What can go wrong building or running the model.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// A tensor operation failed (shapes, missing weights, …).
    #[error("tensor operation failed: {0}")]
    Tensor(#[from] candle_core::Error),
    /// The configuration is not usable.
    #[error("invalid model configuration: {0}")]
    InvalidConfig(String),
    /// The input batch does not fit the configuration or is inconsistent.
    #[error("invalid model input: {0}")]
    InvalidInput(String),
}

type Result<T> = std::result::Result<T, ModelError>;

/// One human–object pair: indices into [`PairBatch`]'s humans and objects (same clip).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Pair {
    /// Index of the human (row of `human_boxes`).
    pub human: usize,
    /// Index of the object (row of `object_boxes`).
    pub object: usize,
}

/// The model's input: B clips of T frames, their humans and objects, and the pairs to score.
///
/// Boxes are `(x1, y1, x2, y2)` normalised to [0, 1] by the image width and height; a box
/// that covers no patch (e.g. an entity absent from a frame, all zeros) gives a zero visual
/// feature for that frame.
#[derive(Debug, Clone)]
pub struct PairBatch {
    /// Patch tokens E, (B, T, N, D), row-major over the patch grid, newest frame last.
    pub patch_tokens: Tensor,
    /// cls tokens, (B, T, D).
    pub cls_tokens: Tensor,
    /// Human boxes, (H, T, 4).
    pub human_boxes: Tensor,
    /// The clip (0..B) each human belongs to, H entries.
    pub human_clips: Vec<usize>,
    /// Object boxes, (O, T, 4).
    pub object_boxes: Tensor,
    /// Object class semantic vectors, (O, S).
    pub object_semantics: Tensor,
    /// The clip each object belongs to, O entries.
    pub object_clips: Vec<usize>,
    /// The pairs to score, P entries; a pair's human and object are in the same clip.
    pub pairs: Vec<Pair>,
}

impl PairBatch {
    /// A batch of one clip: every human paired with every object (human-major order).
    pub fn single_clip(
        patch_tokens: Tensor,
        cls_tokens: Tensor,
        human_boxes: Tensor,
        object_boxes: Tensor,
        object_semantics: Tensor,
    ) -> Result<Self> {
        let patch_tokens = patch_tokens.unsqueeze(0)?;
        let cls_tokens = cls_tokens.unsqueeze(0)?;
        let humans = human_boxes.dim(0)?;
        let objects = object_boxes.dim(0)?;
        let pairs = (0..humans)
            .flat_map(|human| (0..objects).map(move |object| Pair { human, object }))
            .collect();
        Ok(Self {
            patch_tokens,
            cls_tokens,
            human_boxes,
            human_clips: vec![0; humans],
            object_boxes,
            object_semantics,
            object_clips: vec![0; objects],
            pairs,
        })
    }

    /// Frames per clip (T).
    pub fn frames(&self) -> Result<usize> {
        Ok(self.patch_tokens.dim(1)?)
    }

    fn validate(&self, cfg: &Config) -> Result<()> {
        let bad = |why: String| Err(ModelError::InvalidInput(why));
        let (b, t, n, d) = self.patch_tokens.dims4()?;
        if n != cfg.patches() || d != cfg.feature_dim {
            return bad(format!(
                "patch tokens are ({b}, {t}, {n}, {d}); the model expects N = {} patches of D = {}",
                cfg.patches(),
                cfg.feature_dim
            ));
        }
        if t == 0 {
            return bad("a clip needs at least one frame".into());
        }
        if self.cls_tokens.dims() != [b, t, d] {
            return bad(format!(
                "cls tokens are {:?}, expected ({b}, {t}, {d})",
                self.cls_tokens.dims()
            ));
        }
        let humans = self.human_clips.len();
        let objects = self.object_clips.len();
        if self.human_boxes.dims() != [humans, t, 4] {
            return bad(format!(
                "human boxes are {:?}, expected ({humans}, {t}, 4)",
                self.human_boxes.dims()
            ));
        }
        if self.object_boxes.dims() != [objects, t, 4] {
            return bad(format!(
                "object boxes are {:?}, expected ({objects}, {t}, 4)",
                self.object_boxes.dims()
            ));
        }
        if self.object_semantics.dims() != [objects, cfg.semantic_dim] {
            return bad(format!(
                "object semantics are {:?}, expected ({objects}, {})",
                self.object_semantics.dims(),
                cfg.semantic_dim
            ));
        }
        if let Some(c) = self
            .human_clips
            .iter()
            .chain(&self.object_clips)
            .find(|&&c| c >= b)
        {
            return bad(format!("clip index {c} out of range (B = {b})"));
        }
        for p in &self.pairs {
            if p.human >= humans || p.object >= objects {
                return bad(format!(
                    "pair {p:?} out of range ({humans} humans, {objects} objects)"
                ));
            }
            if self.human_clips[p.human] != self.object_clips[p.object] {
                return bad(format!("pair {p:?} joins two clips"));
            }
        }
        Ok(())
    }
}

/// The model's result for a [`PairBatch`].
#[derive(Debug, Clone)]
pub struct Output {
    /// Interaction logits, (heads, P, C); head i predicts at `Config::horizons_s[i]`.
    pub logits: Tensor,
}

impl Output {
    /// Per-interaction probabilities (sigmoid of the logits), (heads, P, C).
    pub fn probabilities(&self) -> Result<Tensor> {
        Ok(candle_nn::ops::sigmoid(&self.logits)?)
    }
}

/// Named intermediate tensors of one forward pass ([`Model::forward_traced`]).
///
/// Keys (Dual): `human_patch_weights` (H, T, N), `object_patch_weights` (O, T, N),
/// `human_features`/`object_features` (E, T, D), `human_box_embedding`/`object_box_embedding`
/// (E, T, D), `human_window` (H, T+2, W), `object_window` (O, T+1, W), `blended_object_window`
/// (P, T+1, W), `blended_human_window` (P, T+2, W), `last_token` (P, W), `logits`
/// (heads, P, C). Stacked has `stacked_window`/`blended_stacked_window` (P, T+2, 2W) instead of
/// the blended windows; Single has no `blended_object_window`.
pub type Trace = BTreeMap<String, Tensor>;

/// Which part of the model a variable belongs to (by its name).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarRole {
    /// Everything up to the final LayerNorm (trained with the τ = 0 head).
    Backbone,
    /// The Linear head for horizon index i.
    Head(usize),
    /// A fixed buffer (the Fourier Gaussian): never trained.
    Buffer,
    /// A name this model does not use.
    Unknown,
}

/// The role of a variable name of this model.
pub fn var_role(name: &str) -> VarRole {
    if name.starts_with("backbone.") {
        VarRole::Backbone
    } else if name.starts_with("buffers.") {
        VarRole::Buffer
    } else if let Some(rest) = name.strip_prefix("heads.") {
        rest.split('.')
            .next()
            .and_then(|i| i.parse().ok())
            .map_or(VarRole::Unknown, VarRole::Head)
    } else {
        VarRole::Unknown
    }
}

/// The Hydra training stages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrainStage {
    /// Stage 1: the backbone and the τ = 0 head (head 0).
    Detection,
    /// Stage 2: the heads for τ > 0 (heads 1…), backbone frozen.
    Anticipation,
    /// Everything but buffers (no Hydra staging).
    All,
}

/// The variables of `varmap` that `stage` trains, in name order (buffers never).
pub fn trainable_vars(varmap: &VarMap, stage: TrainStage) -> Vec<Var> {
    let data = varmap
        .data()
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let mut named: Vec<(&String, &Var)> = data
        .iter()
        .filter(|(name, _)| {
            let role = var_role(name);
            match stage {
                TrainStage::Detection => matches!(role, VarRole::Backbone | VarRole::Head(0)),
                TrainStage::Anticipation => matches!(role, VarRole::Head(i) if i > 0),
                TrainStage::All => matches!(role, VarRole::Backbone | VarRole::Head(_)),
            }
        })
        .collect();
    named.sort_by(|a, b| a.0.cmp(b.0));
    named.into_iter().map(|(_, v)| v.clone()).collect()
}

/// LayerNorm with weight and bias; the differentiable (slow) path when training, candle's
/// fused kernel otherwise.
#[derive(Debug, Clone)]
struct Norm {
    weight: Tensor,
    bias: Tensor,
    eps: f64,
}

impl Norm {
    fn new(dim: usize, eps: f64, vb: VarBuilder) -> Result<Self> {
        Ok(Self {
            weight: vb.get_with_hints(dim, "weight", Init::Const(1.0))?,
            bias: vb.get_with_hints(dim, "bias", Init::Const(0.0))?,
            eps,
        })
    }

    fn forward(&self, x: &Tensor, train: bool) -> Result<Tensor> {
        let y = if train {
            candle_nn::ops::layer_norm_slow(x, &self.weight, &self.bias, self.eps as f32)?
        } else {
            candle_nn::ops::layer_norm(&x.contiguous()?, &self.weight, &self.bias, self.eps as f32)?
        };
        Ok(y)
    }
}

/// A Linear layer `y = x Wᵀ + b` (W: (out, in), the variable), and once the model is
/// [prepared for inference](Model::prepared_for_inference) a copy of W transposed to
/// (in, out), contiguous: with few input rows (a few pairs) gemm streams that layout straight
/// into its microkernel, while W itself it first repacks at every call.
#[derive(Debug, Clone)]
struct Dense {
    linear: Linear,
    /// Wᵀ, (in, out), contiguous; a snapshot of W taken by [`Dense::prepare`].
    transposed: Option<Tensor>,
}

impl Dense {
    fn new(in_dim: usize, out_dim: usize, vb: VarBuilder) -> Result<Self> {
        Ok(Self {
            linear: candle_nn::linear(in_dim, out_dim, vb)?,
            transposed: None,
        })
    }

    fn prepare(&mut self) -> Result<()> {
        self.transposed = Some(self.linear.weight().t()?.contiguous()?.detach());
        Ok(())
    }

    /// W, (out, in).
    fn weight(&self) -> &Tensor {
        self.linear.weight()
    }

    fn bias(&self, what: &str) -> Result<&Tensor> {
        self.linear
            .bias()
            .ok_or_else(|| ModelError::InvalidConfig(format!("{what} projection without bias")))
    }

    /// `x (…, in) → (…, out)`; the prepared copy unless training (gradients reach W only
    /// through the variable).
    fn forward(&self, x: &Tensor, train: bool) -> Result<Tensor> {
        match &self.transposed {
            Some(wt) if !train => {
                let dims = x.dims();
                let in_dim = dims[dims.len() - 1];
                let rows = x.elem_count() / in_dim.max(1);
                let mut out_dims = dims.to_vec();
                let (_, out_dim) = wt.dims2()?;
                out_dims[dims.len() - 1] = out_dim;
                let y = x
                    .reshape((rows, in_dim))?
                    .matmul(wt)?
                    .broadcast_add(self.bias("linear")?)?;
                Ok(y.reshape(out_dims)?)
            }
            _ => Ok(self.linear.forward(x)?),
        }
    }
}

/// GELU with erf, `0.5 x (1 + erf(x / √2))`, for inference: the MLP's activation as one pass
/// of a rational erf (no backward pass). candle's `gelu_erf` calls libm's scalar `erff` per
/// element from its thread pool, which the profile of a few-pair forward showed as ≈ 8 % of
/// the call plus the pool's spin-waits; this loop vectorises.
struct GeluErf;

impl candle_core::CustomOp1 for GeluErf {
    fn name(&self) -> &'static str {
        "gelu-erf-rational"
    }

    fn cpu_fwd(
        &self,
        storage: &candle_core::CpuStorage,
        layout: &candle_core::Layout,
    ) -> candle_core::Result<(candle_core::CpuStorage, candle_core::Shape)> {
        let candle_core::CpuStorage::F32(data) = storage else {
            candle_core::bail!("{}: f32 input expected", self.name());
        };
        let Some((start, end)) = layout.contiguous_offsets() else {
            candle_core::bail!("{}: contiguous input expected", self.name());
        };
        let input = &data[start..end];
        let mut out = vec![0f32; input.len()];
        for (y, &x) in out.iter_mut().zip(input) {
            *y = 0.5 * x * (1.0 + erf_rational(x * std::f32::consts::FRAC_1_SQRT_2));
        }
        Ok((candle_core::CpuStorage::F32(out), layout.shape().clone()))
    }
}

/// erf in f32 as a rational function of x on [−4, 4] (clamped outside, where erf is ±1 in
/// f32): Eigen's and XLA's single-precision approximation (odd degree-13 numerator, even
/// degree-8 denominator), within 5e-7 of the exact erf everywhere (test
/// `erf_rational_is_within_5e_7_of_erf`). No branches, so a loop over it vectorises.
#[allow(clippy::excessive_precision)] // the published coefficients, as written there
fn erf_rational(x: f32) -> f32 {
    let x = x.clamp(-4.0, 4.0);
    let x2 = x * x;
    let mut p = x2 * -2.726_142_3e-10 + 2.770_681_4e-8;
    p = x2 * p + -2.101_024e-6;
    p = x2 * p + -5.692_506_4e-5;
    p = x2 * p + -7.349_906_3e-4;
    p = x2 * p + -2.954_599_8e-3;
    p = x2 * p + -1.609_603_3e-2;
    let mut q = x2 * -1.456_607_2e-5 + -2.133_740_6e-4;
    q = x2 * q + -1.682_827e-3;
    q = x2 * q + -7.373_329e-3;
    q = x2 * q + -1.426_473_9e-2;
    x * p / q
}

/// Keys and values of a context, split into heads: (batch, heads, L, head_dim), contiguous.
struct KeyValues {
    keys: Tensor,
    values: Tensor,
}

impl KeyValues {
    fn gather(&self, index: &Tensor) -> Result<Self> {
        Ok(Self {
            keys: self.keys.index_select(index, 0)?,
            values: self.values.index_select(index, 0)?,
        })
    }
}

/// A pre-norm transformer block: `x += Attn(LN(x), LN_kv(ctx)); x += MLP(LN(x))`. Without a
/// separate key/value norm it is a self-attention block (ctx = x).
#[derive(Debug, Clone)]
struct Block {
    norm_query: Norm,
    norm_context: Option<Norm>,
    query: Dense,
    key: Dense,
    value: Dense,
    out: Dense,
    norm_mlp: Norm,
    fc1: Dense,
    fc2: Dense,
    heads: usize,
    dropout: f32,
}

impl Block {
    fn new(cfg: &Config, cross: bool, vb: VarBuilder) -> Result<Self> {
        let b = cfg.block_width();
        let eps = cfg.layer_norm_eps;
        Ok(Self {
            norm_query: Norm::new(b, eps, vb.pp("norm_query"))?,
            norm_context: if cross {
                Some(Norm::new(b, eps, vb.pp("norm_context"))?)
            } else {
                None
            },
            query: Dense::new(b, b, vb.pp("query"))?,
            key: Dense::new(b, b, vb.pp("key"))?,
            value: Dense::new(b, b, vb.pp("value"))?,
            out: Dense::new(b, b, vb.pp("out"))?,
            norm_mlp: Norm::new(b, eps, vb.pp("norm_mlp"))?,
            fc1: Dense::new(b, cfg.mlp_ratio * b, vb.pp("fc1"))?,
            fc2: Dense::new(cfg.mlp_ratio * b, b, vb.pp("fc2"))?,
            heads: cfg.heads,
            dropout: cfg.dropout,
        })
    }

    fn prepare(&mut self) -> Result<()> {
        for dense in [
            &mut self.query,
            &mut self.key,
            &mut self.value,
            &mut self.out,
            &mut self.fc1,
            &mut self.fc2,
        ] {
            dense.prepare()?;
        }
        Ok(())
    }

    /// (n, L, W) → (n, heads, L, W / heads), contiguous.
    fn split_heads(&self, x: &Tensor) -> Result<Tensor> {
        let (n, l, w) = x.dims3()?;
        Ok(x.reshape((n, l, self.heads, w / self.heads))?
            .transpose(1, 2)?
            .contiguous()?)
    }

    /// Keys and values of a context (n, L, W).
    fn key_values(&self, context: &Tensor, train: bool) -> Result<KeyValues> {
        let normed = match &self.norm_context {
            Some(norm) => norm.forward(context, train)?,
            None => self.norm_query.forward(context, train)?,
        };
        Ok(KeyValues {
            keys: self.split_heads(&self.key.forward(&normed, train)?)?,
            values: self.split_heads(&self.value.forward(&normed, train)?)?,
        })
    }

    fn drop(&self, x: Tensor, train: bool) -> Result<Tensor> {
        if train && self.dropout > 0.0 {
            Ok(candle_nn::ops::dropout(&x, self.dropout)?)
        } else {
            Ok(x)
        }
    }

    /// Scaled dot-product attention of projected queries q (n, Lq, W) to keys/values
    /// (n, heads, Lk, W / heads) → (n, Lq, W).
    fn attend(&self, q: &Tensor, keys: &Tensor, values: &Tensor, train: bool) -> Result<Tensor> {
        let (n, lq, w) = q.dims3()?;
        let head_dim = w / self.heads;
        let q = (self.split_heads(q)? * (1.0 / (head_dim as f64).sqrt()))?;
        let scores = q.matmul(&keys.transpose(2, 3)?)?;
        let weights = if train {
            candle_nn::ops::softmax(&scores, D::Minus1)?
        } else {
            candle_nn::ops::softmax_last_dim(&scores)?
        };
        Ok(weights
            .matmul(values)?
            .transpose(1, 2)?
            .reshape((n, lq, w))?)
    }

    /// Queries x (n, Lq, W) attending to `context`.
    fn forward(&self, x: &Tensor, context: Context, train: bool) -> Result<Tensor> {
        let (_, lq, w) = x.dims3()?;
        let attention = match context {
            Context::Grouped(kv, groups) if !train => {
                self.attention_grouped_folded(x, kv, groups)?
            }
            Context::Normed(normed) => self.attention_folded(x, normed)?,
            _ => self.attention(x, context, lq, w, train)?,
        };
        let x = (x + attention)?;
        let pre = self
            .fc1
            .forward(&self.norm_mlp.forward(&x, train)?, train)?;
        let hidden = if train {
            pre.gelu_erf()?
        } else {
            pre.contiguous()?.apply_op1_no_bwd(&GeluErf)?
        };
        let x = (&x + self.drop(self.fc2.forward(&hidden, train)?, train)?)?;
        Ok(x)
    }

    /// The attention branch `Out(Attn(Q(LN(x)), K, V))` (before the residual), computed the
    /// straightforward way.
    fn attention(
        &self,
        x: &Tensor,
        context: Context,
        lq: usize,
        w: usize,
        train: bool,
    ) -> Result<Tensor> {
        let q = self
            .query
            .forward(&self.norm_query.forward(x, train)?, train)?;
        let attended = match context {
            Context::Normed(normed) => {
                let kv = KeyValues {
                    keys: self.split_heads(&self.key.forward(normed, train)?)?,
                    values: self.split_heads(&self.value.forward(normed, train)?)?,
                };
                self.attend(&q, &kv.keys, &kv.values, train)?
            }
            Context::PerRow(kv) => self.attend(&q, &kv.keys, &kv.values, train)?,
            Context::Grouped(kv, groups) => {
                // All rows of a group share one key/value set: their queries stack into one
                // sequence, one small matmul per head instead of one per row and head.
                let parts = groups
                    .iter()
                    .map(|g| {
                        let qg = q.narrow(0, g.start, g.len)?.reshape((1, g.len * lq, w))?;
                        let keys = kv.keys.narrow(0, g.context, 1)?;
                        let values = kv.values.narrow(0, g.context, 1)?;
                        Ok(self
                            .attend(&qg, &keys, &values, train)?
                            .reshape((g.len, lq, w))?)
                    })
                    .collect::<Result<Vec<_>>>()?;
                if parts.len() == 1 {
                    parts.into_iter().next().unwrap_or(q)
                } else {
                    Tensor::cat(&parts, 0)?
                }
            }
        };
        self.drop(self.out.forward(&attended, train)?, train)
    }

    /// Inference attention branch for rows in groups sharing one (short) key/value set, with
    /// the query and output projections folded into the keys and values: for head h and key
    /// j, `score = (LN(x)·Wq_hᵀ + bq_h)·k_hj / √d = LN(x)·r_hj + c_hj` with `r_hj = Wq_hᵀ k_hj / √d`,
    /// and `Out(Σ_j a_hj v_hj) = Σ_hj a_hj u_hj + bo` with `u_hj = Wo_h v_hj`. With heads × keys
    /// (e.g. 8 × 8) well below the width (768) this replaces the two W × W projections per
    /// query token by two W × (heads · keys) products. Exact up to float rounding.
    fn attention_grouped_folded(
        &self,
        x: &Tensor,
        kv: &KeyValues,
        groups: &[Group],
    ) -> Result<Tensor> {
        let (n, lq, w) = x.dims3()?;
        let heads = self.heads;
        let head_dim = w / heads;
        let scale = 1.0 / (head_dim as f64).sqrt();
        let normed = self.norm_query.forward(x, false)?;
        let wq = self.query.weight().reshape((heads, head_dim, w))?;
        let bq = self.query.bias("query")?.reshape((heads, head_dim, 1))?;
        let bo = self.out.bias("output")?;
        // Wo seen per head: (heads, W_out, head_dim) from W, or (heads, head_dim, W_out) from
        // the prepared Wᵀ (contiguous).
        let wo = match &self.out.transposed {
            Some(wot) => wot.reshape((heads, head_dim, w))?,
            None => self
                .out
                .weight()
                .reshape((w, heads, head_dim))?
                .transpose(0, 1)?,
        };
        let prepared_out = self.out.transposed.is_some();
        let mut parts = groups
            .iter()
            .map(|g| {
                let keys = kv.keys.get(g.context)?; // (heads, Lk, d)
                let values = kv.values.get(g.context)?;
                let lk = keys.dim(1)?;
                // r (heads · Lk, W), c (heads · Lk)
                let r = (keys.matmul(&wq)? * scale)?.reshape((heads * lk, w))?;
                let c = (keys.matmul(&bq)? * scale)?.reshape(heads * lk)?;
                // u (heads · Lk, W): (heads, Lk, d) @ (heads, d, W_out) with the prepared Wᵀ,
                // else (heads, W_out, d) @ (heads, d, Lk) → (heads, W_out, Lk), transposed.
                let u = if prepared_out {
                    values.matmul(&wo)?.reshape((heads * lk, w))?
                } else {
                    wo.matmul(&values.transpose(1, 2)?)?
                        .transpose(1, 2)?
                        .contiguous()?
                        .reshape((heads * lk, w))?
                };
                let rows = normed.narrow(0, g.start, g.len)?.reshape((g.len * lq, w))?;
                let scores =
                    rows.matmul(&r.t()?)?
                        .broadcast_add(&c)?
                        .reshape((g.len * lq, heads, lk))?;
                let weights = candle_nn::ops::softmax_last_dim(&scores)?;
                Ok(weights
                    .reshape((g.len * lq, heads * lk))?
                    .matmul(&u)?
                    .broadcast_add(bo)?
                    .reshape((g.len, lq, w))?)
            })
            .collect::<Result<Vec<_>>>()?;
        if parts.len() == 1
            && let Some(only) = parts.pop()
        {
            return Ok(only);
        }
        Ok(Tensor::cat(&parts, 0)?.reshape((n, lq, w))?)
    }

    /// Inference attention branch of queries x (n, Lq, W) to their own row's normalised
    /// context tokens (n, Lk, W), with the key and value projections folded into the queries:
    /// `score = q_h·(Wk_h c_j + bk_h) = (Wk_hᵀ q_h)·c_j + q_h·bk_h`, and
    /// `Σ_j a_hj (Wv_h c_j + bv_h) = Wv_h (Σ_j a_hj c_j) + bv_h` (the weights sum to 1). For
    /// few query tokens per row (the Human Blender's last token) this replaces the per-row
    /// key and value projections of all Lk context tokens (2 · Lk · W² multiply-adds) by two
    /// W² products per query token. Exact up to float rounding.
    fn attention_folded(&self, x: &Tensor, normed_context: &Tensor) -> Result<Tensor> {
        let (n, lq, w) = x.dims3()?;
        let heads = self.heads;
        let head_dim = w / heads;
        let scale = 1.0 / (head_dim as f64).sqrt();
        let q = (self
            .query
            .forward(&self.norm_query.forward(x, false)?, false)?
            * scale)?; // (n, Lq, W)
        // Per head: (heads, n · Lq, d)
        let q_heads = q
            .reshape((n * lq, heads, head_dim))?
            .transpose(0, 1)?
            .contiguous()?;
        let wk = self.key.weight().reshape((heads, head_dim, w))?;
        let bk = self.key.bias("key")?.reshape((heads, head_dim, 1))?;
        // q'_h = Wk_hᵀ q_h: (heads, n · Lq, W) → (n, heads · Lq, W)
        let folded = q_heads
            .matmul(&wk)?
            .reshape((heads, n, lq, w))?
            .transpose(0, 1)?
            .contiguous()?
            .reshape((n, heads * lq, w))?;
        // q_h·bk_h: (heads, n · Lq, 1) → (n, heads · Lq, 1)
        let offset = q_heads
            .matmul(&bk)?
            .reshape((heads, n, lq))?
            .transpose(0, 1)?
            .contiguous()?
            .reshape((n, heads * lq, 1))?;
        let scores = folded
            .matmul(&normed_context.t()?)?
            .broadcast_add(&offset)?;
        let weights = candle_nn::ops::softmax_last_dim(&scores)?; // (n, heads · Lq, Lk)
        // Σ_j a_hj c_j: (n, heads, Lq, W) → (heads, n · Lq, W)
        let mixed = weights
            .matmul(normed_context)?
            .reshape((n, heads, lq, w))?
            .transpose(0, 1)?
            .contiguous()?
            .reshape((heads, n * lq, w))?;
        // Wv_h (Σ_j a_hj c_j) + bv_h: (heads, n · Lq, d) → (n, Lq, W)
        // Wv_hᵀ (heads, W_in, d): a view of the prepared Wᵀ (rows contiguous), else of W.
        let wv_t = match &self.value.transposed {
            Some(wvt) => wvt.reshape((w, heads, head_dim))?.transpose(0, 1)?,
            None => self
                .value
                .weight()
                .reshape((heads, head_dim, w))?
                .transpose(1, 2)?,
        };
        let attended = mixed
            .matmul(&wv_t)?
            .reshape((heads, n, lq, head_dim))?
            .permute((1, 2, 0, 3))?
            .contiguous()?
            .reshape((n, lq, w))?
            .broadcast_add(self.value.bias("value")?)?;
        self.out.forward(&attended, false)
    }

    /// The normalised context tokens for [`Context::Normed`].
    fn normed_context(&self, context: &Tensor) -> Result<Tensor> {
        match &self.norm_context {
            Some(norm) => norm.forward(context, false),
            None => self.norm_query.forward(context, false),
        }
    }
}

/// Consecutive query rows that attend to the same key/value set (row `context` of it).
#[derive(Debug, Clone, Copy)]
struct Group {
    context: usize,
    start: usize,
    len: usize,
}

/// What a block's queries attend to.
#[derive(Clone, Copy)]
enum Context<'a> {
    /// One key/value set per query row.
    PerRow(&'a KeyValues),
    /// Query rows in groups, each group attending to one key/value set.
    Grouped(&'a KeyValues, &'a [Group]),
    /// One set of context tokens per query row, already normalised by the block's context
    /// norm, (n, Lk, W); inference only (the keys and values are folded into the queries).
    Normed(&'a Tensor),
}

/// The HOI4ABOT model.
#[derive(Debug, Clone)]
pub struct Model {
    cfg: Config,
    box_gaussian: Tensor,
    box_merge: Dense,
    human_query: Tensor,
    cls_proj: Dense,
    semantic_proj: Dense,
    object_query: Option<Tensor>,
    object_blender: Vec<Block>,
    human_blender: Vec<Block>,
    stacked: Vec<Block>,
    final_norm: Norm,
    heads: Vec<Linear>,
    /// The heads stacked for one matmul, (W, heads · C) and (heads · C), once prepared for
    /// inference (the trainer updates the heads' variables in place, so unprepared models
    /// stack them at every call).
    prepared_heads: Option<(Tensor, Tensor)>,
}

impl Model {
    /// Builds the model from `vb` (a [`VarMap`]-backed builder initialises fresh weights; a
    /// safetensors-backed one loads them).
    pub fn new(cfg: &Config, vb: VarBuilder) -> Result<Self> {
        cfg.validate()?;
        let w = cfg.width();
        let bw = cfg.block_width();
        let bb = vb.pp("backbone");
        let box_gaussian = vb.pp("buffers").get_with_hints(
            (2, cfg.fourier_features),
            "box_gaussian",
            Init::Randn {
                mean: 0.0,
                stdev: cfg.fourier_scale,
            },
        )?;
        let box_merge = Dense::new(
            4 * cfg.fourier_features,
            cfg.feature_dim,
            bb.pp("box_merge"),
        )?;
        let human_query = bb.get_with_hints(
            w,
            "human_query",
            Init::Randn {
                mean: 0.0,
                stdev: 0.02,
            },
        )?;
        let cls_proj = Dense::new(cfg.feature_dim, w, bb.pp("cls_proj"))?;
        let semantic_proj = Dense::new(cfg.semantic_dim, w, bb.pp("semantic_proj"))?;
        let blocks = |name: &str, cross: bool| -> Result<Vec<Block>> {
            (0..cfg.depth)
                .map(|i| Block::new(cfg, cross, bb.pp(name).pp(i)))
                .collect()
        };
        let (object_query, object_blender, human_blender, stacked) = match cfg.variant {
            Variant::Dual => (
                None,
                blocks("object_blender", true)?,
                blocks("human_blender", true)?,
                vec![],
            ),
            Variant::Single => (None, vec![], blocks("human_blender", true)?, vec![]),
            Variant::Stacked => (
                Some(bb.get_with_hints(
                    w,
                    "object_query",
                    Init::Randn {
                        mean: 0.0,
                        stdev: 0.02,
                    },
                )?),
                vec![],
                vec![],
                blocks("stacked", false)?,
            ),
        };
        let final_norm = Norm::new(bw, cfg.layer_norm_eps, bb.pp("final_norm"))?;
        let heads = (0..cfg.horizons_s.len())
            .map(|i| candle_nn::linear(bw, cfg.classes, vb.pp("heads").pp(i)))
            .collect::<std::result::Result<Vec<_>, _>>()?;
        Ok(Self {
            cfg: cfg.clone(),
            box_gaussian,
            box_merge,
            human_query,
            cls_proj,
            semantic_proj,
            object_query,
            object_blender,
            human_blender,
            stacked,
            final_norm,
            heads,
            prepared_heads: None,
        })
    }

    /// The model prepared for inference: every Linear weight also kept transposed
    /// ((in, out), contiguous, the layout the matmul streams at few pairs without repacking)
    /// and the heads stacked once. [`Model::forward`] and [`Model::forward_traced`] then use
    /// those copies — the same function up to float rounding, faster at few pairs — and hold
    /// about twice the weights' memory. The copies are a snapshot: prepare a model after
    /// loading or training it, not one whose variables a trainer still changes
    /// ([`Model::forward_t`] with `train` uses the variables themselves either way).
    pub fn prepared_for_inference(mut self) -> Result<Self> {
        for dense in [
            &mut self.box_merge,
            &mut self.cls_proj,
            &mut self.semantic_proj,
        ] {
            dense.prepare()?;
        }
        for block in self
            .object_blender
            .iter_mut()
            .chain(&mut self.human_blender)
            .chain(&mut self.stacked)
        {
            block.prepare()?;
        }
        let (weight, bias) = self.stacked_heads()?;
        self.prepared_heads = Some((weight.t()?.contiguous()?.detach(), bias.detach()));
        Ok(self)
    }

    /// Whether [`Model::prepared_for_inference`] made this model.
    pub fn is_prepared_for_inference(&self) -> bool {
        self.prepared_heads.is_some()
    }

    /// The heads' weights stacked (heads · C, W) and biases (heads · C).
    fn stacked_heads(&self) -> Result<(Tensor, Tensor)> {
        let weight = Tensor::cat(
            &self
                .heads
                .iter()
                .map(|h| h.weight().clone())
                .collect::<Vec<_>>(),
            0,
        )?;
        let bias = Tensor::cat(
            &self
                .heads
                .iter()
                .filter_map(|h| h.bias().cloned())
                .collect::<Vec<_>>(),
            0,
        )?;
        Ok((weight, bias))
    }

    /// The configuration the model was built with.
    pub fn config(&self) -> &Config {
        &self.cfg
    }

    /// Inference: logits per head for every pair of `batch`.
    pub fn forward(&self, batch: &PairBatch) -> Result<Output> {
        self.forward_t(batch, false)
    }

    /// Forward pass; `train` selects the differentiable LayerNorm/softmax paths and dropout.
    pub fn forward_t(&self, batch: &PairBatch, train: bool) -> Result<Output> {
        self.run(batch, train, None)
    }

    /// Inference that also returns every intermediate ([`Trace`]); it runs the Human Blender
    /// over the whole human window (the fast path only over its last token).
    pub fn forward_traced(&self, batch: &PairBatch) -> Result<(Output, Trace)> {
        let mut trace = Trace::new();
        let out = self.run(batch, false, Some(&mut trace))?;
        Ok((out, trace))
    }

    /// Patch Merger weights for boxes (E, T, 4) → (E, T, N).
    pub fn patch_weights(&self, boxes: &Tensor) -> Result<Tensor> {
        let (rows, cols) = self.cfg.patch_grid;
        let dev = boxes.device();
        let overlap = |lo: &Tensor, hi: &Tensor, cells: usize| -> Result<Tensor> {
            // (E, T, 1) box edges against (cells) patch edges: covered fraction of each cell.
            let starts: Vec<f32> = (0..cells).map(|i| i as f32 / cells as f32).collect();
            let ends: Vec<f32> = (0..cells).map(|i| (i + 1) as f32 / cells as f32).collect();
            let starts = Tensor::from_vec(starts, cells, dev)?;
            let ends = Tensor::from_vec(ends, cells, dev)?;
            let covered =
                (hi.broadcast_minimum(&ends)? - lo.broadcast_maximum(&starts)?)?.relu()?;
            Ok((covered * cells as f64)?)
        };
        let x = overlap(
            &boxes.narrow(D::Minus1, 0, 1)?,
            &boxes.narrow(D::Minus1, 2, 1)?,
            cols,
        )?;
        let y = overlap(
            &boxes.narrow(D::Minus1, 1, 1)?,
            &boxes.narrow(D::Minus1, 3, 1)?,
            rows,
        )?;
        let (e, t, _) = x.dims3()?;
        let cover =
            y.unsqueeze(3)?
                .broadcast_mul(&x.unsqueeze(2)?)?
                .reshape((e, t, rows * cols))?;
        let total = cover.sum_keepdim(D::Minus1)?.maximum(1e-12)?;
        Ok(cover.broadcast_div(&total)?)
    }

    /// Random-Fourier box embedding, boxes (E, T, 4) → (E, T, D).
    pub fn box_embedding(&self, boxes: &Tensor) -> Result<Tensor> {
        self.box_embedding_t(boxes, false)
    }

    fn box_embedding_t(&self, boxes: &Tensor, train: bool) -> Result<Tensor> {
        let (e, t, _) = boxes.dims3()?;
        let f = self.cfg.fourier_features;
        let corners = ((boxes.reshape((e * t * 2, 2))? * 2.0)? - 1.0)?;
        let projected = (corners.matmul(&self.box_gaussian)? * (2.0 * std::f64::consts::PI))?;
        let fourier = Tensor::cat(&[projected.sin()?, projected.cos()?], D::Minus1)?;
        let fourier = fourier.reshape((e, t, 4 * f))?;
        self.box_merge.forward(&fourier, train)
    }

    /// Per-entity visual features from patch weights (E, T, N) of entities in `clips`.
    fn merge_patches(
        &self,
        patch_tokens: &Tensor,
        weights: &Tensor,
        clips: &[usize],
    ) -> Result<Tensor> {
        let (b, t, _, d) = patch_tokens.dims4()?;
        let e = clips.len();
        let dev = weights.device();
        if e == 0 {
            return Ok(Tensor::zeros((0, t, d), DType::F32, dev)?);
        }
        let mut parts = Vec::new();
        let mut order = Vec::with_capacity(e);
        for clip in 0..b {
            let members: Vec<u32> = (0..e)
                .filter(|&i| clips[i] == clip)
                .map(|i| i as u32)
                .collect();
            if members.is_empty() {
                continue;
            }
            order.extend(members.iter().copied());
            let index = Tensor::from_vec(members.clone(), members.len(), dev)?;
            let w = if members.len() == e {
                weights.clone()
            } else {
                weights.index_select(&index, 0)?
            };
            // (T, e_b, N) @ (T, N, D) → (T, e_b, D) → (e_b, T, D)
            let w = w.transpose(0, 1)?.contiguous()?;
            let feats = w
                .matmul(&patch_tokens.get(clip)?.contiguous()?)?
                .transpose(0, 1)?;
            parts.push(feats);
        }
        let merged = Tensor::cat(&parts, 0)?;
        if order.iter().enumerate().all(|(i, &o)| i == o as usize) {
            return Ok(merged.contiguous()?);
        }
        // Back to entity order: position of each entity in `order`.
        let mut inverse = vec![0u32; e];
        for (pos, &entity) in order.iter().enumerate() {
            inverse[entity as usize] = pos as u32;
        }
        Ok(merged.index_select(&Tensor::from_vec(inverse, e, dev)?, 0)?)
    }

    fn run(&self, batch: &PairBatch, train: bool, mut trace: Option<&mut Trace>) -> Result<Output> {
        batch.validate(&self.cfg)?;
        let dev = batch.patch_tokens.device().clone();
        let t = batch.frames()?;
        let w = self.cfg.width();
        let p = batch.pairs.len();
        let traced = trace.is_some();
        let mut record = |name: &str, x: &Tensor| {
            if let Some(tr) = trace.as_deref_mut() {
                tr.insert(name.to_string(), x.clone());
            }
        };
        let index = |v: Vec<u32>| -> Result<Tensor> {
            let n = v.len();
            Ok(Tensor::from_vec(v, n, &dev)?)
        };
        let pair_humans = index(batch.pairs.iter().map(|p| p.human as u32).collect())?;
        let pair_objects = index(batch.pairs.iter().map(|p| p.object as u32).collect())?;
        // Pairs sorted by human (stable) for the Object Blender's grouped attention; `unsort`
        // puts rows back in the batch's pair order.
        let mut order: Vec<usize> = (0..p).collect();
        order.sort_by_key(|&i| batch.pairs[i].human);
        let sorted = order.iter().enumerate().all(|(k, &i)| k == i);
        let sorted_humans = index(order.iter().map(|&i| batch.pairs[i].human as u32).collect())?;
        let sorted_objects = index(
            order
                .iter()
                .map(|&i| batch.pairs[i].object as u32)
                .collect(),
        )?;
        let mut groups: Vec<Group> = Vec::new();
        for (k, &i) in order.iter().enumerate() {
            let human = batch.pairs[i].human;
            match groups.last_mut() {
                Some(g) if g.context == human => g.len += 1,
                _ => groups.push(Group {
                    context: human,
                    start: k,
                    len: 1,
                }),
            }
        }
        let mut inverse = vec![0u32; p];
        for (k, &i) in order.iter().enumerate() {
            inverse[i] = k as u32;
        }
        let inverse = index(inverse)?;
        let unsort = |x: &Tensor| -> Result<Tensor> {
            if sorted {
                Ok(x.clone())
            } else {
                Ok(x.contiguous()?.index_select(&inverse, 0)?)
            }
        };

        // Frame tokens.
        let tokens =
            |boxes: &Tensor, clips: &[usize]| -> Result<(Tensor, Tensor, Tensor, Tensor)> {
                let weights = self.patch_weights(boxes)?;
                let features = self.merge_patches(&batch.patch_tokens, &weights, clips)?;
                let embedding = self.box_embedding_t(boxes, train)?;
                let tokens = Tensor::cat(&[&embedding, &features], D::Minus1)?;
                Ok((weights, features, embedding, tokens))
            };
        let (hw, hf, hb, human_tokens) = tokens(&batch.human_boxes, &batch.human_clips)?;
        let (ow, of, ob, object_tokens) = tokens(&batch.object_boxes, &batch.object_clips)?;
        record("human_patch_weights", &hw);
        record("object_patch_weights", &ow);
        record("human_features", &hf);
        record("object_features", &of);
        record("human_box_embedding", &hb);
        record("object_box_embedding", &ob);

        // Windows.
        let humans = batch.human_clips.len();
        let objects = batch.object_clips.len();
        let cls = self.cls_proj.forward(&batch.cls_tokens.mean(1)?, train)?; // (B, W)
        let human_cls = cls.index_select(
            &index(batch.human_clips.iter().map(|&c| c as u32).collect())?,
            0,
        )?;
        let query = self
            .human_query
            .reshape((1, 1, w))?
            .broadcast_as((humans, 1, w))?;
        let human_window = Tensor::cat(&[query, human_cls.unsqueeze(1)?, human_tokens], 1)?
            .broadcast_add(&sinusoidal(t + 2, w, &dev)?)?;
        let semantic = self
            .semantic_proj
            .forward(&batch.object_semantics, train)?
            .unsqueeze(1)?;
        let object_window = Tensor::cat(&[semantic, object_tokens], 1)?
            .broadcast_add(&sinusoidal(t + 1, w, &dev)?)?;
        record("human_window", &human_window);
        record("object_window", &object_window);

        let last = match self.cfg.variant {
            Variant::Dual => {
                // Object Blender: keys/values of the human window once per human, the pairs
                // of one human attending together (pairs sorted by human).
                let mut x = object_window.index_select(&sorted_objects, 0)?;
                for block in &self.object_blender {
                    let kv = block.key_values(&human_window, train)?;
                    x = block.forward(&x, Context::Grouped(&kv, &groups), train)?;
                }
                if traced {
                    record("blended_object_window", &unsort(&x)?);
                }
                let h = self.human_blend(&human_window, &sorted_humans, &x, None, traced, train)?;
                if traced {
                    record("blended_human_window", &unsort(&h)?);
                }
                unsort(&last_token(&h)?)?
            }
            Variant::Single => {
                let h = self.human_blend(
                    &human_window,
                    &pair_humans,
                    &object_window,
                    Some(&pair_objects),
                    traced,
                    train,
                )?;
                if traced {
                    record("blended_human_window", &h);
                }
                last_token(&h)?
            }
            Variant::Stacked => {
                let object_query = self.object_query.as_ref().ok_or_else(|| {
                    ModelError::InvalidConfig("stacked model without object query".into())
                })?;
                let oq = object_query
                    .reshape((1, 1, w))?
                    .broadcast_as((objects, 1, w))?;
                let padded = Tensor::cat(&[oq, object_window.clone()], 1)?;
                let mut x = Tensor::cat(
                    &[
                        human_window.index_select(&pair_humans, 0)?,
                        padded.index_select(&pair_objects, 0)?,
                    ],
                    D::Minus1,
                )?;
                record("stacked_window", &x);
                let depth = self.stacked.len();
                for (i, block) in self.stacked.iter().enumerate() {
                    let kv = block.key_values(&x, train)?;
                    if i + 1 == depth && !traced {
                        x = block.forward(&x.narrow(1, t + 1, 1)?, Context::PerRow(&kv), train)?;
                    } else {
                        x = block.forward(&x, Context::PerRow(&kv), train)?;
                    }
                }
                if traced {
                    record("blended_stacked_window", &x);
                }
                last_token(&x)?
            }
        };
        record("last_token", &last);
        let normed = self.final_norm.forward(&last, train)?;
        // All heads in one matmul.
        let heads = self.heads.len();
        let projected = match &self.prepared_heads {
            Some((weight_t, bias)) if !train => normed.matmul(weight_t)?.broadcast_add(bias)?,
            _ => {
                let (weight, bias) = self.stacked_heads()?;
                normed.matmul(&weight.t()?)?.broadcast_add(&bias)?
            }
        };
        let logits = projected
            .reshape((p, heads, self.cfg.classes))?
            .transpose(0, 1)?
            .contiguous()?;
        record("logits", &logits);
        Ok(Output { logits })
    }

    /// The Human Blender over the human windows of `pair_humans` (only their last token
    /// unless `full`), attending to `context` — per pair, or with `context_of_pairs` per
    /// object (Single: keys/values once per object, gathered by the pairs' objects).
    /// Returns (P, T + 2 or 1, W).
    fn human_blend(
        &self,
        human_window: &Tensor,
        pair_humans: &Tensor,
        context: &Tensor,
        context_of_pairs: Option<&Tensor>,
        full: bool,
        train: bool,
    ) -> Result<Tensor> {
        let l = human_window.dim(1)?;
        let x = human_window.index_select(pair_humans, 0)?;
        let mut x = if full { x } else { x.narrow(1, l - 1, 1)? };
        for block in &self.human_blender {
            if !train && context_of_pairs.is_none() {
                let normed = block.normed_context(context)?;
                x = block.forward(&x, Context::Normed(&normed), train)?;
                continue;
            }
            let kv = block.key_values(context, train)?;
            let kv = match context_of_pairs {
                Some(index) => kv.gather(index)?,
                None => kv,
            };
            x = block.forward(&x, Context::PerRow(&kv), train)?;
        }
        Ok(x)
    }
}

/// The last token of each row, (n, L, W) → (n, W).
fn last_token(x: &Tensor) -> Result<Tensor> {
    let l = x.dim(1)?;
    Ok(x.narrow(1, l - 1, 1)?.squeeze(1)?)
}

/// Sinusoidal encoding of token indices 0..len, (len, dim): `sin(i / 10000^(2k/dim))` at
/// 2k, `cos(…)` at 2k + 1.
fn sinusoidal(len: usize, dim: usize, dev: &Device) -> Result<Tensor> {
    let mut table = vec![0f32; len * dim];
    for pos in 0..len {
        for k in 0..dim / 2 {
            let angle = pos as f64 / 10000f64.powf(2.0 * k as f64 / dim as f64);
            table[pos * dim + 2 * k] = angle.sin() as f32;
            table[pos * dim + 2 * k + 1] = angle.cos() as f32;
        }
    }
    Ok(Tensor::from_vec(table, (len, dim), dev)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// erf in f64 by its Taylor series (|x| ≤ 3) or its asymptotic continued fraction.
    fn erf_f64(x: f64) -> f64 {
        let ax = x.abs();
        let r = if ax <= 3.0 {
            let mut term = ax;
            let mut sum = ax;
            let mut n = 0.0;
            while term.abs() > 1e-17 * sum.abs() {
                n += 1.0;
                term *= -ax * ax / n;
                sum += term / (2.0 * n + 1.0);
            }
            sum * 2.0 / std::f64::consts::PI.sqrt()
        } else {
            // erfc(x) = exp(−x²)/√π · 1/(x + 1/2/(x + 1/(x + 3/2/(x + …))))
            let mut f = ax;
            for k in (1..60).rev() {
                f = ax + (k as f64 / 2.0) / f;
            }
            1.0 - (-ax * ax).exp() / std::f64::consts::PI.sqrt() / f
        };
        r.copysign(x)
    }

    #[test]
    fn erf_rational_is_within_5e_7_of_erf() {
        let mut worst: f64 = 0.0;
        for i in -80_000..=80_000 {
            let x = i as f64 * 1e-4;
            let err = (f64::from(erf_rational(x as f32)) - erf_f64(x)).abs();
            worst = worst.max(err);
        }
        assert!(worst < 5e-7, "max |Δ| = {worst}");
    }

    #[test]
    fn the_inference_gelu_matches_candles_gelu_erf() -> Result<()> {
        let x = Tensor::arange(-6000i64, 6000, &Device::Cpu)?.to_dtype(DType::F32)? * 1e-3;
        let x = x?;
        let fast = x.apply_op1_no_bwd(&GeluErf)?;
        let exact = x.gelu_erf()?;
        let diff = (fast - exact)?.abs()?.max(0)?.to_scalar::<f32>()?;
        assert!(diff < 2e-6, "max |Δ| = {diff}");
        Ok(())
    }
}

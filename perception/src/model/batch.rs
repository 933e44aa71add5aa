//! Windows of recorded episodes as the model's input ([`PairBatch`]) and its training targets.
//!
//! Each window is one clip: its key frames through the [`SyntheticEncoder`], the persons and
//! objects in view at the newest frame with their boxes in every key frame (all zeros in a frame
//! where the entity is out of view, which the Patch Merger turns into a zero visual feature),
//! the objects' class vectors from the [`ClassTable`] and the window's pairs.

use candle_core::{Device, Tensor};

use crate::model::class_table::{ClassTable, ClassTableError};
use crate::model::dataset::{Episode, HORIZONS_S, SIM_PREDICATES, WindowSample};
use crate::model::hoi4abot::{Pair, PairBatch};
use crate::model::record::Observation;
use crate::model::synthetic_encoder::{FrameEncoder, SyntheticEncoder, normalised_box};

/// One clip to score: its key frames (oldest first) and its (person, object) track pairs.
pub type Clip<'a> = (Vec<&'a Observation>, Vec<(u32, u32)>);

/// A batch with its targets.
#[derive(Debug, Clone)]
pub struct TrainingBatch {
    /// The model's input.
    pub input: PairBatch,
    /// Per horizon: targets `(P, C_sim)` over [`SIM_PREDICATES`].
    pub targets: Vec<Tensor>,
    /// Per horizon: `(P)` 1 where the pair exists at `t + τ`, else 0.
    pub masks: Vec<Tensor>,
}

/// The output columns of the model's C classes that hold [`SIM_PREDICATES`]: their VidHOI
/// indices when the model has VidHOI's 50 classes; else the first `min(C, 8)` columns hold
/// the first `min(C, 8)` predicates (the `tiny` preset's 3 outputs are `next_to`, `hold`,
/// `towards`). Its length is the number of predicates such a model is trained on and predicts.
pub fn predicate_columns(classes: usize) -> Vec<u32> {
    if classes >= 50 {
        SIM_PREDICATES
            .iter()
            .enumerate()
            .map(|(i, p)| p.vidhoi_index().map_or(i as u32, |k| k as u32))
            .collect()
    } else {
        (0..SIM_PREDICATES.len().min(classes) as u32).collect()
    }
}

/// The input for clips of observed frames: each clip is its key frames (oldest first) and the
/// (person, object) track pairs to score; persons and objects are taken from the pairs, their
/// boxes from every frame.
pub fn clips_to_batch(
    clips: &[Clip<'_>],
    encoder: &SyntheticEncoder,
    table: &ClassTable,
    device: &Device,
) -> Result<PairBatch, ClassTableError> {
    clips_to_batch_with(
        clips,
        encoder,
        |frame, patches, cls| {
            let encoded = encoder.encode(frame);
            patches.extend_from_slice(&encoded.patches);
            cls.extend_from_slice(&encoded.cls);
        },
        table,
        device,
    )
}

/// [`clips_to_batch`] with the frames' tokens from `append_tokens(frame, patches, cls)`, which
/// appends `frame`'s patch tokens and cls token (as `encoder` encodes it) to the two buffers:
/// how a caller that keeps already encoded frames (the `sim-model` source's frame cache)
/// builds the batch without encoding them again. `encoder` gives the grid, width and image size.
pub fn clips_to_batch_with(
    clips: &[Clip<'_>],
    encoder: &SyntheticEncoder,
    mut append_tokens: impl FnMut(&Observation, &mut Vec<f32>, &mut Vec<f32>),
    table: &ClassTable,
    device: &Device,
) -> Result<PairBatch, ClassTableError> {
    let (rows, cols) = encoder.grid();
    let (n, d) = (rows * cols, encoder.dim());
    let t = clips.first().map_or(0, |c| c.0.len());
    let (w, h) = (encoder.config().image_width, encoder.config().image_height);
    let mut patches = Vec::with_capacity(clips.len() * t * n * d);
    let mut cls = Vec::with_capacity(clips.len() * t * d);
    let (mut human_boxes, mut human_clips, mut humans) = (Vec::new(), Vec::new(), Vec::new());
    let (mut object_boxes, mut object_clips, mut objects) = (Vec::new(), Vec::new(), Vec::new());
    let mut semantics = Vec::new();
    let mut pairs = Vec::new();
    let boxes_of = |frames: &[&Observation], track: u32, out: &mut Vec<f32>| {
        for f in frames {
            let b = f
                .entity(track)
                .map_or([0.0; 4], |e| normalised_box(e.bbox.to_array(), w, h));
            out.extend(b.iter().map(|x| *x as f32));
        }
    };
    for (clip, (frames, clip_pairs)) in clips.iter().enumerate() {
        for f in frames {
            append_tokens(f, &mut patches, &mut cls);
        }
        let newest = frames.last().copied();
        for &(person, object) in clip_pairs {
            let hi = match humans.iter().position(|&x| x == (clip, person)) {
                Some(i) => i,
                None => {
                    humans.push((clip, person));
                    human_clips.push(clip);
                    boxes_of(frames, person, &mut human_boxes);
                    humans.len() - 1
                }
            };
            let oi = match objects.iter().position(|&x| x == (clip, object)) {
                Some(i) => i,
                None => {
                    let class = newest
                        .and_then(|f| f.entity(object))
                        .or_else(|| frames.iter().rev().find_map(|f| f.entity(object)))
                        .map_or("", |e| e.class.as_str());
                    semantics.extend_from_slice(table.vector(class)?);
                    objects.push((clip, object));
                    object_clips.push(clip);
                    boxes_of(frames, object, &mut object_boxes);
                    objects.len() - 1
                }
            };
            pairs.push(Pair {
                human: hi,
                object: oi,
            });
        }
    }
    let b = clips.len();
    Ok(PairBatch {
        patch_tokens: Tensor::from_vec(patches, (b, t, n, d), device)?,
        cls_tokens: Tensor::from_vec(cls, (b, t, d), device)?,
        human_boxes: Tensor::from_vec(human_boxes, (humans.len(), t, 4), device)?,
        human_clips,
        object_boxes: Tensor::from_vec(object_boxes, (objects.len(), t, 4), device)?,
        object_semantics: Tensor::from_vec(semantics, (objects.len(), table.dim()), device)?,
        object_clips,
        pairs,
    })
}

/// The clips of recorded `windows` (each from `episodes[window.episode]`): their frames'
/// observations and their (human, object) pairs.
pub fn window_clips<'a>(episodes: &'a [Episode], windows: &[&WindowSample]) -> Vec<Clip<'a>> {
    windows
        .iter()
        .map(|w| {
            let e = &episodes[w.episode];
            (
                w.frames.iter().map(|&i| &e.frames[i].observation).collect(),
                w.pairs.iter().map(|p| (p.human, p.object)).collect(),
            )
        })
        .collect()
}

/// The input and targets of `windows` (each from `episodes[window.episode]`).
pub fn training_batch(
    episodes: &[Episode],
    windows: &[&WindowSample],
    encoder: &SyntheticEncoder,
    table: &ClassTable,
    device: &Device,
) -> Result<TrainingBatch, ClassTableError> {
    let clips = window_clips(episodes, windows);
    let input = clips_to_batch(&clips, encoder, table, device)?;
    let p: usize = windows.iter().map(|w| w.pairs.len()).sum();
    let c = SIM_PREDICATES.len();
    let mut targets = Vec::with_capacity(HORIZONS_S.len());
    let mut masks = Vec::with_capacity(HORIZONS_S.len());
    for h in 0..HORIZONS_S.len() {
        let pairs = windows.iter().flat_map(|w| &w.pairs);
        let y: Vec<f32> = pairs
            .clone()
            .flat_map(|p| p.targets[h].iter().copied())
            .collect();
        let m: Vec<f32> = pairs.map(|p| f32::from(u8::from(p.exists[h]))).collect();
        targets.push(Tensor::from_vec(y, (p, c), device)?);
        masks.push(Tensor::from_vec(m, p, device)?);
    }
    Ok(TrainingBatch {
        input,
        targets,
        masks,
    })
}

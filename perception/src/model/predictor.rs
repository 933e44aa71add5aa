//! Running a trained model: probabilities of the simulator's predicates at every horizon for
//! the pairs of recorded windows or of live clips.

use candle_core::{Device, Tensor};

use crate::model::batch::{
    Clip, clips_to_batch, clips_to_batch_with, predicate_columns, window_clips,
};
use crate::model::dataset::{Episode, WindowSample};
use crate::model::evaluation::WindowPrediction;
use crate::model::hoi4abot::{Model, PairBatch};
use crate::model::record::Observation;
use crate::model::synthetic_encoder::SyntheticEncoder;
use crate::model::weights::{ModelSetup, WeightsError};

/// A model with its encoder and class table.
#[derive(Debug, Clone)]
pub struct Predictor {
    model: Model,
    encoder: SyntheticEncoder,
    setup: ModelSetup,
    columns: Tensor,
    device: Device,
}

impl Predictor {
    /// A predictor for `model` built with `setup` (it keeps the model
    /// [prepared for inference](Model::prepared_for_inference)).
    pub fn new(model: Model, setup: ModelSetup) -> Result<Self, WeightsError> {
        let device = Device::Cpu;
        let model = if model.is_prepared_for_inference() {
            model
        } else {
            model.prepared_for_inference()?
        };
        let columns = Tensor::new(predicate_columns(setup.config.classes).as_slice(), &device)?;
        Ok(Self {
            encoder: setup.frame_encoder(),
            model,
            setup,
            columns,
            device,
        })
    }

    /// The setup.
    pub fn setup(&self) -> &ModelSetup {
        &self.setup
    }

    /// The frame encoder the model's inputs come from.
    pub fn encoder(&self) -> &SyntheticEncoder {
        &self.encoder
    }

    /// The simulator predicates the model predicts, in the order of [`Self::predict_clips`]'s
    /// innermost vectors: the first [`Self::predicate_count`] of [`SIM_PREDICATES`](crate::model::dataset::SIM_PREDICATES).
    pub fn predicate_count(&self) -> usize {
        self.columns.dims1().unwrap_or(0)
    }

    /// Per clip, per pair, per horizon, per predicted simulator predicate (the first
    /// [`Self::predicate_count`] of [`SIM_PREDICATES`](crate::model::dataset::SIM_PREDICATES)): the probability. A clip is its key
    /// frames (oldest first) and its (person, object) track pairs.
    pub fn predict_clips(&self, clips: &[Clip<'_>]) -> Result<Vec<WindowPrediction>, WeightsError> {
        let batch = clips_to_batch(clips, &self.encoder, &self.setup.classes, &self.device)?;
        self.predict_batch(clips, &batch)
    }

    /// [`Self::predict_clips`] with the frames' tokens from `append_tokens(frame, patches, cls)`
    /// (see [`clips_to_batch_with`]): for a caller that keeps encoded frames. The result is
    /// the same as [`Self::predict_clips`]'s when `append_tokens` appends what
    /// [`Self::encoder`] encodes.
    pub fn predict_clips_with(
        &self,
        clips: &[Clip<'_>],
        append_tokens: impl FnMut(&Observation, &mut Vec<f32>, &mut Vec<f32>),
    ) -> Result<Vec<WindowPrediction>, WeightsError> {
        let batch = clips_to_batch_with(
            clips,
            &self.encoder,
            append_tokens,
            &self.setup.classes,
            &self.device,
        )?;
        self.predict_batch(clips, &batch)
    }

    fn predict_batch(
        &self,
        clips: &[Clip<'_>],
        batch: &PairBatch,
    ) -> Result<Vec<WindowPrediction>, WeightsError> {
        if batch.pairs.is_empty() {
            return Ok(clips.iter().map(|_| Vec::new()).collect());
        }
        let probabilities = self
            .model
            .forward(batch)?
            .probabilities()?
            .index_select(&self.columns, 2)?
            .to_vec3::<f32>()?; // (heads, P, C)
        let mut out = Vec::with_capacity(clips.len());
        let mut pair = 0;
        for (_, pairs) in clips {
            let mut clip = Vec::with_capacity(pairs.len());
            for _ in pairs {
                clip.push(
                    probabilities
                        .iter()
                        .map(|head| head[pair].clone())
                        .collect(),
                );
                pair += 1;
            }
            out.push(clip);
        }
        Ok(out)
    }

    /// The predictions for recorded windows of `episodes`.
    pub fn predict_windows(
        &self,
        episodes: &[Episode],
        windows: &[&WindowSample],
    ) -> Result<Vec<WindowPrediction>, WeightsError> {
        self.predict_clips(&window_clips(episodes, windows))
    }
}

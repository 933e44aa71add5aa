//! The weights file (safetensors): the model's variables, the object-class table
//! (`semantics.CLASS`) and metadata saying what the file is and how it was made.
//!
//! Metadata keys: `format` (`hoi4abot-sim/1`), `config` (a preset name of
//! [`Config::by_name`]), `encoder_seed`, `encoder_noise` (the [`SyntheticEncoder`]'s settings),
//! `predicates` (comma-separated, in output-column order), and whatever the trainer adds
//! (`command`, `seed`, `data`, …).

use std::collections::HashMap;
use std::path::Path;

use candle_core::{DType, Device, Tensor};
use candle_nn::{VarBuilder, VarMap};

use crate::model::class_table::{ClassTable, ClassTableError, SEMANTICS_PREFIX};
use crate::model::hoi4abot::{Config, Model, ModelError};
use crate::model::synthetic_encoder::{SyntheticEncoder, SyntheticEncoderConfig};

/// The `format` metadata value of files this module writes.
pub const FORMAT: &str = "hoi4abot-sim/1";

/// A weights file that cannot be written or used.
#[derive(Debug, thiserror::Error)]
pub enum WeightsError {
    /// Reading or writing failed.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// The file is not safetensors.
    #[error("not a safetensors file: {0}")]
    Format(#[from] safetensors::SafeTensorError),
    /// A metadata key is missing or malformed.
    #[error("weights metadata `{key}`: {problem}")]
    Metadata {
        /// The key.
        key: &'static str,
        /// What is wrong.
        problem: String,
    },
    /// The class table.
    #[error(transparent)]
    Classes(#[from] ClassTableError),
    /// Building the model from the tensors.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A tensor operation.
    #[error(transparent)]
    Candle(#[from] candle_core::Error),
}

/// What a model needs besides its variables.
#[derive(Debug, Clone)]
pub struct ModelSetup {
    /// The preset name.
    pub config_name: String,
    /// Its configuration.
    pub config: Config,
    /// The frame encoder's settings.
    pub encoder: SyntheticEncoderConfig,
    /// The object classes' vectors.
    pub classes: ClassTable,
}

impl ModelSetup {
    /// The setup of preset `config_name` with encoder and class vectors seeded by `seed`.
    pub fn seeded(config_name: &str, seed: u64) -> Result<Self, WeightsError> {
        let config = Config::by_name(config_name).ok_or_else(|| WeightsError::Metadata {
            key: "config",
            problem: format!("unknown preset `{config_name}` (paper, small, tiny)"),
        })?;
        let encoder =
            SyntheticEncoderConfig::for_sim_camera(config.patch_grid, config.feature_dim, seed);
        let classes = ClassTable::seeded(
            &crate::model::class_table::SIM_OBJECT_CLASSES,
            config.semantic_dim,
            seed,
        );
        Ok(Self {
            config_name: config_name.to_owned(),
            config,
            encoder,
            classes,
        })
    }

    /// The frame encoder.
    pub fn frame_encoder(&self) -> SyntheticEncoder {
        SyntheticEncoder::new(self.encoder.clone())
    }

    fn metadata(&self) -> HashMap<String, String> {
        HashMap::from([
            ("format".to_owned(), FORMAT.to_owned()),
            ("config".to_owned(), self.config_name.clone()),
            ("encoder_seed".to_owned(), self.encoder.seed.to_string()),
            (
                "encoder_noise".to_owned(),
                self.encoder.noise_std.to_string(),
            ),
            (
                "predicates".to_owned(),
                crate::model::dataset::SIM_PREDICATES
                    .iter()
                    .take(crate::model::batch::predicate_columns(self.config.classes).len())
                    .map(|p| p.name().to_owned())
                    .collect::<Vec<_>>()
                    .join(","),
            ),
        ])
    }
}

/// Writes `varmap`'s variables, the class table and the metadata (`extra` added to the setup's).
pub fn save(
    path: &Path,
    varmap: &VarMap,
    setup: &ModelSetup,
    extra: &[(&str, String)],
) -> Result<(), WeightsError> {
    let mut tensors: Vec<(String, Tensor)> = {
        let data = varmap
            .data()
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        data.iter()
            .map(|(k, v)| (k.clone(), v.as_tensor().clone()))
            .collect()
    };
    tensors.extend(setup.classes.to_tensors(&Device::Cpu)?);
    tensors.sort_by(|a, b| a.0.cmp(&b.0));
    let mut metadata = setup.metadata();
    for (k, v) in extra {
        metadata.insert((*k).to_owned(), v.clone());
    }
    safetensors::serialize_to_file(tensors, Some(metadata), path)?;
    Ok(())
}

/// A loaded weights file.
#[derive(Debug, Clone)]
pub struct LoadedModel {
    /// The model.
    pub model: Model,
    /// Its setup.
    pub setup: ModelSetup,
    /// Every metadata entry of the file.
    pub metadata: HashMap<String, String>,
    /// The variables, by name (to continue training).
    pub tensors: HashMap<String, Tensor>,
}

/// Reads a weights file written by [`save`].
pub fn load(path: &Path, device: &Device) -> Result<LoadedModel, WeightsError> {
    let bytes = std::fs::read(path)?;
    let (_, header) = safetensors::SafeTensors::read_metadata(&bytes)?;
    let metadata = header.metadata().clone().unwrap_or_default();
    let get = |key: &'static str| {
        metadata.get(key).cloned().ok_or(WeightsError::Metadata {
            key,
            problem: "missing".into(),
        })
    };
    if get("format")? != FORMAT {
        return Err(WeightsError::Metadata {
            key: "format",
            problem: format!("expected `{FORMAT}`"),
        });
    }
    let seed: u64 = get("encoder_seed")?
        .parse()
        .map_err(|e| WeightsError::Metadata {
            key: "encoder_seed",
            problem: format!("{e}"),
        })?;
    let noise: f32 = get("encoder_noise")?
        .parse()
        .map_err(|e| WeightsError::Metadata {
            key: "encoder_noise",
            problem: format!("{e}"),
        })?;
    let mut setup = ModelSetup::seeded(&get("config")?, seed)?;
    setup.encoder.noise_std = noise;
    let all = candle_core::safetensors::load_buffer(&bytes, device)?;
    setup.classes = ClassTable::from_tensors(&all, setup.config.semantic_dim)?;
    let tensors: HashMap<String, Tensor> = all
        .into_iter()
        .filter(|(k, _)| !k.starts_with(SEMANTICS_PREFIX))
        .collect();
    let vb = VarBuilder::from_tensors(tensors.clone(), DType::F32, device);
    let model = Model::new(&setup.config, vb)?;
    Ok(LoadedModel {
        model,
        setup,
        metadata,
        tensors,
    })
}

/// [`load`] onto the CPU.
pub fn load_cpu(path: &Path) -> Result<LoadedModel, WeightsError> {
    load(path, &Device::Cpu)
}

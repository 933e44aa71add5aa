//! Object semantics: one vector per object class, the object window's first token.
//!
//! The paper uses CLIP ViT-L/14 text features of the class name. No CLIP weights exist here, so
//! the simulated classes get seeded Gaussian vectors (unit variance, keyed by the seed and the
//! class name). The table travels in the weights file as tensors `semantics.CLASS` so a model
//! and the semantics it was trained with stay together; CLIP features, when a user has them,
//! go in the same place.

use std::collections::BTreeMap;

use candle_core::{Device, Tensor};

use crate::rng::{fnv1a, unit};

/// The prefix of the class tensors in a weights file.
pub const SEMANTICS_PREFIX: &str = "semantics.";

/// The object classes the simulator places.
pub const SIM_OBJECT_CLASSES: [&str; 2] = ["bottle", "cup"];

/// A table of class vectors.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassTable {
    dim: usize,
    vectors: BTreeMap<String, Vec<f32>>,
}

/// A class without a vector, or a table tensor of the wrong shape.
#[derive(Debug, thiserror::Error)]
pub enum ClassTableError {
    /// The class is not in the table.
    #[error("object class `{0}` has no semantic vector in the weights file")]
    Unknown(String),
    /// A tensor is not a vector of the table's width.
    #[error("semantic vector `{name}` has shape {shape:?}, expected [{dim}]")]
    Shape {
        /// Tensor name.
        name: String,
        /// Its shape.
        shape: Vec<usize>,
        /// The expected width.
        dim: usize,
    },
    /// A tensor operation failed.
    #[error(transparent)]
    Candle(#[from] candle_core::Error),
}

impl ClassTable {
    /// Seeded vectors for `classes`.
    pub fn seeded(classes: &[&str], dim: usize, seed: u64) -> Self {
        let vectors = classes
            .iter()
            .map(|c| {
                let key = fnv1a(c.as_bytes());
                let v = (0..dim)
                    .map(|i| {
                        let u1 = unit(seed, key, 2 * i as u64, 7).max(1e-12);
                        let u2 = unit(seed, key, 2 * i as u64 + 1, 7);
                        ((-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()) as f32
                    })
                    .collect();
                ((*c).to_owned(), v)
            })
            .collect();
        Self { dim, vectors }
    }

    /// Width of the vectors.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The class names, sorted.
    pub fn classes(&self) -> impl Iterator<Item = &str> {
        self.vectors.keys().map(String::as_str)
    }

    /// The vector of `class`.
    pub fn vector(&self, class: &str) -> Result<&[f32], ClassTableError> {
        self.vectors
            .get(class)
            .map(Vec::as_slice)
            .ok_or_else(|| ClassTableError::Unknown(class.to_owned()))
    }

    /// The table as named tensors (`semantics.CLASS`), to store in a weights file.
    pub fn to_tensors(&self, device: &Device) -> Result<Vec<(String, Tensor)>, ClassTableError> {
        self.vectors
            .iter()
            .map(|(c, v)| {
                Ok((
                    format!("{SEMANTICS_PREFIX}{c}"),
                    Tensor::from_slice(v, self.dim, device)?,
                ))
            })
            .collect()
    }

    /// The table from the `semantics.*` tensors among `tensors`; `dim` is the expected width.
    pub fn from_tensors<'a>(
        tensors: impl IntoIterator<Item = (&'a String, &'a Tensor)>,
        dim: usize,
    ) -> Result<Self, ClassTableError> {
        let mut vectors = BTreeMap::new();
        for (name, t) in tensors {
            let Some(class) = name.strip_prefix(SEMANTICS_PREFIX) else {
                continue;
            };
            if t.dims() != [dim] {
                return Err(ClassTableError::Shape {
                    name: name.clone(),
                    shape: t.dims().to_vec(),
                    dim,
                });
            }
            vectors.insert(class.to_owned(), t.to_dtype(candle_core::DType::F32)?.to_vec1()?);
        }
        Ok(Self { dim, vectors })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeded_vectors_round_trip_through_tensors() {
        let table = ClassTable::seeded(&SIM_OBJECT_CLASSES, 16, 4);
        assert_eq!(table, ClassTable::seeded(&SIM_OBJECT_CLASSES, 16, 4));
        assert_ne!(table.vector("cup").unwrap(), table.vector("bottle").unwrap());
        assert!(table.vector("plate").is_err());
        let tensors: BTreeMap<String, Tensor> =
            table.to_tensors(&Device::Cpu).unwrap().into_iter().collect();
        assert!(tensors.contains_key("semantics.cup"));
        let back = ClassTable::from_tensors(&tensors, 16).unwrap();
        assert_eq!(back, table);
        assert!(ClassTable::from_tensors(&tensors, 8).is_err());
    }
}

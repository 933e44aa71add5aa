//! Which perception source feeds an episode: [`PerceptionSpec`], as `--perception` parses it.

use std::path::{Path, PathBuf};

use hoi_perception::StreamAddr;

/// Where the `sim-model` source's weights are by default, relative to the working directory.
#[cfg(feature = "model")]
pub const DEFAULT_WEIGHTS_PATH: &str = hoi_perception::sim_model::DEFAULT_WEIGHTS_PATH;
/// Where the `sim-model` source's weights are by default, relative to the working directory.
#[cfg(not(feature = "model"))]
pub const DEFAULT_WEIGHTS_PATH: &str = "models/hoi4abot-sim.safetensors";

/// The `sim-model`'s default latency (s): a frame's predictions are published this long
/// after the frame, as the oracle's default latency.
pub const DEFAULT_MODEL_LATENCY_S: f64 = 0.1;

/// Which perception source feeds the tree.
#[derive(Debug, Clone, PartialEq)]
pub enum PerceptionSpec {
    /// The HOI4ABOT model over the simulator's camera observations, with the weights file
    /// (`None`: [`DEFAULT_WEIGHTS_PATH`]).
    SimModel(Option<PathBuf>),
    /// The simulator's ground truth through the oracle's noise model.
    SimOracle,
    /// Newline-delimited JSON from a socket or stdin (`docs/perception-stream.md`).
    Stream(StreamAddr),
    /// A prediction log (a trace's `prediction` events, or logged stream messages).
    Replay(PathBuf),
}

impl PerceptionSpec {
    /// The default source: `sim-model` when the shipped weights ([`DEFAULT_WEIGHTS_PATH`],
    /// relative to the working directory) are present, else `sim-oracle`; the second value is
    /// the line to log about the choice.
    pub fn default_source() -> (PerceptionSpec, String) {
        if Path::new(DEFAULT_WEIGHTS_PATH).is_file() {
            (
                PerceptionSpec::SimModel(None),
                format!("perception: sim-model (weights {DEFAULT_WEIGHTS_PATH})"),
            )
        } else {
            (
                PerceptionSpec::SimOracle,
                format!(
                    "perception: no model weights at {DEFAULT_WEIGHTS_PATH}; using sim-oracle \
                     (give --perception sim-model:FILE for other weights)"
                ),
            )
        }
    }

    /// The source's kind: `sim-model`, `sim-oracle`, `stream` or `replay`.
    pub fn kind(&self) -> &'static str {
        match self {
            PerceptionSpec::SimModel(_) => "sim-model",
            PerceptionSpec::SimOracle => "sim-oracle",
            PerceptionSpec::Stream(_) => "stream",
            PerceptionSpec::Replay(_) => "replay",
        }
    }

    /// The weights file of a `sim-model` source.
    pub fn weights(&self) -> Option<PathBuf> {
        match self {
            PerceptionSpec::SimModel(p) => Some(
                p.clone()
                    .unwrap_or_else(|| PathBuf::from(DEFAULT_WEIGHTS_PATH)),
            ),
            _ => None,
        }
    }
}

impl std::str::FromStr for PerceptionSpec {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim();
        if t == "sim-oracle" {
            return Ok(PerceptionSpec::SimOracle);
        }
        if t == "sim-model" {
            return Ok(PerceptionSpec::SimModel(None));
        }
        if let Some(f) = t.strip_prefix("sim-model:") {
            if f.is_empty() {
                return Err("`sim-model:` needs a weights file: sim-model:FILE".into());
            }
            return Ok(PerceptionSpec::SimModel(Some(PathBuf::from(f))));
        }
        if let Some(a) = t.strip_prefix("stream:") {
            return a
                .parse::<StreamAddr>()
                .map(PerceptionSpec::Stream)
                .map_err(|e| e.to_string());
        }
        if let Some(f) = t.strip_prefix("replay:") {
            if f.is_empty() {
                return Err("`replay:` needs a file: replay:FILE".into());
            }
            return Ok(PerceptionSpec::Replay(PathBuf::from(f)));
        }
        Err(format!(
            "`{s}` is not a perception source (expected sim-model[:WEIGHTS], sim-oracle, \
             stream:ADDR or replay:FILE)"
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn perception_specs_parse_with_and_without_model_weights() {
        assert_eq!("sim-model".parse(), Ok(PerceptionSpec::SimModel(None)));
        assert_eq!(
            "sim-model:w/x.safetensors".parse(),
            Ok(PerceptionSpec::SimModel(Some(PathBuf::from(
                "w/x.safetensors"
            ))))
        );
        assert_eq!(" sim-oracle ".parse(), Ok(PerceptionSpec::SimOracle));
        assert!("sim-model:".parse::<PerceptionSpec>().is_err());
        let e = "model".parse::<PerceptionSpec>().unwrap_err();
        assert!(e.contains("sim-model[:WEIGHTS]"), "{e}");
        let spec = PerceptionSpec::SimModel(None);
        assert_eq!(spec.kind(), "sim-model");
        assert_eq!(spec.weights(), Some(PathBuf::from(DEFAULT_WEIGHTS_PATH)));
        assert_eq!(PerceptionSpec::SimOracle.weights(), None);
    }
}

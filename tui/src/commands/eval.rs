//! `hoi-bt eval`: triplet mAP and person-wise top-k of an ST-Gaze/VidHOI result file, computed
//! exactly as ST-Gaze does (`hoi_metrics::triplet_map`, `hoi_metrics::top_k`).

use std::path::PathBuf;
use std::process::ExitCode;

use hoi_metrics::{
    ClassAp, DEFAULT_KS, MapOptions, ResultSet, TopKMetrics, TopKOptions, person_wise_top_k,
    triplet_map,
};
use miette::miette;
use serde::Serialize;
use serde::ser::SerializeMap;

/// Evaluate HOI predictions: triplet mAP@0.5 (Full / Rare / Non-Rare) and person-wise top-k.
///
/// Reads a JSON array of per-frame records as ST-Gaze's `all_results.json` (oracle or detection
/// mode: the confidences tell; `exist_mask` for anticipation) and prints one JSON object.
/// Undefined values (e.g. Rare mAP without a rare class) are printed as `null`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The per-frame result file (a JSON array of frames).
    #[arg(long, value_name = "FILE.json")]
    pub results: PathBuf,
    /// Top-k: a predicate counts as predicted when its probability is at least this.
    #[arg(long, default_value_t = 0.5, value_parser = parse_probability)]
    pub threshold: f64,
    /// Also print the AP of every triplet class (`per_class`).
    #[arg(long)]
    pub per_class: bool,
}

/// What `hoi-bt eval` prints.
#[derive(Serialize)]
struct Report {
    map_full: f64,
    map_rare: f64,
    map_non_rare: f64,
    num_classes: usize,
    top5: TopKMetrics,
    top_k: TopKByK,
    #[serde(skip_serializing_if = "Option::is_none")]
    per_class: Option<Vec<ClassAp>>,
}

/// `{"1": …, "3": …}` in increasing k (a map type would sort the keys as strings).
struct TopKByK(Vec<(usize, TopKMetrics)>);

impl Serialize for TopKByK {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (k, metrics) in &self.0 {
            map.serialize_entry(&k.to_string(), metrics)?;
        }
        map.end()
    }
}

/// Runs `hoi-bt eval`; `Err` is invalid input.
pub fn run(args: Args) -> miette::Result<ExitCode> {
    let path = args.results.display();
    let text = std::fs::read_to_string(&args.results)
        .map_err(|err| miette!("cannot read the result file {path}: {err}"))?;
    let results = ResultSet::from_json(&text).map_err(|err| miette!("{path}: {err}"))?;

    let map = triplet_map(&results, &MapOptions::default());
    let options = TopKOptions {
        ks: DEFAULT_KS.to_vec(),
        threshold: args.threshold,
        ..TopKOptions::default()
    };
    let top_k: Vec<(usize, TopKMetrics)> = options
        .ks
        .iter()
        .copied()
        .zip(person_wise_top_k(&results, &options))
        .collect();
    let top5 = top_k
        .iter()
        .find(|(k, _)| *k == 5)
        .map(|(_, metrics)| *metrics)
        .ok_or_else(|| miette!("internal: top-5 was not computed"))?;
    let report = Report {
        map_full: map.map_full,
        map_rare: map.map_rare,
        map_non_rare: map.map_non_rare,
        num_classes: map.classes.len(),
        top5,
        top_k: TopKByK(top_k),
        per_class: args.per_class.then_some(map.classes),
    };
    let json = serde_json::to_string(&report).map_err(|err| miette!("cannot print: {err}"))?;
    println!("{json}");
    Ok(ExitCode::SUCCESS)
}

/// A threshold: a number in [0, 1].
fn parse_probability(text: &str) -> Result<f64, String> {
    let value: f64 = text
        .parse()
        .map_err(|_| format!("`{text}` is not a number"))?;
    if (0.0..=1.0).contains(&value) {
        Ok(value)
    } else {
        Err(format!("{value} is not in [0, 1]"))
    }
}

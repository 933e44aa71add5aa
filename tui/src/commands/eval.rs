//! `hoi-bt eval`: triplet mAP and person-wise top-k of an ST-Gaze/VidHOI result file, computed
//! exactly as ST-Gaze does (`hoi_metrics::triplet_map`, `hoi_metrics::top_k`); and
//! `hoi-bt eval --model FILE --data DIR --out DIR`, which runs a trained model (and the oracle,
//! and with `--prior-data` a constant-prior baseline) over recorded episodes and writes one
//! result file per horizon (`OUT/{model,oracle,prior}-tau{0,1,3,5}.json`, for `--results`) and
//! `OUT/summary.json`: mAP and top-5 F1 per source and horizon, and for the approach episodes
//! of `DIR/episodes.json` how long before the `next_to` onset the model's p(next_to, τ = 3)
//! was ≥ 0.5. `hoi-bt eval --decisions` is the decision score over generated scenes
//! ([`super::eval_decisions`]).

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
    #[arg(
        long,
        value_name = "FILE.json",
        required_unless_present_any = ["model", "decisions"]
    )]
    pub results: Option<PathBuf>,
    /// Run this weights file over `--data` instead (writes result files to `--out`).
    #[arg(long, value_name = "FILE", requires_all = ["data", "out"], conflicts_with = "results")]
    pub model: Option<PathBuf>,
    /// The held-out episodes (a folder of `hoi-bt sim --record` files).
    #[arg(long, value_name = "DIR")]
    pub data: Option<PathBuf>,
    /// Where to write the result files and the summary.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Training episodes to fit the constant-prior baseline on (no baseline without).
    #[arg(long, value_name = "DIR")]
    pub prior_data: Option<PathBuf>,
    /// Seed of the oracle's noise.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub oracle_seed: u64,
    /// Top-k: a predicate counts as predicted when its probability is at least this.
    #[arg(long, default_value_t = 0.5, value_parser = parse_probability)]
    pub threshold: f64,
    /// Also print the AP of every triplet class (`per_class`).
    #[arg(long)]
    pub per_class: bool,
    /// `--decisions` and its flags: the decision score over generated scenes.
    #[command(flatten)]
    pub decisions: super::eval_decisions::DecisionArgs,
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
pub fn run(args: Args, app: &crate::app::App) -> miette::Result<ExitCode> {
    if args.decisions.decisions {
        return super::eval_decisions::run(&args.decisions, app);
    }
    if let (Some(model), Some(data), Some(out)) = (&args.model, &args.data, &args.out) {
        return model_eval::run(model, data, out, &args);
    }
    let Some(results_path) = &args.results else {
        return Err(miette!(
            "give --results FILE, or --model FILE --data DIR --out DIR"
        ));
    };
    let path = results_path.display();
    let text = std::fs::read_to_string(results_path)
        .map_err(|err| miette!("cannot read the result file {path}: {err}"))?;
    let results = ResultSet::from_json(&text).map_err(|err| miette!("{path}: {err}"))?;
    let report = report(&results, args.threshold, args.per_class)?;
    let json = serde_json::to_string(&report).map_err(|err| miette!("cannot print: {err}"))?;
    println!("{json}");
    Ok(ExitCode::SUCCESS)
}

/// mAP and top-k of a result set.
fn report(results: &ResultSet, threshold: f64, per_class: bool) -> miette::Result<Report> {
    let map = triplet_map(results, &MapOptions::default());
    let options = TopKOptions {
        ks: DEFAULT_KS.to_vec(),
        threshold,
        ..TopKOptions::default()
    };
    let top_k: Vec<(usize, TopKMetrics)> = options
        .ks
        .iter()
        .copied()
        .zip(person_wise_top_k(results, &options))
        .collect();
    let top5 = top_k
        .iter()
        .find(|(k, _)| *k == 5)
        .map(|(_, metrics)| *metrics)
        .ok_or_else(|| miette!("internal: top-5 was not computed"))?;
    Ok(Report {
        map_full: map.map_full,
        map_rare: map.map_rare,
        map_non_rare: map.map_non_rare,
        num_classes: map.classes.len(),
        top5,
        top_k: TopKByK(top_k),
        per_class: per_class.then_some(map.classes),
    })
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

/// `hoi-bt eval --model`: the model, the oracle and the prior over recorded episodes.
mod model_eval {
    use std::path::Path;
    use std::process::ExitCode;

    use hoi_metrics::{FrameResult, ResultSet};
    use hoi_perception::OracleConfig;
    use hoi_perception::model::dataset::{
        Episode, HORIZONS_S, SIM_PREDICATES, WindowSample, all_windows, read_episodes, windows_of,
    };
    use hoi_perception::model::evaluation::{
        ConstantPrior, WindowPrediction, anticipation_lead, oracle_predictions,
    };
    use hoi_perception::model::predictor::Predictor;
    use hoi_perception::model::weights::load_cpu;
    use miette::{IntoDiagnostic, miette};
    use serde_json::json;

    use super::{Args, report};

    /// VidHOI's object class ids of the simulated classes.
    fn vidhoi_class(class: &str) -> u32 {
        match class {
            "person" => 0,
            "bottle" => 8,
            "cup" => 24,
            _ => 77,
        }
    }

    /// Windows scored in batches of this many.
    const BATCH: usize = 64;

    /// The result records of `windows` at horizon index `h` (oracle mode: ground-truth boxes,
    /// confidence 1; the ground truth is the labels at `t + τ`, with the exist mask).
    fn results(
        episodes: &[Episode],
        windows: &[&WindowSample],
        predictions: &[WindowPrediction],
        h: usize,
    ) -> Vec<FrameResult> {
        windows
            .iter()
            .zip(predictions)
            .map(|(w, pred)| {
                let obs = &episodes[w.episode].frames[w.end_frame()].observation;
                let mut tracks: Vec<u32> = Vec::new();
                for p in &w.pairs {
                    for t in [p.human, p.object] {
                        if !tracks.contains(&t) {
                            tracks.push(t);
                        }
                    }
                }
                let boxes: Vec<[f64; 4]> = tracks
                    .iter()
                    .map(|t| obs.entity(*t).map_or([0.0; 4], |e| e.bbox.to_array()))
                    .collect();
                let labels: Vec<u32> = tracks
                    .iter()
                    .map(|t| obs.entity(*t).map_or(77, |e| vidhoi_class(&e.class)))
                    .collect();
                let index = |t: u32| tracks.iter().position(|x| *x == t).unwrap_or(0);
                let pairs: Vec<[usize; 2]> = w
                    .pairs
                    .iter()
                    .map(|p| [index(p.human), index(p.object)])
                    .collect();
                FrameResult {
                    bboxes: boxes.clone(),
                    pred_labels: labels.clone(),
                    confidences: vec![1.0; tracks.len()],
                    pair_idxes: pairs.clone(),
                    interaction_distribution: pred
                        .iter()
                        .map(|by_h| by_h[h].iter().map(|p| f64::from(*p)).collect())
                        .collect(),
                    bboxes_gt: boxes,
                    labels_gt: labels,
                    pair_idxes_gt: pairs,
                    interactions_gt: w
                        .pairs
                        .iter()
                        .map(|p| p.targets[h].iter().map(|y| f64::from(*y)).collect())
                        .collect(),
                    exist_mask: Some(w.pairs.iter().map(|p| p.exists[h]).collect()),
                }
            })
            .collect()
    }

    /// Writes the four result files of `source` and returns its summary per horizon.
    fn write_source(
        out: &Path,
        source: &str,
        episodes: &[Episode],
        windows: &[&WindowSample],
        predictions: &[WindowPrediction],
        threshold: f64,
    ) -> miette::Result<serde_json::Value> {
        let mut per_horizon = serde_json::Map::new();
        for (h, tau) in HORIZONS_S.iter().enumerate() {
            let frames = results(episodes, windows, predictions, h);
            let file = out.join(format!("{source}-tau{tau}.json"));
            let text = serde_json::to_string(&frames).into_diagnostic()?;
            std::fs::write(&file, text)
                .map_err(|e| miette!("cannot write `{}`: {e}", file.display()))?;
            let set = ResultSet::new(frames).map_err(|e| miette!("{source} τ = {tau}: {e}"))?;
            let r = report(&set, threshold, true)?;
            // The AP of every triplet class, named `predicate/object-class-id`.
            let per_class: serde_json::Map<String, serde_json::Value> = r
                .per_class
                .iter()
                .flatten()
                .map(|c| {
                    let predicate = SIM_PREDICATES
                        .get(c.class.predicate)
                        .map_or("?", |p| p.name());
                    (
                        format!("{predicate}/{}", c.class.object),
                        json!({ "ap": c.ap, "gt": c.gt_count }),
                    )
                })
                .collect();
            per_horizon.insert(
                format!("tau{tau}"),
                json!({ "map": r.map_full, "top5_f1": r.top5.f1, "top5_recall": r.top5.recall,
                        "top5_precision": r.top5.precision, "file": file.display().to_string(),
                        "per_class": per_class }),
            );
        }
        Ok(serde_json::Value::Object(per_horizon))
    }

    pub(super) fn run(
        model: &Path,
        data: &Path,
        out: &Path,
        args: &Args,
    ) -> miette::Result<ExitCode> {
        let loaded = load_cpu(model).map_err(|e| miette!("{}: {e}", model.display()))?;
        let metadata = loaded.metadata.clone();
        let predictor = Predictor::new(loaded.model, loaded.setup).map_err(|e| miette!("{e}"))?;
        let episodes = read_episodes(data).map_err(|e| miette!("{e}"))?;
        std::fs::create_dir_all(out)
            .map_err(|e| miette!("cannot create `{}`: {e}", out.display()))?;
        // One window per key frame (every second).
        let key_windows: Vec<WindowSample> = episodes
            .iter()
            .enumerate()
            .flat_map(|(i, e)| windows_of(e, i, e.stride()))
            .collect();
        let windows: Vec<&WindowSample> = key_windows.iter().collect();
        let mut model_predictions = Vec::with_capacity(windows.len());
        for chunk in windows.chunks(BATCH) {
            model_predictions.extend(
                predictor
                    .predict_windows(&episodes, chunk)
                    .map_err(|e| miette!("model: {e}"))?,
            );
        }
        // A model with fewer outputs than the simulator's predicates (the `tiny` preset) scores
        // the rest 0, so its result files have the ground truth's columns.
        for by_pair in model_predictions.iter_mut().flatten() {
            for by_predicate in by_pair.iter_mut() {
                by_predicate.resize(SIM_PREDICATES.len(), 0.0);
            }
        }
        let mut oracle_preds = Vec::with_capacity(windows.len());
        for (i, e) in episodes.iter().enumerate() {
            let mine: Vec<&WindowSample> =
                windows.iter().copied().filter(|w| w.episode == i).collect();
            oracle_preds.extend(
                oracle_predictions(
                    e,
                    &mine,
                    OracleConfig {
                        seed: args.oracle_seed,
                        ..OracleConfig::default()
                    },
                )
                .map_err(|e| miette!("{e}"))?,
            );
        }
        let mut summary = serde_json::Map::new();
        summary.insert(
            "model".into(),
            write_source(
                out,
                "model",
                &episodes,
                &windows,
                &model_predictions,
                args.threshold,
            )?,
        );
        summary.insert(
            "oracle".into(),
            write_source(
                out,
                "oracle",
                &episodes,
                &windows,
                &oracle_preds,
                args.threshold,
            )?,
        );
        if let Some(prior_dir) = &args.prior_data {
            let train = read_episodes(prior_dir).map_err(|e| miette!("{e}"))?;
            let prior = ConstantPrior::fit(&all_windows(&train, 1));
            let preds: Vec<WindowPrediction> = windows.iter().map(|w| prior.predict(w)).collect();
            summary.insert(
                "prior".into(),
                write_source(out, "prior", &episodes, &windows, &preds, args.threshold)?,
            );
        }
        summary.insert(
            "anticipation".into(),
            anticipation(data, &episodes, &predictor)?,
        );
        summary.insert(
            "episodes".into(),
            json!({ "count": episodes.len(), "windows": windows.len(), "data": data.display().to_string() }),
        );
        summary.insert("model_metadata".into(), json!(metadata));
        let text = serde_json::to_string_pretty(&summary).into_diagnostic()?;
        std::fs::write(out.join("summary.json"), &text).into_diagnostic()?;
        println!("{}", serde_json::to_string(&summary).into_diagnostic()?);
        Ok(ExitCode::SUCCESS)
    }

    /// For every approach episode of `DIR/episodes.json`: the lead of p(next_to target, τ = 3)
    /// ≥ 0.5 before the ground-truth onset, from a window at every recorded frame.
    fn anticipation(
        data: &Path,
        episodes: &[Episode],
        predictor: &Predictor,
    ) -> miette::Result<serde_json::Value> {
        let manifest = data.join("episodes.json");
        let Ok(text) = std::fs::read_to_string(&manifest) else {
            return Ok(json!(null));
        };
        let listed: Vec<serde_json::Value> =
            serde_json::from_str(&text).map_err(|e| miette!("{}: {e}", manifest.display()))?;
        let tau3 = HORIZONS_S
            .iter()
            .position(|t| (*t - 3.0).abs() < 1e-9)
            .ok_or_else(|| miette!("no τ = 3 head"))?;
        let next_to = SIM_PREDICATES
            .iter()
            .position(|p| p.name() == "next_to")
            .ok_or_else(|| miette!("no next_to output"))?;
        let mut leads = Vec::new();
        let mut per_episode = Vec::new();
        for entry in &listed {
            let (Some(file), Some(target)) =
                (entry["file"].as_str(), entry["target_track"].as_u64())
            else {
                continue;
            };
            let Some((index, episode)) = episodes
                .iter()
                .enumerate()
                .find(|(_, e)| e.name.ends_with(file))
            else {
                continue;
            };
            let windows: Vec<WindowSample> = windows_of(episode, index, 1);
            let chosen: Vec<&WindowSample> = windows.iter().collect();
            let mut series = Vec::new();
            for chunk in chosen.chunks(BATCH) {
                let preds = predictor
                    .predict_windows(episodes, chunk)
                    .map_err(|e| miette!("model: {e}"))?;
                for (w, pred) in chunk.iter().zip(preds) {
                    if let Some(k) = w
                        .pairs
                        .iter()
                        .position(|p| p.human == 101 && u64::from(p.object) == target)
                    {
                        let t = episode.frames[w.end_frame()].observation.time_s;
                        series.push((t, pred[k][tau3][next_to]));
                    }
                }
            }
            let Some(lead) = anticipation_lead(episode, 101, target as u32, &series) else {
                continue;
            };
            leads.push(lead.lead_s);
            per_episode.push(
                json!({ "file": file, "kind": entry["kind"], "speed": entry["speed"],
                                     "onset_s": lead.onset_s, "lead_s": lead.lead_s }),
            );
        }
        let hit = leads.iter().filter(|l| **l >= 1.5).count();
        let mut sorted = leads.clone();
        sorted.sort_by(f64::total_cmp);
        let median = sorted.get(sorted.len() / 2).copied();
        Ok(json!({
            "approach_episodes": leads.len(),
            "lead_at_least_1_5_s": hit,
            "fraction": if leads.is_empty() { f64::NAN } else { hit as f64 / leads.len() as f64 },
            "median_lead_s": median,
            "episodes": per_episode,
        }))
    }
}

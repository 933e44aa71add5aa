//! The `sim-model` source over a weights file: observations in, a prediction per pair,
//! predicate and horizon out, stamped with the newest frame's time; health follows.
#![cfg(feature = "model")]

use std::time::Duration;

use candle_core::{DType, Device};
use candle_nn::{VarBuilder, VarMap};
use hoi_perception::model::hoi4abot::Model;
use hoi_perception::model::record::{EntityObservation, Observation, PixelBox};
use hoi_perception::model::weights::{ModelSetup, save};
use hoi_perception::sim_model::SimModelSource;
use hoi_perception::{Health, HealthThresholds, Perception};

fn frame(t: f64, with_person: bool) -> Observation {
    let e = |track: u32, class: &str, x: f64| EntityObservation {
        track_id: track,
        class: class.into(),
        appearance_id: track,
        bbox: PixelBox {
            x_min: x,
            y_min: 100.0,
            x_max: x + 40.0,
            y_max: 300.0,
        },
        pose: None,
    };
    let mut entities = vec![e(1, "bottle", 100.0), e(2, "cup", 200.0)];
    if with_person {
        entities.push(e(101, "person", 500.0 - 10.0 * t));
    }
    Observation {
        time_s: t,
        entities,
    }
}

#[test]
fn the_source_scores_every_pair_in_view_at_every_horizon() {
    let setup = ModelSetup::seeded("tiny", 2).expect("tiny preset");
    let varmap = VarMap::new();
    Model::new(
        &setup.config,
        VarBuilder::from_varmap(&varmap, DType::F32, &Device::Cpu),
    )
    .expect("model");
    let dir = std::env::temp_dir().join(format!("hoi-sim-model-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("tiny.safetensors");
    save(&path, &varmap, &setup, &[]).expect("save");
    let mut source =
        SimModelSource::from_weights(&path, HealthThresholds::default()).expect("weights load");
    assert_eq!(source.name(), "sim-model");
    assert_eq!(source.health(Duration::ZERO), Health::Lost);
    // Nothing observed: nothing predicted.
    assert!(source.step(Duration::ZERO).predictions.is_empty());
    for i in 0..=14 {
        source.observe(frame(f64::from(i) * 0.5, true), Vec::new());
    }
    let now = Duration::from_secs_f64(7.0);
    let out = source.step(now);
    // Two objects × the tiny preset's 3 predicates (next_to, hold, towards) × 4 horizons.
    assert_eq!(out.predictions.len(), 24);
    assert!(
        out.predictions
            .iter()
            .all(|p| p.time == now && (0.0..=1.0).contains(&p.confidence))
    );
    assert!(
        out.predictions
            .iter()
            .any(|p| p.object_class == "cup" && p.horizon_s == 3.0)
    );
    assert_eq!(source.health(now), Health::Fresh);
    // The person leaves: no pair, no prediction.
    source.observe(frame(7.5, false), Vec::new());
    assert!(
        source
            .step(Duration::from_secs_f64(7.5))
            .predictions
            .is_empty()
    );
    assert_eq!(source.stats().messages, 2);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_frame_cache_changes_no_prediction_and_encodes_each_frame_once() {
    let setup = ModelSetup::seeded("tiny", 3).expect("tiny preset");
    let varmap = VarMap::new();
    Model::new(
        &setup.config,
        VarBuilder::from_varmap(&varmap, DType::F32, &Device::Cpu),
    )
    .expect("model");
    let dir = std::env::temp_dir().join(format!("hoi-sim-model-cache-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("tiny.safetensors");
    save(&path, &varmap, &setup, &[]).expect("save");
    let load = || SimModelSource::from_weights(&path, HealthThresholds::default()).expect("load");
    let mut cached = load();
    let mut uncached = load().without_frame_cache();
    // 12 s at 10 Hz: the window slides over 120 frames, with a gap where the person is away.
    let mut steps_with_predictions = 0;
    for i in 0..120 {
        let t = f64::from(i) * 0.1;
        let with_person = !(40..50).contains(&i);
        cached.observe(frame(t, with_person), Vec::new());
        uncached.observe(frame(t, with_person), Vec::new());
        let now = Duration::from_secs_f64(t);
        let a = cached.step(now);
        let b = uncached.step(now);
        assert_eq!(a.predictions, b.predictions, "step {i} at {t} s");
        steps_with_predictions += usize::from(!a.predictions.is_empty());
    }
    assert!(steps_with_predictions > 100);
    let (with, without) = (cached.compute_stats(), uncached.compute_stats());
    assert_eq!(with.calls, without.calls);
    // Each frame once with the cache; every key frame of every window without it.
    assert_eq!(with.frames_encoded, 120);
    assert_eq!(without.frames_encoded, 6 * 120);
    std::fs::remove_dir_all(&dir).ok();
}

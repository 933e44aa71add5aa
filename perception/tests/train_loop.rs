//! The training loop learns: a few epochs of the tiny preset on a small simulated-style data set
//! lower the loss, and training is deterministic per seed.
#![cfg(feature = "model")]

use hoi_perception::model::dataset::{Episode, all_windows};
use hoi_perception::model::record::{
    EntityObservation, FrameRecord, HoiLabel, Observation, PixelBox, PoseFeatures,
};
use hoi_perception::model::trainer::{TrainOptions, train};
use hoi_perception::model::weights::{ModelSetup, load_cpu, save};

/// A 2 fps episode: a person walks from the right edge toward a cup at x = 200 px with
/// `speed` px/s and is `next_to` it within 120 px; holds it from arrival on when `grabs`.
fn episode(speed: f64, grabs: bool) -> Episode {
    let frames = (0..40)
        .map(|i| {
            let t = f64::from(i) / 2.0;
            let x = (600.0 - speed * t).max(240.0);
            let near = x - 200.0 <= 120.0;
            let arrived = x <= 240.0;
            let cup = EntityObservation {
                track_id: 2,
                class: "cup".into(),
                appearance_id: 5,
                bbox: PixelBox {
                    x_min: 190.0,
                    y_min: 300.0,
                    x_max: 210.0,
                    y_max: 330.0,
                },
                pose: None,
            };
            let person = EntityObservation {
                track_id: 101,
                class: "person".into(),
                appearance_id: 6,
                bbox: PixelBox {
                    x_min: x,
                    y_min: 100.0,
                    x_max: x + 60.0,
                    y_max: 400.0,
                },
                pose: Some(PoseFeatures {
                    hand_height_m: 1.0,
                    reach_m: if arrived && grabs { 0.5 } else { 0.25 },
                }),
            };
            let label = |interaction: &str| HoiLabel {
                human: 101,
                object: 2,
                object_class: "cup".into(),
                interaction: interaction.into(),
            };
            let mut labels = Vec::new();
            if near {
                labels.push(label("next_to"));
            }
            if arrived && grabs {
                labels.push(label("hold"));
            }
            FrameRecord {
                frame: u64::from(i as u32),
                observation: Observation {
                    time_s: t,
                    entities: vec![cup, person],
                },
                labels,
            }
        })
        .collect();
    Episode::new(format!("walk-{speed}"), frames).expect("evenly spaced")
}

fn options(seed: u64) -> TrainOptions {
    TrainOptions {
        detection_epochs: 6,
        anticipation_epochs: 2,
        fine_tune_epochs: 1,
        epoch_size: 32,
        batch_size: 8,
        peak_learning_rate: 1e-2,
        clip_norm: 1.0,
        seed,
        ..TrainOptions::default()
    }
}

#[test]
fn a_few_epochs_of_the_tiny_preset_lower_the_loss_and_repeat_per_seed() {
    let episodes = vec![
        episode(25.0, true),
        episode(35.0, false),
        episode(45.0, true),
    ];
    let windows = all_windows(&episodes, 1);
    assert!(windows.len() > 50);
    let setup = ModelSetup::seeded("tiny", 1).expect("tiny preset");
    let mut batches = 0;
    let trained = train(&setup, &episodes, &windows, &options(3), |p| {
        assert!(p.loss.is_finite());
        batches += 1;
    })
    .expect("training runs");
    // Stages of 6 + 2 + 1 epochs, 4 batches each.
    assert_eq!(batches, 9 * 4);
    let stage1: Vec<f32> = trained
        .epoch_losses
        .iter()
        .filter(|(s, _)| *s == 1)
        .map(|(_, l)| *l)
        .collect();
    // Epoch 0 runs at 1e-4 × peak (ST-Gaze's schedule); compare it with the last epoch.
    let (first, last) = (stage1[0], stage1[stage1.len() - 1]);
    assert!(
        last < 0.7 * first,
        "stage-1 loss {first} → {last}: {stage1:?}"
    );

    // Stage 3 (fine-tuning, every head) ran once and kept the loss finite.
    let stage3: Vec<f32> = trained
        .epoch_losses
        .iter()
        .filter(|(s, _)| *s == 3)
        .map(|(_, l)| *l)
        .collect();
    assert!(stage3.len() == 1 && stage3[0].is_finite(), "{stage3:?}");

    let again = train(&setup, &episodes, &windows, &options(3), |_| {}).expect("training runs");
    assert_eq!(trained.epoch_losses, again.epoch_losses);

    // The weights file round-trips with its metadata.
    let dir = std::env::temp_dir().join(format!("hoi-train-loop-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("tiny.safetensors");
    save(
        &path,
        &trained.varmap,
        &setup,
        &[("command", "test".into())],
    )
    .expect("save");
    let loaded = load_cpu(&path).expect("load");
    assert_eq!(
        loaded.metadata.get("command").map(String::as_str),
        Some("test")
    );
    assert_eq!(loaded.setup.classes, setup.classes);
    std::fs::remove_dir_all(&dir).ok();
}

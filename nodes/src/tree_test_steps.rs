//! Tree-test step fields that need this crate's resources (`predictions:`), so trees such as
//! `pour.xml` are tested without a perception source.

use bt_engine::Resources;
use bt_engine::Tree;
use bt_engine::tree_test::StepExtension;

use crate::PerceptionState;

/// `predictions: [ { human: 1, object: "cup#1", interaction: next_to, horizon_s: 3,
/// confidence: 0.72 } ]` — replaces the [`PerceptionState`]'s predictions at the step's
/// time (a later `advance_ms` ages them).
#[derive(Debug, Default, Clone, Copy)]
pub struct PredictionsStep;

impl StepExtension for PredictionsStep {
    fn field(&self) -> &str {
        "predictions"
    }

    fn prepare(&self, resources: &mut Resources) {
        resources.get_or_default::<PerceptionState>();
    }

    fn apply(&self, value: &serde_json::Value, tree: &mut Tree) -> Result<(), String> {
        let now = tree.clock().now();
        tree.resources_mut()
            .get_or_default::<PerceptionState>()
            .set_predictions_json(now, value)
    }
}

/// Every step extension of this crate, for `hoi-bt test` and `cargo test`.
pub fn tree_test_steps() -> Vec<&'static dyn StepExtension> {
    vec![&PredictionsStep]
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use bt_engine::Registry;
    use bt_engine::tree_test::run_str_with;

    use super::*;

    #[test]
    fn predictions_feed_hoi_conditions_and_age_with_advance_ms() {
        let mut r = Registry::with_builtins();
        r.add_plugin(crate::plugin).unwrap();
        let report = run_str_with(
            "t.yaml",
            None,
            r#"
cases:
  - name: next_to_then_stale
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <HoiCondition human="*" object="cup" interaction="next_to" horizon="3"
                      threshold="0.5" max_age="0.5"/>
      </BehaviorTree></root>
    ticks:
      - predictions: [ { human: 1, object: "cup#1", interaction: next_to, horizon_s: 3, confidence: 0.72 } ]
        expect_status: SUCCESS
      - advance_ms: 1000
        expect_status: FAILURE
"#,
            &Arc::new(r),
            &tree_test_steps(),
        );
        assert_eq!(report.failed(), 0, "{}", report.render_failures());
    }
}

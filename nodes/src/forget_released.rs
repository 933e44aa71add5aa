//! `ForgetReleased`: removes from an [`InstanceList`] every instance its holder has let go of
//! (or, generally, stopped the `interaction` with) for `after` seconds.
//!
//! A bartender's "served" mark belongs to one hold: once the cup is put down, the next person
//! who takes it is a new request. The tree keeps the cups it must not pour into again (served
//! or given up on) in a list that `HoiCondition`'s `exclude` reads; this node, ticked every
//! tick (under a `ReactiveSequence`), takes a cup off that list once the person who held it
//! has been seen not holding it (their detected confidence at horizon 0 at or below
//! `threshold`, and nobody else's above it) for `after` seconds.
//!
//! Only the holder's reported pair is evidence of a release. Perception that is not fresh, or
//! that reports no pair of the holder with the cup (they carried it out of the camera's
//! view), restarts the time; so does somebody else's low confidence (they do not hold it, the
//! holder out of view may). Until the node has seen who holds a listed cup, any reported pair
//! at or below the threshold counts.

use std::collections::HashMap;
use std::time::Duration;

use bt_engine::{Ctx, NodeError, NodeManifest, NodeResult, PortSpec, Status, SyncAction, Value};
use hoi_perception::prediction::HORIZON_TOLERANCE_S;
use hoi_perception::{Health, HoiPrediction, Interaction, ObjectInstance, TrackId};

use crate::instance_list::InstanceList;
use crate::perception_state::PerceptionState;

/// Predictions older than this are no evidence (HoiCondition's default `max_age`).
const MAX_AGE_S: f64 = 0.5;

/// How long a hold must be seen without a break before it counts (the pour branch's dwell):
/// a single noisy frame above the threshold neither restarts a release nor names a new
/// holder.
const HELD_DWELL_S: f64 = 0.3;

/// What the node knows of one listed instance.
#[derive(Debug, Clone, Default, PartialEq)]
struct Watch {
    /// The human last seen holding it (confidence above the threshold).
    holder: Option<TrackId>,
    /// Since when somebody has been seen holding it without a break.
    held_since: Option<Duration>,
    /// Since when the holder has been seen not holding it.
    released_since: Option<Duration>,
}

/// The `ForgetReleased` node (see the module documentation).
#[derive(Debug, Default)]
pub struct ForgetReleased {
    /// Per listed instance.
    watches: HashMap<ObjectInstance, Watch>,
    /// The previous tick's time: a longer gap than [`MAX_AGE_S`] restarts every timer.
    last_tick: Option<Duration>,
}

/// What one tick's perception says of one instance.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Seen {
    /// The most confident human above the threshold, if any.
    held_by: Option<TrackId>,
    /// Nobody above the threshold, and the holder (or, with no holder known yet, anybody)
    /// reported at or below it: evidence of a release.
    let_go: bool,
}

impl ForgetReleased {
    /// The fresh pairs of the `interaction` at horizon 0 with `instance`.
    fn pairs<'a>(
        state: &'a PerceptionState,
        now: Duration,
        interaction: &'a Interaction,
        instance: &'a ObjectInstance,
    ) -> impl Iterator<Item = &'a HoiPrediction> + 'a {
        let fresh = state.health == Health::Fresh
            && now.saturating_sub(state.time).as_secs_f64() <= MAX_AGE_S;
        state.predictions.iter().filter(move |p| {
            fresh
                && &p.interaction == interaction
                && p.horizon_s.abs() <= HORIZON_TOLERANCE_S
                && p.object == instance.track
                && p.object_class == instance.class
                && p.confidence.is_finite()
                && now.saturating_sub(p.time).as_secs_f64() <= MAX_AGE_S
        })
    }

    /// What this tick says of `instance`, whose holder (if known) is `holder`.
    fn look(
        holder: Option<TrackId>,
        state: &PerceptionState,
        now: Duration,
        interaction: &Interaction,
        instance: &ObjectInstance,
        threshold: f64,
    ) -> Seen {
        let mut best: Option<&HoiPrediction> = None;
        let mut any = false;
        let mut holder_reported = false;
        for p in Self::pairs(state, now, interaction, instance) {
            any = true;
            holder_reported |= Some(p.human) == holder;
            if p.confidence > threshold && best.is_none_or(|b| p.confidence > b.confidence) {
                best = Some(p);
            }
        }
        Seen {
            held_by: best.map(|p| p.human),
            let_go: best.is_none()
                && if holder.is_some() {
                    holder_reported
                } else {
                    any
                },
        }
    }
}

impl SyncAction for ForgetReleased {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let list = ctx.try_input::<InstanceList>("list")?.unwrap_or_default();
        let interaction = Interaction::from_name(ctx.input::<String>("interaction")?.trim());
        let threshold = ctx.input::<f64>("threshold")?;
        if !(threshold.is_finite() && (0.0..=1.0).contains(&threshold)) {
            return Err(NodeError::new(format!(
                "port `threshold`: {threshold} is not a confidence in [0, 1]"
            )));
        }
        let after = ctx.input::<f64>("after")?;
        if !(after.is_finite() && after >= 0.0) {
            return Err(NodeError::new(format!(
                "port `after`: {after} s must be a finite, non-negative duration"
            )));
        }
        let now = ctx.now();
        if self
            .last_tick
            .is_some_and(|t| now.saturating_sub(t).as_secs_f64() > MAX_AGE_S)
        {
            for w in self.watches.values_mut() {
                w.released_since = None;
            }
        }
        self.last_tick = Some(now);
        let state = ctx.resource::<PerceptionState>().ok_or_else(|| {
            NodeError::new("the resource `PerceptionState` is missing (no perception source)")
        })?;
        let mut kept = InstanceList::new();
        let mut forgot = false;
        for entry in list.entries() {
            let w = self.watches.entry(entry.instance.clone()).or_default();
            let seen = Self::look(
                w.holder,
                state,
                now,
                &interaction,
                &entry.instance,
                threshold,
            );
            let mut keep = true;
            match seen.held_by {
                Some(h) => {
                    let since = *w.held_since.get_or_insert(now);
                    if w.holder.is_none()
                        || now.saturating_sub(since).as_secs_f64() + 1e-9 >= HELD_DWELL_S
                    {
                        w.holder = Some(h);
                        w.released_since = None;
                    }
                }
                None if seen.let_go => {
                    w.held_since = None;
                    let since = *w.released_since.get_or_insert(now);
                    keep = now.saturating_sub(since).as_secs_f64() + 1e-9 < after;
                }
                None => {
                    w.held_since = None;
                    w.released_since = None;
                }
            }
            if keep {
                kept.add(entry.instance.clone(), entry.reason.clone());
            } else {
                self.watches.remove(&entry.instance);
                forgot = true;
            }
        }
        self.watches.retain(|i, _| kept.contains(i));
        if forgot {
            ctx.set_output("list", kept.clone())?;
        }
        let count = Value::Int(kept.len() as i64);
        if let Some(key) = ctx.port_key("count") {
            if ctx.get(key) != Some(&count) {
                ctx.set_output("count", count)?;
            }
        }
        Ok(Status::Success)
    }
}

/// The registry entry of `ForgetReleased`.
pub fn manifest() -> NodeManifest {
    NodeManifest::sync_action("ForgetReleased", |_| Ok(ForgetReleased::default()))
        .describe(
            "removes from an instance list every instance nobody has had the interaction with \
             (detected confidence at or below the threshold) for `after` seconds — a served \
             cup that was put down is a new request when it is taken again; tick it every \
             tick (under a ReactiveSequence); SUCCESS",
        )
        .needs::<PerceptionState>()
        .port(
            PortSpec::inout::<InstanceList>("list")
                .required()
                .description("the list, a blackboard entry such as {handled} (missing: the empty list)"),
        )
        .port(
            PortSpec::input::<String>("interaction")
                .default("hold")
                .description("the VidHOI predicate whose end releases an instance, e.g. `hold`"),
        )
        .port(
            PortSpec::input::<f64>("threshold")
                .default("0.5")
                .description("confidence at or below which nobody has the interaction, a probability in [0, 1] (unitless)"),
        )
        .port(
            PortSpec::input::<f64>("after")
                .default("2")
                .unit("s")
                .description("how long in s an instance must stay released before it leaves the list (bridges a missed detection)"),
        )
        .port(
            PortSpec::output::<i64>("count")
                .description("the number of instances left in the list (unitless)"),
        )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hold(human: u32, cup: u32, confidence: f64, t: Duration) -> HoiPrediction {
        HoiPrediction {
            time: t,
            human: TrackId(human),
            object: TrackId(cup),
            object_class: "cup".into(),
            interaction: Interaction::from_name("hold"),
            horizon_s: 0.0,
            confidence,
        }
    }

    fn look(
        holder: Option<u32>,
        s: &PerceptionState,
        t: Duration,
        cup: u32,
    ) -> (Option<u32>, bool) {
        let i = ObjectInstance::new("cup", cup);
        let seen = ForgetReleased::look(
            holder.map(TrackId),
            s,
            t,
            &Interaction::from_name("hold"),
            &i,
            0.5,
        );
        (seen.held_by.map(|h| h.0), seen.let_go)
    }

    #[test]
    fn only_the_holder_letting_go_is_a_release() {
        let mut s = PerceptionState::new();
        let t = Duration::from_secs(1);
        assert_eq!(look(None, &s, t, 1), (None, false), "lost");
        s.set_predictions(t, vec![hold(101, 1, 0.9, t), hold(102, 1, 0.2, t)]);
        assert_eq!(look(None, &s, t, 1), (Some(101), false));
        assert_eq!(
            look(None, &s, t, 3),
            (None, false),
            "no pair reported (out of view): no evidence"
        );
        // The holder walked out of view; somebody else's low pair says nothing of them.
        s.set_predictions(t, vec![hold(102, 1, 0.2, t)]);
        assert_eq!(look(Some(101), &s, t, 1), (None, false));
        assert_eq!(
            look(None, &s, t, 1),
            (None, true),
            "holder unknown: any low pair"
        );
        // The holder is seen without it: a release.
        s.set_predictions(t, vec![hold(101, 1, 0.1, t), hold(102, 1, 0.2, t)]);
        assert_eq!(look(Some(101), &s, t, 1), (None, true));
        // Stale reports are no evidence.
        let late = t + Duration::from_secs(1);
        assert_eq!(look(Some(101), &s, late, 1), (None, false));
    }
}

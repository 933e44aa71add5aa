//! `HoiCondition`: SUCCESS when a human–object interaction is predicted (DESIGN.md §4).
//!
//! Matching: predictions of the `interaction` at `horizon` whose human is `human` (or any,
//! `*`) and whose object is the instance `object` (`cup#2`), of the class `object` (`cup`)
//! or any (`*`), observed at most `max_age` ago. Evidence is the highest confidence among
//! them (ties: lowest human id, then instance). With no match the evidence is unknown and
//! the condition fails, except for `compare="below"` while the source is fresh: a fresh
//! source that reports no such pair is evidence of absence (confidence 0).
//!
//! The comparison has hysteresis: `above` switches on when the evidence exceeds `enter` and
//! off when it falls below `exit` (`below` mirrors this); both default to `threshold`.
//! SUCCESS once it has been on for `dwell` seconds; with `still`, only while the matched
//! object's tracked pose stays within `still` m of where it was when the dwell began (an
//! object that moves farther restarts the dwell: a cup carried off is no cup to pour into). Unknown evidence, or a gap of more than
//! `max_age` since the node's previous tick, resets it. On SUCCESS it writes the matched
//! instance, its confidence and its pose to the connected output ports.
//!
//! Instances listed in the [`InstanceList`]s `exclude` and `also_exclude` are ignored (the
//! cups already served or given up on): with `compare="below"` a fresh source reporting only
//! excluded pairs is evidence of absence. `pick="earliest"` (with `compare="above"`) chooses,
//! among the pairs above the threshold, the one whose confidence has been above it the
//! longest ([`PerceptionState::onset`]) — the first hold detected is served first — instead of
//! the most confident one.

use std::time::Duration;

use bt_engine::def::NodeDef;
use bt_engine::diagnostic::Diagnostic;
use bt_engine::registry::is_blackboard_ref;
use bt_engine::{
    Condition, Ctx, NodeError, NodeManifest, NodeResult, PortSpec, PortValue, Status, Value,
};
use hoi_perception::ids::is_valid_class;
use hoi_perception::prediction::HORIZON_TOLERANCE_S;
use hoi_perception::{Health, HoiPrediction, Interaction, ObjectInstance, TrackId};

use crate::instance_list::InstanceList;
use crate::perception_state::PerceptionState;
use crate::pose::PoseValue;

/// Which humans a condition looks at.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum HumanSelector {
    /// Any human (`*`).
    Any,
    /// The human with this track id.
    Track(TrackId),
}

impl HumanSelector {
    /// Parses `*` or a track id.
    pub fn parse(s: &str) -> Result<Self, String> {
        match s.trim() {
            "*" => Ok(HumanSelector::Any),
            t => t.parse::<TrackId>().map(HumanSelector::Track).map_err(|_| {
                format!("`{s}` is not a human (expected a track id such as 1, or `*`)")
            }),
        }
    }

    /// Whether `human` is selected.
    pub fn matches(&self, human: TrackId) -> bool {
        match self {
            HumanSelector::Any => true,
            HumanSelector::Track(t) => *t == human,
        }
    }
}

/// Which objects a condition looks at.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ObjectSelector {
    /// Any object (`*`).
    Any,
    /// Every object of a class (`cup`).
    Class(String),
    /// One instance (`cup#2`).
    Instance(ObjectInstance),
}

impl ObjectSelector {
    /// Parses `*`, a class or an instance.
    pub fn parse(s: &str) -> Result<Self, String> {
        let t = s.trim();
        if t == "*" {
            return Ok(ObjectSelector::Any);
        }
        if t.contains('#') {
            return t
                .parse::<ObjectInstance>()
                .map(ObjectSelector::Instance)
                .map_err(|e| e.to_string());
        }
        if is_valid_class(t) {
            Ok(ObjectSelector::Class(t.to_string()))
        } else {
            Err(format!(
                "`{s}` is not an object (expected a class such as `cup`, an instance such as `cup#2`, or `*`)"
            ))
        }
    }

    /// Whether the prediction's object is selected.
    pub fn matches(&self, p: &HoiPrediction) -> bool {
        match self {
            ObjectSelector::Any => true,
            ObjectSelector::Class(c) => &p.object_class == c,
            ObjectSelector::Instance(i) => p.object == i.track && p.object_class == i.class,
        }
    }
}

/// `above` or `below`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Compare {
    /// SUCCESS when the confidence is above the threshold.
    Above,
    /// SUCCESS when the confidence is below the threshold.
    Below,
}

impl Compare {
    /// Parses `above` or `below`.
    pub fn parse(s: &str) -> Result<Self, String> {
        match s.trim() {
            "above" => Ok(Compare::Above),
            "below" => Ok(Compare::Below),
            _ => Err(format!(
                "`{s}` is not a comparison (expected `above` or `below`)"
            )),
        }
    }
}

/// Which of several matching pairs a condition reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pick {
    /// The most confident pair (ties: lowest human id, then instance).
    Confident,
    /// The pair above the threshold for the longest time (onset order); with none above
    /// it, the most confident one.
    Earliest,
}

impl Pick {
    /// Parses `confident` or `earliest`.
    pub fn parse(s: &str) -> Result<Self, String> {
        match s.trim() {
            "confident" => Ok(Pick::Confident),
            "earliest" => Ok(Pick::Earliest),
            _ => Err(format!(
                "`{s}` is not a pick (expected `confident` or `earliest`)"
            )),
        }
    }
}

/// The node's settings, read from its ports at every tick (they may come from the blackboard).
#[derive(Debug, Clone, PartialEq)]
pub struct HoiQuery {
    /// Which humans.
    pub human: HumanSelector,
    /// Which objects.
    pub object: ObjectSelector,
    /// The predicate.
    pub interaction: Interaction,
    /// The horizon τ in seconds.
    pub horizon_s: f64,
    /// Above or below.
    pub compare: Compare,
    /// Confidence that switches the condition on.
    pub enter: f64,
    /// Confidence that switches it off.
    pub exit: f64,
    /// Oldest usable prediction, in seconds.
    pub max_age_s: f64,
    /// Seconds the comparison must hold before SUCCESS.
    pub dwell_s: f64,
    /// Instances to ignore (`exclude` and `also_exclude` together).
    pub exclude: Vec<ObjectInstance>,
    /// Which matching pair to report.
    pub pick: Pick,
}

fn probability(name: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() && (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("port `{name}`: {v} is not a confidence in [0, 1]"))
    }
}

fn non_negative(name: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(format!(
            "port `{name}`: {v} s must be a finite, non-negative duration"
        ))
    }
}

impl HoiQuery {
    /// Checks the combination of `compare`, `enter` and `exit`.
    fn check_hysteresis(compare: Compare, enter: f64, exit: f64) -> Result<(), String> {
        match compare {
            Compare::Above if exit > enter => Err(format!(
                "with compare=\"above\", `exit` ({exit}) must not exceed `enter` ({enter})"
            )),
            Compare::Below if exit < enter => Err(format!(
                "with compare=\"below\", `exit` ({exit}) must not be below `enter` ({enter})"
            )),
            _ => Ok(()),
        }
    }

    fn read(ctx: &Ctx<'_>) -> Result<Self, NodeError> {
        let err = NodeError::new;
        let human = HumanSelector::parse(&ctx.input::<String>("human")?).map_err(err)?;
        let object = ObjectSelector::parse(&ctx.input::<String>("object")?).map_err(err)?;
        let interaction = Interaction::from_name(&ctx.input::<String>("interaction")?);
        let horizon_s = non_negative("horizon", ctx.input::<f64>("horizon")?).map_err(err)?;
        let compare = Compare::parse(&ctx.input::<String>("compare")?).map_err(err)?;
        let threshold = probability("threshold", ctx.input::<f64>("threshold")?).map_err(err)?;
        let enter = match ctx.try_input::<f64>("enter")? {
            Some(v) => probability("enter", v).map_err(err)?,
            None => threshold,
        };
        let exit = match ctx.try_input::<f64>("exit")? {
            Some(v) => probability("exit", v).map_err(err)?,
            None => threshold,
        };
        Self::check_hysteresis(compare, enter, exit).map_err(err)?;
        let max_age_s = non_negative("max_age", ctx.input::<f64>("max_age")?).map_err(err)?;
        let dwell_s = non_negative("dwell", ctx.input::<f64>("dwell")?).map_err(err)?;
        let mut exclude = Vec::new();
        for port in ["exclude", "also_exclude"] {
            if let Some(list) = ctx.try_input::<InstanceList>(port)? {
                exclude.extend(list.entries().iter().map(|e| e.instance.clone()));
            }
        }
        let pick = Pick::parse(&ctx.input::<String>("pick")?).map_err(err)?;
        Self::check_pick(compare, pick).map_err(err)?;
        Ok(HoiQuery {
            human,
            object,
            interaction,
            horizon_s,
            compare,
            enter,
            exit,
            max_age_s,
            dwell_s,
            exclude,
            pick,
        })
    }

    /// `pick="earliest"` orders pairs by how long they have been above the threshold, which
    /// only `compare="above"` defines.
    fn check_pick(compare: Compare, pick: Pick) -> Result<(), String> {
        if compare == Compare::Below && pick == Pick::Earliest {
            Err("pick=\"earliest\" needs compare=\"above\"".to_owned())
        } else {
            Ok(())
        }
    }

    /// The matching fresh prediction at `now` that the condition reports (see [`Pick`]);
    /// `on`: whether the condition is on (with `earliest`, onsets are measured above `exit`
    /// while on and above `enter` while off).
    pub fn best<'a>(
        &self,
        state: &'a PerceptionState,
        now: Duration,
        on: bool,
    ) -> Option<&'a HoiPrediction> {
        let matching = state.predictions.iter().filter(|p| {
            p.interaction == self.interaction
                && (p.horizon_s - self.horizon_s).abs() < HORIZON_TOLERANCE_S
                && self.human.matches(p.human)
                && self.object.matches(p)
                && p.confidence.is_finite()
                && p.age_s(now) <= self.max_age_s
                && !self
                    .exclude
                    .iter()
                    .any(|i| i.track == p.object && i.class == p.object_class)
        });
        let by_confidence = |a: &&HoiPrediction, b: &&HoiPrediction| {
            b.confidence
                .total_cmp(&a.confidence)
                .then(a.human.cmp(&b.human))
                .then(a.object_class.cmp(&b.object_class))
                .then(a.object.cmp(&b.object))
        };
        match self.pick {
            Pick::Confident => matching.min_by(by_confidence),
            Pick::Earliest => {
                let level = if on { self.exit } else { self.enter };
                let earliest = matching
                    .clone()
                    .filter_map(|p| state.onset(p, level).map(|t| (t, p)))
                    .min_by(|(ta, a), (tb, b)| ta.cmp(tb).then(by_confidence(a, b)))
                    .map(|(_, p)| p);
                earliest.or_else(|| matching.min_by(by_confidence))
            }
        }
    }
}

/// The `HoiCondition` node (see the module documentation).
#[derive(Debug, Default)]
pub struct HoiCondition {
    on: bool,
    on_since: Option<Duration>,
    last_tick: Option<Duration>,
    /// With `pick="earliest"`: the instance the dwell is being measured for.
    dwell_instance: Option<ObjectInstance>,
    /// With `still`: where the matched object was when the dwell began.
    dwell_position: Option<nalgebra::Vector3<f64>>,
}

impl HoiCondition {
    fn reset(&mut self) {
        self.on = false;
        self.on_since = None;
        self.dwell_position = None;
    }

    /// Writes `value` to output `port` if it is connected and the entry differs.
    fn write(ctx: &mut Ctx<'_>, port: &str, value: Value) -> Result<(), NodeError> {
        let Some(key) = ctx.port_key(port) else {
            return Ok(());
        };
        if ctx.get(key) == Some(&value) {
            return Ok(());
        }
        ctx.set_output(port, value)
    }
}

impl Condition for HoiCondition {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let q = HoiQuery::read(ctx)?;
        let still = match ctx.try_input::<f64>("still")? {
            Some(v) if v.is_finite() && v >= 0.0 => Some(v),
            Some(v) => {
                return Err(NodeError::new(format!(
                    "port `still`: {v} m must be finite and ≥ 0"
                )));
            }
            None => None,
        };
        let now = ctx.now();
        let state = ctx.resource::<PerceptionState>().ok_or_else(|| {
            NodeError::new("the resource `PerceptionState` is missing (no perception source)")
        })?;
        if self
            .last_tick
            .is_some_and(|t| now.saturating_sub(t).as_secs_f64() > q.max_age_s)
        {
            self.reset();
        }
        self.last_tick = Some(now);
        let best = q.best(state, now, self.on).cloned();
        let source_fresh = state.health == Health::Fresh
            && now.saturating_sub(state.time).as_secs_f64() <= q.max_age_s;
        let evidence = match (&best, q.compare) {
            (Some(p), _) => Some(p.confidence),
            (None, Compare::Below) if source_fresh => Some(0.0),
            (None, _) => None,
        };
        let Some(c) = evidence else {
            self.reset();
            return Ok(Status::Failure);
        };
        self.on = match (q.compare, self.on) {
            (Compare::Above, false) => c > q.enter,
            (Compare::Above, true) => c >= q.exit,
            (Compare::Below, false) => c < q.enter,
            (Compare::Below, true) => c <= q.exit,
        };
        if !self.on {
            self.on_since = None;
            self.dwell_position = None;
            return Ok(Status::Failure);
        }
        // With `earliest` the dwell belongs to one pair: another one restarts it.
        if q.pick == Pick::Earliest {
            let instance = best.as_ref().map(HoiPrediction::instance);
            if instance != self.dwell_instance {
                self.on_since = None;
                self.dwell_position = None;
                self.dwell_instance = instance;
            }
        }
        let since = *self.on_since.get_or_insert(now);
        // `still`: the dwell counts only while the object stays where it was when it began
        // (a cup taken and carried off at once is no cup to pour into).
        if let Some(limit) = still {
            let here = best
                .as_ref()
                .and_then(|p| state.pose_of(&p.instance()))
                .map(|o| o.pose.position);
            if let Some(here) = here {
                match self.dwell_position {
                    Some(start) if (here - start).norm() > limit => {
                        self.on_since = Some(now);
                        self.dwell_position = Some(here);
                        return Ok(Status::Failure);
                    }
                    Some(_) => {}
                    None => self.dwell_position = Some(here),
                }
            }
        }
        if now.saturating_sub(since).as_secs_f64() + 1e-9 < q.dwell_s {
            return Ok(Status::Failure);
        }
        let pose = best
            .as_ref()
            .and_then(|p| state.pose_of(&p.instance()))
            .map(|o| PoseValue::from(o.pose));
        Self::write(ctx, "confidence", Value::Double(c))?;
        if let Some(p) = &best {
            Self::write(ctx, "instance", Value::str(p.instance().to_string()))?;
        }
        if let Some(pose) = pose {
            Self::write(ctx, "pose", pose.into_value())?;
        }
        Ok(Status::Success)
    }
}

/// Load-time checks of literal ports (blackboard references are checked at tick time).
fn check(def: &NodeDef) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let lit = |name: &str| {
        def.attr(name)
            .filter(|a| !is_blackboard_ref(&a.value))
            .map(|a| (a.value.clone(), a.value_span))
    };
    let mut bad = |span, msg: String| out.push(Diagnostic::at(span, msg, "here"));
    if let Some((v, span)) = lit("human") {
        if let Err(e) = HumanSelector::parse(&v) {
            bad(span, e);
        }
    }
    if let Some((v, span)) = lit("object") {
        if let Err(e) = ObjectSelector::parse(&v) {
            bad(span, e);
        }
    }
    let compare = lit("compare").map(|(v, span)| match Compare::parse(&v) {
        Ok(c) => Some(c),
        Err(e) => {
            bad(span, e);
            None
        }
    });
    let number =
        |name: &str| lit(name).and_then(|(v, span)| f64::parse(&v).ok().map(|x| (x, span)));
    for name in ["threshold", "enter", "exit"] {
        if let Some((x, span)) = number(name) {
            if let Err(e) = probability(name, x) {
                bad(span, e);
            }
        }
    }
    for name in ["horizon", "max_age", "dwell"] {
        if let Some((x, span)) = number(name) {
            if let Err(e) = non_negative(name, x) {
                bad(span, e);
            }
        }
    }
    let compare = match compare {
        Some(Some(c)) => Some(c),
        Some(None) => None,
        None => Some(Compare::Above),
    };
    if let Some((v, span)) = lit("pick") {
        match Pick::parse(&v) {
            Err(e) => bad(span, e),
            Ok(p) => {
                if let Some(Err(e)) = compare.map(|c| HoiQuery::check_pick(c, p)) {
                    bad(span, e);
                }
            }
        }
    }
    for name in ["exclude", "also_exclude"] {
        if let Some((v, span)) = lit(name) {
            if let Err(e) = <InstanceList as PortValue>::parse(&v) {
                bad(span, e);
            }
        }
    }
    let threshold = number("threshold").map(|(x, _)| x).or(Some(0.5));
    if let (Some(c), Some(t)) = (compare, threshold) {
        let enter = number("enter");
        let exit = number("exit");
        if enter.is_some() || exit.is_some() {
            let e = enter.as_ref().map(|(x, _)| *x).unwrap_or(t);
            let x = exit.as_ref().map(|(x, _)| *x).unwrap_or(t);
            if let Err(msg) = HoiQuery::check_hysteresis(c, e, x) {
                let span = exit.or(enter).map(|(_, s)| s);
                if let Some(span) = span {
                    bad(span, msg);
                }
            }
        }
    }
    if let Some((v, span)) = lit("interaction") {
        let i = Interaction::from_name(&v);
        if !i.is_known() {
            let d = Diagnostic::at(
                span,
                format!("`{v}` is not a VidHOI predicate"),
                "unknown predicate",
            )
            .suggest(&v, Interaction::known_names());
            // Only a likely typo is an error: other names may come from an external model.
            if d.help.is_some() {
                out.push(d);
            }
        }
    }
    out
}

/// The registry entry of `HoiCondition`.
pub fn manifest() -> NodeManifest {
    NodeManifest::condition("HoiCondition", |_| Ok(HoiCondition::default()))
        .describe(
            "SUCCESS when a human–object interaction is predicted above (or below) a confidence \
             threshold at a horizon, with optional hysteresis and dwell; outputs the matched \
             object instance, its confidence and its pose",
        )
        .needs::<PerceptionState>()
        .with_check(check)
        .port(
            PortSpec::input::<String>("human")
                .default("*")
                .description("the human's track id (e.g. `1`), or `*` for any human"),
        )
        .port(
            PortSpec::input::<String>("object")
                .required()
                .description("an object class (`cup`), one instance (`cup#2`), or `*` for any object"),
        )
        .port(
            PortSpec::input::<String>("interaction")
                .required()
                .description("the VidHOI predicate, e.g. `next_to` or `hold`"),
        )
        .port(
            PortSpec::input::<f64>("horizon")
                .default("0")
                .unit("s")
                .description("anticipation horizon τ in s: the prediction for the state at t + τ (0: detection)"),
        )
        .port(
            PortSpec::input::<f64>("threshold")
                .default("0.5")
                .description("confidence threshold, a probability in [0, 1] (unitless); `enter`/`exit` default to it"),
        )
        .port(
            PortSpec::input::<String>("compare")
                .default("above")
                .description("`above`: SUCCESS when the confidence exceeds the threshold; `below`: when it is under it"),
        )
        .port(
            PortSpec::input::<f64>("max_age")
                .default("0.5")
                .unit("s")
                .description("predictions observed more than this many s ago count as no evidence"),
        )
        .port(
            PortSpec::input::<f64>("enter")
                .description("hysteresis: the confidence in [0, 1] (unitless) that switches the condition on (default: threshold)"),
        )
        .port(
            PortSpec::input::<f64>("exit")
                .description("hysteresis: the confidence in [0, 1] (unitless) that switches it off again (default: threshold)"),
        )
        .port(
            PortSpec::input::<f64>("dwell")
                .default("0")
                .unit("s")
                .description("how long in s the comparison must hold without interruption before SUCCESS"),
        )
        .port(
            PortSpec::input::<f64>("still")
                .unit("m")
                .description("the dwell counts only while the matched object's tracked pose stays within this many m of where it was when the dwell began; moving farther restarts it (unset: no such check)"),
        )
        .port(
            PortSpec::input::<InstanceList>("exclude")
                .description(
                    "object instances to ignore, an instance list such as {served} \
                     (`cup#1;cup#3`; unset or a missing entry: none)",
                ),
        )
        .port(
            PortSpec::input::<InstanceList>("also_exclude")
                .description("more instances to ignore, e.g. {failed} (unset or a missing entry: none)"),
        )
        .port(
            PortSpec::input::<String>("pick")
                .default("confident")
                .description(
                    "which matching pair to report: `confident` (the most confident) or \
                     `earliest` (above the threshold the longest: onset order; compare=\"above\" only)",
                ),
        )
        .port(
            PortSpec::output::<String>("instance")
                .description("on SUCCESS: the matched object instance, e.g. `cup#2`"),
        )
        .port(
            PortSpec::output::<f64>("confidence")
                .description("on SUCCESS: the matched confidence, a probability in [0, 1] (unitless)"),
        )
        .port(
            PortSpec::output::<PoseValue>("pose")
                .unit("m")
                .description("on SUCCESS: the matched object's pose `x;y;z;qw;qx;qy;qz` (position in m), if tracked"),
        )
}

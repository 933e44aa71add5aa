//! Per-node pre- and post-tick hooks: breakpoints, forced results (fault injection) and
//! custom callbacks, selected by uid or by path pattern. The inspector and the tree tests
//! reach into a running tree only through these.

use crate::event::NodeInfo;
use crate::status::Status;

/// Which nodes a hook applies to.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum NodeSelector {
    /// One node by uid (resolved to its path, so it survives hot reloads).
    Uid(u32),
    /// Nodes whose path matches a pattern: `*` matches within one path segment, `**` any
    /// number of segments (`Main/**/Gripper*`).
    Path(String),
}

/// Identifies an installed hook.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct HookId(pub u64);

/// What a breakpoint handler tells the engine to do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resume {
    /// Tick the node normally.
    Continue,
    /// Do not tick it; use this status (logged).
    Force(Status),
}

/// Called when a breakpoint is hit, before the node is ticked. It may block (the inspector
/// waits for the user here); simulated time does not advance meanwhile.
pub trait BreakHandler: Send {
    /// The tree is paused before `node`'s tick in tick `tick`.
    fn on_break(&mut self, node: &NodeInfo, tick: u64) -> Resume;
}

/// A pre-tick callback: `Some(status)` replaces the tick (logged as a forced result).
pub type PreTickFn = Box<dyn FnMut(&NodeInfo) -> Option<Status> + Send>;
/// A post-tick callback: `Some(status)` replaces the result.
pub type PostTickFn = Box<dyn FnMut(&NodeInfo, Status) -> Option<Status> + Send>;

/// What a hook does.
pub enum HookAction {
    /// Pause before the node's tick and ask the [`BreakHandler`].
    Breakpoint,
    /// Return `status` instead of ticking; `once` removes the hook after it fired.
    Force {
        /// The forced status.
        status: Status,
        /// Fire only once.
        once: bool,
    },
    /// A custom pre-tick callback.
    PreTick(PreTickFn),
    /// A custom post-tick callback.
    PostTick(PostTickFn),
}

impl std::fmt::Debug for HookAction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            HookAction::Breakpoint => f.write_str("Breakpoint"),
            HookAction::Force { status, once } => write!(f, "Force({status}, once={once})"),
            HookAction::PreTick(_) => f.write_str("PreTick(..)"),
            HookAction::PostTick(_) => f.write_str("PostTick(..)"),
        }
    }
}

#[derive(Debug)]
pub(crate) struct Hook {
    pub id: HookId,
    pub pattern: String,
    pub action: HookAction,
}

/// Matches a node path against a pattern (`*` within a segment, `**` across segments).
pub fn path_matches(pattern: &str, path: &str) -> bool {
    let p: Vec<&str> = pattern.split('/').collect();
    let s: Vec<&str> = path.split('/').collect();
    match_segments(&p, &s)
}

fn match_segments(p: &[&str], s: &[&str]) -> bool {
    match p.split_first() {
        None => s.is_empty(),
        Some((&"**", rest)) => (0..=s.len()).any(|i| match_segments(rest, &s[i..])),
        Some((first, rest)) => match s.split_first() {
            Some((seg, srest)) => glob(first, seg) && match_segments(rest, srest),
            None => false,
        },
    }
}

fn glob(p: &str, s: &str) -> bool {
    let pc: Vec<char> = p.chars().collect();
    let sc: Vec<char> = s.chars().collect();
    let (mut pi, mut si) = (0, 0);
    let (mut star, mut mark) = (None, 0);
    while si < sc.len() {
        if pi < pc.len() && (pc[pi] == sc[si]) {
            pi += 1;
            si += 1;
        } else if pi < pc.len() && pc[pi] == '*' {
            star = Some(pi);
            mark = si;
            pi += 1;
        } else if let Some(st) = star {
            pi = st + 1;
            mark += 1;
            si = mark;
        } else {
            return false;
        }
    }
    while pi < pc.len() && pc[pi] == '*' {
        pi += 1;
    }
    pi == pc.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn globs_within_and_across_segments() {
        assert!(path_matches(
            "Main/**/Gripper*",
            "Main/Sequence[0]/Fallback[1]/Gripper[2]"
        ));
        assert!(path_matches("Main/**", "Main/Sequence[0]"));
        assert!(path_matches("Main/*/pour", "Main/Sequence[0]/pour"));
        assert!(!path_matches("Main/*/pour", "Main/Sequence[0]/x/pour"));
        assert!(path_matches("Main/Sequence[0]", "Main/Sequence[0]"));
        assert!(!path_matches("Main/Seq*", "Main/Fallback[0]"));
    }
}

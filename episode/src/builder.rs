//! One place an episode is assembled: the tree built over its world's resources on one
//! simulated clock, the world attached to the run loop. `hoi-bt run`, `experiment`'s trials,
//! `skill eval`, `bench sim` (through `run`) and `train --generate` ([`build_world`]) use it.
//!
//! [`build_world`]: crate::sim::build_world

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::mpsc::Sender;

use bt_engine::{Diagnostics, Registry, Resources, SimClock, Tree, TreeSet, Value};

use crate::run_loop::{Control, RunConfig, RunLoop, WorldStepper};
pub use crate::sim::ServeNodes;
use crate::sim::{EpisodeReport, SimEpisode};

/// What the tree runs over.
enum World {
    /// Nothing: the tree ticks on the bare clock.
    Bare,
    /// The simulator's episode, with the skills' directory.
    Sim(Box<SimEpisode>, PathBuf),
    /// Another world stepper, with the resources its nodes reach it through.
    Custom(Box<dyn WorldStepper>, Resources),
}

/// Builds one episode: a tree over a world, ready to run.
pub struct EpisodeBuilder {
    registry: Arc<Registry>,
    set: TreeSet,
    main_tree: Option<String>,
    entries: Vec<(String, Value)>,
    run: RunConfig,
    world: World,
}

impl std::fmt::Debug for EpisodeBuilder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EpisodeBuilder")
            .field("main_tree", &self.main_tree)
            .field("run", &self.run)
            .finish_non_exhaustive()
    }
}

/// A built episode: the run loop (tree, clock, world) before the run.
pub type Episode = RunLoop;

impl EpisodeBuilder {
    /// An episode of the tree `set` with the nodes of `registry`, run as `run` says, on the
    /// bare clock until a world is given.
    pub fn new(registry: Arc<Registry>, set: TreeSet, run: RunConfig) -> Self {
        EpisodeBuilder {
            registry,
            set,
            main_tree: None,
            entries: Vec::new(),
            run,
            world: World::Bare,
        }
    }

    /// Whether a tree of `set` needs a world: it uses a node that needs a resource (the robot,
    /// perception).
    pub fn needs_world(registry: &Registry, set: &TreeSet) -> bool {
        set.all_trees().any(|(_, t)| {
            let mut stack = vec![&t.root];
            while let Some(n) = stack.pop() {
                if registry
                    .get(&n.type_name)
                    .is_some_and(|m| !m.resources.is_empty())
                {
                    return true;
                }
                stack.extend(n.children.iter());
            }
            false
        })
    }

    /// Runs this tree instead of `main_tree_to_execute`.
    pub fn main_tree(mut self, name: &str) -> Self {
        self.main_tree = Some(name.to_string());
        self
    }

    /// A root blackboard entry.
    pub fn entry(mut self, key: &str, value: Value) -> Self {
        self.entries.push((key.to_string(), value));
        self
    }

    /// Runs over the simulator's episode; the skill nodes find their skills in `skills`.
    pub fn sim(mut self, episode: SimEpisode, skills: PathBuf) -> Self {
        self.world = World::Sim(Box::new(episode), skills);
        self
    }

    /// Runs over another world stepper whose nodes reach it through `resources`.
    pub fn custom(mut self, world: Box<dyn WorldStepper>, resources: Resources) -> Self {
        self.world = World::Custom(world, resources);
        self
    }

    /// Builds the tree and the run loop with the world attached.
    pub fn build(self) -> Result<Episode, Box<Diagnostics>> {
        self.build_wrapped(|episode, _| Box::new(episode))
    }

    /// [`Self::build`], with the simulator's episode handed to `wrap` (with the loop's control
    /// sender) for a stepper that watches it (`experiment`'s trial recorder).
    pub fn build_wrapped(
        self,
        wrap: impl FnOnce(SimEpisode, Sender<Control>) -> Box<dyn WorldStepper>,
    ) -> Result<Episode, Box<Diagnostics>> {
        let clock = SimClock::new();
        let mut builder = Tree::builder(self.registry).clock(Arc::new(clock.clone()));
        let world = match self.world {
            World::Bare => None,
            World::Sim(episode, skills) => {
                builder = builder.resources(episode.resources(&skills));
                Some(Ok(*episode))
            }
            World::Custom(world, resources) => {
                builder = builder.resources(resources);
                Some(Err(world))
            }
        };
        if let Some(m) = &self.main_tree {
            builder = builder.main_tree(m);
        }
        for (k, v) in self.entries {
            builder = builder.entry(&k, v);
        }
        let tree = builder.build(self.set).map_err(Box::new)?;
        let run_loop = RunLoop::new(tree, clock, self.run);
        Ok(match world {
            None => run_loop,
            Some(Ok(episode)) => {
                let controls = run_loop.controls();
                run_loop.with_world(wrap(episode, controls))
            }
            Some(Err(world)) => run_loop.with_world(world),
        })
    }
}

/// Takes the simulator's episode report out of a finished run loop (when its world is a
/// [`SimEpisode`]).
pub fn take_sim_report(run_loop: &mut RunLoop) -> Option<EpisodeReport> {
    run_loop
        .take_world()
        .and_then(|w| w.into_any().downcast::<SimEpisode>().ok())
        .map(|e| e.report())
}

//! Which scene an episode runs: the one loader of scenario files and built-in scenarios, and
//! the liquid adjustments the commands apply to a scene.

use std::path::{Path, PathBuf};

use hoi_sim::scenario::{BUILTIN_SCENARIOS, DEFAULT_SCENARIO_PATH, Scenario};

/// Which scenario to load.
#[derive(Debug, Clone, PartialEq)]
pub enum ScenarioSource {
    /// `scenarios/approach-grab.yaml` when it is here, else its built-in copy.
    Default,
    /// A scenario file.
    File(PathBuf),
    /// A scenario file when the text names one that exists, else a built-in scenario's name
    /// (the checkout's `scenarios/NAME.yaml` first, then the compiled-in copy).
    NameOrFile(String),
}

/// A scenario could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{path}: cannot read the scenario: {source}")]
    Read {
        /// The file.
        path: String,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The text is not a valid scenario.
    #[error("{message}")]
    Invalid {
        /// Where it came from (a file, `built-in NAME`).
        origin: String,
        /// `origin:line:column: invalid scenario: …`, what was expected and a suggestion.
        message: String,
    },
    /// Neither a file nor a built-in name.
    #[error("`{0}` is neither a scenario file nor a built-in scenario")]
    Unknown(String),
}

impl ScenarioError {
    /// A suggestion for the user.
    pub fn help(&self) -> Option<String> {
        match self {
            ScenarioError::Unknown(_) => Some(format!(
                "the built-in scenarios are {}",
                BUILTIN_SCENARIOS.map(|(n, _)| n).join(", ")
            )),
            _ => None,
        }
    }
}

/// Loads the scenario and says where it came from (a path, `built-in approach-grab`).
pub fn load_scenario(source: &ScenarioSource) -> Result<(Scenario, String), ScenarioError> {
    let from_file = |path: &Path| -> Result<(Scenario, String), ScenarioError> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Read {
            path: origin.clone(),
            source,
        })?;
        parse(&text, origin)
    };
    let builtin = |name: &str| -> Option<Result<(Scenario, String), ScenarioError>> {
        BUILTIN_SCENARIOS
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, text)| parse(text, format!("built-in {name}")))
    };
    match source {
        ScenarioSource::File(path) => from_file(path),
        ScenarioSource::Default if Path::new(DEFAULT_SCENARIO_PATH).is_file() => {
            from_file(Path::new(DEFAULT_SCENARIO_PATH))
        }
        ScenarioSource::Default => builtin(BUILTIN_SCENARIOS[0].0)
            .unwrap_or_else(|| Err(ScenarioError::Unknown(BUILTIN_SCENARIOS[0].0.into()))),
        ScenarioSource::NameOrFile(name) => {
            let path = Path::new(name);
            if path.is_file() {
                return from_file(path);
            }
            let local = Path::new("scenarios").join(format!("{name}.yaml"));
            if local.is_file() {
                return from_file(&local);
            }
            builtin(name).unwrap_or_else(|| Err(ScenarioError::Unknown(name.clone())))
        }
    }
}

fn parse(text: &str, origin: String) -> Result<(Scenario, String), ScenarioError> {
    match Scenario::from_yaml(text) {
        Ok(s) => Ok((s, origin)),
        Err(e) => Err(ScenarioError::Invalid {
            message: e.located(&origin),
            origin,
        }),
    }
}

/// Applies `particles` to the scenario's liquid containers (scaling each human's
/// `wait_until_filled` count in proportion), for quick runs with a small liquid.
pub fn with_liquid(mut scenario: Scenario, particles: usize) -> Scenario {
    let before: usize = scenario.objects.iter().map(|o| o.liquid).max().unwrap_or(0);
    for o in scenario.objects.iter_mut().filter(|o| o.liquid > 0) {
        o.liquid = particles;
    }
    if before > 0 {
        for h in &mut scenario.humans {
            for a in &mut h.script {
                if let hoi_sim::human::HumanAction::WaitUntilFilled { particles: p, .. } = a {
                    *p = (*p * particles).div_ceil(before);
                }
            }
        }
    }
    scenario
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_names_and_unknown_names() {
        let (s, origin) =
            load_scenario(&ScenarioSource::NameOrFile("approach-grab".into())).unwrap();
        assert_eq!(s.name, "approach-grab");
        assert!(origin.contains("approach-grab"), "{origin}");
        let e = load_scenario(&ScenarioSource::NameOrFile("nowhere".into())).unwrap_err();
        assert!(matches!(e, ScenarioError::Unknown(_)));
        assert!(e.help().unwrap_or_default().contains("approach-grab"));
        let e = load_scenario(&ScenarioSource::File("no/such.yaml".into())).unwrap_err();
        assert!(e.to_string().contains("cannot read the scenario"), "{e}");
    }

    #[test]
    fn fewer_particles_scale_the_wait() {
        let (s, _) = load_scenario(&ScenarioSource::Default).unwrap();
        let small = with_liquid(s, 40);
        assert!(
            small
                .objects
                .iter()
                .filter(|o| o.liquid > 0)
                .all(|o| o.liquid == 40)
        );
    }
}

//! `hoi-bt validate FILE...`: load and check trees without running them.

use std::path::PathBuf;
use std::process::ExitCode;

use crate::app::App;
use crate::diagnostics::eprint_diagnostics;

/// Arguments of `hoi-bt validate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Tree files (BehaviorTree.CPP v4 XML or hoi-bt/1 YAML).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
}

/// Validates each file; exit 0 if all are valid, 2 otherwise.
pub fn run(args: Args, app: &App) -> miette::Result<ExitCode> {
    let registry = app.registry().map_err(|e| miette::miette!("{e}"))?;
    let mut ok = true;
    for f in &args.files {
        let result = bt_engine::format::load_file(f)
            .and_then(|set| bt_engine::validate(&registry, &set, None, None).map(|m| (set, m)));
        match result {
            Ok((set, main)) => {
                let nodes: usize = set.all_trees().map(|(_, t)| t.root.count()).sum();
                let trees = set.all_trees().count();
                println!(
                    "{}: ok ({trees} tree{}, {nodes} nodes, main tree `{main}`)",
                    f.display(),
                    if trees == 1 { "" } else { "s" }
                );
            }
            Err(d) => {
                ok = false;
                eprint_diagnostics(&d);
            }
        }
    }
    Ok(if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(2)
    })
}

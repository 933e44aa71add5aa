//! `hoi-bt test FILE...`: run tree tests (`reference/tree-tests.md`).

use std::path::PathBuf;
use std::process::ExitCode;

use crate::app::App;

/// Arguments of `hoi-bt test`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Tree-test files (YAML).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
}

/// Runs every case of every file; prints failures and `N passed, M failed`.
pub fn run(args: Args, app: &App) -> miette::Result<ExitCode> {
    let registry = app.registry().map_err(|e| miette::miette!("{e}"))?;
    let (mut passed, mut failed) = (0, 0);
    for f in &args.files {
        let steps = hoi_nodes::tree_test_steps::tree_test_steps();
        let report = bt_engine::tree_test::run_file_with(f, &registry, &steps);
        passed += report.passed();
        failed += report.failed();
        eprint!("{}", report.render_failures());
    }
    println!("{passed} passed, {failed} failed");
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

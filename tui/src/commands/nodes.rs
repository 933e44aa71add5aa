//! `hoi-bt nodes`: the node registry with ports, types, defaults, units and descriptions.

use std::process::ExitCode;

use bt_engine::export;

use crate::app::App;

/// What `hoi-bt nodes` prints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum NodesFormat {
    /// One line per node, one per port.
    Text,
    /// A `<TreeNodesModel>` for Groot2 (BehaviorTree.CPP's own built-ins left out).
    Xml,
    /// A JSON Schema of the hoi-bt/1 YAML form, for editors.
    JsonSchema,
    /// The node reference (`docs/nodes.md`).
    Markdown,
}

/// Arguments of `hoi-bt nodes`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The output format.
    #[arg(long, value_enum, default_value_t = NodesFormat::Text)]
    pub format: NodesFormat,
    /// With `--format xml`: also list BehaviorTree.CPP's built-in nodes.
    #[arg(long)]
    pub builtins: bool,
}

/// The registry in `format`, as `hoi-bt nodes` prints it.
pub fn render(app: &App, format: NodesFormat, builtins: bool) -> miette::Result<String> {
    let registry = app.registry().map_err(|e| miette::miette!("{e}"))?;
    Ok(match format {
        NodesFormat::Text => export::text(&registry),
        NodesFormat::Xml => export::tree_nodes_model(&registry, builtins),
        NodesFormat::JsonSchema => {
            let schema = export::json_schema(&registry);
            let mut s = serde_json::to_string_pretty(&schema)
                .map_err(|e| miette::miette!("cannot print the schema: {e}"))?;
            s.push('\n');
            s
        }
        NodesFormat::Markdown => export::markdown(&registry),
    })
}

/// Prints the registry.
pub fn run(args: Args, app: &App) -> miette::Result<ExitCode> {
    print!("{}", render(app, args.format, args.builtins)?);
    Ok(ExitCode::SUCCESS)
}

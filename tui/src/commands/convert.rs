//! `hoi-bt convert IN OUT`: rewrite a tree file in the other format (XML ↔ YAML).
//!
//! The formats come from the extensions (`.xml`, `.yaml`, `.yml`); `OUT` may be `-` (stdout)
//! with `--to xml|yaml`. Only `IN` itself is converted: its includes are kept as written.
//! The result is read back and compared with the input (equal `TreeDef`s) before it is
//! written, so a conversion that would lose anything fails instead.

use std::path::PathBuf;
use std::process::ExitCode;

use bt_engine::def::SourceMap;
use bt_engine::format::{self, Format};

use crate::diagnostics::eprint_diagnostics;

/// Arguments of `hoi-bt convert`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The tree file to read (`.xml`, `.yaml` or `.yml`).
    pub input: PathBuf,
    /// Where to write (`.xml`, `.yaml` or `.yml`), or `-` for stdout.
    pub output: PathBuf,
    /// The output format (`xml` or `yaml`); needed with `-`, else taken from OUT's extension.
    #[arg(long, value_parser = ["xml", "yaml", "yml"])]
    pub to: Option<String>,
}

/// Converts one file; exit 0, or 2 on invalid input.
pub fn run(args: Args) -> miette::Result<ExitCode> {
    let stdout = args.output.as_os_str() == "-";
    let by_name = args.to.as_deref().and_then(Format::from_name);
    let by_ext = (!stdout).then(|| Format::from_path(&args.output)).flatten();
    let to = match (by_name, by_ext) {
        (Some(a), Some(b)) if a != b => {
            return Err(miette::miette!(
                "--to {} disagrees with the extension of `{}`",
                args.to.as_deref().unwrap_or_default(),
                args.output.display()
            ));
        }
        (Some(f), _) | (None, Some(f)) => f,
        (None, None) if stdout => {
            return Err(miette::miette!(
                "writing to `-` needs --to xml or --to yaml"
            ));
        }
        (None, None) => {
            return Err(miette::miette!(
                "cannot tell the format of `{}` from its extension: use .xml, .yaml or .yml, or --to",
                args.output.display()
            ));
        }
    };
    let (def, _) = match format::parse_file(&args.input) {
        Ok(d) => d,
        Err(d) => {
            eprint_diagnostics(&d);
            return Ok(ExitCode::from(2));
        }
    };
    let text = to.print(&def);
    let mut sources = SourceMap::new();
    let file = sources.add_text("<converted>", None, text.as_str());
    match to.parse(&text, file, &sources) {
        Ok(back) if back == def => {}
        _ => {
            return Err(miette::miette!(
                "`{}` cannot be written as {to:?} without changing it (a port called `children` has no YAML form)",
                args.input.display()
            ));
        }
    }
    if stdout {
        print!("{text}");
    } else {
        std::fs::write(&args.output, text)
            .map_err(|e| miette::miette!("cannot write `{}`: {e}", args.output.display()))?;
    }
    Ok(ExitCode::SUCCESS)
}

//! `lfoc fmt [--check | --write] FILE...`: print the canonical form of each program to stdout;
//! with `--check`, list the files whose text differs from it (exit 1 if any); with `--write`,
//! rewrite them in place. A file with errors is never formatted, and `--write` writes nothing
//! unless every file parsed: each rewrite goes to a temporary file renamed over the original,
//! so a file is either untouched or complete.

use super::out::{err, errln, out, outln};
use std::path::{Path, PathBuf};

use super::input::{read_source, Source};
use super::{render, Format, Outcome};
use crate::diag::has_errors;
use crate::library::Library;
use crate::syntax;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Task program files.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Print nothing but the files that are not in canonical form; exit 1 if there are any.
    #[arg(long, conflicts_with = "write")]
    pub check: bool,
    /// Rewrite the files in place (atomically) instead of printing them.
    #[arg(short = 'w', long)]
    pub write: bool,
}

pub fn run(args: &Args, format: Format) -> Outcome {
    if args.write && args.files.iter().any(|f| f.as_os_str() == "-") {
        return super::usage_error(
            "fmt --write -: standard input cannot be rewritten in place; drop --write to print \
             the canonical form",
        );
    }
    let library = Library::standard();
    let mut usage = false;
    let mut failed = false;
    let mut json_items = Vec::new();
    let mut formatted: Vec<(&Path, String, String)> = Vec::new();
    for path in &args.files {
        let (source, diagnostics, program) = match read_source(path) {
            Ok(Source::Text(text)) => {
                let (program, diagnostics) = syntax::parse(&text, &library);
                (text, diagnostics, Some(program))
            }
            Ok(Source::Unreadable { lossy, diagnostic }) => (lossy, vec![diagnostic], None),
            Err(message) => {
                super::usage_error(message);
                usage = true;
                continue;
            }
        };
        match program {
            Some(program) if !has_errors(&diagnostics) => {
                let text = syntax::format(&program, &library);
                formatted.push((path, source, text));
            }
            _ => {
                failed = true;
                match format {
                    Format::Human => err!("{}", render::human(path, &source, &diagnostics)),
                    Format::Json => {
                        if let serde_json::Value::Array(items) =
                            render::json_value(path, &source, &diagnostics)
                        {
                            json_items.extend(items);
                        }
                    }
                }
            }
        }
    }
    if format == Format::Json && failed {
        let doc = serde_json::json!({ "schema": render::JSON_SCHEMA, "diagnostics": json_items });
        outln!(
            "{}",
            serde_json::to_string_pretty(&doc).expect("JSON serialises")
        );
    }
    if usage || failed {
        if failed {
            errln!("lfoc fmt: not formatting files with errors; nothing was written");
        }
        return if usage {
            Outcome::Usage
        } else {
            Outcome::Diagnostics
        };
    }
    if args.check {
        let mut differ = false;
        for (path, source, text) in &formatted {
            if source != text {
                outln!("{}", path.display());
                differ = true;
            }
        }
        return if differ {
            Outcome::Diagnostics
        } else {
            Outcome::Ok
        };
    }
    if args.write {
        for (path, source, text) in &formatted {
            if source != text {
                if let Err(message) = super::out::rewrite_file(path, text) {
                    errln!("error: {message}");
                    return Outcome::Diagnostics;
                }
            }
        }
        return Outcome::Ok;
    }
    for (_, _, text) in &formatted {
        out!("{text}");
    }
    Outcome::Ok
}

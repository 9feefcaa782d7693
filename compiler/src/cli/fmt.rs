//! `lfoc fmt`.

use super::{Format, Outcome};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Task program files.
    #[arg(required = true)]
    pub files: Vec<std::path::PathBuf>,
}

pub fn run(_args: &Args, _format: Format) -> Outcome {
    super::usage_error("`lfoc fmt` is not built yet")
}

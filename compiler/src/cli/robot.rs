//! `lfoc targets`, `lfoc fk`, `lfoc ik`: inspecting and debugging robot targets.

use super::{Format, Outcome};

#[derive(clap::Args, Debug)]
pub struct TargetsArgs {}

#[derive(clap::Args, Debug)]
pub struct FkArgs {
    /// Target robot name.
    #[arg(long)]
    pub target: String,
}

#[derive(clap::Args, Debug)]
pub struct IkArgs {
    /// Target robot name.
    #[arg(long)]
    pub target: String,
}

pub fn targets(_args: &TargetsArgs, _format: Format) -> Outcome {
    super::usage_error("`lfoc targets` is not built yet")
}

pub fn fk(_args: &FkArgs, _format: Format) -> Outcome {
    super::usage_error("`lfoc fk` is not built yet")
}

pub fn ik(_args: &IkArgs, _format: Format) -> Outcome {
    super::usage_error("`lfoc ik` is not built yet")
}

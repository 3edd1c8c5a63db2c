//! `toolkit compare A B` (being written).
use std::process::ExitCode;

/// Arguments of `toolkit compare`.
#[derive(Debug, clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("compare is not built yet")
}

//! `toolkit gallery DIR`: regenerate the README's gallery pictures (`samples/gallery/`) into DIR.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use toolkit::gallery::{self, ENTRIES, Entry};
use toolkit::io;

/// Arguments of `toolkit gallery`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "`toolkit gallery samples/gallery` regenerates every picture the README shows.\n\
Every picture is the same, byte for byte, on every run and thread count, except the measured\n\
one (the trade-off chart: `--list` marks it), which plots times taken while it is made."
)]
pub struct Args {
    /// Directory to write the pictures into (created if missing).
    #[arg(required_unless_present = "list")]
    dir: Option<PathBuf>,
    /// Make only these pictures (repeatable, or comma-separated), e.g. `--only kernels,dither`.
    #[arg(long, value_name = "NAME", value_delimiter = ',')]
    only: Vec<String>,
    /// Leave out the measured pictures, whose bytes differ from run to run.
    #[arg(long)]
    skip_measured: bool,
    /// Threads to make them on (default: all cores); the pictures do not depend on it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1024))]
    threads: Option<u32>,
    /// Print each picture's name, kind, caption and the commands that make it; write nothing.
    #[arg(long)]
    list: bool,
    /// No "wrote" lines.
    #[arg(short, long)]
    quiet: bool,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    // Every name is checked before anything is made.
    let mut chosen: Vec<&Entry> = if args.only.is_empty() {
        ENTRIES.iter().collect()
    } else {
        args.only
            .iter()
            .map(|name| gallery::entry(name.trim()))
            .collect::<Result<_, _>>()?
    };
    if args.skip_measured {
        chosen.retain(|e| !e.measured);
    }
    if args.list {
        for e in &chosen {
            let kind = if e.measured {
                "measured"
            } else {
                "deterministic"
            };
            println!("{} ({kind}): {}", e.file_name(), e.caption);
            for line in e.commands.lines() {
                println!("    {line}");
            }
        }
        return Ok(ExitCode::SUCCESS);
    }
    let dir = args.dir.expect("clap requires DIR without --list");
    std::fs::create_dir_all(&dir)
        .with_context(|| format!("{}: cannot create the directory", dir.display()))?;
    for e in chosen {
        let bytes = gallery::png(e, args.threads.map(|t| t as usize))?;
        let path = dir.join(e.file_name());
        io::write_atomically(&path, &bytes)?;
        if !args.quiet {
            let note = if e.measured { " (measured)" } else { "" };
            eprintln!("toolkit: wrote {}{note}", path.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}

//! `toolkit palettes [NAME]`: the built-in palettes with swatches, or one palette's colours;
//! `--plot FILE` draws them as a PNG.

use std::io::IsTerminal;
use std::process::ExitCode;

use serde::Serialize;
use toolkit::dither::builtin::{BUILTINS, Builtin};
use toolkit::dither::palettes::hex;
use toolkit::dither::swatch::{COLUMNS, LABELLED_COLUMNS, labelled_sheet};
use toolkit::dither::{DitherError, Palette};

use super::common::{OutputOptions, print_json};

/// Arguments of `toolkit palettes`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Swatches are drawn with 24-bit terminal colours when standard output is a \
terminal. The --plot image has one band per palette in the listed order, titled with its name \
and size, 16 swatches per row, each labelled with its hex code."
)]
pub struct Args {
    /// Show only this palette, one colour per line.
    name: Option<String>,
    /// Draw the palettes as a PNG (or any format by extension).
    #[arg(long, value_name = "FILE")]
    plot: Option<String>,
    /// Print the palettes as JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    output: OutputOptions,
}

#[derive(Serialize)]
struct Entry<'a> {
    name: &'a str,
    description: &'a str,
    colors: Vec<String>,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let chosen: Vec<&Builtin> = match &args.name {
        Some(name) => {
            vec![Builtin::find(name).ok_or_else(|| DitherError::UnknownPalette(name.clone()))?]
        }
        None => BUILTINS.iter().collect(),
    };
    let palettes: Vec<Palette> = chosen.iter().map(|b| b.palette()).collect();
    if let Some(path) = &args.plot {
        let named: Vec<(&str, &Palette)> = chosen.iter().map(|b| b.name).zip(&palettes).collect();
        args.output.write(&labelled_sheet(&named).into(), path)?;
    }
    let color = std::io::stdout().is_terminal();
    if args.json {
        let entries: Vec<Entry> = chosen
            .iter()
            .zip(&palettes)
            .map(|(b, p)| Entry {
                name: b.name,
                description: b.description,
                colors: p.colors().iter().map(hex).collect(),
            })
            .collect();
        print_json(&entries)?;
    } else if args.name.is_some() {
        for c in palettes[0].colors() {
            println!("{}{}", hex(c), swatches(std::slice::from_ref(c), color));
        }
    } else {
        for (b, p) in chosen.iter().zip(&palettes) {
            let line = format!("{:<12} {:>4}  {:<46}", b.name, p.len(), b.description);
            println!("{}{}", line.trim_end(), swatches(p.colors(), color));
        }
    }
    if args.plot.is_some() && args.name.is_none() && !args.json {
        println!(
            "(plot: one band per palette in this order, {LABELLED_COLUMNS} labelled swatches per row)"
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// A space and two-character blocks in 24-bit terminal colour (nothing when not a terminal).
fn swatches(colors: &[[u8; 3]], color: bool) -> String {
    if !color {
        return String::new();
    }
    let mut s = " ".to_string();
    s += &colors
        .iter()
        .take(COLUMNS)
        .map(|[r, g, b]| format!("\x1b[48;2;{r};{g};{b}m  "))
        .collect::<String>();
    s += "\x1b[0m";
    if colors.len() > COLUMNS {
        s += &format!(" +{}", colors.len() - COLUMNS);
    }
    s
}

//! `--tile K/N`: which tile a process renders, given on the command line or by the job engine.
//!
//! K is 0-based (`0/4` … `3/4`), like Kubernetes' completion index and a Slurm array written
//! `--array=0-3`. Either side may be `env`, read from the environment:
//!
//! * K = `env`: the first set of `TOOLKIT_TILE_INDEX` (0-based), `JOB_COMPLETION_INDEX`
//!   (Kubernetes Indexed Job, 0-based), `SLURM_ARRAY_TASK_ID` (made 0-based as
//!   `(ID − SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP`, so `--array=1-8` and `--array=0-14:2`
//!   work too).
//! * N = `env`: the first set of `TOOLKIT_TILE_COUNT`, `SLURM_ARRAY_TASK_COUNT`. Kubernetes does
//!   not export the completion count, so an Indexed Job writes N (its `completions`) itself.
//!
//! The environment is passed in as a lookup function, so the rules are tested without touching
//! the process's variables.

use std::fmt;

/// A tile index or count as written: a number or `env`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Source {
    Given(u64),
    Env,
}

/// `--tile K/N` as written, before the environment is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TileSpec {
    index: Source,
    count: Source,
}

/// A resolved tile: index `index` (0-based) of `count`, and where each came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Tile {
    /// 0-based tile index.
    pub index: u64,
    /// Tiles in all.
    pub count: u64,
    /// How the index and count were found, e.g. `JOB_COMPLETION_INDEX=2, count 4 given`.
    pub origin: String,
}

/// Why a tile cannot be resolved.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TileError {
    /// Not `K/N`.
    #[error(
        "tile '{0}': expected K/N (0-based index K of N tiles; either may be 'env', e.g. 3/8, env/8, env/env)"
    )]
    Syntax(String),
    /// `env` with none of the variables set.
    #[error("tile {what} from the environment: none of {vars} is set")]
    Unset {
        /// "index" or "count".
        what: &'static str,
        /// The variables looked for.
        vars: String,
    },
    /// A variable that is not a whole number (or, for Slurm, not inside its array).
    #[error("tile {what}: {var}={value}: expected {expected}")]
    BadVar {
        /// "index" or "count".
        what: &'static str,
        /// The variable.
        var: &'static str,
        /// Its value.
        value: String,
        /// What it should be.
        expected: &'static str,
    },
}

impl std::str::FromStr for TileSpec {
    type Err = TileError;

    fn from_str(text: &str) -> Result<TileSpec, TileError> {
        let side = |s: &str| match s.trim() {
            "env" => Some(Source::Env),
            n => n.parse().ok().map(Source::Given),
        };
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| TileError::Syntax(text.to_string()))?;
        match (side(k), side(n)) {
            (Some(index), Some(count)) => Ok(TileSpec { index, count }),
            _ => Err(TileError::Syntax(text.to_string())),
        }
    }
}

impl fmt::Display for TileSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let side = |s: Source| match s {
            Source::Given(n) => n.to_string(),
            Source::Env => "env".to_string(),
        };
        write!(f, "{}/{}", side(self.index), side(self.count))
    }
}

const INDEX_VARS: [&str; 3] = [
    "TOOLKIT_TILE_INDEX",
    "JOB_COMPLETION_INDEX",
    "SLURM_ARRAY_TASK_ID",
];
const COUNT_VARS: [&str; 2] = ["TOOLKIT_TILE_COUNT", "SLURM_ARRAY_TASK_COUNT"];

impl TileSpec {
    /// The tile, reading `env` sides through `var` (e.g. `|k| std::env::var(k).ok()`). The index
    /// is not checked against the count here: [`crate::trace::film::region::Region::tile`] does that.
    pub fn resolve(&self, var: impl Fn(&str) -> Option<String>) -> Result<Tile, TileError> {
        let number = |what, name: &'static str, value: &str| {
            value.trim().parse::<u64>().map_err(|_| TileError::BadVar {
                what,
                var: name,
                value: value.to_string(),
                expected: "a whole number",
            })
        };
        let first_set = |what, names: &[&'static str]| {
            names
                .iter()
                .find_map(|&n| var(n).map(|v| (n, v)))
                .ok_or_else(|| TileError::Unset {
                    what,
                    vars: names.join(", "),
                })
        };
        let (index, index_origin) = match self.index {
            Source::Given(k) => (k, format!("index {k} given")),
            Source::Env => {
                let (name, value) = first_set("index", &INDEX_VARS)?;
                let raw = number("index", name, &value)?;
                let k = if name == "SLURM_ARRAY_TASK_ID" {
                    slurm_index(raw, &var, number)?
                } else {
                    raw
                };
                (k, format!("{name}={value} (index {k})"))
            }
        };
        let (count, count_origin) = match self.count {
            Source::Given(n) => (n, format!("count {n} given")),
            Source::Env => {
                let (name, value) = first_set("count", &COUNT_VARS)?;
                let n = number("count", name, &value)?;
                (n, format!("{name}={value}"))
            }
        };
        Ok(Tile {
            index,
            count,
            origin: format!("{index_origin}, {count_origin}"),
        })
    }
}

/// A Slurm array task's 0-based position in its array.
fn slurm_index(
    id: u64,
    var: &impl Fn(&str) -> Option<String>,
    number: impl Fn(&'static str, &'static str, &str) -> Result<u64, TileError>,
) -> Result<u64, TileError> {
    let read = |name: &'static str, default: u64| match var(name) {
        Some(v) => number("index", name, &v),
        None => Ok(default),
    };
    let (min, step) = (
        read("SLURM_ARRAY_TASK_MIN", 0)?,
        read("SLURM_ARRAY_TASK_STEP", 1)?,
    );
    if id < min || step == 0 || !(id - min).is_multiple_of(step) {
        return Err(TileError::BadVar {
            what: "index",
            var: "SLURM_ARRAY_TASK_ID",
            value: format!("{id} (SLURM_ARRAY_TASK_MIN={min}, SLURM_ARRAY_TASK_STEP={step})"),
            expected: "an id in the array MIN, MIN+STEP, ...",
        });
    }
    Ok((id - min) / step)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |k| vars.iter().find(|v| v.0 == k).map(|v| v.1.to_string())
    }

    fn tile(spec: &str, vars: &[(&str, &str)]) -> Result<(u64, u64), TileError> {
        let t = spec.parse::<TileSpec>()?.resolve(env(vars))?;
        Ok((t.index, t.count))
    }

    #[test]
    fn given_tiles_ignore_the_environment() {
        assert_eq!(tile("3/8", &[("JOB_COMPLETION_INDEX", "1")]), Ok((3, 8)));
        assert_eq!("env/8".parse::<TileSpec>().unwrap().to_string(), "env/8");
        for bad in ["3", "3/", "a/8", "-1/8", "3/8/2", ""] {
            assert!(matches!(tile(bad, &[]), Err(TileError::Syntax(_))), "{bad}");
        }
    }

    #[test]
    fn kubernetes_slurm_and_our_own_variables() {
        assert_eq!(tile("env/4", &[("JOB_COMPLETION_INDEX", "2")]), Ok((2, 4)));
        let slurm = [
            ("SLURM_ARRAY_TASK_ID", "5"),
            ("SLURM_ARRAY_TASK_COUNT", "8"),
        ];
        assert_eq!(tile("env/env", &slurm), Ok((5, 8)));
        // --array=1-8: ids 1..8 are tiles 0..7.
        let one_based = [
            ("SLURM_ARRAY_TASK_ID", "8"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "8"),
        ];
        assert_eq!(tile("env/env", &one_based), Ok((7, 8)));
        // --array=0-14:2: ids 0, 2, ..., 14.
        let stepped = [("SLURM_ARRAY_TASK_ID", "6"), ("SLURM_ARRAY_TASK_STEP", "2")];
        assert_eq!(tile("env/8", &stepped), Ok((3, 8)));
        let off_step = [("SLURM_ARRAY_TASK_ID", "7"), ("SLURM_ARRAY_TASK_STEP", "2")];
        assert!(matches!(
            tile("env/8", &off_step),
            Err(TileError::BadVar { .. })
        ));
        let ours = [
            ("TOOLKIT_TILE_INDEX", "1"),
            ("TOOLKIT_TILE_COUNT", "3"),
            ("JOB_COMPLETION_INDEX", "0"),
        ];
        assert_eq!(tile("env/env", &ours), Ok((1, 3)), "ours first");
    }

    #[test]
    fn unset_and_bad_variables_are_named() {
        let e = tile("env/4", &[]).unwrap_err().to_string();
        assert!(
            e.contains("JOB_COMPLETION_INDEX") && e.contains("SLURM_ARRAY_TASK_ID"),
            "{e}"
        );
        let e = tile("1/env", &[]).unwrap_err().to_string();
        assert!(e.contains("SLURM_ARRAY_TASK_COUNT"), "{e}");
        let e = tile("env/4", &[("JOB_COMPLETION_INDEX", "two")])
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "tile index: JOB_COMPLETION_INDEX=two: expected a whole number"
        );
    }
}

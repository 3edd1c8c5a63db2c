//! Where an image comes from or goes to: a file path, or `-` for standard input/output.

use std::fmt;
use std::path::{Path, PathBuf};

/// Where an image comes from or goes to: a file, or `-` for standard input/output.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Location {
    /// Standard input (when reading) or standard output (when writing).
    Std,
    /// A file path.
    File(PathBuf),
}

impl Location {
    /// `-` means standard input/output; anything else is a path.
    pub fn parse(arg: &str) -> Location {
        if arg == "-" {
            Location::Std
        } else {
            Location::File(PathBuf::from(arg))
        }
    }

    /// The path, if this is a file.
    pub fn path(&self) -> Option<&Path> {
        match self {
            Location::Std => None,
            Location::File(p) => Some(p),
        }
    }
}

impl From<&str> for Location {
    fn from(arg: &str) -> Self {
        Location::parse(arg)
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Std => f.write_str("<stdio>"),
            Location::File(p) => write!(f, "{}", p.display()),
        }
    }
}

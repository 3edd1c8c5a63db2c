//! The two syntaxes, their command words, and which one a file uses.
//!
//! * [`Syntax::Classic2017`]: `sphere 0 0 2 1`, the 2017 handout (`docs/scene-format.md` §1 "Two
//!   syntaxes").
//! * [`Syntax::Colon`]: `sphere: 0 0 2 1`, the 2021 course: the same commands with a colon on the
//!   word, plus `camera_pos:`, `camera_fwd:` (pointing backward), `camera_up:`, `camera_fov_ha:`,
//!   and the aliases `image_resolution:` (HW3 files) and `output_file:` (its README).
//!   The 10-argument `camera:` keeps its 2017 meaning (2021 arm-reach, arm-top).
//!
//! A file's syntax is decided by a majority of its first command words (a colon on the word or
//! not), so one odd line does not flip it. A word spelled for the other syntax, or with a doubled
//! colon (`directional_light::` in the 2021 arm-top.txt), still names its command plainly: it is
//! read, with a warning. Anything else unknown (`vnormal_triangle`, `triangle:ial:`, student
//! extensions such as `plane`) is skipped with a warning and a did-you-mean suggestion.

use super::command::Command;
use super::lexer::Line;

/// The surface syntax of a scene file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Syntax {
    /// `command args` (the 2017 handout).
    Classic2017,
    /// `command: args` (the 2021 course onward).
    Colon,
}

/// How many command lines decide the syntax.
const DETECTION_LINES: usize = 64;

/// Commands of both syntaxes.
const SHARED: [(&str, Command); 17] = [
    ("camera", Command::Camera),
    ("film_resolution", Command::FilmResolution),
    ("output_image", Command::OutputImage),
    ("max_vertices", Command::MaxVertices),
    ("max_normals", Command::MaxNormals),
    ("vertex", Command::Vertex),
    ("normal", Command::Normal),
    ("triangle", Command::Triangle),
    ("normal_triangle", Command::NormalTriangle),
    ("sphere", Command::Sphere),
    ("background", Command::Background),
    ("material", Command::Material),
    ("directional_light", Command::DirectionalLight),
    ("point_light", Command::PointLight),
    ("spot_light", Command::SpotLight),
    ("ambient_light", Command::AmbientLight),
    ("max_depth", Command::MaxDepth),
];

/// Commands only the colon syntax has (its camera parts and the aliases its documents use).
const COLON_ONLY: [(&str, Command); 6] = [
    ("camera_pos", Command::CameraPos),
    ("camera_fwd", Command::CameraFwd),
    ("camera_up", Command::CameraUp),
    ("camera_fov_ha", Command::CameraFovHa),
    ("image_resolution", Command::FilmResolution),
    ("output_file", Command::OutputImage),
];

/// What a command word means in a syntax.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum Resolved {
    /// A command, spelled as the syntax spells it.
    Command(Command),
    /// A command, misspelled in an unambiguous way; `expected` is the proper spelling.
    Respelled {
        /// The command.
        command: Command,
        /// How the syntax spells it.
        expected: String,
    },
    /// No command; the closest one, if close.
    Unknown {
        /// The suggestion, spelled for the syntax.
        suggestion: Option<String>,
    },
}

impl Syntax {
    /// Decide the syntax from the first command lines: colon if most of their words end in `:`.
    pub(crate) fn detect<'a>(lines: impl Iterator<Item = Line<'a>>) -> Syntax {
        let (mut colon, mut plain) = (0usize, 0usize);
        for line in lines.take(DETECTION_LINES) {
            if line.words[0].text.ends_with(':') {
                colon += 1;
            } else {
                plain += 1;
            }
        }
        if colon > plain {
            Syntax::Colon
        } else {
            Syntax::Classic2017
        }
    }

    /// How `command` reads in this syntax, parameters included: `sphere: x y z r`.
    pub(crate) fn signature(self, command: Command) -> String {
        let colon = if self == Syntax::Colon { ":" } else { "" };
        format!(
            "{}{colon} {}",
            command.name(),
            command.parameters().join(" ")
        )
    }

    /// The name of the syntax, for messages.
    pub fn name(self) -> &'static str {
        match self {
            Syntax::Classic2017 => "2017 syntax",
            Syntax::Colon => "colon syntax",
        }
    }

    fn commands(self) -> impl Iterator<Item = (&'static str, Command)> {
        let extra: &[(&str, Command)] = match self {
            Syntax::Classic2017 => &[],
            Syntax::Colon => &COLON_ONLY,
        };
        SHARED.iter().chain(extra).copied()
    }

    /// `name` as this syntax spells it.
    fn spell(self, name: &str) -> String {
        match self {
            Syntax::Classic2017 => name.to_string(),
            Syntax::Colon => format!("{name}:"),
        }
    }

    /// What the command word `word`, followed by `arguments` words, means in this syntax.
    pub(crate) fn resolve(self, word: &str, arguments: usize) -> Resolved {
        let bare = word.trim_end_matches(':');
        let colons = word.len() - bare.len();
        let proper = match self {
            Syntax::Classic2017 => colons == 0,
            Syntax::Colon => colons == 1,
        };
        let found = (!bare.contains(':'))
            .then(|| self.commands().find(|&(name, _)| name == bare))
            .flatten();
        match found {
            Some((_, command)) if proper => Resolved::Command(command),
            Some((name, command)) => Resolved::Respelled {
                command,
                expected: self.spell(name),
            },
            None => Resolved::Unknown {
                suggestion: self.suggest(bare, arguments),
            },
        }
    }

    /// The known command closest to `bare` by edit distance. A suggestion must be close for the
    /// word's length (one edit per three letters, at least two) and, unless it is within two
    /// edits, take as many arguments as the line has. So `vnormal_triangle` → `normal_triangle`,
    /// while `plane` and the 14-number `triangle:ial:` (a mangled `material:`, four edits from
    /// `triangle`) suggest nothing misleading.
    fn suggest(self, bare: &str, arguments: usize) -> Option<String> {
        let budget = (bare.chars().count() / 3).max(2);
        self.commands()
            .map(|(name, command)| (strsim::damerau_levenshtein(bare, name), name, command))
            .filter(|&(distance, _, command)| {
                distance <= 2 || (distance <= budget && command.parameters().len() == arguments)
            })
            .min_by_key(|&(distance, _, _)| distance)
            .map(|(_, name, _)| self.spell(name))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::parse::lexer::lines;

    #[test]
    fn detection_by_majority() {
        assert_eq!(Syntax::detect(lines("")), Syntax::Classic2017);
        assert_eq!(Syntax::detect(lines("sphere 0 0 2 1")), Syntax::Classic2017);
        assert_eq!(
            Syntax::detect(lines("# c: x\nsphere: 0 0 2 1")),
            Syntax::Colon
        );
        let mostly_colon = "camera_pos: 0 0 0\nsphere 0 0 2 1\nbackground: 1 1 1";
        assert_eq!(Syntax::detect(lines(mostly_colon)), Syntax::Colon);
    }

    #[test]
    fn words_per_syntax() {
        use Resolved::*;
        let classic = Syntax::Classic2017;
        let colon = Syntax::Colon;
        assert_eq!(
            classic.resolve("sphere", 4),
            Command(super::Command::Sphere)
        );
        assert_eq!(colon.resolve("sphere:", 4), Command(super::Command::Sphere));
        assert_eq!(
            colon.resolve("image_resolution:", 4),
            Command(super::Command::FilmResolution)
        );
        // Camera parts exist only in the colon syntax.
        assert!(matches!(classic.resolve("camera_pos", 4), Unknown { .. }));
        assert_eq!(
            colon.resolve("directional_light::", 4),
            Respelled {
                command: super::Command::DirectionalLight,
                expected: "directional_light:".into()
            }
        );
        assert_eq!(
            colon.resolve("sphere", 4),
            Respelled {
                command: super::Command::Sphere,
                expected: "sphere:".into()
            }
        );
        assert_eq!(
            classic.resolve("sphere:", 4),
            Respelled {
                command: super::Command::Sphere,
                expected: "sphere".into()
            }
        );
    }

    #[test]
    fn suggestions() {
        let suggestion = |syntax: Syntax, word: &str| match syntax.resolve(word, 3) {
            Resolved::Unknown { suggestion } => suggestion,
            other => panic!("{word} resolved to {other:?}"),
        };
        let classic = Syntax::Classic2017;
        assert_eq!(
            suggestion(classic, "vnormal_triangle").as_deref(),
            Some("normal_triangle")
        );
        assert_eq!(
            suggestion(Syntax::Colon, "vnormal_triangle:").as_deref(),
            Some("normal_triangle:")
        );
        assert_eq!(suggestion(classic, "sphrere").as_deref(), Some("sphere"));
        assert_eq!(
            suggestion(classic, "pointlight").as_deref(),
            Some("point_light")
        );
        assert_eq!(suggestion(classic, "plane"), None);
        assert_eq!(suggestion(classic, "supersampling"), None);
        assert_eq!(suggestion(classic, "spheres").as_deref(), Some("sphere"));
        assert_eq!(
            suggestion(classic, "ambientlight").as_deref(),
            Some("ambient_light")
        );
        // The mangled material line of bottle-nolabel.txt has 14 numbers: `triangle:` (3) is no
        // help.
        assert_eq!(
            Syntax::Colon.resolve("triangle:ial:", 14),
            Resolved::Unknown { suggestion: None }
        );
        // Far off, but the argument count fits: `materail` with 14 numbers.
        let materail = Syntax::Classic2017.resolve("matrial_x", 14);
        assert_eq!(
            materail,
            Resolved::Unknown {
                suggestion: Some("material".into())
            }
        );
    }
}

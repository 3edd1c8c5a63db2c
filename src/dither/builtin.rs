//! The named palettes people reach for: greys, the PC and home-computer palettes, the web-safe
//! cube and the fantasy consoles. Hex lists are from each system's usual published values (C64:
//! Pepto's measured PAL colours; Game Boy: the DMG greens; PICO-8 and Sweetie 16: their authors').
//! Data only: `palettes.rs` makes each into a `Palette`.

/// A built-in palette: its name, a one-line description and how to make its colours.
#[derive(Debug, Clone, Copy)]
pub struct Builtin {
    /// The name `--palette` takes.
    pub name: &'static str,
    /// What it is.
    pub description: &'static str,
    colors: Colors,
}

#[derive(Debug, Clone, Copy)]
enum Colors {
    /// Listed as `rrggbb` words.
    Hex(&'static str),
    /// `n` evenly spaced sRGB greys from black to white.
    Greys(usize),
    /// Every combination of `n` evenly spaced sRGB levels per channel.
    Cube(usize),
}

/// Every built-in palette, in the order `toolkit palettes` lists them.
pub const BUILTINS: &[Builtin] = &[
    Builtin {
        name: "bw",
        description: "black and white",
        colors: Colors::Greys(2),
    },
    Builtin {
        name: "gray4",
        description: "4 evenly spaced sRGB greys",
        colors: Colors::Greys(4),
    },
    Builtin {
        name: "gray16",
        description: "16 evenly spaced sRGB greys",
        colors: Colors::Greys(16),
    },
    Builtin {
        name: "rgb8",
        description: "the 8 corners of the RGB cube",
        colors: Colors::Cube(2),
    },
    Builtin {
        name: "cga4",
        description: "CGA mode 4, palette 1, high intensity",
        colors: Colors::Hex("000000 55ffff ff55ff ffffff"),
    },
    Builtin {
        name: "cga",
        description: "CGA's 16 text-mode colours",
        colors: Colors::Hex(
            "000000 0000aa 00aa00 00aaaa aa0000 aa00aa aa5500 aaaaaa \
             555555 5555ff 55ff55 55ffff ff5555 ff55ff ffff55 ffffff",
        ),
    },
    Builtin {
        name: "ega",
        description: "EGA's 64 colours (2 bits per channel)",
        colors: Colors::Cube(4),
    },
    Builtin {
        name: "web216",
        description: "the web-safe 6x6x6 cube",
        colors: Colors::Cube(6),
    },
    Builtin {
        name: "gameboy",
        description: "the original Game Boy's 4 greens",
        colors: Colors::Hex("0f380f 306230 8bac0f 9bbc0f"),
    },
    Builtin {
        name: "pico8",
        description: "PICO-8's 16 colours",
        colors: Colors::Hex(
            "000000 1d2b53 7e2553 008751 ab5236 5f574f c2c3c7 fff1e8 \
             ff004d ffa300 ffec27 00e436 29adff 83769c ff77a8 ffccaa",
        ),
    },
    Builtin {
        name: "c64",
        description: "Commodore 64 (Pepto's PAL measurements)",
        colors: Colors::Hex(
            "000000 ffffff 68372b 70a4b2 6f3d86 588d43 352879 b8c76f \
             6f4f25 433900 9a6759 444444 6c6c6c 9ad284 6c5eb5 959595",
        ),
    },
    Builtin {
        name: "zx-spectrum",
        description: "ZX Spectrum's 15 distinct colours (normal and bright)",
        colors: Colors::Hex(
            "000000 0000d7 d70000 d700d7 00d700 00d7d7 d7d700 d7d7d7 \
             0000ff ff0000 ff00ff 00ff00 00ffff ffff00 ffffff",
        ),
    },
    Builtin {
        name: "sweetie16",
        description: "GrafxKid's Sweetie 16",
        colors: Colors::Hex(
            "1a1c2c 5d275d b13e53 ef7d57 ffcd75 a7f070 38b764 257179 \
             29366f 3b5dc9 41a6f6 73eff7 f4f4f4 94b0c2 566c86 333c57",
        ),
    },
];

impl Builtin {
    /// The built-in palette called `name`, if there is one.
    pub fn find(name: &str) -> Option<&'static Builtin> {
        BUILTINS.iter().find(|b| b.name.eq_ignore_ascii_case(name))
    }

    /// Its colours, in order.
    pub(crate) fn rgb(&self) -> Vec<[u8; 3]> {
        let level = |i: usize, n: usize| ((i * 255 + (n - 1) / 2) / (n - 1)) as u8;
        match self.colors {
            Colors::Hex(words) => words
                .split_ascii_whitespace()
                .map(|w| {
                    let v = u32::from_str_radix(w, 16).expect("built-in hex is valid");
                    [(v >> 16) as u8, (v >> 8) as u8, v as u8]
                })
                .collect(),
            Colors::Greys(n) => (0..n).map(|i| [level(i, n); 3]).collect(),
            Colors::Cube(n) => (0..n * n * n)
                .map(|i| [level(i / (n * n), n), level(i / n % n, n), level(i % n, n)])
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_landmarks() {
        let size = |n: &str| Builtin::find(n).unwrap().palette().len();
        let sizes = [
            ("bw", 2),
            ("gray4", 4),
            ("gray16", 16),
            ("rgb8", 8),
            ("cga4", 4),
            ("cga", 16),
            ("ega", 64),
            ("web216", 216),
            ("gameboy", 4),
            ("pico8", 16),
            ("c64", 16),
            ("zx-spectrum", 15),
            ("sweetie16", 16),
        ];
        for (name, n) in sizes {
            assert_eq!(size(name), n, "{name}");
        }
        assert_eq!(sizes.len(), BUILTINS.len());
        let gray4 = Builtin::find("GRAY4").unwrap().palette();
        assert_eq!(gray4.colors(), &[[0; 3], [85; 3], [170; 3], [255; 3]]);
        let web = Builtin::find("web216").unwrap().palette();
        assert_eq!(web.colors()[1], [0, 0, 0x33]);
        assert_eq!(web.colors()[215], [255; 3]);
        let ega = Builtin::find("ega").unwrap().palette();
        assert!(ega.colors().contains(&[0x55, 0xaa, 0xff]));
    }

    #[test]
    fn every_builtin_has_distinct_colours() {
        for b in BUILTINS {
            let mut c = b.palette().colors().to_vec();
            c.sort();
            c.dedup();
            assert_eq!(c.len(), b.palette().len(), "{}", b.name);
        }
    }
}

//! Drawing for the charts the program produces itself (kernel panels, error-vs-time charts): an
//! RGB canvas with an exactly antialiased round pen and a tiny built-in font, so a plot needs no
//! font file and no plotting dependency.

mod canvas;
mod font;

pub use canvas::Canvas;

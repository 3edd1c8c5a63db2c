//! Image difference metrics (being written).

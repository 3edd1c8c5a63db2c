//! Tests of the tracer as a whole: the numerically hard cases, each asserting a derived number.

pub(crate) mod hard_cases;

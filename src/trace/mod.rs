//! `trace`: the course ray tracer (Guy, UMN CSci 5607), exact to its scene format.
//!
//! The data path runs one way: a reader builds a [`scene::Scene`]; the renderer derives a plan of
//! the effects the scene calls for, builds a BVH, traces, fills a film and quantises it.

pub mod accuracy;
pub mod bvh;
pub mod demo;
pub mod film;
pub mod generate;
pub mod geom;
#[cfg(test)]
mod hard_cases;
pub mod integrator;
pub mod lanes;
pub mod light;
pub mod merge;
pub mod parse;
pub mod part;
pub mod plan;
pub mod real;
pub mod region;
pub mod render;
pub mod sampling;
pub mod scene;
pub mod spawn;
pub mod stats;
pub mod throughput;
pub mod tiling;
pub mod tradeoff;

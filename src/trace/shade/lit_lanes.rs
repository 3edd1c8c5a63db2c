//! [`lit_term`](crate::trace::shade::integrator::lit_term) for many lanes at once, for the packet path: the lit lanes' materials as rows
//! ([`MaterialRows`]) and the Phong terms worked out a whole row at a time ([`lit_terms`]).
//!
//! Why: term by term and lane by lane, the packet path's lights cost about as much as its
//! shadow rays (a sixth of a shaded render): each lane looked up its material, worked out its
//! mirror direction and products one component at a time, and raised to the power whether or
//! not its shadow ray was blocked. Here every operation of `lit_term` is one over a row
//! (glam's order, no fusing, so each lane has the scalar bits), the power is taken only in the
//! lanes whose term is added, and a packet whose lanes share one material (almost every one)
//! reads it once.

use glam::DVec3;

use crate::trace::bvh::PACKET;
use crate::trace::lanes::{Rows, lanes_of, splat};
use crate::trace::plan::MaterialPlan;
use crate::trace::scene::MaterialId;

/// One row per lane.
type Row = [f64; PACKET];

/// The Phong constants of each lane's material: Kd (zero where the material has none, which
/// gives the same term: `Kd·N·L` is +0 for N·L > 0), Ks and ns, and which lanes have a
/// highlight.
#[derive(Debug, Clone, Copy)]
pub(super) struct MaterialRows {
    kd: Rows<f64, PACKET>,
    ks: Rows<f64, PACKET>,
    ns: Row,
    highlight: u32,
}

impl MaterialRows {
    /// Every lane zero, without a highlight.
    #[inline(always)]
    fn zero() -> Self {
        MaterialRows {
            kd: [[0.0; PACKET]; 3],
            ks: [[0.0; PACKET]; 3],
            ns: [0.0; PACKET],
            highlight: 0,
        }
    }

    /// The materials of the lanes of `mask`, lane `l` using `materials[ids[l]]` (other lanes
    /// are zero and have no highlight).
    #[inline(always)]
    pub(super) fn new(materials: &[MaterialPlan], ids: &[MaterialId; PACKET], mask: u32) -> Self {
        if mask == 0 {
            return MaterialRows::zero();
        }
        let first = ids[mask.trailing_zeros() as usize];
        // A plain loop: `Iterator::all` stays out of the dispatched compilations.
        let mut differ = 0u32;
        for (l, &id) in ids.iter().enumerate() {
            differ |= u32::from(id != first) << l;
        }
        if differ & mask == 0 {
            // Built from whole rows, with nothing cleared first.
            let m = &materials[first as usize];
            let (ks, ns) = m.highlight.unwrap_or((DVec3::ZERO, 0.0));
            return MaterialRows {
                kd: splat::<f64, PACKET>(m.diffuse.unwrap_or(DVec3::ZERO)),
                ks: splat::<f64, PACKET>(ks),
                ns: [ns; PACKET],
                highlight: if m.highlight.is_some() { mask } else { 0 },
            };
        }
        let mut rows = MaterialRows::zero();
        for l in lanes_of(mask) {
            let m = &materials[ids[l] as usize];
            let kd = m.diffuse.unwrap_or(DVec3::ZERO).to_array();
            for (row, c) in rows.kd.iter_mut().zip(kd) {
                row[l] = c;
            }
            if let Some((ks, ns)) = m.highlight {
                for (row, c) in rows.ks.iter_mut().zip(ks.to_array()) {
                    row[l] = c;
                }
                rows.ns[l] = ns;
                rows.highlight |= 1 << l;
            }
        }
        rows
    }
}

/// What one light brings to each lane, before its Phong factors: the unit direction toward
/// it, its intensity there, and N·L (> 0 in the lanes that cast a shadow ray).
pub(super) struct IncidentRows {
    pub toward: Rows<f64, PACKET>,
    pub intensity: Rows<f64, PACKET>,
    pub n_dot_l: Row,
}

/// Per lane of `mask`, [`lit_term`](crate::trace::shade::integrator::lit_term) for the material of `m`, unit normal `n`, unit direction
/// toward the viewer `v` and the incidence `inc`, added to `sums` (the other lanes of `sums`
/// keep their bits).
#[inline(always)]
pub(super) fn add_lit_terms(
    m: &MaterialRows,
    n: &Rows<f64, PACKET>,
    v: &Rows<f64, PACKET>,
    inc: &IncidentRows,
    mask: u32,
    sums: &mut Rows<f64, PACKET>,
) {
    let ndl = &inc.n_dot_l;
    // R·V for R = 2(N·L)N − L, glam's order: (2·N·L)·N first, then per component less L.
    let mut r_dot_v = [0.0; PACKET];
    for (l, rv) in r_dot_v.iter_mut().enumerate() {
        let s = 2.0 * ndl[l];
        let r = [
            s * n[0][l] - inc.toward[0][l],
            s * n[1][l] - inc.toward[1][l],
            s * n[2][l] - inc.toward[2][l],
        ];
        *rv = r[0] * v[0][l] + r[1] * v[1][l] + r[2] * v[2][l];
    }
    // The power only where a highlight is added.
    let mut shine = 0u32;
    for (l, &rv) in r_dot_v.iter().enumerate() {
        shine |= u32::from(rv > 0.0) << l;
    }
    shine &= m.highlight & mask;
    let mut power = [0.0; PACKET];
    for l in lanes_of(shine) {
        power[l] = r_dot_v[l].powf(m.ns[l]);
    }
    #[allow(clippy::needless_range_loop)] // an axis and a lane index six rows
    for a in 0..3 {
        for l in 0..PACKET {
            let diffuse = m.kd[a][l] * ndl[l];
            let specular = diffuse + m.ks[a][l] * power[l];
            let term = if shine >> l & 1 != 0 {
                specular
            } else {
                diffuse
            };
            let lit = inc.intensity[a][l] * term;
            // Adding −0 leaves every value as it is (−0 and NaN included), so lanes outside
            // `mask` keep their bits without `if on { sum } else { old }`, which compiles to a
            // masked store (slow on AMD Zen 1).
            sums[a][l] += if mask >> l & 1 != 0 { lit } else { -0.0 };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::lanes::{lane, set_lane};
    use crate::trace::scene::Rgb;
    use crate::trace::shade::light::Incidence;
    use crate::trace::shade::terms::lit_term;

    fn material(diffuse: Option<Rgb>, highlight: Option<(Rgb, f64)>) -> MaterialPlan {
        MaterialPlan {
            ambient: None,
            diffuse,
            highlight,
            lit: true,
            reflect: None,
            refract: None,
        }
    }

    /// Lane-wise terms against `lit_term` lane by lane, bit for bit: shared and mixed
    /// materials, with and without diffuse or highlight, highlights facing away, lanes left
    /// out of the mask.
    #[test]
    fn lit_terms_have_lit_terms_bits() {
        let materials = [
            material(
                Some(Rgb::new(0.93, 0.667, 0.043)),
                Some((Rgb::new(0.2, 0.1, 0.1), 0.2)),
            ),
            material(
                Some(Rgb::new(0.3, 0.3, 0.1)),
                Some((Rgb::new(0.3, 0.3, 0.3), 5.0)),
            ),
            material(None, Some((Rgb::new(0.7, 0.1, 0.9), 37.5))),
            material(Some(Rgb::new(1.0 / 3.0, 0.1, 1e-9)), None),
        ];
        let mut n = [[0.0; PACKET]; 3];
        let mut v = [[0.0; PACKET]; 3];
        let mut inc = IncidentRows {
            toward: [[0.0; PACKET]; 3],
            intensity: [[0.0; PACKET]; 3],
            n_dot_l: [0.0; PACKET],
        };
        let mut scalar = Vec::new();
        for l in 0..PACKET {
            let f = l as f64;
            let nl = DVec3::new((f * 0.37).sin(), 1.0, (f * 0.11).cos()).normalize();
            // Half the viewers sit near the mirror direction (a highlight), half away from it.
            let toward = DVec3::new(0.3 - f * 0.05, 0.8, 0.2 + f * 0.01).normalize();
            let mirror = 2.0 * nl.dot(toward) * nl - toward;
            let vl = if l % 2 == 0 {
                (mirror + DVec3::new(0.01 * f, 0.0, -0.02)).normalize()
            } else {
                -mirror
            };
            let intensity = Rgb::new(0.8, 0.9 - f * 0.01, 1.0 / (1.0 + f));
            let ndl = nl.dot(toward);
            assert!(ndl > 0.0);
            set_lane(&mut n, l, nl);
            set_lane(&mut v, l, vl);
            set_lane(&mut inc.toward, l, toward);
            set_lane(&mut inc.intensity, l, intensity);
            inc.n_dot_l[l] = ndl;
            let i = Incidence {
                toward,
                position: None,
                intensity,
            };
            scalar.push((nl, vl, i, ndl));
        }
        let mask = 0b1011_1111_0111_1101u32;
        let mixed: [MaterialId; PACKET] = std::array::from_fn(|l| (l % 4) as MaterialId);
        for ids in [[1; PACKET], mixed] {
            let rows = MaterialRows::new(&materials, &ids, mask);
            let start = Rgb::new(0.25, -0.0, 1e-3);
            let mut sums = [[0.0; PACKET]; 3];
            for l in 0..PACKET {
                set_lane(&mut sums, l, start);
            }
            add_lit_terms(&rows, &n, &v, &inc, mask, &mut sums);
            for (l, (nl, vl, i, ndl)) in scalar.iter().enumerate() {
                let want = if mask >> l & 1 != 0 {
                    start + lit_term(&materials[ids[l] as usize], *nl, *vl, i, *ndl)
                } else {
                    start
                };
                let got = lane(&sums, l);
                assert_eq!(
                    got.to_array().map(f64::to_bits),
                    want.to_array().map(f64::to_bits),
                    "lane {l}, materials {ids:?}"
                );
            }
        }
    }
}

//! The fuzzy compensator of FNTSMC and IFNTSMC (docs/controller.md, paper section 5.3
//! and Table 1): inputs s and s_dot, output u_m; seven labels NB..PB with triangular memberships
//! on the normalised universe [-1, 1], Mamdani (min) inference, max aggregation, centre of
//! gravity defuzzification; fixed or variable universes (eq. 23).

use super::params::FuzzyParams;

/// Label indices: NB = -3, NM = -2, NS = -1, ZO = 0, PS = 1, PM = 2, PB = 3.
pub const LABELS: [&str; 7] = ["NB", "NM", "NS", "ZO", "PS", "PM", "PB"];

/// Table 1 of the paper exactly as printed: rows are s from PB (top) to NB (bottom), columns
/// s_dot from NB to PB; entries are output label indices.
pub const TABLE_1_AS_PRINTED: [[i8; 7]; 7] = [
    [0, 1, 2, 3, 3, 3, 3],       // s = PB
    [-1, 0, 1, 2, 3, 3, 3],      // s = PM
    [-2, -1, 0, 1, 2, 3, 3],     // s = PS
    [-3, -2, -1, 0, 1, 2, 3],    // s = ZO
    [-3, -3, -2, -1, 0, 1, 2],   // s = NS
    [-3, -3, -3, -2, -1, 0, 1],  // s = NM
    [-3, -3, -3, -3, -2, -1, 0], // s = NB
];

/// Output label of the rule (s label i, s_dot label j), indices -3..=3: Table 1.
pub fn rule(i: i8, j: i8) -> i8 {
    TABLE_1_AS_PRINTED[(3 - i) as usize][(j + 3) as usize]
}

const WIDTH: f64 = 1.0 / 3.0;

/// Triangular membership of label k (centre k/3, half-width 1/3) at normalised x.
pub fn membership(k: i8, x: f64) -> f64 {
    (1.0 - (x - k as f64 * WIDTH).abs() / WIDTH).max(0.0)
}

/// The centroid is computed on 2 HALF + 1 points of the output universe.
const HALF: usize = 300;

/// Mamdani inference with centroid defuzzification on normalised inputs; result in [-1, 1].
pub fn infer_normalised(ns: f64, nsd: f64) -> f64 {
    let ns = ns.clamp(-1.0, 1.0);
    let nsd = nsd.clamp(-1.0, 1.0);
    // At most two adjacent labels of each input are active.
    let active = |x: f64| -> [(i8, f64); 2] {
        let lo = ((x / WIDTH).floor() as i8).clamp(-3, 2);
        [(lo, membership(lo, x)), (lo + 1, membership(lo + 1, x))]
    };
    // Firing strength per output label (max over rules with that consequent).
    let mut strength = [0.0f64; 7];
    for (i, mi) in active(ns) {
        for (j, mj) in active(nsd) {
            let w = mi.min(mj);
            let o = (rule(i, j) + 3) as usize;
            strength[o] = strength[o].max(w);
        }
    }
    // Grid z = g/HALF, g = -HALF..HALF, summed in mirrored pairs so that the map is exactly odd.
    let mu = |z: f64| -> f64 {
        strength
            .iter()
            .enumerate()
            .filter(|(_, w)| **w > 0.0)
            .map(|(o, &w)| w.min(membership(o as i8 - 3, z)))
            .fold(0.0, f64::max)
    };
    let (mut num, mut den) = (0.0, mu(0.0));
    for g in 1..=HALF {
        let z = g as f64 / HALF as f64;
        let (plus, minus) = (mu(z), mu(-z));
        num += z * (plus - minus);
        den += plus + minus;
    }
    if den > 0.0 { num / den } else { 0.0 }
}

/// Contraction-expansion factor a(x) = min(|x|/d, 1)^tau + xi.
pub fn input_scale(x: f64, d: f64, tau: f64, xi: f64) -> f64 {
    (x.abs() / d).min(1.0).powf(tau) + xi
}

/// Output factor b = ((min(|s|/d_s,1) + min(|s_dot|/d_sd,1)) / 2)^tau + xi.
pub fn output_scale(s: f64, s_dot: f64, f: &FuzzyParams) -> f64 {
    (((s.abs() / f.d_s).min(1.0) + (s_dot.abs() / f.d_sd).min(1.0)) / 2.0).powf(f.tau) + f.xi
}

/// u_m for one joint. `variable`: IFNTSMC's variable universes; otherwise fixed universes.
pub fn compensation(s: f64, s_dot: f64, f: &FuzzyParams, variable: bool) -> f64 {
    if variable {
        let ns = s / (input_scale(s, f.d_s, f.tau, f.xi) * f.d_s);
        let nsd = s_dot / (input_scale(s_dot, f.d_sd, f.tau, f.xi) * f.d_sd);
        output_scale(s, s_dot, f) * f.y * infer_normalised(ns, nsd)
    } else {
        f.y * infer_normalised(s / f.d_s, s_dot / f.d_sd)
    }
}

/// Largest |d u_m / d s_dot| over a grid of the operating region (finite differences), the
/// fuzzy path's gain in the one-sample loop u_m,k -> s_k+1 - s_k -> u_m,k+1.
pub fn max_slope_in_s_dot(f: &FuzzyParams, variable: bool) -> f64 {
    let mut worst: f64 = 0.0;
    let n = 41;
    for a in 0..n {
        let s = f.d_s * (-1.2 + 2.4 * a as f64 / (n - 1) as f64);
        for b in 0..n {
            let sd = f.d_sd * (-1.2 + 2.4 * b as f64 / (n - 1) as f64);
            let h = 1e-4 * f.d_sd;
            let slope = (compensation(s, sd + h, f, variable)
                - compensation(s, sd - h, f, variable))
                / (2.0 * h);
            worst = worst.max(slope.abs());
        }
    }
    worst
}

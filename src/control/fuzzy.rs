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

/// Mamdani inference with centroid defuzzification on normalised inputs; result in [-1, 1].
///
/// The centroid is exact: the aggregated output membership mu(z) = max_o min(w_o, tri_o(z))
/// is piecewise linear, with kinks only at the label centres k/3, at the points where an edge
/// of a triangle crosses a firing level w (k/3 +- (1 - w)/3), and where two neighbouring
/// edges cross ((2k + 1)/6). Between consecutive kinks mu is linear, so int mu and int z mu
/// are sums of closed-form terms. The map is made exactly odd by construction,
/// F(s, sd) = (G(s, sd) - G(-s, -sd)) / 2 with G the centroid above.
pub fn infer_normalised(ns: f64, nsd: f64) -> f64 {
    let (ns, nsd) = (ns.clamp(-1.0, 1.0), nsd.clamp(-1.0, 1.0));
    0.5 * (centroid(ns, nsd) - centroid(-ns, -nsd))
}

/// The centroid of the aggregated output for inputs already in [-1, 1].
///
/// The output labels are triangles of half-width W = 1/3 centred on a grid of spacing W, so
/// on each interval [c_k, c_k + W] between neighbouring centres only labels k and k + 1 are
/// non-zero and, with t = (z - c_k) / W, mu = max(f, g), f = min(w_k, 1 - t), g = min(w_k+1,
/// t). Since max(f, g) = f + g - min(f, g) and min(f, g) = min(m, t, 1 - t) with m = min(w_k,
/// w_k+1, 1/2), the integrals over t in [0, 1] are closed forms (docs/controller.md):
///
///   int f = w_k - w_k^2 / 2,          int t f = (1 - (1 - w_k)^3) / 6,
///   int g = w_k+1 - w_k+1^2 / 2,      int t g = w_k+1 / 2 - w_k+1^3 / 6,
///   int min(f, g) = m - m^2,          int t min(f, g) = (m - m^2) / 2 (symmetric about 1/2).
///
/// (An earlier version integrated between the sorted kinks with trapezoids; both are exact,
/// and they agree to rounding, tests/fuzzy_compensator.rs.)
fn centroid(ns: f64, nsd: f64) -> f64 {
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
    let (mut area, mut moment) = (0.0, 0.0);
    for k in 0..6 {
        let (wl, wr) = (strength[k], strength[k + 1]);
        if wl == 0.0 && wr == 0.0 {
            continue;
        }
        let m = wl.min(wr).min(0.5);
        let overlap = m - m * m;
        let u = 1.0 - wl;
        // int mu dt and int t mu dt over the interval
        let a = (wl - 0.5 * wl * wl) + (wr - 0.5 * wr * wr) - overlap;
        let mt = (1.0 - u * u * u) / 6.0 + (0.5 * wr - wr * wr * wr / 6.0) - 0.5 * overlap;
        // (An error that is the same for x and -x, in the overlap's moment or a shift of
        // every centre, cancels in F = (G(x) - G(-x)) / 2, so no test of F can see it:
        // docs/mutants.md lists those mutants as equivalent.)
        // z = c + W t, dz = W dt
        let c = (k as f64 - 3.0) * WIDTH;
        area += WIDTH * a;
        moment += WIDTH * (c * a + WIDTH * mt);
    }
    if area > 0.0 { moment / area } else { 0.0 }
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
/// fuzzy path's gain in the one-sample loop u_m,k -> s_k+1 - s_k -> u_m,k+1. A sampled
/// estimate: the map's slope peaks near the edges of the universes, and finer scans find
/// larger values (about 1.4 x for fixed, 1.75 x for variable universes; see
/// tests/fuzzy_compensator.rs), so the bound the tuning designs with is not a guarantee.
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

//! The fuzzy compensator (docs/controller.md): the rule base against Table 1 of the paper
//! (tests/fixtures/table1.txt), and the normalised map's zero, oddness, bounds and monotonicity.

use flexarm::control::FuzzyParams;
use flexarm::control::fuzzy::{
    LABELS, TABLE_1_AS_PRINTED, compensation, infer_normalised, max_slope_in_s_dot, membership,
    rule,
};

#[test]
fn rule_table_equals_table_1_of_the_paper_cell_by_cell() {
    // Table 1 as printed in the paper (doi:10.3390/electronics11081263), transcribed into a
    // fixture; the column header's Cyrillic "РМ" of the source text is read as PM.
    let paper = include_str!("fixtures/table1.txt");
    let start = paper
        .find("Table 1. Control rule base.")
        .expect("Table 1 in the paper");
    let rows: Vec<&str> = paper[start..].lines().skip(3).take(7).collect();
    let index = |label: &str| {
        LABELS
            .iter()
            .position(|l| *l == label)
            .map(|k| k as i8 - 3)
            .unwrap_or_else(|| panic!("label {label}"))
    };
    let expected_rows = ["PB", "PM", "PS", "ZO", "NS", "NM", "NB"];
    for (r, line) in rows.iter().enumerate() {
        let cells: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(cells.len(), 8, "row {r}: {line}");
        assert_eq!(cells[0], expected_rows[r]);
        for (c, cell) in cells[1..].iter().enumerate() {
            assert_eq!(
                TABLE_1_AS_PRINTED[r][c],
                index(cell),
                "row s = {}, column s_dot = {}",
                cells[0],
                LABELS[c]
            );
        }
    }
    // and the table is output = sat(i + j, -3..3)
    for i in -3..=3i8 {
        for j in -3..=3i8 {
            assert_eq!(rule(i, j), (i + j).clamp(-3, 3));
        }
    }
}

fn grid() -> impl Iterator<Item = (f64, f64)> {
    (0..=40).flat_map(|a| (0..=40).map(move |b| (-1.2 + 0.06 * a as f64, -1.2 + 0.06 * b as f64)))
}

#[test]
fn fuzzy_map_is_zero_at_the_origin_odd_bounded_and_monotone_within_tolerance() {
    let f = FuzzyParams {
        d_s: 0.5,
        d_sd: 4.0,
        y: 2.0,
        tau: 0.4,
        xi: 0.1,
    };
    for variable in [false, true] {
        assert_eq!(compensation(0.0, 0.0, &f, variable), 0.0);
        let bound = f.y * if variable { 1.0 + f.xi } else { 1.0 };
        for (a, b) in grid() {
            let (s, sd) = (a * f.d_s, b * f.d_sd);
            let u = compensation(s, sd, &f, variable);
            assert!(
                (u + compensation(-s, -sd, &f, variable)).abs() < 1e-12,
                "odd at ({s}, {sd})"
            );
            assert!(u.abs() <= bound, "|u_m| = {u} > {bound}");
        }
    }
    // Max-min inference with centroid: monotone to within 0.5 % of the output bound.
    let tol = 0.005;
    let mut worst: f64 = 0.0;
    for k in 0..=200 {
        let x = -1.0 + 0.01 * k as f64;
        let mut prev_s = infer_normalised(-1.0, x);
        let mut prev_sd = infer_normalised(x, -1.0);
        for m in 1..=400 {
            let y = -1.0 + 0.005 * m as f64;
            let us = infer_normalised(y, x);
            let usd = infer_normalised(x, y);
            worst = worst.max(prev_s - us).max(prev_sd - usd);
            prev_s = us;
            prev_sd = usd;
        }
    }
    println!("largest decrease of the normalised fuzzy map along an input: {worst:.5}");
    assert!(worst <= tol, "not monotone within {tol}: decrease {worst}");
    assert!(infer_normalised(1.0, 1.0) > 0.5 && infer_normalised(0.5, 0.0) > 0.0);
}

#[test]
fn the_fuzzy_map_has_the_analytic_centroids() {
    // Independent values: single rules fire, so the aggregated output is one triangle (or two
    // symmetric ones), whose centroid is known in closed form. The implementation integrates
    // the piecewise-linear aggregate exactly (the 601-point grid it replaced was off by
    // 1.1e-3 at (1, 1): 0.8900 against 8/9), so the values hold to rounding.
    // (1, 1): PB x PB -> PB; the PB triangle on [2/3, 1] cut at the universe's edge has its
    // centroid at 2/3 + (2/3)(1/3) = 8/9.
    assert!(
        (infer_normalised(1.0, 1.0) - 8.0 / 9.0).abs() < 1e-12,
        "{}",
        infer_normalised(1.0, 1.0)
    );
    // (1/3, 0): PS x ZO -> PS, a whole triangle centred at 1/3.
    assert!(
        (infer_normalised(1.0 / 3.0, 0.0) - 1.0 / 3.0).abs() < 1e-12,
        "{}",
        infer_normalised(1.0 / 3.0, 0.0)
    );
    // (1/6, 0): ZO and PS half active -> ZO and PS at height 1/2, symmetric about 1/6.
    assert!(
        (infer_normalised(1.0 / 6.0, 0.0) - 1.0 / 6.0).abs() < 1e-12,
        "{}",
        infer_normalised(1.0 / 6.0, 0.0)
    );
    // (1/3, -1/3): PS x NS -> ZO: zero.
    assert_eq!(infer_normalised(1.0 / 3.0, -1.0 / 3.0), 0.0);
    // saturation of the inputs: beyond the universe the map stays at its edge value
    assert_eq!(infer_normalised(5.0, 7.0), infer_normalised(1.0, 1.0));
}

#[test]
fn fixed_and_variable_universes_scale_as_documented() {
    let f = FuzzyParams {
        d_s: 0.5,
        d_sd: 4.0,
        y: 2.0,
        tau: 0.3,
        xi: 0.2,
    };
    for (s, sd) in [(0.2, 1.0), (-0.1, 3.0), (0.4, -0.5), (0.7, 6.0)] {
        // FNTSMC: u_m = Y * F(s / D_s, s_dot / D_sd)
        let fixed = compensation(s, sd, &f, false);
        assert_eq!(fixed, f.y * infer_normalised(s / f.d_s, sd / f.d_sd));
        assert!(fixed != 0.0);
        // IFNTSMC: inputs contracted by a(x) = min(|x|/D, 1)^tau + xi, output by
        // b = ((min(|s|/D_s, 1) + min(|s_dot|/D_sd, 1)) / 2)^tau + xi (docs/controller.md),
        // written out here independently of the implementation.
        let a = |x: f64, d: f64| (x.abs() / d).min(1.0).powf(f.tau) + f.xi;
        let b =
            (((s.abs() / f.d_s).min(1.0) + (sd.abs() / f.d_sd).min(1.0)) / 2.0).powf(f.tau) + f.xi;
        let expected =
            b * f.y * infer_normalised(s / (a(s, f.d_s) * f.d_s), sd / (a(sd, f.d_sd) * f.d_sd));
        let variable = compensation(s, sd, &f, true);
        assert!(
            (variable - expected).abs() <= 1e-15 * expected.abs().max(1.0),
            "{variable} vs {expected}"
        );
        assert!(
            variable != fixed,
            "the variable universe changes u_m at ({s}, {sd})"
        );
    }
}

#[test]
fn the_exact_centroid_agrees_with_a_fine_numerical_integration() {
    // An independent check of the closed form: the centroid of the same aggregate by the
    // midpoint rule on 200 001 points, over a grid of inputs with two to four rules firing.
    let reference = |ns: f64, nsd: f64| -> f64 {
        let act = |x: f64| -> Vec<(i8, f64)> {
            (-3..=3)
                .map(|k| (k, membership(k, x)))
                .filter(|(_, m)| *m > 0.0)
                .collect()
        };
        let mut w = [0.0f64; 7];
        for (i, mi) in act(ns) {
            for (j, mj) in act(nsd) {
                let o = (rule(i, j) + 3) as usize;
                w[o] = w[o].max(mi.min(mj));
            }
        }
        let n = 200_001;
        let (mut num, mut den) = (0.0, 0.0);
        for g in 0..n {
            let z = -1.0 + 2.0 * (g as f64 + 0.5) / n as f64;
            let m = (0..7)
                .map(|o| w[o].min(membership(o as i8 - 3, z)))
                .fold(0.0, f64::max);
            num += z * m;
            den += m;
        }
        num / den
    };
    for (ns, nsd) in [
        (0.1, 0.2),
        (0.45, -0.8),
        (-0.9, 0.35),
        (0.7, 0.7),
        (0.05, -0.05),
        (1.0, -0.2),
    ] {
        let exact = infer_normalised(ns, nsd);
        let num = reference(ns, nsd);
        assert!(
            (exact - num).abs() < 1e-8,
            "({ns}, {nsd}): exact {exact}, numerical {num}"
        );
    }
}

#[test]
fn the_loop_gain_slope_is_the_maximum_over_its_documented_grid() {
    // max |d u_m / d s_dot| as the tuning uses it to choose D_sd: central differences with
    // h = 1e-4 D_sd on a 41 x 41 grid over |s| <= 1.2 D_s, |s_dot| <= 1.2 D_sd, written out
    // here independently. A sampled maximum under-estimates the supremum: finer scans find
    // about 2.1 (fixed universes) and 5.0 (variable) where this grid finds 1.54 and 2.86 for
    // the parameters below, so the designed loop-gain bound of 0.5 is not a guaranteed bound
    // (the closed-loop check at initialisation is what decides; see docs/controller-fmu.md).
    for variable in [false, true] {
        let f = FuzzyParams {
            d_s: 0.5,
            d_sd: 4.0,
            y: 2.0,
            tau: 0.3,
            xi: 0.2,
        };
        let mut worst: f64 = 0.0;
        let n = 41;
        for a in 0..n {
            let s = f.d_s * (-1.2 + 2.4 * a as f64 / (n - 1) as f64);
            for b in 0..n {
                let sd = f.d_sd * (-1.2 + 2.4 * b as f64 / (n - 1) as f64);
                let h = 1e-4 * f.d_sd;
                let up = compensation(s, sd + h, &f, variable);
                let down = compensation(s, sd - h, &f, variable);
                worst = worst.max(((up - down) / (2.0 * h)).abs());
            }
        }
        let got = max_slope_in_s_dot(&f, variable);
        assert!(
            (got - worst).abs() <= 1e-12 * worst,
            "variable {variable}: {got} vs {worst}"
        );
        let expected = if variable { 2.86 } else { 1.54 };
        assert!(
            (got - expected).abs() < 0.01,
            "variable {variable}: {got} (regression value {expected})"
        );
    }
}

/// The closed-form centroid against a brute-force one: mu(z) = max over the 49 rules of
/// min(w_rule, tri_out(z)) sampled at 20 001 points of [-1, 1], integrated by the trapezoid
/// rule, at 100 seeded random inputs (the brute force's own error is below 1e-7 there).
#[test]
fn the_closed_form_centroid_agrees_with_brute_force_integration() {
    let mut rng = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64 * 2.2 - 1.1
    };
    let n = 20_000;
    let mut worst: f64 = 0.0;
    for _ in 0..100 {
        let (s, sd) = (next(), next());
        let (cs, csd) = (s.clamp(-1.0, 1.0), sd.clamp(-1.0, 1.0));
        let (mut area, mut moment) = (0.0, 0.0);
        for k in 0..=n {
            let z = -1.0 + 2.0 * k as f64 / n as f64;
            let mut mu: f64 = 0.0;
            for i in -3..=3i8 {
                for j in -3..=3i8 {
                    let w = membership(i, cs).min(membership(j, csd));
                    mu = mu.max(w.min(membership(flexarm::control::fuzzy::rule(i, j), z)));
                }
            }
            let weight = if k == 0 || k == n { 0.5 } else { 1.0 };
            area += weight * mu;
            moment += weight * mu * z;
        }
        let brute = if area > 0.0 { moment / area } else { 0.0 };
        worst = worst.max((infer_normalised(s, sd) - brute).abs());
    }
    assert!(worst < 1e-6, "closed form against brute force: {worst:e}");
}

/// The closed-form centroid against an exact integration of another kind: the aggregate is
/// linear between its kinks (on each interval between neighbouring output centres: the clip
/// points, the crossings and the ends), so trapezoids between the sorted kinks integrate it
/// exactly. The two agree to rounding (1e-14) at 10 000 seeded inputs, including the corners
/// where one input is at +-1 or a label's edge.
#[test]
fn the_closed_form_centroid_equals_the_exact_piecewise_linear_integration() {
    let g = |ns: f64, nsd: f64| -> f64 {
        let mut w = [0.0f64; 7];
        for i in -3..=3i8 {
            for j in -3..=3i8 {
                let o = (rule(i, j) + 3) as usize;
                w[o] = w[o].max(membership(i, ns).min(membership(j, nsd)));
            }
        }
        let (mut area, mut moment) = (0.0, 0.0);
        for k in 0..6 {
            let (wl, wr) = (w[k], w[k + 1]);
            let mu = |t: f64| wl.min(1.0 - t).max(wr.min(t));
            let mut ts = [0.0, 1.0, 1.0 - wl, wr, 0.5, wl, 1.0 - wr];
            ts.sort_by(f64::total_cmp);
            let c = (k as f64 - 3.0) / 3.0;
            for p in ts.windows(2) {
                let (a, b) = (c + p[0] / 3.0, c + p[1] / 3.0);
                let (ma, mb) = (mu(p[0]), mu(p[1]));
                area += 0.5 * (b - a) * (ma + mb);
                moment += (b - a) / 6.0 * (a * (2.0 * ma + mb) + b * (ma + 2.0 * mb));
            }
        }
        if area > 0.0 { moment / area } else { 0.0 }
    };
    let mut rng = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let mut inputs: Vec<(f64, f64)> = (0..10_000).map(|_| (next(), next())).collect();
    for a in [-1.0, -2.0 / 3.0, -0.5, 0.0, 1.0 / 3.0, 1.0] {
        inputs.extend([(a, 0.3), (0.3, a), (a, a), (a, -a)]);
    }
    let mut worst: f64 = 0.0;
    for (s, sd) in inputs {
        let exact = 0.5 * (g(s, sd) - g(-s, -sd));
        worst = worst.max((infer_normalised(s, sd) - exact).abs());
    }
    println!("closed form against the piecewise-linear integration: {worst:e}");
    assert!(worst < 1e-14, "worst difference {worst:e}");
}

//! The fuzzy compensator (docs/controller.md): the rule base against Table 1 of the paper
//! (tests/fixtures/table1.txt), and the normalised map's zero, oddness, bounds and monotonicity.

use flexarm::control::FuzzyParams;
use flexarm::control::fuzzy::{LABELS, TABLE_1_AS_PRINTED, compensation, infer_normalised, rule};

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

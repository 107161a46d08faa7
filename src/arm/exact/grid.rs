//! The material grid of link 2: Gauss-Legendre nodes over [0, L2] and the matrix that integrates
//! a field sampled at them from the clamp to every node and to the tip (docs/exact-model.md,
//! "Discretisation").
//!
//! A field f sampled at the N nodes is taken as its interpolating polynomial of degree N - 1;
//! `cumulative(j, k)` is the integral of the k-th Lagrange basis polynomial from 0 to node j
//! (row N: to the tip, i.e. the quadrature weights). For the smooth fields of the elastica
//! (cos and sin of a sum of mode slopes) the error falls faster than any power of N.

use gauss_quad::GaussLegendre;
use std::num::NonZeroUsize;

/// Most nodes a grid may have (the fixed storage of the per-evaluation scratch).
pub const MAX_NODES: usize = 24;
/// Fewest nodes (below this the cumulative rule cannot resolve even one mode slope).
pub const MIN_NODES: usize = 4;

/// Gauss-Legendre nodes over [0, L] with their weights and the cumulative-integration matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// Number of nodes N.
    pub n: usize,
    /// Node positions s_k in (0, L), increasing.
    pub s: [f64; MAX_NODES],
    /// Quadrature weights: sum_k w_k f(s_k) ~ int_0^L f.
    pub w: [f64; MAX_NODES],
    /// (N + 1) x N, row-major: row j < N integrates from 0 to s_j, row N from 0 to L.
    cumulative: Vec<f64>,
}

/// Gauss-Legendre nodes and weights on [-1, 1], increasing in the node.
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let rule = GaussLegendre::new(NonZeroUsize::new(n).expect("n >= MIN_NODES > 0"));
    let mut pairs: Vec<(f64, f64)> = rule.iter().map(|(x, w)| (*x, *w)).collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    pairs
}

impl Grid {
    /// The grid of `n` nodes (MIN_NODES..=MAX_NODES) over [0, length].
    pub fn new(n: usize, length: f64) -> Result<Self, String> {
        if !(MIN_NODES..=MAX_NODES).contains(&n) {
            return Err(format!(
                "n_nodes must be in {MIN_NODES}..={MAX_NODES}, got {n}"
            ));
        }
        let rule = gauss_legendre(n);
        let half = 0.5 * length;
        let mut s = [0.0; MAX_NODES];
        let mut w = [0.0; MAX_NODES];
        for (k, &(x, wk)) in rule.iter().enumerate() {
            s[k] = half * (1.0 + x);
            w[k] = half * wk;
        }
        // The Lagrange basis on the nodes in barycentric form; each l_k is a polynomial of degree
        // n - 1, so the n-point rule mapped onto [0, s_j] integrates it exactly.
        let mut bary = [1.0; MAX_NODES];
        for k in 0..n {
            for m in 0..n {
                if m != k {
                    bary[k] /= s[k] - s[m];
                }
            }
        }
        let lagrange = |k: usize, x: f64| -> f64 {
            let mut p = bary[k];
            for m in 0..n {
                if m != k {
                    p *= x - s[m];
                }
            }
            p
        };
        let mut cumulative = vec![0.0; (n + 1) * n];
        for j in 0..n {
            let hj = 0.5 * s[j];
            for k in 0..n {
                cumulative[j * n + k] = rule
                    .iter()
                    .map(|&(x, wq)| hj * wq * lagrange(k, hj * (1.0 + x)))
                    .sum();
            }
        }
        cumulative[n * n..].copy_from_slice(&w[..n]);
        Ok(Grid {
            n,
            s,
            w,
            cumulative,
        })
    }

    /// Row j of the cumulative matrix (j = N: the tip).
    #[inline(always)]
    pub fn row(&self, j: usize) -> &[f64] {
        &self.cumulative[j * self.n..(j + 1) * self.n]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cumulative rule integrates polynomials of degree N - 1 exactly and the tip row is
    /// the quadrature (degree 2N - 1); a smooth non-polynomial (cos) converges to rounding.
    #[test]
    fn the_cumulative_rule_is_exact_for_polynomials_and_converges_for_smooth_fields() {
        let l = 0.7;
        for n in [MIN_NODES, 8, 16, MAX_NODES] {
            let g = Grid::new(n, l).unwrap();
            let deg = n - 1;
            for j in 0..=n {
                let upper = if j < n { g.s[j] } else { l };
                let f: f64 = (0..n).map(|k| g.row(j)[k] * g.s[k].powi(deg as i32)).sum();
                let exact = upper.powi(deg as i32 + 1) / (deg as f64 + 1.0);
                assert!((f - exact).abs() < 1e-13 * exact.max(1e-3), "n {n} j {j}");
            }
            let tip: f64 = (0..n).map(|k| g.w[k] * g.s[k].powi(2 * n as i32 - 1)).sum();
            let exact = l.powi(2 * n as i32) / (2.0 * n as f64);
            assert!((tip - exact).abs() < 1e-13 * exact, "n {n}: {tip} {exact}");
        }
        let g = Grid::new(16, l).unwrap();
        for j in 0..g.n {
            let f: f64 = (0..g.n).map(|k| g.row(j)[k] * (5.0 * g.s[k]).cos()).sum();
            assert!((f - (5.0 * g.s[j]).sin() / 5.0).abs() < 1e-14);
        }
    }

    #[test]
    fn a_node_count_out_of_range_is_refused_by_name() {
        for n in [0, MIN_NODES - 1, MAX_NODES + 1] {
            assert!(Grid::new(n, 1.0).unwrap_err().contains("n_nodes"));
        }
    }
}

//! Sliding surfaces (docs/controller.md, paper eqs. 15 and 18), error e = y_d - y.

/// sig(x)^r = |x|^r sgn(x), computed without pow() of a negative base.
pub fn sig(x: f64, r: f64) -> f64 {
    if x == 0.0 {
        0.0
    } else {
        x.signum() * x.abs().powf(r)
    }
}

/// sgn with sgn(0) = 0.
pub fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// SMC: s = e_dot + c e.
pub fn linear(e: f64, e_dot: f64, c: f64) -> f64 {
    e_dot + c * e
}

/// NTSM: s = e + beta sig(e_dot)^(p/v).
pub fn terminal(e: f64, e_dot: f64, beta: f64, p_over_v: f64) -> f64 {
    e + beta * sig(e_dot, p_over_v)
}

/// ds/de_dot of either surface (used for the one-sample loop-gain bound of the fuzzy path).
pub fn ds_de_dot(e_dot: f64, terminal_surface: Option<(f64, f64)>) -> f64 {
    match terminal_surface {
        None => 1.0,
        Some((beta, r)) => beta * r * e_dot.abs().powf(r - 1.0),
    }
}

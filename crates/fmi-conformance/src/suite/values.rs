//! Get and set: unknown value references, non-finite values, causality and variability, min/max.

use super::*;

/// Conformance check: unknown value references are named.
pub fn unknown_value_references_are_named(t: &Target) {
    let s = t.instance("unknown-vr");
    s.initialize();
    let vr = t.unknown_vr(Fmi2Type::Real);
    let st = s.set_real(vr, 1.0);
    assert_error_logged(
        &s,
        st,
        &[
            "fmi2SetReal",
            &format!("unknown value reference {vr} for type Real"),
        ],
    );
    let s = t.instance("unknown-vr-get");
    s.initialize();
    let st = s.get_real(vr).unwrap_err();
    assert_error_logged(&s, st, &["fmi2GetReal", &vr.to_string()]);
    let s = t.instance("unknown-vr-bool");
    s.initialize();
    let vr = t.unknown_vr(Fmi2Type::Boolean);
    let st = s.get_boolean(vr).unwrap_err();
    // the type in FMI 2.0's words, not only in the function's name
    let named = format!("unknown value reference {vr} for type Boolean");
    assert_error_logged(&s, st, &["fmi2GetBoolean", &named]);
    let s = t.instance("unknown-vr-int");
    s.initialize();
    let vr = t.unknown_vr(Fmi2Type::Integer);
    let st = s.set_integer(vr, 1);
    let named = format!("unknown value reference {vr} for type Integer");
    assert_error_logged(&s, st, &["fmi2SetInteger", &named]);
}

/// Conformance check: non finite values are rejected.
pub fn non_finite_values_are_rejected(t: &Target) {
    let Some(v) = t.first(|v| {
        v.ty == Fmi2Type::Real && matches!(v.causality, Causality::Input | Causality::Parameter)
    }) else {
        return;
    };
    for (i, bad) in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY]
        .into_iter()
        .enumerate()
    {
        let s = t.instance(&format!("nan-{i}"));
        let st = s.set_real(v.vr, bad);
        assert_error_logged(
            &s,
            st,
            &["fmi2SetReal", &format!("({})", v.name), "not finite"],
        );
    }
}

/// Conformance check: causality and variability decide what is settable.
pub fn causality_and_variability_decide_what_is_settable(t: &Target) {
    if let Some(p) = t.first(|v| {
        v.ty == Fmi2Type::Real
            && v.causality == Causality::Parameter
            && v.variability == Variability::Fixed
    }) {
        let s = t.instance("fixed");
        s.initialize();
        let x = s.get_real(p.vr).unwrap();
        let st = s.set_real(p.vr, x);
        assert_error_logged(
            &s,
            st,
            &["fmi2SetReal", &format!("({})", p.name), "fixed parameter"],
        );
    }
    if let Some(p) = t.first(|v| {
        v.ty == Fmi2Type::Real
            && v.causality == Causality::Parameter
            && v.variability == Variability::Tunable
    }) {
        let s = t.instance("tunable");
        s.initialize();
        let x = s.get_real(p.vr).unwrap();
        assert_eq!(
            s.set_real(p.vr, x),
            OK,
            "{} is tunable: {}",
            p.name,
            s.log.dump()
        );
    }
    if let Some(o) = t.first(|v| v.ty == Fmi2Type::Real && v.causality == Causality::Output) {
        let s = t.instance("output-set");
        s.initialize();
        let st = s.set_real(o.vr, 1.0);
        assert_error_logged(&s, st, &["fmi2SetReal", &format!("({})", o.name), "output"]);
    }
    if let Some(c) =
        t.first(|v| v.ty == Fmi2Type::Real && v.causality == Causality::CalculatedParameter)
    {
        let s = t.instance("calc-set");
        let st = s.set_real(c.vr, 1.0);
        assert_error_logged(
            &s,
            st,
            &[
                "fmi2SetReal",
                &format!("({})", c.name),
                "calculated parameter",
            ],
        );
    }
}

/// Conformance check: values outside min max are rejected.
pub fn values_outside_min_max_are_rejected(t: &Target) {
    let bounded = t.vars().filter(|v| {
        matches!(v.causality, Causality::Input | Causality::Parameter)
            && matches!(v.ty, Fmi2Type::Real | Fmi2Type::Integer)
            && (v.min.is_some() || v.max.is_some())
    });
    let mut probed = 0;
    for (k, v) in bounded.enumerate() {
        for (side, x) in [
            ("min", v.min.map(|m| m - 1.0)),
            ("max", v.max.map(|m| m + 1.0)),
        ] {
            let Some(x) = x else { continue };
            let s = t.instance(&format!("range-{k}-{side}"));
            let (st, function) = match v.ty {
                Fmi2Type::Real => (s.set_real(v.vr, x), "fmi2SetReal"),
                _ => (s.set_integer(v.vr, x as i32), "fmi2SetInteger"),
            };
            assert_error_logged(&s, st, &[function, &format!("({})", v.name), "outside"]);
            probed += 1;
        }
    }
    let declared = t
        .vars()
        .filter(|v| v.min.is_some() || v.max.is_some())
        .count();
    assert!(
        declared == 0 || probed > 0,
        "bounded variables exist but none was probed"
    );
}

//! ModelStructure/InitialUnknowns: every dependency that can be observed is declared.

use super::*;

/// The knowns of initialisation (FMI 2.0.4 section 2.2.8): parameters with initial exact and
/// inputs, of type Real or Integer.
fn initial_knowns(t: &Target) -> Vec<&'static Variable> {
    t.vars()
        .filter(|v| {
            matches!(v.ty, Fmi2Type::Real | Fmi2Type::Integer)
                && (v.causality == Causality::Input
                    || (v.causality == Causality::Parameter
                        && matches!(v.initial, fmi_slave::description::Initial::Exact)))
        })
        .collect()
}

/// A perturbation of `v` away from `x` inside its bounds (None if there is no room).
fn perturbed(v: &Variable, x: f64) -> Option<f64> {
    let inside = |y: f64| v.min.is_none_or(|m| y >= m) && v.max.is_none_or(|m| y <= m);
    let candidates: Vec<f64> = match v.ty {
        Fmi2Type::Integer => vec![x + 1.0, x - 1.0, x + 2.0, x - 2.0],
        _ => vec![x * (1.0 + 1e-3) + 1e-4, x * (1.0 - 1e-3) - 1e-4],
    };
    candidates.into_iter().find(|&y| inside(y) && y != x)
}

fn set_number(s: &Instance, v: &Variable, x: f64) -> fmi2Status {
    match v.ty {
        Fmi2Type::Integer => s.set_integer(v.vr, x as i32),
        _ => s.set_real(v.vr, x),
    }
}

fn get_number(s: &Instance, v: &Variable) -> Option<f64> {
    match v.ty {
        Fmi2Type::Integer => s.get_integer(v.vr).ok().map(f64::from),
        Fmi2Type::Boolean => s.get_boolean(v.vr).ok().map(|b| b as u8 as f64),
        _ => s.get_real(v.vr).ok(),
    }
}

/// The values of every InitialUnknown in initialisation mode, after `base` and `change` were
/// applied to a fresh instance; None if the FMU refused the point (a value, entering
/// initialisation, or reading any InitialUnknown).
fn initial_values(
    t: &Target,
    base: &[(&Variable, f64)],
    change: Option<(&Variable, f64)>,
) -> Option<Vec<Option<f64>>> {
    let s = t.instance("initial-unknowns");
    for &(v, x) in base.iter().chain(change.iter()) {
        if set_number(&s, v, x) != OK {
            return None;
        }
    }
    if s.setup(0.0) != OK || s.enter_init() != OK {
        return None;
    }
    let values: Vec<Option<f64>> = t
        .description
        .initial_unknowns
        .iter()
        .map(|u| get_number(&s, &t.description.variables[u.index - 1]))
        .collect();
    // an FMU may accept the values and refuse them only when it computes the first output
    // (RigProxy configures its rig there): a point is refused if any InitialUnknown is
    values.iter().all(Option::is_some).then_some(values)
}

/// Every InitialUnknown that moves when a known (a parameter with initial exact, or an input)
/// is perturbed must declare that known in its `dependencies` (or omit the attribute). Probed
/// at two points: the start values, and every Real known offset from its start value (so that
/// a state-dependent term that vanishes at rest, such as a strain, is seen to move). Set the
/// environment variable FMI2_PRINT_DEPENDENCIES=1 to print the observed sets.
pub fn initial_unknowns_declare_their_dependencies(t: &Target) {
    let knowns = initial_knowns(t);
    let index_of = |v: &Variable| t.vars().position(|w| std::ptr::eq(w, v)).unwrap() + 1;
    let start = |v: &Variable| match v.start {
        Start::Real(x) => x,
        Start::Integer(x) => x as f64,
        _ => 0.0,
    };
    let offset: Vec<(&Variable, f64)> = knowns
        .iter()
        .filter(|v| v.ty == Fmi2Type::Real)
        .filter_map(|v| {
            let x = start(v);
            let y = x * 1.01 + 0.01;
            (v.min.is_none_or(|m| y >= m) && v.max.is_none_or(|m| y <= m)).then_some((*v, y))
        })
        .collect();
    let mut observed: Vec<std::collections::BTreeSet<usize>> =
        vec![Default::default(); t.description.initial_unknowns.len()];
    let mut points = 0;
    for base in [Vec::new(), offset] {
        let Some(reference) = initial_values(t, &base, None) else {
            assert!(!base.is_empty(), "the start values must initialise");
            continue;
        };
        points += 1;
        for v in &knowns {
            let x = base
                .iter()
                .find(|(b, _)| std::ptr::eq(*b, *v))
                .map_or(start(v), |(_, x)| *x);
            let Some(y) = perturbed(v, x) else { continue };
            let Some(moved) = initial_values(t, &base, Some((v, y))) else {
                continue;
            };
            for (k, (a, b)) in reference.iter().zip(&moved).enumerate() {
                if a.map(f64::to_bits) != b.map(f64::to_bits) {
                    observed[k].insert(index_of(v));
                }
            }
        }
    }
    assert!(points >= 1);
    let print = std::env::var_os("FMI2_PRINT_DEPENDENCIES").is_some();
    let mut missing = Vec::new();
    for (u, seen) in t.description.initial_unknowns.iter().zip(&observed) {
        let name = t.description.variables[u.index - 1].name;
        if print {
            let list: Vec<String> = seen.iter().map(|i| i.to_string()).collect();
            println!(
                "{name} index={} dependencies=\"{}\"",
                u.index,
                list.join(" ")
            );
        }
        let Some(declared) = u.dependencies else {
            continue;
        };
        for &i in seen {
            if !declared.contains(&i) {
                missing.push(format!(
                    "{name} moves with {} (index {i}) but does not declare it",
                    t.description.variables[i - 1].name
                ));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "InitialUnknowns with undeclared dependencies:\n{}",
        missing.join("\n")
    );
}

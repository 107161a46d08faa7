//! The checks a schema cannot express (FMI 2.0 sections 2.2.7 and 2.2.8).

use crate::Policy;
use crate::{Dependency, ModelDescription, Unknown};
use model_description::{Causality, Initial, VarType, Variability};
use std::collections::HashSet;

/// Checks what the schema cannot express (module documentation) and the project's `policy`; the
/// error names the variable or index at fault.
pub fn check(md: &ModelDescription, policy: &Policy) -> Result<(), String> {
    for required in &policy.required_log_categories {
        if !md.log_categories.iter().any(|c| c == required) {
            return Err(format!("LogCategories must declare {required}"));
        }
    }
    if md.can_get_and_set_fmu_state != md.can_serialize_fmu_state {
        return Err(
            "canGetAndSetFMUstate and canSerializeFMUstate differ: the layer offers both or neither"
                .into(),
        );
    }
    let mut names = HashSet::new();
    let mut refs = HashSet::new();
    for v in &md.variables {
        if !names.insert(v.name.as_str()) {
            return Err(format!("variable name {} is not unique", v.name));
        }
        if !refs.insert((v.ty, v.vr)) {
            return Err(format!(
                "{}: value reference {} is used twice for type {}",
                v.name, v.vr, v.ty
            ));
        }
        if !v.items.is_empty() {
            let lo = v.items.iter().min().copied().unwrap_or(0);
            if (v.items.iter().max().copied().unwrap_or(0) - lo + 1) as usize != v.items.len() {
                return Err(format!(
                    "{}: the items of its enumeration must be contiguous values",
                    v.name
                ));
            }
        }
        let needs_start = matches!(v.initial, Initial::Exact | Initial::Approx)
            || v.causality == Causality::Input;
        if needs_start && v.start.is_none() {
            return Err(format!(
                "{}: initial={} (causality {}) needs a start value",
                v.name, v.initial, v.causality
            ));
        }
    }

    // Outputs: every output listed once, in order.
    let outputs: Vec<usize> = md.outputs.iter().map(|u| u.index).collect();
    let expected: Vec<usize> = indices(md, |v| v.causality == Causality::Output);
    if outputs != expected {
        return Err(format!(
            "ModelStructure/Outputs lists indices {outputs:?}, the outputs are at {expected:?}"
        ));
    }
    let states = check_states(md)?;
    // InitialUnknowns: outputs with initial calculated/approx, calculated parameters, and the
    // continuous states and their derivatives with initial calculated/approx (FMI 2.0 section
    // 2.2.8; the latter for Model Exchange, listed whenever Derivatives is declared).
    let iu: Vec<usize> = md.initial_unknowns.iter().map(|u| u.index).collect();
    let in_state_vector = |i: usize| states.iter().any(|&(s, d)| s == i || d == i);
    let expected_iu: Vec<usize> = md
        .variables
        .iter()
        .enumerate()
        .filter(|(i, v)| {
            let calculated = matches!(v.initial, Initial::Calculated | Initial::Approx);
            (v.causality == Causality::Output && calculated)
                || v.causality == Causality::CalculatedParameter
                || (in_state_vector(i + 1) && calculated)
        })
        .map(|(i, _)| i + 1)
        .collect();
    if iu != expected_iu {
        return Err(format!(
            "ModelStructure/InitialUnknowns lists indices {iu:?}, expected {expected_iu:?}"
        ));
    }
    // Dependencies point at knowns of the right kind.
    let is_input = |i: usize| md.variables[i - 1].causality == Causality::Input;
    let is_known_at_init = |i: usize| {
        let v = &md.variables[i - 1];
        v.causality == Causality::Input
            || (matches!(v.causality, Causality::Parameter | Causality::Independent)
                && matches!(v.initial, Initial::Exact | Initial::Approx))
    };
    deps_in(md, &md.outputs, "Outputs", "an input", is_input)?;
    let is_state_or_input = |i: usize| is_input(i) || states.iter().any(|&(s, _)| s == i);
    deps_in(
        md,
        &md.derivatives,
        "Derivatives",
        "an input or a continuous state",
        is_state_or_input,
    )?;
    deps_in(
        md,
        &md.initial_unknowns,
        "InitialUnknowns",
        "an input or a parameter with initial exact/approx",
        is_known_at_init,
    )?;
    Ok(())
}

/// The continuous states as (state index, derivative index), in the order of Derivatives,
/// after checking them: a derivative is a continuous Real with a `derivative` attribute naming a
/// continuous Real, each state once, every `derivative` attribute listed; Model Exchange, when
/// declared, from the Co-Simulation binary (one library serves both) and without event
/// indicators (the layer has none to offer).
fn check_states(md: &ModelDescription) -> Result<Vec<(usize, usize)>, String> {
    if let Some(me) = &md.model_exchange_identifier {
        if *me != md.model_identifier {
            return Err(format!(
                "ModelExchange/@modelIdentifier {me} differs from CoSimulation's {}: the layer serves both interfaces from one binary",
                md.model_identifier
            ));
        }
        if md.number_of_event_indicators != 0 {
            return Err(format!(
                "numberOfEventIndicators is {}: the layer's Model Exchange has no event indicators",
                md.number_of_event_indicators
            ));
        }
    }
    let continuous_real =
        |v: &crate::Variable| v.ty == VarType::Real && v.variability == Variability::Continuous;
    let mut states = Vec::new();
    for u in &md.derivatives {
        let der = md.at_index(u.index).ok_or(format!(
            "ModelStructure/Derivatives: index {} names no variable",
            u.index
        ))?;
        let Some(s) = der.derivative else {
            return Err(format!(
                "ModelStructure/Derivatives lists {} (index {}), which has no derivative attribute",
                der.name, u.index
            ));
        };
        let state = md
            .at_index(s)
            .ok_or(format!("{}: derivative {s} names no variable", der.name))?;
        if !continuous_real(der) || !continuous_real(state) {
            return Err(format!(
                "{} and its state {} must both be continuous Reals",
                der.name, state.name
            ));
        }
        if states.iter().any(|&(t, _)| t == s) {
            return Err(format!(
                "ModelStructure/Derivatives lists two derivatives of {}",
                state.name
            ));
        }
        states.push((s, u.index));
    }
    for (i, v) in md.variables.iter().enumerate() {
        if v.derivative.is_some() && !states.iter().any(|&(_, d)| d == i + 1) {
            return Err(format!(
                "{} has a derivative attribute but is not listed in ModelStructure/Derivatives",
                v.name
            ));
        }
    }
    Ok(states)
}

fn indices(md: &ModelDescription, f: impl Fn(&crate::Variable) -> bool) -> Vec<usize> {
    md.variables
        .iter()
        .enumerate()
        .filter(|(_, v)| f(v))
        .map(|(i, _)| i + 1)
        .collect()
}

fn deps_in(
    md: &ModelDescription,
    unknowns: &[Unknown],
    section: &str,
    what: &str,
    allowed: impl Fn(usize) -> bool,
) -> Result<(), String> {
    for u in unknowns {
        let Dependency::On(list) = &u.dependencies else {
            continue;
        };
        let name = &md.variables[u.index - 1].name;
        let mut seen = HashSet::new();
        for &d in list {
            if d == 0 || d > md.variables.len() {
                return Err(format!(
                    "ModelStructure/{section}: {name} depends on index {d}, outside 1..={}",
                    md.variables.len()
                ));
            }
            if !allowed(d) {
                return Err(format!(
                    "ModelStructure/{section}: {name} depends on {} (index {d}), which is not {what}",
                    md.variables[d - 1].name
                ));
            }
            if !seen.insert(d) {
                return Err(format!(
                    "ModelStructure/{section}: {name} lists dependency {d} twice"
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse;

    fn md(vars: &str, structure: &str) -> String {
        format!(
            r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="T" guid="{{t}}">
  <CoSimulation modelIdentifier="T"/>
  <LogCategories><Category name="logStatusError"/></LogCategories>
  <ModelVariables>{vars}</ModelVariables>
  <ModelStructure>{structure}</ModelStructure>
</fmiModelDescription>"#
        )
    }

    const VARS: &str = r#"
    <ScalarVariable name="k" valueReference="0" causality="parameter" variability="fixed"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="1" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="2" causality="output"><Real/></ScalarVariable>"#;

    fn run(vars: &str, structure: &str, policy: &Policy) -> Result<(), String> {
        check(&parse(&md(vars, structure))?, policy)
    }

    const ME_VARS: &str = r#"
    <ScalarVariable name="u" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="x" valueReference="1" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="der(x)" valueReference="2"><Real derivative="2"/></ScalarVariable>
    <ScalarVariable name="x0" valueReference="3" causality="parameter" variability="fixed"><Real start="1"/></ScalarVariable>"#;

    fn run_me(root: &str, me: &str, vars: &str, structure: &str) -> Result<(), String> {
        let xml = md(vars, structure)
            .replace("guid=\"{t}\"", &format!("guid=\"{{t}}\" {root}"))
            .replace("<CoSimulation", &format!("{me}<CoSimulation"));
        check(&parse(&xml)?, &Policy::default())
    }

    #[test]
    fn continuous_states_and_model_exchange_are_checked() {
        let me = r#"<ModelExchange modelIdentifier="T"/>"#;
        let good = r#"<Outputs><Unknown index="2" dependencies=""/></Outputs>
            <Derivatives><Unknown index="3" dependencies="1 2"/></Derivatives>
            <InitialUnknowns><Unknown index="2" dependencies="4"/><Unknown index="3"/></InitialUnknowns>"#;
        run_me("", me, ME_VARS, good).unwrap();
        let fails = |root: &str, me: &str, vars: &str, structure: &str, needle: &str| {
            let e = run_me(root, me, vars, structure).unwrap_err();
            assert!(e.contains(needle), "expected {needle:?} in {e:?}");
        };
        fails(
            "",
            r#"<ModelExchange modelIdentifier="Other"/>"#,
            ME_VARS,
            good,
            "one binary",
        );
        fails(
            r#"numberOfEventIndicators="1""#,
            me,
            ME_VARS,
            good,
            "event indicators",
        );
        // the derivative not in InitialUnknowns
        let s = good.replace(
            r#"<Unknown index="3"/></InitialUnknowns>"#,
            "</InitialUnknowns>",
        );
        fails("", me, ME_VARS, &s, "InitialUnknowns lists indices [2]");
        // a derivative attribute without its Derivatives entry
        let s = r#"<Outputs><Unknown index="2" dependencies=""/></Outputs>
            <InitialUnknowns><Unknown index="2"/><Unknown index="3"/></InitialUnknowns>"#;
        fails(
            "",
            me,
            ME_VARS,
            s,
            "not listed in ModelStructure/Derivatives",
        );
        // a derivative depending on a parameter
        let s = good.replace(r#"dependencies="1 2""#, r#"dependencies="4""#);
        fails("", me, ME_VARS, &s, "not an input or a continuous state");
        // Derivatives naming a variable that is no derivative
        let s = good.replace(
            r#"<Derivatives><Unknown index="3""#,
            r#"<Derivatives><Unknown index="2""#,
        );
        fails("", me, ME_VARS, &s, "has no derivative attribute");
        // a discrete state
        let vars = ME_VARS.replace(
            r#"causality="output"><Real/>"#,
            r#"causality="output" variability="discrete"><Real/>"#,
        );
        fails("", me, &vars, good, "must both be continuous Reals");
    }

    #[test]
    fn a_consistent_description_passes() {
        let s = r#"<Outputs><Unknown index="3" dependencies="2"/></Outputs>
                   <InitialUnknowns><Unknown index="3" dependencies="1 2"/></InitialUnknowns>"#;
        run(VARS, s, &Policy::default()).unwrap();
        // absent dependencies (= all) is legal too
        let s = r#"<Outputs><Unknown index="3"/></Outputs>
                   <InitialUnknowns><Unknown index="3"/></InitialUnknowns>"#;
        run(VARS, s, &Policy::default()).unwrap();
    }

    #[test]
    fn each_inconsistency_is_named() {
        let ok_iu = r#"<InitialUnknowns><Unknown index="3"/></InitialUnknowns>"#;
        let cases: &[(&str, String, &str)] = &[
            (VARS, ok_iu.into(), "ModelStructure/Outputs lists indices []"),
            (
                VARS,
                r#"<Outputs><Unknown index="3" dependencies="1"/></Outputs>"#.to_string() + ok_iu,
                "depends on k (index 1), which is not an input",
            ),
            (
                VARS,
                r#"<Outputs><Unknown index="3" dependencies="9"/></Outputs>"#.to_string() + ok_iu,
                "depends on index 9, outside 1..=3",
            ),
            (
                VARS,
                r#"<Outputs><Unknown index="3" dependencies="2 2"/></Outputs>"#.to_string() + ok_iu,
                "lists dependency 2 twice",
            ),
            (
                VARS,
                r#"<Outputs><Unknown index="3"/></Outputs><InitialUnknowns><Unknown index="3" dependencies="3"/></InitialUnknowns>"#.into(),
                "depends on y (index 3), which is not an input or a parameter",
            ),
            (
                VARS,
                r#"<Outputs><Unknown index="3"/></Outputs>"#.into(),
                "InitialUnknowns lists indices [], expected [3]",
            ),
            (
                &VARS.replace(r#"valueReference="1""#, r#"valueReference="0""#),
                String::new(),
                "u: value reference 0 is used twice for type Real",
            ),
            (
                &VARS.replace(r#"<Real start="0"/>"#, "<Real/>"),
                String::new(),
                "u: initial=exact (causality input) needs a start value",
            ),
            (&VARS.replace("name=\"u\"", "name=\"k\""), String::new(), "variable name k is not unique"),
        ];
        for (vars, structure, needle) in cases {
            let e = run(vars, structure, &Policy::default()).unwrap_err();
            assert!(e.contains(needle), "{e:?} should contain {needle:?}");
        }
    }

    #[test]
    fn an_enumeration_with_a_gap_in_its_items_is_refused() {
        let xml = |items: &str| {
            md(
                r#"<ScalarVariable name="m" valueReference="0" causality="parameter" variability="fixed"><Enumeration declaredType="Mode" start="1"/></ScalarVariable>"#,
                "",
            )
            .replace(
                "<CoSimulation",
                &format!("<TypeDefinitions><SimpleType name=\"Mode\"><Enumeration>{items}</Enumeration></SimpleType></TypeDefinitions>\n  <CoSimulation"),
            )
        };
        let contiguous = r#"<Item name="a" value="1"/><Item name="b" value="2"/>"#;
        check(&parse(&xml(contiguous)).unwrap(), &Policy::default()).unwrap();
        let gap = r#"<Item name="a" value="1"/><Item name="c" value="3"/>"#;
        let e = check(&parse(&xml(gap)).unwrap(), &Policy::default()).unwrap_err();
        assert_eq!(
            e,
            "m: the items of its enumeration must be contiguous values"
        );
    }

    #[test]
    fn the_policy_is_the_callers() {
        let s = r#"<Outputs><Unknown index="3"/></Outputs><InitialUnknowns><Unknown index="3"/></InitialUnknowns>"#;
        let strict = Policy {
            required_log_categories: vec!["logCalls".into()],
        };
        assert_eq!(
            run(VARS, s, &strict).unwrap_err(),
            "LogCategories must declare logCalls"
        );
        run(VARS, s, &Policy::default()).unwrap();
    }
}

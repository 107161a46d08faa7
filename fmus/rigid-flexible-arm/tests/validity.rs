//! The validity monitor: warnings on a fast spin and a large deflection, none in a gentle run.

mod common;
use common::*;

use fmi_conformance::{OK, WARNING};
use fmi_slave::sys::*;
use rigid_flexible_arm::description::vr;

#[test]
fn validity_warning_fires_on_fast_spin_and_large_deflection_not_in_a_gentle_run() {
    // gentle
    let s = instance("gentle");
    s.initialize();
    run_steps(&s, 0, 1000);
    assert!(!s.get_boolean(vr::boolean::VALIDITY_WARNING).unwrap());
    assert!(s.log.entries().is_empty(), "{}", s.log.dump());
    // spin past omega_soft with a moderate joint-2 torque (small deflection, high rate)
    // Near omega_soft the softened stiffness lets the deflection grow, so the deflection
    // bound is widened here to see the softening limit on its own.
    let s = instance("spin");
    assert_eq!(s.set_real(vr::real::DEFLECTION_LIMIT, 2.0), OK);
    s.initialize();
    assert_eq!(s.set_real(vr::real::U2, 0.3), OK);
    let mut warnings = 0;
    for k in 0..5000 {
        match s.do_step(k as f64 * 0.002, 0.002) {
            OK => {}
            WARNING => warnings += 1,
            other => panic!("status {other}: {}", s.log.dump()),
        }
        if warnings > 0 {
            break;
        }
    }
    assert_eq!(warnings, 1);
    assert!(s.get_boolean(vr::boolean::SOFTENING_EXCEEDED).unwrap());
    assert!(s.get_boolean(vr::boolean::VALIDITY_WARNING).unwrap());
    assert!(!s.get_boolean(vr::boolean::DEFLECTION_EXCEEDED).unwrap());
    assert!(s.get_real(vr::real::OMEGA_RATIO).unwrap() >= 1.0);
    let e = s.log.find(&["omega_soft"]).expect("a validity warning");
    assert_eq!(
        (e.category.as_str(), e.status),
        ("logValidity", fmi2Status_fmi2Warning)
    );
    // deflection beyond L2/10: start bent
    let s = instance("bent");
    assert_eq!(s.set_real(vr::real::Q1_0, 0.07), OK);
    s.initialize();
    assert!(s.get_boolean(vr::boolean::DEFLECTION_EXCEEDED).unwrap());
    assert!(
        s.log.find(&["initial state is outside"]).is_some(),
        "{}",
        s.log.dump()
    );
}

/// A free vibration whose first peaks cross the deflection bound several times, with a hold
/// time of `hold`: returns (warnings logged in logValidity, the summary logged at terminate).
fn grazing_run(hold: f64) -> (usize, String) {
    let s = instance(&format!("grazing-{hold}"));
    assert_eq!(s.set_real(vr::real::VALIDITY_HOLD_TIME, hold), OK);
    assert_eq!(s.set_real(vr::real::Q1_0, 0.05), OK); // w_tip 0.044 m, 0.88 of the bound
    assert_eq!(s.set_real(vr::real::DQ1_0, 0.8), OK); // first peaks about 1.3 x the bound
    s.initialize();
    for k in 0..1500 {
        let st = s.do_step(k as f64 * 0.002, 0.002);
        assert!(st == OK || st == WARNING, "{}", s.log.dump());
    }
    assert!(s.get_boolean(vr::boolean::DEFLECTION_EXCEEDED).unwrap());
    assert_eq!(s.terminate(), OK);
    let entries = s.log.entries();
    let warnings = entries
        .iter()
        .filter(|e| e.category == "logValidity" && e.status == fmi2Status_fmi2Warning)
        .count();
    let summary = entries
        .iter()
        .find(|e| e.text.contains("validity summary"))
        .map(|e| e.text.clone())
        .unwrap_or_default();
    (warnings, summary)
}

#[test]
fn an_oscillation_around_the_bound_is_one_episode_reported_once_and_summarised() {
    let (warnings, summary) = grazing_run(0.5);
    assert_eq!(warnings, 1, "one warning for the whole episode");
    assert!(summary.contains("in 1 episode(s)"), "{summary}");
    // the summary's figures: some time outside, a peak ratio above 1
    let number_after = |key: &str| -> f64 {
        let at = summary.find(key).unwrap() + key.len();
        summary[at..]
            .split_whitespace()
            .next()
            .unwrap()
            .trim_end_matches(',')
            .parse()
            .unwrap()
    };
    assert!(number_after("episode(s), ") > 0.0, "{summary}");
    assert!(number_after("peak ratio ") > 1.0, "{summary}");
    // without a hold time every crossing is a new episode
    let (flapping, summary0) = grazing_run(0.0);
    assert!(flapping >= 3, "{flapping} warnings with no hold time");
    assert!(
        summary0.contains(&format!("in {flapping} episode(s)")),
        "{summary0}"
    );
}

/// `validity_returns_warning`: the same spin past omega_soft returns fmi2Warning at the step
/// that leaves the domain by default, and fmi2OK with the parameter false (fmusim ends a run
/// at its first fmi2Warning); the episode's message is logged the same, in logValidity, and
/// the latched outputs say the same, either way.
#[test]
fn leaving_the_validity_domain_returns_warning_or_ok_as_the_policy_parameter_says() {
    let spin = |returns_warning: Option<bool>| {
        let s = instance("policy");
        assert_eq!(s.set_real(vr::real::DEFLECTION_LIMIT, 2.0), OK);
        if let Some(w) = returns_warning {
            assert_eq!(s.set_boolean(vr::boolean::VALIDITY_RETURNS_WARNING, w), OK);
        }
        s.initialize();
        assert_eq!(
            s.get_boolean(vr::boolean::VALIDITY_RETURNS_WARNING),
            Ok(returns_warning.unwrap_or(true))
        );
        assert_eq!(s.set_real(vr::real::U2, 0.3), OK);
        let mut statuses = Vec::new();
        for k in 0..5000 {
            let st = s.do_step(k as f64 * 0.002, 0.002);
            statuses.push(st);
            if s.get_boolean(vr::boolean::SOFTENING_EXCEEDED).unwrap() {
                break;
            }
        }
        let e = s.log.find(&["omega_soft"]).expect("the episode's message");
        assert_eq!(e.category, "logValidity");
        (statuses, e.status)
    };
    let (default, _) = spin(None);
    let (warn, logged_warn) = spin(Some(true));
    let (ok, logged_ok) = spin(Some(false));
    assert_eq!(default, warn);
    // the same steps, the last (the one that left the domain) Warning or OK
    assert_eq!(warn.len(), ok.len());
    assert_eq!(warn.last(), Some(&WARNING));
    assert!(ok.iter().all(|&st| st == OK), "{ok:?}");
    assert!(warn[..warn.len() - 1].iter().all(|&st| st == OK));
    // the message keeps the standard's level for doubtful results either way
    assert_eq!(
        (logged_warn, logged_ok),
        (fmi2Status_fmi2Warning, fmi2Status_fmi2Warning)
    );
}

//! The validity monitor by itself (docs/model.md, "Validity domain"): the ratios it reports,
//! the latched flags, and its episode statistics under a hand-made sequence of states.

mod common;
use common::*;

use flexarm::arm::ArmState;
use flexarm::arm::validity::{ValidityLimit, ValidityMonitor};

fn spinning(rate: f64) -> ArmState {
    let mut s = ArmState::at_rest();
    s.vel[0] = 0.25 * rate;
    s.vel[1] = 0.75 * rate;
    s
}

#[test]
fn the_ratios_are_the_distances_to_each_limit() {
    let m = set_a();
    let mut v = ValidityMonitor::new(&m, 0.1);
    assert_eq!(v.deflection_bound, 0.1 * 0.5);
    let soft = v.omega_soft;
    let _ = v.observe(&m, &spinning(0.5 * soft), 0.0).count();
    assert!(
        (v.omega_ratio - 0.5).abs() < 1e-12,
        "|dtheta1 + dtheta2| / omega_soft: {}",
        v.omega_ratio
    );
    let mut bent = ArmState::at_rest();
    bent.pos[2] = 0.02;
    let _ = v.observe(&m, &bent, 0.0).count();
    let w = m.tip_deflection(&bent.q());
    assert!(
        (v.deflection_ratio - w.abs() / 0.05).abs() < 1e-12,
        "{}",
        v.deflection_ratio
    );
    assert!(!v.any_exceeded());
}

#[test]
fn flags_latch_and_episodes_count_time_outside_and_the_peak() {
    let m = set_a();
    let soft = ValidityMonitor::new(&m, 0.1).omega_soft;
    // each limit alone sets any_exceeded
    let mut v = ValidityMonitor::new(&m, 0.1);
    let _ = v.observe(&m, &spinning(1.5 * soft), 0.001).count();
    assert!(v.softening_exceeded && !v.deflection_exceeded && v.any_exceeded());
    let mut v = ValidityMonitor::new(&m, 0.1);
    let mut bent = ArmState::at_rest();
    bent.pos[2] = 0.1; // |w| = 0.088 m > 0.05 m
    let _ = v.observe(&m, &bent, 0.001).count();
    assert!(v.deflection_exceeded && !v.softening_exceeded && v.any_exceeded());

    // a sequence, 1 ms apart: 3 samples outside (ratios 1.2, 1.5, 1.1), 2 inside, 1 outside
    // (within the 5 ms hold: the same episode), then 10 inside (the episode ends after 5 ms)
    let mut v = ValidityMonitor::new(&m, 0.1);
    v.hold_time = 0.005;
    let mut events = Vec::new();
    let ratios = [
        1.2, 1.5, 1.1, 0.5, 0.5, 1.3, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5,
    ];
    for r in ratios {
        events.extend(v.observe(&m, &spinning(r * soft), 0.001));
    }
    let st = v.stats[0];
    assert_eq!(st.episodes, 1, "one episode despite the dip inside");
    assert!(
        (st.time_outside - 0.004).abs() < 1e-12,
        "4 samples outside: {}",
        st.time_outside
    );
    assert!((st.peak_ratio - 1.5).abs() < 1e-9, "{}", st.peak_ratio);
    let soft_events: Vec<_> = events
        .iter()
        .filter(|e| e.limit == ValidityLimit::Softening)
        .collect();
    assert_eq!(
        soft_events.len(),
        2,
        "one start and one end: {soft_events:?}"
    );
    assert!(soft_events[0].entered && !soft_events[1].entered);
    assert!(
        v.softening_exceeded,
        "the flag stays latched after the episode ended"
    );
    // a new crossing after the hold is a second episode
    let _ = v.observe(&m, &spinning(1.2 * soft), 0.001).count();
    assert_eq!(v.stats[0].episodes, 2);
}

//! Unsupported capabilities and the debug-logging categories.

use super::*;

/// Conformance check: unsupported capabilities answer error.
pub fn unsupported_capabilities_answer_error(t: &Target) {
    let s = t.instance("caps");
    s.initialize();
    // SAFETY: s.c is live; n = 0 arrays.
    let st = unsafe {
        (s.api.get_directional_derivative)(
            s.c,
            std::ptr::null(),
            0,
            std::ptr::null(),
            0,
            std::ptr::null(),
            std::ptr::null_mut(),
        )
    };
    assert_error_logged(
        &s,
        st,
        &[
            "fmi2GetDirectionalDerivative",
            "providesDirectionalDerivative",
        ],
    );
    let s = t.instance("caps2");
    s.initialize();
    let mut status = OK;
    // SAFETY: s.c is live; the value pointer is a local.
    let st = unsafe { (s.api.get_status)(s.c, fmi2StatusKind_fmi2DoStepStatus, &mut status) };
    assert_error_logged(&s, st, &["fmi2GetStatus", "fmi2DoStepStatus"]);
    // the pending status, which this layer never starts, is named too
    let s = t.instance("caps-pending");
    s.initialize();
    let mut text: fmi2String = std::ptr::null();
    // SAFETY: s.c is live; the value pointer is a local.
    let st = unsafe { (s.api.get_string_status)(s.c, fmi2StatusKind_fmi2PendingStatus, &mut text) };
    assert_error_logged(&s, st, &["fmi2GetStringStatus", "fmi2PendingStatus"]);
    // fmi2GetBooleanStatus answers fmi2Terminated (false: nothing ended the run) and
    // refuses the other kinds
    let s = t.instance("caps-terminated");
    s.initialize();
    let mut done: fmi2Boolean = 7;
    // SAFETY: s.c is live; the value pointer is a local.
    let st = unsafe { (s.api.get_boolean_status)(s.c, fmi2StatusKind_fmi2Terminated, &mut done) };
    assert_eq!((st, done), (OK, 0), "{}", s.log.dump());
    // SAFETY: as above.
    let st = unsafe { (s.api.get_boolean_status)(s.c, fmi2StatusKind_fmi2DoStepStatus, &mut done) };
    assert_error_logged(&s, st, &["fmi2GetBooleanStatus", "fmi2DoStepStatus"]);
    // a kind asked of another type's getter is refused, named
    let s = t.instance("caps-kinds");
    s.initialize();
    let mut n: fmi2Integer = 0;
    // SAFETY: s.c is live; the value pointer is a local.
    let st =
        unsafe { (s.api.get_integer_status)(s.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut n) };
    assert_error_logged(&s, st, &["fmi2GetIntegerStatus", "fmi2LastSuccessfulTime"]);
    let s = t.instance("caps-kinds2");
    s.initialize();
    let mut time = 0.0;
    // SAFETY: s.c is live; the value pointer is a local.
    let st = unsafe { (s.api.get_real_status)(s.c, fmi2StatusKind_fmi2Terminated, &mut time) };
    assert_error_logged(&s, st, &["fmi2GetRealStatus", "fmi2Terminated"]);
    let s = t.instance("caps3");
    s.initialize();
    let mut time = f64::NAN;
    // SAFETY: s.c is live; the value pointer is a local.
    let st =
        unsafe { (s.api.get_real_status)(s.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut time) };
    assert_eq!((st, time), (OK, 0.0));
}

/// Conformance check: set debug logging.
pub fn set_debug_logging(t: &Target) {
    let s = t.instance("cats");
    s.initialize();
    let good = [c"logCalls".as_ptr()];
    // SAFETY: s.c is live; one valid category string.
    let st = unsafe { (s.api.set_debug_logging)(s.c, 1, 1, good.as_ptr()) };
    assert_eq!(st, OK);
    assert_eq!(s.do_step(0.0, t.step), OK);
    // a call that succeeds is traced as OK, at status OK, in logCalls
    assert!(
        s.log
            .find(&["fmi2DoStep("])
            .is_some_and(|e| e.category == "logCalls"
                && e.text == "fmi2DoStep(): OK"
                && e.status == OK),
        "{}",
        s.log.dump()
    );
    let bad = [c"no#such".as_ptr()];
    // SAFETY: as above.
    let st = unsafe { (s.api.set_debug_logging)(s.c, 1, 1, bad.as_ptr()) };
    assert_error_logged(&s, st, &["fmi2SetDebugLogging", "\"no##such\""]);
    for e in s.log.entries() {
        assert!(
            t.description.log_categories.contains(&e.category.as_str()),
            "undeclared category {}",
            e.category
        );
        assert_eq!(e.format, "%s", "messages go through a %s format");
    }
    // the trace is written after the call with what it returned: an illegal call is traced as
    // an Error after its error message, never as OK before it
    s.log.clear();
    let st = s.exit_init();
    assert_eq!(st, ERROR, "fmi2ExitInitializationMode in step mode");
    let entries = s.log.entries();
    let traced = entries
        .iter()
        .position(|e| e.category == "logCalls" && e.text.starts_with("fmi2ExitInitializationMode("))
        .unwrap_or_else(|| panic!("no trace:\n{}", s.log.dump()));
    assert_eq!(entries[traced].status, ERROR, "{}", s.log.dump());
    assert!(
        entries[traced].text.ends_with("): Error"),
        "{}",
        s.log.dump()
    );
    let message = entries
        .iter()
        .position(|e| e.category != "logCalls" && e.text.contains("illegal call sequence"))
        .unwrap_or_else(|| panic!("no error message:\n{}", s.log.dump()));
    assert!(
        message < traced,
        "the outcome is traced after the call:\n{}",
        s.log.dump()
    );
    assert!(
        !entries
            .iter()
            .any(|e| e.text == "fmi2ExitInitializationMode(): OK"),
        "{}",
        s.log.dump()
    );
}

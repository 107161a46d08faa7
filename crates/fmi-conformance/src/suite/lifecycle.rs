//! Identity and instantiation: version and platform, refused instantiations, NULL pointers.

use super::*;

/// Conformance check: version and platform.
pub fn version_and_platform(t: &Target) {
    let a = t.api;
    // SAFETY: both functions take no arguments and return static strings.
    let (v, p) = unsafe {
        (
            std::ffi::CStr::from_ptr((a.get_version)()),
            std::ffi::CStr::from_ptr((a.get_types_platform)()),
        )
    };
    assert_eq!(v.to_str().unwrap(), "2.0");
    assert_eq!(p.to_str().unwrap(), "default");
}

/// Conformance check: instantiate rejects bad arguments.
pub fn instantiate_rejects_bad_arguments(t: &Target) {
    let (s, log) = Instance::try_new(
        t.api,
        "guid",
        "{00000000-0000-0000-0000-000000000000}",
        false,
    );
    assert!(s.is_none());
    assert!(
        log.find(&["fmi2Instantiate", "wrong guid"]).is_some(),
        "{}",
        log.dump()
    );
    let (s, log) = Instance::try_new(t.api, "", t.description.guid, false);
    assert!(s.is_none());
    assert!(log.find(&["instanceName"]).is_some(), "{}", log.dump());

    let a = t.api;
    let sink = LogSink::new();
    let cb = callbacks(&sink);
    let guid = CString::new(t.description.guid).unwrap();
    let no_logger = fmi2CallbackFunctions { logger: None, ..cb };
    let inst = |name: *const std::ffi::c_char, ty, guid: *const std::ffi::c_char, f| {
        // SAFETY: every pointer is NULL or a valid string / callback struct that outlives the
        // call; an instance returned is freed at once.
        unsafe {
            let c = (a.instantiate)(name, ty, guid, std::ptr::null(), f, 0, 0);
            let null = c.is_null();
            (a.free_instance)(c);
            null
        }
    };
    // Model Exchange: made when the XML declares it, refused with the reason otherwise
    assert_eq!(
        inst(
            c"me".as_ptr(),
            fmi2Type_fmi2ModelExchange,
            guid.as_ptr(),
            &cb
        ),
        !t.description.model_exchange,
        "{}",
        sink.dump()
    );
    if !t.description.model_exchange {
        assert!(
            sink.find(&["fmuType", "Co-Simulation only"]).is_some(),
            "{}",
            sink.dump()
        );
    }
    assert!(inst(c"x".as_ptr(), 7, guid.as_ptr(), &cb), "fmuType 7");
    assert!(sink.find(&["fmuType 7"]).is_some(), "{}", sink.dump());
    let cs = fmi2Type_fmi2CoSimulation;
    assert!(inst(c"x".as_ptr(), cs, guid.as_ptr(), std::ptr::null()));
    assert!(inst(c"x".as_ptr(), cs, guid.as_ptr(), &no_logger));
    assert!(inst(c"x".as_ptr(), cs, std::ptr::null(), &cb));
    assert!(inst(std::ptr::null(), cs, guid.as_ptr(), &cb));
    assert!(
        !inst(c"x".as_ptr(), cs, guid.as_ptr(), &cb),
        "a valid call succeeds"
    );
}

/// Conformance check: null pointers are errors.
pub fn null_pointers_are_errors(t: &Target) {
    let a = t.api;
    // SAFETY: NULL components are part of the contract under test (refused, not dereferenced).
    unsafe {
        assert_eq!((a.do_step)(std::ptr::null_mut(), 0.0, t.step, 1), ERROR);
        assert_eq!((a.enter_initialization_mode)(std::ptr::null_mut()), ERROR);
        (a.free_instance)(std::ptr::null_mut());
    }
    let s = t.instance("null-arrays");
    s.initialize();
    // SAFETY: s.c is live; the NULL vr array with n = 3 is what is probed.
    let st = unsafe { (a.get_real)(s.c, std::ptr::null(), 3, [0.0; 3].as_mut_ptr()) };
    assert_error_logged(&s, st, &["fmi2GetReal", "vr is NULL"]);
    if let Some(input) = t.real_inputs().first() {
        let s = t.instance("null-values");
        s.initialize();
        let v = [input.vr];
        // SAFETY: s.c is live; the NULL value array is what is probed.
        let st = unsafe { (a.set_real)(s.c, v.as_ptr(), 1, std::ptr::null()) };
        assert_error_logged(&s, st, &["fmi2SetReal", "value is NULL"]);
    }
    let s = t.instance("null-zero");
    s.initialize();
    // SAFETY: n = 0: no element is read or written.
    let st = unsafe { (a.get_real)(s.c, std::ptr::null(), 0, std::ptr::null_mut()) };
    assert_eq!(st, OK, "nvr = 0 needs no arrays");
    let s = t.instance("null-state");
    s.initialize();
    // SAFETY: s.c is live; the NULL state slot is what is probed.
    let st = unsafe { (a.get_fmu_state)(s.c, std::ptr::null_mut()) };
    // an FMU without FMU state refuses the call before it looks at the arguments
    let needle = if t.has_fmu_state() {
        "NULL"
    } else {
        "canGetAndSetFMUstate"
    };
    assert_error_logged(&s, st, &["fmi2GetFMUstate", needle]);
}

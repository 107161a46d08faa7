//! The entry points' error paths, called as an importer would: a resource path without its
//! trailing separator, a wrong token, nValues not matching the variables' sizes, an output
//! set, a structural parameter set, calls in the wrong state; each answers fmi3Error (or a
//! null instance) and logs why.
// the test calls the FMU's C entry points
#![allow(unsafe_code)]

use fmi_slave::fmi3::sys::*;
use std::ffi::{CStr, CString, c_void};
use std::sync::Mutex;
use types_fmu::*;

static LOG: Mutex<Vec<String>> = Mutex::new(Vec::new());

unsafe extern "C" fn log(_: *mut c_void, _: fmi3Status, _: fmi3String, message: fmi3String) {
    // SAFETY: the FMU passes a NUL-terminated message
    let text = unsafe { CStr::from_ptr(message) }
        .to_string_lossy()
        .into_owned();
    LOG.lock().unwrap().push(text);
}

fn last_log() -> String {
    LOG.lock().unwrap().last().cloned().unwrap_or_default()
}

fn instantiate(token: &str, resources: &str) -> fmi3Instance {
    let (name, token, res) = (
        CString::new("t").unwrap(),
        CString::new(token).unwrap(),
        CString::new(resources).unwrap(),
    );
    // SAFETY: valid strings and callback; no intermediate update
    unsafe {
        fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            res.as_ptr(),
            false,
            false,
            false,
            false,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            Some(log),
            None,
        )
    }
}

#[test]
fn every_misuse_is_an_error_that_says_why() {
    let resources = concat!(env!("CARGO_MANIFEST_DIR"), "/resources");
    let token = types_fmu::model::TOKEN;
    assert!(instantiate(token, resources).is_null());
    assert!(
        last_log().contains("does not end with a separator"),
        "{}",
        last_log()
    );
    assert!(instantiate("{0}", &format!("{resources}/")).is_null());
    assert!(last_log().contains("instantiationToken"), "{}", last_log());
    let c = instantiate(token, &format!("{resources}/"));
    assert!(!c.is_null(), "{}", last_log());
    let (ok, error) = (fmi3Status_fmi3OK, fmi3Status_fmi3Error);
    // SAFETY: a live instance and buffers of the sizes passed
    unsafe {
        let mut x = [0.0f64; 4];
        let array = [model::vr::FLOAT64_ARRAY_OUTPUT];
        assert_eq!(fmi3GetFloat64(c, array.as_ptr(), 1, x.as_mut_ptr(), 3), ok);
        assert_eq!(&x[..3], &[2.0, 4.0, 6.0]);
        assert_eq!(
            fmi3GetFloat64(c, array.as_ptr(), 1, x.as_mut_ptr(), 4),
            error
        );
        assert!(last_log().contains("nValues is 4"), "{}", last_log());
        let output = [model::vr::INT8_OUTPUT];
        assert_eq!(fmi3SetInt8(c, output.as_ptr(), 1, [1i8].as_ptr(), 1), error);
        assert!(
            last_log().contains("not an input or a parameter"),
            "{}",
            last_log()
        );
        let n = [model::vr::N];
        assert_eq!(fmi3SetUInt64(c, n.as_ptr(), 1, [4u64].as_ptr(), 1), error);
        assert!(
            last_log().contains("no Configuration Mode"),
            "{}",
            last_log()
        );
        let float32 = [model::vr::FLOAT32_INPUT];
        assert_eq!(
            fmi3GetInt8(c, float32.as_ptr(), 1, [0i8].as_mut_ptr(), 1),
            error
        );
        assert!(last_log().contains("no Int8 variable"), "{}", last_log());
        let (mut a, mut b, mut d, mut t) = (false, false, false, 0.0);
        assert_eq!(
            fmi3DoStep(c, 0.0, 0.1, false, &mut a, &mut b, &mut d, &mut t),
            error
        );
        assert!(
            last_log().contains("not allowed in state Instantiated"),
            "{}",
            last_log()
        );
        assert_eq!(fmi3EnterEventMode(c), error);
        assert_eq!(
            fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            ok
        );
        assert_eq!(fmi3ExitInitializationMode(c), ok);
        assert_eq!(
            fmi3DoStep(c, 0.0, 0.1, false, &mut a, &mut b, &mut d, &mut t),
            ok
        );
        assert_eq!((a, b, d, t), (false, false, false, 0.1));
        let parameter = [model::vr::STRING_PARAMETER];
        let text = CString::new("late").unwrap();
        assert_eq!(
            fmi3SetString(c, parameter.as_ptr(), 1, [text.as_ptr()].as_ptr(), 1),
            error
        );
        assert!(last_log().contains("fixed"), "{}", last_log());
        assert_eq!(fmi3Terminate(c), ok);
        fmi3FreeInstance(c);
    }
}

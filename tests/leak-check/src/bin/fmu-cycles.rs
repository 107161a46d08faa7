//! `fmu-cycles LIB.so GUID N`: loads an FMU library with dlopen and runs N cycles of
//! instantiate / set up / initialise / 10 steps / get, serialize, deserialize and free an FMU
//! state / free instance, then unloads the library. Run under valgrind or LeakSanitizer by the
//! leak test (tests/leak-check/tests/leak_check.rs).
//!
//! `fmu-cycles LIB.so GUID N --rig PORT VR_PORT VR_TIMEOUT`: the same for RigProxy.fmu against a
//! DCP slave on 127.0.0.1:PORT (the rig emulator): rig_port (Integer VR_PORT) and
//! rig_reply_timeout (Real VR_TIMEOUT, 2 s: valgrind is slow) set before initialisation, which
//! connects (registration, configuration, the heartbeat thread); 10 steps over DCP; the FMU
//! terminate (stop, deregister, the thread joined); the FMU state refused (a rig cannot rewind).
//!
//! `fmu-cycles LIB.so TOKEN N --fmi3`: the cycles through the library's FMI 3.0 entry points:
//! instantiate, initialise, 10 steps, the FMU state got, serialised, deserialised, set and both
//! freed, an error (to Terminated), fmi3Reset, one more step, free instance.
//!
//! `fmu-cycles LIB.so GUID N --me NX`: the cycles through the FMI 2.0 Model Exchange entry
//! points (an instance with NX continuous states): instantiate as Model Exchange, initialise,
//! the event update, continuous-time mode, 10 explicit Euler steps (time, derivatives, states,
//! completed integrator step), the FMU state got, serialised, deserialised, set and freed, an
//! event, an error, fmi2Reset, free instance.

use fmi_conformance::{ERROR, Instance, LoadedFmu, OK};
use fmi_slave::sys::*;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 4
        && !(args.len() == 8 && args[4] == "--rig")
        && !(args.len() == 5 && args[4] == "--fmi3")
        && !(args.len() == 6 && args[4] == "--me")
    {
        eprintln!(
            "usage: fmu-cycles LIB.so GUID N [--rig PORT VR_PORT VR_TIMEOUT | --fmi3 | --me NX]"
        );
        std::process::exit(2);
    }
    if args.len() == 6 {
        let n: usize = args[3].parse().expect("N must be a count");
        let nx: usize = args[5].parse().expect("NX must be a count");
        me_cycles(std::path::Path::new(&args[1]), &args[2], n, nx);
        println!("fmu-cycles: {n} cycles done");
        return;
    }
    if args.len() == 5 {
        let n: usize = args[3].parse().expect("N must be a count");
        fmi3_cycles(std::path::Path::new(&args[1]), &args[2], n);
        println!("fmu-cycles: {n} cycles done");
        return;
    }
    let rig: Option<(i32, u32, u32)> = (args.len() == 8).then(|| {
        let num = |i: usize| args[i].parse::<u32>().expect("a number");
        (num(5) as i32, num(6), num(7))
    });
    let n: usize = args[3].parse().expect("N must be a count");
    let fmu = load(std::path::Path::new(&args[1]));
    let api = fmu.fmi2().unwrap_or_else(|e| exit(&e));
    for k in 0..n {
        let s = Instance::new(api, &format!("cycle-{k}"), &args[2]);
        if let Some((port, vr_port, vr_timeout)) = rig {
            assert_eq!(s.setup(0.0), OK);
            assert_eq!(s.enter_init(), OK);
            assert_eq!(s.set_integer(vr_port, port), OK);
            assert_eq!(s.set_real(vr_timeout, 2.0), OK);
            assert_eq!(s.exit_init(), OK, "{}", s.log.dump());
            for i in 0..10 {
                assert_eq!(s.do_step(i as f64 * 0.002, 0.002), OK, "{}", s.log.dump());
            }
            assert_eq!(s.terminate(), OK, "{}", s.log.dump());
            // an error path too (fmi2Error: then only freeing is allowed)
            assert!(s.get_state().is_err(), "a rig cannot rewind");
            drop(s);
            continue;
        }
        s.initialize();
        for i in 0..10 {
            assert_eq!(s.do_step(i as f64 * 0.002, 0.002), OK);
        }
        unsafe {
            let mut st: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!((s.api.get_fmu_state)(s.c, &mut st), OK);
            let mut size = 0;
            assert_eq!((s.api.serialized_fmu_state_size)(s.c, st, &mut size), OK);
            let mut buf = vec![0u8; size];
            assert_eq!(
                (s.api.serialize_fmu_state)(s.c, st, buf.as_mut_ptr() as *mut fmi2Byte, size),
                OK
            );
            let mut st2: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(
                (s.api.deserialize_fmu_state)(s.c, buf.as_ptr() as *const fmi2Byte, size, &mut st2),
                OK
            );
            assert_eq!((s.api.set_fmu_state)(s.c, st2), OK);
            assert_eq!((s.api.free_fmu_state)(s.c, &mut st), OK);
            assert_eq!((s.api.free_fmu_state)(s.c, &mut st2), OK);
        }
        // an error path too: its message allocation must not leak either
        assert_eq!(s.set_real(987_654, 1.0), ERROR);
        drop(s);
    }
    drop(fmu);
    println!("fmu-cycles: {n} cycles done");
}

fn fmi3_cycles(lib: &std::path::Path, token: &str, n: usize) {
    use fmi_conformance::fmi3;
    let fmu = load(lib);
    let api = fmu.fmi3().unwrap_or_else(|e| exit(&e));
    for k in 0..n {
        let s = fmi3::Instance::new(api, &format!("cycle-{k}"), token);
        s.initialize(0.0);
        for i in 0..10 {
            assert_eq!(s.do_step(i as f64 * 0.002, 0.002).status, fmi3::OK);
        }
        let mut st = s.get_state().expect("fmi3GetFMUState");
        let bytes = s.serialize(st).expect("fmi3SerializeFMUState");
        let mut st2 = s.deserialize(&bytes).expect("fmi3DeserializeFMUState");
        assert_eq!(s.set_state(st2), fmi3::OK);
        assert_eq!(s.free_state(&mut st), fmi3::OK);
        assert_eq!(s.free_state(&mut st2), fmi3::OK);
        // an error path (to Terminated): its message allocation must not leak either
        assert_eq!(s.set_f64(&[9_876], &[1.0]), fmi3::ERROR);
        assert_eq!(s.reset(), fmi3::OK);
        s.initialize(0.0);
        assert_eq!(s.do_step(0.0, 0.002).status, fmi3::OK);
        drop(s);
    }
    drop(fmu);
}

fn me_cycles(lib: &std::path::Path, guid: &str, n: usize, nx: usize) {
    let fmu = load(lib);
    for k in 0..n {
        let m = fmu.model_exchange_instance(&format!("me-cycle-{k}"), guid, nx);
        m.start(0.0);
        for i in 0..10 {
            m.euler_step(i as f64 * 1e-4, 1e-4);
        }
        let mut st = m.s.get_state().expect("fmi2GetFMUstate");
        let bytes = m.s.serialize(st);
        let mut st2 = std::ptr::null_mut();
        assert_eq!(m.s.deserialize(&bytes, &mut st2), OK);
        assert_eq!(m.s.set_state(st2), OK);
        assert_eq!(m.s.free_state(&mut st), OK);
        assert_eq!(m.s.free_state(&mut st2), OK);
        assert_eq!(m.enter_event_mode(), OK);
        // an error path: its message allocation must not leak either
        assert_eq!(m.s.set_real(987_654, 1.0), ERROR);
        assert_eq!(m.s.reset(), OK);
        drop(m);
    }
    drop(fmu);
}

/// The library at `path`, or the process ends with the reason.
fn load(path: &std::path::Path) -> LoadedFmu {
    // SAFETY: the caller names a library of this project (the usage line says so).
    unsafe { LoadedFmu::load(path) }.unwrap_or_else(|e| exit(&e))
}

fn exit(e: &str) -> ! {
    eprintln!("fmu-cycles: {e}");
    std::process::exit(2)
}

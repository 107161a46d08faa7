use flexarm::arm::{ArmModel, ArmState};
use flexarm::closed_loop::*;
use flexarm::control::stability::*;
use flexarm::control::*;
fn main() {
    for method in [Method::Smc, Method::Ntsmc, Method::Fntsmc, Method::Ifntsmc] {
        let mut p = ControllerParams::paper_two_mode();
        p.method = method;
        let nominal = ArmModel::new(&p.nominal).unwrap();
        let plant = nominal.clone();
        let c = Controller::new(p, nominal);
        let lin = linearised_closed_loop(&c, [0.5, 0.5], 0.002, 2.5e-4, 1e-4);
        let pb = pi_b(&c, 0.5);
        let pbmax = eigenvalues(&pb)
            .iter()
            .map(|l| l.re)
            .fold(f64::NEG_INFINITY, f64::max);
        let cfg = LoopConfig {
            h: 0.002,
            duration: 5.0,
            plant: &plant,
            initial: ArmState::at_rest(),
            max_internal_step: 2.5e-4,
            yd: [0.5, 0.5],
            disturbance: &|_| [0.0, 0.0],
        };
        let tr = simulate(&c, &cfg).unwrap();
        let m = step_metrics(&tr, [0.5, 0.5]);
        println!(
            "{:?}: rho {:.5} slowest {:.3} PiB max re {:.3} | {:?}",
            method, lin.spectral_radius, lin.slowest_rate, pbmax, m
        );
    }
}

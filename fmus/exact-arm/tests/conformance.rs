//! The layer's FMI 2.0 Co-Simulation FMI 3.0 Co-Simulation and FMI 2.0 Model Exchange conformance suites (state table for every entry point, bad input,
//! FMU state, threads, ...) run against ExactArm through its C entry points.

use fmi_conformance::suite::Target;

fn target() -> Target {
    Target::new(
        fmi_conformance::fmi2_api!(exact_arm),
        exact_arm::description::DESCRIPTION,
        0.002,
    )
}

fmi_conformance::conformance_tests!(target());

/// The FMI 3.0 Co-Simulation suite against the same binary's FMI 3.0 entry points, beside its
/// FMI 2.0 ones (the suite compares both).
mod fmi3 {
    fn target() -> fmi_conformance::fmi3::Target {
        fmi_conformance::fmi3::Target::new(
            fmi_conformance::fmi3_api!(exact_arm),
            fmi_conformance::fmi2_api!(exact_arm),
            exact_arm::description::DESCRIPTION,
            0.002,
        )
    }

    fmi_conformance::conformance3_tests!(target());
}

/// The FMI 2.0 Model Exchange suite against the same binary's Model Exchange entry points.
mod model_exchange {
    fn target() -> fmi_conformance::model_exchange::Target {
        fmi_conformance::model_exchange::Target {
            api: fmi_conformance::fmi2_api!(exact_arm),
            me: fmi_conformance::fmi2_me_api!(exact_arm),
            description: exact_arm::description::DESCRIPTION,
        }
    }

    fmi_conformance::model_exchange_tests!(target());
}

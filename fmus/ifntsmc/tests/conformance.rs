//! The layer's FMI 2.0 and FMI 3.0 conformance suites (state table for every entry point, bad input,
//! FMU state, threads, ...) run against IFNTSMC.fmu through its C entry points.

use fmi_conformance::suite::Target;

fn target() -> Target {
    Target::new(
        fmi_conformance::fmi2_api!(ifntsmc),
        ifntsmc::description::DESCRIPTION,
        0.002,
    )
}

fmi_conformance::conformance_tests!(target());

/// The FMI 3.0 Co-Simulation suite against the same binary's FMI 3.0 entry points, beside its
/// FMI 2.0 ones (the suite compares both).
mod fmi3 {
    fn target() -> fmi_conformance::fmi3::Target {
        fmi_conformance::fmi3::Target::new(
            fmi_conformance::fmi3_api!(ifntsmc),
            fmi_conformance::fmi2_api!(ifntsmc),
            ifntsmc::description::DESCRIPTION,
            0.002,
        )
    }

    fmi_conformance::conformance3_tests!(target());
}

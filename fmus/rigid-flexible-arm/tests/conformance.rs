//! The layer's FMI 2.0 conformance suite (state table for every entry point, bad input,
//! FMU state, threads, ...) run against RigidFlexibleArm through its C entry points.

use fmi_slave::conformance::suite::Target;

fn target() -> Target {
    Target::new(
        fmi_slave::fmi2_api!(rigid_flexible_arm),
        rigid_flexible_arm::description::DESCRIPTION,
        0.002,
    )
}

fmi_slave::conformance_tests!(target());

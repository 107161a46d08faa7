//! Helpers shared by this FMU's test files: its entry points linked in-process, a checked
//! instance, and the stepping loop the plant tests share.
#![allow(dead_code)]

use fmi_conformance::{Fmi2Api, Instance};
use ifntsmc::description as md;

pub fn api() -> Fmi2Api {
    fmi_conformance::fmi2_api!(ifntsmc)
}

pub fn instance(name: &str) -> Instance {
    Instance::new(api(), name, md::GUID)
}

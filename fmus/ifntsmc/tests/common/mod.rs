//! Helpers shared by this FMU's test files: its entry points linked in-process, a checked
//! instance, and the stepping loop the plant tests share.
#![allow(dead_code)]

use fmi_slave::conformance::{Fmi2Api, Slave};
use ifntsmc::description as md;

pub fn api() -> Fmi2Api {
    fmi_slave::fmi2_api!(ifntsmc)
}

pub fn slave(name: &str) -> Slave {
    Slave::new(api(), name, md::GUID)
}

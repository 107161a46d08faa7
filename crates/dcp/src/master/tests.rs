//! Unit tests of the master's error wording.

use super::*;
use crate::ids::{ErrorCode, State};

#[test]
fn errors_say_what_failed_and_what_the_slave_state_means() {
    let text = |e: LinkError| e.to_string();
    assert_eq!(
        text(LinkError::Timeout {
            request: "STC_prepare".into(),
            attempts: 3,
            waited: Duration::from_millis(150),
        }),
        "STC_prepare: no answer from the slave after 3 attempts (150 ms)"
    );
    assert_eq!(
        text(LinkError::Refused {
            request: "STC_register".into(),
            code: ErrorCode::InvalidUuid,
        }),
        format!(
            "STC_register refused by the slave: InvalidUuid (0x{:04X})",
            ErrorCode::InvalidUuid as u16
        )
    );
    assert_eq!(
        text(LinkError::SlaveState {
            expected: State::Running,
            actual: State::Alive,
        }),
        "the slave is ALIVE, expected Running: it restarted, or dropped this master"
    );
    // the error states say why; the expected state only when it was another one
    let fault = "the slave is in its error state ErrorResolved: it stopped the run on a fault it detected (its watchdog after master silence, for one; the slave's log names it)";
    assert_eq!(
        text(LinkError::SlaveState {
            expected: State::Running,
            actual: State::ErrorResolved,
        }),
        format!("{fault}; expected Running")
    );
    assert_eq!(
        text(LinkError::SlaveState {
            expected: State::ErrorResolved,
            actual: State::ErrorResolved,
        }),
        fault
    );
    assert!(
        text(LinkError::SlaveState {
            expected: State::Running,
            actual: State::ErrorHandling,
        })
        .starts_with("the slave is in its error state ErrorHandling: it stopped the run")
    );
    assert_eq!(
        text(LinkError::SlaveState {
            expected: State::Running,
            actual: State::Stopped,
        }),
        "the slave is in state Stopped, expected Running"
    );
    assert_eq!(
        text(LinkError::NotAllowed {
            request: "STC_do_step".into(),
            state: State::Configured,
            op_mode: OpMode::Nrt,
        }),
        "STC_do_step is not allowed in state Configured (Nrt) by the slave state machine (DCP 1.0 section 3.2.5); not sent"
    );
    assert_eq!(text(LinkError::Io("refused".into())), "socket: refused");
    assert_eq!(
        text(LinkError::Config("no such output".into())),
        "configuration: no such output"
    );
}

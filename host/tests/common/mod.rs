//! What the host's tests of both FMI versions check alike.

use fmu_host::{Error, Status};

/// Asserts that `e` is a refusal by the FMU (an `Error` status, not a failure of the host) with
/// a logged message holding every one of `words`.
pub fn assert_refused(e: &Error, words: &[&str]) {
    let Error::Call { status, messages, .. } = e else {
        panic!("not refused by the FMU: {e}")
    };
    assert_eq!(*status, Status::Error, "{e}");
    assert!(!messages.is_empty(), "the refusal is not logged: {e}");
    let text = messages.join("\n");
    for w in words {
        assert!(text.contains(w), "the message does not name {w:?}: {text}");
    }
}

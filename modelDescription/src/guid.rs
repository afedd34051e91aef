//! The fingerprint of a written description: the FMI 2.0 `guid`, the FMI 3.0 `instantiationToken`.

use std::fmt::Debug;

use serde::Serialize;
use uuid::Uuid;

use crate::xml;

/// Namespace of the name-based (v5) UUIDs made by
/// `fmi2::ModelDescription::computed_guid` and `fmi3::ModelDescription::computed_instantiation_token`.
///
/// The value is arbitrary but fixed: changing it changes every computed GUID.
pub const GUID_NAMESPACE: Uuid = Uuid::from_u128(0xa8c5_ccbb_d830_4c98_af90_a5db_48ca_161d);

/// The name-based UUID (v5, in [`GUID_NAMESPACE`]) of `description` as written with its
/// fingerprint cleared by `clear`, in braces and lowercase: the FMI 2.0 `guid` and the FMI 3.0
/// `instantiationToken` alike.
pub(crate) fn fingerprint<T: Clone + Serialize + Debug>(description: &T, clear: fn(&mut T)) -> String {
    let mut blank = description.clone();
    clear(&mut blank);
    // Writing cannot fail for these types; should it ever, the Debug form is an equally
    // deterministic fingerprint.
    let text = xml::write(&blank).unwrap_or_else(|_| format!("{blank:?}"));
    let id = Uuid::new_v5(&GUID_NAMESPACE, text.as_bytes());
    format!("{{{}}}", id.hyphenated())
}

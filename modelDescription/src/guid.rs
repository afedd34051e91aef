//! The fingerprint of a written description: the FMI 2.0 `guid`, the FMI 3.0 `instantiationToken`.

use std::fmt::Debug;

use serde::Serialize;
use uuid::Uuid;

use crate::{xml, ModelDescription};

/// Namespace of the name-based (v5) UUIDs made by
/// [`ModelDescription::computed_guid`].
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

impl ModelDescription {
    /// The GUID this description should carry: a name-based UUID (v5, in
    /// [`GUID_NAMESPACE`]) of the XML written with an empty `guid`, in
    /// braces and lowercase, e.g. `{3f2b…-…}`.
    ///
    /// Because it hashes the whole written description, any change of
    /// interface (a variable, a start value, a unit, a capability flag)
    /// changes it, the same description always gives the same GUID, and the
    /// current `guid` value has no influence.
    pub fn computed_guid(&self) -> String {
        fingerprint(self, |blank| blank.guid.clear())
    }

    /// Returns the description with `guid` set to [`Self::computed_guid`].
    pub fn with_computed_guid(mut self) -> Self {
        self.guid = self.computed_guid();
        self
    }
}

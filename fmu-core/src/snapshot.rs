//! FMU states: the handle a host holds (`fmi2FMUstate`, `fmi3FMUState`) and the byte format of
//! a serialized one, the same for both versions.
//!
//! A handle points to a `Snapshot`: an instance core, tagged with the model. The byte format:
//!
//! ```text
//! "FMU-STATE\0"   10 bytes, identifies the format
//! version          u32 little-endian, FORMAT_VERSION
//! guid length      u32 little-endian, then the GUID's UTF-8 bytes
//! payload length   u64 little-endian, then the payload (postcard encoding of the instance core)
//! crc32            u32 little-endian, over every byte before it
//! ```
//!
//! Format version 1 had the tag "FMI2STATE\0" and is otherwise the same: such states (written by
//! earlier builds of both versions' FMUs) are still read.
//!
//! The GUID ties a state to one interface of one model; the checksum turns truncation, extension
//! and corruption into an error instead of a silently wrong state.

use serde::{de::DeserializeOwned, Serialize};

use crate::abi::{FmuState, Status};
use crate::instance::{fnv1a, Instance};
use crate::instance_core::Core;
use crate::outcome::{Failure, Outcome};
use crate::Model;

/// A saved FMU state: the instance core, tagged with the model so that a state of another
/// model (or a freed one) is refused, and with a hash of the GUID or token of the FMU that made
/// it, so that a state of the same model's other FMU (the FMI 2.0 and FMI 3.0 libraries, loaded
/// in one process) is refused too.
#[repr(C)]
pub(crate) struct Snapshot<M: Model> {
    tag: u64,
    identity: u64,
    pub(crate) core: Core<M>,
}

impl<M: Model> Snapshot<M> {
    const TAG: u64 = !Instance::<M>::TAG;
}

/// The live state of `M` made by the FMU with `guid` behind the handle `s`.
///
/// # Safety
/// `s` is NULL or a state handed out by this FMU (the contract of [`crate::api`]).
pub(crate) unsafe fn resolve<'a, M: Model>(s: FmuState, guid: &str) -> Outcome<&'a mut Snapshot<M>> {
    let p = s as *mut Snapshot<M>;
    if p.is_null() {
        return Err(Failure::refused("FMUstate is NULL"));
    }
    if !p.is_aligned() {
        return Err(Failure::refused("FMUstate is not a state of this FMU"));
    }
    // SAFETY: the caller's contract: a state pointer handed out by this FMU.
    let snap = unsafe { &mut *p };
    if snap.tag != Snapshot::<M>::TAG {
        return Err(Failure::refused("FMUstate is not a live state of this FMU"));
    }
    if snap.identity != fnv1a(guid.as_bytes()) {
        return Err(Failure::refused(
            "FMUstate was made by another FMU of this model (another FMI version or build), not by this one",
        ));
    }
    Ok(snap)
}

/// Stores `core` in `*slot`: reuses the state there, or allocates one if it is NULL.
///
/// # Safety
/// As for [`resolve`], for `*slot`.
pub(crate) unsafe fn store<M: Model>(slot: &mut FmuState, core: Core<M>, guid: &str) -> Outcome<Status> {
    if slot.is_null() {
        *slot = Box::into_raw(Box::new(Snapshot {
            tag: Snapshot::<M>::TAG,
            identity: fnv1a(guid.as_bytes()),
            core,
        })) as FmuState;
    } else {
        // SAFETY: forwarded contract.
        unsafe { resolve::<M>(*slot, guid) }?.core = core;
    }
    Ok(Status::Ok)
}

/// Frees the state in `*slot`, if any, and sets `*slot` to NULL.
///
/// # Safety
/// As for [`resolve`], for `*slot`.
pub(crate) unsafe fn free<M: Model>(slot: &mut FmuState, guid: &str) -> Outcome<Status> {
    if slot.is_null() {
        return Ok(Status::Ok);
    }
    // SAFETY: forwarded contract.
    let snap = unsafe { resolve::<M>(*slot, guid) }?;
    snap.tag = 0;
    // SAFETY: created by Box::into_raw in `store`, and the tag was valid.
    drop(unsafe { Box::from_raw(*slot as *mut Snapshot<M>) });
    *slot = std::ptr::null_mut();
    Ok(Status::Ok)
}

/// The format tag written by this layer.
pub const MAGIC: &[u8; 10] = b"FMU-STATE\0";
/// The version of the byte format written by this layer.
pub const FORMAT_VERSION: u32 = 2;
/// The tag of format version 1, read but no longer written.
const MAGIC_V1: &[u8; 10] = b"FMI2STATE\0";

/// Serializes `core` tagged with `guid`.
pub fn encode<T: Serialize>(guid: &str, core: &T) -> Result<Vec<u8>, String> {
    let payload = postcard::to_stdvec(core).map_err(|e| format!("cannot encode the state: {e}"))?;
    let mut out = Vec::with_capacity(MAGIC.len() + 20 + guid.len() + payload.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    Ok(out)
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or_else(|| {
                format!(
                    "serialized state is truncated: {} bytes, ends inside the {what}",
                    self.bytes.len()
                )
            })?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }

    fn u32(&mut self, what: &str) -> Result<u32, String> {
        let b = self.take(4, what)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    fn u64(&mut self, what: &str) -> Result<u64, String> {
        let b = self.take(8, what)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(u64::from_le_bytes(a))
    }
}

/// Reads a state written by [`encode`] for the FMU with `guid`.
pub fn decode<T: DeserializeOwned>(guid: &str, bytes: &[u8]) -> Result<T, String> {
    let mut r = Reader { bytes, at: 0 };
    let tag = r.take(MAGIC.len(), "format tag")?;
    if tag != MAGIC && tag != MAGIC_V1 {
        return Err("the bytes are not a serialized FMU state of this layer (format tag missing)".into());
    }
    let version = r.u32("format version")?;
    // Version 1 under its own tag; the current version under the current one.
    let known = if tag == MAGIC_V1 { 1 } else { FORMAT_VERSION };
    if version != known {
        return Err(format!(
            "serialized state has format version {version}; this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let guid_len = r.u32("GUID length")? as usize;
    let their_guid = r.take(guid_len, "GUID")?;
    if their_guid != guid.as_bytes() {
        // A GUID is 38 characters; a corrupted state's field can be any length and any bytes,
        // so the message quotes at most a GUID's length of it (hosts cut messages at 2000).
        let shown = &their_guid[..their_guid.len().min(guid.len())];
        let more = if their_guid.len() > shown.len() { "..." } else { "" };
        return Err(format!(
            "serialized state belongs to the FMU with GUID {:?}{more}, not to this one ({guid})",
            String::from_utf8_lossy(shown)
        ));
    }
    let payload_len = usize::try_from(r.u64("payload length")?).map_err(|_| "payload length overflows")?;
    let payload = r.take(payload_len, "payload")?;
    let body_end = r.at;
    let crc = r.u32("checksum")?;
    if r.at != bytes.len() {
        return Err(format!(
            "serialized state has {} bytes after its end ({} bytes expected)",
            bytes.len() - r.at,
            r.at
        ));
    }
    if crc32fast::hash(&bytes[..body_end]) != crc {
        return Err("serialized state is corrupted (checksum mismatch)".into());
    }
    let (value, rest) =
        postcard::take_from_bytes(payload).map_err(|e| format!("serialized state does not decode: {e}"))?;
    if !rest.is_empty() {
        return Err("serialized state payload has trailing bytes".into());
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, serde::Serialize, serde::Deserialize)]
    struct S {
        x: f64,
        v: [f64; 3],
        b: bool,
    }

    const G: &str = "{00000000-0000-5000-8000-000000000000}";

    fn sample() -> (S, Vec<u8>) {
        let s = S {
            x: std::f64::consts::PI,
            v: [1e-300, -0.0, f64::MAX],
            b: true,
        };
        let bytes = encode(G, &s).unwrap_or_default();
        (s, bytes)
    }

    #[test]
    fn round_trip_is_bit_exact() {
        let (s, bytes) = sample();
        let back: S = decode(G, &bytes).unwrap_or_else(|e| unreachable!("{e}"));
        assert_eq!(back, s);
        assert_eq!(back.v[1].to_bits(), (-0.0f64).to_bits());
    }

    #[test]
    fn every_truncation_is_refused() {
        let (_, bytes) = sample();
        for n in 0..bytes.len() {
            assert!(decode::<S>(G, &bytes[..n]).is_err(), "truncated to {n}");
        }
    }

    #[test]
    fn extension_is_refused() {
        let (_, mut bytes) = sample();
        bytes.push(0);
        assert!(decode::<S>(G, &bytes).unwrap_err().contains("after its end"));
    }

    #[test]
    fn every_flipped_bit_is_refused() {
        let (_, bytes) = sample();
        for i in 0..bytes.len() * 8 {
            let mut b = bytes.clone();
            b[i / 8] ^= 1 << (i % 8);
            assert!(decode::<S>(G, &b).is_err(), "bit {i}");
        }
    }

    #[test]
    fn wrong_guid_and_version_are_named() {
        let (_, bytes) = sample();
        let e = decode::<S>("{other}", &bytes).unwrap_err();
        assert!(e.contains("GUID"), "{e}");
        let mut b = bytes.clone();
        b[10] = 9;
        let e = decode::<S>(G, &b).unwrap_err();
        assert!(e.contains("version 9"), "{e}");
    }

    #[test]
    fn version_1_under_its_own_tag_is_read() {
        let (s, bytes) = sample();
        let mut old = bytes[..bytes.len() - 4].to_vec();
        old[..10].copy_from_slice(MAGIC_V1);
        old[10..14].copy_from_slice(&1u32.to_le_bytes());
        let crc = crc32fast::hash(&old);
        old.extend_from_slice(&crc.to_le_bytes());
        let back: S = decode(G, &old).unwrap_or_else(|e| unreachable!("{e}"));
        assert_eq!(back, s);
        // Version 1 under the new tag, or version 2 under the old one: refused.
        let mut mixed = old.clone();
        mixed[..10].copy_from_slice(MAGIC);
        assert!(decode::<S>(G, &mixed).is_err());
    }
}

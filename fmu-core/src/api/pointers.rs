//! The C arguments as Rust references: arrays and out-parameters, bad pointers refused.
//!
//! NULL and misaligned pointers are refused with a message naming the argument.

use libc::size_t;

use crate::outcome::{Failure, Outcome};

/// Refuses `p` if it cannot be an array of `n` elements; `Ok(false)` if `n` is 0, when any
/// pointer (NULL too) stands for the empty array.
fn is_array<T>(p: *const T, n: size_t, what: &str) -> Outcome<bool> {
    if n == 0 {
        return Ok(false);
    }
    if p.is_null() {
        return Err(Failure::refused(format!("{what} is NULL but its length is {n}")));
    }
    if !p.is_aligned() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(Failure::refused(format!(
            "{what} is not a valid array of {n} elements"
        )));
    }
    Ok(true)
}

/// A slice from a C array of `n` elements; NULL is refused unless `n` is 0.
pub unsafe fn slice<'a, T>(p: *const T, n: size_t, what: &str) -> Outcome<&'a [T]> {
    if !is_array(p, n, what)? {
        return Ok(&[]);
    }
    // SAFETY: the caller passes an array of n elements (module contract), checked non-NULL.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// As [`slice`], for an array the function writes.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: size_t, what: &str) -> Outcome<&'a mut [T]> {
    if !is_array(p.cast_const(), n, what)? {
        return Ok(&mut []);
    }
    // SAFETY: as in `slice`.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A `*mut T` out-parameter, refused when NULL.
pub unsafe fn out<'a, T>(p: *mut T, what: &str) -> Outcome<&'a mut T> {
    if p.is_null() || !p.is_aligned() {
        return Err(Failure::refused(format!("{what} is NULL")));
    }
    // SAFETY: module contract.
    Ok(unsafe { &mut *p })
}

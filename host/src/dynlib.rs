//! Opening an FMU's shared library as a master does, and reading the C strings it returns: the
//! same for both FMI versions.

use std::ffi::{c_char, CStr};
use std::path::Path;

/// Opens the shared library `path`, resolving everything now as Python's ctypes (fmpy) does:
/// an unresolved dependency fails here and not in the middle of a simulation. `resident` keeps
/// it mapped after it is closed (`RTLD_NODELETE`; on Windows it is not unmapped early anyway
/// for a leak checker, which Windows hosts do not run).
pub(crate) fn open(path: &Path, resident: bool) -> Result<libloading::Library, libloading::Error> {
    #[cfg(unix)]
    {
        let mut flags = libc::RTLD_NOW | libc::RTLD_LOCAL;
        if resident {
            flags |= libc::RTLD_NODELETE;
        }
        // SAFETY: loading runs the library's initializers; an FMU is meant to be loaded this way.
        unsafe { libloading::os::unix::Library::open(Some(path), flags) }.map(libloading::Library::from)
    }
    #[cfg(windows)]
    {
        let _ = resident;
        // FMI 2.0 (section 2.1.1) and 3.0 (2.5.1.4): the DLL's own folder is searched for the
        // DLLs it depends on, as LoadLibraryEx with LOAD_WITH_ALTERED_SEARCH_PATH does for an
        // absolute path.
        let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
        // SAFETY: as above.
        unsafe {
            libloading::os::windows::Library::load_with_flags(
                absolute,
                libloading::os::windows::LOAD_WITH_ALTERED_SEARCH_PATH,
            )
        }
        .map(libloading::Library::from)
    }
}

/// A C string returned by the FMU, as text.
///
/// # Safety
/// `p` is NULL or NUL-terminated.
pub(crate) unsafe fn cstr(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: per the contract.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

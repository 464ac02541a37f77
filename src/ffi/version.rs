//! Version: constants in the header (what the host compiled against) and calls answering
//! what it runs with, so a host can compare the two. `tests/header.rs` checks the constants
//! against Cargo.toml.

use std::ffi::c_char;

pub const BXI_VERSION_MAJOR: u32 = 0;
pub const BXI_VERSION_MINOR: u32 = 1;
pub const BXI_VERSION_PATCH: u32 = 0;
/// `(major << 16) | (minor << 8) | patch`, as `bxi_version_number()` returns.
pub const BXI_VERSION_NUMBER: u32 =
    (BXI_VERSION_MAJOR << 16) | (BXI_VERSION_MINOR << 8) | BXI_VERSION_PATCH;

/// The library's version as `(major << 16) | (minor << 8) | patch`.
#[no_mangle]
pub extern "C" fn bxi_version_number() -> u32 {
    BXI_VERSION_NUMBER
}

/// The library's version as a static NUL-terminated string ("0.1.0"); must not be freed.
#[no_mangle]
pub extern "C" fn bxi_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constants_match_cargo_toml() {
        let parse = |s: &str| s.parse::<u32>().unwrap();
        assert_eq!(BXI_VERSION_MAJOR, parse(env!("CARGO_PKG_VERSION_MAJOR")));
        assert_eq!(BXI_VERSION_MINOR, parse(env!("CARGO_PKG_VERSION_MINOR")));
        assert_eq!(BXI_VERSION_PATCH, parse(env!("CARGO_PKG_VERSION_PATCH")));
        let (a, b, c) = (
            parse(env!("CARGO_PKG_VERSION_MAJOR")),
            parse(env!("CARGO_PKG_VERSION_MINOR")),
            parse(env!("CARGO_PKG_VERSION_PATCH")),
        );
        assert_eq!(bxi_version_number(), (a << 16) | (b << 8) | c);
        // SAFETY: a static NUL-terminated string.
        let v = unsafe { std::ffi::CStr::from_ptr(bxi_version()) };
        assert_eq!(v.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
    }
}

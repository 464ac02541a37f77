//! Gives the shared library an ELF SONAME on Linux, so hosts record the ABI they linked
//! against (`libboximprint.so.0.1` for 0.1.x: before 1.0 every minor release may break the
//! ABI) and several versions can be installed side by side. CMake installs the matching
//! symlinks.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        let major = env!("CARGO_PKG_VERSION_MAJOR");
        let minor = env!("CARGO_PKG_VERSION_MINOR");
        let soname = if major == "0" {
            format!("libboximprint.so.0.{minor}")
        } else {
            format!("libboximprint.so.{major}")
        };
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,{soname}");
    }
}

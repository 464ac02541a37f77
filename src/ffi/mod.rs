//! The C API: the only place with `unsafe` code, one module per C type.
//!
//! Every `extern "C"` function runs its body inside [`boundary`], which catches panics, turns
//! each failure into a `bxi_status` and stores the message as the thread's last error. Handles
//! are tokens into a registry ([`handle`]), never raw addresses of Rust objects, so a freed,
//! foreign or mistyped handle is recognised without reading the memory it points to.
//!
//! Rust items here carry their C names (`bxi_face`, `bxi_mesh_node_count`), so a grep finds
//! both sides. `include/boximprint.h` is generated from this module tree by cbindgen
//! (`tests/header.rs` checks it is current).

#![allow(unsafe_code)]
#![allow(non_camel_case_types)]
// Every exported function checks its pointers before use and documents what it requires;
// marking them `unsafe fn` would only move that contract into Rust, which never calls them.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

#[macro_use]
pub(crate) mod boundary;
pub(crate) mod handle;

pub mod batch;
pub mod error;
pub mod face;
pub mod mesh;
pub mod mesh_report;
pub mod mesh_run;
pub mod options;
pub mod quality;
pub mod status;
pub mod surface;
pub mod version;

//! The committed C header must be exactly what cbindgen makes of src/ffi/ with
//! cbindgen.toml, and its version constants must be Cargo.toml's version. Regenerate with
//! `BXI_BLESS=1 cargo test --test header` and review the diff before committing.

use std::path::Path;

fn generate() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(root.join("cbindgen.toml")).expect("cbindgen.toml");
    // Only the ffi module tree is the C API; parsing just it keeps the core's public
    // constants out of the header.
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(root.join("src/ffi/mod.rs"))
        .generate()
        .expect("cbindgen could not generate the header");
    let mut out = Vec::new();
    bindings.write(&mut out);
    String::from_utf8(out).expect("header is UTF-8")
}

#[test]
fn committed_header_is_current() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("include/boximprint.h");
    let fresh = generate();
    if std::env::var_os("BXI_BLESS").is_some() {
        std::fs::write(&path, &fresh).expect("write include/boximprint.h");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed != fresh {
        let line = committed
            .lines()
            .zip(fresh.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(committed.lines().count().min(fresh.lines().count()));
        panic!(
            "include/boximprint.h is stale (first difference at line {}); regenerate with \
             `BXI_BLESS=1 cargo test --test header` and review the diff",
            line + 1
        );
    }
}

fn header_constant(header: &str, name: &str) -> u32 {
    let line = header
        .lines()
        .find(|l| l.starts_with(&format!("#define {name} ")))
        .unwrap_or_else(|| panic!("{name} is not defined in the header"));
    let value = line.split_whitespace().nth(2).unwrap();
    value
        .parse()
        .unwrap_or_else(|_| panic!("{name} is not a plain number: {line}"))
}

#[test]
fn header_version_is_cargo_version() {
    let header =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("include/boximprint.h"))
            .expect("include/boximprint.h");
    let cargo = |s: &str| s.parse::<u32>().unwrap();
    let major = cargo(env!("CARGO_PKG_VERSION_MAJOR"));
    let minor = cargo(env!("CARGO_PKG_VERSION_MINOR"));
    let patch = cargo(env!("CARGO_PKG_VERSION_PATCH"));
    assert_eq!(header_constant(&header, "BXI_VERSION_MAJOR"), major);
    assert_eq!(header_constant(&header, "BXI_VERSION_MINOR"), minor);
    assert_eq!(header_constant(&header, "BXI_VERSION_PATCH"), patch);
    // The combined constant is an expression in Rust; the header must hold its value.
    let number = header
        .lines()
        .find(|l| l.starts_with("#define BXI_VERSION_NUMBER "))
        .expect("BXI_VERSION_NUMBER is not defined in the header");
    assert!(number.contains("BXI_VERSION_MAJOR << 16"), "{number}");
    assert_eq!(
        boximprint::ffi::version::bxi_version_number(),
        (major << 16) | (minor << 8) | patch
    );
}

/// The exported functions the header declares, in order.
fn header_functions(header: &str) -> Vec<String> {
    let mut names = Vec::new();
    for line in header.lines() {
        let line = line.trim_start();
        if line.starts_with('*') || line.starts_with("/*") || line.starts_with('#') {
            continue;
        }
        // A prototype starts "type name(": the identifier right before the first '('.
        let Some(open) = line.find('(') else { continue };
        let name = line[..open]
            .rsplit(|c: char| c.is_whitespace() || c == '*')
            .next()
            .unwrap_or("");
        if name.starts_with("bxi_") && !line.starts_with("typedef") {
            names.push(name.to_string());
        }
    }
    names
}

/// Whether `name` occurs in `text` as a whole identifier (a call, or a function pointer
/// in a table of cases).
fn mentions(text: &str, name: &str) -> bool {
    text.match_indices(name).any(|(i, _)| {
        let after = text[i + name.len()..].chars().next().unwrap_or(' ');
        !(after.is_ascii_alphanumeric() || after == '_')
    })
}

#[test]
fn every_exported_function_is_called_by_a_c_test() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let header = std::fs::read_to_string(root.join("include/boximprint.h")).unwrap();
    let functions = header_functions(&header);
    assert!(functions.len() > 40, "found only {functions:?}");
    let mut tests = String::new();
    let mut entries: Vec<_> = std::fs::read_dir(root.join("c_tests"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "c"))
        .collect();
    entries.sort();
    for p in entries {
        tests.push_str(&std::fs::read_to_string(p).unwrap());
    }
    let missing: Vec<&String> = functions.iter().filter(|f| !mentions(&tests, f)).collect();
    assert!(missing.is_empty(), "no C test calls {missing:?}");
}

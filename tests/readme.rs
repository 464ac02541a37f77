//! The README shows the C example program verbatim; ctest compiles and runs that file.

#[test]
fn readme_carries_the_c_example_verbatim() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let example = std::fs::read_to_string(root.join("c_tests/readme_example.c")).unwrap();
    assert!(
        readme.contains(&example),
        "README.md's C example differs from c_tests/readme_example.c"
    );
    let cmake = std::fs::read_to_string(root.join("c_tests/CMakeLists.txt")).unwrap();
    assert!(
        cmake.contains("readme_example"),
        "ctest does not build the README example"
    );
}

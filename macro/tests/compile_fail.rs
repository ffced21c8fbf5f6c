//! Each file in `tests/ui/` is a small model with one mistake; its `.stderr`
//! holds the expected compiler output (regenerate with `TRYBUILD=overwrite`,
//! then read the diff).

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
    // files under a `models/` directory must be named after their declaration
    t.compile_fail("tests/ui/models/*.rs");
}

//! The README's "Declaring a new linkage" example must stay a valid declaration.

#[test]
fn readme_example_parses() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md"))
        .expect("README.md");
    let block = readme
        .split("```rust")
        .skip(1)
        .map(|b| b.split("```").next().unwrap_or(""))
        .find(|b| b.contains("linkage!"))
        .expect("a rust block with linkage! in the README");
    let tokens = linkage_spec::find_linkage(block).expect("one linkage! in the example");
    let model = linkage_spec::parse_model(tokens)
        .unwrap_or_else(|e| panic!("{}", linkage_spec::format_error("README.md", &e)));
    assert_eq!(model.name, "pendulum");
    assert_eq!(model.coordinates, vec!["theta".to_string()]);
    assert_eq!(model.initial[0], -0.5);
}

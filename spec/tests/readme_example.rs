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
    // angles are from +x, so hanging is -pi/2: the example starts near it, as the
    // README says (33 degrees from hanging), not 61 degrees away
    let from_hanging = (model.initial[0] + std::f64::consts::FRAC_PI_2).to_degrees();
    assert!((from_hanging - 33.0).abs() < 0.5, "{from_hanging} degrees");
    assert!(readme.contains("33 degrees from hanging"));
}

//! Every model under the workspace's `models/` is a valid declaration whose
//! name is its file stem.

use std::path::Path;

#[test]
fn workspace_models_parse() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    let Ok(read) = std::fs::read_dir(&dir) else {
        return; // no models yet
    };
    let mut n = 0;
    for entry in read.flatten() {
        let path = entry.path();
        if path.extension().is_none_or(|x| x != "rs") {
            continue;
        }
        let stem = path.file_stem().unwrap().to_string_lossy().to_string();
        let text = std::fs::read_to_string(&path).unwrap();
        let rel = format!("models/{stem}.rs");
        let tokens = linkage_spec::find_linkage(&text).unwrap_or_else(|e| panic!("{rel}: {e}"));
        let model = linkage_spec::parse_model(tokens)
            .unwrap_or_else(|e| panic!("{}", linkage_spec::format_error(&rel, &e)));
        assert_eq!(model.name, stem, "{rel}");
        assert_eq!(model.initial.len(), model.state_names().len(), "{rel}");
        n += 1;
    }
    eprintln!("{n} models parsed");
}

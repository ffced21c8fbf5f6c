//! The `linkage!` macro: declares a planar or spatial multibody model (see `docs/linkage-dsl.md`).

use proc_macro::TokenStream;
use quote::quote;
use std::path::Path;

/// Declares a planar or spatial multibody model.
///
/// ```text
/// linkage_macro::linkage! {
///     /// Title of the model.
///     name: arm,
///     parameters { m1: 3.0 [kg], /* .. */ }
///     segments { upper_arm { mass: m1, inertia: I1, com: [cm1, 0.0] } /* .. */ }
///     joints { shoulder: revolute { parent: ground, child: upper_arm, coordinate: phi1 } /* .. */ }
/// }
/// ```
///
/// The grammar is in `docs/linkage-dsl.md`.  The macro does no algebra: it
/// parses and checks the declaration with [`linkage_spec::parse_model`],
///
/// - on an error, expands to `compile_error!`s spanned at the offending tokens
///   (unknown names, duplicates, a segment without a joint, a cycle, ...);
/// - on success, expands to
///   `include!(concat!(env!("OUT_DIR"), "/models/<name>.rs"));`
///   where `<name>` is the declared `name`.  The crate's build script parses the
///   same declaration (with [`linkage_spec::find_linkage`] and `parse_model`),
///   derives the equations of motion and writes that file, so the invoking
///   crate needs a build script (for `OUT_DIR`) that generates it.
///
/// In a file under a `models/` directory the declared `name` must equal the file stem
/// (the build script derives `models/<stem>.rs` into `OUT_DIR/models/<stem>.rs`).
#[proc_macro]
pub fn linkage(input: TokenStream) -> TokenStream {
    let file = proc_macro::Span::call_site().local_file();
    expand(input.into(), file.as_deref()).into()
}

fn expand(input: proc_macro2::TokenStream, file: Option<&Path>) -> proc_macro2::TokenStream {
    match linkage_spec::parse_model(input.clone()) {
        Ok(model) => {
            if let Some(e) = file.and_then(|f| stem_mismatch(&input, &model.name, f)) {
                return e.to_compile_error();
            }
            let file = format!("/models/{}.rs", model.name);
            quote! {
                ::core::include!(::core::concat!(::core::env!("OUT_DIR"), #file));
            }
        }
        Err(err) => err.to_compile_error(),
    }
}

/// The error, at the `name` value, when a model file under `models/` is named
/// otherwise than its declaration (or its stem is not an identifier).
fn stem_mismatch(input: &proc_macro2::TokenStream, name: &str, file: &Path) -> Option<syn::Error> {
    if file.parent()?.file_name()? != "models" {
        return None;
    }
    let stem = file.file_stem()?.to_string_lossy().to_string();
    if stem == name {
        return None;
    }
    let span = name_span(input).unwrap_or_else(proc_macro2::Span::call_site);
    let identifier = !stem.is_empty()
        && !stem.starts_with(|c: char| c.is_ascii_digit())
        && stem.chars().all(|c| c == '_' || c.is_ascii_alphanumeric());
    let msg = if identifier {
        format!(
            "this model is in `models/{stem}.rs`, so its name must be `{stem}` (the build derives each file under its stem): write `name: {stem},` or rename the file to `{name}.rs`"
        )
    } else {
        format!(
            "the file name `{stem}.rs` is not a Rust identifier, and a model's name must equal its file stem: rename the file to `{name}.rs`"
        )
    };
    Some(syn::Error::new(span, msg))
}

/// Span of the value of the top-level `name: VALUE` item.
fn name_span(input: &proc_macro2::TokenStream) -> Option<proc_macro2::Span> {
    use proc_macro2::TokenTree;
    let tokens: Vec<TokenTree> = input.clone().into_iter().collect();
    tokens.windows(3).find_map(|w| match (&w[0], &w[1], &w[2]) {
        (TokenTree::Ident(k), TokenTree::Punct(p), v) if k == "name" && p.as_char() == ':' => {
            Some(v.span())
        }
        _ => None,
    })
}

#[cfg(test)]
mod tests {
    use super::expand;

    #[test]
    fn valid_model_includes_the_generated_file() {
        let body = "name: rod,
            segments { rod { mass: 1, inertia: 0.1, com: [0.5, 0] } }
            joints { pivot: revolute { parent: ground, child: rod, coordinate: theta } }";
        let out = expand(body.parse().unwrap(), None).to_string();
        assert_eq!(
            out,
            ":: core :: include ! (:: core :: concat ! (:: core :: env ! (\"OUT_DIR\") , \"/models/rod.rs\")) ;"
        );
    }

    #[test]
    fn a_model_file_is_named_after_its_declaration() {
        let body: proc_macro2::TokenStream = "name: rod,
            segments { rod { mass: 1, inertia: 0.1, com: [0.5, 0] } }
            joints { pivot: revolute { parent: ground, child: rod, coordinate: theta } }"
            .parse()
            .unwrap();
        let at = |f: &str| expand(body.clone(), Some(std::path::Path::new(f))).to_string();
        assert!(!at("/x/models/rod.rs").contains("compile_error"));
        assert!(!at("/x/tests/ui/other.rs").contains("compile_error"));
        let wrong = at("/x/models/pendulum.rs");
        assert!(
            wrong.contains("compile_error") && wrong.contains("`models/pendulum.rs`"),
            "{wrong}"
        );
        let hyphen = at("/x/models/my-rod.rs");
        assert!(hyphen.contains("not a Rust identifier"), "{hyphen}");
    }

    #[test]
    fn errors_become_compile_errors() {
        let out = expand("name: rod,".parse().unwrap(), None).to_string();
        assert!(out.contains("compile_error"), "{out}");
        assert!(out.contains("missing `segments"), "{out}");
    }
}

//! The `linkage!` macro: declares a planar multibody model (see `docs/linkage-dsl.md`).

use proc_macro::TokenStream;
use quote::quote;

/// Declares a planar multibody model.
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
#[proc_macro]
pub fn linkage(input: TokenStream) -> TokenStream {
    expand(input.into()).into()
}

fn expand(input: proc_macro2::TokenStream) -> proc_macro2::TokenStream {
    match linkage_spec::parse_model(input) {
        Ok(model) => {
            let file = format!("/models/{}.rs", model.name);
            quote! {
                ::core::include!(::core::concat!(::core::env!("OUT_DIR"), #file));
            }
        }
        Err(err) => err.to_compile_error(),
    }
}

#[cfg(test)]
mod tests {
    use super::expand;

    #[test]
    fn valid_model_includes_the_generated_file() {
        let body = "name: rod,
            segments { rod { mass: 1, inertia: 0.1, com: [0.5, 0] } }
            joints { pivot: revolute { parent: ground, child: rod, coordinate: theta } }";
        let out = expand(body.parse().unwrap()).to_string();
        assert_eq!(
            out,
            ":: core :: include ! (:: core :: concat ! (:: core :: env ! (\"OUT_DIR\") , \"/models/rod.rs\")) ;"
        );
    }

    #[test]
    fn errors_become_compile_errors() {
        let out = expand("name: rod,".parse().unwrap()).to_string();
        assert!(out.contains("compile_error"), "{out}");
        assert!(out.contains("missing `segments"), "{out}");
    }
}

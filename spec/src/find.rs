//! Helpers for the build script: find the `linkage!` invocation in a model file
//! and render errors with file positions.

use proc_macro2::TokenStream;
use syn::spanned::Spanned;
use syn::Item;

/// Parses a model file's text and returns the tokens of its single top-level
/// `linkage! { .. }` invocation (any path ending in `linkage`, e.g.
/// `linkage_macro::linkage!`).
pub fn find_linkage(source: &str) -> Result<TokenStream, String> {
    let file = syn::parse_file(source).map_err(|e| {
        let at = e.span().start();
        format!(
            "{}:{}: cannot parse the model file as Rust: {e}",
            at.line,
            at.column + 1
        )
    })?;
    let found: Vec<&syn::ItemMacro> = file
        .items
        .iter()
        .filter_map(|item| match item {
            Item::Macro(m)
                if m.mac
                    .path
                    .segments
                    .last()
                    .is_some_and(|s| s.ident == "linkage") =>
            {
                Some(m)
            }
            _ => None,
        })
        .collect();
    match found.len() {
        0 => Err("no top-level `linkage! { .. }` invocation found; \
                  a model file holds exactly one"
            .to_string()),
        1 => Ok(found[0].mac.tokens.clone()),
        n => {
            let lines: Vec<String> = found
                .iter()
                .map(|m| m.span().start().line.to_string())
                .collect();
            Err(format!(
                "{n} top-level `linkage!` invocations found (lines {}); \
                 a model file holds exactly one",
                lines.join(", ")
            ))
        }
    }
}

/// Renders each error of `err` (from [`crate::parse_model`] on tokens that
/// [`find_linkage`] returned for the file at `path`) on its own line, as
/// `path:line:column: message` (1-based), or `path: message` for an error about
/// the whole declaration (a missing item).  Positions need `proc-macro2`'s
/// `span-locations` feature, which this crate enables.
pub fn format_error(path: &str, err: &syn::Error) -> String {
    let mut out = String::new();
    for e in err.clone() {
        let span = e.span();
        if span.source_text().is_none() {
            // the call site: an error about the whole declaration
            out.push_str(&format!("{path}: {e}\n"));
        } else {
            let start = span.start();
            out.push_str(&format!(
                "{path}:{}:{}: {e}\n",
                start.line,
                start.column + 1
            ));
        }
    }
    out
}

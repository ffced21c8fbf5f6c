//! Parser and validator of the `linkage!` model declaration language
//! (see `docs/linkage-dsl.md`).
//!
//! The same code runs in two places: the `linkage!` proc macro, which reports
//! errors at the offending tokens, and the build script, which derives the
//! equations of motion from the checked [`ir::Model`].
//!
//! - [`parse_model`]: tokens of a `linkage! { .. }` body -> checked [`ir::Model`];
//! - [`find_linkage`]: text of a model file -> the tokens of its `linkage!` body;
//! - [`format_error`]: errors as `path:line:column: message` lines, for the build script.

pub mod ir;
pub mod muscle_models;

mod expr;
mod find;
mod names;
mod parse;
pub mod spline;
mod validate;

pub use find::{find_linkage, format_error};
pub use names::{is_generated_name, is_rust_keyword};

/// Parses the body of `linkage! { ... }` and checks it.
///
/// Every error is a `syn::Error` spanned at the offending token; several
/// independent errors are combined into one (iterate it to see them all).
pub fn parse_model(tokens: proc_macro2::TokenStream) -> syn::Result<ir::Model> {
    let raw: parse::Model = syn::parse2(tokens)?;
    validate::check(&raw)
}

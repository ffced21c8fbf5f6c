//! Syntax of the `linkage!` body: tokens -> an unchecked tree that keeps the
//! identifiers and `syn::Expr`s (and so their spans) for the checks in
//! [`crate::validate`].  Only the shape is checked here; names, kinds and
//! fields are checked there.

use proc_macro2::{Delimiter, TokenStream, TokenTree};
use syn::ext::IdentExt;
use syn::parse::{Parse, ParseStream};
use syn::{braced, token, Attribute, Error, Expr, Ident, Lit, Meta, Result, Token};

/// `key: value`, the value being any expression (names, vectors and calls are
/// all expressions to `syn`).
pub struct Field {
    pub key: Ident,
    pub value: Expr,
}

/// A `key { ... }` block: the keyword (for spans) and its entries.
pub struct Block<T> {
    pub key: Ident,
    pub entries: Vec<T>,
}

pub struct Param {
    pub docs: Vec<String>,
    pub name: Ident,
    /// `None` when only a unit (or nothing) follows the name
    pub default: Option<Expr>,
    pub unit: String,
}

pub struct Input {
    pub docs: Vec<String>,
    pub name: Ident,
    pub unit: String,
}

pub struct Segment {
    pub name: Ident,
    pub fields: Vec<Field>,
    pub points: Vec<Field>,
    /// wrapping surfaces: `NAME: cylinder { .. }` or `NAME: sphere { .. }`
    pub surfaces: Vec<Field>,
}

pub struct Joint {
    pub name: Ident,
    pub kind: Ident,
    pub fields: Vec<Field>,
}

#[derive(Default)]
pub struct Model {
    /// doc comments before `name`
    pub title_docs: Vec<String>,
    pub name: Option<Field>,
    pub method: Option<Field>,
    pub gravity: Option<Field>,
    pub parameters: Option<Block<Param>>,
    pub segments: Option<Block<Segment>>,
    pub joints: Option<Block<Joint>>,
    pub inputs: Option<Block<Input>>,
    pub loads: Option<Block<Field>>,
    /// `NAME: hill { FIELD: VALUE, .. }` entries, the same shape as joints
    pub muscles: Option<Block<Joint>>,
    /// `NAME: EXPR,`: the run stops when EXPR becomes >= 0
    pub stop: Option<Block<Field>>,
    /// `NAME: EXPR,`: each time EXPR crosses zero the run reports it and goes on
    pub events: Option<Block<Field>>,
    pub initial: Option<Block<Field>>,
    pub simulate: Option<Block<Field>>,
}

pub const ITEMS: &str =
    "name, method, gravity, parameters, segments, joints, inputs, loads, muscles, initial, simulate, stop, events";

impl Parse for Model {
    fn parse(input: ParseStream) -> Result<Self> {
        let mut m = Model::default();
        while !input.is_empty() {
            let docs = parse_docs(input)?;
            let key: Ident = input
                .parse()
                .map_err(|e| Error::new(e.span(), format!("expected an item, one of: {ITEMS}")))?;
            let (key_span, key_name) = (key.span(), key.to_string());
            let dup = || {
                Error::new(
                    key_span,
                    format!("duplicate item `{key_name}`; each item may appear only once"),
                )
            };
            fn set<T>(slot: &mut Option<T>, v: T, dup: impl Fn() -> Error) -> Result<()> {
                if slot.is_some() {
                    return Err(dup());
                }
                *slot = Some(v);
                Ok(())
            }
            match key_name.as_str() {
                "name" | "method" | "gravity" => {
                    input.parse::<Token![:]>()?;
                    // a keyword (`name: type`) is read as a name, so that the check
                    // can say why it cannot name a model
                    let value: Expr = if key_name == "name" && input.peek(Ident::peek_any) {
                        let id = input.call(Ident::parse_any)?;
                        Expr::Path(syn::ExprPath {
                            attrs: Vec::new(),
                            qself: None,
                            path: syn::Path::from(id),
                        })
                    } else {
                        input.parse()?
                    };
                    end_entry(input)?;
                    let field = Field { key, value };
                    match key_name.as_str() {
                        "name" => {
                            m.title_docs = docs;
                            set(&mut m.name, field, dup)?
                        }
                        "method" => set(&mut m.method, field, dup)?,
                        _ => set(&mut m.gravity, field, dup)?,
                    }
                }
                "parameters" => set(&mut m.parameters, block(&key, input, parse_param)?, dup)?,
                "segments" => set(&mut m.segments, block(&key, input, parse_segment)?, dup)?,
                "joints" => set(&mut m.joints, block(&key, input, parse_joint)?, dup)?,
                "inputs" => set(&mut m.inputs, block(&key, input, parse_input)?, dup)?,
                "loads" => set(&mut m.loads, block(&key, input, parse_field)?, dup)?,
                "muscles" => set(&mut m.muscles, block(&key, input, parse_muscle)?, dup)?,
                "stop" => set(&mut m.stop, block(&key, input, parse_field)?, dup)?,
                "events" => set(&mut m.events, block(&key, input, parse_field)?, dup)?,
                "initial" => set(&mut m.initial, block(&key, input, parse_field)?, dup)?,
                "simulate" => set(&mut m.simulate, block(&key, input, parse_field)?, dup)?,
                other => {
                    return Err(Error::new(
                        key.span(),
                        format!("unknown item `{other}`; expected one of: {ITEMS}"),
                    ))
                }
            }
        }
        Ok(m)
    }
}

/// `KEY { entry entry ... }` followed by an optional `,`; `entry` parses one
/// entry including its separator.
fn block<T>(
    key: &Ident,
    input: ParseStream,
    entry: fn(ParseStream) -> Result<T>,
) -> Result<Block<T>> {
    if !input.peek(token::Brace) {
        return Err(input.error(format!("expected `{{` after `{key}`: `{key} {{ ... }}`")));
    }
    let content;
    braced!(content in input);
    let mut entries = Vec::new();
    while !content.is_empty() {
        entries.push(entry(&content)?);
    }
    if input.peek(Token![,]) {
        input.parse::<Token![,]>()?;
    }
    Ok(Block {
        key: key.clone(),
        entries,
    })
}

/// After a `key: value` entry: a `,`, unless the block ends here.
fn end_entry(input: ParseStream) -> Result<()> {
    if !input.is_empty() {
        input.parse::<Token![,]>()?;
    }
    Ok(())
}

/// Doc comments (`/// text` arrives as `#[doc = " text"]`); any other attribute is an error.
fn parse_docs(input: ParseStream) -> Result<Vec<String>> {
    if input.peek(Token![#]) && input.peek2(Token![!]) {
        return Err(input.error(
            "inner doc comments (`//!`) are not supported; use `///` before `name` for the title",
        ));
    }
    let attrs = input.call(Attribute::parse_outer)?;
    let mut docs = Vec::new();
    for attr in attrs {
        if let Meta::NameValue(nv) = &attr.meta {
            if nv.path.is_ident("doc") {
                if let Expr::Lit(syn::ExprLit {
                    lit: Lit::Str(s), ..
                }) = &nv.value
                {
                    docs.extend(s.value().lines().map(|l| l.trim().to_string()));
                    continue;
                }
            }
        }
        return Err(Error::new_spanned(
            attr,
            "only doc comments (`/// ...`) are allowed here",
        ));
    }
    Ok(docs)
}

/// `key: EXPR,`
fn parse_field(input: ParseStream) -> Result<Field> {
    parse_docs(input)?;
    let key: Ident = input.parse()?;
    input.parse::<Token![:]>()?;
    let value: Expr = input.parse()?;
    end_entry(input)?;
    Ok(Field { key, value })
}

/// `NAME: EXPR [UNIT],` (the unit is optional).  The tokens up to the `,` are
/// collected first, since `syn` would read `3.0 [kg]` as an index expression.
fn parse_param(input: ParseStream) -> Result<Param> {
    let docs = parse_docs(input)?;
    let name: Ident = input.parse()?;
    let colon = input.peek(Token![:]);
    if colon {
        input.parse::<Token![:]>()?;
    }
    let mut tokens = Vec::new();
    while !input.is_empty() && !input.peek(Token![,]) {
        tokens.push(input.parse::<TokenTree>()?);
    }
    end_entry(input)?;
    let unit = match tokens.last() {
        Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Bracket => {
            let unit = unit_text(g.stream());
            tokens.pop();
            unit
        }
        _ => String::new(),
    };
    if !colon && !tokens.is_empty() {
        return Err(Error::new_spanned(
            &tokens[0],
            format!("expected `:` after `{name}`: write `{name}: VALUE [UNIT],`"),
        ));
    }
    let default = if tokens.is_empty() {
        None
    } else {
        Some(syn::parse2::<Expr>(tokens.into_iter().collect())?)
    };
    Ok(Param {
        docs,
        name,
        default,
        unit,
    })
}

/// `NAME [UNIT],` (the unit is optional).
fn parse_input(input: ParseStream) -> Result<Input> {
    let docs = parse_docs(input)?;
    let name: Ident = input.parse()?;
    let unit = if input.peek(token::Bracket) {
        let content;
        syn::bracketed!(content in input);
        unit_text(content.parse()?)
    } else {
        String::new()
    };
    end_entry(input)?;
    Ok(Input { docs, name, unit })
}

/// `NAME { mass: EXPR, inertia: EXPR, com: [EXPR, EXPR], points { P: [EXPR, EXPR], ... },
/// surfaces { S: cylinder { .. }, ... } }`
fn parse_segment(input: ParseStream) -> Result<Segment> {
    parse_docs(input)?;
    let name: Ident = input.parse()?;
    if !input.peek(token::Brace) {
        return Err(input.error(format!(
            "expected `{{` after segment `{name}`: `{name} {{ mass: .., inertia: .., com: [.., ..] }}`"
        )));
    }
    let content;
    braced!(content in input);
    let mut fields = Vec::new();
    let mut blocks: [(&str, Option<Vec<Field>>); 2] = [("points", None), ("surfaces", None)];
    while !content.is_empty() {
        parse_docs(&content)?;
        if content.peek(Ident) && content.peek2(token::Brace) {
            let key: Ident = content.parse()?;
            let Some(slot) = blocks.iter_mut().find(|b| key == b.0) else {
                return Err(Error::new(
                    key.span(),
                    format!("unknown block `{key}` in segment `{name}`; the blocks are `points {{ .. }}` and `surfaces {{ .. }}`"),
                ));
            };
            if slot.1.is_some() {
                return Err(Error::new(
                    key.span(),
                    format!("duplicate `{key}` block in segment `{name}`"),
                ));
            }
            let b = block(&key, &content, parse_field)?;
            slot.1 = Some(b.entries);
        } else {
            fields.push(parse_field(&content)?);
        }
    }
    if input.peek(Token![,]) {
        input.parse::<Token![,]>()?;
    }
    let [(_, points), (_, surfaces)] = blocks;
    Ok(Segment {
        name,
        fields,
        points: points.unwrap_or_default(),
        surfaces: surfaces.unwrap_or_default(),
    })
}

/// `NAME: KIND { FIELD: VALUE, ... }`
fn parse_joint(input: ParseStream) -> Result<Joint> {
    kind_block(
        input,
        "a joint kind: revolute, prismatic or planar",
        "parent: .., child: .., ..",
    )
}

/// `NAME: hill { FIELD: VALUE, ... }`
fn parse_muscle(input: ParseStream) -> Result<Joint> {
    kind_block(input, "a muscle kind: hill", "length: .., f_max: .., ..")
}

/// `NAME: KIND { FIELD: VALUE, ... }` (joints and muscles): `expected` names the
/// kinds for the message, `fields` sketches the block.
fn kind_block(input: ParseStream, expected: &str, fields: &str) -> Result<Joint> {
    parse_docs(input)?;
    let name: Ident = input.parse()?;
    input.parse::<Token![:]>()?;
    let kind: Ident = input
        .parse()
        .map_err(|e| Error::new(e.span(), format!("expected {expected}")))?;
    if !input.peek(token::Brace) {
        return Err(input.error(format!(
            "expected `{{` after `{kind}`: `{name}: {kind} {{ {fields} }}`"
        )));
    }
    let content;
    braced!(content in input);
    let mut fields = Vec::new();
    while !content.is_empty() {
        fields.push(parse_field(&content)?);
    }
    if input.peek(Token![,]) {
        input.parse::<Token![,]>()?;
    }
    Ok(Joint { name, kind, fields })
}

/// Unit tokens as written, compactly: `kg m^2`, `N s/m`, `m/s^2`.
fn unit_text(tokens: TokenStream) -> String {
    let mut out = String::new();
    let mut word_before = false;
    for tt in tokens {
        match tt {
            TokenTree::Ident(_) | TokenTree::Literal(_) => {
                if word_before {
                    out.push(' ');
                }
                out.push_str(&tt.to_string());
                word_before = true;
            }
            TokenTree::Punct(p) => {
                out.push(p.as_char());
                word_before = false;
            }
            TokenTree::Group(g) => {
                if word_before {
                    out.push(' ');
                }
                let (open, close) = match g.delimiter() {
                    Delimiter::Parenthesis => ("(", ")"),
                    Delimiter::Bracket => ("[", "]"),
                    Delimiter::Brace => ("{", "}"),
                    Delimiter::None => ("", ""),
                };
                out.push_str(open);
                out.push_str(&unit_text(g.stream()));
                out.push_str(close);
                word_before = true;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_are_compact() {
        let t = |s: &str| unit_text(s.parse().unwrap());
        assert_eq!(t("kg m^2"), "kg m^2");
        assert_eq!(t("N s/m"), "N s/m");
        assert_eq!(t("m / s ^ 2"), "m/s^2");
        assert_eq!(t("1/s"), "1/s");
        assert_eq!(t("N m"), "N m");
    }
}

//! `documentation/index.html`: the model's own notes and its variables as a table, for either version.

use model_description::{Causality, Variability};

use crate::{Kind, ModelInfo, Variable};

/// What the page says about the interface, which differs between FMI 2.0 and FMI 3.0.
pub struct Page<'a> {
    /// E.g. `FMI 2.0 Co-Simulation`.
    pub interface: &'a str,
    /// What the fingerprint is called: `GUID`, `instantiation token`.
    pub token_name: &'a str,
    /// The fingerprint.
    pub token: &'a str,
    /// A sentence on how the table's value references are numbered.
    pub value_references: &'a str,
    /// The function at which parameters are checked.
    pub exit_initialization: &'a str,
    /// An HTML paragraph before the model's notes, or nothing.
    pub note: &'a str,
}

/// One row of the variable table.
pub struct DocRow {
    /// Name.
    pub name: String,
    /// Value reference.
    pub value_reference: u32,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// The type's name in the version's schema.
    pub type_name: &'static str,
    /// Unit, or empty.
    pub unit: String,
    /// Start value as shown; `None` for a calculated one.
    pub start: Option<String>,
    /// Legal range or items, or empty.
    pub range: String,
    /// Description.
    pub description: String,
}

/// The rows of a model's variables, numbered as in FMI 2.0 (value reference = position) and with
/// the FMI 2.0 type names.
pub fn doc_rows<M>(vars: &[Variable<M>]) -> Vec<DocRow> {
    vars.iter()
        .enumerate()
        .map(|(i, v)| {
            let (unit, start) = match &v.kind {
                Kind::Real { unit, start, .. } => (unit.map_or("", |u| u.name), start.map(|s| s.to_string())),
                Kind::Integer { start, .. } => ("", start.map(|s| s.to_string())),
                Kind::Boolean { start, .. } => ("", start.map(|s| s.to_string())),
                Kind::Enumeration { declared, start, .. } => (
                    "",
                    start.map(|s| format!("{} ({})", declared.item(s).unwrap_or("?"), s)),
                ),
            };
            let range = match (&v.kind, v.rule) {
                (_, Some(rule)) => rule.range().to_owned(),
                (Kind::Enumeration { declared, .. }, None) => declared
                    .items
                    .iter()
                    .map(|(name, value, _)| format!("{value} = {name}"))
                    .collect::<Vec<_>>()
                    .join(", "),
                _ => String::new(),
            };
            DocRow {
                name: v.name.clone(),
                value_reference: i as u32,
                causality: v.causality,
                variability: v.variability,
                type_name: v.type_name(),
                unit: unit.to_owned(),
                start,
                range,
                description: v.description.clone(),
            }
        })
        .collect()
}

/// The whole page: the model's notes, then the rows.
pub fn documentation_page(info: &ModelInfo, page: &Page, rows: &[DocRow]) -> String {
    let mut table = String::new();
    for r in rows {
        table.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&r.name),
            r.value_reference,
            causality_name(r.causality),
            variability_name(r.variability),
            r.type_name,
            escape(&r.unit),
            escape(r.start.as_deref().unwrap_or("calculated")),
            escape(&r.range),
            escape(&r.description)
        ));
    }
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{name}</title>\n\
<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.45}}\
table{{border-collapse:collapse}}td,th{{border:1px solid #bbb;padding:2px 6px;text-align:left;vertical-align:top}}\
code,pre{{background:#f4f4f4}}</style>\n</head>\n<body>\n<h1>{name}</h1>\n<p>{description}</p>\n\
<p>{interface}, model identifier <code>{id}</code>, {token_name} <code>{token}</code>, version {version}.</p>\n\
{note}{documentation}\n<h2>Variables</h2>\n<p>{value_references}</p>\n\
<p>Tunable parameters may also be set between steps; every parameter is checked against its range at \
{exit_initialization}, and a tunable one again when it is set.</p>\n\
<table>\n<tr><th>Name</th><th>Value reference</th><th>Causality</th><th>Variability</th><th>Type</th><th>Unit</th>\
<th>Start</th><th>Range</th><th>Description</th></tr>\n\
{table}</table>\n</body>\n</html>\n",
        name = escape(info.model_name),
        description = escape(info.description),
        interface = page.interface,
        id = escape(info.model_identifier),
        token_name = page.token_name,
        token = escape(page.token),
        version = escape(info.version),
        note = page.note,
        documentation = info.documentation,
        value_references = page.value_references,
        exit_initialization = page.exit_initialization,
    )
}

fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

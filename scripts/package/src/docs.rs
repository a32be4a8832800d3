//! `documentation/index.html`: the model's own template (`documentation.html` beside
//! its code in the FMU crate, found through the registry) or, for a model without
//! one, `templates/model.html`, both opening with `templates/header.html`, with the
//! parts that describe the interface generated from the variable table, so that the
//! documentation cannot drift from the binary either.
//!
//! The template holds the prose; it refers to generated parts by `{{name}}`
//! placeholders (see [`PLACEHOLDERS`]). An unknown or unclosed placeholder is an error,
//! not silently left in the page.

use std::fmt::Write as _;

use fmi_description::{ModelSpec, VariableKind, VariableSpec};

use crate::PackageError;

/// The page of a model without its own template: the generated parts alone.
pub const GENERIC_TEMPLATE: &str = include_str!("../templates/model.html");
/// The page head, style and title block both templates open with.
pub const HEADER: &str = include_str!("../templates/header.html");

/// The placeholders a template may use, and what each becomes.
pub const PLACEHOLDERS: &[(&str, &str)] = &[
    ("model_name", "modelName"),
    (
        "model_identifier",
        "modelIdentifier (the shared library's name)",
    ),
    ("description", "the model's description"),
    ("version", "the FMU's version"),
    ("guid", "the GUID of modelDescription.xml"),
    ("fmi_version", "the FMI version, 2.0"),
    (
        "interfaces",
        "the interfaces: \"Model Exchange and Co-Simulation\" or \"Co-Simulation\"",
    ),
    ("default_experiment", "the DefaultExperiment, as a sentence"),
    ("variables", "the variables table"),
    (
        "capabilities",
        "the capability flags of each interface, as lists",
    ),
    ("log_categories", "the log categories, as a list"),
    (
        "header",
        "templates/header.html (head, style, title and GUID), itself filled in",
    ),
];

/// The documentation page of `spec` from its model's template (the registry's),
/// or the generic page.
pub fn index_html(spec: &ModelSpec) -> Result<String, PackageError> {
    let template = swingknee_fmu::registry::by_identifier(spec.model_identifier)
        .and_then(|entry| entry.documentation)
        .unwrap_or(GENERIC_TEMPLATE);
    render(template, spec)
}

/// The FMI 3.0 package's page: the FMI 2.0 page with a section, first in the
/// body, on what differs (value references, the instantiation token).
pub fn index_html_fmi3(spec: &ModelSpec) -> Result<String, PackageError> {
    use fmi_description::fmi3::{BOOLEAN_OFFSET, INT32_OFFSET, STRING_OFFSET, TIME};
    let page = index_html(spec)?;
    let section = format!(
        "<body>\n<section id=\"fmi3\"><h2>This is the FMI 3.0 package</h2>\n\
<p>The model, its variables and their meaning are those of the FMI 2.0 package, described below. \
FMI 3.0 numbers value references across all types, so the references in the tables below \
(FMI 2.0's, unique per type) become: Float64 (Real) the same, Int32 (Integer) {INT32_OFFSET} + the \
number shown, Boolean {BOOLEAN_OFFSET} +, String {STRING_OFFSET} +; the independent variable \
<code>time</code> is {TIME}. instantiationToken: <code>{}</code>. Where the model has events \
(SwingKnee's full extension), an importer that allows early return gets fmi3DoStep back at the \
event, with lastSuccessfulTime its time, and with eventModeUsed it handles the event in Event Mode; \
an intermediateUpdate callback is told of the event and decides. \
Model Exchange has the same states, event indicators and events as in FMI 2.0.</p></section>\n",
        escape(&fmi_description::instantiation_token(spec))
    );
    if !page.contains("<body>") {
        return Err(PackageError::Template("the page has no <body>".into()));
    }
    Ok(page.replacen("<body>\n", &section, 1))
}

/// Fills the placeholders of `template` from `spec`.
pub fn render(template: &str, spec: &ModelSpec) -> Result<String, PackageError> {
    render_part(template, spec, false)
}

/// [`render`]; `template_is_header`: `template` is [`HEADER`] (which must not
/// include itself).
fn render_part(
    template: &str,
    spec: &ModelSpec,
    template_is_header: bool,
) -> Result<String, PackageError> {
    let mut out = String::with_capacity(template.len() + 16 * 1024);
    let mut rest = template;
    while let Some(open) = rest.find("{{") {
        out.push_str(&rest[..open]);
        let after = &rest[open + 2..];
        let close = after.find("}}").ok_or_else(|| {
            PackageError::Template(format!(
                "unclosed placeholder at '{}'",
                after.chars().take(30).collect::<String>()
            ))
        })?;
        let name = after[..close].trim();
        out.push_str(&fill(name, spec, template_is_header)?);
        rest = &after[close + 2..];
    }
    out.push_str(rest);
    Ok(out)
}

/// The text of the placeholder `name`.
fn fill(name: &str, spec: &ModelSpec, template_is_header: bool) -> Result<String, PackageError> {
    Ok(match name {
        "model_name" => escape(spec.model_name),
        "model_identifier" => escape(spec.model_identifier),
        "description" => escape(spec.description),
        "version" => escape(spec.version),
        "guid" => escape(&fmi_description::guid(spec)),
        "fmi_version" => escape(fmi_description::FMI_VERSION),
        "interfaces" => interfaces(spec).into(),
        "default_experiment" => default_experiment(spec),
        "variables" => variables_table(spec),
        "capabilities" => capabilities(spec),
        "log_categories" => log_categories(spec),
        "header" if template_is_header => {
            return Err(PackageError::Template(
                "templates/header.html cannot include {{header}}".into(),
            ))
        }
        "header" => render_part(HEADER, spec, true)?.trim_end().to_owned(),
        other => {
            let known: Vec<&str> = PLACEHOLDERS.iter().map(|(n, _)| *n).collect();
            return Err(PackageError::Template(format!(
                "unknown placeholder {{{{{other}}}}} (known: {})",
                known.join(", ")
            )));
        }
    })
}

/// `text` with the HTML metacharacters escaped (for element content and attributes).
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A Real as it is written in modelDescription.xml (shortest round trip).
fn real(value: f64) -> String {
    fmi_description::xsd::format_double(value)
}

/// The DefaultExperiment as a sentence.
fn default_experiment(spec: &ModelSpec) -> String {
    let d = &spec.default_experiment;
    let mut parts = Vec::new();
    if let Some(v) = d.start_time {
        parts.push(format!("start time {} s", real(v)));
    }
    if let Some(v) = d.stop_time {
        parts.push(format!("stop time {} s", real(v)));
    }
    if let Some(v) = d.step_size {
        parts.push(format!("communication step {} s", real(v)));
    }
    if let Some(v) = d.tolerance {
        parts.push(format!("tolerance {}", real(v)));
    }
    if parts.is_empty() {
        "none".to_owned()
    } else {
        escape(&parts.join(", "))
    }
}

/// The type column: the base type, or the enumeration's declared type.
fn type_cell(v: &VariableSpec) -> String {
    match v.kind {
        VariableKind::Enumeration { type_name, .. } => {
            format!("Enumeration <code>{}</code>", escape(type_name))
        }
        kind => kind.element_name().to_owned(),
    }
}

/// The unit column: the unit, and the display unit in parentheses.
fn unit_cell(v: &VariableSpec) -> String {
    match v.kind {
        VariableKind::Real {
            unit: Some(unit),
            display_unit,
            ..
        } => match display_unit {
            Some(d) => format!("{} ({})", escape(unit), escape(d)),
            None => escape(unit),
        },
        VariableKind::Real { unit: None, .. } => "1".to_owned(),
        _ => String::new(),
    }
}

/// The start column; for an enumeration the item's value and name.
fn start_cell(spec: &ModelSpec, v: &VariableSpec) -> String {
    match v.kind {
        VariableKind::Real { start, .. } => start.map(real).unwrap_or_default(),
        VariableKind::Integer { start, .. } => start.map(|s| s.to_string()).unwrap_or_default(),
        VariableKind::Boolean { start } => start.map(|s| s.to_string()).unwrap_or_default(),
        VariableKind::String { start } => match start {
            Some("") => "(empty)".to_owned(),
            Some(s) => format!("<code>{}</code>", escape(s)),
            None => String::new(),
        },
        VariableKind::Enumeration { type_name, start } => match start {
            Some(s) => {
                let item = spec
                    .enumeration_type(type_name)
                    .and_then(|t| t.items.iter().find(|i| i.value == s));
                match item {
                    Some(item) => format!("{s} ({})", escape(item.name)),
                    None => s.to_string(),
                }
            }
            None => String::new(),
        },
    }
}

/// The range column: min and max where the table gives them.
fn range_cell(v: &VariableSpec) -> String {
    let (min, max) = match v.kind {
        VariableKind::Real { min, max, .. } => (min.map(real), max.map(real)),
        VariableKind::Integer { min, max, .. } => {
            (min.map(|m| m.to_string()), max.map(|m| m.to_string()))
        }
        _ => (None, None),
    };
    match (min, max) {
        (Some(a), Some(b)) => format!("{a} &le; x &le; {b}"),
        (Some(a), None) => format!("&ge; {a}"),
        (None, Some(b)) => format!("&le; {b}"),
        (None, None) => String::new(),
    }
}

/// The description column; an enumeration's items are listed under it.
fn description_cell(spec: &ModelSpec, v: &VariableSpec) -> String {
    let mut cell = escape(v.description);
    if let VariableKind::Enumeration { type_name, .. } = v.kind {
        if let Some(t) = spec.enumeration_type(type_name) {
            cell.push_str("<ul class=\"items\">");
            for item in t.items {
                let _ = write!(
                    cell,
                    "<li><code>{}</code> = <code>{}</code>: {}</li>",
                    item.value,
                    escape(item.name),
                    escape(item.description)
                );
            }
            cell.push_str("</ul>");
        }
    }
    cell
}

/// The variables table, in modelDescription order.
fn variables_table(spec: &ModelSpec) -> String {
    let mut html = String::from(
        "<table class=\"variables\">\n<thead><tr><th>Name</th><th>Causality</th><th>Variability</th><th>Type</th><th>Unit (display unit)</th><th>Start</th><th>Range</th><th>Description</th></tr></thead>\n<tbody>\n",
    );
    for v in spec.variables {
        let _ = writeln!(
            html,
            "<tr id=\"var-{name}\"><td><code>{name}</code></td><td>{causality}</td><td>{variability}</td><td>{ty}</td><td>{unit}</td><td>{start}</td><td>{range}</td><td>{description}</td></tr>",
            name = escape(v.name),
            causality = v.causality.as_str(),
            variability = v.variability.as_str(),
            ty = type_cell(v),
            unit = unit_cell(v),
            start = start_cell(spec, v),
            range = range_cell(v),
            description = description_cell(spec, v),
        );
    }
    html.push_str("</tbody>\n</table>");
    html
}

/// The capability flags as a definition list.
fn capabilities(spec: &ModelSpec) -> String {
    let c = &spec.capabilities;
    let flags: [(&str, String); 10] = [
        ("needsExecutionTool", c.needs_execution_tool.to_string()),
        (
            "canHandleVariableCommunicationStepSize",
            c.can_handle_variable_communication_step_size.to_string(),
        ),
        ("canInterpolateInputs", c.can_interpolate_inputs.to_string()),
        (
            "maxOutputDerivativeOrder",
            c.max_output_derivative_order.to_string(),
        ),
        (
            "canRunAsynchronuously",
            c.can_run_asynchronuously.to_string(),
        ),
        (
            "canBeInstantiatedOnlyOncePerProcess",
            c.can_be_instantiated_only_once_per_process.to_string(),
        ),
        (
            "canNotUseMemoryManagementFunctions",
            c.can_not_use_memory_management_functions.to_string(),
        ),
        (
            "canGetAndSetFMUstate",
            c.can_get_and_set_fmu_state.to_string(),
        ),
        (
            "canSerializeFMUstate",
            c.can_serialize_fmu_state.to_string(),
        ),
        (
            "providesDirectionalDerivative",
            c.provides_directional_derivative.to_string(),
        ),
    ];
    let mut html = String::from("<p>Co-Simulation:</p>\n");
    html.push_str(&flag_list(&flags));
    if let Some(m) = &spec.model_exchange {
        let flags: [(&str, String); 9] = [
            ("needsExecutionTool", m.needs_execution_tool.to_string()),
            (
                "completedIntegratorStepNotNeeded",
                m.completed_integrator_step_not_needed.to_string(),
            ),
            (
                "canBeInstantiatedOnlyOncePerProcess",
                m.can_be_instantiated_only_once_per_process.to_string(),
            ),
            (
                "canNotUseMemoryManagementFunctions",
                m.can_not_use_memory_management_functions.to_string(),
            ),
            (
                "canGetAndSetFMUstate",
                m.can_get_and_set_fmu_state.to_string(),
            ),
            (
                "canSerializeFMUstate",
                m.can_serialize_fmu_state.to_string(),
            ),
            (
                "providesDirectionalDerivative",
                m.provides_directional_derivative.to_string(),
            ),
            (
                "numberOfEventIndicators",
                spec.event_indicators.len().to_string(),
            ),
            ("continuous states", spec.states.len().to_string()),
        ];
        html.push_str("\n<p>Model Exchange:</p>\n");
        html.push_str(&flag_list(&flags));
    }
    html
}

/// `name = value` pairs as a list.
fn flag_list(flags: &[(&str, String)]) -> String {
    let mut html = String::from("<ul class=\"flags\">\n");
    for (name, value) in flags {
        let _ = writeln!(html, "<li><code>{name}</code> = <code>{value}</code></li>");
    }
    html.push_str("</ul>");
    html
}

/// The interfaces the FMU implements, in words.
fn interfaces(spec: &ModelSpec) -> &'static str {
    if spec.model_exchange.is_some() {
        "Model Exchange and Co-Simulation"
    } else {
        "Co-Simulation"
    }
}

/// The log categories as a list.
fn log_categories(spec: &ModelSpec) -> String {
    let mut html = String::from("<ul>\n");
    for (name, description) in spec.log_categories {
        let _ = writeln!(
            html,
            "<li><code>{}</code>: {}</li>",
            escape(name),
            escape(description)
        );
    }
    html.push_str("</ul>");
    html
}

#[cfg(test)]
mod tests {
    use super::*;
    use swingknee_fmu::swingknee::variables::MODEL;

    #[test]
    fn every_placeholder_fills_and_unknown_ones_are_errors() {
        for (name, _) in PLACEHOLDERS {
            let out = render(&format!("a {{{{{name}}}}} b"), &MODEL).unwrap();
            assert!(!out.contains("{{"), "{name}: {out}");
        }
        let err = render("x {{nope}} y", &MODEL).unwrap_err().to_string();
        assert!(err.contains("unknown placeholder {{nope}}"), "{err}");
        let err = render("x {{guid y", &MODEL).unwrap_err().to_string();
        assert!(err.contains("unclosed"), "{err}");
    }

    #[test]
    fn both_models_pages_open_with_the_shared_header() {
        use swingknee_fmu::gaitsource::variables::MODEL as GAIT;
        for spec in [&MODEL, &GAIT] {
            let html = index_html(spec).unwrap();
            assert!(html.starts_with("<!DOCTYPE html>"), "{}", spec.model_name);
            assert!(!html.contains("{{"), "{}", spec.model_name);
            let title = format!(
                "<title>{}: FMI 2.0 Model Exchange and Co-Simulation FMU</title>",
                spec.model_name
            );
            assert!(html.contains(&title), "{}", spec.model_name);
            assert!(
                html.contains(&fmi_description::guid(spec)),
                "{}",
                spec.model_name
            );
        }
        assert!(index_html(&GAIT)
            .unwrap()
            .contains("<tr id=\"var-frequency_scale\""));
        let err = render_part("{{header}}", &MODEL, true)
            .unwrap_err()
            .to_string();
        assert!(err.contains("cannot include"), "{err}");
    }

    #[test]
    fn a_model_without_its_own_page_gets_the_generated_one() {
        let mut spec = MODEL;
        spec.model_identifier = "NotRegistered";
        let html = index_html(&spec).unwrap();
        assert!(html.starts_with("<!DOCTYPE html>"));
        assert!(html.contains(&escape(MODEL.description)));
        assert!(html.contains("<tr id=\"var-c_o\""));
        assert!(!html.contains("{{"));
    }

    #[test]
    fn selectors_show_their_range_and_meaning() {
        let html = index_html(&MODEL).unwrap();
        let row = html
            .lines()
            .find(|l| l.starts_with("<tr id=\"var-thigh_source\""))
            .expect("a thigh_source row");
        assert!(row.contains("<td>1 &le; x &le; 3</td>"), "{row}");
        assert!(row.contains("2 = built-in Winter data"), "{row}");
        let row = html
            .lines()
            .find(|l| l.starts_with("<tr id=\"var-c_o\""))
            .expect("a c_o row");
        assert!(row.contains("<td>169.845</td>"), "{row}");
        assert!(row.contains("N.s/m"), "{row}");
    }

    #[test]
    fn the_page_is_self_contained() {
        let html = index_html(&MODEL).unwrap();
        for external in ["<link", "<script", "src=\"http", "href=\"http", "@import"] {
            assert!(!html.contains(external), "external resource: {external}");
        }
        assert!(html.starts_with("<!DOCTYPE html>"));
        assert_eq!(escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    }
}

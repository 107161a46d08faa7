//! documentation/index.html of an FMU, made from its model description (so it cannot drift).

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

pub fn index_html(xml: &str) -> Result<String, String> {
    let md = model_description::parse_any(xml).map_err(|e| e.message)?;
    let mut html = format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{0}</title></head><body>\n<h1>{0}</h1>\n<p>{1}</p>\n<p>guid {2}, FMI {3} Co-Simulation.</p>\n",
        escape(&md.model_name),
        escape(&md.description),
        escape(&md.guid),
        escape(&md.fmi_version)
    );
    html.push_str("<table border=\"1\"><tr><th>name</th><th>causality</th><th>variability</th><th>type</th><th>start</th><th>unit</th><th>description</th></tr>\n");
    for v in &md.variables {
        let cell = |s: Option<&str>| escape(s.unwrap_or(""));
        html.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&v.name),
            escape(v.causality.name()),
            escape(v.variability.name()),
            escape(&v.element),
            cell(v.start.as_deref()),
            cell(v.unit.as_deref()),
            escape(&v.description),
        ));
    }
    html.push_str("</table>\n</body></html>\n");
    Ok(html)
}

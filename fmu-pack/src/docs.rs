//! documentation/index.html of an FMU, made from its model description (so it cannot drift).

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

pub fn index_html(xml: &str) -> Result<String, String> {
    let doc = roxmltree::Document::parse(xml).map_err(|e| format!("XML parse error: {e}"))?;
    let root = doc.root_element();
    let name = root.attribute("modelName").unwrap_or("FMU");
    let mut html = format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{0}</title></head><body>\n<h1>{0}</h1>\n<p>{1}</p>\n<p>guid {2}, FMI {3} Co-Simulation.</p>\n",
        escape(name),
        escape(root.attribute("description").unwrap_or("")),
        escape(root.attribute("guid").unwrap_or("")),
        escape(root.attribute("fmiVersion").unwrap_or(""))
    );
    html.push_str("<table border=\"1\"><tr><th>name</th><th>causality</th><th>variability</th><th>type</th><th>start</th><th>unit</th><th>description</th></tr>\n");
    let vars = root
        .children()
        .find(|n| n.has_tag_name("ModelVariables"))
        .ok_or("no ModelVariables")?;
    for sv in vars.children().filter(|n| n.has_tag_name("ScalarVariable")) {
        let ty = sv.children().find(|n| n.is_element());
        let cell = |s: Option<&str>| escape(s.unwrap_or(""));
        html.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            cell(sv.attribute("name")),
            cell(sv.attribute("causality").or(Some("local"))),
            cell(sv.attribute("variability").or(Some("continuous"))),
            cell(ty.map(|t| t.tag_name().name())),
            cell(ty.and_then(|t| t.attribute("start"))),
            cell(ty.and_then(|t| t.attribute("unit"))),
            cell(sv.attribute("description")),
        ));
    }
    html.push_str("</table>\n</body></html>\n");
    Ok(html)
}

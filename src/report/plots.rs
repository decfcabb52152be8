//! The plots of a report: every file of `plots/`, a figure per name (the PNG and the SVG of
//! one plot share it), with a one-line caption read from the name. A PNG is embedded as a
//! base64 data URI, so that the page needs no other file; a plot drawn only as SVG is
//! inlined. The files themselves are linked beside.

use super::html::{escape, href};
use crate::sink::{OutputDir, SinkError};
use crate::study::Study;
use base64::Engine as _;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// One plot: its name (the file name without the extension) and its files.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Figure {
    /// The file name without `.png` or `.svg`.
    pub stem: String,
    /// `plots/<stem>.png`, when drawn.
    pub png: Option<PathBuf>,
    /// `plots/<stem>.svg`, when drawn.
    pub svg: Option<PathBuf>,
}

/// The plots in `plots/`, by name.
pub fn figures(dir: &OutputDir) -> Vec<Figure> {
    let mut found: BTreeMap<String, Figure> = BTreeMap::new();
    let Ok(entries) = std::fs::read_dir(dir.plots()) else { return Vec::new() };
    for entry in entries.flatten() {
        let path = entry.path();
        if !entry.file_type().is_ok_and(|t| t.is_file()) {
            continue;
        }
        let name = entry.file_name().to_string_lossy().into_owned();
        let (stem, png) = match (name.strip_suffix(".png"), name.strip_suffix(".svg")) {
            (Some(stem), _) => (stem.to_string(), true),
            (_, Some(stem)) => (stem.to_string(), false),
            _ => continue,
        };
        let figure = found.entry(stem.clone()).or_insert_with(|| Figure { stem, ..Figure::default() });
        if png {
            figure.png = Some(path);
        } else {
            figure.svg = Some(path);
        }
    }
    found.into_values().collect()
}

/// What a kind of plot shows, by the first word of its file name.
fn what(kind: &str, study: &Study) -> Option<&'static str> {
    Some(match kind {
        "frf_body_acc" => "Body acceleration per unit road amplitude against frequency",
        "frf_tyre_load" => "Dynamic tyre load per unit road amplitude, N/(pH), against frequency",
        "frf" => "Frequency response",
        "heatmap" => "Heatmap",
        "nodes" => "Nodes of bounce and pitch",
        "pareto" if study.optimize.is_some() => "The trade-off curve, each point an optimum",
        "pareto" => "Comfort against road holding, with the non-dominated front",
        "optimum" => "The optima: design, objective and constrained columns against the swept axis",
        "free_oscillation" => "Free oscillation from rest with the body lifted at the front axle",
        "layouts" => "The best comfort and road holding each suspension layout reaches",
        "modes" => "Mode shapes",
        "sensitivity" => "Sobol' indices S1 and ST with their 95 % bootstrap half-widths",
        "scatter" => "Scatter matrix of the sampled inputs against the outputs",
        "lines" => "Outputs against the swept axis",
        "line" => "Line plot",
        "history" => "Time history",
        _ => return None,
    })
}

/// The one-line caption of a plot, from its file name: what its kind shows, then what the
/// rest of the name says (the column and axes of a heatmap, `axis = value` for the values of
/// the other axes, a point's number).
pub fn caption(study: &Study, stem: &str) -> String {
    let words = words(stem);
    let Some(kind) = words.first() else { return stem.to_string() };
    let Some(what) = what(kind.as_str(), study) else { return format!("Plot {stem}") };
    if let (true, Some(text)) = (kind == "line", line_caption(&words)) {
        return text;
    }
    let schema = study.table();
    let is_input = |w: &str| study.model.input_index(w).is_some();
    let is_output = |w: &str| schema.fields.iter().any(|f| f.name == w) && !is_input(w);
    let (mut named, mut at, mut rest) = (Vec::new(), Vec::new(), Vec::new());
    let mut i = 1;
    while i < words.len() {
        let w = &words[i];
        match words.get(i + 1) {
            // an input followed by something that is not a column: its value
            Some(v) if is_input(w) && !is_input(v) && !is_output(v) => {
                at.push(format!("{w} = {v}"));
                i += 2;
                continue;
            }
            _ if is_input(w) || is_output(w) => named.push(w.clone()),
            _ => rest.push(w.clone()),
        }
        i += 1;
    }
    let mut text = what.to_string();
    if kind == "heatmap" && !named.is_empty() {
        let column = named.remove(0);
        text = format!("Heatmap of {column}");
        if !named.is_empty() {
            text.push_str(&format!(" over {}", named.join(" and ")));
        }
    } else if !named.is_empty() {
        text.push_str(&format!(": {}", named.join(", ")));
    }
    match (kind.as_str(), rest.as_slice()) {
        ("free_oscillation" | "history", [n]) if n.parse::<u64>().is_ok() => text.push_str(&format!(", point {n}")),
        (_, []) => {}
        _ => text.push_str(&format!(" ({})", rest.join(", "))),
    }
    if !at.is_empty() {
        text.push_str(&format!(", at {}", at.join(", ")));
    }
    text
}

/// The caption of a line plot, from `line-<column>-<x>[-by-<by>][-panels-<panels>]`: `dlc
/// against u, a curve per c, a panel per k`.
fn line_caption(words: &[String]) -> Option<String> {
    let [_, column, x, rest @ ..] = words else { return None };
    let mut text = format!("{column} against {x}");
    for pair in rest.chunks(2) {
        match pair {
            [key, axis] if key == "by" => text.push_str(&format!(", a curve per {axis}")),
            [key, axis] if key == "panels" => text.push_str(&format!(", a panel per {axis}")),
            _ => return None,
        }
    }
    Some(text)
}

/// The words of a file name: split at `-`, a `-` doubled giving its next word a minus sign
/// (`u--1` is `u`, `-1`).
fn words(stem: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut minus = false;
    for w in stem.split('-') {
        if w.is_empty() {
            minus = true;
            continue;
        }
        out.push(if minus { format!("-{w}") } else { w.to_string() });
        minus = false;
    }
    out
}

/// A figure's HTML: the image (the PNG embedded, else the SVG inlined), its caption and the
/// links to its files.
pub fn render(study: &Study, figure: &Figure) -> Result<String, SinkError> {
    let caption = caption(study, &figure.stem);
    let image = match (&figure.png, &figure.svg) {
        (Some(png), _) => {
            let bytes = std::fs::read(png).map_err(SinkError::io("cannot read", png))?;
            format!(
                "<img src=\"data:image/png;base64,{}\" alt=\"{}\">",
                base64::engine::general_purpose::STANDARD.encode(bytes),
                escape(&caption)
            )
        }
        (None, Some(svg)) => {
            let text = std::fs::read_to_string(svg).map_err(SinkError::io("cannot read", svg))?;
            inline_svg(&text, &caption)
        }
        (None, None) => String::new(),
    };
    let links: Vec<String> = [&figure.png, &figure.svg]
        .into_iter()
        .flatten()
        .filter_map(|p| p.file_name())
        .map(|name| {
            let name = name.to_string_lossy();
            let kind = if name.ends_with(".png") { "PNG" } else { "SVG" };
            format!("<a href=\"{}\">{kind}</a>", href(&format!("plots/{name}")))
        })
        .collect();
    Ok(format!(
        "<figure class=\"plot\" id=\"plot-{id}\" data-stem=\"{id}\">\n{image}\n<figcaption>{} <span class=\"files\">({})</span></figcaption>\n</figure>\n",
        escape(&caption),
        links.join(", "),
        id = escape(&figure.stem),
    ))
}

/// An SVG file as an element of the page: its XML declaration and doctype dropped; a file
/// that does not then start with `<svg` is embedded as an image instead.
fn inline_svg(text: &str, caption: &str) -> String {
    let mut rest = text.trim_start();
    while rest.starts_with("<?") || rest.starts_with("<!") {
        let Some(end) = rest.find('>') else { break };
        rest = rest[end + 1..].trim_start();
    }
    if rest.starts_with("<svg") {
        return rest.trim_end().to_string();
    }
    format!(
        "<img src=\"data:image/svg+xml;base64,{}\" alt=\"{}\">",
        base64::engine::general_purpose::STANDARD.encode(text),
        escape(caption)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study() -> Study {
        let text = r#"
name = "captions"
model = "quarter_car"
[fixed]
m_s = 400.0
mn_ms = 0.1
p_k = 8.0
[axes]
k = [20000.0, 30000.0]
c = [1000.0, 2000.0]
u = [10.0, 20.0]
[road]
class = "C"
[output]
columns = ["rms_body_acc_wk", "dlc"]
"#;
        crate::study::from_text(std::path::Path::new("captions.toml"), text).unwrap()
    }

    #[test]
    fn captions_read_the_file_name() {
        let s = study();
        assert_eq!(caption(&s, "heatmap-dlc-u-10"), "Heatmap of dlc, at u = 10");
        assert_eq!(
            caption(&s, "heatmap-rms_body_acc_wk-c-k-u-20"),
            "Heatmap of rms_body_acc_wk over c and k, at u = 20"
        );
        assert_eq!(caption(&s, "heatmap-dlc-u--1.5"), "Heatmap of dlc, at u = -1.5");
        assert!(caption(&s, "free_oscillation-3").ends_with(", point 3"));
        assert_eq!(caption(&s, "mystery-plot"), "Plot mystery-plot");
        assert!(caption(&s, "sensitivity").starts_with("Sobol' indices"));
        assert_eq!(caption(&s, "line-dlc-u-by-c-panels-k"), "dlc against u, a curve per c, a panel per k");
        assert_eq!(caption(&s, "line-dlc-u"), "dlc against u");
        assert_eq!(caption(&s, "line-dlc"), "Line plot: dlc");
    }

    #[test]
    fn an_svg_is_inlined_without_its_prolog() {
        let svg = "<?xml version=\"1.0\"?>\n<!DOCTYPE svg>\n<svg width=\"10\"><text>a</text></svg>\n";
        assert_eq!(inline_svg(svg, "c"), "<svg width=\"10\"><text>a</text></svg>");
        assert!(inline_svg("not an svg", "c").starts_with("<img src=\"data:image/svg+xml;base64,"));
    }
}

//! The page's HTML: escaping, tables, and the style sheet every page carries in its head
//! (no file, script or font from anywhere else).

use crate::run::SummaryTable;
use std::fmt::Write;

/// `text` with `&`, `<`, `>`, `"` and `'` escaped, for an element's text or an attribute.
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

/// A relative link to a file or folder of the output folder: each path segment
/// percent-encoded where a URL needs it, then escaped for the attribute.
pub fn href(path: &str) -> String {
    let mut out = String::with_capacity(path.len());
    for b in path.bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'_' | b'.' | b'~' | b'/' => out.push(b as char),
            b => {
                let _ = write!(out, "%{b:02X}");
            }
        }
    }
    escape(&out)
}

/// A table of text cells as an HTML table with class `class`; numeric cells align right.
pub fn table(class: &str, t: &SummaryTable) -> String {
    let mut out = format!("<table class=\"{}\">\n<thead><tr>", escape(class));
    for h in &t.headers {
        let _ = write!(out, "<th>{}</th>", escape(h));
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    for row in &t.rows {
        out.push_str("<tr>");
        for cell in row {
            let numeric = cell.parse::<f64>().is_ok() || cell.contains(" ± ");
            let class = if numeric { " class=\"n\"" } else { "" };
            let _ = write!(out, "<td{class}>{}</td>", escape(cell));
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody>\n</table>\n");
    out
}

/// A two-column table of names and values (the provenance, the status counts).
pub fn pairs(class: &str, rows: &[(String, String)]) -> String {
    let mut out = format!("<table class=\"{}\">\n<tbody>\n", escape(class));
    for (name, value) in rows {
        let _ = writeln!(out, "<tr><th>{}</th><td>{}</td></tr>", escape(name), escape(value));
    }
    out.push_str("</tbody>\n</table>\n");
    out
}

/// Text of a sentence, escaped, with each `name` in backquotes set as code.
pub fn prose(text: &str) -> String {
    let mut out = String::new();
    for (i, piece) in escape(text).split('`').enumerate() {
        if i % 2 == 1 {
            let _ = write!(out, "<code>{piece}</code>");
        } else {
            out.push_str(piece);
        }
    }
    out
}

/// The start of a page titled `title`, through the opening of its body.
pub fn head(title: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <meta name=\"generator\" content=\"ridestudy {}\">\n<title>{}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n",
        env!("CARGO_PKG_VERSION"),
        escape(title)
    )
}

/// The end of a page.
pub const TAIL: &str = "</body>\n</html>\n";

/// The style sheet: system fonts, tables that scroll sideways rather than overflow, plots at
/// their drawn size or the page's width, whichever is less.
const STYLE: &str = "\
body { font-family: system-ui, -apple-system, 'Segoe UI', Roboto, 'DejaVu Sans', sans-serif; margin: 2em auto; max-width: 1240px; padding: 0 1em; color: #1b1b1b; background: #fff; line-height: 1.4; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { font-size: 1.25em; margin-top: 1.8em; border-bottom: 1px solid #ccc; padding-bottom: 0.2em; }
p.description { font-size: 1.1em; color: #333; }
pre.study { background: #f6f6f6; border: 1px solid #ddd; padding: 0.8em; overflow-x: auto; font-size: 0.9em; }
.scroll { overflow-x: auto; }
.tall { max-height: 32em; overflow-y: auto; border-bottom: 1px solid #ddd; }
.tall thead th { position: sticky; top: 0; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: left; white-space: nowrap; }
thead th { background: #eef1f5; }
td.n { text-align: right; font-variant-numeric: tabular-nums; }
td.wrap { white-space: normal; }
table.pairs th { background: #f6f6f6; font-weight: normal; }
figure.plot { margin: 1.5em 0; }
figure.plot img, figure.plot svg { max-width: 100%; height: auto; border: 1px solid #eee; }
figcaption { color: #333; margin-top: 0.3em; }
figcaption a, p.note { color: #555; }
ul.links li { margin: 0.2em 0; }
";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_is_escaped() {
        assert_eq!(escape(r#"k < 2 & c > 1 "q" 'a'"#), "k &lt; 2 &amp; c &gt; 1 &quot;q&quot; &#39;a&#39;");
        assert_eq!(href("plots/heat map-a&b.png"), "plots/heat%20map-a%26b.png");
        let t = SummaryTable { headers: vec!["<x>".into()], rows: vec![vec!["1.5".into()], vec!["a&b".into()]] };
        let html = table("summary", &t);
        assert!(html.contains("<th>&lt;x&gt;</th>"), "{html}");
        assert!(html.contains("<td class=\"n\">1.5</td>") && html.contains("<td>a&amp;b</td>"), "{html}");
        assert_eq!(prose("the `pareto` column of `<x>`"), "the <code>pareto</code> column of <code>&lt;x&gt;</code>");
    }
}

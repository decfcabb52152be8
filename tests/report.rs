//! The report page, end to end: a small study is run into a temporary folder and its
//! `report.html` is read back: every plot file of `plots/` is on the page as an image whose
//! bytes are the file's, the status counts are the results', the summary rows are those the
//! terminal printed, the Pareto front holds the rows the `pareto` column flags, the Sobol'
//! indices are those of `indices.parquet`, the links point at files that exist, the study's
//! text is escaped, and the page loads nothing from anywhere else. A folder run writes the
//! index of the reports; `ridestudy plot DIR` writes the page again, through a temporary
//! file that a failure leaves nowhere.

mod common;

use base64::Engine as _;
use common::*;
use polars::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

/// A grid with a `pareto` column, sorted summary rows, two kinds of plot, and markup in its
/// description and its text.
const GRID: &str = r#"name = "report-grid"
model = "quarter_car"
description = "Comfort <against> road holding & travel, \"quoted\""
# a comment with markup: <script>alert("x")</script> & more

[fixed]
m_s = 400.0
p_k = 8.0

[axes]
mn_ms = [0.1, 0.15]
k = { linspace = [20000.0, 40000.0, 5] }
c = { logspace = [500.0, 5000.0, 6] }

[road]
class = "C"
u = 20.0

[output]
columns = ["rms_body_acc_wk", "dlc", "rms_travel"]
summary = ["mn_ms", "k", "c", "rms_body_acc_wk", "dlc"]
summary_sort = "rms_body_acc_wk"
pareto = { columns = ["rms_body_acc_wk", "dlc"], by = ["mn_ms"] }
plots = ["heatmap", "pareto"]
"#;

/// A Sobol' study of two inputs.
const SOBOL: &str = r#"name = "report-sobol"
model = "quarter_car"
description = "Sobol' indices of k and c"

[fixed]
m_s = 400.0
p_k = 8.0
mn_ms = 0.12

[axes]
k = { uniform = [15000.0, 40000.0] }
c = { log_uniform = [500.0, 4000.0] }

[sample]
n = 16

[sensitivity]
outputs = ["dlc", "rms_body_acc_wk"]
bootstrap = 20

[road]
class = "C"
u = 20.0

[output]
columns = ["rms_body_acc_wk", "dlc"]
plots = ["sensitivity"]
"#;

/// Runs `study` (a file or a folder) with `--out out` in `dir`; returns stdout.
fn run(dir: &Path, study: &Path) -> String {
    let o = ridestudy(dir).arg("run").arg(study).args(["--out", "out", "--quiet", "--threads", "1"]).output().unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{}\n{stdout}", String::from_utf8_lossy(&o.stderr));
    stdout
}

/// The text between the first `start` after `from` and the next `end`.
fn between<'a>(text: &'a str, start: &str, end: &str) -> &'a str {
    let i = text.find(start).unwrap_or_else(|| panic!("no {start:?} in the page")) + start.len();
    let j = text[i..].find(end).unwrap_or_else(|| panic!("no {end:?} after {start:?}"));
    &text[i..i + j]
}

/// The element texts of `tag` in `html`, in order, markup unescaped.
fn cells<'a>(html: &'a str, tag: &str) -> Vec<String> {
    let (open, close) = (format!("<{tag}"), format!("</{tag}>"));
    let mut out = Vec::new();
    let mut rest: &'a str = html;
    while let Some(i) = rest.find(&open) {
        let after = &rest[i + open.len()..];
        let body_start = after.find('>').unwrap() + 1;
        let body_end = after.find(&close).unwrap();
        out.push(unescape(&after[body_start..body_end]));
        rest = &after[body_end + close.len()..];
    }
    out
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<").replace("&gt;", ">").replace("&quot;", "\"").replace("&#39;", "'").replace("&amp;", "&")
}

/// The rows of the table of class `class`: its header cells, then each body row's cells.
fn table(page: &str, class: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let t = between(page, &format!("<table class=\"{class}\">"), "</table>");
    let head = cells(between(t, "<thead>", "</thead>"), "th");
    let body = between(t, "<tbody>", "</tbody>");
    (head, cells(body, "tr").iter().map(|r| cells(r, "td")).collect())
}

/// The `href` values of the page.
fn links(page: &str) -> Vec<String> {
    page.split("href=\"").skip(1).map(|s| unescape(&s[..s.find('"').unwrap()])).collect()
}

/// Checks what every page must be: whole, self-contained, nothing to run.
fn check_self_contained(page: &str) {
    assert!(page.starts_with("<!DOCTYPE html>") && page.trim_end().ends_with("</html>"), "a whole page");
    let lower = page.to_lowercase();
    for banned in ["<script", "<link", "<iframe", "@import", "src=\"http", "src=\"//", "url(http"] {
        assert!(!lower.contains(banned), "the page holds {banned:?}");
    }
    for link in links(page) {
        assert!(!link.contains("://") && !link.starts_with("//"), "a link outside the folder: {link}");
    }
}

#[test]
fn the_report_holds_what_the_folder_holds() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let file = write_study(dir, "grid.toml", GRID);
    let stdout = run(dir, &file);
    let root = dir.join("out/report-grid");
    assert!(stdout.contains(&format!("report: {}", Path::new("out/report-grid/report.html").display())), "{stdout}");
    let page = std::fs::read_to_string(root.join("report.html")).unwrap();
    check_self_contained(&page);

    // the study's name, description and text, escaped
    assert!(page.contains("<h1 id=\"study-name\">report-grid</h1>"));
    assert!(page.contains("Comfort &lt;against&gt; road holding &amp; travel, &quot;quoted&quot;"), "description");
    assert!(page.contains("&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt; &amp; more"), "study text");
    assert_eq!(unescape(between(&page, "<pre class=\"study\">", "</pre>")), GRID);

    // every plot file, the PNG embedded byte for byte, both files linked
    let mut plots: Vec<String> = std::fs::read_dir(root.join("plots"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    plots.sort();
    assert!(plots.len() >= 4 && plots.iter().any(|p| p == "pareto.png"), "{plots:?}");
    let page_links = links(&page);
    for name in &plots {
        assert!(page_links.contains(&format!("plots/{name}")), "no link to plots/{name}");
        assert!(root.join("plots").join(name).is_file());
        let Some(stem) = name.strip_suffix(".png") else { continue };
        let figure =
            between(&page, &format!("<figure class=\"plot\" id=\"plot-{stem}\" data-stem=\"{stem}\">"), "</figure>");
        let data = between(figure, "<img src=\"data:image/png;base64,", "\"");
        let bytes = base64::engine::general_purpose::STANDARD.decode(data).unwrap();
        assert_eq!(bytes, std::fs::read(root.join("plots").join(name)).unwrap(), "{name} as embedded");
        let caption = cells(figure, "figcaption").remove(0);
        assert!(caption.len() > 20, "{stem}: caption {caption:?}");
    }
    assert_eq!(page.matches("<figure class=\"plot\"").count(), plots.len() / 2, "a figure per plot");
    assert!(page.contains("Heatmap of rms_body_acc_wk over") || page.contains("Heatmap of rms_body_acc_wk, at mn_ms"));

    // the status counts: those of the rows
    let results = read_table(&root.join("results"));
    let mut counts: BTreeMap<String, u64> = BTreeMap::new();
    for s in results.column("status").unwrap().str().unwrap().iter() {
        *counts.entry(s.unwrap().to_string()).or_default() += 1;
    }
    let status = between(&page, "<table class=\"pairs status\">", "</table>");
    let shown: Vec<String> =
        cells(status, "th").into_iter().zip(cells(status, "td")).map(|(k, v)| format!("{k}={v}")).collect();
    let want: Vec<String> = counts.iter().map(|(k, v)| format!("{k}={v}")).collect();
    assert_eq!(shown, want);
    assert!(page.contains(&format!("{} of {} points", results.height(), results.height())));

    // the summary rows: those the terminal printed, cell for cell
    let (head, rows) = table(&page, "summary");
    assert_eq!(head, ["point", "mn_ms", "k", "c", "rms_body_acc_wk", "dlc", "status"]);
    let printed: Vec<Vec<String>> = stdout
        .lines()
        .skip_while(|l| !l.contains("ok rows with the least rms_body_acc_wk"))
        .skip(2)
        .take_while(|l| {
            l.starts_with("  ") && !l.trim_start().starts_with("plots") && !l.trim_start().starts_with("report")
        })
        .map(|l| l.split_whitespace().map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), 12);
    assert_eq!(rows, printed, "the terminal's summary:\n{stdout}");
    assert!(page.contains("The best rows: the 12 ok rows with the least rms_body_acc_wk"));

    // the Pareto front: the rows the column flags, each group along its front
    let flagged: Vec<u64> = {
        let pareto = results.column("pareto").unwrap().bool().unwrap();
        let points = results.column("point").unwrap().u64().unwrap();
        pareto.iter().zip(points.iter()).filter(|(p, _)| *p == Some(true)).map(|(_, q)| q.unwrap()).collect()
    };
    let (head, front) = table(&page, "front");
    assert_eq!(head[0], "point");
    let mut on_page: Vec<u64> = front.iter().map(|r| r[0].parse().unwrap()).collect();
    on_page.sort_unstable();
    assert_eq!(on_page, flagged);
    let (mn, wk) =
        (head.iter().position(|h| h == "mn_ms").unwrap(), head.iter().position(|h| h == "rms_body_acc_wk").unwrap());
    let keys: Vec<(f64, f64)> = front.iter().map(|r| (r[mn].parse().unwrap(), r[wk].parse().unwrap())).collect();
    assert!(keys.windows(2).all(|w| w[0].0 < w[1].0 || (w[0].0 == w[1].0 && w[0].1 <= w[1].1)), "{keys:?}");

    // the links to the tables and the manifest, relative, to what exists
    for link in ["results/", "plots/", "manifest.json"] {
        assert!(page_links.iter().any(|l| l == link), "no link to {link}");
    }
    for link in page_links.iter().filter(|l| !l.starts_with('#')) {
        assert!(root.join(link).exists(), "the link {link} points at nothing");
    }
    assert!(!page_links.iter().any(|l| l.starts_with("sensitivity/")), "no indices to link");

    // the provenance: version, hash, host, the run's times and threads
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("manifest.json")).unwrap()).unwrap();
    let provenance = between(&page, "<section id=\"provenance\">", "</section>");
    assert!(provenance.contains(manifest["study_hash"].as_str().unwrap()));
    assert!(provenance.contains(env!("CARGO_PKG_VERSION")));
    let (head, shards) = table(provenance, "shards");
    assert_eq!(head, ["shard", "state", "host", "pid", "started", "finished", "took", "threads"]);
    assert_eq!(shards.len(), 1);
    assert_eq!(shards[0][1], "done");
    assert_eq!(shards[0][2], manifest["shards"]["0/1"]["host"].as_str().unwrap());
    assert_eq!(shards[0][7], "1", "the run's --threads 1");
    assert_eq!(manifest["shards"]["0/1"]["threads"], 1);
    assert!(!shards[0][4].is_empty() && !shards[0][5].is_empty());

    // written through a temporary file, none left
    let tmp_files: Vec<String> = std::fs::read_dir(root.join(".ridestudy/tmp"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert!(tmp_files.is_empty(), "{tmp_files:?}");
}

#[test]
fn the_indices_are_a_table_and_plot_writes_the_page_again() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let file = write_study(dir, "sobol.toml", SOBOL);
    run(dir, &file);
    let root = dir.join("out/report-sobol");
    let page = std::fs::read_to_string(root.join("report.html")).unwrap();
    check_self_contained(&page);
    let indices =
        ParquetReader::new(std::fs::File::open(root.join("sensitivity/indices.parquet")).unwrap()).finish().unwrap();
    let (head, rows) = table(&page, "indices");
    let names: Vec<String> = indices.get_column_names().iter().map(|n| n.to_string()).collect();
    assert_eq!(head, names);
    assert_eq!(rows.len(), indices.height());
    assert_eq!(rows.len(), 4, "two outputs, two inputs");
    let st = indices.column("ST").unwrap().f64().unwrap();
    let col = head.iter().position(|h| h == "ST").unwrap();
    for (r, row) in rows.iter().enumerate() {
        let shown: f64 = row[col].parse().unwrap();
        let v = st.get(r).unwrap();
        assert!((shown - v).abs() <= 1e-5 * v.abs().max(1e-12), "row {r}: {shown} vs {v}");
        assert_eq!(row[0], indices.column("output").unwrap().str().unwrap().get(r).unwrap());
    }
    assert!(links(&page).iter().any(|l| l == "sensitivity/indices.parquet"));
    assert!(page.contains("id=\"plot-sensitivity\""));

    // `plot DIR` writes the page again after the plots
    std::fs::remove_file(root.join("report.html")).unwrap();
    let o = ridestudy(dir).arg("plot").arg(&root).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("report.html"));
    let again = std::fs::read_to_string(root.join("report.html")).unwrap();
    assert_eq!(table(&again, "indices"), (head, rows));

    // a page that cannot be put in place leaves no temporary file and no page
    std::fs::remove_file(root.join("report.html")).unwrap();
    std::fs::create_dir(root.join("report.html")).unwrap();
    std::fs::write(root.join("report.html/keep"), b"x").unwrap();
    let o = ridestudy(dir).arg("plot").arg(&root).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && stderr.contains("cannot rename into place"), "{stderr}");
    let left: Vec<_> =
        std::fs::read_dir(root.join(".ridestudy/tmp")).unwrap().flatten().map(|e| e.file_name()).collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn a_folder_run_writes_the_index_of_the_reports() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let studies = dir.join("studies");
    std::fs::create_dir(&studies).unwrap();
    write_study(&studies, "a.toml", GRID);
    write_study(&studies, "b.toml", SOBOL);
    let manual = SOBOL.replace("name = \"report-sobol\"", "name = \"report-manual\"\nmanual = true");
    write_study(&studies, "c.toml", &manual);
    write_study(&studies, "d.toml", "name = \"broken\"\nmodel = \"quarter_car\"\n[axes]\nk = [1 < 2]\n");
    let o = ridestudy(dir).arg("run").arg(&studies).args(["--out", "out", "--quiet"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "an invalid study: {}", String::from_utf8_lossy(&o.stderr));
    let index = std::fs::read_to_string(dir.join("out/index.html")).unwrap();
    check_self_contained(&index);
    let targets = links(&index);
    assert_eq!(targets, ["report-grid/report.html", "report-sobol/report.html"]);
    for t in &targets {
        assert!(dir.join("out").join(t).is_file());
    }
    let (head, rows) = table(&index, "index");
    assert_eq!(head, ["study", "model", "points", "status", "description"]);
    assert_eq!(rows.len(), 3, "every valid study");
    assert!(rows[0][0].contains("report-grid") && rows[0][3].starts_with("ok: 60"), "{:?}", rows[0]);
    assert!(rows[1][0].contains("report-sobol") && rows[1][3].starts_with("ok: 64"), "{:?}", rows[1]);
    assert!(
        rows[2][0].contains("report-manual") && rows[2][0].contains("(no report)") && rows[2][3].contains("manual"),
        "{:?}",
        rows[2]
    );
    assert_eq!(rows[0][4], "Comfort <against> road holding & travel, \"quoted\"");
    assert!(index.contains("Invalid studies") && index.contains("d.toml"), "the invalid study is named");
    assert!(!dir.join("out/report-manual").exists());
}

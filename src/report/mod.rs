//! The report page of a study, `report.html` in its output folder, and the index of a folder
//! run, `index.html` beside the studies' folders. A report is built from what the folder
//! already holds, after the plots: the manifest (status counts, provenance), the Parquet
//! files (the summary table `run` prints, the Pareto front, the Sobol' indices) and the files
//! of `plots/`; it computes nothing. It is one file that works offline: the style sheet is in
//! its head, each PNG plot is embedded as a data URI (an SVG-only plot inlined), it runs no
//! script and loads nothing, and every text from the study is escaped. The links to the
//! Parquet folders and the plot files are relative, so the folder can be moved whole.
//!
//! Both pages are written as the other outputs are: under a temporary name (a report in
//! `.ridestudy/tmp/`, which a later run clears of a dead process's files), synced, then
//! renamed into place, so that a crash never leaves half a page under the final name.

mod html;
mod plots;
mod rows;

pub use html::escape;
pub use plots::{Figure, caption, figures};
pub use rows::{MAX_ROWS, Rows};

use crate::run::{SUMMARY_ROWS, method_description, summary_table, time_description};
use crate::sink::{Manifest, OutputDir, SinkError, local_time, now_unix};
use crate::study::Study;
use html::{escape as esc, href};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// The file name of the index of a folder run, in the folder the studies' folders are in.
pub const INDEX: &str = "index.html";

/// Writes `report.html` of a complete output folder of `study`; returns its path.
pub fn write_report(study: &Study, dir: &OutputDir) -> Result<PathBuf, SinkError> {
    let manifest = Manifest::read(dir)?.ok_or_else(|| {
        SinkError::Manifest(format!("{} has no manifest.json: nothing to report", dir.root().display()))
    })?;
    if !manifest.complete() {
        return Err(SinkError::Damaged(format!(
            "{} is not complete ({} of {} parts): its report is written once every part is",
            dir.root().display(),
            manifest.parts_done.len(),
            manifest.parts
        )));
    }
    if manifest.study_hash != study.hash() {
        return Err(SinkError::Damaged(format!(
            "{} holds results of another study (manifest hash {}, {} has {})",
            dir.root().display(),
            manifest.study_hash,
            study.name,
            study.hash()
        )));
    }
    let page = page(study, dir, &manifest)?;
    dir.refuse_links()?;
    let tmp = dir.temporary("report");
    if let Some(parent) = tmp.parent() {
        std::fs::create_dir_all(parent).map_err(SinkError::io("cannot create", parent))?;
    }
    place(&tmp, &dir.report(), page.as_bytes())?;
    Ok(dir.report())
}

/// Writes `bytes` to `tmp`, syncs it and renames it to `path`; the temporary file is removed
/// on any failure.
fn place(tmp: &Path, path: &Path, bytes: &[u8]) -> Result<(), SinkError> {
    let written = std::fs::OpenOptions::new()
        .write(true)
        .create(true)
        .truncate(true)
        .open(tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|_| f.sync_all()))
        .map_err(SinkError::io("cannot write", tmp))
        .and_then(|_| std::fs::rename(tmp, path).map_err(SinkError::io("cannot rename into place", path)));
    if written.is_err() {
        let _ = std::fs::remove_file(tmp);
    }
    written?;
    // best effort: the rename survives a power loss
    if let Some(parent) = path.parent()
        && let Ok(d) = std::fs::File::open(if parent.as_os_str().is_empty() { Path::new(".") } else { parent })
    {
        let _ = d.sync_all();
    }
    Ok(())
}

/// The page of a study.
fn page(study: &Study, dir: &OutputDir, m: &Manifest) -> Result<String, SinkError> {
    let mut out = html::head(&format!("{}: ridestudy report", study.name));
    let _ = writeln!(out, "<header>\n<h1 id=\"study-name\">{}</h1>", esc(&study.name));
    if !study.description.is_empty() {
        let _ = writeln!(out, "<p class=\"description\" id=\"description\">{}</p>", esc(&study.description));
    }
    let _ = writeln!(
        out,
        "<p>Model {}, {} points. Written {} by ridestudy {} from the files of this folder.</p>\n</header>",
        esc(study.model.name()),
        study.points(),
        esc(&local_time(now_unix())),
        env!("CARGO_PKG_VERSION")
    );

    let front = rows::front(study, dir, m)?;
    let indices = rows::indices(study, dir)?;
    let figures = plots::figures(dir);
    let mut nav = vec![("status", "Status"), ("plots", "Plots"), ("summary", "Summary")];
    if front.is_some() {
        nav.push(("front", "Pareto front"));
    }
    if indices.is_some() {
        nav.push(("indices", "Sobol' indices"));
    }
    nav.extend([("data", "Data"), ("provenance", "Provenance"), ("study", "Study file")]);
    let links: Vec<String> = nav.iter().map(|(id, name)| format!("<a href=\"#{id}\">{name}</a>")).collect();
    let _ = writeln!(out, "<nav>{}</nav>", links.join(" · "));

    // the status counts, as `run` prints them
    let _ = writeln!(out, "<section id=\"status\">\n<h2>Status</h2>");
    let parts = if m.parts == 1 { "1 part".to_string() } else { format!("{} parts", m.parts) };
    let _ = writeln!(out, "<p>{} of {} points in {parts}.</p>", m.points_done, m.points);
    let counts: Vec<(String, String)> = m.status_counts.iter().map(|(k, v)| (k.clone(), v.to_string())).collect();
    out.push_str(&html::pairs("pairs status", &counts));
    out.push_str("</section>\n");

    // the plots before the tables: an engineer looks at them first
    let _ = writeln!(out, "<section id=\"plots\">\n<h2>Plots</h2>");
    if figures.is_empty() {
        out.push_str(
            "<p class=\"note\">No plot in plots/ (the study names none in <code>[output] plots</code>).</p>\n",
        );
    }
    for figure in &figures {
        out.push_str(&plots::render(study, figure)?);
    }
    out.push_str("</section>\n");

    // the summary table, as `run` prints it
    let _ = writeln!(out, "<section id=\"summary\">\n<h2>Summary</h2>");
    let summary = summary_table(study, dir, SUMMARY_ROWS)?;
    let which = match &study.output.summary_sort {
        Some(by) => format!("The best rows: the {} ok rows with the least {}", summary.rows.len(), esc(by)),
        None => format!("The first {} rows", summary.rows.len()),
    };
    let _ = writeln!(out, "<p>{which}, as <code>ridestudy run</code> prints them.</p>");
    if !summary.rows.is_empty() {
        let _ = writeln!(out, "<div class=\"scroll\">\n{}</div>", html::table("summary", &summary));
    }
    out.push_str("</section>\n");

    for (id, title, rows) in [("front", "Pareto front", &front), ("indices", "Sobol' indices", &indices)] {
        let Some(rows) = rows else { continue };
        let _ = writeln!(out, "<section id=\"{id}\">\n<h2>{title}</h2>\n<p>{}</p>", html::prose(&rows.what));
        if rows.total as usize > rows.table.rows.len() {
            let _ = writeln!(
                out,
                "<p class=\"note\">{} rows in all; the first {} are shown (the Parquet files hold every one).</p>",
                rows.total,
                rows.table.rows.len()
            );
        }
        let _ = writeln!(out, "<div class=\"scroll tall\">\n{}</div>\n</section>", html::table(id, &rows.table));
    }

    out.push_str(&data_links(dir, m));
    out.push_str(&provenance(study, m));
    let _ = writeln!(
        out,
        "<section id=\"study\">\n<h2>Study file</h2>\n<p>{}, as the last run read it:</p>\n<pre class=\"study\">{}</pre>\n</section>",
        esc(&study.path.display().to_string()),
        esc(&study.text)
    );
    out.push_str(html::TAIL);
    Ok(out)
}

/// The links to the folder's tables and files, relative to the page, those present only.
fn data_links(dir: &OutputDir, m: &Manifest) -> String {
    let mut out = String::from("<section id=\"data\">\n<h2>Data</h2>\n<ul class=\"links\">\n");
    let parts = m.parts_done.len();
    let mut link = |path: &str, text: String| {
        let _ = writeln!(out, "<li><a href=\"{}\">{}</a>: {}</li>", href(path), esc(path), esc(&text));
    };
    link("results/", format!("the results, {parts} Parquet part(s), one row per point ({} rows)", m.points_done));
    if !m.second.is_empty() && dir.root().join(&m.second).is_dir() {
        let what = if m.second == "frf" { "the frequency responses" } else { "the time histories" };
        link(&format!("{}/", m.second), format!("{what}, one Parquet part per results part"));
    }
    let indices = format!("sensitivity/{}", crate::run::analyze::sensitivity::INDICES);
    if dir.root().join(&indices).is_file() {
        link(&indices, "the Sobol' indices".into());
    }
    if dir.plots().is_dir() {
        link("plots/", "the plots, PNG and SVG".into());
    }
    link("manifest.json", "what the folder holds: parts, their hashes, shards and steps".into());
    out.push_str("</ul>\n<p class=\"note\">Read the tables with <code>pl.read_parquet(\"results/*.parquet\")</code> (polars) or <code>pd.read_parquet(\"results\")</code> (pandas).</p>\n</section>\n");
    out
}

/// The provenance: the version, the study hash, the shards' hosts, times and threads, the
/// steps and the method.
fn provenance(study: &Study, m: &Manifest) -> String {
    let mut out = String::from("<section id=\"provenance\">\n<h2>Provenance</h2>\n");
    let method = if study.time.is_some() { time_description(study) } else { method_description(study) };
    let mut rows: Vec<(String, String)> = vec![
        ("ridestudy version (the parts)".into(), m.ridestudy.clone()),
        ("ridestudy version (this page)".into(), env!("CARGO_PKG_VERSION").into()),
        ("study hash".into(), m.study_hash.clone()),
        ("study file".into(), m.study_file.clone()),
        ("model".into(), m.model.clone()),
        ("points".into(), m.points.to_string()),
        ("parts".into(), format!("{} of up to {} points", m.parts, m.part_size)),
        (if study.time.is_some() { "time domain" } else { "road statistics" }.into(), method),
    ];
    for (name, step) in &m.steps {
        rows.push((format!("step {name}"), format!("{} ({})", if step.done { "done" } else { "due" }, step.spec)));
    }
    out.push_str(&html::pairs("pairs provenance", &rows));
    let mut shards = crate::run::SummaryTable {
        headers: ["shard", "state", "host", "pid", "started", "finished", "took", "threads"].map(String::from).to_vec(),
        rows: Vec::new(),
    };
    for (name, s) in &m.shards {
        let finished = if s.finished_unix > 0 { local_time(s.finished_unix) } else { String::new() };
        let took = if s.finished_unix >= s.started_unix && s.finished_unix > 0 {
            format!("{} s", s.finished_unix - s.started_unix)
        } else {
            String::new()
        };
        let threads = if s.threads > 0 { s.threads.to_string() } else { "not recorded".into() };
        shards.rows.push(vec![
            name.clone(),
            s.state.clone(),
            s.host.clone(),
            s.pid.to_string(),
            local_time(s.started_unix),
            finished,
            took,
            threads,
        ]);
    }
    if !shards.rows.is_empty() {
        out.push_str("<p>The runs that wrote the parts, by shard (the last run of each):</p>\n");
        let _ = writeln!(out, "<div class=\"scroll\">\n{}</div>", html::table("shards", &shards));
    }
    out.push_str("</section>\n");
    out
}

/// A study of a folder run, for the index.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct IndexEntry {
    /// The study's name (its folder's).
    pub name: String,
    /// Its model.
    pub model: String,
    /// Its description.
    pub description: String,
    /// Its points.
    pub points: u64,
    /// What the run did: the status counts, or why it did not run.
    pub outcome: String,
}

/// Writes `index.html` in `base`, the folder of the studies' folders: a row per study, linked
/// to its `report.html` where there is one, and the studies that did not validate; returns
/// its path.
pub fn write_index(base: &Path, entries: &[IndexEntry], invalid: &[String]) -> Result<PathBuf, SinkError> {
    let mut out = html::head("ridestudy: the studies' reports");
    let _ = writeln!(
        out,
        "<header>\n<h1>The studies' reports</h1>\n<p>{} studies, written {} by ridestudy {}.</p>\n</header>",
        entries.len(),
        esc(&local_time(now_unix())),
        env!("CARGO_PKG_VERSION")
    );
    out.push_str("<div class=\"scroll\">\n<table class=\"index\">\n<thead><tr><th>study</th><th>model</th><th>points</th><th>status</th><th>description</th></tr></thead>\n<tbody>\n");
    for e in entries {
        let report = format!("{}/report.html", e.name);
        let name = if base.join(&report).is_file() {
            format!("<a href=\"{}\">{}</a>", href(&report), esc(&e.name))
        } else {
            format!("{} <span class=\"note\">(no report)</span>", esc(&e.name))
        };
        let _ = writeln!(
            out,
            "<tr><td>{name}</td><td>{}</td><td class=\"n\">{}</td><td>{}</td><td class=\"wrap\">{}</td></tr>",
            esc(&e.model),
            e.points,
            esc(&e.outcome),
            esc(&e.description)
        );
    }
    out.push_str("</tbody>\n</table>\n</div>\n");
    if !invalid.is_empty() {
        out.push_str("<h2>Invalid studies, not run</h2>\n");
        for error in invalid {
            let _ = writeln!(out, "<pre class=\"study\">{}</pre>", esc(error));
        }
    }
    out.push_str(html::TAIL);
    std::fs::create_dir_all(base).map_err(SinkError::io("cannot create", base))?;
    let path = base.join(INDEX);
    let tmp = base.join(format!(".{INDEX}.{}.tmp", std::process::id()));
    place(&tmp, &path, out.as_bytes())?;
    Ok(path)
}

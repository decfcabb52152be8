//! The commands. Each validates its input, calls the library, and prints what a user needs:
//! a summary after a run, the resolved points of a check, the studies of a folder.

use super::progress::{Display, human_seconds};

use super::{RunArgs, SlurmArgs};
use anyhow::{Context, Result, bail};
use ridestudy::models::MAX_INPUTS;
use ridestudy::points::{Grid, Parts, Shard};
use ridestudy::run::{self, RunFailure, RunOptions, RunSummary};
use ridestudy::study::{AxisValues, Study};
use ridestudy::table::Kind;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// A command-line mistake (exit code 2).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

/// Studies above this many points need `--yes`.
const ASK_ABOVE: u64 = 1_000_000_000;

/// The study files a `run` argument names: the file, or the folder's *.toml sorted by name.
fn study_files(path: &Path) -> Result<Vec<PathBuf>> {
    if path.is_dir() {
        let mut files: Vec<PathBuf> = std::fs::read_dir(path)
            .with_context(|| format!("cannot list {}", path.display()))?
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        files.sort();
        if files.is_empty() {
            return Err(UsageError(format!("{} holds no *.toml study files", path.display())).into());
        }
        Ok(files)
    } else if path.exists() {
        Ok(vec![path.to_path_buf()])
    } else {
        Err(UsageError(format!("no study file or folder at {}", path.display())).into())
    }
}

/// The shard from `--shard`, or from a Slurm array task's environment: SLURM_ARRAY_TASK_ID
/// (minus SLURM_ARRAY_TASK_MIN, when set) of SLURM_ARRAY_TASK_COUNT. Neither set (or both
/// empty) is the whole study. One without the other, or a value that is not a whole number,
/// is a usage error naming the variable and its value: every task of an array running the
/// whole study into one folder is never what was meant.
fn shard_of(args: &RunArgs) -> Result<Shard> {
    if let Some(s) = args.shard {
        return Ok(s);
    }
    let fix = "give --shard I/N, or unset SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT to run the whole study";
    let var = |name: &str| -> Result<Option<u64>> {
        let Some(value) = std::env::var_os(name) else { return Ok(None) };
        let text = value.to_string_lossy();
        if text.trim().is_empty() {
            return Ok(None);
        }
        text.trim().parse::<u64>().map(Some).map_err(|_| {
            let start: String = text.chars().take(60).collect();
            let shown = match text.chars().count() {
                n if n > 60 => format!("{start:?}… ({n} characters)"),
                _ => format!("{text:?}"),
            };
            UsageError(format!("{name}={shown} is not a whole number >= 0: {fix}")).into()
        })
    };
    match (var("SLURM_ARRAY_TASK_ID")?, var("SLURM_ARRAY_TASK_COUNT")?) {
        (None, None) => Ok(Shard::ALL),
        (Some(id), Some(count)) => {
            let min = var("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            let from = format!("SLURM_ARRAY_TASK_ID={id}, SLURM_ARRAY_TASK_MIN={min}, SLURM_ARRAY_TASK_COUNT={count}");
            if id < min {
                return Err(UsageError(format!("{from}: the task id is below the array's first: {fix}")).into());
            }
            format!("{}/{count}", id - min)
                .parse::<Shard>()
                .map_err(|e| UsageError(format!("{from}: {e}; {fix}")).into())
        }
        (Some(id), None) => {
            Err(UsageError(format!("SLURM_ARRAY_TASK_ID={id} is set but SLURM_ARRAY_TASK_COUNT is not set: {fix}"))
                .into())
        }
        (None, Some(count)) => {
            Err(UsageError(format!("SLURM_ARRAY_TASK_COUNT={count} is set but SLURM_ARRAY_TASK_ID is not set: {fix}"))
                .into())
        }
    }
}

/// `ridestudy run`. A folder run checks every study first, runs the valid ones and reports
/// the invalid ones (with their errors) at the end, with exit code 2; a signal stops it
/// cleanly with the command that resumes it.
pub fn run(args: &RunArgs) -> Result<ExitCode> {
    let files = study_files(&args.study)?;
    let folder = args.study.is_dir();
    let shard = shard_of(args)?;
    let opts = RunOptions {
        out_base: args.out.clone(),
        threads: args.threads,
        resume: args.resume,
        force: args.force,
        shard,
        fail_fast: args.fail_fast,
    };
    let mut studies = Vec::new();
    let mut invalid: Vec<String> = Vec::new();
    for file in &files {
        match Study::load(file) {
            Ok(study) => studies.push(study),
            Err(e) if folder => {
                eprintln!("{}: invalid, skipped (the error is repeated at the end)", file.display());
                invalid.push(e.to_string());
            }
            Err(e) => return Err(e.into()),
        }
    }
    super::signals::install();
    let (mut failed, mut ran) = (Vec::new(), 0);
    // what became of each study, for the index of a folder run
    let mut outcomes: Vec<String> = vec![String::new(); studies.len()];
    for (n, study) in studies.iter().enumerate() {
        if folder && study.manual {
            eprintln!("{}: skipped (manual = true: run it by naming the file)", study.name);
            outcomes[n] = "skipped (manual: run it by naming the file)".into();
            continue;
        }
        if let Some(signal) = ridestudy::eval::stop::requested() {
            return Ok(interrupted(signal, &studies[n..], None, &invalid));
        }
        if study.points() > ASK_ABOVE && !args.yes {
            let estimate = run::estimate(study, args.threads).context("estimating the run")?;
            let refusal = format!(
                "{} has {} points: about {} and {:.1} GB of Parquet on this machine; run again with --yes to go ahead",
                study.name,
                study.points(),
                human_seconds(estimate.seconds),
                estimate.bytes / 1e9
            );
            if !folder {
                return Err(UsageError(refusal).into());
            }
            eprintln!("{}: refused, skipped (the reason is repeated at the end)", study.name);
            invalid.push(refusal);
            outcomes[n] = "skipped (too large without --yes)".into();
            continue;
        }
        for note in &study.notes {
            eprintln!("{}: note: {note}", study.name);
        }
        // the plausibility notes, from the resolved points and a few evaluated ones (none of
        // an optimisation or a time-domain study, whose points may take seconds each)
        let few = if study.time.is_some() || study.optimize.is_some() { 0 } else { 64 };
        let preview = run::preview(study, args.threads, few).ok();
        for note in preview.iter().flat_map(|p| &p.notes) {
            eprintln!("{}: note: {note}", study.name);
        }
        let mut display = Display::new(args.quiet);
        ran += 1;
        match run::run_study(study, &opts, &mut display) {
            Ok(summary) => {
                print_summary(study, &summary);
                draw_plots(study, &summary);
                write_report(study, &summary);
                let counts: Vec<String> = summary.status_counts.iter().map(|(k, v)| format!("{k}: {v}")).collect();
                outcomes[n] = counts.join(", ");
                let complete = summary.points_done == summary.points && summary.points > 0;
                if complete && !summary.status_counts.keys().any(|s| run::holds_a_result(s)) {
                    let first = preview.as_ref().and_then(|p| p.first.clone());
                    let first = first.or_else(|| run::preview(study, args.threads, 1).ok()?.first).unwrap_or_default();
                    let why = format!(
                        "every one of the {} points failed ({}); point 0: {first}",
                        summary.points,
                        failure_counts(&summary.status_counts)
                    );
                    if !folder {
                        bail!("{}: {why}", study.name);
                    }
                    eprintln!("error: {}: {why}", study.name);
                    failed.push(study.name.clone());
                }
            }
            Err(e @ RunFailure::Interrupted { signal, .. }) => {
                return Ok(interrupted(signal, &studies[n + 1..], Some((study, &e)), &invalid));
            }
            Err(e) if folder => {
                eprintln!("error: {}: {e}", study.name);
                failed.push(study.name.clone());
                outcomes[n] = "failed (the error is in the run's output)".into();
            }
            // a folder that needs --resume, --force or another --out: the command line's to fix
            Err(RunFailure::Refused(why)) => {
                return Err(anyhow::Error::new(UsageError(why))).with_context(|| format!("running {}", study.name));
            }
            Err(e) => return Err(e).with_context(|| format!("running {}", study.name)),
        }
    }
    if folder {
        let entries: Vec<ridestudy::report::IndexEntry> = studies
            .iter()
            .zip(outcomes)
            .map(|(s, outcome)| ridestudy::report::IndexEntry {
                name: s.name.clone(),
                model: s.model.name().to_string(),
                description: s.description.clone(),
                points: s.points(),
                outcome,
            })
            .collect();
        match ridestudy::report::write_index(&args.out, &entries, &invalid) {
            Ok(path) => println!("reports: {}", path.display()),
            Err(e) => eprintln!("index of the reports: not written: {e}"),
        }
    }
    for error in &invalid {
        eprintln!("error: {error}");
    }
    if !failed.is_empty() {
        let also = if invalid.is_empty() { String::new() } else { format!("; {} invalid", invalid.len()) };
        bail!("{} of {} studies failed: {}{also}", failed.len(), files.len(), failed.join(", "));
    }
    if !invalid.is_empty() {
        return Err(UsageError(format!(
            "{} of {} studies are invalid (their errors are above); the other {ran} ran",
            invalid.len(),
            files.len()
        ))
        .into());
    }
    Ok(ExitCode::SUCCESS)
}

/// Reports a run stopped by `signal` (the study it stopped, if one was running, those not
/// started and the invalid ones) with the command that resumes it; the exit code a shell
/// expects.
fn interrupted(
    signal: i32,
    not_started: &[Study],
    stopped: Option<(&Study, &RunFailure)>,
    invalid: &[String],
) -> ExitCode {
    for error in invalid {
        eprintln!("error: {error}");
    }
    if let Some((study, e)) = stopped {
        eprintln!("{}: {e}", study.name);
    } else {
        eprintln!("interrupted by {}", run::signal_name(signal));
    }
    let rest: Vec<&str> = not_started.iter().filter(|s| !s.manual).map(|s| s.name.as_str()).collect();
    if !rest.is_empty() {
        eprintln!("not started: {}", rest.join(", "));
    }
    eprintln!("resume with: {}", super::signals::resume_command());
    ExitCode::from(super::signals::exit_code(signal))
}

fn print_summary(study: &Study, s: &RunSummary) {
    let dir = s.dir.root().display();
    if s.up_to_date {
        println!("{}: up to date, {} points in {dir}/ (use --force to recompute)", study.name, s.points_done);
        print_indices(study, &s.indices);
        return;
    }
    let rate = s.computed as f64 / s.elapsed.as_secs_f64().max(1e-9);
    let shard = if s.shard == Shard::ALL { String::new() } else { format!(" (shard {})", s.shard) };
    println!(
        "{}{shard}: {} points computed in {} ({:.0} points/s, {} thread{}){}; {} of {} points in {dir}/",
        study.name,
        s.computed,
        human_seconds(s.elapsed.as_secs_f64()),
        rate,
        s.threads,
        if s.threads == 1 { "" } else { "s" },
        if s.kept > 0 { format!(", {} kept from before", s.kept) } else { String::new() },
        s.points_done,
        s.points
    );
    let counts: Vec<String> = s.status_counts.iter().map(|(k, v)| format!("{k}: {v}")).collect();
    println!("  status  {}", counts.join(", "));
    match run::summary_table(study, &s.dir, run::SUMMARY_ROWS) {
        Ok(table) if !table.rows.is_empty() => {
            if let Some(by) = &study.output.summary_sort {
                println!("  the {} ok rows with the least {by}:", table.rows.len());
            }
            for line in table.render().lines() {
                println!("  {line}");
            }
        }
        Ok(_) => {}
        Err(e) => eprintln!("  (cannot read the summary back: {e})"),
    }
    print_indices(study, &s.indices);
}

/// The Sobol' indices on the terminal.
fn print_indices(study: &Study, rows: &[run::analyze::sensitivity::IndexRow]) {
    let table = run::indices_table(study, rows);
    if table.rows.is_empty() {
        return;
    }
    let groups = rows.iter().map(|r| r.group).max().unwrap_or(0) + 1;
    let which = if groups > 1 { format!(" at the first of {groups} points of the other axes") } else { String::new() };
    println!("  Sobol' indices (95 % half-widths){which}, sensitivity/indices.parquet:");
    for line in table.render().lines() {
        println!("  {line}");
    }
}

/// Draws the study's plots once its dataset is complete; a failure is reported, not fatal.
fn draw_plots(study: &Study, s: &RunSummary) {
    if study.plot_names().is_empty() || s.points_done != s.points {
        return;
    }
    match ridestudy::plot::draw_noted(study, &s.dir) {
        Ok((files, notes)) => {
            let stems: Vec<String> = files
                .iter()
                .filter(|f| f.extension().is_some_and(|e| e == "png"))
                .filter_map(|f| f.file_stem().map(|s| s.to_string_lossy().into_owned()))
                .collect();
            let shown = if stems.len() > 4 {
                format!("{}, … ({} in all)", stems[..4].join(", "), stems.len())
            } else {
                stems.join(", ")
            };
            println!("  plots (PNG and SVG) in {}/: {shown}", s.dir.plots().display());
            for note in notes {
                println!("  plot note: {note}");
            }
        }
        Err(e) => eprintln!("  plots: not drawn: {e}"),
    }
}

/// Writes the study's report page once its dataset is complete, after its plots; a failure
/// is reported, not fatal.
fn write_report(study: &Study, s: &RunSummary) {
    if s.points_done != s.points {
        return;
    }
    match ridestudy::report::write_report(study, &s.dir) {
        Ok(path) => println!("  report: {}", path.display()),
        Err(e) => eprintln!("  report: not written: {e}"),
    }
}

/// `ridestudy check`.
pub fn check(path: &Path) -> Result<ExitCode> {
    let study = Study::load(path)?;
    println!("{} ({}): {}", study.name, study.model, study.description);
    println!("points: {}{}", study.points(), if study.manual { " (manual: skipped by folder runs)" } else { "" });
    let mut dims: Vec<String> = study
        .dims
        .iter()
        .map(|dim| dim.iter().map(|&a| describe_axis(&study, a)).collect::<Vec<_>>().join(" zipped with "))
        .collect();
    if let Some(sample) = &study.sample {
        dims.insert(sample.place, describe_sample(sample));
    }
    for (d, line) in dims.iter().enumerate() {
        println!("  dimension {}: {line}", d + 1);
    }
    let parts = Parts::new(study.points(), run::max_part_points(&study));
    println!("parts: {} of up to {} points (the unit of writing, resuming and sharding)", parts.count(), parts.size());
    if study.time.is_some() {
        println!("time domain: {}", run::time_description(&study));
    } else if study.road.is_some() {
        println!("road statistics: {}", run::method_description(&study));
    }
    for note in &study.notes {
        println!("note: {note}");
    }
    let schema = study.table();
    println!("outputs: {}", schema.output_names().join(", "));
    if let Some((lo, hi, n)) = study.output.frf {
        println!("frequency responses: {n} frequencies over {lo}-{hi} Hz (frf/)");
    }
    let plots = study.plot_names();
    if !plots.is_empty() {
        println!("plots: {}", plots.join(", "));
    }
    let more: Vec<&str> = ridestudy::study::PlotKind::suited(&study)
        .into_iter()
        .filter(|k| !study.output.plots.contains(k))
        .map(|k| k.name())
        .collect();
    if !more.is_empty() {
        println!("  it could also draw: {}", more.join(", "));
    }
    let grid = Grid::new(&study);
    let centre = study.first_point();
    if let Some(opt) = &study.optimize {
        let sense = if opt.maximize { "maximise" } else { "minimise" };
        println!("optimisation: {sense} {} per point of the axes", opt.objective_name);
        for v in &opt.vary {
            let scale = if ridestudy::numeric::constrained::Variable::new(v.lo, v.hi).log { ", log scale" } else { "" };
            println!("  vary {} in [{}, {}] {}{scale}", v.name, v.lo, v.hi, study.model.inputs()[v.input].unit);
        }
        for c in &opt.subject_to {
            println!("  subject to {c}");
        }
        if let Some(p) = &opt.pareto {
            println!("  trade-off curve: {} points against {} (pareto_index, pareto_epsilon)", p.points, p.name);
        }
        println!("  {} starts of up to {} evaluations each", opt.starts, opt.max_evaluations);
        let restarts = ridestudy::numeric::constrained::Settings::default().restarts;
        println!(
            "  then, while no start has converged, up to {restarts} restarts from the best design so far (each of up to {} evaluations, in a trust region of {} of the box)",
            opt.max_evaluations,
            ridestudy::numeric::constrained::RESTART_RADIUS
        );
    }
    let shown = study.grid_points().min(3);
    let note = if study.optimize.is_some() { " (design inputs at the centre of their box)" } else { "" };
    println!("first {shown} points, resolved{note}:");
    for p in 0..shown {
        let mut v = [f64::NAN; MAX_INPUTS];
        grid.fill(p, &mut v);
        for vary in study.optimize.iter().flat_map(|o| &o.vary) {
            v[vary.input] = centre[vary.input];
        }
        let resolved = study.model.resolve(&mut v);
        let cells: Vec<String> = schema
            .inputs
            .iter()
            .map(|&i| format!("{}={}", study.model.inputs()[i].name, input_text(&study, i, v[i])))
            .collect();
        println!(
            "  {p}: {}{}",
            cells.join(" "),
            resolved.err().map(|e| format!("  [status: {}]", e.message)).unwrap_or_default()
        );
    }
    let preview = run::preview_statuses(&study, 0).context("evaluating the preview of the statuses")?;
    print!("{}", preview.render());
    for note in &preview.notes {
        println!("note: {note}");
    }
    if preview.all_fail() {
        let counts = failure_counts(&preview.counts);
        let first = preview.first.clone().unwrap_or_default();
        if preview.whole() {
            bail!("every one of the {} points fails ({counts}): the run would fail; point 0: {first}", preview.points);
        }
        println!(
            "note: every one of the {} points evaluated fails ({counts}): the run will most likely fail; point 0: {first}",
            preview.evaluated
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// Failing statuses counted by their kind (the text before the first `:`): `10 over-determined`.
fn failure_counts(counts: &std::collections::BTreeMap<String, u64>) -> String {
    let mut kinds: Vec<(String, u64)> = Vec::new();
    for (status, &n) in counts {
        let kind = status.split(':').next().unwrap_or(status).trim().to_string();
        match kinds.iter_mut().find(|k| k.0 == kind) {
            Some(k) => k.1 += n,
            None => kinds.push((kind, n)),
        }
    }
    kinds.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    kinds.iter().map(|(k, n)| format!("{n} {k}")).collect::<Vec<_>>().join(", ")
}

fn input_text(study: &Study, i: usize, v: f64) -> String {
    match study.input_kind(i) {
        Kind::Label(labels) if !v.is_nan() => labels[v as usize].to_string(),
        _ => run::format_number(v),
    }
}

fn describe_sample(sample: &ridestudy::study::Sample) -> String {
    use ridestudy::numeric::sample::Method;
    let method = match sample.method {
        Method::Sobol => "scrambled Sobol'",
        Method::Lhs => "Latin hypercube",
        Method::Random => "random",
    };
    let inputs: Vec<String> = sample
        .inputs
        .iter()
        .map(|s| {
            let (lo, hi) = s.distribution.bounds();
            let form = if s.distribution.is_log() { "log_uniform" } else { "uniform" };
            format!("{} {form}({lo}, {hi})", s.name)
        })
        .collect();
    let design = match &sample.sensitivity {
        Some(_) => format!(
            "; Saltelli design, {} rows per sample ({})",
            sample.rows_per_sample(),
            sample.blocks.iter().map(|b| b.to_string()).collect::<Vec<_>>().join(", ")
        ),
        None => String::new(),
    };
    format!("{} {method} samples (seed {}) of {}{design}", sample.n, sample.seed, inputs.join(", "))
}

fn describe_axis(study: &Study, a: usize) -> String {
    let axis = &study.axes[a];
    let form = match &axis.values {
        AxisValues::List(v) if v.len() <= 6 => {
            format!("{:?}", v.iter().map(|&x| input_text(study, axis.input, x)).collect::<Vec<_>>())
        }
        AxisValues::List(v) => format!("{} values", v.len()),
        AxisValues::Linspace { a, b, n } => format!("linspace({a}, {b}, {n})"),
        AxisValues::Logspace { a, b, n } => format!("logspace({a}, {b}, {n})"),
    };
    format!("{} {form}", axis.name)
}

/// `ridestudy list`.
pub fn list(dir: &Path) -> Result<ExitCode> {
    let files = study_files(dir)?;
    let mut rows = Vec::new();
    for file in files {
        match Study::load(&file) {
            Ok(s) => rows.push((s.name.clone(), s.model.to_string(), s.points(), s.manual, s.description.clone())),
            Err(e) => eprintln!("{}: invalid: {e}", file.display()),
        }
    }
    let width = rows.iter().map(|r| r.0.len()).max().unwrap_or(4);
    for (name, model, points, manual, description) in rows {
        let flag = if manual { " (manual)" } else { "" };
        println!("{name:width$}  {model:11}  {points:>12} points{flag}  {description}");
    }
    Ok(ExitCode::SUCCESS)
}

/// What a model needs of one input, read off the model's own rules ([`needs`]).
#[derive(Clone, Debug, PartialEq)]
enum Need {
    /// Required (`road`: only with a `[road]`).
    Required { road: bool },
    /// One of the keys of a rule that any one of them satisfies.
    OneOf { road: bool, keys: Vec<&'static str> },
    /// One of the keys of a rule that takes several of them (the rule says which).
    Rule { road: bool, keys: Vec<&'static str> },
    /// Not given, it takes this value.
    Default(String),
    /// Not needed.
    Optional,
}

impl std::fmt::Display for Need {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let road = |r: bool| if r { " with a [road]" } else { "" };
        match self {
            Need::Required { road: r } => write!(f, "required{}", road(*r)),
            Need::OneOf { road: r, keys } => write!(f, "one of {}{}", keys.join(", "), road(*r)),
            Need::Rule { road: r, keys } => write!(f, "a rule of {}{} (below)", keys.join(", "), road(*r)),
            Need::Default(v) => write!(f, "default {v}"),
            Need::Optional => f.write_str("optional"),
        }
    }
}

/// A rule of a model that takes several keys: its keys, its message, whether with a road.
struct Rule {
    keys: Vec<&'static str>,
    message: String,
    road: bool,
}

/// Each input's need, found by running the model's resolution rules (the ones the validator
/// runs on a study's keys) on placeholders: starting from no key, each rule that refuses names
/// the keys that would satisfy it, and its first key not yet given is given until the rules
/// accept, first without a road, then with one. A rule all of whose keys had to be given
/// requires each; one that one key satisfied takes any one of them. An input left out of
/// every rule whose resolved value is the same whatever the placeholders is a default.
fn needs(spec: &ridestudy::models::ModelSpec) -> (Vec<Need>, Vec<Rule>) {
    use ridestudy::table::Mode;
    let n = spec.inputs.len();
    let index = |name: &str| spec.inputs.iter().position(|i| i.name == name);
    let placeholders = |given: &[bool], scale: f64| {
        let mut v = [f64::NAN; MAX_INPUTS];
        for (i, input) in spec.inputs.iter().enumerate().filter(|(i, _)| given[*i]) {
            v[i] = match input.kind {
                Kind::Label(_) | Kind::OwnLabel | Kind::Named => 0.0,
                _ => scale * (1.0 + 0.01 * i as f64),
            };
        }
        v
    };
    let mut given = vec![false; n];
    let mut rules: Vec<Rule> = Vec::new();
    for road in [false, true] {
        for _ in 0..=n {
            let mut v = placeholders(&given, 1.0);
            let Err(e) = (spec.resolve)(&mut v, Mode::Structure { road }) else { break };
            let keys: Vec<usize> = e.keys.iter().filter_map(|k| index(k)).collect();
            let Some(&next) = keys.iter().find(|&&k| !given[k]) else { break };
            if keys.len() != e.keys.len() {
                break;
            }
            given[next] = true;
            if !rules.iter().any(|r| r.keys == e.keys) {
                let message = e.message.trim_start_matches("under-determined: ").to_string();
                rules.push(Rule { keys: e.keys.clone(), message, road });
            }
        }
    }
    let mut need = vec![Need::Optional; n];
    for rule in &rules {
        let taken = rule.keys.iter().filter(|k| index(k).is_some_and(|i| given[i])).count();
        for k in rule.keys.iter().filter_map(|k| index(k)) {
            if need[k] == Need::Optional {
                need[k] = match taken {
                    _ if taken == rule.keys.len() => Need::Required { road: rule.road },
                    1 => Need::OneOf { road: rule.road, keys: rule.keys.clone() },
                    _ => Need::Rule { road: rule.road, keys: rule.keys.clone() },
                };
            }
        }
    }
    let (mut a, mut b) = (placeholders(&given, 1.0), placeholders(&given, 2.0));
    let resolved = (spec.resolve)(&mut a, Mode::Point).is_ok() && (spec.resolve)(&mut b, Mode::Point).is_ok();
    for (i, input) in spec.inputs.iter().enumerate() {
        if need[i] != Need::Optional || given[i] {
            continue;
        }
        if input.kind == Kind::OwnLabel {
            need[i] = Need::Default(ridestudy::models::network::DEFAULT_LAYOUT.to_string());
        } else if resolved && a[i].is_finite() && a[i] == b[i] {
            need[i] = Need::Default(match input.kind {
                Kind::Label(labels) => labels.get(a[i] as usize).map_or(String::new(), |l| l.to_string()),
                _ => run::format_number(a[i]),
            });
        }
    }
    // a rule that requires each of its keys says no more than `required`
    rules.retain(|r| r.keys.iter().any(|k| index(k).is_some_and(|i| !matches!(need[i], Need::Required { .. }))));
    (need, rules)
}

/// One line of an input: name, unit, need, doc.
fn input_line(input: &ridestudy::table::InputSpec, need: &Need, width: usize) -> String {
    let unit = if input.unit.is_empty() { String::new() } else { format!("[{}]", input.unit) };
    format!("  {:<width$} {:<10} {:<36} {}", input.name, unit, need.to_string(), input.doc)
}

/// The rules that take several keys.
fn print_rules(rules: &[Rule]) {
    if !rules.is_empty() {
        println!("\nrules of several keys:");
    }
    for rule in rules {
        println!("  {}{}", rule.message, if rule.road { " (with a [road])" } else { "" });
    }
}

/// `ridestudy model`: a model's inputs (with what it needs of each) and outputs, read from
/// its specification and its rules.
pub fn model(name: Option<&str>) -> Result<ExitCode> {
    use ridestudy::models::ModelKind;
    let models: Vec<ModelKind> = match name {
        None => ModelKind::ALL.to_vec(),
        Some(name) => match ModelKind::parse(name) {
            Some(m) => vec![m],
            None => {
                let names: Vec<&str> = ModelKind::ALL.iter().map(|m| m.name()).collect();
                return Err(UsageError(format!("unknown model `{name}`; the models are {}", names.join(", "))).into());
            }
        },
    };
    for (n, m) in models.into_iter().enumerate() {
        let spec = m.spec();
        if n > 0 {
            println!();
        }
        println!("{}: {}", spec.name, spec.doc);
        println!("\ninputs ([fixed], [axes], or [road] for the road's), with what the model needs of each:");
        let (need, rules) = needs(spec);
        for (i, input) in spec.inputs.iter().enumerate() {
            println!("{}", input_line(input, &need[i], 14));
        }
        print_rules(&rules);
        println!("\noutputs (* on request in [output] columns, R with a [road]):");
        for c in spec.outputs {
            let unit = if c.unit.is_empty() { String::new() } else { format!("[{}]", c.unit) };
            let flags = format!("{}{}", if c.on_request { "*" } else { "" }, if c.needs_road { "R" } else { "" });
            println!("  {:<22} {:<2} {:<10} {}", c.name, flags, unit, c.doc);
        }
        if !spec.frf.is_empty() {
            let names: Vec<&str> = spec.frf.iter().map(|f| f.name).collect();
            println!("\nfrequency-response columns ([output] frf = true): f, {}", names.join(", "));
        }
        if let Some(time) = m.in_time() {
            let time_spec = time.spec();
            let (need, _) = needs(time_spec);
            println!("\nin the time domain (a study with [time]), also the nonlinear elements:");
            for (i, input) in time_spec.inputs.iter().enumerate().skip(spec.inputs.len()) {
                println!("{}", input_line(input, &need[i], 18));
            }
            println!("and instead of the outputs above (* on request):");
            for c in time_spec.outputs {
                let unit = if c.unit.is_empty() { String::new() } else { format!("[{}]", c.unit) };
                println!("  {:<22} {:<2} {:<10} {}", c.name, if c.on_request { "*" } else { "" }, unit, c.doc);
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// `ridestudy keys`: every table of a study file and its keys, from the list the validator
/// takes them from ([`ridestudy::study::keys`]).
pub fn keys() -> Result<ExitCode> {
    use ridestudy::study::keys::TABLES;
    let width = |f: fn(&ridestudy::study::keys::Key) -> &str, most: usize| {
        TABLES.iter().flat_map(|t| t.keys).map(|k| f(k).chars().count()).max().unwrap_or(0).min(most)
    };
    let (wk, wt, wd, wu) =
        (width(|k| k.key, 16), width(|k| k.kind, 22), width(|k| k.default, 22), width(|k| k.unit, 10));
    println!("The tables of a study file and their keys (docs/manual.md, section 6, explains each):");
    println!("  {:<wk$} {:<wt$} {:<wd$} {:<wu$} what it is; an example", "key", "type", "default", "unit");
    for t in TABLES {
        println!("\n{}: {}", t.name, t.doc);
        for k in t.keys {
            let unit = if k.unit.is_empty() { "-" } else { k.unit };
            println!("  {:<wk$} {:<wt$} {:<wd$} {:<wu$} {}; {}", k.key, k.kind, k.default, unit, k.doc, k.example);
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// `ridestudy status`.
pub fn status(dir: &Path, verify: bool) -> Result<ExitCode> {
    let depth = if verify { ridestudy::sink::verify::Depth::Full } else { ridestudy::sink::verify::Depth::Quick };
    let report = run::dataset_status(dir, depth)?;
    print!("{}", report.render());
    Ok(if report.complete() { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

/// `ridestudy analyze`: the steps that need every row (the `pareto` column, the Sobol'
/// indices) of a complete folder, with the manifest's study or the one given; then the plots
/// again. A signal stops it between parts (exit 130 or 143), the step left due.
pub fn analyze(dir: &Path, study_file: Option<&Path>) -> Result<ExitCode> {
    let out = ridestudy::sink::OutputDir::existing(dir);
    // a folder that needs a repair or the right study: the command line's to fix
    let study = run::folder_study(&out, study_file).map_err(|e| match e {
        RunFailure::Refused(why) => anyhow::Error::new(UsageError(why)),
        e => e.into(),
    })?;
    if run::analyze::steps_of(&study).is_empty() {
        println!(
            "{}: nothing to analyze (the study asks for no `[output] pareto` column and no [sensitivity])",
            dir.display()
        );
        return Ok(ExitCode::SUCCESS);
    }
    super::signals::install();
    let done = match run::analyze_folder(&study, &out) {
        Ok(done) => done,
        Err(e @ RunFailure::Interrupted { signal, .. }) => {
            eprintln!("{e}");
            eprintln!("finish it with: {}", super::signals::command_line());
            return Ok(ExitCode::from(super::signals::exit_code(signal)));
        }
        Err(e) => return Err(e.into()),
    };
    if let Some(on) = done.pareto {
        println!("pareto: {on} of {} rows are on their group's front", study.points());
    }
    if let Some(rows) = &done.indices {
        print_indices(&study, rows);
        println!("{}", out.sensitivity().join(run::analyze::sensitivity::INDICES).display());
    }
    for file in ridestudy::plot::draw(&study, &out)? {
        println!("{}", file.display());
    }
    println!("{}", ridestudy::report::write_report(&study, &out)?.display());
    Ok(ExitCode::SUCCESS)
}

/// `ridestudy plot`.
pub fn plot(dir: &Path) -> Result<ExitCode> {
    let study = ridestudy::plot::study_of(dir)?;
    let out = ridestudy::sink::OutputDir::existing(dir);
    let (written, notes) = ridestudy::plot::draw_noted(&study, &out)?;
    if written.is_empty() {
        println!("{}: the study asks for no plots (name some in `[output] plots`)", dir.display());
    }
    for file in written {
        println!("{}", file.display());
    }
    // what a plot could not show as asked, as `run` says it
    for note in notes {
        println!("plot note: {note}");
    }
    // the page, after the plots it shows
    println!("{}", ridestudy::report::write_report(&study, &out)?.display());
    Ok(ExitCode::SUCCESS)
}

/// The cluster's MaxArraySize from `scontrol show config`, if scontrol answers.
fn cluster_max_array_size() -> Option<u64> {
    let out = std::process::Command::new("scontrol").args(["show", "config"]).output().ok()?;
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().find(|l| l.trim_start().starts_with("MaxArraySize"))?;
    line.split('=').nth(1)?.trim().parse().ok()
}

/// `ridestudy slurm`.
pub fn slurm(args: &SlurmArgs) -> Result<ExitCode> {
    use ridestudy::slurm::{ArraySpec, DEFAULT_MAX_ARRAY_SIZE, idle_tasks, sbatch_scripts, slurm_dir};
    if args.tasks == 0 {
        return Err(UsageError("--tasks must be at least 1".into()).into());
    }
    if args.max_array_size == Some(0) || args.throttle == Some(0) {
        return Err(UsageError("--max-array-size and --throttle must be at least 1".into()).into());
    }
    let study = Study::load(&args.study)?;
    let binary = std::env::current_exe().and_then(|p| p.canonicalize()).context("locating the ridestudy binary")?;
    let study_file = args.study.canonicalize().with_context(|| format!("resolving {}", args.study.display()))?;
    std::fs::create_dir_all(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
    let out_base = args.out.canonicalize().with_context(|| format!("resolving {}", args.out.display()))?;
    let dir = slurm_dir(&out_base, &study);
    std::fs::create_dir_all(dir.join("logs")).with_context(|| format!("creating {}", dir.display()))?;
    let max_array_size = args.max_array_size.or_else(cluster_max_array_size).unwrap_or(DEFAULT_MAX_ARRAY_SIZE);
    let spec = ArraySpec {
        binary,
        study_file,
        out_base,
        tasks: args.tasks,
        partition: args.partition.clone(),
        time: args.time.clone(),
        cpus_per_task: args.cpus_per_task,
        max_array_size,
        throttle: args.throttle,
    };
    if let Some(warning) = idle_tasks(&study, args.tasks) {
        eprintln!("warning: {warning}");
    }
    let arrays = sbatch_scripts(&study, &spec);
    if arrays.len() > 1 {
        eprintln!(
            "note: {} tasks exceed MaxArraySize {max_array_size}: {} job arrays, each running a range of the shards (submit them all)",
            args.tasks,
            arrays.len()
        );
    }
    let mut paths = Vec::new();
    for array in &arrays {
        let path = dir.join(&array.file);
        std::fs::write(&path, &array.text).with_context(|| format!("writing {}", path.display()))?;
        println!(
            "wrote {} (shards {}..{} of {})",
            path.display(),
            array.first,
            array.first + array.tasks - 1,
            args.tasks
        );
        paths.push(path);
    }
    if !args.submit {
        let files: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
        println!("submit with: {}", files.iter().map(|f| format!("sbatch {f}")).collect::<Vec<_>>().join(" && "));
        return Ok(ExitCode::SUCCESS);
    }
    for path in &paths {
        let out = std::process::Command::new("sbatch")
            .arg("--parsable")
            .arg(path)
            .output()
            .context("running sbatch (is this a Slurm login node with sbatch on PATH?)")?;
        if !out.status.success() {
            bail!("sbatch refused {}: {}", path.display(), String::from_utf8_lossy(&out.stderr).trim());
        }
        let id = String::from_utf8_lossy(&out.stdout).trim().split(';').next().unwrap_or("").to_string();
        println!("submitted job array {id} ({}); follow it with: squeue -j {id}", path.display());
    }
    println!("check with: ridestudy status {}", spec.out_base.join(&study.name).display());
    Ok(ExitCode::SUCCESS)
}

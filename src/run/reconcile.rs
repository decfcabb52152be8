//! What a run finds in its folder: whether it belongs to this study, whether it holds what
//! its manifest records ([`crate::sink::verify`]), and, for a resuming run, the repair of
//! what does not belong.

use super::{RunFailure, RunObserver, RunOptions, analyze};
use crate::points::Parts;
use crate::sink::{Manifest, OutputDir, PartRecord, verify};
use crate::study::Study;
use std::collections::BTreeMap;

/// Checks that the folder belongs to this study and holds what its manifest records
/// ([`crate::sink::verify`]: quick, or full with `--resume`), brings the manifest up to date
/// with the study (its text, its steps) and returns the parts recorded as complete. A
/// resuming run repairs what the check found: a part killed between its rename and its
/// record is adopted when it is whole and this study's, anything else that does not belong is
/// moved to `rejected/` and its part computed again; any other run refuses, naming the files.
pub(super) fn reconcile(
    study: &Study,
    dir: &OutputDir,
    parts: &Parts,
    opts: &RunOptions,
    observer: &mut dyn RunObserver,
) -> Result<BTreeMap<u64, PartRecord>, RunFailure> {
    let hash = study.hash();
    if let Some(m) = Manifest::read(dir)? {
        let same = m.study_hash == hash && m.ridestudy == env!("CARGO_PKG_VERSION") && m.part_size == parts.size();
        if !same && !opts.force {
            let what = if m.study_hash != hash {
                "a different study (or different settings of it)"
            } else {
                "another ridestudy version"
            };
            return Err(RunFailure::Refused(format!(
                "{} holds results of {what} (manifest hash {}, this study {hash}); use --force to replace them, or --out to write elsewhere",
                dir.root().display(),
                m.study_hash
            )));
        }
        if !same {
            dir.clear()?;
        }
    } else if !OutputDir::parts_present(&dir.results()).is_empty() && !opts.force {
        return Err(RunFailure::Refused(format!(
            "{} holds part files but no manifest; use --force to replace them, or --out to write elsewhere",
            dir.root().display()
        )));
    }
    if opts.force && !opts.resume {
        dir.clear()?;
    }
    let m = Manifest::update(dir, |m| {
        m.ridestudy = env!("CARGO_PKG_VERSION").into();
        m.study = study.name.clone();
        m.model = study.model.name().into();
        m.study_hash = hash.clone();
        m.study_text = study.text.clone();
        m.study_file = std::path::absolute(&study.path).unwrap_or_else(|_| study.path.clone()).display().to_string();
        m.points = study.points();
        m.part_size = parts.size();
        m.parts = parts.count();
        m.frf = study.output.frf.is_some();
        m.second = if study.output.frf.is_some() { study.table().second.dir.to_string() } else { String::new() };
        analyze::plan_steps(study, m);
        Ok(())
    })?;
    let depth = if opts.resume { verify::Depth::Full } else { verify::Depth::Quick };
    let report = verify::check(dir, &m, depth)?;
    let problems: Vec<&verify::Problem> = report.problems.iter().filter(|p| !verify::in_flight(dir, &m, p)).collect();
    if !problems.is_empty() {
        if !opts.resume {
            let shown: String = problems.iter().take(verify::SHOWN).map(|p| format!("\n  {p}")).collect();
            return Err(RunFailure::Refused(format!(
                "{} holds files its manifest does not vouch for:{shown}\n  run again with --resume to move them to {}/ and compute their parts again (or --force to start over)",
                dir.root().display(),
                dir.rejected().display()
            )));
        }
        repair(study, dir, parts, &m, &problems, observer)?;
    }
    let m = Manifest::read(dir)?.unwrap_or_default();
    Ok(m.parts_done)
}

/// Repairs the folder: adopts the whole parts of this study the manifest missed, moves every
/// other problem file to `rejected/` and drops its record, so that its part is computed again.
fn repair(
    study: &Study,
    dir: &OutputDir,
    parts: &Parts,
    m: &Manifest,
    problems: &[&verify::Problem],
    observer: &mut dyn RunObserver,
) -> Result<(), RunFailure> {
    // first the parts to adopt, then everything else but their second-table files
    let mut adopted = BTreeMap::new();
    for problem in problems {
        if let verify::Problem::Unlisted { part: Some(j), path, .. } = problem
            && path.parent() == Some(dir.results().as_path())
            && let Some(record) = adoptable(study, dir, parts, m, *j)
        {
            observer
                .note(&format!("{}: adopted (a whole part of this study, written but not recorded)", path.display()));
            adopted.insert(*j, record);
        }
    }
    let mut dropped = Vec::new();
    for problem in problems {
        let path = problem.path();
        if let verify::Problem::Unlisted { part: Some(j), .. } = problem
            && adopted
                .get(j)
                .is_some_and(|r: &PartRecord| path.parent() == Some(dir.results().as_path()) || r.second.is_some())
        {
            continue;
        }
        if path.exists() {
            let to = dir.reject(path)?;
            observer.note(&format!("{problem}: moved to {}", to.display()));
        } else {
            observer.note(&format!("{problem}: computed again"));
        }
        dropped.extend(problem.recorded_part());
    }
    Manifest::update(dir, |m| {
        for j in &dropped {
            m.parts_done.remove(j);
        }
        if !dropped.is_empty() {
            m.steps_undone();
        }
        for (j, record) in std::mem::take(&mut adopted) {
            m.parts_done.insert(j, record);
            m.steps_undone();
        }
        Ok(())
    })?;
    Ok(())
}

/// The record of an unrecorded results part, when it is a whole part of this study: its
/// footer names this study and this part, it has the part's rows, its points are the part's,
/// its status column reads, and its second-table file (when the study writes one for every
/// point) is there and whole too.
fn adoptable(study: &Study, dir: &OutputDir, parts: &Parts, m: &Manifest, j: u64) -> Option<PartRecord> {
    let part = (j < parts.count()).then(|| parts.part(j))?;
    let path = OutputDir::part_file(&dir.results(), j);
    let footer = verify::Footer::read(&path).ok()?;
    if footer.study_hash != m.study_hash || footer.part != Some(j) || footer.rows != part.len() {
        return None;
    }
    let points = crate::sink::read_points(&path).ok()?;
    if !points.iter().copied().eq(part.start..part.end) {
        return None;
    }
    let mut record = PartRecord::default();
    for s in crate::sink::read_statuses(&path).ok()? {
        record.rows += 1;
        *record.status.entry(s).or_default() += 1;
    }
    record.file = Some(verify::record_of(&path, part.len()).ok()?);
    if !m.second.is_empty() {
        let second = OutputDir::part_file(&dir.root().join(&m.second), j);
        match verify::Footer::read(&second) {
            Ok(f) if f.study_hash == m.study_hash && f.part == Some(j) => {
                record.second = Some(verify::record_of(&second, f.rows).ok()?);
            }
            _ if study.table().second.every_point => return None,
            _ => {}
        }
    }
    Some(record)
}

//! `lines`: chosen columns (`{ lines = [...] }`, or the model's headline columns) against the
//! first swept axis, a panel each, a line per value of the second swept axis (at most
//! eight), the other swept axes at their first value; rows that are not ok ringed red. The
//! plot of a sweep over speed, or over any one input, whatever the model.

use super::optimum::{OptimumPlot, Panel, groups};
use super::sweep::Sweep;
use super::{PlotError, Plots, label};
use crate::plot::figure::save;
use std::path::PathBuf;

/// Draws `lines`.
pub(crate) fn draw(p: &Plots) -> Result<Vec<PathBuf>, PlotError> {
    let study = p.study;
    let swept: Vec<usize> = (0..study.dims.len()).filter(|&d| study.axes[study.dims[d][0]].values.len() > 1).collect();
    let Some(&xd) = swept.first() else {
        return Err(p.unsuitable("lines", "it needs a swept axis".into()));
    };
    let names: Vec<&str> = if study.output.lines.is_empty() {
        let computed = |n: &&str| study.output.columns.iter().any(|&c| study.model.outputs()[c].name == *n);
        study.model.spec().headline.iter().copied().filter(computed).collect()
    } else {
        study.output.lines.iter().map(|&c| study.model.outputs()[c].name).collect()
    };
    let t = p.results(&[&["status"][..], &names].concat())?;
    let points = t.points();
    let sweep = Sweep::new(study, xd);
    let group_dim = swept.get(1).copied();
    let groups = groups(study, group_dim);
    let mut panels = Vec::new();
    for name in &names {
        let v = t.require("lines", name, "add it to [output] columns")?;
        let mut lines = vec![Vec::new(); groups.len()];
        let mut failed = Vec::new();
        for i in 0..t.rows {
            let idx = p.dim_indices(points[i]);
            let others_first = swept.iter().all(|&d| d == xd || Some(d) == group_dim || idx[d] == 0);
            let g = group_dim.map_or(0, |g| idx[g]);
            if !others_first || g >= groups.len() {
                continue;
            }
            let point = (sweep.centre(idx[xd]), v[i]);
            if t.ok(i) && v[i].is_finite() {
                lines[g].push(point);
            } else if v[i].is_finite() {
                failed.push(point);
            }
        }
        for line in &mut lines {
            line.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        panels.push(Panel {
            name: name.to_string(),
            unit: t.unit(name).to_string(),
            lines,
            failed,
            unconverged: Vec::new(),
            bound: None,
            span: None,
        });
    }
    let description = label::sentence(&study.description);
    let fig = OptimumPlot {
        title: format!("{}: against {}", study.name, label::symbol(sweep.name)),
        subtitle: format!("{description}{}Black rings: rows not ok.", if description.is_empty() { "" } else { " " }),
        sweep,
        groups,
        panels,
    };
    save(&fig, &p.plots_dir()?, "lines")
}

//! The grid's shape: dimensions (zip groups) and the number of points.

use super::*;

impl Validator<'_> {
    /// The grid's dimensions: each axis alone, or with the axes of its zip group. A name
    /// that is no axis is refused (and left out of its group); an axis whose values were
    /// refused (`broken`) is left out without a word (its length is unknown).
    pub(super) fn dims(&self, raw: &RawStudy, axes: &[Axis], sampled: &[&str], broken: &[&str]) -> Vec<Vec<usize>> {
        let mut group_of: Vec<Option<usize>> = vec![None; axes.len()];
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let zip = raw.grid.as_ref().and_then(|g| g.get_ref().zip.as_ref());
        for group in zip.map(|z| z.get_ref().as_slice()).unwrap_or_default() {
            let mut members = Vec::new();
            for name in group {
                if let Some(Some(a)) = self.kept(self.zip_member(name, axes, sampled, broken, &group_of)) {
                    group_of[a] = Some(groups.len());
                    members.push(a);
                }
            }
            if let Some(&first) = members.first() {
                let n = axes[first].values.len();
                if let Some(&bad) = members.iter().find(|&&m| axes[m].values.len() != n) {
                    self.keep(self.err(
                        zip.expect("a zip").span(),
                        "grid.zip",
                        format!(
                            "`{}` has {} values but `{}` has {n}",
                            axes[bad].name,
                            axes[bad].values.len(),
                            axes[first].name
                        ),
                        "axes zipped together need equal lengths",
                    ));
                }
            }
            members.sort_unstable();
            groups.push(members);
        }
        // Each dimension sits at the place of its first member, in file order.
        let mut dims = Vec::new();
        for (a, group) in group_of.iter().enumerate() {
            match group {
                None => dims.push(vec![a]),
                Some(g) if groups[*g].first() == Some(&a) => dims.push(groups[*g].clone()),
                Some(_) => {}
            }
        }
        dims
    }

    /// The axis a zip group names (`None`: an axis whose values were refused).
    fn zip_member(
        &self,
        name: &Spanned<String>,
        axes: &[Axis],
        sampled: &[&str],
        broken: &[&str],
        group_of: &[Option<usize>],
    ) -> Result<Option<usize>, StudyError> {
        let Some(a) = axes.iter().position(|a| a.name == name.get_ref()) else {
            if broken.contains(&name.get_ref().as_str()) || self.refused("axes") {
                return Ok(None);
            }
            if sampled.contains(&name.get_ref().as_str()) {
                return self.err(
                    name.span(),
                    "grid.zip",
                    format!("`{}` is a distribution axis", echo::short(name.get_ref())),
                    "the distribution axes advance together already (one sample group): zip only list axes",
                );
            }
            return self.err(
                name.span(),
                "grid.zip",
                format!("`{}` is not an axis", echo::short(name.get_ref())),
                "zip groups list names from [axes]",
            );
        };
        if group_of[a].is_some() {
            return self.err(
                name.span(),
                "grid.zip",
                format!("`{}` is in two zip groups", echo::short(name.get_ref())),
                "put each axis in at most one group",
            );
        }
        Ok(Some(a))
    }

    /// The study's points, every product checked: the dimensions' lengths, the sample
    /// group's rows (n, or n·(d + 2) for the Saltelli design) and an optimisation's rows per
    /// point of the axes (its curve's points). A count that does not fit in 64 bits is refused
    /// (it wrapped: 2^60 optima of 16 curve points each were "points: 0").
    pub(super) fn count_points(
        &self,
        axes: &[Axis],
        dims: &[Vec<usize>],
        raw: &RawStudy,
        sample: Option<&crate::study::Sample>,
        optimize: Option<&crate::study::Optimize>,
    ) -> Result<u64, StudyError> {
        let mut total: u64 = 1;
        let rows = sample.map(|s| s.n.checked_mul(s.rows_per_sample()));
        let lens = dims.iter().map(|d| Some(axes[d[0]].values.len())).chain(rows);
        for len in lens {
            match len.and_then(|len| total.checked_mul(len)) {
                Some(t) => total = t,
                None => {
                    let span = raw.axes.as_ref().map(|a| a.span()).unwrap_or(0..0);
                    return self.err(
                        span,
                        "axes",
                        "the grid has more points than 64 bits can count (at most 2^64 - 1)",
                        "use fewer or shorter axes, or zip some of them",
                    );
                }
            }
        }
        let Some(curve) = optimize.and_then(|o| o.pareto.as_ref()) else { return Ok(total) };
        match total.checked_mul(curve.points) {
            Some(t) => Ok(t),
            None => {
                let span = raw.optimize.as_ref().and_then(|o| o.get_ref().pareto.as_ref()).map_or(0..0, |p| p.span());
                self.err(
                    span,
                    "optimize.pareto.points",
                    format!(
                        "{total} points of the axes times {} points of each curve are more points than 64 bits can count (at most 2^64 - 1)",
                        curve.points
                    ),
                    "use fewer or shorter axes, or fewer points of the curve",
                )
            }
        }
    }
}

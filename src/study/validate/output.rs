//! `[output]`: the columns, the plots (each suiting the study), the frequency-response table,
//! the peak band and the terminal summary.

use super::*;

impl Validator<'_> {
    pub(super) fn output(
        &self,
        model: ModelKind,
        raw: Option<&Spanned<RawOutput>>,
        road: bool,
        points: u64,
        general_layout: bool,
    ) -> Result<Output, StudyError> {
        let plain_only = |c: usize| general_layout && model.spec().plain_only.contains(&model.outputs()[c].name);
        let default_columns = || -> Vec<usize> {
            (0..model.outputs().len())
                .filter(|&c| {
                    !model.outputs()[c].on_request && (road || !model.outputs()[c].needs_road) && !plain_only(c)
                })
                .collect()
        };
        let Some(raw) = raw else {
            return Ok(Output {
                columns: default_columns(),
                plots: Vec::new(),
                frf: None,
                peak_band: DEFAULT_PEAK_BAND,
                summary: Vec::new(),
                reference: Vec::new(),
            });
        };
        let r = raw.get_ref();
        let columns = match &r.columns {
            None => default_columns(),
            Some(list) => {
                let mut cols = Vec::new();
                for name in list.get_ref() {
                    let Some(c) = model.output_index(name.get_ref()) else {
                        let names: Vec<&str> = model.outputs().iter().map(|c| c.name).collect();
                        return self.err(
                            name.span(),
                            "output.columns",
                            format!("`{}` is not an output of {model}", name.get_ref()),
                            format!("one of {}", names.join(", ")),
                        );
                    };
                    if model.outputs()[c].needs_road && !road {
                        return self.err(
                            name.span(),
                            "output.columns",
                            format!("`{}` needs a random road", name.get_ref()),
                            "add a [road] table (class or B, and u)",
                        );
                    }
                    if plain_only(c) {
                        return self.err(
                            name.span(),
                            "output.columns",
                            format!("`{}` is defined for the chapter's k | c | b layout only", name.get_ref()),
                            "remove it, or run the other layouts in a study of their own",
                        );
                    }
                    if !cols.contains(&c) {
                        cols.push(c);
                    }
                }
                cols.sort_unstable();
                cols
            }
        };
        let plots = match &r.plots {
            None => Vec::new(),
            Some(list) => {
                let mut out = Vec::new();
                for p in list.get_ref() {
                    let Some(kind) = PlotKind::parse(p.get_ref()) else {
                        let names: Vec<&str> = PlotKind::ALL.iter().map(|k| k.name()).collect();
                        let hint = match did_you_mean(p.get_ref(), &names) {
                            Some(close) => format!("did you mean `{close}`? (one of {})", names.join(", ")),
                            None => format!("one of {}", names.join(", ")),
                        };
                        return self.err(p.span(), "output.plots", format!("unknown plot {:?}", p.get_ref()), hint);
                    };
                    out.push(kind);
                }
                out
            }
        };
        let frf = match r.frf.as_ref().map(|f| *f.get_ref()) {
            Some(true) => {
                let band = self.pair(r.frf_band.as_ref(), "output.frf_band", DEFAULT_PEAK_BAND)?;
                let n = match &r.frf_points {
                    None => 400,
                    Some(p) if (2..=MAX_FREQUENCIES).contains(p.get_ref()) => *p.get_ref() as usize,
                    Some(p) => {
                        return self.err(
                            p.span(),
                            "output.frf_points",
                            format!("{} frequencies", p.get_ref()),
                            format!("an integer from 2 to {MAX_FREQUENCIES} (default 400)"),
                        );
                    }
                };
                Some((band.0, band.1, n))
            }
            _ => None,
        };
        let peak_band = self.pair(r.peak_band.as_ref(), "output.peak_band", DEFAULT_PEAK_BAND)?;
        let summary = match &r.summary {
            None => Vec::new(),
            Some(list) => {
                let mut out = Vec::new();
                for s in list.get_ref() {
                    if model.input_index(s.get_ref()).is_none() && model.output_index(s.get_ref()).is_none() {
                        return self.err(
                            s.span(),
                            "output.summary",
                            format!("`{}` is not a column of {model}", s.get_ref()),
                            "name inputs or outputs of the model",
                        );
                    }
                    out.push(s.get_ref().clone());
                }
                out
            }
        };
        let mut reference = Vec::new();
        if let Some(table) = &r.reference {
            for (key, values) in table.get_ref() {
                if !summary.contains(key.get_ref()) {
                    return self.err(
                        key.span(),
                        "output.reference",
                        format!("`{}` is not in output.summary", key.get_ref()),
                        "reference values are printed beside summary columns: list the column in summary",
                    );
                }
                if values.get_ref().len() as u64 != points {
                    return self.err(
                        values.span(),
                        &format!("output.reference.{}", key.get_ref()),
                        format!("{} values for {points} points", values.get_ref().len()),
                        "give one published value per grid point",
                    );
                }
                reference.push((key.get_ref().clone(), values.get_ref().clone()));
            }
        }
        Ok(Output { columns, plots, frf, peak_band, summary, reference })
    }

    pub(super) fn pair(
        &self,
        value: Option<&Spanned<Vec<f64>>>,
        key: &str,
        default: (f64, f64),
    ) -> Result<(f64, f64), StudyError> {
        match value {
            None => Ok(default),
            Some(v) => {
                let problem = match v.get_ref().as_slice() {
                    &[lo, hi] => match band_problem(lo, hi) {
                        None => return Ok((lo, hi)),
                        Some(problem) => problem,
                    },
                    other => format!("a band is two frequencies [f_lo, f_hi], not {} values", other.len()),
                };
                self.err(
                    v.span(),
                    key,
                    problem,
                    format!("[f_lo, f_hi] in Hz with 0 < f_lo < f_hi (default {default:?})"),
                )
            }
        }
    }

    /// Every plot asked for suits the study (its model, its axes, its columns, its tables).
    pub(super) fn check_plots(&self, study: &Study, spans: &[std::ops::Range<usize>]) -> Result<(), StudyError> {
        for (i, plot) in study.output.plots.iter().enumerate() {
            if let Err((why, fix)) = plot.suits(study) {
                let span = spans.get(i).cloned().unwrap_or(0..0);
                return self.err(span, "output.plots", format!("`{plot}` cannot be drawn: {why}"), fix);
            }
        }
        Ok(())
    }
}

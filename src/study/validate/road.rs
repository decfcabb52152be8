//! `[road]`: the road's inputs, the band, the method and its tolerance.

use super::*;

/// Whether a value is in a range, and the range with what the input is.
pub(super) type Range = (fn(f64) -> bool, &'static str);

/// The range of a road input's values, where it has one: whether a value is in it, and the
/// range with what the input is. Beyond it the road's statistics overflow double precision
/// (B = 1e308, or w = 200, made an infinite variance that read as an undamped resonance),
/// and no road is there: ISO 8608's classes at w = 2 run from B = 1.6e-7 (A) to 2.6e-3 (H),
/// and measured roads have w from about 1.5 to 3.5.
pub(super) fn road_range(name: &str) -> Option<Range> {
    match name {
        "B" => Some((
            |v| v > 0.0 && v <= 1.0,
            "a roughness B in (0, 1] m^(3-w): ISO 8608's classes at w = 2 run from 1.6e-7 (A) to 2.6e-3 (H)",
        )),
        "w" => Some((
            |v| (0.0..=10.0).contains(&v),
            "a waviness exponent w in [0, 10], typically 2 (ISO 8608); 1 < w < 5 for a full band",
        )),
        "u" => Some((|v| v > 0.0 && v <= 1000.0, "a speed > 0 in m/s, at most 1000: u in (0, 1000]")),
        _ => None,
    }
}

impl Validator<'_> {
    /// `[road]`: its inputs (each refused at its line, the others read on), the band, the
    /// quadrature, the method and its tolerance (each its default when refused); `None` when
    /// the model takes no road.
    pub(super) fn road(
        &self,
        model: ModelKind,
        road: &Spanned<RawRoad>,
        inputs: &mut [Option<Source>],
        spans: &mut [std::ops::Range<usize>],
    ) -> Option<Road> {
        if let Err((why, fix)) = model.spec().road {
            self.keep(self.err(road.span(), "road", why, fix));
            return None;
        }
        let r = road.get_ref();
        for (name, value) in [("class", &r.class), ("B", &r.B), ("w", &r.w), ("u", &r.u)] {
            if let Some(value) = value {
                let i = model.input_index(name).expect("road inputs are in every road model");
                let key = Spanned::new(value.span(), name.to_string());
                if self.keep(self.claim(inputs, spans, i, &key, "road")) {
                    let x = self.kept_input(self.scalar(model, i, value, &format!("road.{name}")));
                    inputs[i] = x.map(Source::Fixed);
                }
            }
        }
        if let Some(value) = &r.coherence {
            self.kept_input(self.coherence(model, value, inputs, spans));
        }
        let default_band = Band::Hz(DEFAULT_BAND.0, DEFAULT_BAND.1);
        let band = r.band.as_ref().map_or(Some(default_band), |b| self.kept(self.band(b)));
        let points = self.kept(self.road_points(r)).unwrap_or(DEFAULT_ROAD_POINTS);
        let method = self.kept(self.road_method(r)).unwrap_or(Method::Auto);
        let rtol = self.kept(self.road_rtol(r)).unwrap_or(crate::road::DEFAULT_RTOL);
        let road = Road { band: band.unwrap_or(default_band), points, method, rtol };
        // a band refused says nothing of the full band's w
        if band.is_some() {
            self.keep(self.check_method(model, road, inputs, road_span(r)));
        }
        Some(road)
    }

    /// `[road] points`.
    fn road_points(&self, r: &RawRoad) -> Result<usize, StudyError> {
        match &r.points {
            None => Ok(DEFAULT_ROAD_POINTS),
            Some(p) if (8..=MAX_FREQUENCIES).contains(p.get_ref()) => Ok(*p.get_ref() as usize),
            Some(p) => self.err(
                p.span(),
                "road.points",
                format!("{} quadrature frequencies", p.get_ref()),
                format!("an integer from 8 to {MAX_FREQUENCIES} (default {DEFAULT_ROAD_POINTS})"),
            ),
        }
    }

    /// `[road] method`.
    fn road_method(&self, r: &RawRoad) -> Result<Method, StudyError> {
        match r.method.as_ref().map(|m| (m.get_ref().as_str(), m.span())) {
            None | Some(("auto", _)) => Ok(Method::Auto),
            Some(("exact", _)) => Ok(Method::Exact),
            Some(("quadrature", _)) => Ok(Method::Quadrature),
            Some((other, span)) => self.err(
                span,
                "road.method",
                format!("unknown method {}", echo::quoted(other)),
                "\"auto\" (certified: exact where it applies, adaptive quadrature elsewhere), \"exact\" or \"quadrature\" (the fixed grid of `points`)",
            ),
        }
    }

    /// `[road] rtol`.
    fn road_rtol(&self, r: &RawRoad) -> Result<f64, StudyError> {
        match &r.rtol {
            None => Ok(crate::road::DEFAULT_RTOL),
            Some(t) if (crate::road::MIN_RTOL..=0.1).contains(t.get_ref()) => Ok(*t.get_ref()),
            Some(t) => self.err(
                t.span(),
                "road.rtol",
                format!("a relative tolerance of {}", t.get_ref()),
                format!(
                    "a number from {:e} to 0.1 (default {:e}): the accuracy every variance is certified to",
                    crate::road::MIN_RTOL,
                    crate::road::DEFAULT_RTOL
                ),
            ),
        }
    }

    /// `[road] coherence`: a label of the two-track models, or a table `{ model = "…" }`
    /// naming one (the published model has no parameters of its own); only for a model on
    /// two tracks.
    fn coherence(
        &self,
        model: ModelKind,
        value: &Spanned<toml::Value>,
        inputs: &mut [Option<Source>],
        spans: &mut [std::ops::Range<usize>],
    ) -> Result<(), StudyError> {
        let Some(i) = model.input_index("coherence") else {
            return self.err(
                value.span(),
                "road.coherence",
                format!("{model} runs on one track: a coherence between two tracks applies to full_car only"),
                "remove `coherence` from [road], or use model = \"full_car\"",
            );
        };
        let hint = "\"identical\", \"independent\", \"isotropic\" or { model = \"isotropic\" } (Dodds & Robson 1973)";
        let label = match value.get_ref() {
            toml::Value::Table(t) => {
                if let Some(other) = t
                    .keys()
                    .find(|k| !crate::study::keys::names::<1>(crate::study::keys::COHERENCE).contains(&k.as_str()))
                {
                    let other = echo::short(other);
                    let problem =
                        format!("unknown key `{other}`: the isotropic model has no parameters but the road's w");
                    return self.err(value.span(), &format!("road.coherence.{other}"), problem, hint);
                }
                match t.get("model") {
                    Some(name @ toml::Value::String(_)) => Spanned::new(value.span(), name.clone()),
                    _ => return self.err(value.span(), "road.coherence.model", "give the model's name", hint),
                }
            }
            _ => value.clone(),
        };
        let key = Spanned::new(value.span(), "coherence".to_string());
        self.claim(inputs, spans, i, &key, "road")?;
        inputs[i] = Some(Source::Fixed(self.scalar(model, i, &label, "road.coherence")?));
        Ok(())
    }

    pub(super) fn band(&self, b: &Spanned<toml::Value>) -> Result<Band, StudyError> {
        let hint = "[f_lo, f_hi] in Hz with 0 < f_lo < f_hi, or \"full\" (default [0.5, 80])";
        match b.get_ref() {
            toml::Value::String(s) if s == "full" => Ok(Band::Full),
            toml::Value::Array(a) if a.len() == 2 => {
                let lo = a[0].as_float().or(a[0].as_integer().map(|x| x as f64));
                let hi = a[1].as_float().or(a[1].as_integer().map(|x| x as f64));
                match (lo, hi) {
                    (Some(lo), Some(hi)) => match band_problem(lo, hi) {
                        None => Ok(Band::Hz(lo, hi)),
                        Some(problem) => self.err(b.span(), "road.band", problem, hint),
                    },
                    _ => self.err(b.span(), "road.band", "the band's two ends must be numbers", hint),
                }
            }
            _ => self.err(b.span(), "road.band", "invalid band: give two frequencies or \"full\"", hint),
        }
    }

    /// The exact (Lyapunov) path needs w = 2 and a full band, and does not apply to the half
    /// car's wheelbase delay; a full band needs 1 < w < 5 for the integrals to converge.
    pub(super) fn check_method(
        &self,
        model: ModelKind,
        road: Road,
        inputs: &[Option<Source>],
        span: std::ops::Range<usize>,
    ) -> Result<(), StudyError> {
        let w_values = self.w_values(model, inputs);
        if road.band == Band::Full
            && let Some(w) = w_values.iter().find(|w| !(**w > 1.0 && **w < 5.0))
        {
            return self.err(
                span,
                "road.band",
                format!("the full-band integrals diverge for w = {w}"),
                "use a band [f_lo, f_hi], or 1 < w < 5",
            );
        }
        if road.method == Method::Exact {
            if let Err(why) = model.spec().exact {
                return self.err(
                    span,
                    "road.method",
                    why,
                    "use method = \"auto\" (certified adaptive quadrature) or \"quadrature\"",
                );
            }
            if let Some(w) = w_values.iter().find(|w| !crate::road::is_white_velocity(**w)) {
                return self.err(
                    span,
                    "road.method",
                    format!("the exact path needs white road velocity, w = 2, not {w}"),
                    "use w = 2 (or an ISO class), or method = \"auto\"",
                );
            }
        }
        Ok(())
    }

    /// Every value w takes in the study (2 for an ISO class or by default).
    pub(super) fn w_values(&self, model: ModelKind, inputs: &[Option<Source>]) -> Vec<f64> {
        match inputs[model.input_index("w").expect("road input")] {
            Some(Source::Fixed(w)) => vec![w],
            _ => vec![2.0], // an axis of w is checked per point
        }
    }
}

//! The reference every model is checked against (the way RustFFT checks every algorithm
//! against a naive DFT): a dense linear model M ẅ + C ẇ + K w = Σ_j (f_j h_j + g_j ḣ_j) with
//! the road inputs h_j(t) = h(t − τ_j) of one road profile h, and outputs
//! y = aᵀw + bᵀẇ + cᵀẅ + Σ_j d_j h_j. Its frequency response is solved naively at each
//! frequency (a dense complex solve of K − ω²M + iωC), its modes by nalgebra's real Schur
//! form of the 2n×2n state matrix, and its band variances by the independent reference
//! integral [`quadrature::reference_log`] on panels resolving the lightest mode and the
//! delays. Nothing here is shared with the engine's fast paths (faer's eigensolver, the
//! partial fractions, the adaptive quadrature), so agreement checks both. Slow: for tests.

use crate::road::quadrature;
use crate::road::{RoadPoint, iso2631, road_psd};
use nalgebra::{Complex, DMatrix, DVector};
use std::f64::consts::TAU;
use std::ops::Not;

type C = Complex<f64>;

/// One road input: the generalised forces per unit road displacement (`f`) and velocity
/// (`g`) of the wheel path delayed by `delay` \[s\].
#[derive(Clone, Debug)]
pub struct Input {
    /// Forces per unit displacement of this wheel path.
    pub f: DVector<f64>,
    /// Forces per unit velocity of this wheel path.
    pub g: DVector<f64>,
    /// Delay of this wheel path behind the road profile \[s\].
    pub delay: f64,
}

/// One output: a linear combination of displacements, velocities, accelerations and road
/// inputs, optionally ISO 2631-1 Wk-weighted.
#[derive(Clone, Debug)]
pub struct Output {
    /// Coefficients of w.
    pub disp: DVector<f64>,
    /// Coefficients of ẇ.
    pub vel: DVector<f64>,
    /// Coefficients of ẅ.
    pub acc: DVector<f64>,
    /// Coefficient of each road input h_j.
    pub road: Vec<f64>,
    /// Wk-weighted.
    pub weighted: bool,
}

impl Output {
    /// A zero output of a model with `n` coordinates and `inputs` road inputs.
    pub fn zero(n: usize, inputs: usize) -> Self {
        Self {
            disp: DVector::zeros(n),
            vel: DVector::zeros(n),
            acc: DVector::zeros(n),
            road: vec![0.0; inputs],
            weighted: false,
        }
    }
}

/// A dense linear model with road inputs and outputs.
#[derive(Clone, Debug)]
pub struct DenseModel {
    /// Mass matrix.
    pub m: DMatrix<f64>,
    /// Damping matrix.
    pub c: DMatrix<f64>,
    /// Stiffness matrix.
    pub k: DMatrix<f64>,
    /// Road inputs.
    pub inputs: Vec<Input>,
    /// Outputs.
    pub outputs: Vec<Output>,
}

impl DenseModel {
    /// A model with `n` coordinates, zero matrices, no inputs and no outputs.
    pub fn new(n: usize) -> Self {
        Self {
            m: DMatrix::zeros(n, n),
            c: DMatrix::zeros(n, n),
            k: DMatrix::zeros(n, n),
            inputs: vec![],
            outputs: vec![],
        }
    }

    /// Adds the element `value` acting on the relative coordinate tᵀw to `matrix`
    /// (`value t tᵀ`): springs to K, dampers to C, inerters to M.
    pub fn element(matrix: &mut DMatrix<f64>, t: &[f64], value: f64) {
        let t = DVector::from_column_slice(t);
        *matrix += &t * t.transpose() * value;
    }

    /// The complex gains of every output per unit road profile amplitude at Ω [rad/s]
    /// (|Wk| not applied).
    pub fn gains(&self, omega: f64) -> Vec<C> {
        let cm = |m: &DMatrix<f64>| m.map(|x| C::new(x, 0.0));
        let i_omega = C::new(0.0, omega);
        let dynamic = cm(&self.k) + cm(&self.c) * i_omega + cm(&self.m) * C::new(-omega * omega, 0.0);
        let shifts: Vec<C> = self.inputs.iter().map(|inp| (-i_omega * inp.delay).exp()).collect();
        let mut force = DVector::<C>::zeros(self.m.nrows());
        for (inp, e) in self.inputs.iter().zip(&shifts) {
            force += (inp.f.map(|x| C::new(x, 0.0)) + inp.g.map(|x| C::new(x, 0.0)) * i_omega) * *e;
        }
        let w = dynamic.lu().solve(&force).unwrap_or_else(|| DVector::from_element(force.len(), C::new(f64::NAN, 0.0)));
        self.outputs
            .iter()
            .map(|out| {
                let row = out.disp.map(|x| C::new(x, 0.0))
                    + out.vel.map(|x| C::new(x, 0.0)) * i_omega
                    + out.acc.map(|x| C::new(x, 0.0)) * C::new(-omega * omega, 0.0);
                let road: C = out.road.iter().zip(&shifts).map(|(d, e)| e * *d).sum();
                row.dot(&w) + road
            })
            .collect()
    }

    /// The damped modes (μ in the upper half plane, by increasing |μ|), from nalgebra's
    /// eigenvalues of the state matrix [[0, I], [−M⁻¹K, −M⁻¹C]].
    pub fn modes(&self) -> Vec<C> {
        let n = self.m.nrows();
        let minv = self.m.clone().try_inverse().expect("a regular mass matrix");
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n)).copy_from(&DMatrix::identity(n, n));
        a.view_mut((n, 0), (n, n)).copy_from(&(-&minv * &self.k));
        a.view_mut((n, n), (n, n)).copy_from(&(-&minv * &self.c));
        let mut modes: Vec<C> = a.complex_eigenvalues().iter().copied().filter(|mu| mu.im > 0.0).collect();
        modes.sort_by(|x, y| x.norm().total_cmp(&y.norm()));
        modes
    }

    /// The variance of every output over the band [lo, hi] Hz on the road `road`.
    pub fn variances(&self, road: RoadPoint, lo: f64, hi: f64) -> Vec<f64> {
        self.band_integrals(road, lo, hi, |r, f| self.gains(TAU * f)[r].norm_sqr())
    }

    /// ∫ gain(r, f)·[Wk²]·S_h(f) df over [lo, hi] Hz for every output r, `gain` the squared
    /// gain (or the PSD per unit S_h) of output r at f, by the reference quadrature.
    fn band_integrals(&self, road: RoadPoint, lo: f64, hi: f64, gain: impl Fn(usize, f64) -> f64) -> Vec<f64> {
        let zeta = self.modes().iter().map(|mu| -mu.re / mu.norm()).fold(1.0, f64::min);
        let delay = self.inputs.iter().map(|i| i.delay.abs()).fold(0.0, f64::max);
        // panels resolve the lightest mode and two per period 1/τ of the delays at f_hi
        let width = (zeta.min(if delay > 0.0 { 0.5 / (hi * delay) } else { 1.0 }) / 4.0).min(0.05);
        (0..self.outputs.len())
            .map(|r| {
                quadrature::reference_log(
                    |f| {
                        let wk = if self.outputs[r].weighted { iso2631::wk_squared(f) } else { 1.0 };
                        gain(r, f) * wk * road_psd(road.b, road.w, road.u, f)
                    },
                    lo,
                    hi,
                    width,
                )
            })
            .collect()
    }
}

impl DenseModel {
    /// The complex gains g_rj of every output r per unit input j (the input's delay
    /// applied, its road term included) at Ω [rad/s]: one dense solve per input.
    pub fn input_gains(&self, omega: f64) -> Vec<Vec<C>> {
        let mut per_input = Vec::new();
        for j in 0..self.inputs.len() {
            let mut one = self.clone();
            one.inputs = vec![self.inputs[j].clone()];
            for out in &mut one.outputs {
                out.road = vec![out.road[j]];
            }
            per_input.push(one.gains(omega));
        }
        (0..self.outputs.len()).map(|r| per_input.iter().map(|g| g[r]).collect()).collect()
    }

    /// The variance of every output over [lo, hi] Hz when input j runs on track
    /// `tracks[j]`: the literal PSD h S hᴴ with S_jk = S_h γ_jk e^(−iΩ(τ_j − τ_k)), γ_jk = 1 on
    /// one track and `gamma(f)` across (the delays are in the gains).
    pub fn variances_on_tracks(
        &self,
        road: RoadPoint,
        lo: f64,
        hi: f64,
        tracks: &[usize],
        gamma: &dyn Fn(f64) -> f64,
    ) -> Vec<f64> {
        self.band_integrals(road, lo, hi, |r, f| {
            let g = &self.input_gains(TAU * f)[r];
            let c = gamma(f);
            let mut psd = 0.0;
            for (j, gj) in g.iter().enumerate() {
                for (k, gk) in g.iter().enumerate() {
                    let coherence = if tracks[j] == tracks[k] { 1.0 } else { c };
                    psd += (gj * gk.conj()).re * coherence;
                }
            }
            psd
        })
    }
}

/// Every output a model computes unasked (its on-request optimisers aside).
pub fn default_columns(spec: &super::ModelSpec) -> Vec<usize> {
    (0..spec.outputs.len()).filter(|&c| !spec.outputs[c].on_request).collect()
}

/// The configuration of an engine adapter for `columns` on `road` (the certified default
/// method) with waviness `w`: no layouts, no frequency-response table.
pub fn road_config<'a>(columns: &'a [usize], road: &'a crate::road::Road, w: f64) -> super::ModelConfig<'a> {
    config(columns, Some(road), vec![w])
}

/// The configuration of an engine adapter for `columns`, on `road` with the values `w_values`
/// of its waviness when given: no layouts, no frequency-response table, no time domain.
pub fn config<'a>(
    columns: &'a [usize],
    road: Option<&'a crate::road::Road>,
    w_values: Vec<f64>,
) -> super::ModelConfig<'a> {
    super::ModelConfig { columns, road, w_values, peak_band: (0.1, 100.0), frf: None, labels: &[], time: None }
}

/// Evaluates one point through a model's engine adapter: `values` holds the given inputs and
/// receives the resolved ones; returns the status and the outputs.
pub fn evaluate<M: super::PointModel>(
    model: &M,
    values: &mut crate::models::Values,
) -> (crate::table::Status, crate::table::Outputs) {
    let mut ws = model.workspace();
    let mut out = [f64::NAN; crate::table::MAX_OUTPUTS];
    let status = model.evaluate(values, &mut ws, &mut out);
    (status, out)
}

/// Checks `(column, engine value, reference value)` triples, each within `rtol` relative;
/// the message lists every one that is not.
pub fn compare(pairs: &[(&str, f64, f64)], rtol: f64) -> Result<(), String> {
    let bad: Vec<String> = pairs
        .iter()
        .filter(|(_, got, want)| ((got - want).abs() <= rtol * want.abs()).not())
        .map(|(name, got, want)| format!("{name}: engine {got:e}, reference {want:e} ({:.1e})", got / want - 1.0))
        .collect();
    if bad.is_empty() { Ok(()) } else { Err(bad.join("\n")) }
}

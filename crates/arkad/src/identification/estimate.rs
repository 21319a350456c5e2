//! Parameter estimation from stacked observations `τ̄ = Ȳ·π + ρ`.
//!
//! | method | estimate | σ reported | source |
//! |---|---|---|---|
//! | [`Method::Ols`] | `π_b = (Ȳ_bᵀȲ_b)⁻¹Ȳ_bᵀτ̄` by QR | `σ·sqrt((Ȳ_bᵀȲ_b)⁻¹ᵢᵢ)`, `σ² = ‖ρ‖²/(M − r)` | Gautier 1997; Swevers et al. 2007 |
//! | [`Method::Wls`] | OLS on rows scaled by `1/σ_j`, σ_j from each joint's OLS residual | the same on the scaled rows | Gautier & Poignet 2001 |
//! | [`Method::Damped`] | `π = π₀ + (ȲᵀȲ + λ²1)⁻¹Ȳᵀ(τ̄ − Ȳπ₀)` on the standard parameters | the estimator's spread only (below) | Tikhonov; Hansen 1998 |
//! | [`Method::Consistent`] | the best fit with PSD pseudo-inertias ([`consistency`](super::consistency)) | OLS's (below) | Wensing et al. 2017 |
//!
//! `Ȳ` stacks the regressor of every sample (rows of joints whose velocity is near zero are
//! dropped when Coulomb friction is identified), `Ȳ_b` its base columns.
//!
//! **Conditioning.** OLS and WLS refuse data whose base regressor is rank deficient or whose
//! condition number, after scaling each column to unit norm, exceeds
//! [`EstimationSettings::max_condition`]: the data then do not excite some parameters and any
//! estimate of them would be noise. The error names the worst-excited combination.
//!
//! **Damped least squares.** With `π̃ = π − π₀` and `ỹ = τ̄ − Ȳπ₀`, and the SVD
//! `Ȳ = U·S·Vᵀ`, `π̃ = V·diag(sᵢ/(sᵢ² + λ²))·Uᵀỹ`. λ is given, or chosen by generalised
//! cross-validation (Golub, Heath & Wahba 1979), minimising
//! `G(λ) = ‖ρ_λ‖² / (M − tr H_λ)²` with `tr H_λ = Σ sᵢ²/(sᵢ² + λ²)`, or at the corner of the
//! L-curve (Hansen 1992), the point of largest curvature of `(log ‖ρ_λ‖, log ‖π̃_λ‖)`; both on
//! a logarithmic grid over the singular values. The reported σ of the base parameters is
//! `sqrt(diag(K·C·Kᵀ))` with `C = σ²·V·diag(sᵢ²/(sᵢ² + λ²)²)·Vᵀ`, the variance of the
//! estimator about its mean: it leaves out the bias `−λ²(ȲᵀȲ + λ²1)⁻¹π̃_true` that the prior
//! introduces, so it understates the error where the prior is wrong.
//!
//! **Consistent.** The constrained estimator has no closed-form covariance; the σ reported are
//! those of OLS on the same data, exact where no constraint is active.
//!
//! **Consistency of the other estimates.** Base parameters cannot be judged link by link; each
//! estimate is completed to standard parameters (OLS, WLS: the completion closest to the prior,
//! `π₀ + K⁺(π_b − Kπ₀)`; damped: its own standard parameters), each body of the completion is
//! checked, and the consistent set that changes the fit least — minimising `‖Ȳ(π − π̂)‖²/σ²` —
//! is computed. It "exists near the estimate" when each of its base parameters lies within
//! [`NEAR_SIGMAS`] standard deviations of the estimate; the bodies whose parameters it had to
//! change are listed.

use nalgebra::{DMatrix, DVector};

use super::base_params::BaseParameters;
use super::consistency::{
    check_links, consistent_least_squares, ConsistencySettings, LinkConsistency,
};
use super::data::Samples;
use super::params::{ParameterSet, DRIVE_PARAMETERS, LINK_PARAMETERS};
use super::regressor::LogRegressors;
use crate::dynamics::DynamicsOptions;
use crate::error::{check_len, Error, Result};
use crate::model::Model;

/// Default limit on the column-scaled condition number of the base regressor.
pub const DEFAULT_MAX_CONDITION: f64 = 1e8;
/// A consistent set whose base parameters are all within this many σ of the estimate is near it.
pub const NEAR_SIGMAS: f64 = 3.0;
/// Weight δ of the prior in the consistent problems, relative to the smallest singular value
/// of the (scaled) regressor: small enough not to move the fit, large enough to fix the null space.
pub const PRIOR_WEIGHT: f64 = 1e-4;
/// A body "changed" when its parameters moved by more than this fraction of their size.
pub const CHANGE_TOLERANCE: f64 = 1e-3;

/// The estimator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Ordinary least squares on the base parameters (default).
    #[default]
    Ols,
    /// Weighted least squares, per-joint noise from the OLS residual.
    Wls,
    /// Damped least squares on the standard parameters around a prior.
    Damped,
    /// Physically consistent standard parameters (semidefinite program).
    Consistent,
}

impl Method {
    /// "ols", "wls", "damped" or "consistent".
    pub fn name(self) -> &'static str {
        match self {
            Method::Ols => "ols",
            Method::Wls => "wls",
            Method::Damped => "damped",
            Method::Consistent => "consistent",
        }
    }
}

/// How λ of the damped method is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum LambdaChoice {
    /// A given λ ≥ 0.
    Fixed(f64),
    /// Generalised cross-validation (default).
    #[default]
    Gcv,
    /// The corner of the L-curve.
    LCurve,
}

/// Settings of [`estimate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimationSettings {
    /// The estimator (default OLS).
    pub method: Method,
    /// λ of the damped method (default GCV).
    pub lambda: LambdaChoice,
    /// Limit on the scaled condition number for OLS and WLS (default [`DEFAULT_MAX_CONDITION`]).
    pub max_condition: f64,
    /// The semidefinite solver's settings.
    pub consistency: ConsistencySettings,
}

impl Default for EstimationSettings {
    fn default() -> Self {
        Self {
            method: Method::Ols,
            lambda: LambdaChoice::Gcv,
            max_condition: DEFAULT_MAX_CONDITION,
            consistency: ConsistencySettings::default(),
        }
    }
}

impl EstimationSettings {
    /// Checks λ ≥ 0 (finite), `max_condition > 1` and the solver settings.
    pub fn validate(&self) -> Result<()> {
        if let LambdaChoice::Fixed(l) = self.lambda {
            if !(l >= 0.0 && l.is_finite()) {
                return Err(Error::invalid(
                    "lambda",
                    format!("{l} must be finite and non-negative"),
                ));
            }
        }
        if !(self.max_condition > 1.0) {
            return Err(Error::invalid(
                "maximum condition number",
                format!("{} must exceed 1", self.max_condition),
            ));
        }
        self.consistency.validate()
    }
}

/// Stacked observations: the standard regressor of every kept row and its torque.
#[derive(Debug, Clone, PartialEq)]
pub struct Observations {
    /// `Ȳ` (M × p).
    pub y: DMatrix<f64>,
    /// `τ̄` (M).
    pub tau: DVector<f64>,
    /// The configuration index of each row.
    pub joint: Vec<usize>,
    /// Number of configuration variables.
    pub nq: usize,
}

impl Observations {
    /// Stacks the regressor of `options` over the samples. With Coulomb friction in the set,
    /// the rows of joints with `|q̇| < min_velocity` are dropped (use
    /// [`DEFAULT_MIN_VELOCITY`](super::data::DEFAULT_MIN_VELOCITY), or 0 to keep all). `progress(done, total)` is called as the
    /// samples are processed.
    pub fn build(
        model: &Model,
        options: DynamicsOptions,
        samples: &Samples,
        min_velocity: f64,
        mut progress: impl FnMut(usize, usize),
    ) -> Result<Self> {
        if !(min_velocity >= 0.0 && min_velocity.is_finite()) {
            return Err(Error::invalid(
                "minimum velocity",
                format!("{min_velocity} must be finite and non-negative"),
            ));
        }
        let mut log = LogRegressors::new(model, options)?;
        let reg = log.regressor();
        let (nq, p, n) = (model.nq(), reg.n_params(), samples.len());
        let drop_slow = reg.parameter_set().has_drives()
            && options.friction != crate::dynamics::FrictionModel::Off
            && min_velocity > 0.0;
        let keep = |s: usize, j: usize| !drop_slow || samples.qd[s][j].abs() >= min_velocity;
        let rows = (0..n)
            .map(|s| (0..nq).filter(|&j| keep(s, j)).count())
            .sum();
        let mut y = DMatrix::zeros(rows, p);
        let mut tau = DVector::zeros(rows);
        let mut joint = Vec::with_capacity(rows);
        let mut r = 0;
        let step = (n / 100).max(1);
        for s in 0..n {
            check_len("sample tau", samples.tau[s].len(), nq)?;
            let ys = log.sample(s, [&samples.q, &samples.qd, &samples.qdd])?;
            for j in 0..nq {
                if keep(s, j) {
                    for (c, x) in ys[j * p..(j + 1) * p].iter().enumerate() {
                        y[(r, c)] = *x;
                    }
                    tau[r] = samples.tau[s][j];
                    joint.push(j);
                    r += 1;
                }
            }
            if s % step == 0 || s + 1 == n {
                progress(s + 1, n);
            }
        }
        Ok(Self { y, tau, joint, nq })
    }

    /// Number of rows M.
    pub fn rows(&self) -> usize {
        self.tau.len()
    }

    /// Per-joint RMS of a residual vector over these rows.
    pub fn rms_per_joint(&self, residual: &DVector<f64>) -> DVector<f64> {
        let (mut sum, mut count) = (vec![0.0f64; self.nq], vec![0usize; self.nq]);
        for (r, &j) in self.joint.iter().enumerate() {
            sum[j] += residual[r] * residual[r];
            count[j] += 1;
        }
        DVector::from_fn(self.nq, |j, _| {
            if count[j] > 0 {
                (sum[j] / count[j] as f64).sqrt()
            } else {
                0.0
            }
        })
    }
}

/// Whether a consistent parameter set exists near an estimate, and which bodies it changes.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ConsistencyReport {
    /// The consistency of each body of the estimate's standard parameters.
    pub links: Vec<LinkConsistency>,
    /// The nearest consistent standard parameters (for [`Method::Consistent`], the estimate).
    pub nearest: DVector<f64>,
    /// `max_i |(K·nearest − π_b)_i| / σ_i` over the base parameters (σ of the estimate, or of
    /// OLS for the consistent method).
    pub max_deviation_sigma: f64,
    /// `max_deviation_sigma ≤` [`NEAR_SIGMAS`].
    pub exists_near: bool,
    /// Bodies (0-based) whose parameters the nearest consistent set changed (by more than
    /// [`CHANGE_TOLERANCE`] of their size).
    pub changed_links: Vec<usize>,
}

/// The result of [`estimate`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Estimate {
    /// The estimator used.
    pub method: Method,
    /// The base parameters `π_b`.
    pub base: DVector<f64>,
    /// Their standard deviations (see the module documentation for each method).
    pub base_std: DVector<f64>,
    /// The standard parameters, for the damped and consistent methods.
    pub standard: Option<DVector<f64>>,
    /// The completion of the estimate to standard parameters (see the module documentation).
    pub completion: DVector<f64>,
    /// λ of the damped method.
    pub lambda: Option<f64>,
    /// Per-joint noise σ_j estimated from the residual.
    pub sigma: DVector<f64>,
    /// Per-joint RMS residual on the identification data.
    pub rms_residual: DVector<f64>,
    /// Column-scaled condition number of the base regressor.
    pub condition: f64,
    /// Rows used.
    pub rows: usize,
    /// Consistency of the estimate.
    pub consistency: ConsistencyReport,
}

impl Estimate {
    /// Torques predicted for stacked observations.
    pub fn predict(&self, base: &BaseParameters, obs: &Observations) -> DVector<f64> {
        match &self.standard {
            Some(pi) => &obs.y * pi,
            None => base.base_regressor(&obs.y) * &self.base,
        }
    }

    /// The physically consistent standard parameters of this estimate: the estimate itself for
    /// [`Method::Consistent`], the nearest consistent set for the others.
    pub fn consistent_parameters(&self) -> &DVector<f64> {
        &self.consistency.nearest
    }

    /// `100·σ_i/|π_b,i|`, the relative standard deviation in percent.
    pub fn relative_std_percent(&self) -> DVector<f64> {
        DVector::from_fn(self.base.len(), |i, _| {
            100.0 * self.base_std[i] / self.base[i].abs()
        })
    }
}

/// A least-squares fit on a column subset, with its diagnostics.
struct LsFit {
    x: DVector<f64>,
    /// R of the QR of the (row-scaled) matrix, r × r.
    r: DMatrix<f64>,
    sigma2: f64,
}

/// Column-scaled condition number of `a` from the R of its QR, and the worst-excited
/// combination's largest column.
fn scaled_condition(r: &DMatrix<f64>) -> (f64, usize) {
    let n = r.ncols();
    let scale: Vec<f64> = (0..n)
        .map(|c| r.column(c).norm().max(f64::MIN_POSITIVE))
        .collect();
    let rs = DMatrix::from_fn(r.nrows(), n, |i, j| r[(i, j)] / scale[j]);
    let svd = rs.svd(false, true);
    let s = &svd.singular_values;
    let (imax, imin) = (s.imax(), s.imin());
    let worst = svd
        .v_t
        .as_ref()
        .map_or(0, |vt| vt.row(imin).transpose().iamax());
    let cond = if s[imin] > 0.0 {
        s[imax] / s[imin]
    } else {
        f64::INFINITY
    };
    (cond, worst)
}

/// QR least squares of `a·x ≈ b`.
fn least_squares(a: &DMatrix<f64>, b: &DVector<f64>) -> Option<LsFit> {
    let (m, n) = a.shape();
    if m < n {
        return None;
    }
    let qr = a.clone().qr();
    let mut qtb = b.clone();
    qr.q_tr_mul(&mut qtb);
    let r = qr.r();
    let x = r.solve_upper_triangular(&qtb.rows(0, n).into_owned())?;
    let resid = (a * &x - b).norm_squared();
    let dof = (m - n).max(1) as f64;
    Some(LsFit {
        x,
        r,
        sigma2: resid / dof,
    })
}

/// Standard deviations `σ·sqrt(diag(R⁻¹R⁻ᵀ))`.
fn ls_std(fit: &LsFit) -> DVector<f64> {
    let n = fit.r.ncols();
    let rinv = fit
        .r
        .clone()
        .solve_upper_triangular(&DMatrix::identity(n, n))
        .unwrap_or_else(|| DMatrix::from_element(n, n, f64::NAN));
    DVector::from_fn(n, |i, _| (fit.sigma2 * rinv.row(i).norm_squared()).sqrt())
}

/// Per-joint σ_j² = ‖ρ_j‖²/(M_j − r_j), r_j the base columns active in joint j's rows.
fn joint_sigma(obs: &Observations, yb: &DMatrix<f64>, residual: &DVector<f64>) -> DVector<f64> {
    let nq = obs.nq;
    let mut sum = vec![0.0; nq];
    let mut count = vec![0usize; nq];
    let mut active = vec![vec![false; yb.ncols()]; nq];
    for (r, &j) in obs.joint.iter().enumerate() {
        sum[j] += residual[r] * residual[r];
        count[j] += 1;
        for c in 0..yb.ncols() {
            if yb[(r, c)] != 0.0 {
                active[j][c] = true;
            }
        }
    }
    DVector::from_fn(nq, |j, _| {
        let rj = active[j].iter().filter(|&&a| a).count();
        (sum[j] / (count[j].saturating_sub(rj)).max(1) as f64).sqrt()
    })
}

fn conditioning_error(base: &BaseParameters, cond: f64, worst: usize, limit: f64) -> Error {
    let names = base.names();
    Error::Singular {
        what: "identification data".into(),
        why: format!(
            "the base regressor has condition number {cond:.3e} after column scaling (limit {limit:.1e}): the data do not excite the parameters, the worst-determined combination being mostly '{}'. Record an excitation trajectory (arkad excite), or use the damped or consistent method, which lean on the prior",
            names.get(worst).map_or("?", |s| s.as_str())
        ),
    }
}

/// Estimates the parameters of `base` from `obs` with `prior` (standard parameters, the
/// model's by default) for the damped and consistent methods and the consistency report.
pub fn estimate(
    obs: &Observations,
    base: &BaseParameters,
    prior: &DVector<f64>,
    settings: &EstimationSettings,
) -> Result<Estimate> {
    settings.validate()?;
    let p = base.n_standard();
    check_len("observation columns", obs.y.ncols(), p)?;
    check_len("prior parameters", prior.len(), p)?;
    let r = base.count();
    if obs.rows() < r.max(1) {
        return Err(Error::invalid(
            "identification data",
            format!(
                "{} equations for {r} base parameters: record more samples",
                obs.rows()
            ),
        ));
    }
    let yb = base.base_regressor(&obs.y);
    let ols = least_squares(&yb, &obs.tau);
    let (condition, worst) = ols
        .as_ref()
        .map_or((f64::INFINITY, 0), |f| scaled_condition(&f.r));
    let needs_conditioning = matches!(settings.method, Method::Ols | Method::Wls);
    if needs_conditioning && !(condition <= settings.max_condition) {
        return Err(conditioning_error(
            base,
            condition,
            worst,
            settings.max_condition,
        ));
    }
    let ols_std = ols.as_ref().map(ls_std);
    let n_links = n_links(base);
    let set = base.parameter_set();
    // Completion of base parameters closest to the prior: π₀ + K⁺(π_b − Kπ₀).
    let k = base.matrix();
    let complete = |pb: &DVector<f64>| -> DVector<f64> {
        let kkt = k * k.transpose();
        let w = kkt
            .cholesky()
            .map(|c| c.solve(&(pb - k * prior)))
            .unwrap_or_else(|| DVector::zeros(r));
        prior + k.transpose() * w
    };
    let (est_base, est_std, standard, lambda, weights) = match settings.method {
        Method::Ols => {
            let f = ols.as_ref().expect("conditioning checked");
            (
                f.x.clone(),
                ols_std.clone().expect("OLS succeeded"),
                None,
                None,
                None,
            )
        }
        Method::Wls => {
            let f = ols.as_ref().expect("conditioning checked");
            let sigma = joint_sigma(obs, &yb, &(&obs.tau - &yb * &f.x));
            let floor = 1e-12 * obs.tau.amax().max(f64::MIN_POSITIVE);
            let w: Vec<f64> = obs
                .joint
                .iter()
                .map(|&j| 1.0 / sigma[j].max(floor))
                .collect();
            let (ybw, tauw) = weighted(&yb, &obs.tau, &w);
            let fw = least_squares(&ybw, &tauw).ok_or_else(|| {
                conditioning_error(base, f64::INFINITY, 0, settings.max_condition)
            })?;
            let (cw, worst) = scaled_condition(&fw.r);
            if !(cw <= settings.max_condition) {
                return Err(conditioning_error(base, cw, worst, settings.max_condition));
            }
            (fw.x.clone(), ls_std(&fw), None, None, Some(w))
        }
        Method::Damped => {
            let (pi, lam, cov_diag) = damped(obs, base, prior, settings.lambda);
            (
                base.from_standard(&pi)?,
                cov_diag,
                Some(pi),
                Some(lam),
                None,
            )
        }
        Method::Consistent => {
            let pi = consistent_fit(obs, base, prior, n_links, set, &settings.consistency)?;
            let std = ols_std
                .clone()
                .unwrap_or_else(|| DVector::from_element(r, f64::NAN));
            (base.from_standard(&pi)?, std, Some(pi), None, None)
        }
    };
    let predicted = match &standard {
        Some(pi) => &obs.y * pi,
        None => &yb * &est_base,
    };
    let residual = &obs.tau - predicted;
    let sigma = joint_sigma(obs, &yb, &residual);
    let completion = standard.clone().unwrap_or_else(|| complete(&est_base));
    let consistency = if settings.method == Method::Consistent {
        let reference = ols.as_ref().map_or(est_base.clone(), |f| f.x.clone());
        let ols_completion = complete(&reference);
        report(
            base,
            &completion,
            &completion,
            &ols_completion,
            &reference,
            &est_std,
            n_links,
        )
    } else {
        let nearest = nearest_consistent(
            obs,
            base,
            &completion,
            weights.as_deref(),
            n_links,
            set,
            &settings.consistency,
        )?;
        report(
            base,
            &nearest,
            &completion,
            &completion,
            &est_base,
            &est_std,
            n_links,
        )
    };
    Ok(Estimate {
        method: settings.method,
        base: est_base,
        base_std: est_std,
        standard,
        completion,
        lambda,
        sigma,
        rms_residual: obs.rms_per_joint(&residual),
        condition,
        rows: obs.rows(),
        consistency,
    })
}

fn n_links(base: &BaseParameters) -> usize {
    let per = LINK_PARAMETERS
        + if base.parameter_set().has_drives() {
            DRIVE_PARAMETERS
        } else {
            0
        };
    base.n_standard() / per
}

fn weighted(a: &DMatrix<f64>, b: &DVector<f64>, w: &[f64]) -> (DMatrix<f64>, DVector<f64>) {
    let aw = DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] * w[i]);
    let bw = DVector::from_fn(b.len(), |i, _| b[i] * w[i]);
    (aw, bw)
}

/// The consistency report of an estimate.
/// `checked`: the parameters whose bodies are judged; `compared`: what `nearest` is compared
/// with to tell the changed bodies; `reference`, `std`: the base estimate and its σ.
fn report(
    base: &BaseParameters,
    nearest: &DVector<f64>,
    checked: &DVector<f64>,
    completion: &DVector<f64>,
    reference: &DVector<f64>,
    std: &DVector<f64>,
    n_links: usize,
) -> ConsistencyReport {
    let nb = base.matrix() * nearest;
    let max_deviation_sigma = (0..nb.len())
        .map(|i| {
            let d = (nb[i] - reference[i]).abs();
            if std[i] > 0.0 {
                d / std[i]
            } else if d <= 1e-9 * (1.0 + reference[i].abs()) {
                0.0
            } else {
                f64::INFINITY
            }
        })
        .fold(0.0, f64::max);
    let changed_links = (0..n_links)
        .filter(|&i| {
            let range = i * LINK_PARAMETERS..(i + 1) * LINK_PARAMETERS;
            let a = completion.rows(range.start, LINK_PARAMETERS);
            let b = nearest.rows(range.start, LINK_PARAMETERS);
            (a - b).norm() > CHANGE_TOLERANCE * (a.norm().max(b.norm()) + 1e-9)
        })
        .collect();
    ConsistencyReport {
        links: check_links(checked.as_slice(), n_links),
        nearest: nearest.clone(),
        max_deviation_sigma,
        exists_near: max_deviation_sigma <= NEAR_SIGMAS,
        changed_links,
    }
}

/// R and Qᵀb of the QR of `a` (rows ≥ columns): `‖a·x − b‖² = ‖R·x − Qᵀb‖² + const`.
fn compress(a: &DMatrix<f64>, b: &DVector<f64>) -> (DMatrix<f64>, DVector<f64>) {
    let n = a.ncols();
    if a.nrows() < n {
        return (a.clone(), b.clone());
    }
    let qr = a.clone().qr();
    let mut qtb = b.clone();
    qr.q_tr_mul(&mut qtb);
    (qr.r(), qtb.rows(0, n).into_owned())
}

/// δ for the consistent problems: [`PRIOR_WEIGHT`] times the smallest non-negligible singular
/// value of the (compressed) base part.
fn prior_weight(r: &DMatrix<f64>, base: &BaseParameters) -> f64 {
    let rb = base.base_regressor(r);
    let s = rb.singular_values();
    let smax = s.max();
    let smin = s
        .iter()
        .copied()
        .filter(|&v| v > 1e-12 * smax)
        .fold(f64::INFINITY, f64::min);
    let smin = if smin.is_finite() {
        smin
    } else {
        smax.max(1.0)
    };
    PRIOR_WEIGHT * smin
}

/// The consistent method: `min ‖Ȳπ − τ̄‖² + δ²‖π − π₀‖²` under the constraints.
fn consistent_fit(
    obs: &Observations,
    base: &BaseParameters,
    prior: &DVector<f64>,
    n_links: usize,
    set: ParameterSet,
    settings: &ConsistencySettings,
) -> Result<DVector<f64>> {
    let (r, qtb) = compress(&obs.y, &obs.tau);
    let delta = prior_weight(&r, base);
    Ok(consistent_least_squares(&r, &qtb, prior, delta, n_links, set, settings)?.parameters)
}

/// The consistent set that changes the fit least: `min ‖Ȳ(π − π̂)‖² + δ²‖π − π̂‖²` (rows
/// weighted for WLS).
fn nearest_consistent(
    obs: &Observations,
    base: &BaseParameters,
    completion: &DVector<f64>,
    weights: Option<&[f64]>,
    n_links: usize,
    set: ParameterSet,
    settings: &ConsistencySettings,
) -> Result<DVector<f64>> {
    let y = match weights {
        Some(w) => weighted(&obs.y, &obs.tau, w).0,
        None => obs.y.clone(),
    };
    let target = &y * completion;
    let (r, qtb) = compress(&y, &target);
    let delta = prior_weight(&r, base);
    Ok(consistent_least_squares(&r, &qtb, completion, delta, n_links, set, settings)?.parameters)
}

/// The damped estimate on the standard parameters: (π, λ, σ of the base parameters).
fn damped(
    obs: &Observations,
    base: &BaseParameters,
    prior: &DVector<f64>,
    choice: LambdaChoice,
) -> (DVector<f64>, f64, DVector<f64>) {
    let p = obs.y.ncols();
    let m = obs.rows() as f64;
    let ytilde = &obs.tau - &obs.y * prior;
    let (r, z0) = compress(&obs.y, &ytilde);
    let outside = (ytilde.norm_squared() - z0.norm_squared()).max(0.0);
    let svd = r.svd(true, true);
    let (u, vt) = (svd.u.expect("requested"), svd.v_t.expect("requested"));
    let s = svd.singular_values;
    let z = u.transpose() * &z0;
    let smax = s.max();
    let residual2 = |lam: f64| {
        outside
            + (0..s.len())
                .map(|i| (lam * lam / (s[i] * s[i] + lam * lam) * z[i]).powi(2))
                .sum::<f64>()
    };
    let solution2 = |lam: f64| {
        (0..s.len())
            .map(|i| {
                if s[i] > 0.0 {
                    (s[i] * z[i] / (s[i] * s[i] + lam * lam)).powi(2)
                } else {
                    0.0
                }
            })
            .sum::<f64>()
    };
    let trace = |lam: f64| {
        (0..s.len())
            .map(|i| s[i] * s[i] / (s[i] * s[i] + lam * lam))
            .sum::<f64>()
    };
    let grid: Vec<f64> = {
        let (lo, hi) = (
            (smax * 1e-8).max(f64::MIN_POSITIVE).ln(),
            smax.max(f64::MIN_POSITIVE).ln(),
        );
        (0..=400)
            .map(|k| (lo + (hi - lo) * k as f64 / 400.0).exp())
            .collect()
    };
    let lam = match choice {
        LambdaChoice::Fixed(l) => l,
        LambdaChoice::Gcv => {
            let g = |l: f64| residual2(l) / (m - trace(l)).max(1e-12).powi(2);
            *grid
                .iter()
                .min_by(|a, b| g(**a).total_cmp(&g(**b)))
                .expect("non-empty grid")
        }
        LambdaChoice::LCurve => {
            let pts: Vec<(f64, f64)> = grid
                .iter()
                .map(|&l| {
                    (
                        0.5 * residual2(l).max(1e-300).ln(),
                        0.5 * solution2(l).max(1e-300).ln(),
                    )
                })
                .collect();
            let mut best = (f64::NEG_INFINITY, grid[grid.len() / 2]);
            for k in 1..pts.len() - 1 {
                let (x0, y0) = pts[k - 1];
                let (x1, y1) = pts[k];
                let (x2, y2) = pts[k + 1];
                // Curvature of the polyline through three points (Menger curvature), signed so
                // the corner (concave towards the origin) is positive.
                let area2 = (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0);
                let d = ((x1 - x0).hypot(y1 - y0)
                    * (x2 - x1).hypot(y2 - y1)
                    * (x2 - x0).hypot(y2 - y0))
                .max(1e-300);
                let kappa = -2.0 * area2 / d;
                if kappa > best.0 {
                    best = (kappa, grid[k]);
                }
            }
            best.1
        }
    };
    let filt = DVector::from_fn(s.len(), |i, _| {
        if s[i] > 0.0 || lam > 0.0 {
            s[i] / (s[i] * s[i] + lam * lam)
        } else {
            0.0
        }
    });
    let pitilde = vt.transpose() * filt.component_mul(&z);
    let pi = prior + pitilde;
    let dof = (m - trace(lam)).max(1.0);
    let sigma2 = residual2(lam) / dof;
    // C = σ²·V·diag(sᵢ²/(sᵢ²+λ²)²)·Vᵀ; base: K·C·Kᵀ.
    let kv = base.matrix() * vt.transpose();
    let w = filt.map(|f| f * f);
    let std = DVector::from_fn(kv.nrows(), |i, _| {
        (sigma2
            * (0..p.min(s.len()))
                .map(|c| kv[(i, c)].powi(2) * w[c])
                .sum::<f64>())
        .sqrt()
    });
    (pi, lam, std)
}

//! The summary of an identification, with the fields of `arkad identify --json` (without its
//! `robot` key): one definition, serialised by the CLI and returned by the Python bindings.

use nalgebra::DVector;

use super::base_params::BaseParameters;
use super::estimate::{Estimate, Method};

/// One base parameter of a [`Summary`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub struct ParameterSummary {
    /// The base parameter's name (the standard parameter it is grouped on).
    pub name: String,
    /// The linear combination of standard parameters it stands for.
    pub expression: String,
    /// The estimate.
    pub value: f64,
    /// Its standard deviation (`None` where not finite); what it means is
    /// [`Summary::std_meaning`].
    pub std: Option<f64>,
    /// `100·std/|value|` (%), `None` where not finite.
    pub relative_std: Option<f64>,
}

/// Physical consistency of the estimate, as in [`Summary`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub struct ConsistencySummary {
    /// Per body, whether its completed parameters are physically consistent.
    pub links_consistent: Vec<bool>,
    /// Whether a consistent set exists within the statistical tolerance of the estimate.
    pub exists_near: bool,
    /// The largest deviation of that nearest consistent set, in standard deviations.
    pub max_deviation_sigma: Option<f64>,
    /// The bodies (1-based) the consistent completion changed.
    pub changed_links: Vec<usize>,
}

/// What [`estimate`](super::estimate()) found, in the terms `arkad identify --json` prints.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub struct Summary {
    /// `ols`, `wls`, `damped` or `consistent`.
    pub method: &'static str,
    /// Number of base parameters.
    pub n_base: usize,
    /// The base parameters.
    pub parameters: Vec<ParameterSummary>,
    /// RMS torque residual per joint.
    pub rms_residual: Vec<f64>,
    /// Estimated torque noise σ per joint.
    pub sigma: Vec<f64>,
    /// Condition number of the (weighted) base regressor, `None` where not finite.
    pub condition_number: Option<f64>,
    /// Equations (rows of the stacked regressor) used.
    pub rows: usize,
    /// What the standard deviations mean for this method.
    pub std_meaning: &'static str,
    /// Physical consistency.
    pub consistency: ConsistencySummary,
    /// λ of the damped method.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub lambda: Option<f64>,
    /// RMS residual per joint on validation data, when given.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub rms_validation: Option<Vec<f64>>,
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// What the reported standard deviations mean for each method.
pub fn std_meaning(method: Method) -> &'static str {
    match method {
        Method::Ols | Method::Wls => {
            "sigma*sqrt(diag((Yb'Yb)^-1)) on the (weighted) base regressor"
        }
        Method::Damped => {
            "spread of the damped estimator about its mean; leaves out the bias the prior introduces"
        }
        Method::Consistent => {
            "those of OLS on the same data: the constrained estimator has no closed-form covariance"
        }
    }
}

impl Estimate {
    /// The summary of this estimate of `base`, with the validation RMS when given.
    pub fn summary(&self, base: &BaseParameters, rms_validation: Option<&DVector<f64>>) -> Summary {
        let names = base.names();
        let expressions = base.expressions();
        let rel = self.relative_std_percent();
        let parameters = (0..base.count())
            .map(|i| ParameterSummary {
                name: names[i].clone(),
                expression: expressions[i].clone(),
                value: self.base[i],
                std: finite(self.base_std[i]),
                relative_std: finite(rel[i]),
            })
            .collect();
        let c = &self.consistency;
        Summary {
            method: self.method.name(),
            n_base: base.count(),
            parameters,
            rms_residual: self.rms_residual.as_slice().to_vec(),
            sigma: self.sigma.as_slice().to_vec(),
            condition_number: finite(self.condition),
            rows: self.rows,
            std_meaning: std_meaning(self.method),
            consistency: ConsistencySummary {
                links_consistent: c.links.iter().map(|l| l.consistent).collect(),
                exists_near: c.exists_near,
                max_deviation_sigma: finite(c.max_deviation_sigma),
                changed_links: c.changed_links.iter().map(|i| i + 1).collect(),
            },
            lambda: self.lambda,
            rms_validation: rms_validation.map(|r| r.as_slice().to_vec()),
        }
    }
}

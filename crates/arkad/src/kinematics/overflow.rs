//! The kinematics layer's one check that a result computed from finite inputs is finite.
//!
//! Joint values near the top of the double range (a prismatic joint at 1e200 m) give finite
//! poses and Jacobian entries, but the products the analyses form from them (`J·Jᵀ` inside the
//! SVD, Yoshikawa's product of singular values, `Jᵀ·γ` with a wrench of 1e308 N) overflow, and
//! the answer would be NaN or infinite, printed as `null`. As in the dynamics
//! (`dynamics::check_result`) and [`ee_pose`](super::ee_pose), such inputs are bad input: the
//! error names the input of largest magnitude, the one to make smaller. The check is made at
//! the public functions, after the kernels, and allocates only on error.

use crate::error::{Error, Result};
use crate::model::Model;

/// The largest magnitude in `values` (0 for none).
fn largest(values: &[f64]) -> f64 {
    values.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// `Ok` when every value of `values` is finite; otherwise the error naming, of `inputs` and
/// (with `model`) the model's tool offset, the one of largest magnitude (`result` names what
/// overflowed).
pub(crate) fn check_result<I>(
    model: Option<&Model>,
    result: &str,
    values: I,
    inputs: &[(&str, &[f64])],
) -> Result<()>
where
    I: IntoIterator<Item = f64>,
{
    if values.into_iter().all(f64::is_finite) {
        return Ok(());
    }
    let tool = model.map(|m| ("tool", m.tool().translation.vector.as_slice()));
    let (name, magnitude) = inputs
        .iter()
        .copied()
        .chain(tool)
        .map(|(name, v)| (name, largest(v)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or(("q", f64::NAN));
    Err(Error::invalid(
        name,
        format!(
            "the {result} overflows the double range (it is not finite) with |{name}| up to \
             {magnitude:e}: give smaller values"
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_the_largest_input() {
        assert!(check_result(None, "x", [1.0, 2.0], &[("q", &[1e300])]).is_ok());
        let e = check_result(
            None,
            "Jacobian",
            [1.0, f64::NAN],
            &[("q", &[1.0]), ("wrench", &[1e308])],
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("wrench") && e.contains("1e308") && e.contains("Jacobian"),
            "{e}"
        );
    }
}

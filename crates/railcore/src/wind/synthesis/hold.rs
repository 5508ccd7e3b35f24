//! The hold of a process sampled every `Δt_w` onto the integration step (physics §9):
//! [`Hold`] (zero-order or linear) and the resampling [`hold`]. Relies on
//! [`crate::error`] only.

use super::grid::MAX_STEPS;
use crate::error::{Error, Result, all_finite, positive};

/// How a process sampled at `Δt_w` is carried between its samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Hold {
    /// `F(t) = F(t_j)` for `t ∈ [t_j, t_j + Δt_w)` (the paper's update scheme, §9).
    #[default]
    ZeroOrder,
    /// Linear interpolation between samples; the last sample is held.
    Linear,
}

impl std::str::FromStr for Hold {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "zero_order" => Ok(Self::ZeroOrder),
            "linear" => Ok(Self::Linear),
            _ => Err(Error::UnknownName {
                kind: "hold mode",
                value: s.to_string(),
                expected: "\"zero_order\", \"linear\"",
            }),
        }
    }
}

/// Resamples `samples` (given at `t_j = j·dt_w`, s) onto `t_i = i·h`, `i = 0..n_out`.
/// `dt_w` must be an integer multiple of `h` (within 1e-9 relative), else
/// `InvalidArgument` naming `dt_w`. Past the last sample the last value is held.
pub fn hold(samples: &[f64], dt_w: f64, h: f64, n_out: usize, mode: Hold) -> Result<Vec<f64>> {
    positive("dt_w", dt_w)?;
    positive("h", h)?;
    if samples.is_empty() {
        return Err(Error::ShapeMismatch {
            name: "samples",
            found: 0,
            expected: 1,
        });
    }
    all_finite("samples", samples)?;
    let ratio = dt_w / h;
    let r = ratio.round();
    if r < 1.0 || (ratio - r).abs() > 1e-9 * r || r > MAX_STEPS as f64 {
        return Err(Error::InvalidArgument {
            name: "dt_w",
            value: dt_w,
            reason: "must be an integer multiple of h (within 1e-9 relative)",
        });
    }
    let r = r as usize;
    let last = samples.len() - 1;
    let out = (0..n_out)
        .map(|i| {
            let (j, q) = (i / r, i % r);
            if j >= last {
                samples[last]
            } else {
                match mode {
                    Hold::ZeroOrder => samples[j],
                    Hold::Linear => {
                        let t = q as f64 / r as f64;
                        samples[j] + t * (samples[j + 1] - samples[j])
                    }
                }
            }
        })
        .collect();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hold_modes_parse_by_name_and_a_bad_name_lists_the_valid_ones() {
        assert_eq!("zero_order".parse::<Hold>().unwrap(), Hold::ZeroOrder);
        assert_eq!("linear".parse::<Hold>().unwrap(), Hold::Linear);
        let message = "cubic".parse::<Hold>().unwrap_err().to_string();
        assert!(message.contains("\"zero_order\", \"linear\""), "{message}");
    }
}

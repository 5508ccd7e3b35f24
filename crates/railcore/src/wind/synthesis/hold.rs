//! The hold of a process sampled every `Δt_w` onto the integration step (physics §9):
//! [`Hold`] (zero-order or linear), its value at any time ([`Hold::weights`], what the
//! coupled run evaluates at the integrator's own times) and the resampling onto a grid of
//! steps ([`hold()`]). Relies on [`crate::error`] only.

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

impl Hold {
    /// The held value at time `t` (s) of `samples` samples taken at `t_j = j·dt_w` (s),
    /// as weights `(j0, j1, w1)`: the value is `(1 − w1)·s[j0] + w1·s[j1]`. Before `t = 0`
    /// the first sample is held, past the last sample the last one. Unlike [`hold()`], `t`
    /// need not lie on a grid of steps: a generalized-α step evaluates its loads at
    /// `t_{n+1−α_f}`, between two steps.
    pub fn weights(self, t: f64, dt_w: f64, samples: usize) -> (usize, usize, f64) {
        let last = samples.saturating_sub(1);
        let u = (t / dt_w).max(0.0);
        let j = (u.floor() as usize).min(last);
        match self {
            Hold::ZeroOrder => (j, j, 0.0),
            Hold::Linear if j < last => (j, j + 1, u - j as f64),
            Hold::Linear => (last, last, 0.0),
        }
    }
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

    fn held(mode: Hold, s: &[f64], t: f64, dt_w: f64) -> f64 {
        let (j0, j1, w1) = mode.weights(t, dt_w, s.len());
        (1.0 - w1) * s[j0] + w1 * s[j1]
    }

    /// On a grid of steps the value at a time is the resampled value: exactly for the
    /// zero-order hold, to round-off for the linear one (the two formulas round apart).
    #[test]
    fn the_value_at_a_step_time_is_the_resampled_value() {
        let s = [1.0, -2.0, 4.0, 0.5];
        let (dt_w, h) = (0.25, 0.0625);
        for mode in [Hold::ZeroOrder, Hold::Linear] {
            let grid = hold(&s, dt_w, h, 20, mode).unwrap();
            for (i, &g) in grid.iter().enumerate() {
                let v = held(mode, &s, i as f64 * h, dt_w);
                match mode {
                    Hold::ZeroOrder => assert_eq!(v, g, "step {i}"),
                    Hold::Linear => assert!((v - g).abs() < 1e-15, "step {i}: {v} vs {g}"),
                }
            }
        }
    }

    /// Between steps: the zero-order hold keeps the sample of its interval, the linear hold
    /// interpolates; before 0 the first sample, past the end the last one.
    #[test]
    fn the_value_between_steps_follows_the_hold() {
        let s = [1.0, -2.0, 4.0];
        let dt_w = 0.05;
        assert_eq!(held(Hold::ZeroOrder, &s, 0.0999, dt_w), -2.0);
        assert_eq!(held(Hold::ZeroOrder, &s, 0.1001, dt_w), 4.0);
        assert!((held(Hold::Linear, &s, 0.075, dt_w) - 1.0).abs() < 1e-12);
        assert!((held(Hold::Linear, &s, 0.01, dt_w) - 0.4).abs() < 1e-12);
        for mode in [Hold::ZeroOrder, Hold::Linear] {
            assert_eq!(held(mode, &s, -1.0, dt_w), 1.0);
            assert_eq!(held(mode, &s, 0.5, dt_w), 4.0);
        }
    }
}

//! The output time grid of a synthesis and the frequency lines it implies ([`Sampling`]:
//! step, number of samples, FFT length, line spacing; see the conventions in
//! [`super`]). Relies on [`crate::error`] only.

use crate::error::{Error, Result, positive};

/// Upper bound on `n_steps`, so that a huge `duration/dt` is an error, not an abort.
pub(super) const MAX_STEPS: usize = 1 << 36;

/// The output time grid: `n_steps` samples `t_p = p·dt`, `p = 0..n_steps` (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sampling {
    pub dt: f64,
    pub n_steps: usize,
}

impl Sampling {
    /// The grid covering `duration` (s) with step `dt` (s): `n_steps = round(duration/dt)`
    /// when `duration/dt` is an integer within 1e-9 relative, else `ceil(duration/dt)`;
    /// at least 2.
    pub fn new(dt: f64, duration: f64) -> Result<Self> {
        positive("dt", dt)?;
        positive("duration", duration)?;
        let ratio = duration / dt;
        let rounded = ratio.round();
        let steps = if (ratio - rounded).abs() <= 1e-9 * rounded {
            rounded
        } else {
            ratio.ceil()
        };
        if steps > MAX_STEPS as f64 {
            return Err(Error::InvalidArgument {
                name: "duration",
                value: duration,
                reason: "duration/dt exceeds 2^36 samples",
            });
        }
        Self::from_steps(dt, (steps as usize).max(2))
    }

    /// The grid of `n_steps` samples (2 ≤ n_steps ≤ 2^36) with step `dt` (s).
    pub fn from_steps(dt: f64, n_steps: usize) -> Result<Self> {
        let s = Self { dt, n_steps };
        s.validate()?;
        Ok(s)
    }

    /// FFT length `M`: the smallest even 7-smooth number `≥ n_steps`.
    pub fn fft_len(&self) -> usize {
        let mut m = self.n_steps + self.n_steps % 2;
        while !is_7_smooth(m) {
            m += 2;
        }
        m
    }

    /// Line spacing `Δn = 1/(M·dt)` (Hz).
    pub fn df(&self) -> f64 {
        1.0 / (self.fft_len() as f64 * self.dt)
    }

    /// Period `T0 = M·dt` (s) of the synthesized processes.
    pub fn period(&self) -> f64 {
        self.fft_len() as f64 * self.dt
    }

    /// Number of frequency lines `N = M/2 − 1` (the mean and Nyquist lines are excluded).
    pub fn n_lines(&self) -> usize {
        self.fft_len() / 2 - 1
    }

    /// Checks a grid built by hand (the fields are public).
    pub(super) fn validate(&self) -> Result<()> {
        positive("sampling.dt", self.dt)?;
        if self.n_steps < 2 || self.n_steps > MAX_STEPS {
            return Err(Error::InvalidArgument {
                name: "sampling.n_steps",
                value: self.n_steps as f64,
                reason: "must be in [2, 2^36]",
            });
        }
        Ok(())
    }
}

fn is_7_smooth(mut m: usize) -> bool {
    for p in [2, 3, 5, 7] {
        while m.is_multiple_of(p) {
            m /= p;
        }
    }
    m == 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fft_len_is_even_and_smooth() {
        let s = Sampling::from_steps(0.05, 12_000).unwrap();
        assert_eq!(s.fft_len(), 12_000);
        let s = Sampling::from_steps(0.05, 12_001).unwrap();
        assert!(s.fft_len() >= 12_002 && s.fft_len().is_multiple_of(2) && is_7_smooth(s.fft_len()));
        assert_eq!(
            Sampling::from_steps(0.1, 1 << 20).unwrap().fft_len(),
            1 << 20
        );
    }
}

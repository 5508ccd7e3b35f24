//! One scalar process by the spectral representation (physics §8.1, [`synthesize`]).
//! Relies on `fft`, [`super::grid`], [`super::psd`] and the seeded phases of
//! [`crate::rng`].

use super::fft::{FftWork, check_output, plan_inverse};
use super::{Sampling, TabulatedPsd};
use crate::error::Result;
use crate::rng::{self, Stream};

/// One zero-mean Gaussian-like process with one-sided PSD `psd` (unit²/Hz) on `sampling`,
/// physics §8.1: `X(p·dt) = Σ_{k=1}^{N} sqrt(2 S(n_k) Δn) cos(2π n_k p·dt + φ_k)`, by one
/// inverse real FFT of length `M` (see the module docs for `M`, `Δn`, `N`).
///
/// `φ_k` is draw `k − 1` of `stream`, so the same stream gives the same phases for any
/// PSD: `synthesize(4·S) == 2·synthesize(S)` exactly. Over one full period (`n_steps = M`)
/// the temporal mean is 0 and the temporal variance is `Σ_k S(n_k) Δn`.
pub fn synthesize(psd: &TabulatedPsd, sampling: Sampling, stream: Stream) -> Result<Vec<f64>> {
    sampling.validate()?;
    let fft = plan_inverse(sampling.fft_len());
    let mut work = FftWork::new(&fft);
    let n_lines = sampling.n_lines();
    let dn = sampling.df();
    let lines = &mut work.spectrum[1..=n_lines];
    rng::unit_phasors(stream, lines);
    let mut s = vec![0.0; n_lines];
    psd.fill_lines(dn, 1, &mut s);
    for (c, &s_k) in lines.iter_mut().zip(&s) {
        // c2r doubles lines 1..M/2-1: input sqrt(2SΔn)/2 = sqrt(SΔn/2).
        *c *= (0.5 * s_k * dn).sqrt();
    }
    let mut out = vec![0.0; sampling.n_steps];
    work.inverse_into(&mut out)?;
    check_output(&out)?;
    Ok(out)
}

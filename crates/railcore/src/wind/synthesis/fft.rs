//! The inverse real FFTs every synthesis path ends with: one planner per thread (plans
//! reused across calls), per-worker scratch, and the check that no output is NaN or
//! infinite. Relies on realfft and [`crate::error`].

use crate::error::{Error, Result, all_finite};
use num_complex::Complex64;
use realfft::{ComplexToReal, RealFftPlanner};
use std::cell::RefCell;
use std::sync::Arc;

thread_local! {
    /// One planner per calling thread: plans (twiddles) are reused across calls.
    static PLANNER: RefCell<RealFftPlanner<f64>> = RefCell::new(RealFftPlanner::new());
}

pub(super) type InverseFft = Arc<dyn ComplexToReal<f64>>;

pub(super) fn plan_inverse(len: usize) -> InverseFft {
    PLANNER.with(|p| p.borrow_mut().plan_fft_inverse(len))
}

/// Scratch of one inverse real FFT; one per worker, reused for every row it handles.
pub(super) struct FftScratch {
    fft: InverseFft,
    /// Full-period signal, used only when the output is shorter than the period.
    signal: Vec<f64>,
    scratch: Vec<Complex64>,
}

impl FftScratch {
    pub(super) fn new(fft: &InverseFft) -> Self {
        Self {
            fft: Arc::clone(fft),
            signal: Vec::new(),
            scratch: fft.make_scratch_vec(),
        }
    }

    /// Inverse transform of `spectrum` (`len/2 + 1` bins, destroyed); the first
    /// `out.len()` samples of the period go to `out`.
    pub(super) fn inverse_into(
        &mut self,
        spectrum: &mut [Complex64],
        out: &mut [f64],
    ) -> Result<()> {
        let len = self.fft.len();
        let found = spectrum.len();
        let fft_error = |_: realfft::FftError| Error::ShapeMismatch {
            name: "fft buffer",
            found,
            expected: len / 2 + 1,
        };
        if out.len() == len {
            return self
                .fft
                .process_with_scratch(spectrum, out, &mut self.scratch)
                .map_err(fft_error);
        }
        self.signal.resize(len, 0.0);
        self.fft
            .process_with_scratch(spectrum, &mut self.signal, &mut self.scratch)
            .map_err(fft_error)?;
        out.copy_from_slice(&self.signal[..out.len()]);
        Ok(())
    }
}

/// An FFT scratch with its own spectrum buffer.
pub(super) struct FftWork {
    pub(super) spectrum: Vec<Complex64>,
    scratch: FftScratch,
}

impl FftWork {
    pub(super) fn new(fft: &InverseFft) -> Self {
        Self {
            spectrum: fft.make_input_vec(),
            scratch: FftScratch::new(fft),
        }
    }

    /// Inverse transform of `self.spectrum` (destroyed) into `out` (first samples).
    pub(super) fn inverse_into(&mut self, out: &mut [f64]) -> Result<()> {
        self.scratch.inverse_into(&mut self.spectrum, out)
    }
}

/// Rejects overflowing PSDs: the output must never carry NaN or infinity.
pub(super) fn check_output(values: &[f64]) -> Result<()> {
    all_finite("synthesized output (PSD too large?)", values)
}

//! Ground (fixed-point) auto-spectra of the along-wind `u` and vertical `w` turbulence
//! (physics §3.3–§3.4), one-sided in Hz. Relies on [`super::terrain`] for the friction velocity.

use super::Component;
use super::terrain::friction_velocity;
use crate::error::{Error, Result};

/// Spectral model of the ground turbulence.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpectrumModel {
    /// `nS/u*² = 200f/(1+50f)^(5/3)`, u only (JTG/T 3360-01 form; default for u).
    Simiu,
    /// Simiu & Scanlan (1996): the form above for f ≤ 0.2, `0.26 f^(−2/3)` above, u only.
    SimiuTwoBranch,
    /// `nS/u*² = 6f/(1+4f)²`, w only (default for w).
    Panofsky,
    /// Kaimal et al. (1972), neutral: u `105f/(1+33f)^(5/3)`, w `2f/(1+5.3 f^(5/3))`.
    Kaimal,
    /// von Kármán with σ_u = √6 u*, σ_w = √1.5 u* and integral length scales (see
    /// [`GroundSpectrum::length_scale`]).
    VonKarman,
}

impl SpectrumModel {
    /// The paper's model for each component: Simiu for u, Panofsky for w [paper / default, assumed].
    pub fn default_for(component: Component) -> Self {
        match component {
            Component::U => Self::Simiu,
            Component::W => Self::Panofsky,
        }
    }
}

impl std::str::FromStr for SpectrumModel {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "simiu" => Ok(Self::Simiu),
            "simiu_two_branch" => Ok(Self::SimiuTwoBranch),
            "panofsky" => Ok(Self::Panofsky),
            "kaimal" => Ok(Self::Kaimal),
            "von_karman" => Ok(Self::VonKarman),
            _ => Err(Error::UnknownName {
                kind: "spectrum model",
                value: s.to_string(),
                expected: "\"simiu\", \"simiu_two_branch\", \"panofsky\", \"kaimal\", \"von_karman\"",
            }),
        }
    }
}

/// The auto-spectrum of one component at one height, ready to evaluate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundSpectrum {
    pub component: Component,
    pub model: SpectrumModel,
    /// Mean wind speed at the height, m/s.
    pub u_mean: f64,
    /// Height above ground, m.
    pub z: f64,
    /// Friction velocity, m/s.
    pub u_star: f64,
    /// Integral length scale used by von Kármán, m.
    pub length_scale: f64,
}

impl GroundSpectrum {
    /// Builds the spectrum of `component` at height `z` (m) over terrain with roughness `z0` (m)
    /// for mean speed `u_mean` (m/s). Rejects a model that does not describe the component.
    pub fn new(
        component: Component,
        model: SpectrumModel,
        u_mean: f64,
        z: f64,
        z0: f64,
    ) -> Result<Self> {
        let u_star = friction_velocity(u_mean, z, z0)?;
        let fits = !matches!(
            (component, model),
            (
                Component::W,
                SpectrumModel::Simiu | SpectrumModel::SimiuTwoBranch
            ) | (Component::U, SpectrumModel::Panofsky)
        );
        if !fits {
            return Err(Error::UnknownName {
                kind: "spectrum model for this component",
                value: format!("{model:?}"),
                expected: "simiu/simiu_two_branch/kaimal/von_karman for u, panofsky/kaimal/von_karman for w",
            });
        }
        Ok(Self {
            component,
            model,
            u_mean,
            z,
            u_star,
            length_scale: Self::length_scale(component, z, z0),
        })
    }

    /// Along-wind integral length scale of EN 1991-1-4 Annex B, `L = 300 (z/200)^(0.67+0.05 ln z0)`
    /// [literature, unchecked]; the vertical one is taken as a tenth of it [default, assumed].
    pub fn length_scale(component: Component, z: f64, z0: f64) -> f64 {
        let l_u = 300.0 * (z.max(1.0) / 200.0).powf(0.67 + 0.05 * z0.ln());
        match component {
            Component::U => l_u,
            Component::W => 0.1 * l_u,
        }
    }

    /// Variance of the model, m²/s² (analytic): 6u*² (Simiu), 1.5u*² (Panofsky), σ² (von Kármán).
    /// `None` where the model has no closed form here (Kaimal, two-branch Simiu).
    pub fn variance(&self) -> Option<f64> {
        let u2 = self.u_star * self.u_star;
        match (self.model, self.component) {
            (SpectrumModel::Simiu, _) => Some(6.0 * u2),
            (SpectrumModel::Panofsky, _) => Some(1.5 * u2),
            (SpectrumModel::VonKarman, Component::U) => Some(6.0 * u2),
            (SpectrumModel::VonKarman, Component::W) => Some(1.5 * u2),
            _ => None,
        }
    }

    /// One-sided PSD `S(n)` at `n` Hz, m²/s³ (= (m/s)²/Hz). Zero at n ≤ 0.
    pub fn psd(&self, n: f64) -> f64 {
        if n <= 0.0 {
            return 0.0;
        }
        let u2 = self.u_star * self.u_star;
        let f = n * self.z / self.u_mean;
        let reduced = match (self.model, self.component) {
            (SpectrumModel::Simiu, _) => simiu(f),
            (SpectrumModel::SimiuTwoBranch, _) if f <= 0.2 => simiu(f),
            (SpectrumModel::SimiuTwoBranch, _) => 0.26 * f.powf(-2.0 / 3.0),
            (SpectrumModel::Panofsky, _) => 6.0 * f / ((1.0 + 4.0 * f) * (1.0 + 4.0 * f)),
            (SpectrumModel::Kaimal, Component::U) => 105.0 * f / (1.0 + 33.0 * f).powf(5.0 / 3.0),
            (SpectrumModel::Kaimal, Component::W) => 2.0 * f / (1.0 + 5.3 * f.powf(5.0 / 3.0)),
            (SpectrumModel::VonKarman, component) => {
                let n_l = n * self.length_scale / self.u_mean;
                let ratio = match component {
                    Component::U => 6.0,
                    Component::W => 1.5,
                };
                ratio * von_karman(component, n_l)
            }
        };
        reduced * u2 / n
    }
}

/// Reduced Simiu spectrum `nS/u*²`.
fn simiu(f: f64) -> f64 {
    200.0 * f / (1.0 + 50.0 * f).powf(5.0 / 3.0)
}

/// Reduced von Kármán spectrum `nS/σ²` in the reduced frequency `n L / U`.
fn von_karman(component: Component, n_l: f64) -> f64 {
    let x2 = n_l * n_l;
    match component {
        Component::U => 4.0 * n_l / (1.0 + 70.8 * x2).powf(5.0 / 6.0),
        Component::W => 4.0 * n_l * (1.0 + 755.2 * x2) / (1.0 + 283.2 * x2).powf(11.0 / 6.0),
    }
}

/// Checks a frequency array: finite and not negative.
pub fn check_frequencies(n: &[f64]) -> Result<()> {
    match n.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
        Some(index) => Err(Error::InvalidArgument {
            name: "n",
            value: n[index],
            reason: "frequencies must be finite and >= 0",
        }),
        None => Ok(()),
    }
}

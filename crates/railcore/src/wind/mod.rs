//! Wind: the turbulent field seen by a fixed point and by the running vehicle, and the
//! synthesis of its time histories.
//!
//! * [`terrain`]: terrain categories, mean-wind profile, friction velocity.
//! * [`spectra`]: ground (fixed-point) auto-spectra of u and w.
//! * [`coherence`]: the Davenport coherence between fixed points.
//! * [`moving`]: spectra and cross-spectra relative to the running vehicle (physics §5–§6).
//! * [`synthesis`]: FFT-based spectral representation, one process and multi-point fields (§8).

pub mod coherence;
pub mod moving;
pub mod spectra;
pub mod synthesis;
pub mod terrain;

/// Turbulence component: `U` along the mean wind (lateral to the car), `W` vertical.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Component {
    U,
    W,
}

impl std::str::FromStr for Component {
    type Err = crate::Error;
    fn from_str(s: &str) -> crate::Result<Self> {
        match s {
            "u" => Ok(Self::U),
            "w" => Ok(Self::W),
            _ => Err(crate::Error::UnknownName {
                kind: "component",
                value: s.to_string(),
                expected: "\"u\", \"w\"",
            }),
        }
    }
}

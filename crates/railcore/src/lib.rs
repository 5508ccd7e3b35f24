//! # railcore
//!
//! The numerical core of railwind, a simulator of rail vehicles running over bridges in
//! turbulent crosswind. Pure Rust: no Python types here; the `railwind-py` crate translates.
//!
//! Data flow of one run (see `docs/` and the physics specification):
//!
//! 1. [`wind`]: ground spectra and coherence ([`wind::spectra`], [`wind::coherence`]), the
//!    spectra and cross-spectra relative to the running vehicle ([`wind::moving`]), and the
//!    spectral-representation synthesis of load processes and multi-point fields
//!    ([`wind::synthesis`]).
//! 2. [`contact`]: wheel–rail profiles, contact search and tables, Hertz normal contact and
//!    Kalker/FASTSIM creep forces; [`contact::WheelsetContact`] is the integrator's entry point.
//! 3. [`solver`]: the [`solver::Model`] contract (`M q̈ + C q̇ + K q = f(t, q, q̇)`), the
//!    generalized-α integrator with Newton iterations, the static solver and the eigenmodes.
//! 4. [`vehicle`]: the multibody car (car body, bogie frames, wheelsets, suspension): its
//!    constant `M`, `C`, `K`, nonlinear suspension forces, loads and named eigenmodes.
//! 5. [`bridge`]: the multi-span box-girder bridge (3-D FE spans, modal reduction, rail and
//!    mid-span rows, wind-load mapping) and the moving-load verification vehicles.
//! 6. [`track`]: German track irregularity spectra, seeded samples and measured profiles.
//! 7. [`system`]: the coupled car–track–bridge [`solver::Model`] (contact per wheelset, rails
//!    following the deck with irregularities, held wind loads) and [`system::simulate`]:
//!    static equilibrium with steady rolling, integration, channels, derailment stop.
//!
//! Conventions: SI units; frequencies in Hz; one-sided PSDs with `sigma^2 = ∫ S(n) dn`;
//! every random quantity comes from a named, seeded stream ([`rng`]) so that results do not
//! depend on the number of threads.

pub mod bridge;
pub mod contact;
pub mod error;
pub mod linalg;
pub mod memory;
pub mod params;
pub mod rng;
pub mod solver;
pub mod system;
pub mod track;
pub mod vehicle;
pub mod wind;

pub use error::{Error, Result};

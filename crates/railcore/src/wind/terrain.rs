//! Terrain categories of JTG/T 3360-01-2018 (§4.2), the power-law mean-wind profile and the
//! friction velocity of the log law (physics §3.1–§3.2). Owns no state; relies on nothing
//! but [`crate::error`].

use crate::error::{Error, Result, positive};

/// von Kármán's constant.
pub const KARMAN: f64 = 0.4;

/// Terrain category A–D of JTG/T 3360-01-2018 [checked, physics §3.1].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Terrain {
    A,
    B,
    C,
    D,
}

impl Terrain {
    /// Power-law exponent α0 of the mean-wind profile.
    pub fn alpha(self) -> f64 {
        match self {
            Self::A => 0.12,
            Self::B => 0.16,
            Self::C => 0.22,
            Self::D => 0.30,
        }
    }

    /// Roughness length z0, m.
    pub fn z0(self) -> f64 {
        match self {
            Self::A => 0.01,
            Self::B => 0.05,
            Self::C => 0.30,
            Self::D => 1.00,
        }
    }

    /// Terrain factor k_c of the code's basic wind speed.
    pub fn kc(self) -> f64 {
        match self {
            Self::A => 1.174,
            Self::B => 1.000,
            Self::C => 0.785,
            Self::D => 0.564,
        }
    }
}

impl std::str::FromStr for Terrain {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "A" | "a" => Ok(Self::A),
            "B" | "b" => Ok(Self::B),
            "C" | "c" => Ok(Self::C),
            "D" | "d" => Ok(Self::D),
            _ => Err(Error::UnknownName {
                kind: "terrain",
                value: s.to_string(),
                expected: "\"A\", \"B\", \"C\", \"D\"",
            }),
        }
    }
}

/// Mean wind speed at height `z` from the speed `u10` at 10 m: `U(z) = U10 (z/10)^α0`, m/s.
pub fn mean_wind(u10: f64, z: f64, terrain: Terrain) -> Result<f64> {
    positive("U10", u10)?;
    positive("z", z)?;
    Ok(u10 * (z / 10.0).powf(terrain.alpha()))
}

/// Friction velocity of the log law, `u* = κ U(z) / ln(z/z0)`, m/s (physics §3.2).
pub fn friction_velocity(u_z: f64, z: f64, z0: f64) -> Result<f64> {
    positive("U", u_z)?;
    positive("z", z)?;
    positive("z0", z0)?;
    if z <= z0 {
        return Err(Error::InvalidArgument {
            name: "z",
            value: z,
            reason: "must be above the roughness length z0",
        });
    }
    Ok(KARMAN * u_z / (z / z0).ln())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_velocity_of_the_base_case_matches_the_table() {
        // physics §3.2: u* = 0.06677 U for terrain B at 20 m.
        let u_star = friction_velocity(25.0, 20.0, Terrain::B.z0()).unwrap();
        assert!((u_star - 1.669).abs() < 5e-4, "{u_star}");
    }

    #[test]
    fn height_below_roughness_is_rejected() {
        assert!(friction_velocity(25.0, 0.04, 0.05).is_err());
    }

    #[test]
    fn profile_reproduces_the_reference_speed() {
        // physics §3.1: U_s10 = 25 / 2^0.16 = 22.38 m/s gives 25 m/s at 20 m.
        let u = mean_wind(25.0 / 2f64.powf(0.16), 20.0, Terrain::B).unwrap();
        assert!((u - 25.0).abs() < 1e-12);
    }
}

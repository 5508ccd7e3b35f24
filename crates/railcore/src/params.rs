//! The parameter contract shared by every parameter set that crosses the boundary: flat
//! names, one per quantity, read and written through one table of slots.
//!
//! Owns the trait [`Params`] and the [`Slot`] of one value. A parameter set names its
//! default set and lists its values as `(name, slot)` pairs; the trait derives the names
//! ([`Params::keys`]), reading and writing one value ([`Params::get`], [`Params::set`]), a
//! complete set from pairs ([`Params::from_pairs`]) and the pairs of a set
//! ([`Params::to_pairs`]). Bindings and configuration files use these names, so a key is
//! read in one place per set. Relies on [`crate::error`] only.

use crate::error::{Error, Result};

/// Where one parameter lives in its set.
#[derive(Debug)]
pub enum Slot<'a> {
    /// A real value.
    Real(&'a mut f64),
    /// A count (a whole number ≥ 0), read and written as a real value.
    Count(&'a mut usize),
}

impl Slot<'_> {
    /// The value as a real number.
    pub fn value(&self) -> f64 {
        match self {
            Slot::Real(v) => **v,
            Slot::Count(n) => **n as f64,
        }
    }

    /// Writes `value`; a count takes only a whole number ≥ 0.
    ///
    /// Errors: `InvalidArgument` naming `name` for a count that is not a whole number ≥ 0.
    fn write(self, name: &'static str, value: f64) -> Result<()> {
        match self {
            Slot::Real(v) => *v = value,
            Slot::Count(n) => {
                if !(value.is_finite() && value >= 0.0 && value.fract() == 0.0) {
                    return Err(Error::InvalidArgument {
                        name,
                        value,
                        reason: "must be a whole number >= 0",
                    });
                }
                *n = value as usize;
            }
        }
        Ok(())
    }
}

/// A parameter set with flat names, one per quantity.
pub trait Params: Clone {
    /// What a name is, for an unknown name's error, e.g. `"vehicle parameter"`.
    const KIND: &'static str;
    /// The valid names in words, for an unknown name's error.
    const EXPECTED: &'static str;
    /// The reason given for a parameter missing from [`Params::from_pairs`].
    const MISSING: &'static str = "missing: every parameter must be given";

    /// The default set.
    fn defaults() -> Self;

    /// Every parameter as `(name, slot)`, in file order.
    fn slots(&mut self) -> Vec<(&'static str, Slot<'_>)>;

    /// Checks a complete set; the default accepts every set.
    ///
    /// Errors: `InvalidArgument` naming the first offending parameter.
    fn validate(&self) -> Result<()> {
        Ok(())
    }

    /// The names of all parameters, in file order.
    fn keys() -> Vec<&'static str> {
        Self::defaults()
            .slots()
            .into_iter()
            .map(|(k, _)| k)
            .collect()
    }

    /// The value of parameter `key`.
    ///
    /// Errors: `UnknownName` for a key that is not a parameter.
    fn get(&self, key: &str) -> Result<f64> {
        let mut copy = self.clone();
        copy.slots()
            .into_iter()
            .find(|(k, _)| *k == key)
            .map(|(_, slot)| slot.value())
            .ok_or_else(|| unknown::<Self>(key))
    }

    /// Sets parameter `key` to `value` (no validation; see [`Params::validate`]).
    ///
    /// Errors: `UnknownName` for a key that is not a parameter; `InvalidArgument` for a
    /// count that is not a whole number ≥ 0.
    fn set(&mut self, key: &str, value: f64) -> Result<()> {
        match self.slots().into_iter().find(|(k, _)| *k == key) {
            Some((name, slot)) => slot.write(name, value),
            None => Err(unknown::<Self>(key)),
        }
    }

    /// Every parameter as `(name, value)`, in file order.
    fn to_pairs(&self) -> Vec<(&'static str, f64)> {
        let mut copy = self.clone();
        copy.slots()
            .into_iter()
            .map(|(k, slot)| (k, slot.value()))
            .collect()
    }

    /// A complete set from `(name, value)` pairs; every parameter must appear exactly once.
    /// Validated.
    ///
    /// Errors: `UnknownName` for a name that is not a parameter, `InvalidArgument` naming a
    /// missing or repeated parameter, and those of [`Params::set`] and [`Params::validate`].
    fn from_pairs(pairs: &[(String, f64)]) -> Result<Self> {
        let mut p = Self::defaults();
        let keys = Self::keys();
        let mut seen = vec![false; keys.len()];
        for (key, value) in pairs {
            let at = keys
                .iter()
                .position(|k| k == key)
                .ok_or_else(|| unknown::<Self>(key))?;
            if seen[at] {
                return Err(Error::InvalidArgument {
                    name: keys[at],
                    value: *value,
                    reason: "given twice",
                });
            }
            seen[at] = true;
            p.set(key, *value)?;
        }
        if let Some(at) = seen.iter().position(|s| !s) {
            return Err(Error::InvalidArgument {
                name: keys[at],
                value: f64::NAN,
                reason: Self::MISSING,
            });
        }
        p.validate()?;
        Ok(p)
    }
}

/// The error of a name that `P` does not have.
pub fn unknown<P: Params>(key: &str) -> Error {
    Error::UnknownName {
        kind: P::KIND,
        value: key.to_string(),
        expected: P::EXPECTED,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Clone, PartialEq)]
    struct Pair {
        length: f64,
        count: usize,
    }

    impl Params for Pair {
        const KIND: &'static str = "test parameter";
        const EXPECTED: &'static str = "length or count";
        fn defaults() -> Self {
            Self {
                length: 1.5,
                count: 2,
            }
        }
        fn slots(&mut self) -> Vec<(&'static str, Slot<'_>)> {
            vec![
                ("length", Slot::Real(&mut self.length)),
                ("count", Slot::Count(&mut self.count)),
            ]
        }
    }

    #[test]
    fn keys_get_set_and_pairs_agree() {
        assert_eq!(Pair::keys(), ["length", "count"]);
        let mut p = Pair::defaults();
        p.set("count", 7.0).unwrap();
        assert_eq!(p.get("count").unwrap(), 7.0);
        assert_eq!(p.to_pairs(), [("length", 1.5), ("count", 7.0)]);
        let pairs: Vec<(String, f64)> = p
            .to_pairs()
            .into_iter()
            .map(|(k, v)| (k.to_string(), v))
            .collect();
        assert_eq!(Pair::from_pairs(&pairs).unwrap(), p);
    }

    #[test]
    fn unknown_missing_repeated_and_fractional_fail() {
        let mut p = Pair::defaults();
        assert!(matches!(
            p.set("lenght", 1.0),
            Err(Error::UnknownName { .. })
        ));
        assert!(matches!(p.get("x"), Err(Error::UnknownName { .. })));
        assert!(matches!(
            p.set("count", 2.5),
            Err(Error::InvalidArgument { name: "count", .. })
        ));
        let one = [("length".to_string(), 1.0)];
        assert!(matches!(
            Pair::from_pairs(&one),
            Err(Error::InvalidArgument { name: "count", .. })
        ));
        let twice = [("length".to_string(), 1.0), ("length".to_string(), 2.0)];
        assert!(matches!(
            Pair::from_pairs(&twice),
            Err(Error::InvalidArgument {
                reason: "given twice",
                ..
            })
        ));
    }
}

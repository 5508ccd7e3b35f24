//! Fallible allocation of the large buffers (irregularity grids, synthesized fields, recorded
//! channels): a request the allocator cannot meet, or whose size overflows, becomes
//! [`Error::Allocation`] instead of aborting the process. The caller's size limits (a share
//! of the machine's memory) are checked before the call, at the edge; this is the backstop.

use crate::error::{Error, Result};

/// An empty vector with room for `n` elements of `T`, or `Allocation` naming `what`.
pub fn with_capacity<T>(what: &'static str, n: usize) -> Result<Vec<T>> {
    let mut v = Vec::new();
    reserve(what, &mut v, n)?;
    Ok(v)
}

/// `n` zeros, or `Allocation` naming `what`.
pub fn zeros(what: &'static str, n: usize) -> Result<Vec<f64>> {
    let mut v = with_capacity(what, n)?;
    v.resize(n, 0.0);
    Ok(v)
}

/// Room for `additional` more elements in `v`, or `Allocation` naming `what`.
pub fn reserve<T>(what: &'static str, v: &mut Vec<T>, additional: usize) -> Result<()> {
    v.try_reserve_exact(additional)
        .map_err(|_| Error::Allocation {
            what,
            bytes: (additional as f64) * std::mem::size_of::<T>() as f64,
        })
}

/// `a · b` elements, or `Allocation` naming `what` when the product overflows `usize`.
pub fn count(what: &'static str, a: usize, b: usize) -> Result<usize> {
    a.checked_mul(b).ok_or(Error::Allocation {
        what,
        bytes: a as f64 * b as f64 * 8.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_impossible_request_is_an_error_not_an_abort() {
        let e = zeros("test buffer", usize::MAX / 16).unwrap_err();
        assert!(matches!(
            e,
            Error::Allocation {
                what: "test buffer",
                ..
            }
        ));
        assert!(e.to_string().contains("test buffer"), "{e}");
    }

    #[test]
    fn an_overflowing_count_is_an_error() {
        assert!(count("grid", usize::MAX / 2, 3).is_err());
        assert_eq!(count("grid", 4, 5).unwrap(), 20);
    }

    #[test]
    fn zeros_are_zeros_of_the_requested_length() {
        assert_eq!(zeros("z", 3).unwrap(), vec![0.0; 3]);
    }
}

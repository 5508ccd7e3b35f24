//! Degree-of-freedom indexing of the car: which bodies there are, which motions each body
//! has, and where each motion sits in the state vector.
//!
//! Owns [`Body`], [`Motion`], [`DofSet`] and [`Layout`]. Relies on [`crate::error`] only.
//! Seven rigid bodies in this order: the car body, the front and rear bogie frames, and
//! wheelsets 1–4 (1 leading, 1–2 under the front bogie). Each body has lateral `y`, vertical `z`, roll,
//! pitch and yaw (35 DOF), or in addition longitudinal `x` (42 DOF). The DOFs of one body are
//! contiguous, in the order x, y, z, roll, pitch, yaw (x absent in the 35-DOF set). A
//! wheelset's pitch is the perturbation of its spin about the axle.

/// One of the seven rigid bodies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Body {
    CarBody,
    /// Bogie frame 0 (front, at `+l_c`) or 1 (rear, at `−l_c`).
    Bogie(usize),
    /// Wheelset 0..4 from the front: 0 and 1 under bogie 0, 2 and 3 under bogie 1.
    Wheelset(usize),
}

/// Number of bodies of the car.
pub const N_BODIES: usize = 7;

impl Body {
    /// All bodies in state order.
    pub const ALL: [Body; N_BODIES] = [
        Body::CarBody,
        Body::Bogie(0),
        Body::Bogie(1),
        Body::Wheelset(0),
        Body::Wheelset(1),
        Body::Wheelset(2),
        Body::Wheelset(3),
    ];

    /// Position in [`Body::ALL`] (0..7).
    pub fn id(self) -> usize {
        match self {
            Body::CarBody => 0,
            Body::Bogie(i) => 1 + i.min(1),
            Body::Wheelset(i) => 3 + i.min(3),
        }
    }

    /// A short name: `carbody`, `bogie1`, `bogie2`, `wheelset1` … `wheelset4`.
    pub fn name(self) -> String {
        match self {
            Body::CarBody => "carbody".to_string(),
            Body::Bogie(i) => format!("bogie{}", i + 1),
            Body::Wheelset(i) => format!("wheelset{}", i + 1),
        }
    }
}

impl std::str::FromStr for Body {
    type Err = crate::Error;
    /// A body by its [`Body::name`].
    fn from_str(s: &str) -> crate::Result<Self> {
        Body::ALL
            .into_iter()
            .find(|b| b.name() == s)
            .ok_or_else(|| crate::Error::UnknownName {
                kind: "body",
                value: s.to_string(),
                expected: "\"carbody\", \"bogie1\", \"bogie2\", \"wheelset1\", \"wheelset2\", \
                           \"wheelset3\", \"wheelset4\"",
            })
    }
}

/// A rigid-body motion: translations along and small rotations about the track axes
/// (x forward, y to the left, z up; right-handed).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Motion {
    Longitudinal,
    Lateral,
    Vertical,
    Roll,
    Pitch,
    Yaw,
}

impl Motion {
    /// The six motions in local order (index = 0..6 of a body's full DOF vector).
    pub const ALL: [Motion; 6] = [
        Motion::Longitudinal,
        Motion::Lateral,
        Motion::Vertical,
        Motion::Roll,
        Motion::Pitch,
        Motion::Yaw,
    ];

    /// Local index 0..6 (x, y, z, roll, pitch, yaw).
    pub fn local(self) -> usize {
        self as usize
    }

    /// `x`, `y`, `z`, `roll`, `pitch`, `yaw`.
    pub fn name(self) -> &'static str {
        ["x", "y", "z", "roll", "pitch", "yaw"][self.local()]
    }

    /// Whether the motion belongs to the lateral block (y, roll, yaw), which decouples
    /// from the vertical block (x, z, pitch) for a car symmetric about its centre plane.
    pub fn is_lateral(self) -> bool {
        matches!(self, Motion::Lateral | Motion::Roll | Motion::Yaw)
    }
}

/// Which DOF set the car uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DofSet {
    /// y, z, roll, pitch, yaw per body: 35 DOF; the longitudinal motion follows the running
    /// speed exactly.
    Reduced35,
    /// x, y, z, roll, pitch, yaw per body: 42 DOF.
    Full42,
}

impl DofSet {
    /// From the DOF count 35 or 42.
    ///
    /// Errors: `InvalidArgument` for any other count.
    pub fn from_count(n: usize) -> crate::Result<Self> {
        match n {
            35 => Ok(Self::Reduced35),
            42 => Ok(Self::Full42),
            _ => Err(crate::Error::InvalidArgument {
                name: "dofs",
                value: n as f64,
                reason: "must be 35 or 42",
            }),
        }
    }
}

/// The DOF indexing of one car.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    pub set: DofSet,
}

impl Layout {
    pub fn new(set: DofSet) -> Self {
        Self { set }
    }

    /// DOFs per body: 5 or 6.
    pub fn per_body(&self) -> usize {
        match self.set {
            DofSet::Reduced35 => 5,
            DofSet::Full42 => 6,
        }
    }

    /// Total DOF count: 35 or 42.
    pub fn n_dofs(&self) -> usize {
        N_BODIES * self.per_body()
    }

    /// Index of the first DOF of `body`.
    pub fn start(&self, body: Body) -> usize {
        body.id() * self.per_body()
    }

    /// State index of `motion` of `body`, or `None` for `x` in the 35-DOF set.
    pub fn index(&self, body: Body, motion: Motion) -> Option<usize> {
        let local = match (self.set, motion) {
            (DofSet::Reduced35, Motion::Longitudinal) => return None,
            (DofSet::Reduced35, m) => m.local() - 1,
            (DofSet::Full42, m) => m.local(),
        };
        Some(self.start(body) + local)
    }

    /// The body and motion of state index `i` (`None` beyond the last DOF).
    pub fn dof(&self, i: usize) -> Option<(Body, Motion)> {
        let body = *Body::ALL.get(i / self.per_body())?;
        let local = i % self.per_body();
        let motion = match self.set {
            DofSet::Reduced35 => Motion::ALL[local + 1],
            DofSet::Full42 => Motion::ALL[local],
        };
        Some((body, motion))
    }

    /// Names of all DOFs in state order, `body.motion` (e.g. `carbody.roll`).
    pub fn dof_names(&self) -> Vec<String> {
        (0..self.n_dofs())
            .filter_map(|i| self.dof(i))
            .map(|(b, m)| format!("{}.{}", b.name(), m.name()))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_and_dof_are_inverse() {
        for set in [DofSet::Reduced35, DofSet::Full42] {
            let l = Layout::new(set);
            for i in 0..l.n_dofs() {
                let (b, m) = l.dof(i).unwrap();
                assert_eq!(l.index(b, m), Some(i));
            }
        }
        let l = Layout::new(DofSet::Reduced35);
        assert_eq!(l.index(Body::CarBody, Motion::Longitudinal), None);
        assert_eq!(l.index(Body::Wheelset(3), Motion::Yaw), Some(34));
    }
}

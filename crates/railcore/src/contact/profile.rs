//! Wheel and rail profiles as data: the points, what they describe, where they came from,
//! and the readers of plain two-column text/CSV and of SIMPACK `.prw`/`.prr` files.
//! Owns [`Profile`] and its validation; the smooth representation is [`super::spline`],
//! the analytic LMA/60N definitions are [`super::analytic`].
//!
//! # Convention (all profiles, after reading)
//!
//! CONTACT's canonical right-side orientation, in metres:
//!
//! * `y`: lateral, strictly increasing, **positive towards the field side**. Wheel: origin at
//!   the taping line (nominal rolling circle), flange at negative `y`. Rail: origin at the
//!   profile's reference point (crown top or head axis), gauge side at negative `y`.
//! * `z`: **positive downward**. Wheel: rolling radius `r = r0 + z`. Rail: depth below the
//!   reference point.
//!
//! Files are read in millimetres by default (`scale = 1e-3`); every error names the file
//! and the line.

use crate::error::{Error, Result};

/// What a profile describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProfileKind {
    Wheel,
    Rail,
}

impl std::str::FromStr for ProfileKind {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "wheel" => Ok(Self::Wheel),
            "rail" => Ok(Self::Rail),
            _ => Err(Error::UnknownName {
                kind: "profile kind",
                value: s.to_string(),
                expected: "\"wheel\", \"rail\"",
            }),
        }
    }
}

/// Fewest points a usable profile may have.
pub const MIN_POINTS: usize = 10;

/// A wheel or rail profile in the canonical orientation (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    pub kind: ProfileKind,
    /// Lateral coordinate, m, strictly increasing, positive to the field side.
    pub y: Vec<f64>,
    /// Height, m, positive downward.
    pub z: Vec<f64>,
    /// Rail only: tangent of the inclination already built into the points (1/40 for the
    /// Manchester UIC60 file, 0 for an upright head). The contact model rotates the rail by
    /// the difference to the track's inclination.
    pub inclination: f64,
    /// Where the points came from (file name or generator), for messages and provenance.
    pub name: String,
}

/// Options for plain two-column files.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextOptions {
    pub kind: ProfileKind,
    /// Metres per file unit (1e-3 for millimetres).
    pub scale: f64,
    /// The file's `z` points upward (away from the rail for a wheel): flip it.
    pub z_up: bool,
    /// The file's `y` points towards the track centre: mirror it.
    pub mirror_y: bool,
    /// Tangent of the inclination built into a rail file.
    pub inclination: f64,
}

impl Profile {
    /// A profile from points given in the canonical orientation (either order of `y`).
    /// `lines` are the source lines of the points, for messages (`None`: point indices).
    pub fn new(
        kind: ProfileKind,
        mut y: Vec<f64>,
        mut z: Vec<f64>,
        inclination: f64,
        name: &str,
        lines: Option<Vec<usize>>,
    ) -> Result<Self> {
        let line_of = |i: usize| lines.as_ref().map_or(i + 1, |l| l[i]);
        let fail = |line: usize, reason: String| Error::Profile {
            file: name.to_string(),
            line,
            reason,
        };
        if y.len() != z.len() {
            return Err(fail(
                0,
                format!("{} y values but {} z values", y.len(), z.len()),
            ));
        }
        if y.len() < MIN_POINTS {
            return Err(fail(
                0,
                format!(
                    "too short: {} points, at least {MIN_POINTS} needed",
                    y.len()
                ),
            ));
        }
        if let Some(i) = (0..y.len()).find(|&i| !(y[i].is_finite() && z[i].is_finite())) {
            return Err(fail(
                line_of(i),
                format!("non-finite point ({}, {})", y[i], z[i]),
            ));
        }
        if !inclination.is_finite() || inclination.abs() > 0.2 {
            return Err(Error::InvalidArgument {
                name: "inclination",
                value: inclination,
                reason: "must be finite with |tan| <= 0.2",
            });
        }
        let increasing = y[1] > y[0];
        if let Some(i) = (1..y.len()).find(|&i| (y[i] > y[i - 1]) != increasing || y[i] == y[i - 1])
        {
            return Err(fail(
                line_of(i),
                format!(
                    "lateral coordinate not monotone: y = {} after {} (the profile must be a function z(y))",
                    y[i],
                    y[i - 1]
                ),
            ));
        }
        if !increasing {
            y.reverse();
            z.reverse();
        }
        Ok(Self {
            kind,
            y,
            z,
            inclination,
            name: name.to_string(),
        })
    }

    /// Reads a profile file: SIMPACK `.prw`/`.prr` by extension, otherwise two columns with
    /// the options given (`options` is needed for text files and ignored for SIMPACK ones).
    pub fn read(path: &std::path::Path, options: Option<TextOptions>) -> Result<Self> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| Error::Profile {
            file: name.clone(),
            line: 0,
            reason: format!("unreadable: {e}"),
        })?;
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        if ext == "prw" || ext == "prr" {
            let inclination = options.map_or(0.0, |o| o.inclination);
            return parse_simpack(&text, &name, inclination);
        }
        let options = options.ok_or_else(|| Error::Profile {
            file: name.clone(),
            line: 0,
            reason: "a two-column file needs its kind (wheel or rail)".to_string(),
        })?;
        parse_columns(&text, &name, options)
    }
}

/// Splits a line of numbers separated by blanks, tabs, commas or semicolons.
fn numbers(line: &str) -> Option<Vec<f64>> {
    line.split(|c: char| c.is_whitespace() || c == ',' || c == ';')
        .filter(|s| !s.is_empty())
        .map(|s| s.parse::<f64>().ok())
        .collect()
}

/// Plain two-column text or CSV: `y z` per line; blank lines and lines starting with `#`,
/// `!` or `%` are skipped, and so is one non-numeric header line before the first point.
pub fn parse_columns(text: &str, name: &str, options: TextOptions) -> Result<Profile> {
    crate::error::positive("scale", options.scale)?;
    let (mut y, mut z, mut lines) = (Vec::new(), Vec::new(), Vec::new());
    let mut header_used = false;
    for (index, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with(['#', '!', '%']) {
            continue;
        }
        match numbers(line) {
            Some(v) if v.len() >= 2 => {
                let sy = if options.mirror_y { -1.0 } else { 1.0 };
                let sz = if options.z_up { -1.0 } else { 1.0 };
                y.push(sy * v[0] * options.scale);
                z.push(sz * v[1] * options.scale);
                lines.push(index + 1);
            }
            None if y.is_empty() && !header_used => header_used = true,
            _ => {
                return Err(Error::Profile {
                    file: name.to_string(),
                    line: index + 1,
                    reason: format!("expected two numbers, found {line:?}"),
                });
            }
        }
    }
    Profile::new(options.kind, y, z, options.inclination, name, Some(lines))
}

/// SIMPACK rail-wheel profile (`.prw` wheel, `.prr` rail), version 1: the header's `type`,
/// the spline block's `shift.y/z`, `mirror.y/z`, `inversion`, `bound.*` and `units.len.f`
/// are applied; `z` is positive downward in these files, as in ours.
pub fn parse_simpack(text: &str, name: &str, inclination: f64) -> Result<Profile> {
    let fail = |line: usize, reason: String| Error::Profile {
        file: name.to_string(),
        line,
        reason,
    };
    let mut settings = std::collections::HashMap::new();
    let (mut y, mut z, mut lines) = (Vec::new(), Vec::new(), Vec::new());
    let mut in_points = false;
    // Keys are qualified by their block: `header.type` is the profile type, while the
    // spline block's `type` is that of the original data file.
    let mut section = String::new();
    for (index, raw) in text.lines().enumerate() {
        let line = raw.split('!').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        if let Some(block) = line.strip_suffix(".begin") {
            in_points = block == "point";
            if !in_points {
                section = block.to_string();
            }
        } else if line == "point.end" {
            in_points = false;
        } else if in_points {
            match numbers(line) {
                Some(v) if v.len() >= 2 => {
                    y.push(v[0]);
                    z.push(v[1]);
                    lines.push(index + 1);
                }
                _ => return Err(fail(index + 1, format!("expected a point, found {line:?}"))),
            }
        } else if let Some((key, value)) = line.split_once('=') {
            let value = value.trim().trim_matches('\'');
            if let Ok(v) = value.parse::<f64>() {
                let key = key.trim();
                let key = if section == "header" {
                    format!("header.{key}")
                } else {
                    key.to_string()
                };
                settings.insert(key, (v, index + 1));
            }
        }
    }
    let get = |key: &str, default: f64| settings.get(key).map_or(default, |s| s.0);
    let kind = match settings.get("header.type") {
        Some((v, _)) if *v == 1.0 => ProfileKind::Wheel,
        Some((v, _)) if *v == 0.0 => ProfileKind::Rail,
        Some((v, line)) => {
            return Err(fail(
                *line,
                format!("type = {v}: expected 0 (rail) or 1 (wheel)"),
            ));
        }
        None => {
            return Err(fail(
                0,
                "no 'type' in the header: not a SIMPACK profile".to_string(),
            ));
        }
    };
    if y.is_empty() {
        return Err(fail(
            0,
            "no points between point.begin and point.end".to_string(),
        ));
    }
    if get("rotate", 0.0) != 0.0 {
        let line = settings["rotate"].1;
        return Err(fail(line, "rotate != 0 is not supported".to_string()));
    }
    let unit = get("units.len.f", 1e3);
    if !(unit.is_finite() && unit > 0.0) {
        return Err(fail(
            settings.get("units.len.f").map_or(0, |s| s.1),
            format!("units.len.f = {unit}"),
        ));
    }
    let (sy, sz) = (get("shift.y", 0.0), get("shift.z", 0.0));
    let (my, mz) = (get("mirror.y", 0.0) == 1.0, get("mirror.z", 0.0) == 1.0);
    let (ylo, yhi) = (get("bound.y.min", 1.0), get("bound.y.max", 0.0));
    let (zlo, zhi) = (get("bound.z.min", 1.0), get("bound.z.max", 0.0));
    let (mut yy, mut zz, mut ll) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..y.len() {
        let (py, pz) = (y[i] + sy, z[i] + sz);
        // SIMPACK treats a bound pair with min > max as "no bound".
        if (ylo <= yhi && !(ylo..=yhi).contains(&py)) || (zlo <= zhi && !(zlo..=zhi).contains(&pz))
        {
            continue;
        }
        yy.push(if my { -py } else { py } / unit);
        zz.push(if mz { -pz } else { pz } / unit);
        ll.push(lines[i]);
    }
    // `inversion` only reverses the order, which Profile::new normalizes anyway.
    Profile::new(kind, yy, zz, inclination, name, Some(ll))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts() -> TextOptions {
        TextOptions {
            kind: ProfileKind::Rail,
            scale: 1e-3,
            z_up: false,
            mirror_y: false,
            inclination: 0.0,
        }
    }

    #[test]
    fn reads_csv_with_header_and_reverses_descending_order() {
        let mut text = String::from("y_mm,z_mm\n");
        for i in 0..12 {
            text += &format!("{},{}\n", 10 - i, 0.1 * i as f64);
        }
        let p = parse_columns(&text, "t.csv", opts()).unwrap();
        assert_eq!(p.y.len(), 12);
        assert!((p.y[0] + 0.001).abs() < 1e-15 && (p.z[0] - 1.1e-3).abs() < 1e-15);
    }

    #[test]
    fn names_the_line_that_breaks_monotony() {
        let mut text = String::new();
        for i in 0..12 {
            let y = if i == 7 { 3.0 } else { i as f64 };
            text += &format!("{y} 0\n");
        }
        let err = parse_columns(&text, "bad.txt", opts())
            .unwrap_err()
            .to_string();
        assert!(err.contains("bad.txt") && err.contains("line 8"), "{err}");
    }

    #[test]
    fn names_a_garbled_line() {
        let err = parse_columns("1 2\n3 x\n", "g.txt", opts())
            .unwrap_err()
            .to_string();
        assert!(err.contains("line 2"), "{err}");
    }
}

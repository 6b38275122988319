//! Leg-stiffness schedules: the scaled leg stiffness as a function of the slope (report
//! §2.2.3: "the stiffness of the legs should be tuned to the slope").

use crate::error::{Error, Result, ensure_finite};

/// A rule `K(γ)` giving the scaled leg stiffness (`k L/((M + m) g)`, dimensionless, see
/// [`super::CompliantParams::with_compliant_legs`]) for a slope γ (rad). Built only by the
/// validating [`StiffnessSchedule::fit_line`] and [`StiffnessSchedule::lookup`] (the variants
/// can be matched, not constructed, outside this crate; serialised, not deserialised).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum StiffnessSchedule {
    /// `K(γ) = intercept + slope · γ`, clamped to `[k_min, k_max]`.
    #[non_exhaustive]
    Line {
        /// `K` at γ = 0.
        intercept: f64,
        /// `dK/dγ` (1/rad).
        slope: f64,
        /// Smallest `K` the rule gives.
        k_min: f64,
        /// Largest `K` the rule gives.
        k_max: f64,
    },
    /// The `K` of the nearest tabulated slope (ties: the one listed first).
    #[non_exhaustive]
    Lookup {
        /// `(γ, K)` pairs.
        table: Vec<(f64, f64)>,
    },
}

fn check_points(points: &[(f64, f64)]) -> Result<()> {
    if points.is_empty() {
        return Err(Error::Empty {
            name: "schedule points",
        });
    }
    for &(g, k) in points {
        ensure_finite("schedule slope", g)?;
        ensure_finite("schedule stiffness", k)?;
    }
    Ok(())
}

impl StiffnessSchedule {
    /// The least-squares line through `(γ, K)` points, clamped to `k_range`:
    ///
    /// ```text
    /// b = Σ (γ − γ̄)(K − K̄) / Σ (γ − γ̄)²   (0 if all γ are equal),   a = K̄ − b γ̄
    /// ```
    ///
    /// # Errors
    /// [`Error::Empty`] without points; [`Error::NonFinite`] for a non-finite point or bound;
    /// [`Error::InvalidRange`] for `k_range[0] > k_range[1]`.
    ///
    /// ```
    /// use gait_limit_cycle::compliant::StiffnessSchedule;
    /// let s = StiffnessSchedule::fit_line(&[(0.005, 320.0), (0.013, 100.0)], [50.0, 400.0])?;
    /// assert!((s.stiffness_at(0.009) - 210.0).abs() < 1e-9);
    /// assert_eq!(s.stiffness_at(0.1), 50.0); // clamped
    /// # Ok::<(), gait_limit_cycle::Error>(())
    /// ```
    pub fn fit_line(points: &[(f64, f64)], k_range: [f64; 2]) -> Result<Self> {
        check_points(points)?;
        ensure_finite("schedule k_min", k_range[0])?;
        ensure_finite("schedule k_max", k_range[1])?;
        if k_range[0] > k_range[1] {
            return Err(Error::InvalidRange {
                name: "schedule stiffness range",
                min: k_range[0],
                max: k_range[1],
                count: 2,
            });
        }
        let n = points.len() as f64;
        let (mx, my) = (
            points.iter().map(|p| p.0).sum::<f64>() / n,
            points.iter().map(|p| p.1).sum::<f64>() / n,
        );
        let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
        let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        let b = if sxx > 0.0 { sxy / sxx } else { 0.0 };
        Ok(Self::Line {
            intercept: my - b * mx,
            slope: b,
            k_min: k_range[0],
            k_max: k_range[1],
        })
    }

    /// The lookup table of `(γ, K)` points.
    ///
    /// # Errors
    /// [`Error::Empty`] without points; [`Error::NonFinite`] for a non-finite point.
    pub fn lookup(points: &[(f64, f64)]) -> Result<Self> {
        check_points(points)?;
        Ok(Self::Lookup {
            table: points.to_vec(),
        })
    }

    /// The scaled leg stiffness at slope `slope_rad`.
    pub fn stiffness_at(&self, slope_rad: f64) -> f64 {
        match self {
            Self::Line {
                intercept,
                slope,
                k_min,
                k_max,
            } => (intercept + slope * slope_rad).clamp(*k_min, *k_max),
            Self::Lookup { table } => {
                table
                    .iter()
                    .fold(None::<(f64, f64)>, |b, p| match b {
                        // ties within 1e-12 rad keep the earlier entry
                        Some(b) if (b.0 - slope_rad).abs() <= (p.0 - slope_rad).abs() + 1e-12 => {
                            Some(b)
                        }
                        _ => Some(*p),
                    })
                    .map_or(f64::NAN, |p| p.1) // not reached: `lookup` refuses an empty table
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fitted line of points on a line is that line (round-off, 1e-9 on K ≈ 300); the
    /// lookup gives the nearest entry and the earlier one on a tie; bad input is typed.
    #[test]
    fn line_and_lookup() {
        let pts: Vec<(f64, f64)> = (0..5)
            .map(|i| {
                let g = 0.005 + 0.002 * f64::from(i);
                (g, 400.0 - 2e4 * g)
            })
            .collect();
        let line = StiffnessSchedule::fit_line(&pts, [0.0, 1e3]).unwrap();
        for &(g, k) in &pts {
            assert!((line.stiffness_at(g) - k).abs() < 1e-9);
        }
        assert_eq!(line.stiffness_at(-1.0), 1e3);
        let same = StiffnessSchedule::fit_line(&[(0.01, 5.0), (0.01, 7.0)], [0.0, 10.0]).unwrap();
        assert_eq!(same.stiffness_at(0.3), 6.0);
        let table = StiffnessSchedule::lookup(&[(0.005, 1.0), (0.009, 2.0)]).unwrap();
        assert_eq!(table.stiffness_at(0.0), 1.0);
        assert_eq!(table.stiffness_at(0.0071), 2.0);
        assert_eq!(table.stiffness_at(0.007), 1.0);
        assert!(matches!(
            StiffnessSchedule::lookup(&[]),
            Err(Error::Empty { .. })
        ));
        assert!(StiffnessSchedule::fit_line(&pts, [2.0, 1.0]).is_err());
        assert!(StiffnessSchedule::fit_line(&[(f64::NAN, 1.0)], [0.0, 1.0]).is_err());
    }
}

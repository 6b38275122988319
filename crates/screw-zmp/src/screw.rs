//! Screws (axis + pitch), lines, and the screw of a wrench (Poinsot's theorem), report §6.3.

use nalgebra::{Point3, Vector3};

use crate::error::{Error, Result, check_f64, check_overflow, check_overflow_vec, check_vec};
use crate::spatial::{UnitAxis, Wrench};

/// An (undirected) line `(Δ) = { r + α ω | α ∈ ℝ }` (m). The direction's sign only fixes the
/// sign convention of intensities on it.
///
/// # Examples
/// ```
/// use nalgebra::Point3;
/// use screw_zmp::{Line, UnitAxis};
/// let l = Line::new(Point3::new(1.0, 0.0, 0.0), UnitAxis::z())?;
/// approx::assert_relative_eq!(l.distance_to_point(&Point3::origin()), 1.0, epsilon = 1e-15);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "LineRepr")
)]
pub struct Line {
    point: Point3<f64>,
    direction: UnitAxis,
}

/// The serialised fields of a [`Line`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct LineRepr {
    point: Point3<f64>,
    direction: UnitAxis,
}

#[cfg(feature = "serde")]
impl TryFrom<LineRepr> for Line {
    type Error = Error;
    fn try_from(r: LineRepr) -> Result<Self> {
        Self::new(r.point, r.direction)
    }
}

impl Line {
    /// A line through `point` (m) along `direction`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite point.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Point3;
    /// assert!(screw_zmp::Line::new(Point3::new(f64::NAN, 0.0, 0.0), screw_zmp::UnitAxis::x()).is_err());
    /// ```
    pub fn new(point: Point3<f64>, direction: UnitAxis) -> Result<Self> {
        check_vec("point", &point.coords)?;
        Ok(Self { point, direction })
    }

    /// The stored point r on the line (m).
    ///
    /// # Examples
    /// ```
    /// let l = screw_zmp::Line::new(nalgebra::Point3::new(1.0, 2.0, 3.0), screw_zmp::UnitAxis::x())?;
    /// assert_eq!(l.point().y, 2.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn point(&self) -> &Point3<f64> {
        &self.point
    }

    /// The unit direction ω.
    ///
    /// # Examples
    /// ```
    /// let l = screw_zmp::Line::new(nalgebra::Point3::origin(), screw_zmp::UnitAxis::y())?;
    /// assert_eq!(l.direction().into_inner().y, 1.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn direction(&self) -> UnitAxis {
        self.direction
    }

    /// The point of the line closest to `q` (m).
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Point3;
    /// let l = screw_zmp::Line::new(Point3::new(1.0, 0.0, 5.0), screw_zmp::UnitAxis::z())?;
    /// assert_eq!(l.closest_point_to(&Point3::origin()), Point3::new(1.0, 0.0, 0.0));
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn closest_point_to(&self, q: &Point3<f64>) -> Point3<f64> {
        let w = self.direction.as_vector();
        self.point + w * (q - self.point).dot(w)
    }

    /// Distance (m) from `q` to the line.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Point3;
    /// let l = screw_zmp::Line::new(Point3::origin(), screw_zmp::UnitAxis::x())?;
    /// approx::assert_relative_eq!(l.distance_to_point(&Point3::new(7.0, 3.0, 4.0)), 5.0, epsilon = 1e-15);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn distance_to_point(&self, q: &Point3<f64>) -> f64 {
        (q - self.closest_point_to(q)).norm()
    }
}

/// The pitch λ of a screw (m): the ratio moment/force along the axis; `Infinite` for a pure
/// moment (λ → ∞, report §6.3, eq. 6.5).
///
/// # Examples
/// ```
/// use screw_zmp::Pitch;
/// assert_eq!(Pitch::Finite(-0.07).finite(), Some(-0.07));
/// assert_eq!(Pitch::Infinite.finite(), None);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Pitch {
    /// A finite pitch λ (m).
    Finite(f64),
    /// λ = ∞: the wrench is a pure moment.
    Infinite,
}

impl Pitch {
    /// The finite value, if any.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(screw_zmp::Pitch::Finite(0.0).finite(), Some(0.0));
    /// ```
    pub fn finite(self) -> Option<f64> {
        match self {
            Pitch::Finite(l) => Some(l),
            Pitch::Infinite => None,
        }
    }
}

/// A screw `S = (ω, r, λ)`: an axis and a pitch (report §6.3). `S` and `(−ω, r, λ)` are the
/// same screw; the direction only fixes the sign convention of intensities.
///
/// # Examples
/// ```
/// use nalgebra::Point3;
/// use screw_zmp::{Line, Pitch, Screw, UnitAxis};
/// let s = Screw::new(Line::new(Point3::origin(), UnitAxis::z())?, Pitch::Finite(0.1))?;
/// assert_eq!(s.pitch(), Pitch::Finite(0.1));
/// # Ok::<(), screw_zmp::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "ScrewRepr")
)]
pub struct Screw {
    axis: Line,
    pitch: Pitch,
}

/// The serialised fields of a [`Screw`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct ScrewRepr {
    axis: Line,
    pitch: Pitch,
}

#[cfg(feature = "serde")]
impl TryFrom<ScrewRepr> for Screw {
    type Error = Error;
    fn try_from(r: ScrewRepr) -> Result<Self> {
        Self::new(r.axis, r.pitch)
    }
}

impl Screw {
    /// A screw on `axis` with `pitch`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a `Pitch::Finite` that is NaN or ±∞ (use `Pitch::Infinite`).
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Point3;
    /// use screw_zmp::{Line, Pitch, Screw, UnitAxis};
    /// let axis = Line::new(Point3::origin(), UnitAxis::z())?;
    /// assert!(Screw::new(axis, Pitch::Finite(f64::INFINITY)).is_err());
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn new(axis: Line, pitch: Pitch) -> Result<Self> {
        if let Pitch::Finite(l) = pitch {
            check_f64("pitch", l)?;
        }
        Ok(Self { axis, pitch })
    }

    /// The axis (Δ).
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Point3;
    /// use screw_zmp::{Line, Pitch, Screw, UnitAxis};
    /// let s = Screw::new(Line::new(Point3::origin(), UnitAxis::z())?, Pitch::Infinite)?;
    /// assert_eq!(s.axis().direction(), UnitAxis::z());
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn axis(&self) -> &Line {
        &self.axis
    }

    /// The pitch λ.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Point3;
    /// use screw_zmp::{Line, Pitch, Screw, UnitAxis};
    /// let s = Screw::new(Line::new(Point3::origin(), UnitAxis::z())?, Pitch::Infinite)?;
    /// assert_eq!(s.pitch(), Pitch::Infinite);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn pitch(&self) -> Pitch {
        self.pitch
    }

    /// The unit-intensity wrench on this screw (6.2) (v = 1, or v* = 1 for infinite pitch).
    ///
    /// # Errors
    /// [`Error::NonFiniteDerived`] if `r ∧ ω + λ ω` overflows.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// use screw_zmp::{Line, Pitch, Screw, UnitAxis};
    /// let s = Screw::new(Line::new(Point3::new(0.0, 1.0, 0.0), UnitAxis::z())?, Pitch::Finite(0.5))?;
    /// let w = s.unit_wrench()?;
    /// approx::assert_relative_eq!(*w.moment(), Vector3::new(1.0, 0.0, 0.5), epsilon = 1e-15);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn unit_wrench(&self) -> Result<Wrench> {
        Wrench::on_screw(self, 1.0)
    }
}

impl Wrench {
    /// A wrench of intensity `v` on screw `S` (6.2):
    ///
    /// ```text
    /// ʳᵉᶠW = v ( (r ∧ ω; ω) + λ (ω; 0) )          finite λ
    /// ʳᵉᶠW = v* (ω; 0)                            λ = ∞, v = pseudo-intensity v* = |M|  (6.5)
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite intensity, [`Error::NonFiniteDerived`] on overflow.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// use screw_zmp::{Line, Pitch, Screw, UnitAxis, Wrench};
    /// let s = Screw::new(Line::new(Point3::new(1.0, 0.0, 0.0), UnitAxis::z())?, Pitch::Finite(-0.07))?;
    /// let w = Wrench::on_screw(&s, 35.0)?;
    /// approx::assert_relative_eq!(w.moment().z, -0.07 * 35.0, epsilon = 1e-12);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn on_screw(screw: &Screw, intensity: f64) -> Result<Wrench> {
        check_f64("intensity", intensity)?;
        let w = screw.axis.direction.into_inner();
        let (moment, force) = match screw.pitch {
            Pitch::Finite(l) => (
                intensity * (screw.axis.point.coords.cross(&w) + l * w),
                intensity * w,
            ),
            Pitch::Infinite => (intensity * w, Vector3::zeros()),
        };
        check_overflow_vec("moment", &moment)?;
        check_overflow_vec("force", &force)?;
        Wrench::new(moment, force)
    }

    /// A pure force of intensity `v` (N) on `axis` (pitch 0), eq. (6.4): `W = v (r ∧ ω; ω)`.
    ///
    /// # Errors
    /// As [`Wrench::on_screw`].
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Point3;
    /// use screw_zmp::{Line, UnitAxis, Wrench};
    /// let w = Wrench::pure_force(&Line::new(Point3::new(0.0, 2.0, 0.0), UnitAxis::x())?, 3.0)?;
    /// assert_eq!(w.moment().z, -6.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn pure_force(axis: &Line, intensity: f64) -> Result<Wrench> {
        Wrench::on_screw(
            &Screw {
                axis: *axis,
                pitch: Pitch::Finite(0.0),
            },
            intensity,
        )
    }

    /// A pure moment of pseudo-intensity `v* = |M|` (N·m) about direction ω, eq. (6.5):
    /// `W = v* (ω; 0)` (the axis position drops out).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite pseudo-intensity.
    ///
    /// # Examples
    /// ```
    /// use screw_zmp::{UnitAxis, Wrench};
    /// let w = Wrench::pure_moment(UnitAxis::z(), 2.4)?;
    /// assert_eq!((w.moment().z, w.force().norm()), (2.4, 0.0));
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn pure_moment(direction: UnitAxis, pseudo_intensity: f64) -> Result<Wrench> {
        check_f64("pseudo_intensity", pseudo_intensity)?;
        Wrench::new(direction.into_inner() * pseudo_intensity, Vector3::zeros())
    }

    /// The screw of the wrench and its intensity (Poinsot's theorem, report §6.3). For f ≠ 0:
    ///
    /// ```text
    /// ω = f/|f|,  v = |f|,  λ = m·f/|f|²,  r₀ = f ∧ m/|f|²  (the axis point closest to the origin)
    /// ```
    ///
    /// For f = 0, m ≠ 0: pitch ∞, ω = m/|m|, pseudo-intensity v* = |m|, axis through the origin
    /// (any parallel axis represents the same pure moment).
    ///
    /// # Errors
    /// [`Error::ZeroWrench`] for W = 0; [`Error::NonFinite`] for non-finite components;
    /// [`Error::NonFiniteDerived`] when f is so small that λ or r₀ overflow.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// use screw_zmp::Wrench;
    /// let w = Wrench::new(Vector3::new(0.0, -35.0, -2.4), Vector3::new(0.0, 0.0, 35.0))?; // force through (1,0,·)
    /// let s = w.screw_form()?;
    /// approx::assert_relative_eq!(s.pitch_m().unwrap(), -2.4 / 35.0, epsilon = 1e-15);
    /// approx::assert_relative_eq!(s.axis_point_closest_to_origin(), Point3::new(1.0, 0.0, 0.0), epsilon = 1e-15);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn screw_form(&self) -> Result<WrenchOnScrew> {
        check_vec("moment", self.moment())?;
        check_vec("force", self.force())?;
        let f = *self.force();
        let m = *self.moment();
        let fs = f.amax();
        if fs == 0.0 {
            let ms = m.amax();
            if ms == 0.0 {
                return Err(Error::ZeroWrench);
            }
            let dir = UnitAxis::new(m)?;
            let v = (m / ms).norm() * ms;
            check_overflow("pseudo_intensity", v)?;
            let axis = Line {
                point: Point3::origin(),
                direction: dir,
            };
            return Ok(WrenchOnScrew {
                screw: Screw {
                    axis,
                    pitch: Pitch::Infinite,
                },
                intensity: v,
            });
        }
        // scaled arithmetic: fh = f/fs has max component 1, so |fh|² ∈ [1, 3].
        let fh = f / fs;
        let f2h = fh.norm_squared();
        let v = fh.norm() * fs;
        let pitch = m.dot(&fh) / f2h / fs;
        let r0 = fh.cross(&m) / f2h / fs;
        check_overflow("intensity", v)?;
        check_overflow("pitch", pitch)?;
        check_overflow_vec("axis point", &r0)?;
        let dir = UnitAxis::new(fh)?;
        let axis = Line {
            point: Point3::from(r0),
            direction: dir,
        };
        Ok(WrenchOnScrew {
            screw: Screw {
                axis,
                pitch: Pitch::Finite(pitch),
            },
            intensity: v,
        })
    }
}

/// A wrench written as an intensity on a screw: the output of [`Wrench::screw_form`].
///
/// The graphical quantities of report Figures 6.1/6.2 are [`WrenchOnScrew::force_magnitude`]
/// (|F|, arrow length), [`WrenchOnScrew::moment_along_axis`] (signed moment λv, disc distance)
/// and the pitch λ.
///
/// # Examples
/// ```
/// use nalgebra::Vector3;
/// let s = screw_zmp::Wrench::new(Vector3::new(0.0, 0.0, -2.4), Vector3::new(0.0, 0.0, 35.0))?.screw_form()?;
/// approx::assert_relative_eq!(s.force_magnitude(), 35.0, epsilon = 1e-15);
/// approx::assert_relative_eq!(s.moment_along_axis(), -2.4, epsilon = 1e-15);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WrenchOnScrew {
    /// The screw; its axis point is the one closest to the origin, its direction f/|f|.
    pub screw: Screw,
    /// Intensity v = |f| (N) for a finite pitch; pseudo-intensity v* = |m| (N·m) for λ = ∞.
    pub intensity: f64,
}

impl WrenchOnScrew {
    /// The pitch λ (m), `None` for a pure moment.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// let s = screw_zmp::Wrench::new(Vector3::z(), Vector3::zeros())?.screw_form()?;
    /// assert_eq!(s.pitch_m(), None);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn pitch_m(&self) -> Option<f64> {
        self.screw.pitch.finite()
    }

    /// |F| (N); 0 for a pure moment.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// let s = screw_zmp::Wrench::new(Vector3::zeros(), Vector3::new(3.0, 4.0, 0.0))?.screw_form()?;
    /// approx::assert_relative_eq!(s.force_magnitude(), 5.0, epsilon = 1e-15);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn force_magnitude(&self) -> f64 {
        match self.screw.pitch {
            Pitch::Finite(_) => self.intensity.abs(),
            Pitch::Infinite => 0.0,
        }
    }

    /// Signed moment along the axis direction, `M·ω = λ v` (N·m); `v*` for a pure moment.
    /// Its absolute value is the report's |M| (distance between the discs of Fig. 6.1b).
    /// For a moment within a few ulps of `f64::MAX` the product `λ v` may round to ±∞.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// let s = screw_zmp::Wrench::new(Vector3::new(0.0, 0.0, 2.0), Vector3::new(0.0, 0.0, 4.0))?.screw_form()?;
    /// approx::assert_relative_eq!(s.moment_along_axis(), 2.0, epsilon = 1e-15);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn moment_along_axis(&self) -> f64 {
        match self.screw.pitch {
            Pitch::Finite(l) => l * self.intensity,
            Pitch::Infinite => self.intensity,
        }
    }

    /// The point of the axis closest to the origin of the frame (m), `r₀ = f ∧ m / |f|²`.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// let w = screw_zmp::Wrench::from_force_at_point(&Point3::new(0.5, 0.0, 2.0), &Vector3::z())?;
    /// approx::assert_relative_eq!(w.screw_form()?.axis_point_closest_to_origin(), Point3::new(0.5, 0.0, 0.0), epsilon = 1e-15);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn axis_point_closest_to_origin(&self) -> Point3<f64> {
        self.screw.axis.point
    }

    /// Rebuilds the wrench from screw and intensity (6.2); the inverse of
    /// [`Wrench::screw_form`] up to rounding.
    ///
    /// # Errors
    /// [`Error::NonFiniteDerived`] on overflow.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// let w = screw_zmp::Wrench::new(Vector3::new(1.0, -2.0, 0.5), Vector3::new(0.3, 0.1, 9.0))?;
    /// let back = w.screw_form()?.to_wrench()?;
    /// approx::assert_relative_eq!(back.to_angular_first(), w.to_angular_first(), epsilon = 1e-14);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn to_wrench(&self) -> Result<Wrench> {
        Wrench::on_screw(&self.screw, self.intensity)
    }
}

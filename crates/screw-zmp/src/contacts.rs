//! Several contacts (double support, a hexapod's stance feet): the net contact wrench, the
//! centre of pressure, and the support polygon (report §6.2).
//!
//! For point contacts `(p_i, f_i)` with every `p_i` on the ground plane, the ZMP of the net
//! wrench equals the centre of pressure: with `m_Q = Σ (p_i − Q) ∧ f_i`,
//!
//! ```text
//! n ∧ m_Q / (n·F) = Σ [ (p_i − Q)(n·f_i) − f_i (n·(p_i − Q)) ] / Σ n·f_i = Σ (p_i − Q)(n·f_i) / Σ n·f_i
//! ```
//!
//! because `n·(p_i − Q) = 0` — friction (tangential) forces included.
//!
//! **Caveat (report §6.2).** The ZMP strictly inside the support polygon says only that the
//! stance foot (feet) will not *start to rotate* about an edge. It is neither necessary nor
//! sufficient for walking without falling: a biped with unactuated ankles falls with its ZMP
//! inside, and a human-like gait rolls over the heel and toe edges (ZMP on the edge) without
//! falling.

use nalgebra::{DMatrix, DVector, Matrix3, Point3, Vector3};

use crate::error::{Error, Result, check_f64, check_overflow, check_overflow_vec, check_vec};
use crate::spatial::Wrench;
use crate::zmp::{GroundPlane, ZmpOptions};

/// A point contact: a force `f` (N) applied at `p_AoP_A` (m), both in frame A.
///
/// # Examples
/// ```
/// use nalgebra::{Point3, Vector3};
/// let c = screw_zmp::PointContact::new(Point3::new(0.1, 0.0, 0.0), Vector3::new(0.0, 0.0, 100.0))?;
/// assert_eq!(c.wrench()?.moment().y, -10.0);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "PointContactRepr")
)]
pub struct PointContact {
    point: Point3<f64>,
    force: Vector3<f64>,
}

/// The serialised fields of a [`PointContact`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct PointContactRepr {
    point: Point3<f64>,
    force: Vector3<f64>,
}

#[cfg(feature = "serde")]
impl TryFrom<PointContactRepr> for PointContact {
    type Error = Error;
    fn try_from(r: PointContactRepr) -> Result<Self> {
        Self::new(r.point, r.force)
    }
}

impl PointContact {
    /// A contact force `force` (N) at `point` (m).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite component.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// assert!(screw_zmp::PointContact::new(Point3::origin(), Vector3::new(0.0, f64::NAN, 1.0)).is_err());
    /// ```
    pub fn new(point: Point3<f64>, force: Vector3<f64>) -> Result<Self> {
        check_vec("contact point", &point.coords)?;
        check_vec("contact force", &force)?;
        Ok(Self { point, force })
    }

    /// The contact point (m).
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// let c = screw_zmp::PointContact::new(Point3::new(1.0, 2.0, 0.0), Vector3::z())?;
    /// assert_eq!(c.point().y, 2.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn point(&self) -> &Point3<f64> {
        &self.point
    }

    /// The contact force (N).
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// let c = screw_zmp::PointContact::new(Point3::origin(), Vector3::new(0.0, 0.0, 5.0))?;
    /// assert_eq!(c.force().z, 5.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn force(&self) -> &Vector3<f64> {
        &self.force
    }

    /// The contact's wrench about the origin Ao, `(p ∧ f; f)` (6.4).
    ///
    /// # Errors
    /// [`Error::NonFiniteDerived`] if `p ∧ f` overflows.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// let c = screw_zmp::PointContact::new(Point3::new(0.0, 1.0, 0.0), Vector3::new(0.0, 0.0, 2.0))?;
    /// assert_eq!(c.wrench()?.moment().x, 2.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn wrench(&self) -> Result<Wrench> {
        Wrench::from_force_at_point(&self.point, &self.force)
    }
}

/// The net wrench `Σ (p_i ∧ f_i; f_i)` of point contacts, about Ao, in A (6.6).
///
/// # Errors
/// [`Error::Empty`] for no contacts, [`Error::NonFiniteDerived`] on overflow.
///
/// # Examples
/// ```
/// use nalgebra::{Point3, Vector3};
/// use screw_zmp::{net_wrench, PointContact};
/// let c = [
///     PointContact::new(Point3::new(0.0, 0.1, 0.0), Vector3::new(0.0, 0.0, 300.0))?,
///     PointContact::new(Point3::new(0.0, -0.1, 0.0), Vector3::new(0.0, 0.0, 100.0))?,
/// ];
/// let w = net_wrench(&c)?;
/// approx::assert_relative_eq!(w.moment().x, 20.0, epsilon = 1e-13);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
pub fn net_wrench(contacts: &[PointContact]) -> Result<Wrench> {
    if contacts.is_empty() {
        return Err(Error::Empty { name: "contacts" });
    }
    let mut total = Wrench::zero();
    for c in contacts {
        total = total.plus(&c.wrench()?);
    }
    check_overflow_vec("net moment", total.moment())?;
    check_overflow_vec("net force", total.force())?;
    Ok(total)
}

/// The centre of pressure of point contacts on `plane`: the normal-force-weighted mean of the
/// contact points projected onto the plane,
///
/// ```text
/// CoP = Σ (n·f_i) proj(p_i) / Σ (n·f_i)
/// ```
///
/// It equals [`crate::zmp_on_plane`] of [`net_wrench`] when all contact points lie in the plane.
///
/// # Errors
/// [`Error::Empty`] for no contacts; [`Error::NormalForceBelowThreshold`] when the total normal
/// force is below the threshold of `opts`; [`Error::NonFiniteDerived`].
///
/// # Examples
/// ```
/// use nalgebra::{Point3, Vector3};
/// use screw_zmp::{center_of_pressure, GroundPlane, PointContact, ZmpOptions};
/// let c = [
///     PointContact::new(Point3::new(0.0, 0.1, 0.0), Vector3::new(5.0, 0.0, 300.0))?,
///     PointContact::new(Point3::new(0.0, -0.1, 0.0), Vector3::new(0.0, 2.0, 100.0))?,
/// ];
/// let cop = center_of_pressure(&c, &GroundPlane::horizontal(), &ZmpOptions::default())?;
/// approx::assert_relative_eq!(cop.y, 0.05, epsilon = 1e-15);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
pub fn center_of_pressure(
    contacts: &[PointContact],
    plane: &GroundPlane,
    opts: &ZmpOptions,
) -> Result<Point3<f64>> {
    if contacts.is_empty() {
        return Err(Error::Empty { name: "contacts" });
    }
    let n = plane.normal().into_inner();
    let mut total = 0.0;
    let mut weighted = Vector3::zeros();
    for c in contacts {
        let fn_i = n.dot(c.force());
        let d = plane.project(c.point()) - plane.point();
        total += fn_i;
        weighted += d * fn_i;
    }
    check_overflow("total normal force", total)?;
    check_overflow_vec("weighted points", &weighted)?;
    check_f64("min_normal_force", opts.min_normal_force())?;
    if total < opts.min_normal_force() || total == 0.0 {
        return Err(Error::NormalForceBelowThreshold {
            normal_force: total,
            threshold: opts.min_normal_force(),
        });
    }
    let cop = plane.point() + weighted / total;
    check_overflow_vec("centre of pressure", &cop.coords)?;
    Ok(cop)
}

/// Where a point lies relative to a [`SupportPolygon`].
///
/// # Examples
/// ```
/// use nalgebra::Point3;
/// use screw_zmp::{GroundPlane, PolygonLocation, SupportPolygon};
/// let seg = SupportPolygon::new(&[Point3::origin(), Point3::new(0.2, 0.0, 0.0)], GroundPlane::horizontal(), 1e-9)?;
/// assert_eq!(seg.location(&Point3::new(0.1, 0.0, 0.0)), PolygonLocation::OnEdge); // no interior
/// # Ok::<(), screw_zmp::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum PolygonLocation {
    /// Strictly inside (farther than the edge tolerance from the boundary).
    Inside,
    /// On the boundary within the edge tolerance: the foot may start to rotate about this edge.
    OnEdge,
    /// Outside (the ZMP cannot be there for a unilateral contact; see the §6.2 caveat).
    Outside,
}

/// The support polygon: the convex hull of contact points projected onto the ground plane
/// (report §6.2). See the module caveat: ZMP-in-polygon says whether the feet start to rotate,
/// not whether the robot falls.
///
/// Degenerate hulls are allowed: one point, or a segment (two or collinear points); they have
/// no interior, so a point is at best [`PolygonLocation::OnEdge`].
///
/// # Examples
/// ```
/// use nalgebra::Point3;
/// use screw_zmp::{GroundPlane, PolygonLocation, SupportPolygon};
/// let foot = [
///     Point3::new(-0.05, -0.04, 0.0), Point3::new(0.15, -0.04, 0.0),
///     Point3::new(0.15, 0.04, 0.0), Point3::new(-0.05, 0.04, 0.0),
/// ];
/// let s = SupportPolygon::new(&foot, GroundPlane::horizontal(), 1e-9)?;
/// assert_eq!(s.location(&Point3::new(0.0, 0.0, 0.0)), PolygonLocation::Inside);
/// assert_eq!(s.location(&Point3::new(0.15, 0.0, 0.0)), PolygonLocation::OnEdge);
/// approx::assert_relative_eq!(s.signed_distance(&Point3::new(0.0, 0.0, 0.0)), 0.04, epsilon = 1e-15);
/// approx::assert_relative_eq!(s.signed_distance(&Point3::new(0.25, 0.0, 0.0)), -0.1, epsilon = 1e-15);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "SupportPolygonRepr")
)]
pub struct SupportPolygon {
    plane: GroundPlane,
    basis: (Vector3<f64>, Vector3<f64>),
    /// Hull vertices in plane coordinates (e₁, e₂) about Q, counter-clockwise about n.
    hull: Vec<[f64; 2]>,
    edge_tolerance: f64,
}

/// The serialised fields of a [`SupportPolygon`], checked by its constructor on deserialisation.
/// The hull vertices are mapped back to points on the plane and the hull is recomputed (equal
/// to round-off); the tangent `basis` is derived from the plane (the serialised one is ignored).
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct SupportPolygonRepr {
    plane: GroundPlane,
    hull: Vec<[f64; 2]>,
    edge_tolerance: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<SupportPolygonRepr> for SupportPolygon {
    type Error = Error;
    fn try_from(r: SupportPolygonRepr) -> Result<Self> {
        let (e1, e2) = r.plane.tangent_basis();
        let points: Vec<Point3<f64>> = r
            .hull
            .iter()
            .map(|uv| r.plane.point() + e1 * uv[0] + e2 * uv[1])
            .collect();
        Self::new(&points, r.plane, r.edge_tolerance)
    }
}

impl SupportPolygon {
    /// The convex hull of `points` (m) projected onto `plane`; `edge_tolerance_m` (m) is the
    /// distance from the boundary within which a point counts as on the edge.
    ///
    /// # Errors
    /// [`Error::Empty`] for no points, [`Error::NonFinite`] for a non-finite point or tolerance,
    /// [`Error::Negative`] for a negative tolerance, [`Error::NonFiniteDerived`].
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Point3;
    /// use screw_zmp::{GroundPlane, SupportPolygon};
    /// assert!(SupportPolygon::new(&[], GroundPlane::horizontal(), 0.0).is_err());
    /// let s = SupportPolygon::new(&[Point3::new(1.0, 0.0, 0.3)], GroundPlane::horizontal(), 0.0)?;
    /// assert_eq!(s.vertices(), vec![Point3::new(1.0, 0.0, 0.0)]);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn new(points: &[Point3<f64>], plane: GroundPlane, edge_tolerance_m: f64) -> Result<Self> {
        check_f64("edge_tolerance", edge_tolerance_m)?;
        if edge_tolerance_m < 0.0 {
            return Err(Error::Negative {
                name: "edge_tolerance",
                value: edge_tolerance_m,
            });
        }
        if points.is_empty() {
            return Err(Error::Empty {
                name: "support points",
            });
        }
        let basis = plane.tangent_basis();
        let mut pts = Vec::with_capacity(points.len());
        for p in points {
            check_vec("support point", &p.coords)?;
            let d = p - plane.point();
            let uv = [d.dot(&basis.0), d.dot(&basis.1)];
            if !(uv[0].is_finite() && uv[1].is_finite()) {
                return Err(Error::NonFiniteDerived {
                    name: "support point",
                    value: f64::NAN,
                });
            }
            pts.push(uv);
        }
        Ok(Self {
            plane,
            basis,
            hull: convex_hull(pts),
            edge_tolerance: edge_tolerance_m,
        })
    }

    /// The hull vertices on the plane (m), counter-clockwise about the normal.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Point3;
    /// use screw_zmp::{GroundPlane, SupportPolygon};
    /// let pts = [Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0), Point3::new(0.2, 0.2, 0.0)];
    /// assert_eq!(SupportPolygon::new(&pts, GroundPlane::horizontal(), 0.0)?.vertices().len(), 3);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn vertices(&self) -> Vec<Point3<f64>> {
        self.hull.iter().map(|uv| self.to_point(uv)).collect()
    }

    /// The area of the polygon (m²); 0 for a point or a segment; +∞ if it exceeds `f64::MAX`
    /// (coordinates beyond ~1e154 m), never NaN.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Point3;
    /// use screw_zmp::{GroundPlane, SupportPolygon};
    /// let pts = [Point3::new(0.0, 0.0, 0.0), Point3::new(2.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)];
    /// approx::assert_relative_eq!(SupportPolygon::new(&pts, GroundPlane::horizontal(), 0.0)?.area(), 1.0, epsilon = 1e-15);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn area(&self) -> f64 {
        let h = &self.hull;
        if h.len() < 3 {
            return 0.0;
        }
        // Shoelace formula; beyond RESCALE_ABOVE on coordinates scaled to at most 1, so that
        // the cross products do not overflow into ∞ − ∞ = NaN; the result is then +∞ only
        // when the area itself exceeds f64::MAX.
        let scale = coord_scale(h);
        if scale <= RESCALE_ABOVE {
            let mut a = 0.0;
            for i in 0..h.len() {
                let (p, q) = (h[i], h[(i + 1) % h.len()]);
                a += p[0] * q[1] - p[1] * q[0];
            }
            return 0.5 * a;
        }
        let mut a = 0.0;
        for i in 0..h.len() {
            let (p, q) = (h[i], h[(i + 1) % h.len()]);
            a += (p[0] / scale) * (q[1] / scale) - (p[1] / scale) * (q[0] / scale);
        }
        if a == 0.0 {
            return 0.0;
        }
        0.5 * a * scale * scale
    }

    /// Signed distance (m) of the projection of `q` onto the plane from the polygon boundary:
    /// positive inside (the stability margin), negative outside, 0 on the boundary.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Point3;
    /// use screw_zmp::{GroundPlane, SupportPolygon};
    /// let seg = SupportPolygon::new(&[Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0)], GroundPlane::horizontal(), 0.0)?;
    /// approx::assert_relative_eq!(seg.signed_distance(&Point3::new(0.5, 0.3, 0.0)), -0.3, epsilon = 1e-15);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn signed_distance(&self, q: &Point3<f64>) -> f64 {
        let d = q - self.plane.point();
        let x = [d.dot(&self.basis.0), d.dot(&self.basis.1)];
        let h = &self.hull;
        match h.len() {
            1 => -dist2(x, h[0]),
            2 => -segment_distance(x, h[0], h[1]),
            len => {
                let mut inside = true;
                let mut best = f64::INFINITY;
                for i in 0..len {
                    let (a, b) = (h[i], h[(i + 1) % len]);
                    if cross(a, b, x) < 0.0 {
                        inside = false;
                    }
                    best = best.min(segment_distance(x, a, b));
                }
                if inside { best } else { -best }
            }
        }
    }

    /// Inside / on the edge / outside, with the edge tolerance given at construction.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Point3;
    /// use screw_zmp::{GroundPlane, PolygonLocation, SupportPolygon};
    /// let tri = [Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)];
    /// let s = SupportPolygon::new(&tri, GroundPlane::horizontal(), 1e-6)?;
    /// assert_eq!(s.location(&Point3::new(2.0, 2.0, 0.0)), PolygonLocation::Outside);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn location(&self, q: &Point3<f64>) -> PolygonLocation {
        let s = self.signed_distance(q);
        if s.abs() <= self.edge_tolerance {
            PolygonLocation::OnEdge
        } else if s > 0.0 {
            PolygonLocation::Inside
        } else {
            PolygonLocation::Outside
        }
    }

    fn to_point(&self, uv: &[f64; 2]) -> Point3<f64> {
        self.plane.point() + self.basis.0 * uv[0] + self.basis.1 * uv[1]
    }
}

/// (b − a) ∧ (c − a) in the plane (> 0: c left of a→b).
/// Coordinates (m) above which the geometric helpers rescale before multiplying: products of
/// two differences stay below `f64::MAX` up to here. Below it the plain formulas run
/// unchanged, so ordinary inputs give bitwise the same results as without the guard.
const RESCALE_ABOVE: f64 = 1e150;

/// Largest coordinate modulus of a few plane points (the scale of the overflow-safe helpers).
fn coord_scale(pts: &[[f64; 2]]) -> f64 {
    pts.iter()
        .fold(0.0_f64, |m, p| m.max(p[0].abs()).max(p[1].abs()))
}

/// Orientation of `(a, b, c)`: positive counter-clockwise, negative clockwise, 0 collinear.
/// Only its sign is used. Beyond [`RESCALE_ABOVE`] it is computed on coordinates divided by
/// their largest modulus, so that the products cannot overflow (∞ − ∞ = NaN).
fn cross(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let s = coord_scale(&[a, b, c]);
    if s <= RESCALE_ABOVE {
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    }
    let (a, b, c) = (
        [a[0] / s, a[1] / s],
        [b[0] / s, b[1] / s],
        [c[0] / s, c[1] / s],
    );
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

fn dist2(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Distance (m) from `x` to the segment `[a, b]`; beyond [`RESCALE_ABOVE`] computed on
/// coordinates divided by their largest modulus (no overflow of `|b − a|²`) and scaled back.
fn segment_distance(x: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let s = coord_scale(&[x, a, b]);
    if s <= RESCALE_ABOVE {
        return scaled_segment_distance(x, a, b);
    }
    let (x, a, b) = (
        [x[0] / s, x[1] / s],
        [a[0] / s, a[1] / s],
        [b[0] / s, b[1] / s],
    );
    s * scaled_segment_distance(x, a, b)
}

fn scaled_segment_distance(x: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let len2 = ab[0] * ab[0] + ab[1] * ab[1];
    if len2 == 0.0 {
        return dist2(x, a);
    }
    let t = (((x[0] - a[0]) * ab[0] + (x[1] - a[1]) * ab[1]) / len2).clamp(0.0, 1.0);
    dist2(x, [a[0] + t * ab[0], a[1] + t * ab[1]])
}

/// Andrew's monotone chain: the convex hull, counter-clockwise, collinear points dropped.
/// Deterministic (total order on the coordinates).
fn convex_hull(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    pts.dedup();
    if pts.len() <= 2 {
        return pts;
    }
    let mut lower: Vec<[f64; 2]> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<[f64; 2]> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    if lower.len() == 2 && lower[0] == lower[1] {
        lower.pop();
    }
    lower
}

/// Largest number of sole corners of [`sole_accelerations`]: 32 (the active sets of at most
/// three corners grow as n³; 32 corners are 5 489 sets).
pub const MAX_SOLE_CORNERS: usize = 32;

/// Accelerations of a rigid flat foot at rest on the ground plane z = 0 of its sole, touching
/// it at `corners` (x, y in the sole frame, m), under the generalised load `load` =
/// (f_z (N), τ_x, τ_y (N·m)) about the sole origin, with the generalised inertia `inertia`
/// of (z, φ_x, φ_y) (kg, kg·m, kg·m²; symmetric positive definite): the solution
/// `a = (z̈, φ̈_x, φ̈_y)` of the frictionless unilateral contact problem
///
/// ```text
/// M a = q + Jᵀ λ,   λ ≥ 0,   J a ≥ 0,   λᵀ J a = 0,   row i of J = (1, y_i, −x_i)
/// ```
///
/// found by enumerating the active sets of at most three corners (three independent contacts
/// fix a rigid sole; horizontal sliding is excluded: friction holds the foot), smallest first
/// in the order of their corner bitmask; the first set whose forces push (λ ≥ −tol) and whose
/// inactive corners do not penetrate (J a ≥ −tol), `tol = 1e-9 (1 + |q|)`, gives `a`. With `M`
/// positive definite the accelerations are unique (the problem is a strictly convex QP), so
/// the choice among consistent sets only moves `a` by round-off. `None` if no set is
/// consistent (an indefinite `M`). The foot starts to rotate iff `φ̈ ≠ 0` (report §6.2: the
/// ZMP strictly inside the support polygon means it does not).
///
/// # Errors
/// [`Error::NonFinite`] for a non-finite corner, inertia entry or load;
/// [`Error::TooLarge`] for more than [`MAX_SOLE_CORNERS`] corners.
///
/// # Examples
/// ```
/// use nalgebra::{Matrix3, Vector3};
/// // a 1 kg point mass on a square sole, pushed down at the centre: the foot stays
/// let corners = [(-0.1, -0.1), (0.1, -0.1), (0.1, 0.1), (-0.1, 0.1)];
/// let m = Matrix3::from_diagonal(&Vector3::new(1.0, 1e-2, 1e-2));
/// let a = screw_zmp::sole_accelerations(&corners, &m, &Vector3::new(-9.8, 0.0, 0.0))?.unwrap();
/// assert!(a.norm() < 1e-9);
/// // pushed down beyond the front edge (x = 0.15): it tips about that edge
/// let q = Vector3::new(-9.8, 0.0, -9.8 * -0.15);
/// let a = screw_zmp::sole_accelerations(&corners, &m, &q)?.unwrap();
/// assert!(a.z.abs() > 1e-3);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
pub fn sole_accelerations(
    corners: &[(f64, f64)],
    inertia: &Matrix3<f64>,
    load: &Vector3<f64>,
) -> Result<Option<Vector3<f64>>> {
    if corners.len() > MAX_SOLE_CORNERS {
        return Err(Error::TooLarge {
            name: "sole corners",
            requested: corners.len(),
            max: MAX_SOLE_CORNERS,
        });
    }
    for &(x, y) in corners {
        check_f64("sole corner", x)?;
        check_f64("sole corner", y)?;
    }
    for &v in inertia.iter() {
        check_f64("sole inertia", v)?;
    }
    check_vec("sole load", load)?;
    let rows: Vec<Vector3<f64>> = corners
        .iter()
        .map(|&(x, y)| Vector3::new(1.0, y, -x))
        .collect();
    let tol = 1e-9 * (1.0 + load.norm());
    let n = rows.len();
    // sets of at most three corners in increasing bitmask order: compare the largest index
    // first, then the next (an absent element ranks below every index)
    let mut sets: Vec<Vec<usize>> = vec![vec![]];
    for k in 0..n {
        sets.push(vec![k]);
        for j in 0..k {
            sets.push(vec![j, k]);
            for i in 0..j {
                sets.push(vec![i, j, k]);
            }
        }
    }
    let key = |s: &Vec<usize>| {
        let mut d: Vec<i64> = s.iter().rev().map(|&v| v as i64).collect();
        d.resize(3, -1);
        d
    };
    sets.sort_by_key(key);
    Ok(sets.iter().find_map(|active| {
        let k = active.len();
        let mut kkt = DMatrix::zeros(3 + k, 3 + k);
        let mut rhs = DVector::zeros(3 + k);
        kkt.view_mut((0, 0), (3, 3)).copy_from(inertia);
        rhs.rows_mut(0, 3).copy_from(load);
        for (c, &i) in active.iter().enumerate() {
            for r in 0..3 {
                kkt[(r, 3 + c)] = -rows[i][r];
                kkt[(3 + c, r)] = rows[i][r];
            }
        }
        let sol = kkt.lu().solve(&rhs)?;
        let a = Vector3::new(sol[0], sol[1], sol[2]);
        let pushes = (0..k).all(|c| sol[3 + c] >= -tol);
        let stays = (0..n).all(|i| active.contains(&i) || rows[i].dot(&a) >= -tol);
        (pushes && stays && sol.iter().all(|v| v.is_finite())).then_some(a)
    }))
}

//! Chapter 6: the geometric interpretation of the ZMP (screw-zmp).
//!
//! - Figure 6.1/6.2: a wrench drawn as arrow and discs; the caption's λ = −0.07 m from
//!   |F| = 35 N, |M| = 2.4 N·m (the figure itself is missing);
//! - §6.4: DEC1–DEC3 and Theorems 1–3, their "if and only if", converse and uniqueness
//!   statements over random cases with and without their conditions (existence by least
//!   squares, independent of the rule functions);
//! - Figure 6.6: the geometric construction on a tilted ground plane;
//! - §6.5–6.6: the construction, its proof, Remarks 6.5.1–6.5.5 and (6.19) over random wrenches
//!   and planes;
//! - Remark 6.5.2: the small-angle approximation |l| ≈ λθ over its range;
//! - §6.2: leaving the disturbance out of the gravity-plus-inertia definitions; the ZMP of an
//!   unactuated-ankle biped stays inside the foot while it falls;
//! - the errata of the chapter.
//!
//! Modelling choices: `docs/models/zmp.md`; errata: `docs/errata/screw-zmp.md`.

use nalgebra::{Matrix3, Point3, Vector3};
use phs_core::rng::SeededRng;
use screw_zmp::{
    CentroidalMotion, GroundPlane, Line, Pitch, PointContact, PolygonLocation, STANDARD_GRAVITY,
    Screw, SupportPolygon, UnitAxis, Wrench, ZmpConstruction, ZmpOptions, center_of_pressure,
    dec1_force_into_forces, dec2_moment_into_moments, dec3_force_into_force_and_moment,
    decompose_onto, net_wrench, theorem1_force_plus_moment, theorem2_same_pitch,
    theorem3_translated_force_plus_moment, zmp_ground_frame, zmp_on_plane,
};

use super::Experiment;
use crate::harness::plot::{Plot, Style, panel};
use crate::harness::{
    Cause, ChapterPart, Claim, Criterion, Ctx, DataTable, Figure, HarnessError, Result, Snapshot,
    Tolerance,
};

/// The experiments of chapter 6.
pub fn experiments() -> Vec<Experiment> {
    vec![
        Experiment {
            id: "ch6.fig_6_2_wrench",
            chapter: 6,
            title: "Figures 6.1/6.2: a wrench as arrow and discs; |F| = 35 N, |M| = 2.4 N·m, λ = −0.07 m",
            run: fig_6_2,
        },
        Experiment {
            id: "ch6.sec_6_4_decompositions",
            chapter: 6,
            title: "§6.4: DEC1–DEC3 and Theorems 1–3 as executable theorems over random screws",
            run: sec_6_4,
        },
        Experiment {
            id: "ch6.fig_6_6_construction",
            chapter: 6,
            title: "Figure 6.6: geometric construction of the ZMP on a tilted ground plane",
            run: fig_6_6,
        },
        Experiment {
            id: "ch6.eq_6_19_agreement",
            chapter: 6,
            title: "§6.5–6.6: the construction, its proof and (6.19) over random wrenches and planes",
            run: eq_6_19,
        },
        Experiment {
            id: "ch6.remark_6_5_2_small_angle",
            chapter: 6,
            title: "Remark 6.5.2: the small-angle approximation |l| ≈ λθ",
            run: remark_6_5_2,
        },
        Experiment {
            id: "ch6.sec_6_2_disturbance",
            chapter: 6,
            title: "§6.2: group-1 ZMP definitions without the disturbance give a wrong point",
            run: sec_6_2_disturbance,
        },
        Experiment {
            id: "ch6.sec_6_2_support_polygon",
            chapter: 6,
            title: "§6.2: ZMP in the support polygon is not 'not falling'",
            run: sec_6_2_polygon,
        },
        Experiment {
            id: "ch6.errata",
            chapter: 6,
            title: "Errata of chapter 6, checked numerically",
            run: errata,
        },
    ]
}

/// Agreement bound of the three ZMP computations, relative to 1 m + |z|: round-off of a few
/// products and one division by n·f ≥ 0.2|f| (~1e-15), with a margin of 1000.
const AGREE_BOUND: f64 = 1e-12;
/// Relative round-off of a closed-form check (a few products and one division).
const ANALYTIC_BOUND: f64 = 1e-12;
/// Residual tangential moment at a computed ZMP, relative to |m| + |f|·(1 m + |z|): round-off.
const RESIDUAL_BOUND: f64 = 1e-12;
/// Two sides that cancel to θ²/3 at θ = 0.5° (7.6e-5 rad): ε/θ² ≈ 1e-12, so 1e-9.
const CANCELLATION_BOUND: f64 = 1e-9;

type LibResult<T> = std::result::Result<T, screw_zmp::Error>;

/// [`Criterion::all`] with the number of cases named in the rule.
fn all_of(rule: impl Into<String>, passed: usize, total: usize) -> Criterion {
    Criterion::all(format!("{} ({total} cases)", rule.into()), passed, total)
}

fn lib_err(id: &'static str) -> impl Fn(screw_zmp::Error) -> HarnessError {
    move |e| HarnessError::experiment(id, e)
}

/// Deterministic random geometry for the random cases, drawn from the workspace generator
/// ([`SeededRng`], seeded by the case's label).
struct Uniform(SeededRng);
impl Uniform {
    fn seeded(seed: u64) -> Self {
        Self(SeededRng::new(seed))
    }
    fn unit(&mut self) -> f64 {
        self.0.uniform()
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn vec(&mut self, s: f64) -> Vector3<f64> {
        Vector3::new(self.range(-s, s), self.range(-s, s), self.range(-s, s))
    }
    fn direction(&mut self) -> Vector3<f64> {
        loop {
            let v = self.vec(1.0);
            let n = v.norm();
            if n > 0.2 && n <= 1.0 {
                return v / n;
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 3-D drawing helpers (an axonometric projection of report-style wrench drawings)

/// Screen coordinates of a 3-D point: azimuth 35°, elevation 20°.
fn proj(p: &Point3<f64>) -> (f64, f64) {
    let (az, el) = (35f64.to_radians(), 20f64.to_radians());
    let x = -az.sin() * p.x + az.cos() * p.y;
    let y = -el.sin() * az.cos() * p.x - el.sin() * az.sin() * p.y + el.cos() * p.z;
    (x, y)
}

/// An arrow from `a` to `b` as a polyline (shaft and two head strokes, in screen space).
fn arrow(a: &Point3<f64>, b: &Point3<f64>) -> Vec<(f64, f64)> {
    arrow2(proj(a), proj(b))
}

/// A 2-D arrow from `pa` to `pb` (shaft and two head strokes).
fn arrow2(pa: (f64, f64), pb: (f64, f64)) -> Vec<(f64, f64)> {
    let (dx, dy) = (pb.0 - pa.0, pb.1 - pa.1);
    let len = dx.hypot(dy);
    if len == 0.0 {
        return vec![pa];
    }
    let (ux, uy) = (dx / len, dy / len);
    let h = 0.18 * len.min(0.25 / 0.18);
    let left = (
        pb.0 - h * (ux * 0.94 - uy * 0.34),
        pb.1 - h * (uy * 0.94 + ux * 0.34),
    );
    let right = (
        pb.0 - h * (ux * 0.94 + uy * 0.34),
        pb.1 - h * (uy * 0.94 - ux * 0.34),
    );
    vec![pa, pb, left, pb, right]
}

/// A circle of radius `r` centred at `c` perpendicular to `axis` (a disc of Figure 6.1).
fn disc(c: &Point3<f64>, axis: &Vector3<f64>, r: f64) -> Vec<(f64, f64)> {
    let helper = if axis.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = axis.cross(&helper).normalize();
    let e2 = axis.cross(&e1);
    (0..=48)
        .map(|k| {
            let t = k as f64 / 48.0 * std::f64::consts::TAU;
            proj(&(c + (e1 * t.cos() + e2 * t.sin()) * r))
        })
        .collect()
}

fn seg(a: &Point3<f64>, b: &Point3<f64>) -> Vec<(f64, f64)> {
    vec![proj(a), proj(b)]
}

/// The drawing scales of Figure 6.2 (ours): metres per newton and per newton-metre.
const M_PER_N: f64 = 0.02;
const M_PER_NM: f64 = 0.25;

/// A Figure 6.1b-style drawing of a wrench with a finite pitch: the axis, an arrow of length
/// |F| (scaled) and two discs |M| apart (scaled), moment direction from the large to the small
/// disc; `shift` (m) translates arrow and discs along the axis (Figure 6.2b).
fn draw_wrench(plot: Plot, w: &Wrench, shift: f64, label: &str) -> LibResult<Plot> {
    let s = w.screw_form()?;
    let om = s.screw.axis().direction().into_inner();
    let r0 = s.axis_point_closest_to_origin() + om * shift;
    let f_len = s.force_magnitude() * M_PER_N;
    let m_signed = s.moment_along_axis() * M_PER_NM;
    let axis_a = r0 - om * 0.4;
    let axis_b = r0 + om * (f_len + 0.4);
    let tip = r0 + om * f_len;
    // the discs: large at d0, small at d0 + m (along ω if the moment is along ω)
    let d0 = r0 + om * (0.5 * f_len - 0.5 * m_signed);
    let d1 = d0 + om * m_signed;
    Ok(plot
        .series(
            &format!("{label} axis (Δ)"),
            seg(&axis_a, &axis_b),
            Style::Dashed,
            Some("#777777"),
        )
        .series(
            &format!("{label} force |F|"),
            arrow(&r0, &tip),
            Style::Line,
            Some("#0072B2"),
        )
        .series(
            &format!("{label} moment: large disc"),
            disc(&d0, &om, 0.12),
            Style::Line,
            Some("#D55E00"),
        )
        .series("", disc(&d1, &om, 0.06), Style::Line, Some("#D55E00")))
}

// ---------------------------------------------------------------------------------------------

/// Figure 6.2: the wrench with |F| = 35 N and |M| = 2.4 N·m, moment against the force.
fn fig_6_2_wrench() -> LibResult<Wrench> {
    let om = UnitAxis::new(Vector3::new(0.25, 0.35, 1.0))?;
    let axis = Line::new(Point3::new(0.3, -0.2, 0.0), om)?;
    let force = Wrench::pure_force(&axis, 35.0)?;
    let moment = Wrench::pure_moment(om.reversed(), 2.4)?;
    Ok(force.plus(&moment))
}

fn fig_6_2(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch6.fig_6_2_wrench";
    let err = lib_err(id);
    let w = fig_6_2_wrench().map_err(&err)?;
    let s_a = w.screw_form().map_err(&err)?;
    let f_abs = s_a.force_magnitude();
    let m_axis = s_a.moment_along_axis();
    let lam = s_a.pitch_m().unwrap_or(f64::NAN);
    // the screw does not depend on the frame: re-express in random frames and compare
    // |F|, the moment along the axis, λ and the axis (as a line) with those of frame A
    let frames = ctx.pick(50, 200);
    let mut rng = Uniform::seeded(0x0006_0002);
    let mut worst_frame = 0.0_f64;
    for _ in 0..frames {
        let x_ba = nalgebra::Isometry3::new(rng.vec(2.0), rng.vec(3.0));
        let s_b = w
            .re_expressed(&x_ba)
            .map_err(&err)?
            .screw_form()
            .map_err(&err)?;
        let axis_b = s_b.screw.axis();
        let p_b = x_ba * s_a.axis_point_closest_to_origin();
        let dir_b = x_ba.rotation * s_a.screw.axis().direction().into_inner();
        let d = [
            (s_b.force_magnitude() - f_abs).abs() / f_abs,
            (s_b.moment_along_axis() - m_axis).abs() / m_axis.abs(),
            (s_b.pitch_m().unwrap_or(f64::NAN) - lam).abs() / lam.abs(),
            axis_b.distance_to_point(&p_b) / (1.0 + p_b.coords.norm()),
            axis_b.direction().into_inner().cross(&dir_b).norm(),
        ];
        worst_frame = d.iter().fold(worst_frame, |a, &b| a.max(b));
    }
    // Figure 6.2b: the force slid along its axis is the same wrench (Plücker coordinates)
    let axis = s_a.screw.axis();
    let om = axis.direction().into_inner();
    let mut worst_slide = 0.0_f64;
    for k in 0..=40 {
        let alpha = -2.0 + 0.1 * f64::from(k);
        let slid = Line::new(axis.point() + om * alpha, axis.direction()).map_err(&err)?;
        let w_slid = Wrench::pure_force(&slid, f_abs)
            .map_err(&err)?
            .plus(&Wrench::new(om * m_axis, Vector3::zeros()).map_err(&err)?);
        worst_slide = worst_slide.max(rel6(&w_slid, &w));
    }
    let mut part = ChapterPart::new();
    part.note = "The figure is not in the report's text. The wrench is built from the caption's \
                 |F| = 35 N and |M| = 2.4 N·m with the moment against the force (the negative \
                 sign of the printed λ; Figure 6.1: moment from the large to the small disc), on \
                 an arbitrary axis (docs/models/zmp.md)."
        .to_string();
    part.claims.push(Claim::skipped(
        "ch6.fig_6_2.force",
        6,
        "Fig. 6.2 caption",
        "Figure 6.2: the drawn wrench has |F| = 35 N",
        Some("35"),
        "N",
        "Read off the arrow's length against the force scale of the figure, which is not in \
         the report's text; an input of the pitch claim.",
    ));
    part.claims.push(Claim::skipped(
        "ch6.fig_6_2.moment",
        6,
        "Fig. 6.2 caption",
        "Figure 6.2: the drawn wrench has |M| = 2.4 N·m",
        Some("2.4"),
        "N·m",
        "Read off the distance between the discs against the moment scale of the figure, \
         which is not in the report's text; an input of the pitch claim.",
    ));
    part.claims.push(
        Claim::reproduce(
            "ch6.fig_6_2.pitch",
            6,
            "Fig. 6.2 caption; (6.3)",
            "Figure 6.2: '|F| = 35 N, |M| = 2.4 Nm and (thus) λ = −0.07 m': the pitch m·f/|f|² \
             of the wrench with those magnitudes",
            "-0.07",
            lam,
            "m",
            Tolerance::half_unit("-0.07").expect("a number"),
        )
        .because(Cause::unexplained(
            "λ = M/F from the caption's two magnitudes; no other reading of (6.3) was found",
        ))
        .note(format!(
            "λ = {lam:.4} m = −2.4/35, printed with two decimals. The magnitude is tested; the \
             sign is the printed one (the figure that shows the disc order is missing). The \
             caption's |F| and |M| at their printed precision allow λ from {:.4} to {:.4} m.",
            -2.45 / 34.5,
            -2.35 / 35.5
        )),
    );
    part.claims.push(
        Claim::check_bound(
            "ch6.fig_6_2.frame_invariance",
            6,
            format!(
                "§6.1, §6.3 (coordinate-free): |F|, the moment along the axis, λ and the axis \
                 of the Figure 6.2 wrench are the same when its Plücker coordinates are \
                 expressed in any of {frames} random frames: largest relative change"
            ),
            worst_frame,
            AGREE_BOUND,
            "",
        )
        .note(
            "Frames: rotation vectors up to 5.2 rad, translations up to 3.5 m. Bound: round-off \
             of the frame change and of the screw form.",
        ),
    );
    part.claims.push(Claim::check_bound(
        "ch6.fig_6_2.translation_along_axis",
        6,
        "Fig. 6.2b: the force arrow slid along the axis gives the same wrench: largest \
             relative change of the Plücker coordinates over slides of −2 to 2 m",
        worst_slide,
        AGREE_BOUND,
        "",
    ));
    // drawing
    let mut plot_a = Plot::new(
        "Figure 6.2a: wrench |F| = 35 N, |M| = 2.4 N·m (λ = −0.069 m)",
        "screen x (m)",
        "screen y (m)",
    )
    .equal_aspect()
    .size(520.0, 440.0);
    // reference frame and scales (lower left)
    let o = Point3::new(0.0, -1.2, -0.6);
    plot_a = plot_a
        .series(
            "x, y, z (0.5 m)",
            arrow(&o, &(o + Vector3::x() * 0.5)),
            Style::Line,
            Some("#000000"),
        )
        .series(
            "",
            arrow(&o, &(o + Vector3::y() * 0.5)),
            Style::Line,
            Some("#000000"),
        )
        .series(
            "",
            arrow(&o, &(o + Vector3::z() * 0.5)),
            Style::Line,
            Some("#000000"),
        );
    let sc = Point3::new(0.0, -1.2, -0.9);
    let (sx, sy) = proj(&sc);
    plot_a = plot_a
        .series(
            "scales: 10 N, 1 N·m",
            vec![
                (sx, sy),
                (sx + 10.0 * M_PER_N, sy),
                (f64::NAN, f64::NAN),
                (sx, sy - 0.08),
                (sx + M_PER_NM, sy - 0.08),
            ],
            Style::Line,
            Some("#009E73"),
        )
        .text(sx + 10.0 * M_PER_N + 0.03, sy, "10 N")
        .text(sx + M_PER_NM + 0.03, sy - 0.08, "1 N·m");
    plot_a = draw_wrench(plot_a, &w, 0.0, "W").map_err(&err)?;
    let plot_b = draw_wrench(
        Plot::new(
            "Figure 6.2b: the same wrench, arrow and discs translated along (Δ)",
            "screen x (m)",
            "screen y (m)",
        )
        .equal_aspect()
        .size(520.0, 440.0),
        &w,
        0.6,
        "W",
    )
    .map_err(&err)?;
    let svg = panel(&[plot_a.render(), plot_b.render()], 2);
    part.figures.push(Figure::new(
        "fig_6_2_wrench",
        Some("6.2"),
        "A wrench drawn as in Figures 6.1b/6.2: axis (Δ), force arrow of length |F| (0.02 m per N) \
         and two discs |M| apart (0.25 m per N·m), moment from the large to the small disc \
         (against the force: λ < 0). b) shows the same wrench with arrow and discs translated \
         along the axis. Axonometric projection; the report's original figure is not available.",
        svg,
    ));
    part.snapshots.push(Snapshot::new(
        "ch6_fig_6_2_wrench",
        &serde_json::json!({
            "force_N": f_abs,
            "moment_Nm": m_axis.abs(),
            "pitch_m": lam,
            "axis_point_closest_to_origin_m": s_a.axis_point_closest_to_origin().coords.as_slice(),
            "frame_invariance_within_bound": worst_frame <= AGREE_BOUND,
            "translation_within_bound": worst_slide <= AGREE_BOUND,
        }),
        6,
    ));
    Ok(part)
}

// ---------------------------------------------------------------------------------------------

/// Relative least-squares residual above which "no decomposition exists" is established, and
/// at or below which one does: exact decompositions are at 1e-15, the impossible random cases
/// miss by more than 1e-4 (their coefficients are kept away from the valid set, see
/// docs/models/zmp.md).
const NO_SOLUTION: f64 = 1e-6;
/// Two unit wrenches are independent (a decomposition on them is unique) when the sine of the
/// angle between their 6-vectors exceeds this; distinct axes give sines ≥ 1e-2 here, one axis
/// taken twice gives round-off.
const INDEPENDENT: f64 = 1e-9;

/// |a − b| / |b| in angular-first Plücker coordinates.
fn rel6(a: &Wrench, b: &Wrench) -> f64 {
    (a.to_angular_first() - b.to_angular_first()).norm() / b.to_angular_first().norm()
}

/// Sine of the angle between two wrenches as 6-vectors (0: one is a multiple of the other).
fn sine6(a: &Wrench, b: &Wrench) -> f64 {
    let (u, v) = (a.to_angular_first(), b.to_angular_first());
    let c = u.dot(&v) / (u.norm() * v.norm());
    (1.0 - c * c).max(0.0).sqrt()
}

/// One rule of §6.4 over the random cases: how often an exact decomposition exists (by
/// unconstrained least squares, independent of the rule's own code) when its condition holds and
/// when it fails, how the rule function answers, and how well its decompositions sum back.
#[derive(Debug, Default, Clone, Copy)]
struct RuleStats {
    valid: usize,
    exists_when_valid: usize,
    invalid: usize,
    absent_when_invalid: usize,
    worst_sum: f64,
    rule_cases: usize,
    rule_agrees: usize,
    smallest_invalid_residual: f64,
    largest_valid_residual: f64,
}

impl RuleStats {
    fn new() -> Self {
        Self {
            smallest_invalid_residual: f64::INFINITY,
            ..Self::default()
        }
    }
    /// A case whose condition holds; `ls` the least-squares residual on the rule's screws,
    /// `sum` the rule's decomposition summed (None if the rule rejected it).
    fn valid(&mut self, w: &Wrench, ls: f64, sum: Option<Wrench>) {
        self.valid += 1;
        self.rule_cases += 1;
        self.exists_when_valid += usize::from(ls <= NO_SOLUTION);
        self.largest_valid_residual = self.largest_valid_residual.max(ls);
        if let Some(s) = sum {
            self.rule_agrees += 1;
            self.worst_sum = self.worst_sum.max(rel6(&s, w));
        }
    }
    /// A case whose condition fails; `rejected` whether the rule returned an error.
    fn invalid(&mut self, ls: f64, rejected: bool) {
        self.invalid += 1;
        self.rule_cases += 1;
        self.absent_when_invalid += usize::from(ls > NO_SOLUTION);
        self.smallest_invalid_residual = self.smallest_invalid_residual.min(ls);
        self.rule_agrees += usize::from(rejected);
    }
    /// A case outside the conditions of a rule that is only "if" (Theorems 1, 2): only the
    /// rule function's rejection is counted.
    fn rule_only(&mut self, rejected: bool) {
        self.rule_cases += 1;
        self.rule_agrees += usize::from(rejected);
    }
    fn iff_passed(&self) -> usize {
        self.exists_when_valid + self.absent_when_invalid
    }
    fn total(&self) -> usize {
        self.valid + self.invalid
    }
}

fn line(p: Point3<f64>, d: Vector3<f64>) -> LibResult<Line> {
    Line::new(p, UnitAxis::new(d)?)
}

fn ls_residual(w: &Wrench, u1: &Wrench, u2: &Wrench) -> LibResult<f64> {
    Ok(decompose_onto(w, u1, u2)?.relative_residual)
}

fn force_on(l: &Line) -> LibResult<Wrench> {
    Wrench::pure_force(l, 1.0)
}

fn moment_on(d: Vector3<f64>) -> LibResult<Wrench> {
    Wrench::pure_moment(UnitAxis::new(d)?, 1.0)
}

/// A coefficient of magnitude 0.3–2 and random sign (keeps ω away from ω'₁ and ω'₂).
fn coefficient(rng: &mut Uniform) -> f64 {
    let m = rng.range(0.3, 2.0);
    if rng.unit() < 0.5 { -m } else { m }
}

/// The statistics of one run of the §6.4 cases.
struct Sec64 {
    /// DEC1, DEC2, DEC3, Theorem 1, Theorem 2, Theorem 3.
    st: [RuleStats; 6],
    dec1_unique: (usize, usize),
    dec2_unique: (usize, usize),
    conv1: (usize, usize),
    conv2: (usize, usize),
    reduces: (usize, usize),
}

#[allow(clippy::too_many_lines)]
fn sec_6_4_cases(cases: usize) -> LibResult<Sec64> {
    let mut rng = Uniform::seeded(0x0006_0004);
    let mut st = [RuleStats::new(); 6];
    let (mut dec1_unique, mut dec2_unique) = ((0, 0), (0, 0));
    let (mut conv1, mut conv2, mut reduces) = ((0, 0), (0, 0), (0, 0));
    let mut done = 0;
    while done < cases {
        let p = Point3::from(rng.vec(1.0));
        let (w1, w2) = (rng.direction(), rng.direction());
        if w1.cross(&w2).norm() < 0.2 {
            continue;
        }
        done += 1;
        let nrm = w1.cross(&w2).normalize();
        let v = rng.range(1.0, 300.0);
        let om = (w1 * coefficient(&mut rng) + w2 * coefficient(&mut rng)).normalize();
        let in_plane = nrm.cross(&om); // ⟂ ω, in the plane of ω'₁, ω'₂
        let (l1, l2) = (line(p, w1)?, line(p, w2)?);
        let (u1, u2) = (UnitAxis::new(w1)?, UnitAxis::new(w2)?);
        let (f1, f2) = (force_on(&l1)?, force_on(&l2)?);
        // DEC1, condition 1 (concurrent, ω in the plane of ω'₁, ω'₂): valid
        let f = Wrench::pure_force(&line(p + om * rng.range(-1.0, 1.0), om)?, v)?;
        let d = dec1_force_into_forces(&f, &l1, &l2).ok();
        st[0].valid(&f, ls_residual(&f, &f1, &f2)?, d.map(|d| d.sum()));
        dec1_unique.0 += usize::from(sine6(&f1, &f2) > INDEPENDENT);
        dec1_unique.1 += 1;
        // ... invalid: the second axis lifted off the plane (skew)
        let skew = line(p + nrm * rng.range(0.05, 0.5), w2)?;
        let rejected = dec1_force_into_forces(&f, &l1, &skew).is_err();
        st[0].invalid(ls_residual(&f, &f1, &force_on(&skew)?)?, rejected);
        // ... invalid: concurrent axes, ω tilted out of their plane
        let f_out = Wrench::pure_force(&line(p, om + nrm * rng.range(0.2, 1.0))?, v)?;
        let rejected = dec1_force_into_forces(&f_out, &l1, &l2).is_err();
        st[0].invalid(ls_residual(&f_out, &f1, &f2)?, rejected);
        // ... invalid: ω in the plane but the force axis misses the intersection point
        let f_miss = Wrench::pure_force(&line(p + in_plane * rng.range(0.05, 0.5), om)?, v)?;
        let rejected = dec1_force_into_forces(&f_miss, &l1, &l2).is_err();
        st[0].invalid(ls_residual(&f_miss, &f1, &f2)?, rejected);
        // DEC1, condition 2: three parallel axes in one plane (valid) and out of it (invalid)
        let gap = rng.range(0.05, 1.0);
        let (a1, a2) = (line(p, om)?, line(p + in_plane * gap, om)?);
        let alpha = rng.range(0.2, 0.8);
        let fp = Wrench::pure_force(&line(p + in_plane * (gap * alpha), om)?, v)?;
        let (fa1, fa2) = (force_on(&a1)?, force_on(&a2)?);
        let d = dec1_force_into_forces(&fp, &a1, &a2).ok();
        st[0].valid(&fp, ls_residual(&fp, &fa1, &fa2)?, d.map(|d| d.sum()));
        dec1_unique.0 += usize::from(sine6(&fa1, &fa2) > INDEPENDENT);
        dec1_unique.1 += 1;
        let a3 = line(p + in_plane * gap + nrm * rng.range(0.05, 0.5), om)?;
        let rejected = dec1_force_into_forces(&fp, &a1, &a3).is_err();
        st[0].invalid(ls_residual(&fp, &fa1, &force_on(&a3)?)?, rejected);

        // DEC2, condition 1 (ω in the plane of the directions; DEC1's axes satisfy it): valid
        let (m1, m2) = (moment_on(w1)?, moment_on(w2)?);
        let m = Wrench::pure_moment(UnitAxis::new(om)?, v / 10.0)?;
        let d = dec2_moment_into_moments(&m, u1, u2).ok();
        st[1].valid(&m, ls_residual(&m, &m1, &m2)?, d.map(|d| d.sum()));
        dec2_unique.0 += usize::from(sine6(&m1, &m2) > INDEPENDENT);
        dec2_unique.1 += 1;
        // ... invalid: the moment tilted out of the plane
        let m_out = Wrench::pure_moment(UnitAxis::new(om + nrm * rng.range(0.2, 1.0))?, v / 10.0)?;
        let rejected = dec2_moment_into_moments(&m_out, u1, u2).is_err();
        st[1].invalid(ls_residual(&m_out, &m1, &m2)?, rejected);
        // DEC2, condition 2: all parallel (valid, not unique); parallel directions with the
        // moment on another one (invalid)
        let mo = moment_on(om)?;
        let d = dec2_moment_into_moments(&m, UnitAxis::new(om)?, UnitAxis::new(-om)?).ok();
        st[1].valid(
            &m,
            ls_residual(&m, &mo, &moment_on(-om)?)?,
            d.map(|d| d.sum()),
        );
        dec2_unique.0 += usize::from(sine6(&mo, &moment_on(-om)?) <= INDEPENDENT);
        dec2_unique.1 += 1;
        let rejected = dec2_moment_into_moments(&m, u1, u1).is_err();
        st[1].invalid(ls_residual(&m, &m1, &m1)?, rejected);

        // DEC3: a parallel axis at offset r, moment normal to their plane (valid); the moment
        // tilted from the normal, or the force axis not parallel (invalid)
        let r = in_plane * rng.range(0.05, 1.0) + om * rng.range(-0.5, 0.5);
        let moved = line(p + r, om)?;
        let normal = om.cross(&r).normalize();
        let f0 = Wrench::pure_force(&line(p, om)?, v)?;
        let fm = force_on(&moved)?;
        let d = dec3_force_into_force_and_moment(&f0, &moved, UnitAxis::new(normal)?).ok();
        let ls = ls_residual(&f0, &fm, &moment_on(normal)?)?;
        st[2].valid(&f0, ls, d.map(|d| d.sum()));
        // the converse of Theorem 1: this decomposition exists although (Δ)'_f ≠ (Δ) and the
        // moment axis is perpendicular to (Δ), not parallel
        conv1.0 += usize::from(ls <= NO_SOLUTION);
        conv1.1 += 1;
        st[3].rule_only(theorem1_force_plus_moment(&f0, &moved, UnitAxis::new(normal)?).is_err());
        let tilt = rng.range(0.1, 1.4);
        let wrong = normal * tilt.cos() + om * tilt.sin();
        let rejected =
            dec3_force_into_force_and_moment(&f0, &moved, UnitAxis::new(wrong)?).is_err();
        st[2].invalid(ls_residual(&f0, &fm, &moment_on(wrong)?)?, rejected);
        let slanted = line(p + r, om + nrm * rng.range(0.2, 1.0))?;
        let rejected =
            dec3_force_into_force_and_moment(&f0, &slanted, UnitAxis::new(normal)?).is_err();
        st[2].invalid(
            ls_residual(&f0, &force_on(&slanted)?, &moment_on(normal)?)?,
            rejected,
        );

        // a general wrench of pitch λ on (p, ω)
        let lam = {
            let m = rng.range(0.01, 0.3);
            if rng.unit() < 0.5 { -m } else { m }
        };
        let s = Screw::new(line(p, om)?, Pitch::Finite(lam))?;
        let w = Wrench::on_screw(&s, v)?;
        // Theorem 1 ("if"): force on (Δ) slid along it, moment parallel to (Δ)
        let on_axis = line(p + om * rng.range(-1.0, 1.0), om)?;
        let d = theorem1_force_plus_moment(&w, &on_axis, UnitAxis::new(om)?).ok();
        st[3].valid(
            &w,
            ls_residual(&w, &force_on(&on_axis)?, &moment_on(om)?)?,
            d.map(|d| d.sum()),
        );
        // Theorem 2 ("if"): concurrent axes as DEC1, and parallel coplanar axes, same pitch
        let s1 = Screw::new(l1, Pitch::Finite(lam))?;
        let s2 = Screw::new(l2, Pitch::Finite(lam))?;
        let d = theorem2_same_pitch(&w, &s1, &s2).ok();
        st[4].valid(
            &w,
            ls_residual(&w, &s1.unit_wrench()?, &s2.unit_wrench()?)?,
            d.map(|d| d.sum()),
        );
        let sp1 = Screw::new(line(p - in_plane * (gap * alpha), om)?, Pitch::Finite(lam))?;
        let sp2 = Screw::new(
            line(p + in_plane * (gap * (1.0 - alpha)), om)?,
            Pitch::Finite(lam),
        )?;
        let d = theorem2_same_pitch(&w, &sp1, &sp2).ok();
        st[4].valid(
            &w,
            ls_residual(&w, &sp1.unit_wrench()?, &sp2.unit_wrench()?)?,
            d.map(|d| d.sum()),
        );
        // the converse of Theorem 2: a sum of wrenches on skew screws of different pitch
        // decomposes exactly on them although neither condition of Theorem 2 holds
        let s3 = Screw::new(skew, Pitch::Finite(lam + 0.1))?;
        let w13 = Wrench::on_screw(&s1, v)?.plus(&Wrench::on_screw(&s3, rng.range(1.0, 100.0))?);
        let ls = ls_residual(&w13, &s1.unit_wrench()?, &s3.unit_wrench()?)?;
        conv2.0 += usize::from(ls <= NO_SOLUTION);
        conv2.1 += 1;
        st[4].rule_only(theorem2_same_pitch(&w13, &s1, &s3).is_err());

        // Theorem 3: the unique location (6.12) for ω'_m · ω ≠ 0 (valid); off it, a slanted
        // force axis, or ω'_m ⟂ ω (invalid for every translation when λ ≠ 0)
        let wm = loop {
            let c = rng.direction();
            if c.dot(&om).abs() > 0.2 {
                break c;
            }
        };
        let k = lam / om.dot(&wm);
        let dloc = (wm * k - om * lam).cross(&om);
        let at = line(p + dloc + om * rng.range(-1.0, 1.0), om)?;
        let d = theorem3_translated_force_plus_moment(&w, &at, UnitAxis::new(wm)?).ok();
        st[5].valid(
            &w,
            ls_residual(&w, &force_on(&at)?, &moment_on(wm)?)?,
            d.map(|d| d.sum()),
        );
        let off = line(p + dloc + in_plane * rng.range(0.05, 0.5), om)?;
        let rejected = theorem3_translated_force_plus_moment(&w, &off, UnitAxis::new(wm)?).is_err();
        st[5].invalid(
            ls_residual(&w, &force_on(&off)?, &moment_on(wm)?)?,
            rejected,
        );
        let slanted = line(p + dloc, om + nrm * rng.range(0.2, 1.0))?;
        let rejected =
            theorem3_translated_force_plus_moment(&w, &slanted, UnitAxis::new(wm)?).is_err();
        st[5].invalid(
            ls_residual(&w, &force_on(&slanted)?, &moment_on(wm)?)?,
            rejected,
        );
        let anywhere = line(p + rng.vec(1.0), om)?;
        let rejected =
            theorem3_translated_force_plus_moment(&w, &anywhere, UnitAxis::new(in_plane)?).is_err();
        st[5].invalid(
            ls_residual(&w, &force_on(&anywhere)?, &moment_on(in_plane)?)?,
            rejected,
        );
        // ... λ = 0 (a pure force) and ω'_m not ⟂ ω: (6.10) holds for (Δ)'_f = (Δ) (valid)
        let d = theorem3_translated_force_plus_moment(&f0, &on_axis, UnitAxis::new(wm)?).ok();
        st[5].valid(
            &f0,
            ls_residual(&f0, &force_on(&on_axis)?, &moment_on(wm)?)?,
            d.map(|d| d.sum()),
        );
        // Theorem 3 with ω'_m = ω reduces to Theorem 1: only r'_f on (Δ) decomposes
        let ok_on = ls_residual(&w, &force_on(&on_axis)?, &moment_on(om)?)? <= NO_SOLUTION;
        let aside = line(p + in_plane * rng.range(0.05, 0.5), om)?;
        let none_off = ls_residual(&w, &force_on(&aside)?, &moment_on(om)?)? > NO_SOLUTION;
        reduces.0 += usize::from(ok_on && none_off);
        reduces.1 += 1;
    }
    Ok(Sec64 {
        st,
        dec1_unique,
        dec2_unique,
        conv1,
        conv2,
        reduces,
    })
}

/// Distances (m) of the intersection point p of DEC1's first condition from the axes, for
/// the limit p → ∞.
const LIMIT_DISTANCES: [f64; 4] = [1e1, 1e2, 1e3, 1e4];
/// The intensities at the farthest point must match the parallel limit to this, relative to
/// |F|: the deviation falls as (gap/R)² ≤ 1e-8 at R = 1e4 m; 1e-6 leaves room for round-off.
const LIMIT_TOL: f64 = 1e-6;

/// DEC1's "the second condition is the limit case for p → ∞ of the first": per random case of
/// three parallel coplanar axes (the second condition), the axes through the same points
/// turned to meet at p on the force axis, R from the points (the first condition). Returns
/// (cases where a decomposition exists at every R, its intensities approach those on the
/// parallel axes monotonically and match them at the largest R; the cases; the largest
/// deviation at each R).
fn dec1_limit_cases(cases: usize) -> LibResult<(usize, usize, [f64; 4])> {
    let mut rng = Uniform::seeded(0x0006_0041);
    let mut worst = [0.0_f64; 4];
    let mut passed = 0;
    for _ in 0..cases {
        let p = Point3::from(rng.vec(1.0));
        let om = rng.direction();
        let e = loop {
            let c = om.cross(&rng.direction());
            if c.norm() > 0.2 {
                break c.normalize();
            }
        };
        let (gap, alpha) = (rng.range(0.05, 1.0), rng.range(0.2, 0.8));
        let v = rng.range(1.0, 300.0);
        let (r1, r2) = (p, p + e * gap);
        let r0 = p + e * (gap * alpha);
        let f = Wrench::pure_force(&line(r0, om)?, v)?;
        let limit = decompose_onto(&f, &force_on(&line(r1, om)?)?, &force_on(&line(r2, om)?)?)?;
        let mut ok = limit.relative_residual <= NO_SOLUTION;
        let mut last = f64::INFINITY;
        for (k, &dist) in LIMIT_DISTANCES.iter().enumerate() {
            let far = r0 + om * dist;
            let (l1, l2) = (line(r1, far - r1)?, line(r2, far - r2)?);
            let d = decompose_onto(&f, &force_on(&l1)?, &force_on(&l2)?)?;
            let dev = (0..2)
                .map(|i| (d.intensities[i] - limit.intensities[i]).abs() / v)
                .fold(0.0, f64::max);
            worst[k] = worst[k].max(dev);
            ok &= d.relative_residual <= NO_SOLUTION && dev < last;
            last = dev;
        }
        passed += usize::from(ok && last <= LIMIT_TOL);
    }
    Ok((passed, cases, worst))
}

fn sec_6_4(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch6.sec_6_4_decompositions";
    let err = lib_err(id);
    let cases = ctx.pick(300, 5000);
    let r = sec_6_4_cases(cases).map_err(&err)?;
    let limit = dec1_limit_cases(cases).map_err(&err)?;
    let st = &r.st;
    let names = [
        "DEC1",
        "DEC2",
        "DEC3",
        "Theorem 1",
        "Theorem 2",
        "Theorem 3",
    ];
    let mut part = ChapterPart::new();
    part.note = format!(
        "{cases} random configurations (fixed seed; docs/models/zmp.md): per configuration the \
         valid and invalid cases of each rule listed in the claims. Whether a decomposition \
         exists is decided by the unconstrained least-squares decomposition onto the two unit \
         wrenches, independently of the rule functions: it exists iff the relative residual is \
         at most 1e-6 (exact decompositions are at 1e-15). The sum-back bound 1e-12 is the \
         round-off of a 6×2 solve whose conditioning reaches ~50 when ω is near one of the \
         component axes."
    );
    let no_cause = || {
        Cause::unexplained(
            "the failing cases are listed in the table of the experiment's data; the rule was \
             re-derived in crates/screw-zmp/tests/decompose.rs",
        )
    };
    let iff = |i: usize, key: &str, source: &str, what: &str, detail: &str| {
        let s = &st[i];
        Claim::statement(
            format!("ch6.sec_6_4.{key}"),
            6,
            source,
            what,
            all_of(
                format!(
                    "cases of {} where a decomposition exists exactly when the condition holds \
                     ({} with the condition, {} without)",
                    names[i], s.valid, s.invalid
                ),
                s.iff_passed(),
                s.total(),
            ),
        )
        .because(no_cause())
        .note(format!(
            "{detail} Largest residual with the condition {:.1e}; smallest without it {:.1e}.",
            s.largest_valid_residual, s.smallest_invalid_residual
        ))
    };
    part.claims.push(iff(
        0,
        "dec1_iff",
        "§6.4, DEC1",
        "DEC1: a pure force decomposes into pure forces on two axes if and only if the three \
         axes meet in one point with ω in the plane of ω'₁, ω'₂, or are parallel and coplanar",
        "With the condition: concurrent axes, and three parallel coplanar axes. Without: the \
         second axis skew, ω out of the plane, the force axis missing the intersection point, \
         and parallel axes not in one plane.",
    ));
    part.claims.push(iff(
        1,
        "dec2_iff",
        "§6.4, DEC2",
        "DEC2: a pure moment decomposes into pure moments about two axes if and only if ω lies \
         in the plane of ω'₁, ω'₂, or all axes are parallel",
        "With the condition: the directions of DEC1's axes (DEC1 is a subset of DEC2), and all \
         parallel. Without: the moment out of the plane, and two parallel directions with the \
         moment on another.",
    ));
    part.claims.push(iff(
        2,
        "dec3_iff",
        "§6.4, DEC3",
        "DEC3: a force decomposes into a force on (Δ)'_f and a moment about (Δ)'_m if and only \
         if (Δ)'_f ∥ (Δ) and (Δ)'_m is perpendicular to their plane",
        "Without the condition: the moment axis tilted 0.1–1.4 rad from the normal, and the \
         force axis not parallel.",
    ));
    part.claims.push(iff(
        5,
        "theorem3_iff",
        "§6.4, Theorem 3, (6.10)",
        "Theorem 3: a wrench decomposes into a pure force on (Δ)'_f and a pure moment about ω'_m \
         if and only if (Δ)'_f ∥ (Δ) and the translation satisfies (6.10)",
        "With the condition: the location (6.12) for ω'_m·ω ≠ 0, and a pure force with \
         (Δ)'_f = (Δ). Without: the force axis moved off that location, slanted, and ω'_m ⟂ ω \
         with λ ≠ 0 (no translation satisfies (6.10)).",
    ));
    for (i, key, source, what) in [
        (
            3,
            "theorem1_if",
            "§6.4, Theorem 1, (6.7)",
            "Theorem 1: a wrench decomposes into a pure force on (Δ) and a pure moment parallel \
             to (Δ)",
        ),
        (
            4,
            "theorem2_if",
            "§6.4, Theorem 2, (6.8), (6.9)",
            "Theorem 2: a wrench decomposes on two screws of its own pitch whose axes satisfy \
             DEC1 (concurrent, and parallel coplanar)",
        ),
    ] {
        let s = &st[i];
        part.claims.push(
            Claim::statement(
                format!("ch6.sec_6_4.{key}"),
                6,
                source,
                what,
                all_of(
                    format!(
                        "cases satisfying the conditions of {} in which a decomposition exists",
                        names[i]
                    ),
                    s.exists_when_valid,
                    s.valid,
                ),
            )
            .because(no_cause()),
        );
    }
    part.claims.push(
        Claim::statement(
            "ch6.sec_6_4.theorem1_converse_false",
            6,
            "§6.4, after Theorem 1",
            "The converse of Theorem 1 is not true; counter-example DEC3: a pure force decomposes \
             into a pure force on a parallel axis and a pure moment perpendicular to it",
            all_of(
                "DEC3 cases (force axis off (Δ), moment ⟂ (Δ): Theorem 1's conditions fail) in \
                 which the decomposition exists",
                r.conv1.0,
                r.conv1.1,
            ),
        )
        .because(no_cause()),
    );
    part.claims.push(
        Claim::statement(
            "ch6.sec_6_4.theorem2_converse_false",
            6,
            "§6.4, after Theorem 2",
            "The converse of Theorem 2 is not true: wrenches decompose on screws that satisfy \
             neither condition",
            all_of(
                "sums of wrenches on two skew screws of pitches λ and λ + 0.1 m that decompose \
                 exactly on those screws",
                r.conv2.0,
                r.conv2.1,
            ),
        )
        .because(no_cause()),
    );
    part.claims.push(
        Claim::statement(
            "ch6.sec_6_4.dec1_unique",
            6,
            "§6.4, DEC1",
            "DEC1: if (Δ)'₁ and (Δ)'₂ are different, the decomposition is unique",
            all_of(
                "DEC1 cases with the condition whose two unit wrenches are independent (sine of \
                 their angle as 6-vectors above 1e-9)",
                r.dec1_unique.0,
                r.dec1_unique.1,
            ),
        )
        .because(no_cause()),
    );
    part.claims.push(
        Claim::statement(
            "ch6.sec_6_4.dec1_parallel_is_limit",
            6,
            "§6.4, DEC1",
            "DEC1: the second condition (parallel axes in one plane) is the limit case for \
             p → ∞ of the first (axes meeting in p)",
            all_of(
                format!(
                    "parallel coplanar configurations whose axes, turned to meet at p on the \
                     force axis R = {} m from them, decompose the force at every R, with \
                     intensities that approach those on the parallel axes as R grows and match \
                     them to {LIMIT_TOL:.0e} of |F| at the largest R",
                    LIMIT_DISTANCES
                        .iter()
                        .map(|d| format!("{d:.0}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                limit.0,
                limit.1,
            ),
        )
        .because(no_cause())
        .note(format!(
            "Intensities by least squares onto the unit forces, independently of the rule \
             functions. Largest deviation from the parallel limit, relative to |F|, at R = {}: \
             it falls as (gap/R)².",
            LIMIT_DISTANCES
                .iter()
                .zip(limit.2)
                .map(|(d, w)| format!("{d:.0} m: {w:.1e}"))
                .collect::<Vec<_>>()
                .join(", ")
        )),
    );
    part.claims.push(
        Claim::statement(
            "ch6.sec_6_4.dec2_unique",
            6,
            "§6.4, DEC2",
            "DEC2: in the first case the decomposition is unique, in the second (all parallel) \
             it is not",
            all_of(
                "DEC2 cases with the condition where the unit wrenches are independent in the \
                 first case and dependent in the second",
                r.dec2_unique.0,
                r.dec2_unique.1,
            ),
        )
        .because(no_cause()),
    );
    part.claims.push(
        Claim::statement(
            "ch6.sec_6_4.theorem3_reduces_to_theorem1",
            6,
            "§6.4, after Theorem 3",
            "Theorem 3 with ω'_m = ω reduces to Theorem 1: (6.12) has a solution only for r'_f on \
             (Δ)",
            all_of(
                "wrenches (λ ≠ 0) that decompose with the force on (Δ) and not with the force on \
                 a parallel axis 0.05–0.5 m away",
                r.reduces.0,
                r.reduces.1,
            ),
        )
        .because(no_cause()),
    );
    let keys = ["dec1", "dec2", "dec3", "theorem1", "theorem2", "theorem3"];
    for (i, k) in keys.iter().enumerate() {
        part.claims.push(Claim::check_bound(
            format!("ch6.sec_6_4.{k}_sums_back"),
            6,
            format!(
                "{}: the decompositions returned by the rule sum back to the wrench (6.6): \
                     max |ΣW'ᵢ − W| / |W| over its {} cases with the condition",
                names[i], st[i].valid
            ),
            st[i].worst_sum,
            AGREE_BOUND,
            "",
        ));
    }
    let agrees: usize = st.iter().map(|s| s.rule_agrees).sum();
    let total: usize = st.iter().map(|s| s.rule_cases).sum();
    part.claims.push(Claim::check(
        "ch6.sec_6_4.rules_follow_conditions",
        6,
        "The rule functions of screw-zmp return a decomposition exactly when the condition of \
         their rule holds, and a typed error otherwise",
        all_of(
            "cases of all six rules where the function's answer matches the condition",
            agrees,
            total,
        ),
    ));
    part.figures.push(fig_6_4_6_5().map_err(&err)?);
    part.snapshots.push(Snapshot::new(
        "ch6_sec_6_4_decompositions",
        &serde_json::json!({
            "cases": cases,
            "valid": st.iter().map(|s| s.valid).collect::<Vec<_>>(),
            "invalid": st.iter().map(|s| s.invalid).collect::<Vec<_>>(),
            "iff_passed": st.iter().map(|s| s.iff_passed()).collect::<Vec<_>>(),
            "rule_agrees": agrees,
            "sums_back_within_bound": st.iter().all(|s| s.worst_sum <= AGREE_BOUND),
            "min_invalid_residual": st.iter().map(|s| s.smallest_invalid_residual).fold(f64::INFINITY, f64::min),
            "theorem1_converse_counterexamples": r.conv1.0,
            "theorem2_converse_counterexamples": r.conv2.0,
            "dec1_limit_passed": [limit.0, limit.1],
        }),
        4,
    ));
    Ok(part)
}

/// Figures 6.4a and 6.5 drawn from the library's decompositions, in the plane of the axes.
fn fig_6_4_6_5() -> LibResult<Figure> {
    let xy = |v: &Vector3<f64>| (v.x, v.y);
    let o = Point3::origin();
    // 6.4a (DEC1): F = 10 N split onto two concurrent axes
    let om = Vector3::new(0.3, 1.0, 0.0).normalize();
    let (w1, w2) = (
        Vector3::new(1.0, 0.2, 0.0).normalize(),
        Vector3::new(-0.4, 1.0, 0.0).normalize(),
    );
    let f = Wrench::pure_force(&line(o, om)?, 10.0)?;
    let d = dec1_force_into_forces(&f, &line(o, w1)?, &line(o, w2)?)?;
    let s = 0.1; // m per N
    let (f1, f2) = (d.components[0].force() * s, d.components[1].force() * s);
    let ff = f.force() * s;
    let a = Plot::new("Figure 6.4a (DEC1): F = F'₁ + F'₂", "x (m)", "y (m)")
        .equal_aspect()
        .size(420.0, 400.0)
        .series(
            "axis (Δ)'₁",
            vec![xy(&(-w1 * 0.3)), xy(&(w1 * 1.2))],
            Style::Dashed,
            Some("#999999"),
        )
        .series(
            "axis (Δ)'₂",
            vec![xy(&(-w2 * 0.3)), xy(&(w2 * 1.2))],
            Style::Dashed,
            Some("#BBBBBB"),
        )
        .series(
            &format!("F = {:.1} N", f.force().norm()),
            arrow2((0.0, 0.0), xy(&ff)),
            Style::Line,
            Some("#0072B2"),
        )
        .series(
            &format!("F'₁ = {:.2} N", d.intensities[0]),
            arrow2((0.0, 0.0), xy(&f1)),
            Style::Line,
            Some("#009E73"),
        )
        .series(
            &format!("F'₂ = {:.2} N", d.intensities[1]),
            arrow2((0.0, 0.0), xy(&f2)),
            Style::Line,
            Some("#CC79A7"),
        )
        .series(
            "",
            vec![xy(&f1), xy(&ff), xy(&f2)],
            Style::Dashed,
            Some("#777777"),
        );
    // 6.5 (DEC3): F on (Δ) = F' on a parallel axis + M' = −r ∧ F
    let r = Vector3::new(0.5, 0.0, 0.0);
    let f0 = Wrench::pure_force(&line(o, Vector3::y())?, 10.0)?;
    let d3 = dec3_force_into_force_and_moment(&f0, &line(o + r, Vector3::y())?, UnitAxis::z())?;
    let mz = d3.moment.moment().z;
    let arc: Vec<(f64, f64)> = (0..=30)
        .map(|k| {
            let t = std::f64::consts::FRAC_PI_2
                + mz.signum() * k as f64 / 30.0 * 1.5 * std::f64::consts::PI;
            (0.25 + 0.12 * t.cos(), 0.5 + 0.12 * t.sin())
        })
        .collect();
    let tip = arc[arc.len() - 1];
    let prev = arc[arc.len() - 2];
    let (dx, dy) = (tip.0 - prev.0, tip.1 - prev.1);
    let len = dx.hypot(dy);
    // head strokes only (a 0.3 m virtual shaft sets their size)
    let head = arrow2((tip.0 - dx / len * 0.3, tip.1 - dy / len * 0.3), tip)[2..].to_vec();
    let b = Plot::new("Figure 6.5 (DEC3): F = F' + M'", "x (m)", "y (m)")
        .equal_aspect()
        .size(420.0, 400.0)
        .series(
            "(Δ)",
            vec![(0.0, -0.2), (0.0, 1.3)],
            Style::Dashed,
            Some("#999999"),
        )
        .series(
            "(Δ)'_f",
            vec![(0.5, -0.2), (0.5, 1.3)],
            Style::Dashed,
            Some("#BBBBBB"),
        )
        .series(
            "F = 10 N",
            arrow2((0.0, 0.0), (0.0, 1.0)),
            Style::Line,
            Some("#0072B2"),
        )
        .series(
            &format!("F' = {:.0} N", d3.force_intensity),
            arrow2((0.5, 0.0), (0.5, 1.0)),
            Style::Line,
            Some("#009E73"),
        )
        .series(
            &format!("M' = −r ∧ F: {mz:.1} N·m about z"),
            arc,
            Style::Line,
            Some("#D55E00"),
        )
        .series("", head, Style::Line, Some("#D55E00"))
        .series(
            "r",
            arrow2((0.0, -0.1), (0.5, -0.1)),
            Style::Line,
            Some("#000000"),
        );
    Ok(Figure::new(
        "fig_6_4_6_5_decompositions",
        Some("6.4"),
        "Figure 6.4a (DEC1, a force split onto two concurrent axes, 0.1 m per N) and Figure 6.5 \
         (DEC3, a force moved to a parallel axis plus the moment M' = −r ∧ F, here −5 N·m about \
         z: clockwise), computed by screw-zmp's dec1/dec3 functions and drawn in the plane of the \
         axes.",
        panel(&[a.render(), b.render()], 2),
    ))
}

// ---------------------------------------------------------------------------------------------

/// The representative case of Figure 6.6 (docs/models/zmp.md): a 12° slope, a ground reaction
/// of 600 N along the normal with friction (150, 100) N (θ ≈ 16.7°), and a free moment with
/// 0.08 m of pitch along f plus a tangential part.
fn fig_6_6_case() -> LibResult<(GroundPlane, Wrench)> {
    let t = 12f64.to_radians();
    let plane = GroundPlane::new(
        Point3::new(0.0, 0.0, 0.05),
        UnitAxis::new(Vector3::new(t.sin(), 0.0, t.cos()))?,
    )?;
    let n = plane.normal().into_inner();
    let (e1, e2) = plane.tangent_basis();
    let at = plane.point() + e1 * 0.06 + e2 * 0.02;
    let f = n * 600.0 + e1 * 150.0 + e2 * 100.0;
    let w = Wrench::from_force_at_point(&at, &f)?.plus(&Wrench::new(
        f * 0.08 + e1 * 9.0 - e2 * 12.0,
        Vector3::zeros(),
    )?);
    Ok((plane, w))
}

fn fig_6_6(_ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch6.fig_6_6_construction";
    let err = lib_err(id);
    let (plane, w) = fig_6_6_case().map_err(&err)?;
    let o = ZmpOptions::default();
    let c = ZmpConstruction::new(&w, &plane, &o).map_err(&err)?;
    let general = zmp_on_plane(&w, &plane, &o).map_err(&err)?;
    let x_ag = plane.ground_frame();
    let explicit =
        zmp_ground_frame(&w.re_expressed(&x_ag.inverse()).map_err(&err)?, &o).map_err(&err)?;
    let explicit_a = x_ag * explicit.point;
    let scale = 1.0 + general.point.coords.norm();
    let d_geo = (c.zmp.point - general.point).norm() / scale;
    let d_exp = (explicit_a - general.point).norm() / scale;
    let n = plane.normal().into_inner();
    let m_z = *w.shifted_to(&c.zmp.point).map_err(&err)?.moment();
    let tangential =
        (m_z - n * m_z.dot(&n)).norm() / (w.moment().norm() + w.force().norm() * scale);
    let mut part = ChapterPart::new();
    part.note = format!(
        "The case drawn in the figure (docs/models/zmp.md): |f| = {:.1} N on a 12° slope, \
         θ = {:.2}°, λ = {:.4} m, |l| = {:.4} m. Distances relative to 1 m + |z|; moments \
         relative to |m| + |f|(1 m + |z|). The random cases of the (6.19) experiment cover the \
         space; these two checks are the drawn case.",
        w.force().norm(),
        c.theta.to_degrees(),
        c.pitch,
        c.l.norm()
    );
    part.claims.push(Claim::check_bound(
        "ch6.fig_6_6.construction_equals_explicit",
        6,
        "The construction of §6.5 (P, Theorem 2 at P, l), (6.19) in a ground frame and the \
         plane-general formula z = Q + n∧m_Q/(n·f) give the same point for the drawn case: \
         largest relative distance",
        d_geo.max(d_exp),
        AGREE_BOUND,
        "",
    ));
    part.claims.push(
        Claim::check_bound(
            "ch6.fig_6_6.residual_moment_normal",
            6,
            "At the constructed point the ground reaction of the drawn case is a pure force plus \
             a moment normal to the ground (6.13)–(6.15): relative tangential moment",
            tangential,
            RESIDUAL_BOUND,
            "",
        )
        .note(format!(
            "Normal moment m_n = λ f_n·n = {:.4} N·m (6.15).",
            c.zmp.normal_moment
        )),
    );
    // Figure: a) axonometric view of the construction, b) the ground plane seen from above.
    let (e1, e2) = plane.tangent_basis();
    let q = *plane.point();
    let corner = |u: f64, v: f64| q + e1 * u + e2 * v;
    let outline = vec![
        proj(&corner(-0.25, -0.2)),
        proj(&corner(0.35, -0.2)),
        proj(&corner(0.35, 0.2)),
        proj(&corner(-0.25, 0.2)),
        proj(&corner(-0.25, -0.2)),
    ];
    let om = c.screw.screw.axis().direction().into_inner();
    let fs = 0.0006; // m per N for the force arrows
    let p = c.p;
    let a = Plot::new(
        "Figure 6.6: construction of the ZMP from W_grf",
        "screen x (m)",
        "screen y (m)",
    )
    .equal_aspect()
    .size(640.0, 480.0)
    .x_range(-0.35, 0.8)
    .series(
        "ground plane (12° slope)",
        outline,
        Style::Line,
        Some("#999999"),
    )
    .series(
        "wrench axis (Δ)",
        seg(&(p - om * 0.15), &(p + om * 0.45)),
        Style::Dashed,
        Some("#777777"),
    )
    .series(
        "f (W_grf)",
        arrow(&p, &(p + w.force() * fs)),
        Style::Line,
        Some("#0072B2"),
    )
    .series(
        "f_n (W_n)",
        arrow(&p, &(p + c.f_n * fs)),
        Style::Line,
        Some("#009E73"),
    )
    .series(
        "f_⊥ (W_⊥)",
        arrow(&(p + c.f_n * fs), &(p + c.f_n * fs + c.f_perp * fs)),
        Style::Line,
        Some("#CC79A7"),
    )
    .series("l", arrow(&p, &c.zmp.point), Style::Line, Some("#D55E00"))
    .series("P", vec![proj(&p)], Style::Markers, Some("#000000"))
    .series(
        "ZMP",
        vec![proj(&c.zmp.point)],
        Style::Markers,
        Some("#D55E00"),
    )
    .series(
        "m_n at ZMP (0.004 m per N·m)",
        arrow(
            &c.zmp.point,
            &(c.zmp.point + n * c.zmp.normal_moment * 0.004),
        ),
        Style::Line,
        Some("#E69F00"),
    );
    let uv = |x: &Point3<f64>| ((x - q).dot(&e1), (x - q).dot(&e2));
    let axis_trace: Vec<(f64, f64)> = (0..=20)
        .map(|k| uv(&(p + om * (k as f64 * 0.02))))
        .collect();
    let f_t = w.force() - n * w.force().dot(&n);
    let b = Plot::new("In the ground plane (e₁, e₂ from Q)", "e₁ (m)", "e₂ (m)")
        .equal_aspect()
        .size(520.0, 480.0)
        .series(
            "tangential force at P (0.0002 m per N)",
            vec![uv(&p), uv(&(p + f_t * 0.0002))],
            Style::Line,
            Some("#0072B2"),
        )
        .series(
            "projection of (Δ) above the ground",
            axis_trace,
            Style::Dashed,
            Some("#777777"),
        )
        .series(
            "l",
            vec![uv(&p), uv(&c.zmp.point)],
            Style::Line,
            Some("#D55E00"),
        )
        .series("P", vec![uv(&p)], Style::Markers, Some("#000000"))
        .series(
            "ZMP (geometric)",
            vec![uv(&c.zmp.point)],
            Style::Markers,
            Some("#D55E00"),
        )
        .series(
            "ZMP (6.19)",
            vec![uv(&explicit_a)],
            Style::Markers,
            Some("#0072B2"),
        );
    part.figures.push(Figure::new(
        "fig_6_6_construction",
        Some("6.6"),
        "The geometric construction of §6.5 for a representative ground reaction on a 12° slope: \
         P = (Δ) ∩ ground; Theorem 2 at P splits W_grf into W_n (normal) and W_⊥ (⟂ f); l ⟂ the \
         plane of W and W_n, |l| = |λ| tan θ, points to the ZMP. The \
         ZMP of (6.19) (in the ground frame) coincides (b). Forces at 0.0006 m per N.",
        panel(&[a.render(), b.render()], 2),
    ));
    let rows = vec![vec![
        p.x,
        p.y,
        p.z,
        c.zmp.point.x,
        c.zmp.point.y,
        c.zmp.point.z,
        c.l.x,
        c.l.y,
        c.l.z,
        c.theta,
        c.pitch,
    ]];
    part.tables.push(DataTable::new(
        "fig_6_6_construction",
        &[
            "P_x_m",
            "P_y_m",
            "P_z_m",
            "zmp_x_m",
            "zmp_y_m",
            "zmp_z_m",
            "l_x_m",
            "l_y_m",
            "l_z_m",
            "theta_rad",
            "pitch_m",
        ],
        rows,
    ));
    part.snapshots.push(Snapshot::new(
        "ch6_fig_6_6_construction",
        &serde_json::json!({
            "P_m": p.coords.as_slice(),
            "zmp_m": c.zmp.point.coords.as_slice(),
            "l_m": c.l.as_slice(),
            "theta_rad": c.theta,
            "pitch_m": c.pitch,
            "f_n_N": c.f_n.as_slice(),
            "f_perp_N": c.f_perp.as_slice(),
            "normal_force_N": c.zmp.normal_force,
            "normal_moment_Nm": c.zmp.normal_moment,
        }),
        6,
    ));
    Ok(part)
}

// ---------------------------------------------------------------------------------------------

/// A random plane and ground reaction (docs/models/zmp.md): normal uniform on the sphere, point
/// in [−1, 1]³ m; force 10–1000 N with n·f/|f| ∈ [0.2, 1] applied within 0.3 m of Q; free moment
/// in [−20, 20]³ N·m.
fn random_case(rng: &mut Uniform) -> LibResult<(GroundPlane, Wrench)> {
    let n = rng.direction();
    let plane = GroundPlane::new(Point3::from(rng.vec(1.0)), UnitAxis::new(n)?)?;
    let (e1, e2) = plane.tangent_basis();
    let cos = rng.range(0.2, 1.0);
    let phi = rng.range(0.0, std::f64::consts::TAU);
    let sin = (1.0 - cos * cos).sqrt();
    let dir = n * cos + (e1 * phi.cos() + e2 * phi.sin()) * sin;
    let mag = rng.range(10.0, 1000.0);
    let at = plane.point() + rng.vec(0.3);
    let w = Wrench::from_force_at_point(&at, &(dir * mag))?
        .plus(&Wrench::new(rng.vec(20.0), Vector3::zeros())?);
    Ok((plane, w))
}

/// Tangential part of the moment of `w` about `z`, relative to |m| + |f|(1 m + |z|).
fn relative_tangential_moment(w: &Wrench, plane: &GroundPlane, z: &Point3<f64>) -> LibResult<f64> {
    let n = plane.normal().into_inner();
    let m = *w.shifted_to(z)?.moment();
    Ok((m - n * m.dot(&n)).norm()
        / (w.moment().norm() + w.force().norm() * (1.0 + z.coords.norm())))
}

/// Counts of the cases of the (6.19) experiment in which a statement holds.
#[derive(Debug, Default, Clone, Copy)]
struct Counts {
    construction: usize,
    length_reading: usize,
    negative_pitch: usize,
    normal_moment: usize,
    on_ground: usize,
    tan_theta: usize,
    theorem3: usize,
    explicit: usize,
    step2: usize,
    l_cross_f: usize,
    parallel_rejected: usize,
}

#[allow(clippy::too_many_lines)]
fn eq_6_19(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch6.eq_6_19_agreement";
    let err = lib_err(id);
    let cases = ctx.pick(500, 20_000);
    let mut rng = Uniform::seeded(0x0619_0619);
    let o = ZmpOptions::default();
    let (mut geo, mut exp, mut shift, mut motion) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    let mut n_ok = Counts::default();
    let mut rows = Vec::with_capacity(cases);
    for k in 0..cases {
        let (plane, w) = random_case(&mut rng).map_err(&err)?;
        let n = plane.normal().into_inner();
        let general = zmp_on_plane(&w, &plane, &o).map_err(&err)?;
        let c = ZmpConstruction::new(&w, &plane, &o).map_err(&err)?;
        let x_ag = plane.ground_frame();
        let e =
            zmp_ground_frame(&w.re_expressed(&x_ag.inverse()).map_err(&err)?, &o).map_err(&err)?;
        let scale = 1.0 + general.point.coords.norm();
        let dg = (c.zmp.point - general.point).norm() / scale;
        let de = (x_ag * e.point - general.point).norm() / scale;
        // the statements of §6.5–6.6, each measured at the point it is about
        let t_c = relative_tangential_moment(&w, &plane, &c.zmp.point).map_err(&err)?;
        n_ok.construction += usize::from(t_c <= RESIDUAL_BOUND);
        let f = *w.force();
        let rhr = c.f_n.cross(&f);
        if rhr.norm() > 0.0 {
            let length = c.p + rhr.normalize() * (c.pitch.abs() * c.f_perp.norm() / f.norm());
            let t_l = relative_tangential_moment(&w, &plane, &length).map_err(&err)?;
            n_ok.length_reading += usize::from(t_l <= RESIDUAL_BOUND);
        }
        n_ok.negative_pitch += usize::from(c.pitch < 0.0);
        let m_z = *w.shifted_to(&c.zmp.point).map_err(&err)?.moment();
        let mn_err = (m_z.dot(&n) - c.pitch * c.f_n.dot(&n)).abs()
            / (w.moment().norm() + f.norm() * (1.0 + c.zmp.point.coords.norm()));
        n_ok.normal_moment += usize::from(mn_err <= RESIDUAL_BOUND);
        let height = (c.zmp.point - plane.point()).dot(&n).abs() / scale;
        n_ok.on_ground += usize::from(height <= AGREE_BOUND);
        let tan_err = (c.f_perp.norm() / f.norm() - c.theta.tan()).abs() / c.theta.tan().max(1.0);
        n_ok.tan_theta += usize::from(tan_err <= ANALYTIC_BOUND);
        let through_z = Line::new(c.zmp.point, c.screw.screw.axis().direction()).map_err(&err)?;
        let ls = ls_residual(
            &w,
            &force_on(&through_z).map_err(&err)?,
            &moment_on(n).map_err(&err)?,
        )
        .map_err(&err)?;
        n_ok.theorem3 += usize::from(ls <= NO_SOLUTION);
        let t_e = relative_tangential_moment(&w, &plane, &(x_ag * e.point)).map_err(&err)?;
        n_ok.explicit += usize::from(t_e <= RESIDUAL_BOUND);
        // step 2: W = W_n + W_⊥ on screws of pitch λ through P, f_n ∥ n, f_⊥ ⟂ f
        let split_ok = |part: &Wrench| -> LibResult<bool> {
            if part.force().norm() == 0.0 {
                return Ok(true);
            }
            let sf = part.screw_form()?;
            let pitch = sf.pitch_m().unwrap_or(f64::NAN);
            Ok(
                (pitch - c.pitch).abs() <= AGREE_BOUND * (1.0 + c.p.coords.norm())
                    && sf.screw.axis().distance_to_point(&c.p)
                        <= AGREE_BOUND * (1.0 + c.p.coords.norm()),
            )
        };
        let step2 = rel6(&c.w_n.plus(&c.w_perp), &w) <= AGREE_BOUND
            && c.f_n.cross(&n).norm() <= AGREE_BOUND * c.f_n.norm()
            && c.f_perp.dot(&f).abs() <= AGREE_BOUND * f.norm_squared()
            && split_ok(&c.w_n).map_err(&err)?
            && split_ok(&c.w_perp).map_err(&err)?;
        n_ok.step2 += usize::from(step2);
        let lf = (c.l.cross(&f) - c.f_perp * c.pitch).norm()
            / (w.moment().norm() + f.norm() * (1.0 + c.zmp.point.coords.norm()));
        n_ok.l_cross_f += usize::from(lf <= RESIDUAL_BOUND);
        // Remark 6.5.1: a wrench whose axis is parallel to the plane has no ZMP
        let (e1, e2) = plane.tangent_basis();
        let phi = rng.range(0.0, std::f64::consts::TAU);
        let f_par = (e1 * phi.cos() + e2 * phi.sin()) * rng.range(10.0, 1000.0);
        let w_par = Wrench::from_force_at_point(&(plane.point() + rng.vec(0.3)), &f_par)
            .map_err(&err)?
            .plus(&Wrench::new(rng.vec(20.0), Vector3::zeros()).map_err(&err)?);
        let parallel = |r: std::result::Result<(), screw_zmp::Error>| {
            matches!(r, Err(screw_zmp::Error::AxisParallelToPlane { .. }))
        };
        let w_par_g = w_par.re_expressed(&x_ag.inverse()).map_err(&err)?;
        n_ok.parallel_rejected += usize::from(
            parallel(ZmpConstruction::new(&w_par, &plane, &o).map(|_| ()))
                && parallel(zmp_on_plane(&w_par, &plane, &o).map(|_| ()))
                && parallel(zmp_ground_frame(&w_par_g, &o).map(|_| ())),
        );
        // another point of the plane; a rigid motion of wrench and plane
        let other = GroundPlane::new(
            plane.point() + e1 * rng.range(-2.0, 2.0) + e2 * rng.range(-2.0, 2.0),
            plane.normal(),
        )
        .map_err(&err)?;
        let ds = (zmp_on_plane(&w, &other, &o).map_err(&err)?.point - general.point).norm() / scale;
        let x = nalgebra::Isometry3::new(rng.vec(2.0), rng.vec(3.0));
        let moved = zmp_on_plane(
            &w.re_expressed(&x).map_err(&err)?,
            &plane.transformed(&x).map_err(&err)?,
            &o,
        )
        .map_err(&err)?;
        let dm = (moved.point - x * general.point).norm() / (1.0 + moved.point.coords.norm());
        geo = geo.max(dg);
        exp = exp.max(de);
        shift = shift.max(ds);
        motion = motion.max(dm);
        rows.push(vec![k as f64, c.theta, c.pitch, dg, de, ds, dm, t_c, t_e]);
    }
    let mut part = ChapterPart::new();
    part.note = format!(
        "{cases} random planes of any orientation and ground reaction wrenches, fixed seed \
         (docs/models/zmp.md). Distances are relative to 1 m + |z|, moments to \
         |m| + |f|(1 m + |z|); a statement holds in a case when its residual is at most 1e-12 \
         (round-off of a few products and one division by n·f ≥ 0.2|f|). The construction \
         reads the length λ|f_⊥|/|f| of step 3 as signed (ch6.erratum.l_sign_negative_pitch)."
    );
    let unexplained = || {
        Cause::unexplained(
            "the construction and (6.19) were re-derived in the test suite of screw-zmp \
             (tests/zmp.rs, tests/errata.rs)",
        )
    };
    let statement = |key: &str, source: &str, what: &str, rule: &str, passed: usize| {
        Claim::statement(
            key,
            6,
            source,
            what,
            all_of(format!("random cases in which {rule}"), passed, cases),
        )
        .because(unexplained())
    };
    part.claims.push(
        statement(
            "ch6.sec_6_5.construction_gives_zmp",
            "§6.5, steps 1–4 and proof (6.13)–(6.15)",
            "§6.5: the point P + l of the construction is the ZMP: there the ground reaction \
             wrench is a pure force plus a moment normal to the ground",
            "the tangential moment at P + l vanishes",
            n_ok.construction,
        )
        .note(format!(
            "With |λ| for the length (the direction by the right-hand rule) the point is the ZMP \
             in {} of the cases, those with λ > 0; λ < 0 in {}.",
            n_ok.length_reading, n_ok.negative_pitch
        )),
    );
    part.claims.push(statement(
        "ch6.sec_6_5.step_2",
        "§6.5, step 2",
        "Step 2 of §6.5: Theorem 2 at P splits W^grf into W_n (force along the normal) and W_⊥ \
         (force ⟂ f), both of pitch λ through P, with W_n + W_⊥ = W^grf",
        "the split sums back, both parts have pitch λ and pass through P, f_n ∥ n and f_⊥ ⟂ f",
        n_ok.step2,
    ));
    part.claims.push(statement(
        "ch6.sec_6_5.l_cross_f",
        "§6.5, proof, conditions 1–4",
        "Proof of §6.5: l ∧ f = m_⊥ (= λ f_⊥)",
        "l ∧ f equals λ f_⊥",
        n_ok.l_cross_f,
    ));
    part.claims.push(statement(
        "ch6.sec_6_5.normal_moment",
        "§6.5, (6.15)",
        "(6.15): the moment left at the ZMP is m'_n = m_n = λ f_n",
        "the normal moment at the ZMP equals λ f_n·n",
        n_ok.normal_moment,
    ));
    part.claims.push(statement(
        "ch6.remark_6_5_3.zmp_on_ground",
        "§6.5, Remark 6.5.3",
        "Remark 6.5.3: l is parallel to the ground, so the ZMP lies on the ground surface",
        "the distance of P + l from the ground plane vanishes",
        n_ok.on_ground,
    ));
    part.claims.push(statement(
        "ch6.remark_6_5_2.tan_theta",
        "§6.5, Remark 6.5.2",
        "Remark 6.5.2: |f_⊥|/|f| = tan θ, θ the angle between f_n and f",
        "|f_⊥|/|f| from the Theorem 2 split at P equals tan θ",
        n_ok.tan_theta,
    ));
    part.claims.push(statement(
        "ch6.remark_6_5_5.theorem3_reading",
        "§6.5, Remark 6.5.5",
        "Remark 6.5.5: f translated along l (Theorem 3) cancels m_⊥: the wrench decomposes \
         into a pure force through the ZMP and a pure moment along the normal",
        "that decomposition exists (least-squares residual at most 1e-6)",
        n_ok.theorem3,
    ));
    part.claims.push(statement(
        "ch6.eq_6_19.explicit_is_zmp",
        "§6.6, (6.19)",
        "(6.19): z = (−m_y/f_z, m_x/f_z, 0) in a frame whose xy-plane is the ground is the ZMP",
        "the tangential moment at the point of (6.19) vanishes",
        n_ok.explicit,
    ));
    part.claims.push(Claim::check(
        "ch6.remark_6_5_1.parallel_axis_rejected",
        6,
        "Remark 6.5.1: a ground reaction whose axis is parallel to the ground has no ZMP: the \
         construction, (6.19) and the plane-general formula return the typed error \
         AxisParallelToPlane",
        all_of(
            "random wrenches with the force in the ground plane rejected by all three",
            n_ok.parallel_rejected,
            cases,
        ),
    ));
    part.claims.push(Claim::check_bound(
        "ch6.eq_6_19.geometric_vs_plane_general",
        6,
        "The construction (§6.5) and the plane-general formula z = Q + n∧m_Q/(n·f) give the \
         same point: largest relative difference",
        geo,
        AGREE_BOUND,
        "",
    ));
    part.claims.push(Claim::check_bound(
        "ch6.eq_6_19.explicit_vs_plane_general",
        6,
        "(6.19) in a ground-aligned frame Ψ₀ (wrench re-expressed by the dual map) and the \
         plane-general formula give the same point: largest relative difference",
        exp,
        AGREE_BOUND,
        "",
    ));
    part.claims.push(
        Claim::check_bound(
            "ch6.eq_6_19.plane_point_independence",
            6,
            "The ZMP does not depend on which point of the plane is used: largest relative \
             difference",
            shift,
            AGREE_BOUND,
            "",
        )
        .note("A second plane point up to 2.8 m away in the plane."),
    );
    part.claims.push(
        Claim::check_bound(
            "ch6.eq_6_19.rigid_motion_covariance",
            6,
            "Remark 6.5.4 (coordinate-free): the ZMP moves as a point under any rigid motion of \
             wrench and plane: largest relative difference",
            motion,
            AGREE_BOUND,
            "",
        )
        .note("Random rotations (rotation vectors up to 5.2 rad) and translations up to 3.5 m."),
    );
    let pts = |col: usize| -> Vec<(f64, f64)> {
        rows.iter()
            .map(|r| (r[1].to_degrees(), r[col].max(1e-18).log10()))
            .collect()
    };
    let svg = Plot::new(
        "ZMP: geometric vs (6.19) vs plane-general",
        "θ, angle between n and f (°)",
        "log10 relative difference",
    )
    .scatter("geometric − plane-general", pts(3))
    .scatter("(6.19) − plane-general", pts(4))
    .hline(AGREE_BOUND.log10(), "bound 1e-12")
    .render();
    part.figures.push(Figure::new(
        "eq_6_19_agreement",
        None,
        "Relative differences between the three ZMP computations over random wrenches and \
         planes (exact zeros drawn at 1e-18); all at round-off.",
        svg,
    ));
    part.tables.push(DataTable::new(
        "eq_6_19_agreement",
        &[
            "case",
            "theta_rad",
            "pitch_m",
            "geometric_rel",
            "explicit_rel",
            "plane_point_rel",
            "rigid_motion_rel",
            "tangential_moment_construction_rel",
            "tangential_moment_6_19_rel",
        ],
        rows,
    ));
    part.snapshots.push(Snapshot::new(
        "ch6_eq_6_19_agreement",
        &serde_json::json!({
            "cases": cases,
            "geometric_within_bound": geo <= AGREE_BOUND,
            "explicit_within_bound": exp <= AGREE_BOUND,
            "plane_point_within_bound": shift <= AGREE_BOUND,
            "rigid_motion_within_bound": motion <= AGREE_BOUND,
            "statements_holding": [n_ok.construction, n_ok.step2, n_ok.l_cross_f, n_ok.normal_moment, n_ok.on_ground,
                n_ok.tan_theta, n_ok.theorem3, n_ok.explicit, n_ok.parallel_rejected],
            "length_reading_is_zmp": n_ok.length_reading,
            "negative_pitch": n_ok.negative_pitch,
        }),
        6,
    ));
    Ok(part)
}

// ---------------------------------------------------------------------------------------------

fn remark_6_5_2(_ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch6.remark_6_5_2_small_angle";
    let err = lib_err(id);
    let plane = GroundPlane::horizontal();
    let lam = 0.03; // m
    let mut rows = Vec::new();
    let mut at = |deg: f64| -> LibResult<(f64, f64, f64)> {
        let th = deg.to_radians();
        let f = Vector3::new(th.sin(), 0.0, th.cos()) * 600.0;
        let w = Wrench::from_force_at_point(&Point3::new(0.05, 0.0, 0.0), &f)?
            .plus(&Wrench::new(f * lam, Vector3::zeros())?);
        let c = ZmpConstruction::new(&w, &plane, &ZmpOptions::default())?;
        let exact = c.l.norm();
        let approx = c.l_small_angle();
        let rel = (exact - approx) / exact;
        rows.push(vec![deg, c.theta, exact, approx, rel]);
        Ok((exact, approx, rel))
    };
    let mut worst_10 = 0.0_f64;
    for k in 1..=90 {
        let deg = k as f64 * 0.5;
        let (_, _, rel) = at(deg).map_err(&err)?;
        if deg <= 10.0 {
            worst_10 = worst_10.max(rel);
        }
    }
    let (_, _, rel_fric) = at(0.1f64.atan().to_degrees()).map_err(&err)?;
    let (_, _, rel_cone) = at(0.6f64.atan().to_degrees()).map_err(&err)?;
    rows.sort_by(|a, b| a[0].total_cmp(&b[0]));
    // first angle with a relative error above 1 % and 5 %
    let first_above = |thr: f64| {
        rows.iter()
            .find(|r| r[4] > thr)
            .map(|r| r[0])
            .unwrap_or(f64::NAN)
    };
    let (deg_1, deg_5) = (first_above(0.01), first_above(0.05));
    // the error against its closed form 1 − θ/tan θ, and the small-angle statement over the
    // grid points with friction ratio tan θ ≤ 0.1
    let closed = rows
        .iter()
        .map(|r| (r[4] - (1.0 - r[1] / r[1].tan())).abs())
        .fold(0.0_f64, f64::max);
    let small: Vec<&Vec<f64>> = rows.iter().filter(|r| r[1].tan() <= 0.1).collect();
    let small_ok = small.iter().filter(|r| r[4] <= 0.01).count();
    let mut part = ChapterPart::new();
    part.note = format!(
        "The construction (|l| exact) on a 600 N wrench of pitch 0.03 m on horizontal ground, θ \
         from 0.5° to 45° in steps of 0.5°; the relative error of |λ|θ does not depend on λ or \
         |f|. It passes 1 % at θ = {deg_1}° and 5 % at θ = {deg_5}°; at a friction ratio of 0.1 \
         (θ = 5.7°) it is {:.2} %, at the edge of a μ = 0.6 friction cone (θ = 31°) {:.1} %.",
        rel_fric * 100.0,
        rel_cone * 100.0
    );
    part.claims.push(
        Claim::statement(
            "ch6.remark_6_5_2.small_angle",
            6,
            "§6.5, Remark 6.5.2",
            "Remark 6.5.2: if the friction forces are much smaller than the normal force, \
             |l| ≈ λθ",
            all_of(
                "angles with a friction ratio tan θ ≤ 0.1 (our reading of 'much smaller') at \
                 which |λ|θ is within 1 % of |l| (our reading of '≈')",
                small_ok,
                small.len(),
            ),
        )
        .because(Cause::unexplained(
            "the error was compared with its closed form 1 − θ/tan θ",
        )),
    );
    part.claims.push(
        Claim::check_bound(
            "ch6.remark_6_5_2.error_closed_form",
            6,
            "The relative error (|l| − |λ|θ)/|l| of the construction equals 1 − θ/tan θ: largest \
             difference over the grid",
            closed,
            CANCELLATION_BOUND,
            "",
        )
        .note(
            "Bound: both sides cancel to θ²/3 at θ = 0.5°, which leaves ε/θ² ≈ 1e-12 of \
             round-off.",
        ),
    );
    let pts = |col: usize| {
        rows.iter()
            .map(|r| (r[0], r[col] * 100.0))
            .collect::<Vec<_>>()
    };
    let svg = Plot::new(
        "Remark 6.5.2: |l| = |λ| tan θ vs |λ| θ",
        "θ (°)",
        "relative error of |λ|θ (%)",
    )
    .line("construction: (|l| − |λ|θ)/|l|", pts(4))
    .dashed(
        "1 − θ/tan θ",
        rows.iter()
            .map(|r| (r[0], (1.0 - r[1] / r[1].tan()) * 100.0))
            .collect(),
    )
    .hline(1.0, "1 %")
    .hline(5.0, "5 %")
    .render();
    part.figures.push(Figure::new(
        "remark_6_5_2_small_angle",
        None,
        "Relative error of the small-angle approximation |l| ≈ λθ of Remark 6.5.2, from the \
         geometric construction, against 1 − θ/tan θ.",
        svg,
    ));
    part.tables.push(DataTable::new(
        "remark_6_5_2_small_angle",
        &[
            "theta_deg",
            "theta_rad",
            "l_exact_m",
            "l_small_angle_m",
            "rel_error",
        ],
        rows,
    ));
    part.snapshots.push(Snapshot::new(
        "ch6_remark_6_5_2_small_angle",
        &serde_json::json!({
            "rel_error_friction_0_1": rel_fric,
            "rel_error_max_10deg": worst_10,
            "rel_error_mu_0_6": rel_cone,
            "deg_error_1pct": deg_1,
            "deg_error_5pct": deg_5,
        }),
        6,
    ));
    Ok(part)
}

// ---------------------------------------------------------------------------------------------

/// The push scenario of docs/models/zmp.md: 60 kg, CoM 0.9 m above the ankle midpoint, at rest
/// (a_C = 0, ḣ_C = 0: the feet resist the push), a horizontal push at 1.2 m.
const PUSH_MASS: f64 = 60.0;
const PUSH_COM_HEIGHT: f64 = 0.9;
const PUSH_HEIGHT: f64 = 1.2;
const PUSH_FORCE: f64 = 50.0;
/// A ZMP moved by more than this is "another point" (m): the order of the CoP resolution of a
/// force plate, far above round-off and far below a foot's size.
const OMISSION_THRESHOLD: f64 = 1e-3;

fn zmp_shift(mass: f64, com_h: f64, push_h: f64, push: f64) -> LibResult<(f64, f64)> {
    let body = CentroidalMotion::new(
        mass,
        Point3::new(0.0, 0.0, com_h),
        Vector3::zeros(),
        Vector3::zeros(),
        CentroidalMotion::gravity_down_z(),
    )?;
    let plane = GroundPlane::horizontal();
    let o = ZmpOptions::default();
    let dist = Wrench::from_force_at_point(
        &Point3::new(0.0, 0.0, push_h),
        &Vector3::new(push, 0.0, 0.0),
    )?;
    let with = body.zmp(&dist, &plane, &o)?;
    let without = body.zmp(&Wrench::zero(), &plane, &o)?;
    Ok((with.point.x, without.point.x))
}

fn sec_6_2_disturbance(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch6.sec_6_2_disturbance";
    let err = lib_err(id);
    let (with, without) =
        zmp_shift(PUSH_MASS, PUSH_COM_HEIGHT, PUSH_HEIGHT, PUSH_FORCE).map_err(&err)?;
    let error = (with - without).abs();
    let analytic = PUSH_HEIGHT * PUSH_FORCE / (PUSH_MASS * STANDARD_GRAVITY);
    // the rigid body in contact: group-1 ZMP with the disturbance = CoP of the contact forces
    let cases = ctx.pick(200, 5000);
    let mut rng = Uniform::seeded(0x0062_d157);
    let mut worst = 0.0_f64;
    let mut same = 0usize;
    let o = ZmpOptions::default();
    for _ in 0..cases {
        let (plane, _) = random_case(&mut rng).map_err(&err)?;
        let n = plane.normal().into_inner();
        let (e1, e2) = plane.tangent_basis();
        let contacts: Vec<PointContact> = (0..4)
            .map(|_| {
                let p = plane.point() + e1 * rng.range(-0.15, 0.15) + e2 * rng.range(-0.1, 0.1);
                let fz = rng.range(20.0, 300.0);
                PointContact::new(
                    p,
                    n * fz + (e1 * rng.range(-0.4, 0.4) + e2 * rng.range(-0.4, 0.4)) * fz,
                )
            })
            .collect::<LibResult<_>>()
            .map_err(&err)?;
        let mass = rng.range(5.0, 100.0);
        let com = plane.point() + n * rng.range(0.3, 1.2) + rng.vec(0.1);
        let push_at = com + rng.vec(0.5);
        let push = Wrench::from_force_at_point(&push_at, &rng.vec(60.0)).map_err(&err)?;
        let dist = push.plus(&Wrench::new(rng.vec(5.0), Vector3::zeros()).map_err(&err)?);
        let g = CentroidalMotion::gravity_down_z();
        let total = net_wrench(&contacts).map_err(&err)?.plus(&dist);
        let a_c = total.force() / mass + g;
        let hdot = *total.shifted_to(&com).map_err(&err)?.moment();
        let body = CentroidalMotion::new(mass, com, a_c, hdot, g).map_err(&err)?;
        let z = body.zmp(&dist, &plane, &o).map_err(&err)?;
        let cop = center_of_pressure(&contacts, &plane, &o).map_err(&err)?;
        let z2 = zmp_on_plane(&net_wrench(&contacts).map_err(&err)?, &plane, &o).map_err(&err)?;
        let scale = 1.0 + cop.coords.norm();
        let d = ((z.point - cop).norm().max((z2.point - cop).norm())) / scale;
        worst = worst.max(d);
        same += usize::from(d <= AGREE_BOUND);
    }
    // dependence on the push: height and force
    let mut rows = Vec::new();
    let (mut wrong, mut worst_analytic) = (0usize, 0.0_f64);
    for k in 0..=12 {
        let h = 0.3 + 0.1 * f64::from(k);
        for &f in &[25.0, 50.0, 100.0] {
            let (w, wo) = zmp_shift(PUSH_MASS, PUSH_COM_HEIGHT, h, f).map_err(&err)?;
            let e = (w - wo).abs();
            let a = h * f / (PUSH_MASS * STANDARD_GRAVITY);
            wrong += usize::from(e > OMISSION_THRESHOLD);
            worst_analytic = worst_analytic.max((e - a).abs() / a);
            rows.push(vec![h, f, w, wo, w - wo]);
        }
    }
    let pushes = rows.len();
    let mut part = ChapterPart::new();
    part.note = format!(
        "Group 1 (§6.2): the ZMP from gravity and inertia forces (and, corrected, the \
         disturbance); group 2: from the ground reaction. Random cases: {cases} rigid bodies \
         (5–100 kg) on random planes with four frictional contacts and random pushes, with \
         a_C and ḣ_C from Newton–Euler. Push grid: a 60 kg robot at rest, CoM at 0.9 m, \
         horizontal pushes of 25, 50 and 100 N at 0.3–1.5 m ({pushes} pushes; \
         docs/models/zmp.md). A 50 N push at 1.2 m moves the point by {error:.4} m \
         (with {with:.4} m, without {without:.4} m; h·F/(m g) = {analytic:.4} m), comparable \
         with the 0.15 m from ankle to toe of a 0.25 m foot. The report gives no number."
    );
    part.claims.push(
        Claim::statement(
            "ch6.sec_6_2.dynamics_zmp_equals_cop",
            6,
            "§6.2 and its footnote 2",
            "§6.2: with the disturbance included, the group-1 and group-2 definitions give the \
             same point, the CoP, also with external disturbances",
            all_of(
                "random bodies for which the group-1 ZMP, the group-2 ZMP and the CoP of the \
                 contact forces are within 1e-12 (relative to 1 m + |z|) of each other",
                same,
                cases,
            ),
        )
        .because(Cause::unexplained(
            "the Newton–Euler balance of the random cases was checked to round-off",
        ))
        .note(format!("Largest relative distance {worst:.1e}.")),
    );
    part.claims.push(
        Claim::statement(
            "ch6.sec_6_2.disturbance_omission_error",
            6,
            "§6.2, after the group-1 definitions",
            "§6.2: the group-1 definitions quoted by the report leave out external disturbances, \
             which makes them incomplete: without the disturbance they give another point",
            all_of(
                "pushes of the grid for which the definition without the disturbance puts the \
                 ZMP more than 1 mm (the order of a force plate's CoP resolution) from the ZMP \
                 with it",
                wrong,
                pushes,
            ),
        )
        .because(Cause::unexplained("the error was compared with h·F/(m g)")),
    );
    part.claims.push(Claim::check_bound(
        "ch6.sec_6_2.disturbance_error_analytic",
        6,
        "For a quasi-static horizontal push the omission error is h·F/(m g): largest relative \
         difference over the push grid",
        worst_analytic,
        ANALYTIC_BOUND,
        "",
    ));
    let series = |f: f64| {
        rows.iter()
            .filter(|r| r[1] == f)
            .map(|r| (r[0], r[4]))
            .collect::<Vec<_>>()
    };
    let svg = Plot::new(
        "§6.2: ZMP error when the disturbance is left out (60 kg, at rest)",
        "push height (m)",
        "ZMP(with push) − ZMP(definition without push) (m)",
    )
    .line("push 25 N", series(25.0))
    .line("push 50 N", series(50.0))
    .line("push 100 N", series(100.0))
    .hline(
        0.15,
        "toe edge of a 0.25 m foot (0.15 m ahead of the ankle)",
    )
    .render();
    part.figures.push(Figure::new(
        "sec_6_2_disturbance",
        None,
        "Error of the group-1 ZMP definitions that leave out the disturbance (§6.2), for a \
         horizontal push on a 60 kg robot at rest, against push height and force.",
        svg,
    ));
    part.tables.push(DataTable::new(
        "sec_6_2_disturbance",
        &[
            "push_height_m",
            "push_N",
            "zmp_with_m",
            "zmp_without_m",
            "error_m",
        ],
        rows,
    ));
    part.snapshots.push(Snapshot::new(
        "ch6_sec_6_2_disturbance",
        &serde_json::json!({
            "zmp_with_push_m": with,
            "zmp_without_push_m": without,
            "error_m": error,
            "analytic_m": analytic,
            "cases": cases,
            "dynamics_equals_cop": worst <= AGREE_BOUND,
        }),
        6,
    ));
    Ok(part)
}

// ---------------------------------------------------------------------------------------------

/// §6.2 example 1: one-legged stance on an unactuated ankle (an inverted pendulum of a point
/// mass on a massless leg), from 1° until the leg is 20° from vertical. Returns rows
/// (t, φ, zmp_x, signed distance), the minimum signed distance and the number of samples in
/// which the ZMP is strictly inside the foot with a positive normal force.
fn falling_pendulum(
    id: &'static str,
    ankle_h: f64,
    dt: f64,
) -> Result<(Vec<Vec<f64>>, f64, usize)> {
    use phs_core::ode::{Direction, EventFn, FnSystem, Method, SolverOptions, StopReason, solve};
    let err = lib_err(id);
    let (mass, len, g0) = (50.0, 1.0, STANDARD_GRAVITY);
    let foot = [
        Point3::new(-0.1, -0.05, 0.0),
        Point3::new(0.15, -0.05, 0.0),
        Point3::new(0.15, 0.05, 0.0),
        Point3::new(-0.1, 0.05, 0.0),
    ];
    let plane = GroundPlane::horizontal();
    let poly = SupportPolygon::new(&foot, plane, 1e-9).map_err(&err)?;
    let ankle = Point3::new(0.0, 0.0, ankle_h);
    let rhs = |phi: f64| g0 / len * phi.sin();
    // φ̈ = (g/L) sin φ from 1° at rest by RK4 at the fixed step dt, until φ reaches 20°
    let leg = FnSystem::new(2, |_t: f64, x: &[f64], dx: &mut [f64]| {
        dx[0] = x[1];
        dx[1] = rhs(x[0]);
    });
    let tipped = EventFn::new(Direction::Rising, |_t: f64, x: &[f64]| {
        x[0] - 20f64.to_radians()
    });
    let opts = SolverOptions::default()
        .with_fixed_step(dt)
        .and_then(|o| o.with_max_steps(1_000_000))
        .map_err(|x| HarnessError::experiment(id, x))?;
    let sol = solve(
        Method::Rk4,
        &leg,
        0.0,
        &[1f64.to_radians(), 0.0],
        10.0,
        &tipped,
        &opts,
    )
    .map_err(|x| HarnessError::experiment(id, x))?;
    // the samples before the leg reaches 20° (the last recorded state is the event's)
    let n = sol.t.len() - usize::from(matches!(sol.stop, StopReason::Event { .. }));
    let mut rows = Vec::new();
    let mut min_d = f64::INFINITY;
    let mut inside = 0usize;
    for k in 0..n {
        let (t, st) = (sol.t[k], sol.state(k));
        let (phi, om) = (st[0], st[1]);
        // point mass on the leg: c = ankle + L (sin φ, 0, cos φ), a_C from φ, φ̇, φ̈
        let acc = rhs(phi);
        let (s, c) = phi.sin_cos();
        let com = ankle + Vector3::new(s, 0.0, c) * len;
        let a_c = Vector3::new(c * acc - s * om * om, 0.0, -s * acc - c * om * om) * len;
        let body = CentroidalMotion::new(
            mass,
            com,
            a_c,
            Vector3::zeros(),
            CentroidalMotion::gravity_down_z(),
        )
        .map_err(&err)?;
        let z = body
            .zmp(&Wrench::zero(), &plane, &ZmpOptions::default())
            .map_err(&err)?;
        let d = poly.signed_distance(&z.point);
        min_d = min_d.min(d);
        inside +=
            usize::from(poly.location(&z.point) == PolygonLocation::Inside && z.normal_force > 0.0);
        rows.push(vec![t, phi, z.point.x, d]);
    }
    Ok((rows, min_d, inside))
}

/// §6.2: "the ZMP lying strictly within the support polygon only tells us that the stance foot
/// will not start to rotate about one of its edges". Random loads through the ankle (force
/// pressing the foot down, with tangential components, and an ankle torque) on a rigid foot
/// of random mass and inertia resting flat on its four corners: the ZMP of the ground wrench
/// that holds it at rest (screw-zmp) against its motion from the contact problem. Returns
/// (inside: loads, of them not rotating; outside: loads, of them rotating; largest angular
/// acceleration of an inside load).
fn foot_rotation_cases(cases: usize, foot: &[Point3<f64>; 4]) -> LibResult<([usize; 4], f64)> {
    let plane = GroundPlane::horizontal();
    let poly = SupportPolygon::new(foot, plane, 1e-9)?;
    let corners: Vec<(f64, f64)> = foot.iter().map(|p| (p.x, p.y)).collect();
    let mut rng = Uniform::seeded(0x0006_0203);
    let mut counts = [0usize; 4];
    let mut worst_inside = 0.0_f64;
    for _ in 0..cases {
        let mass = rng.range(0.5, 2.0);
        let com = Point3::new(rng.range(-0.05, 0.1), rng.range(-0.03, 0.03), 0.0);
        let (ixx, iyy) = (rng.range(1e-3, 1e-2), rng.range(2e-3, 2e-2));
        let ixy = rng.range(-0.3, 0.3) * (ixx * iyy).sqrt();
        // kinetic energy of z, φ_x, φ_y with the CoM on the sole plane: v_z = ż + cy φ̇_x − cx φ̇_y
        let lever = Vector3::new(1.0, com.y, -com.x);
        let m = lever * lever.transpose() * mass
            + Matrix3::new(0.0, 0.0, 0.0, 0.0, ixx, ixy, 0.0, ixy, iyy);
        let fz = rng.range(50.0, 800.0);
        let f = Vector3::new(rng.range(-0.5, 0.5) * fz, rng.range(-0.5, 0.5) * fz, -fz);
        let ankle = Point3::new(0.0, 0.0, rng.range(0.0, 0.1));
        let torque = Vector3::new(rng.range(-0.1, 0.1) * fz, rng.range(-0.25, 0.25) * fz, 0.0);
        let load = Wrench::from_force_at_point(&ankle, &f)?
            .plus(&Wrench::new(torque, Vector3::zeros())?)
            .plus(&Wrench::from_force_at_point(
                &com,
                &Vector3::new(0.0, 0.0, -mass * STANDARD_GRAVITY),
            )?);
        let ground = load.scaled(-1.0)?;
        let z = zmp_on_plane(&ground, &plane, &ZmpOptions::default())?;
        let q = Vector3::new(load.force().z, load.moment().x, load.moment().y);
        // no solution of the contact problem counts against both statements
        let spin =
            screw_zmp::sole_accelerations(&corners, &m, &q)?.map_or(f64::NAN, |a| a.y.hypot(a.z));
        let bound = 1e-9 * (1.0 + q.norm() / mass);
        match poly.location(&z.point) {
            PolygonLocation::Inside => {
                counts[0] += 1;
                counts[1] += usize::from(spin <= bound);
                worst_inside = worst_inside.max(if spin.is_nan() { f64::INFINITY } else { spin });
            }
            PolygonLocation::Outside => {
                counts[2] += 1;
                counts[3] += usize::from(spin > bound);
            }
            PolygonLocation::OnEdge => {}
        }
    }
    Ok((counts, worst_inside))
}

/// Ankle heights above the sole of the §6.2 example 1 (m): 0 is the report's idealisation.
const ANKLE_HEIGHTS: [f64; 5] = [0.0, 0.04, 0.08, 0.12, 0.2];

fn sec_6_2_polygon(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch6.sec_6_2_support_polygon";
    let err = lib_err(id);
    let dt = ctx.pick(2e-3, 5e-4);
    let (rows, min_d, _) = falling_pendulum(id, 0.08, dt)?;
    let t_fall = rows.last().map(|r| r[0]).unwrap_or(f64::NAN);
    let mut sens = Vec::new();
    let (mut inside, mut samples) = (0usize, 0usize);
    for &h in &ANKLE_HEIGHTS {
        let (r, m, ins) = falling_pendulum(id, h, dt)?;
        sens.push((h, m));
        inside += ins;
        samples += r.len();
    }
    // example 2: the foot rotating about its front or rear edge: all pressure on that edge
    let plane = GroundPlane::horizontal();
    let foot = [
        Point3::new(-0.1, -0.05, 0.0),
        Point3::new(0.15, -0.05, 0.0),
        Point3::new(0.15, 0.05, 0.0),
        Point3::new(-0.1, 0.05, 0.0),
    ];
    let poly = SupportPolygon::new(&foot, plane, 1e-9).map_err(&err)?;
    let loads = ctx.pick(50, 400);
    let mut rng = Uniform::seeded(0x0006_0202);
    let mut on_edge = 0usize;
    for k in 0..loads {
        let x = if k % 2 == 0 { 0.15 } else { -0.1 };
        let n_pts = 2 + k % 3;
        let contacts = (0..n_pts)
            .map(|_| {
                let fz = rng.range(10.0, 400.0);
                PointContact::new(
                    Point3::new(x, rng.range(-0.05, 0.05), 0.0),
                    Vector3::new(rng.range(-0.5, 0.5) * fz, rng.range(-0.5, 0.5) * fz, fz),
                )
            })
            .collect::<LibResult<Vec<_>>>()
            .map_err(&err)?;
        let z = zmp_on_plane(
            &net_wrench(&contacts).map_err(&err)?,
            &plane,
            &ZmpOptions::default(),
        )
        .map_err(&err)?;
        on_edge += usize::from(poly.location(&z.point) == PolygonLocation::OnEdge);
    }
    let (rot, rot_worst) = foot_rotation_cases(ctx.pick(400, 4000), &foot).map_err(&err)?;
    let mut part = ChapterPart::new();
    part.note = "Foot: 0.25 m × 0.1 m, from 0.1 m behind to 0.15 m ahead of the ankle; ZMP \
                 classified with a 1 nm edge band (docs/models/zmp.md)."
        .to_string();
    part.claims.push(
        Claim::statement(
            "ch6.sec_6_2.zmp_inside_foot_does_not_rotate",
            6,
            "§6.2",
            "“The ZMP lying strictly within the support polygon only tells us that the stance \
             foot … will not start to rotate about one of its edges”",
            all_of(
                "random loads through the ankle on a rigid foot at rest on its four corners \
                 whose ZMP is strictly inside the foot and under which the foot does not start \
                 to rotate (angular acceleration zero in the unilateral contact problem)",
                rot[1],
                rot[0],
            ),
        )
        .because(Cause::unexplained(
            "the contact problem was solved by enumerating the active corner sets; the ZMP was \
             computed by screw-zmp from the wrench that holds the foot at rest",
        ))
        .note(format!(
            "Foot 0.5–2 kg with random centre of mass and inertia, load 50–800 N pressing down \
             with tangential parts up to half of it at an ankle 0–0.1 m above the sole, ankle \
             torques moving the ZMP up to 0.25 m; frictional contact (no sliding). Largest \
             angular acceleration of a load with the ZMP inside: {rot_worst:.1e} rad/s². That \
             it tells nothing about falling is the two examples."
        )),
    );
    part.claims.push(Claim::check(
        "ch6.sec_6_2.zmp_outside_foot_rotates",
        6,
        "The converse, which the report does not state: a load whose ZMP would lie outside the \
         foot makes it start to rotate about an edge",
        all_of(
            "random loads of the same set with the ZMP outside the foot under which the foot's \
             angular acceleration is not zero",
            rot[3],
            rot[2],
        ),
    ));
    part.claims.push(
        Claim::statement(
            "ch6.sec_6_2.unactuated_ankle_falls_with_zmp_inside",
            6,
            "§6.2, example 1",
            "§6.2 example 1: a biped standing on one leg with an unactuated ankle falls like an \
             inverted pendulum, while the ZMP stays inside the support polygon",
            all_of(
                format!(
                    "samples of the falls from 1° to 20° (ankle heights {}) in which the ZMP is \
                     strictly inside the foot and the normal force positive",
                    ANKLE_HEIGHTS
                        .iter()
                        .map(|h| format!("{h:.2}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                        + " m"
                ),
                inside,
                samples,
            ),
        )
        .because(Cause::model_choice(
            "ankle height above the sole (the report's example has none)",
            "docs/models/zmp.md#support-polygon-caveat",
            format!(
                "smallest distance from the edge over the fall: {}; the ZMP leaves the foot \
                 once tan φ > 0.1 m/h",
                sens.iter()
                    .map(|(h, m)| format!("{m:.4} m at h = {h:.2} m"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ))
        .note(format!(
            "A 50 kg point mass on a massless 1 m leg; the fall from 1° to 20° takes \
             {t_fall:.2} s. Without ankle torque the ZMP is where the leg force meets the \
             ground, h tan φ behind the ankle. Smallest distance from the edge: {}.",
            sens.iter()
                .map(|(h, m)| format!("{m:.4} m at h = {h:.2} m"))
                .collect::<Vec<_>>()
                .join(", ")
        )),
    );
    part.claims.push(
        Claim::statement(
            "ch6.sec_6_2.toe_roll_zmp_on_edge",
            6,
            "§6.2, example 2",
            "§6.2 example 2: a foot rotating about its front or rear edge has its ZMP on the edge \
             of the support polygon (not strictly within it)",
            all_of(
                "random loads with all pressure on the front or the rear edge (2–4 points, \
                 friction up to half the normal force) whose ZMP lies on the edge",
                on_edge,
                loads,
            ),
        )
        .because(Cause::unexplained(
            "the ZMP of edge loads is a convex combination of edge points",
        ))
        .note(
            "Only the contact is modelled: that the walking robot does not fall is not \
             simulated.",
        ),
    );
    let svg = Plot::new(
        "§6.2: unactuated ankle — the robot falls, the ZMP stays in the foot",
        "t (s)",
        "(m) / (rad)",
    )
    .line(
        "leg angle φ (rad)",
        rows.iter().map(|r| (r[0], r[1])).collect(),
    )
    .line("ZMP x (m)", rows.iter().map(|r| (r[0], r[2])).collect())
    .line(
        "signed distance to the foot edge (m)",
        rows.iter().map(|r| (r[0], r[3])).collect(),
    )
    .hline(0.15, "toe")
    .hline(-0.1, "heel")
    .render();
    part.figures.push(Figure::new(
        "sec_6_2_unactuated_ankle",
        None,
        "§6.2 example 1: an inverted pendulum on an unactuated ankle falls (φ grows) while the ZMP \
         from gravity and inertia stays strictly inside the foot.",
        svg,
    ));
    part.tables.push(DataTable::new(
        "sec_6_2_unactuated_ankle",
        &["t_s", "phi_rad", "zmp_x_m", "signed_distance_m"],
        rows,
    ));
    part.snapshots.push(Snapshot::new(
        "ch6_sec_6_2_support_polygon",
        &serde_json::json!({
            "min_signed_distance_m": min_d,
            "fall_time_s": round_to(t_fall, 0.01),
            "edge_loads_on_edge": on_edge,
            "inside_samples": [inside, samples],
            "foot_rotation_inside_outside": rot,
            "ankle_height_sensitivity": sens.iter().map(|(h, m)| vec![*h, *m]).collect::<Vec<_>>(),
        }),
        4,
    ));
    Ok(part)
}

fn round_to(x: f64, q: f64) -> f64 {
    (x / q).round() * q
}

// ---------------------------------------------------------------------------------------------

fn errata(_ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch6.errata";
    let err = lib_err(id);
    let mut part = ChapterPart::new();
    let o = ZmpOptions::default();
    // 1. |l| = λ|f_⊥|/|f| with the right-hand-rule direction is wrong for λ < 0.
    let w = fig_6_2_wrench().map_err(&err)?; // λ = −0.069 m
    let plane = GroundPlane::horizontal();
    let c = ZmpConstruction::new(&w, &plane, &o).map_err(&err)?;
    let n = plane.normal().into_inner();
    let rhr = c.f_n.cross(w.force()).normalize();
    let literal = c.p + rhr * (c.pitch.abs() * c.f_perp.norm() / w.force().norm());
    let tangential = |z: &Point3<f64>| -> LibResult<f64> {
        let m = *w.shifted_to(z)?.moment();
        Ok((m - n * m.dot(&n)).norm())
    };
    let t_lit = tangential(&literal).map_err(&err)?;
    let t_ok = tangential(&c.zmp.point).map_err(&err)?;
    let doc = "docs/errata/screw-zmp.md";
    part.note = "Each erratum is re-derived independently in the test suite of screw-zmp \
                 (tests/errata.rs); the derivations are linked."
        .to_string();
    let expected = 2.0 * c.pitch.abs() * w.force().norm() * c.theta.sin();
    part.claims.push(
        Claim::erratum(
            6,
            "l_sign_negative_pitch",
            "§6.5, step 3 and proof condition 3",
            "|l| = λ|f_⊥|/|f|, direction by the right-hand rule from W_n to W^grf; \
             |l ∧ f| = λ|f_⊥|/|f|·|f| = |λ f_⊥|",
            "l = λ (f_n ∧ f)/|f|²: length |λ||f_⊥|/|f| = |λ| tan θ, along f_n ∧ f for λ > 0 \
             and against it for λ < 0. The printed step is right if λ|f_⊥|/|f| is read as a \
             signed length along f_n ∧ f; read as a length (|λ|) it gives the mirror point for \
             λ < 0",
            format!("{doc}#erratum-1-direction-of-l-for-a-negative-pitch"),
        )
        .note(format!(
            "The report's own Figure 6.2 wrench has λ < 0 ({:.4} m). Standing on horizontal \
             ground at θ = {:.1}°, the length reading leaves a tangential moment of {t_lit:.3} \
             N·m (2|λ||f| sin θ = {expected:.3} N·m) at the point it finds; the signed \
             reading leaves {t_ok:.0e} N·m.",
            c.pitch,
            c.theta.to_degrees()
        )),
    );
    part.claims.push(Claim::erratum(
        6,
        "dec3_moment_vector",
        "§6.4, DEC3",
        "|M'| = −r ∧ F",
        "M' = −r ∧ F (a vector, normal to the plane of (Δ) and (Δ)'_f) and |M'| = |r_⊥||F|, r_⊥ \
         the part of r perpendicular to (Δ). The printed identity is right with M' in place of \
         |M'|",
        format!("{doc}#erratum-2-dec3-equates-a-magnitude-with-a-vector"),
    ));
    // Theorem 3, λ ≠ 0 and ω'_m ⟂ ω: no location exists
    let w3 =
        Wrench::new(Vector3::new(0.0, 0.0, 5.0), Vector3::new(0.0, 0.0, 100.0)).map_err(&err)?;
    let mut smallest = f64::INFINITY;
    let mut rejected = 0usize;
    let shifts = [0.0, 0.1, 0.5];
    for d in shifts {
        let axis = Line::new(Point3::new(d, -d, 0.0), UnitAxis::z()).map_err(&err)?;
        rejected +=
            usize::from(theorem3_translated_force_plus_moment(&w3, &axis, UnitAxis::x()).is_err());
        let ls = decompose_onto(
            &w3,
            &force_on(&axis).map_err(&err)?,
            &moment_on(Vector3::x()).map_err(&err)?,
        )
        .map_err(&err)?;
        smallest = smallest.min(ls.relative_residual);
    }
    part.claims.push(
        Claim::erratum(
            6,
            "theorem3_perpendicular_moment",
            "§6.4, after Theorem 3",
            "for a given ω, ω'_m and λ ≠ 0 there exists one location of screw S'_f for which a \
             valid decomposition exists",
            "one location if ω'_m · ω ≠ 0, none if ω'_m ⟂ ω: the ω-component of the left side of \
             (6.12) is λ for every translation. The printed sentence is right as 'at most one \
             location'",
            format!(
                "{doc}#erratum-3-theorem-3-location-for-a-moment-axis-perpendicular-to-the-force"
            ),
        )
        .note(format!(
            "A 100 N wrench of pitch 0.05 m along z with ω'_m along x, force axis through \
             {} points: the rule rejects {rejected} of {}, and the least-squares \
             decomposition misses by at least {smallest:.3} (relative).",
            shifts.len(),
            shifts.len()
        )),
    );
    // Theorem 3, λ = 0: the trivial decomposition always exists; ω'_2 means ω'_m
    let f0 = Wrench::pure_force(
        &Line::new(Point3::origin(), UnitAxis::z()).map_err(&err)?,
        100.0,
    )
    .map_err(&err)?;
    let trivial = theorem3_translated_force_plus_moment(
        &f0,
        &Line::new(Point3::new(0.0, 0.0, 0.3), UnitAxis::z()).map_err(&err)?,
        UnitAxis::new(Vector3::new(0.0, 0.6, 0.8)).map_err(&err)?,
    )
    .map_err(&err)?;
    part.claims.push(
        Claim::erratum(
            6,
            "theorem3_pure_force",
            "§6.4, after Theorem 3",
            "If λ = 0 … either ω'_m ⟂ ω, in which case a valid decomposition exists for any \
             translation of S perpendicular to ω'_2 (this is equivalent to DEC3), or no \
             decomposition on S'_f and S'_m exists at all",
            "overstated: for ω'_m not ⟂ ω the decomposition with (Δ)'_f = (Δ) and zero moment \
             exists, as Theorem 3 itself says ((6.10) holds with a zero left side); it is the \
             only one. 'No decomposition' is right for decompositions with a non-zero moment; \
             ω'_2 reads ω'_m",
            format!("{doc}#erratum-4-theorem-3-for-a-pure-force"),
        )
        .note(format!(
            "A 100 N pure force along z, ω'_m = (0, 0.6, 0.8), force axis (Δ) itself: force \
             intensity {:.1} N, moment {:.1} N·m.",
            trivial.force_intensity, trivial.moment_pseudo_intensity
        )),
    );
    part.snapshots.push(Snapshot::new(
        "ch6_errata",
        &serde_json::json!({
            "literal_l_tangential_moment_Nm": t_lit,
            "theorem3_perpendicular_rejected": rejected,
            "theorem3_perpendicular_smallest_residual": smallest,
            "theorem3_pure_force_trivial": [trivial.force_intensity, trivial.moment_pseudo_intensity],
        }),
        6,
    ));
    Ok(part)
}

//! Fuzz-style property tests of the numeric analysis API of `human-gait-data`: records,
//! resampling, derivatives, energies, event detection, stiffness fits, storage elements and
//! the CSV round trip, driven with arbitrary values (NaN, ±∞, ±0, subnormals, ±1e308 /
//! `f64::MAX`, ordinary numbers), degenerate shapes (empty, one sample, constant series) and
//! hostile indices (`usize::MAX`). Nothing may panic, every `Ok` value must be finite, and
//! everything returns (no iteration here depends on a tolerance: the only loop with a data
//! dependent count, the active set of `fit_storage`, drops one element per pass).
//!
//! The mangled-text readers are fuzzed in `tests/schema.rs` and `tests/synthetic_appendix.rs`.
//! Time budget: small series (≤ 12 samples), < 2 s in the test profile.

use human_gait_data::{
    CsvMeta, CycleRecord, Error, EventDetection, FitMethod, FootSignals, GaitEvents, GaitRecord,
    Joint, JointSeries, PhaseWindows, PowerSign, SpringElement, Window, angle_max_pct,
    conceptual_design_fig_1_4, derivative, detect_stride, fit_linear, fit_storage,
    grf_crossing_pct, grf_off, grf_onset, heel_off, heel_strikes, integrate_signed, joint_power,
    phase_energies, read_cycle_csv, storage_ledger, toe_behind_hip_min, window_energy,
    write_cycle_csv,
};
use proptest::prelude::*;

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        // deterministic: fixed seed, no persistence files
        failure_persistence: None,
        rng_algorithm: prop::test_runner::RngAlgorithm::ChaCha,
        rng_seed: prop::test_runner::RngSeed::Fixed(0x6a17_f022),
        ..ProptestConfig::default()
    }
}

/// Any f64, with the troublesome classes over-represented.
fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -10.0..10.0f64,
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => prop_oneof![Just(f64::MAX), Just(f64::MIN), Just(1e308), Just(-1e300), Just(1e154)],
        1 => prop_oneof![Just(f64::MIN_POSITIVE), Just(5e-324), Just(1e-310), Just(-1e-200)],
        1 => prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)],
        1 => any::<f64>(),
    ]
}

/// Any finite f64 (ordinary values over-represented).
fn wild_finite() -> impl Strategy<Value = f64> {
    wild().prop_map(|v| if v.is_finite() { v } else { 0.5 })
}

/// An index: small, at the end of a short series, or hostile.
fn wild_index() -> impl Strategy<Value = usize> {
    prop_oneof![4 => 0usize..14, 1 => Just(usize::MAX), 1 => Just(usize::MAX - 1)]
}

/// A % axis: mostly a valid one (starts at 0, increasing, ≤ 100), sometimes wild.
fn percent_axis(n: usize) -> BoxedStrategy<Vec<f64>> {
    prop_oneof![
        3 => prop::collection::vec(0.01..30.0f64, n.saturating_sub(1)).prop_map(|steps| {
            let mut v = vec![0.0];
            for s in steps {
                let next = (v[v.len() - 1] + s).min(100.0);
                if next > v[v.len() - 1] {
                    v.push(next);
                }
            }
            v
        }),
        1 => prop::collection::vec(wild(), n),
    ]
    .boxed()
}

fn series(n: usize) -> BoxedStrategy<Vec<f64>> {
    prop_oneof![
        6 => prop::collection::vec(-2.0..2.0f64, n),
        1 => prop::collection::vec(wild(), n),
        1 => prop::collection::vec(wild_finite(), n),
        // constant: degenerate fits
        1 => wild_finite().prop_map(move |v| vec![v; n]),
    ]
    .boxed()
}

fn joint(n: usize) -> BoxedStrategy<JointSeries> {
    (
        series(n),
        prop::option::of(series(n)),
        prop::option::of(series(n)),
    )
        .prop_map(
            |(angle_rad, moment_n_m_per_kg, power_w_per_kg)| JointSeries {
                angle_rad,
                moment_n_m_per_kg,
                power_w_per_kg,
            },
        )
        .boxed()
}

/// A cycle record through the checked constructor (every wild value goes through validation).
fn cycle() -> BoxedStrategy<Result<CycleRecord, Error>> {
    (0usize..12)
        .prop_flat_map(|n| {
            (
                wild(),
                prop_oneof![3 => Just(60.0), 1 => wild()],
                percent_axis(n),
                // series one sample longer sometimes: length mismatches
                (joint(n), joint(n), 0usize..8),
                prop::option::of(series(n)),
                (prop::option::of(wild()), prop::option::of(wild())),
            )
                .prop_map(|(t, m, pct, (knee, ankle, which), grf, (to, po))| {
                    // most cases: the series fit the % axis (after duplicates were dropped)
                    let fit = |mut j: JointSeries, k: usize| {
                        if which != 0 {
                            let len = k;
                            j.angle_rad.resize(len, 0.1);
                            if let Some(v) = j.moment_n_m_per_kg.as_mut() {
                                v.resize(len, -0.2);
                            }
                            if let Some(v) = j.power_w_per_kg.as_mut() {
                                v.resize(len, 0.3);
                            }
                        }
                        j
                    };
                    let k = pct.len();
                    let grf = grf.map(|mut g| {
                        if which != 0 {
                            g.resize(k, 1.0);
                        }
                        g
                    });
                    let t = if which > 2 { 1.1 } else { t };
                    CycleRecord::new(t, m, pct, fit(knee, k), fit(ankle, k), grf, to, po)
                })
        })
        .boxed()
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn check_series(j: &JointSeries) -> Result<(), TestCaseError> {
    prop_assert!(finite(&j.angle_rad));
    prop_assert!(j.moment_n_m_per_kg.as_deref().is_none_or(finite));
    prop_assert!(j.power_w_per_kg.as_deref().is_none_or(finite));
    Ok(())
}

fn check_cycle(c: &CycleRecord) -> Result<(), TestCaseError> {
    prop_assert!(c.stride_time_s().is_finite() && c.stride_time_s() > 0.0);
    prop_assert!(c.body_mass_kg().is_finite() && c.body_mass_kg() > 0.0);
    let p = c.percent();
    prop_assert!(p[0] == 0.0 && p[p.len() - 1] == 100.0);
    prop_assert!(p.windows(2).all(|w| w[1] > w[0]));
    check_series(c.knee())?;
    check_series(c.ankle())?;
    prop_assert!(c.vertical_grf_n_per_kg().is_none_or(finite));
    Ok(())
}

fn window() -> impl Strategy<Value = Window> {
    prop_oneof![
        3 => (0.0..100.0f64, 0.0..100.0f64).prop_map(|(a, b)| Window { from_pct: a.min(b), to_pct: a.max(b) }),
        1 => (wild(), wild()).prop_map(|(from_pct, to_pct)| Window { from_pct, to_pct }),
    ]
}

fn windows() -> impl Strategy<Value = PhaseWindows> {
    prop_oneof![
        2 => (0.0..100.0f64, 0.0..100.0f64, 0.0..100.0f64)
            .prop_map(|(a, b, c)| PhaseWindows::report_d5_1(a, b, c)),
        1 => (wild(), wild()).prop_map(|(a, b)| PhaseWindows::strict_events(a, b)),
        1 => (window(), window(), window(), window()).prop_map(|(a1_knee, a2_knee, a3_ankle, g_ankle)| {
            PhaseWindows { a1_knee, a2_knee, a3_ankle, g_ankle }
        }),
    ]
}

proptest! {
    #![proptest_config(config(1024))]

    /// The exact integral of the positive part: ≥ 0 and never NaN for finite, increasing
    /// abscissae with a finite span and finite ordinates, whatever their size.
    #[test]
    fn integrate_signed_is_nonnegative_and_never_nan(
        steps in prop::collection::vec(prop_oneof![3 => 0.01..10.0f64, 1 => Just(5e-324), 1 => Just(1e300)], 0..8),
        x0 in prop_oneof![3 => -10.0..10.0f64, 1 => Just(-1e300)],
        y in prop::collection::vec(wild_finite(), 8),
        a in wild(),
        b in wild(),
        generation in any::<bool>(),
    ) {
        let mut x = vec![x0];
        for s in steps {
            let next = x[x.len() - 1] + s;
            if next > x[x.len() - 1] && next.is_finite() {
                x.push(next);
            }
        }
        let y = &y[..x.len()];
        let sign = if generation { PowerSign::Generation } else { PowerSign::Absorption };
        let v = integrate_signed(&x, y, a, b, sign);
        prop_assert!(!v.is_nan() && v >= 0.0, "∫ = {v} on x = {x:?}, y = {y:?}, [{a}, {b}]");
    }

    /// Records: a typed error or a closed, finite cycle; every analysis of a valid cycle
    /// returns a typed error or finite values.
    #[test]
    fn cycle_analyses_are_typed_errors_or_finite(
        c in cycle(),
        w in window(),
        pw in windows(),
        (from, to) in (wild(), wild()),
        ls in any::<bool>(),
        (lever, ratio) in (prop_oneof![3 => 0.01..0.2f64, 1 => wild()], prop_oneof![3 => 0.2..2.0f64, 1 => wild()]),
    ) {
        let Ok(c) = c else { return Ok(()) };
        check_cycle(&c)?;
        for j in [Joint::Knee, Joint::Ankle] {
            for s in [PowerSign::Generation, PowerSign::Absorption] {
                if let Ok(e) = window_energy(&c, j, w, s) {
                    prop_assert!(e.is_finite() && e >= 0.0);
                }
            }
            if let Ok(p) = angle_max_pct(&c, j, from, to) {
                prop_assert!((0.0..=100.0).contains(&p));
            }
            let m = if ls { FitMethod::LeastSquares } else { FitMethod::Secant };
            if let Ok(f) = fit_linear(&c, j, from, to, m) {
                prop_assert!(f.stiffness_n_m_per_kg_rad.is_finite() && f.intercept_n_m_per_kg.is_finite());
                prop_assert!(f.r_squared.is_finite() && f.samples >= 2);
                prop_assert!(f.spring_energy_j_per_kg.is_finite() && f.joint_energy_j_per_kg.is_finite());
                prop_assert!(f.angle_from_rad.is_finite() && f.angle_to_rad.is_finite());
            }
            if let Ok(f) = fit_linear(&c, j, w.from_pct, w.to_pct, m) {
                prop_assert!(f.stiffness_n_m_per_kg_rad.is_finite() && f.r_squared.is_finite());
            }
        }
        if let Ok(e) = phase_energies(&c, &pw) {
            for v in [e.a1_j_per_kg, e.a2_j_per_kg, e.a3_j_per_kg, e.g_j_per_kg,
                e.knee_stance_absorbed_j_per_kg, e.knee_stance_generated_j_per_kg,
                e.knee_generated_j_per_kg, e.knee_absorbed_j_per_kg,
                e.ankle_generated_j_per_kg, e.ankle_absorbed_j_per_kg] {
                prop_assert!(v.is_finite() && v >= 0.0);
            }
        }
        let to_pct = c.toe_off_pct().unwrap_or(60.0);
        if let Ok(els) = conceptual_design_fig_1_4(&pw, to_pct, lever, ratio) {
            prop_assert_eq!(els.len(), 3);
            if let Ok(f) = fit_storage(&c, &els) {
                prop_assert!(finite(&f.stiffness) && f.stiffness.iter().all(|&k| k >= 0.0));
                prop_assert!(f.moment_rms_n_m_per_kg.is_finite() && f.residual_rms_n_m_per_kg.is_finite());
                if let Ok(l) = storage_ledger(&c, &f, &pw) {
                    for e in &l.elements {
                        prop_assert!(finite(&e.stored_a1_a2_a3_j_per_kg));
                        prop_assert!(e.stored_total_j_per_kg.is_finite() && e.returned_total_j_per_kg.is_finite());
                        prop_assert!(e.left_at_release_j_per_kg.is_finite() && e.returned_in_g_j_per_kg.is_finite());
                    }
                    prop_assert!(finite(&l.muscle_absorption_a1_a2_a3_j_per_kg));
                    prop_assert!(finite(&l.muscle_positive_work_j_per_kg));
                    prop_assert!(l.muscle_generation_g_j_per_kg.is_finite());
                }
            }
        }
        // a single hand-built element with wild fields: validated by fit_storage itself
        let el = SpringElement {
            name: "wild".into(),
            knee_lever: lever,
            ankle_lever: ratio,
            engaged: w,
            tension_only: ls,
        };
        if let Ok(f) = fit_storage(&c, std::slice::from_ref(&el)) {
            prop_assert!(finite(&f.stiffness));
            let _ = storage_ledger(&c, &f, &pw).map(|l| l.muscle_generation_g_j_per_kg.is_finite());
        }
        let empty = matches!(fit_storage(&c, &[]), Err(Error::DegenerateDesign { .. }));
        prop_assert!(empty);
        // a hand-built fit with a wild stiffness is validated by the ledger
        let fitted = human_gait_data::FittedStorage {
            elements: vec![el],
            stiffness: vec![from],
            moment_rms_n_m_per_kg: 0.0,
            residual_rms_n_m_per_kg: 0.0,
        };
        if let Ok(l) = storage_ledger(&c, &fitted, &pw) {
            prop_assert!(l.muscle_generation_g_j_per_kg.is_finite());
            prop_assert!(finite(&l.muscle_positive_work_j_per_kg));
        }
    }

    /// The CSV writer and reader round-trip every valid cycle whose values are plausible
    /// walking data exactly (shortest round-trip formatting of every f64, subnormals included);
    /// the reader rejects the others (values such as 1e308, or too small a span) with a located
    /// `Implausible` / `ImplausibleSpan` error.
    #[test]
    fn csv_round_trip_is_exact(c in cycle()) {
        let Ok(c) = c else { return Ok(()) };
        let text = write_cycle_csv(&c);
        match read_cycle_csv("round trip", &text, &CsvMeta::default()) {
            Ok(back) => prop_assert_eq!(back, c),
            Err(e) => prop_assert!(
                matches!(e, Error::Implausible { row, .. } | Error::ImplausibleSpan { row, .. } if row > 0),
                "{e:?}"
            ),
        }
    }

    /// Time records: a typed error or a finite record; resampling and derivatives are typed
    /// errors or finite.
    #[test]
    fn time_records_resampling_and_derivatives(
        steps in prop::collection::vec(prop_oneof![3 => 0.01..0.2f64, 1 => wild()], 0..10),
        t0 in prop_oneof![3 => Just(0.0), 1 => wild()],
        knee in series(11),
        ankle in series(11),
        (hs, hs2) in (prop_oneof![3 => 0.0..0.5f64, 1 => wild()], prop_oneof![3 => 0.5..2.0f64, 1 => wild()]),
        (to, po) in (prop::option::of(wild()), prop::option::of(wild())),
        grf in series(11),
        n in prop_oneof![3 => 0usize..40, 1 => Just(usize::MAX)],
        mass in prop_oneof![3 => Just(70.0), 1 => wild()],
    ) {
        let mut t = vec![t0];
        for s in steps {
            t.push(t[t.len() - 1] + s);
        }
        let k = t.len();
        if let Ok(d) = derivative(&t, &knee[..k]) {
            prop_assert!(finite(&d) && d.len() == k);
        }
        let p = joint_power(&knee[..k], &ankle[..k]);
        prop_assert_eq!(p.len(), k);
        let ev = GaitEvents { heel_strike_s: hs, next_heel_strike_s: hs2, toe_off_s: to, push_off_s: po };
        let r = GaitRecord::new(mass, t.clone(), JointSeries::angles(knee[..k].to_vec()),
            JointSeries::angles(ankle[..k].to_vec()), ev);
        let Ok(r) = r else { return Ok(()) };
        prop_assert!(r.stride_time_s().is_finite() && r.stride_time_s() > 0.0);
        let r = match r.clone().with_vertical_grf(grf[..k].to_vec()) {
            Ok(g) => g,
            Err(_) => r,
        };
        if let Ok(c) = r.resample_cycle(n) {
            check_cycle(&c)?;
            prop_assert_eq!(c.percent().len(), n);
            if let Some(v) = c.toe_off_pct() { prop_assert!((0.0..=100.0).contains(&v)); }
        }
    }

    /// Event detection on wild marker and force series and hostile indices: no panic, and
    /// detected indices inside the record in the documented order.
    #[test]
    fn event_detection_never_panics(
        n in 0usize..14,
        hip in series(14),
        heel_x in series(14),
        heel_y in series(14),
        toe in series(14),
        grf in series(14),
        (i, j, window) in (wild_index(), wild_index(), wild_index()),
        (th, rise) in (wild(), wild()),
        pct in percent_axis(14),
    ) {
        let time: Vec<f64> = (0..n).map(|k| 0.01 * k as f64).collect();
        let s = FootSignals {
            time_s: &time,
            hip_x_m: &hip[..n],
            heel_x_m: &heel_x[..n],
            heel_y_m: &heel_y[..n],
            toe_x_m: &toe[..n],
            vertical_grf_n_per_kg: &grf[..n],
        };
        for h in heel_strikes(s.hip_x_m, s.heel_x_m, s.heel_y_m) {
            prop_assert!(h < n);
        }
        if let Some(k) = grf_off(s.vertical_grf_n_per_kg, i, j, th) { prop_assert!(k < n && k >= i); }
        if let Some(k) = grf_onset(s.vertical_grf_n_per_kg, i, window, th) { prop_assert!(k < n); }
        if let Some(k) = heel_off(s.heel_y_m, i, j, rise) { prop_assert!(k < j && k > i); }
        if let Some(k) = toe_behind_hip_min(s.hip_x_m, s.toe_x_m, i, j) { prop_assert!(k < n); }
        let cfg = EventDetection { grf_threshold_n_per_kg: th, heel_rise_m: rise };
        if let Ok(d) = detect_stride(&s, &cfg) {
            prop_assert!(d.heel_strike < d.push_off && d.push_off < d.toe_off);
            prop_assert!(d.toe_off < d.next_heel_strike && d.next_heel_strike < n);
            let ev = d.to_events(&time);
            prop_assert!(ev.heel_strike_s.is_finite() && ev.next_heel_strike_s.is_finite());
        }
        if let Ok(cfg) = EventDetection::new(th, rise) {
            prop_assert!(cfg.grf_threshold_n_per_kg > 0.0 && cfg.heel_rise_m.is_finite());
        }
        let k = pct.len();
        if let Some(x) = grf_crossing_pct(&pct, &grf[..k], th, rise)
            && finite(&pct)
        {
            prop_assert!(x.is_finite(), "crossing {x} on {pct:?} / {:?}", &grf[..k]);
        }
    }
}

/// Regression: a least-squares window whose samples all have one angle while the
/// interpolated end points differ returned `K = 0/0 = NaN` inside `Ok` (the spread test used
/// the end points). Now a typed `DegenerateFit`.
#[test]
fn least_squares_on_samples_of_one_angle_is_degenerate() {
    // samples at 0, 40, 50, 60, 100 %: the window [35, 65] holds 40, 50, 60 with θ = 0.3,
    // its end points interpolate towards θ = 0 at 0 % and 100 %
    let pct = vec![0.0, 40.0, 50.0, 60.0, 100.0];
    let th = vec![0.0, 0.3, 0.3, 0.3, 0.0];
    let m = vec![0.0, 1.0, 2.0, 3.0, 0.0];
    let knee = JointSeries {
        angle_rad: th.clone(),
        moment_n_m_per_kg: Some(m),
        power_w_per_kg: None,
    };
    let c = CycleRecord::new(
        1.0,
        70.0,
        pct,
        knee,
        JointSeries::angles(th),
        None,
        None,
        None,
    )
    .unwrap();
    assert!(matches!(
        fit_linear(&c, Joint::Knee, 35.0, 65.0, FitMethod::LeastSquares),
        Err(Error::DegenerateFit { .. })
    ));
    // the secant through the end points is defined
    assert!(fit_linear(&c, Joint::Knee, 35.0, 62.0, FitMethod::Secant).is_ok());
}

/// Regression: `integrate_signed` returned NaN (∞/∞) for a segment crossing zero between
/// ±f64::MAX; now the exact finite area (the zero crossing is at the midpoint).
#[test]
fn integrate_signed_crossing_between_max_values_is_finite() {
    let x = [0.0, 1e-300];
    let y = [f64::MAX, f64::MIN];
    let v = integrate_signed(&x, &y, 0.0, 1.0, PowerSign::Generation);
    // ½ · h/2 · MAX = 1e-300/4 · 1.797e308
    let expected = 0.25 * 1e-300 * f64::MAX;
    assert!(
        (v - expected).abs() <= 1e-12 * expected,
        "{v} vs {expected}"
    );
}

/// Regression: `grf_onset` with `window = usize::MAX` and `heel_off` with
/// `heel_strike = usize::MAX` overflowed their index arithmetic (a panic in debug builds).
#[test]
fn hostile_event_indices_do_not_overflow() {
    let g = [0.0, 0.0, 1.0, 1.0];
    assert_eq!(grf_onset(&g, 0, usize::MAX, 0.5), Some(2));
    assert_eq!(heel_off(&g, usize::MAX, 3, 0.01), None);
}

/// Regression: a time axis from −1e308 s to 1e308 s is increasing and finite, but its stride
/// time overflowed to +∞ inside `Ok` (percentages became NaN).
#[test]
fn overflowing_stride_time_is_a_typed_error() {
    let t = vec![-1e308, 0.0, 1e308];
    let ev = GaitEvents {
        heel_strike_s: -1e308,
        next_heel_strike_s: 1e308,
        toe_off_s: None,
        push_off_s: None,
    };
    let r = GaitRecord::new(
        70.0,
        t,
        JointSeries::angles(vec![0.0; 3]),
        JointSeries::angles(vec![0.0; 3]),
        ev,
    );
    assert!(matches!(r, Err(Error::NonFinite { .. })), "{r:?}");
}

/// Regression: `resample_cycle(usize::MAX)` tried to allocate `usize::MAX` points (capacity
/// overflow: a panic); now a typed `OutOfRange`.
#[test]
fn huge_resample_count_is_a_typed_error() {
    let t: Vec<f64> = (0..11).map(|i| 0.1 * f64::from(i)).collect();
    let ev = GaitEvents {
        heel_strike_s: 0.0,
        next_heel_strike_s: 1.0,
        toe_off_s: None,
        push_off_s: None,
    };
    let r = GaitRecord::new(
        70.0,
        t,
        JointSeries::angles(vec![0.0; 11]),
        JointSeries::angles(vec![0.0; 11]),
        ev,
    )
    .unwrap();
    assert!(matches!(
        r.resample_cycle(usize::MAX),
        Err(Error::OutOfRange { .. })
    ));
}

/// Zero-length and reversed windows are documented outcomes, not errors or NaN: no energy,
/// too few samples for a fit, the sample at the instant for the angle maximum.
#[test]
fn zero_length_windows() {
    let pct: Vec<f64> = (0..=10).map(|i| 10.0 * f64::from(i)).collect();
    let th: Vec<f64> = pct.iter().map(|p| (p * 0.05).sin()).collect();
    let p: Vec<f64> = pct.iter().map(|x| (x * 0.1).cos()).collect();
    let knee = JointSeries {
        angle_rad: th.clone(),
        moment_n_m_per_kg: Some(th.clone()),
        power_w_per_kg: Some(p),
    };
    let c = CycleRecord::new(1.0, 70.0, pct, knee.clone(), knee, None, None, None).unwrap();
    for (from_pct, to_pct) in [(30.0, 30.0), (35.0, 35.0), (60.0, 20.0)] {
        let w = Window { from_pct, to_pct };
        for s in [PowerSign::Generation, PowerSign::Absorption] {
            assert_eq!(window_energy(&c, Joint::Knee, w, s).unwrap(), 0.0);
        }
        assert!(fit_linear(&c, Joint::Knee, from_pct, to_pct, FitMethod::Secant).is_err());
    }
    assert_eq!(angle_max_pct(&c, Joint::Knee, 30.0, 30.0).unwrap(), 30.0);
    assert!(matches!(
        angle_max_pct(&c, Joint::Knee, 35.0, 35.0),
        Err(Error::TooFewSamples { .. })
    ));
}

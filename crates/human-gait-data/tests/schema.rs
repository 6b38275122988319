//! The crate's own CSV schema: exact round trip, metadata fallbacks, located errors, and a
//! property test that mangled text gives an error or a valid record, never a panic.

use human_gait_data::{CsvMeta, Error, read_cycle_csv, read_time_csv, write_cycle_csv};
use proptest::prelude::*;

const GOOD: &str = "# body_mass_kg = 70\n# stride_time_s = 1.0\n# toe_off_pct = 62\n\
pct_cycle,knee_flexion_deg,ankle_dorsiflexion_deg,knee_moment_n_m_per_kg,ankle_moment_n_m_per_kg,knee_power_w_per_kg,ankle_power_w_per_kg,grf_y_BW\n\
0,5,0,0.1,-0.1,0.2,0.0,0.5\n\
25,15,5,0.4,0.8,-0.3,-0.2,1.1\n\
50,8,10,-0.1,1.5,0.0,0.5,0.9\n\
75,60,-15,-0.2,0.0,-0.8,0.0,0\n";

#[test]
fn round_trip_is_exact() {
    let c = read_cycle_csv("good", GOOD, &CsvMeta::default()).unwrap();
    assert_eq!(c.percent().len(), 5, "the cycle is closed at 100 %");
    assert_eq!(c.toe_off_pct(), Some(62.0));
    let again = read_cycle_csv("again", &write_cycle_csv(&c), &CsvMeta::default()).unwrap();
    assert_eq!(again, c);
}

#[test]
fn metadata_from_the_caller_fills_gaps_and_the_file_wins() {
    let text = GOOD.replace("# body_mass_kg = 70\n", "");
    assert!(matches!(
        read_cycle_csv("m", &text, &CsvMeta::default()),
        Err(Error::MissingMetadata {
            key: "body_mass_kg",
            ..
        })
    ));
    let d = CsvMeta {
        body_mass_kg: Some(55.0),
        stride_time_s: Some(9.0),
        ..CsvMeta::default()
    };
    let c = read_cycle_csv("m", &text, &d).unwrap();
    assert_eq!((c.body_mass_kg(), c.stride_time_s()), (55.0, 1.0));
}

#[test]
fn errors_name_row_and_column() {
    // header on line 4, first data row on line 5
    let bad = GOOD.replace("25,15,5,", "25,abc,5,");
    match read_cycle_csv("b", &bad, &CsvMeta::default()) {
        Err(Error::NonNumeric { row, column, .. }) => assert_eq!((row, column), (6, 2)),
        other => panic!("unexpected {other:?}"),
    }
    let bad = GOOD.replace("50,8,10,", "20,8,10,");
    match read_cycle_csv("b", &bad, &CsvMeta::default()) {
        Err(Error::NonMonotonicTime { row, column, .. }) => assert_eq!((row, column), (7, 1)),
        other => panic!("unexpected {other:?}"),
    }
    let bad = GOOD.replace("ankle_dorsiflexion_deg", "ankle_deg");
    assert!(matches!(
        read_cycle_csv("b", &bad, &CsvMeta::default()),
        Err(Error::MissingColumn { .. })
    ));
    let bad = GOOD.replace("25,15,5,0.4,", "25,15,,0.4,");
    match read_cycle_csv("b", &bad, &CsvMeta::default()) {
        Err(Error::MissingValue { row, column, .. }) => assert_eq!((row, column), (6, 3)),
        other => panic!("unexpected {other:?}"),
    }
    let bad = GOOD.replace("= 70", "= heavy");
    assert!(matches!(
        read_cycle_csv("b", &bad, &CsvMeta::default()),
        Err(Error::InvalidMetadata { row: 1, .. })
    ));
}

#[test]
fn time_files_need_both_heel_strikes() {
    // 31 frames at 20 Hz over 1.5 s; knee and ankle span 0.8 and 0.4 rad (plausible walking)
    let rows: String = (0..=30)
        .map(|i| {
            let phase = f64::from(i) / 30.0 * std::f64::consts::TAU;
            format!(
                "{},{},{}\n",
                f64::from(i) / 20.0,
                0.4 - 0.4 * phase.cos(),
                0.2 * phase.sin()
            )
        })
        .collect();
    let text = format!(
        "# body_mass_kg = 70\n# heel_strike_s = 0.1\n\
time_s,knee_flexion_rad,ankle_dorsiflexion_rad\n{rows}"
    );
    let text = text.as_str();
    assert!(matches!(
        read_time_csv("t", text, &CsvMeta::default()),
        Err(Error::MissingMetadata {
            key: "next_heel_strike_s",
            ..
        })
    ));
    let ok = text.replace(
        "# heel_strike_s = 0.1\n",
        "# heel_strike_s = 0.1\n# next_heel_strike_s = 1.2\n",
    );
    let r = read_time_csv("t", &ok, &CsvMeta::default()).unwrap();
    approx::assert_abs_diff_eq!(r.stride_time_s(), 1.1, epsilon = 1e-12);
    let late = ok.replace("= 1.2", "= 2.5");
    assert!(matches!(
        read_time_csv("t", &late, &CsvMeta::default()),
        Err(Error::EventOutOfOrder { .. })
    ));
}

/// The per-time reader checks the sampling interval and the walking ranges, naming the line.
#[test]
fn time_files_are_checked_for_meaning() {
    let head = "# body_mass_kg = 70\n# heel_strike_s = 0.0\n# next_heel_strike_s = 1.0\n\
time_s,knee_flexion_deg,ankle_dorsiflexion_deg\n";
    let rows = |dt: f64, knee_scale: f64| -> String {
        (0..=20)
            .map(|i| {
                let phase = f64::from(i) / 20.0 * std::f64::consts::TAU;
                format!(
                    "{},{},{}\n",
                    f64::from(i) * dt,
                    knee_scale * (1.0 - phase.cos()),
                    8.0 * phase.sin()
                )
            })
            .collect()
    };
    let good = format!("{head}{}", rows(0.05, 30.0));
    assert!(read_time_csv("t", &good, &CsvMeta::default()).is_ok());
    // 0.5 s between frames: not a motion-capture sampling interval (line 6: the second frame)
    let sparse = format!("{head}{}", rows(0.5, 30.0));
    assert!(matches!(
        read_time_csv("t", &sparse, &CsvMeta::default()),
        Err(Error::ImplausibleFrameSpacing {
            row: 6,
            column: 1,
            ..
        })
    ));
    // knee angles in radians under a `_deg` header span 0.6° instead of 34°
    let radians = format!("{head}{}", rows(0.05, 0.3));
    assert!(matches!(
        read_time_csv("t", &radians, &CsvMeta::default()),
        Err(Error::ImplausibleSpan { column: 2, .. })
    ));
    // a knee flexion of 200°
    let wild = format!("{head}{}", rows(0.05, 100.0));
    assert!(matches!(
        read_time_csv("t", &wild, &CsvMeta::default()),
        Err(Error::Implausible { column: 2, .. })
    ));
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        failure_persistence: None,
        rng_algorithm: prop::test_runner::RngAlgorithm::ChaCha,
        rng_seed: prop::test_runner::RngSeed::Fixed(0x6a17_da7a),
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    /// Replace, delete or insert characters anywhere: the reader returns a record or a typed
    /// error, and a record it returns is valid (finite, increasing % axis).
    #[test]
    fn mangled_text_never_panics(edits in prop::collection::vec((0usize..400, prop::sample::select(vec!['x', ',', '"', '\n', '#', '-', '9', '.', ' ', '=', 'e', '\r']), 0u8..3), 1..6)) {
        let mut chars: Vec<char> = GOOD.chars().collect();
        for (pos, c, op) in edits {
            let i = pos % (chars.len() + 1);
            match op {
                0 if i < chars.len() => chars[i] = c,
                1 if i < chars.len() => { chars.remove(i); }
                _ => chars.insert(i, c),
            }
        }
        let text: String = chars.into_iter().collect();
        if let Ok(c) = read_cycle_csv("mangled", &text, &CsvMeta::default()) {
            prop_assert!(c.percent().windows(2).all(|w| w[1] > w[0]));
            prop_assert!(c.knee().angle_rad.iter().all(|x| x.is_finite()));
        }
    }
}

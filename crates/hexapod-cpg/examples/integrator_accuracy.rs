//! Accuracy and cost of the integrators on the open-loop tripod: for each leg concept a
//! tight-tolerance DOPRI5 reference run and runs with other integrators, printing the forward
//! velocity and the positive actuator work per stance of the measurement window (relative
//! to the reference), the ledger residual relative to the throughput, the numerical
//! dissipation and the wall time per simulated second (one thread).
//!
//! ```text
//! cargo run --release -p hexapod-cpg --example integrator_accuracy -- [seconds] [settle] [steps ms, comma-separated] [ν Hz] [R rad]
//! ```

use std::time::Instant;

use hexapod_cpg::{Hexapod, HexapodParams, HipMap, Integrator, LegConcept, RunOptions, RunResult};

fn timed(hex: &Hexapod, opts: &RunOptions) -> Result<(RunResult, f64), hexapod_cpg::Error> {
    // best of three: the wall time of a loaded machine only ever adds
    let mut best = f64::INFINITY;
    let mut result = None;
    for _ in 0..3 {
        let t0 = Instant::now();
        let r = hex.run(opts)?;
        best = best.min(t0.elapsed().as_secs_f64());
        result = Some(r);
    }
    Ok((result.expect("three runs"), best))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let duration: f64 = args.get(1).map_or(Ok(3.0), |s| s.parse())?;
    let settle: f64 = args.get(2).map_or(Ok(1.5), |s| s.parse())?;
    let steps: Vec<f64> = args
        .get(3)
        .map_or("1,0.5,0.25", String::as_str)
        .split(',')
        .map(|s| s.parse::<f64>().map(|ms| ms * 1e-3))
        .collect::<Result<_, _>>()?;
    let freq: f64 = args.get(4).map_or(Ok(5.0), |s| s.parse())?;
    let amp: f64 = args.get(5).map_or(Ok(0.35), |s| s.parse())?;
    let base = RunOptions {
        duration,
        settle,
        ..RunOptions::default()
    };
    println!(
        "concept | integrator | v (m/s) | dv rel | W+/stance (J) | dW rel | residual/throughput | D_num/throughput | wall s per sim s | RTF | steps"
    );
    for concept in LegConcept::ALL {
        let hex = Hexapod::tripod(
            HexapodParams::new(concept),
            freq,
            amp,
            HipMap::hexapod_default(),
        )?;
        let reference = RunOptions {
            rtol: 1e-9,
            atol: 1e-11,
            max_steps: 10_000_000,
            max_steps_per_second: 1e7,
            ..base
        };
        let (r_ref, _) = (hex.run(&reference)?, 0.0);
        let Some(m_ref) = r_ref.metrics else {
            println!("{} | reference fell: {:?}", concept.number(), r_ref.outcome);
            continue;
        };
        let mut runs: Vec<(String, RunOptions)> = vec![("dopri5 rtol 1e-5".into(), base)];
        for &h in &steps {
            runs.push((
                format!("ROS2 h = {} ms", h * 1e3),
                RunOptions {
                    integrator: Integrator::LinearlyImplicit { step: h },
                    ..base
                },
            ));
        }
        println!(
            "{} | dopri5 rtol 1e-9 (reference) | {:.5} | - | {:.5} | - | - | - | - | - | {}",
            concept.number(),
            m_ref.forward_velocity,
            m_ref.energy_per_stance,
            r_ref.stats.steps
        );
        for (name, opts) in runs {
            let (r, wall) = timed(&hex, &opts)?;
            let Some(m) = r.metrics else {
                println!("{} | {name} | fell: {:?}", concept.number(), r.outcome);
                continue;
            };
            let (a, b) = (&r.ledger_initial, &r.ledger_end);
            let thr = b.throughput(a);
            println!(
                "{} | {name} | {:.5} | {:+.2e} | {:.5} | {:+.2e} | {:.1e} | {:.2e} | {:.4} | {:.1} | {}",
                concept.number(),
                m.forward_velocity,
                m.forward_velocity / m_ref.forward_velocity - 1.0,
                m.energy_per_stance,
                m.energy_per_stance / m_ref.energy_per_stance - 1.0,
                b.residual(a).abs() / thr,
                (b.numerical_dissipation - a.numerical_dissipation) / thr,
                wall / duration,
                duration / wall,
                r.stats.steps
            );
        }
    }
    Ok(())
}

//! Run one leg concept for a few seconds with an open-loop tripod CPG and write the body
//! trajectory (`trajectory.csv`) and the energy ledger (`ledger.csv`) into a directory.
//!
//! ```text
//! cargo run --release -p hexapod-cpg --example run_concept -- [concept 1|2|3] [k_leg N/m] [ν Hz] [seconds] [out dir]
//! ```
//!
//! Files are written atomically (a temporary file in the same directory, then a rename).

use std::io::Write;
use std::path::{Path, PathBuf};

use hexapod_cpg::{Hexapod, HexapodParams, HipMap, LegConcept, RunOptions};

fn write_atomic(path: &Path, contents: &str) -> std::io::Result<()> {
    let tmp = path.with_extension("csv.tmp");
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(contents.as_bytes())?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let concept = match args.get(1).map(String::as_str) {
        Some("2") => LegConcept::Insect,
        Some("3") => LegConcept::Knee,
        _ => LegConcept::Slip,
    };
    let k_leg: f64 = args.get(2).map_or(Ok(3000.0), |s| s.parse())?;
    let freq: f64 = args.get(3).map_or(Ok(5.0), |s| s.parse())?;
    let duration: f64 = args.get(4).map_or(Ok(3.0), |s| s.parse())?;
    let out: PathBuf = args
        .get(5)
        .map_or_else(|| std::env::temp_dir().join("hexapod_run"), PathBuf::from);

    let mut params = HexapodParams::new(concept);
    params.leg_stiffness = k_leg;
    let hex = Hexapod::tripod(
        params,
        freq,
        Hexapod::NOMINAL_AMPLITUDE_RAD,
        HipMap::hexapod_default(),
    )?;
    let opts = RunOptions {
        duration,
        settle: duration / 2.0,
        ..RunOptions::default()
    };
    let start = std::time::Instant::now();
    let run = hex.run(&opts)?;
    let wall = start.elapsed().as_secs_f64();

    std::fs::create_dir_all(&out)?;
    let mut traj =
        String::from("t_s,x_m,y_m,z_m,vx_m_s,pitch_up_rad,roll_rad,feet_in_contact,cop_y_body_m\n");
    for s in &run.samples {
        let n = s.foot_force.iter().filter(|f| f.z > 0.0).count();
        let cop = s.cop_body.map_or(f64::NAN, |p| p.y);
        traj.push_str(&format!(
            "{},{},{},{},{},{},{},{},{}\n",
            s.t, s.position.x, s.position.y, s.position.z, s.velocity.x, s.pitch_up, s.roll, n, cop
        ));
    }
    write_atomic(&out.join("trajectory.csv"), &traj)?;
    let l = &run.ledger_end;
    let mut ledger = String::from("quantity,energy_J\n");
    for (name, value) in l.entries() {
        ledger.push_str(&format!("{name},{value}\n"));
    }
    ledger.push_str(&format!("residual,{}\n", l.residual(&run.ledger_initial)));
    write_atomic(&out.join("ledger.csv"), &ledger)?;
    println!(
        "concept {}: {:?}, {:.2} s simulated in {:.2} s (real-time factor {:.2}), wrote {}",
        concept.number(),
        run.outcome,
        l.t,
        wall,
        l.t / wall,
        out.display()
    );
    if let Some(m) = run.metrics {
        println!(
            "v = {:.3} m/s, ε = {:.2}, W⁺/stance = {:.3} J, smooth = {}",
            m.forward_velocity, m.specific_resistance, m.energy_per_stance, m.smooth
        );
    }
    Ok(())
}

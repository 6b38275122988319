//! The run's outputs: `claims.json`, `REPORT.md`, `index.html` and the per-chapter
//! folders of figures (SVG) and data (CSV).
//!
//! Everything here is a pure function of the experiments' results, so that the
//! same run gives byte-identical files (no time stamps, no timings, no paths).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::{ChapterPart, Claim, Verdict, fmt_claim_value};

/// The version of the `claims.json` schema.
pub const SCHEMA: u32 = 1;

/// One experiment's output, as collected by the runner.
#[derive(Debug, Clone)]
pub struct ExperimentOutput {
    /// Experiment id (`ch4.fig_4_2_power_continuity`).
    pub id: String,
    /// Chapter of the report.
    pub chapter: u32,
    /// Title, one line.
    pub title: String,
    /// What it produced.
    pub part: ChapterPart,
    /// Wall time of the experiment (s). Printed by `cargo xtask reproduce` to stderr, never
    /// written to an output file (the outputs must be bitwise reproducible).
    pub wall_seconds: f64,
}

/// Counts of verdicts.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Counts {
    /// Reproduced within tolerance.
    pub reproduced: usize,
    /// Differs (including errata).
    pub differs: usize,
    /// Qualitative statements supported.
    pub qualitative: usize,
    /// Not evaluated.
    pub skipped: usize,
}

impl Counts {
    /// Count the verdicts of `claims`.
    pub fn of<'a>(claims: impl IntoIterator<Item = &'a Claim>) -> Self {
        let mut c = Self::default();
        for claim in claims {
            match claim.verdict {
                Verdict::Reproduced => c.reproduced += 1,
                Verdict::Differs => c.differs += 1,
                Verdict::Qualitative => c.qualitative += 1,
                Verdict::Skipped => c.skipped += 1,
            }
        }
        c
    }

    /// Total number of claims.
    pub fn total(&self) -> usize {
        self.reproduced + self.differs + self.qualitative + self.skipped
    }
}

/// Chapter titles of the report (D5.1).
pub fn chapter_title(chapter: u32) -> &'static str {
    match chapter {
        1 => "Human gait: joint power, energy and stiffness",
        2 => "Limit cycles, passive walkers and CPG hexapods",
        3 => "Port-based modelling of variable stiffness actuators",
        4 => "Power flow in VSA designs: the measure μ",
        5 => "Energy-efficient control of VSAs",
        6 => "Screws, wrenches and the ZMP",
        _ => "Other",
    }
}

fn by_chapter(outputs: &[ExperimentOutput]) -> BTreeMap<u32, Vec<&ExperimentOutput>> {
    let mut m: BTreeMap<u32, Vec<&ExperimentOutput>> = BTreeMap::new();
    for o in outputs {
        m.entry(o.chapter).or_default().push(o);
    }
    m
}

/// `claims.json`: `{"schema": 1, "quick": bool, "claims": [...]}`.
pub fn claims_json(quick: bool, outputs: &[ExperimentOutput]) -> String {
    #[derive(Serialize)]
    struct Doc<'a> {
        schema: u32,
        quick: bool,
        claims: Vec<&'a Claim>,
    }
    let doc = Doc {
        schema: SCHEMA,
        quick,
        claims: outputs.iter().flat_map(|o| o.part.claims.iter()).collect(),
    };
    let mut s = serde_json::to_string_pretty(&doc).unwrap_or_else(|_| "{}".to_string());
    s.push('\n');
    s
}

fn md_cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

fn tol_str(c: &Claim) -> String {
    match c.tolerance {
        Some(super::Tolerance::Abs(a)) => format!("±{}", fmt_claim_value(a)),
        Some(super::Tolerance::Rel(r)) => format!("±{}%", fmt_claim_value(100.0 * r)),
        None if c.paper.is_some() && !c.is_erratum() => "≤ paper (bound)".to_string(),
        None => String::new(),
    }
}

fn opt_val(v: Option<f64>) -> String {
    v.map(fmt_claim_value).unwrap_or_else(|| "—".to_string())
}

/// Our value as written to `REPORT.md` (the file `--check` compares): round-off-level
/// values (below [`super::ROUND_OFF_FLOOR`]) depend on the SIMD path the linear-algebra
/// kernels pick at run time, so they are written as a bound `< 1e-N` with N a multiple
/// of 3 (the exact value is in `claims.json` and `index.html`).
fn md_ours(v: Option<f64>) -> String {
    match v {
        Some(x) if x != 0.0 && x.abs() < super::ROUND_OFF_FLOOR => {
            let mut n = 9;
            while n < 300 && 10f64.powi(-(n + 3)) > x.abs() {
                n += 3;
            }
            format!("< 1e-{n}")
        }
        other => opt_val(other),
    }
}

/// Relative path of a figure or table file in the output directory.
pub fn artefact_path(chapter: u32, stem: &str, ext: &str) -> PathBuf {
    Path::new(&format!("ch{chapter}")).join(format!("{stem}.{ext}"))
}

/// `REPORT.md`: per chapter a claims table (paper | ours | verdict | note), the
/// figures (linked), and the errata collected at the end.
pub fn report_md(quick: bool, outputs: &[ExperimentOutput]) -> String {
    let mut s = String::new();
    let all = Counts::of(outputs.iter().flat_map(|o| o.part.claims.iter()));
    let _ = writeln!(s, "# Reproduction of D5.1 — results\n");
    let _ = writeln!(
        s,
        "Generated by `cargo xtask reproduce{}`. Do not edit: `cargo xtask reproduce --update-docs` \
         rewrites this file and `--check` fails when it is stale.\n",
        if quick { " --quick" } else { "" }
    );
    let _ = writeln!(
        s,
        "Mode: **{}**. Verdicts: a numeric claim is *reproduced* when our value lies within the \
         tolerance chosen from the report's printed precision; *differs* otherwise (errata are \
         claims whose verdict is *differs* by construction); *qualitative* for statements \
         without a number that our results support; *skipped* when not evaluated (the note says \
         why).\n",
        if quick {
            "quick (reduced grids)"
        } else {
            "full"
        }
    );
    let _ = writeln!(s, "## Summary\n");
    let _ = writeln!(
        s,
        "| chapter | claims | reproduced | differs | qualitative | skipped |\n|---|---|---|---|---|---|"
    );
    for (ch, outs) in by_chapter(outputs) {
        let c = Counts::of(outs.iter().flat_map(|o| o.part.claims.iter()));
        let _ = writeln!(
            s,
            "| {ch}. {} | {} | {} | {} | {} | {} |",
            chapter_title(ch),
            c.total(),
            c.reproduced,
            c.differs,
            c.qualitative,
            c.skipped
        );
    }
    let _ = writeln!(
        s,
        "| **all** | **{}** | **{}** | **{}** | **{}** | **{}** |\n",
        all.total(),
        all.reproduced,
        all.differs,
        all.qualitative,
        all.skipped
    );
    for (ch, outs) in by_chapter(outputs) {
        let _ = writeln!(s, "## Chapter {ch}: {}\n", chapter_title(ch));
        for o in outs {
            let _ = writeln!(s, "### {} (`{}`)\n", o.title, o.id);
            let claims: Vec<&Claim> = o.part.claims.iter().filter(|c| !c.is_erratum()).collect();
            if !claims.is_empty() {
                let _ = writeln!(
                    s,
                    "| claim | paper | ours | unit | tolerance | verdict | note |\n|---|---|---|---|---|---|---|"
                );
                for c in claims {
                    let _ = writeln!(
                        s,
                        "| `{}`<br>{} | {} | {} | {} | {} | **{}** | {} |",
                        c.id,
                        md_cell(&c.what),
                        opt_val(c.paper),
                        md_ours(c.ours),
                        md_cell(&c.unit),
                        tol_str(c),
                        c.verdict.as_str(),
                        md_cell(&c.note)
                    );
                }
                s.push('\n');
            }
            for f in &o.part.figures {
                let p = artefact_path(ch, &f.stem, "svg");
                let fig = f
                    .report_figure
                    .as_deref()
                    .map(|n| format!("Figure {n}"))
                    .unwrap_or_else(|| "New figure".to_string());
                let _ = writeln!(
                    s,
                    "- **{fig}** — [{}]({}): {}",
                    f.stem,
                    p.display(),
                    md_cell(&f.caption)
                );
            }
            for t in &o.part.tables {
                let p = artefact_path(ch, &t.stem, "csv");
                let _ = writeln!(
                    s,
                    "- data: [{}]({}) ({} rows)",
                    t.stem,
                    p.display(),
                    t.rows.len()
                );
            }
            for f in &o.part.files {
                let _ = writeln!(
                    s,
                    "- document: [{}](ch{ch}/{}): {}",
                    f.name,
                    f.name,
                    md_cell(&f.description)
                );
            }
            if !o.part.figures.is_empty() || !o.part.tables.is_empty() || !o.part.files.is_empty() {
                s.push('\n');
            }
        }
    }
    let errata: Vec<&Claim> = outputs
        .iter()
        .flat_map(|o| o.part.claims.iter())
        .filter(|c| c.is_erratum())
        .collect();
    let _ = writeln!(s, "## Errata\n");
    if errata.is_empty() {
        let _ = writeln!(s, "None found by the experiments of this run.\n");
    } else {
        let _ = writeln!(
            s,
            "Derivations are in `docs/errata.md`.\n\n| erratum | printed / derived | paper | ours | note |\n|---|---|---|---|---|"
        );
        for c in errata {
            let _ = writeln!(
                s,
                "| `{}` | {} | {} | {} | {} |",
                c.id,
                md_cell(&c.what),
                opt_val(c.paper),
                md_ours(c.ours),
                md_cell(&c.note)
            );
        }
        s.push('\n');
    }
    s
}

fn html_esc(s: &str) -> String {
    super::plot::esc(s)
}

/// `index.html`: a self-contained page (inline SVG and CSS, no scripts, no network):
/// summary counts, per chapter the claims and every figure, and the errata.
pub fn index_html(quick: bool, outputs: &[ExperimentOutput]) -> String {
    let mut s = String::new();
    let all = Counts::of(outputs.iter().flat_map(|o| o.part.claims.iter()));
    s.push_str(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>via-locomotion: reproduction of D5.1</title>\n<style>\n\
         body{font-family:system-ui,sans-serif;margin:2em auto;max-width:1200px;color:#222;line-height:1.4}\n\
         table{border-collapse:collapse;margin:0.5em 0 1.5em 0;font-size:0.9em}\n\
         th,td{border:1px solid #ccc;padding:3px 6px;vertical-align:top}\n\
         th{background:#f2f2f2}\n\
         .reproduced{background:#e3f6e3}.differs{background:#fbe3e3}.qualitative{background:#e6eefb}.skipped{background:#eee}\n\
         figure{display:inline-block;margin:0.5em;max-width:100%}\n\
         figure svg{max-width:100%;height:auto;border:1px solid #ddd}\n\
         figcaption{font-size:0.85em;max-width:760px}\n\
         code{font-size:0.85em}\n</style>\n</head>\n<body>\n",
    );
    let _ = writeln!(
        s,
        "<h1>Reproduction of D5.1 (legged locomotion with variable impedance actuators)</h1>\n\
         <p>Mode: <b id=\"mode\">{}</b>. Generated by <code>cargo xtask reproduce</code>. \
         Claims: <span id=\"count-total\">{}</span>.</p>",
        if quick { "quick" } else { "full" },
        all.total()
    );
    s.push_str("<h2>Summary</h2>\n<table id=\"summary\">\n<tr><th>chapter</th><th>claims</th><th>reproduced</th><th>differs</th><th>qualitative</th><th>skipped</th></tr>\n");
    for (ch, outs) in by_chapter(outputs) {
        let c = Counts::of(outs.iter().flat_map(|o| o.part.claims.iter()));
        let _ = writeln!(
            s,
            "<tr><td><a href=\"#ch{ch}\">{ch}. {}</a></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            html_esc(chapter_title(ch)),
            c.total(),
            c.reproduced,
            c.differs,
            c.qualitative,
            c.skipped
        );
    }
    let _ = writeln!(
        s,
        "<tr><th>all</th><th id=\"count-all\">{}</th><th id=\"count-reproduced\">{}</th><th id=\"count-differs\">{}</th><th id=\"count-qualitative\">{}</th><th id=\"count-skipped\">{}</th></tr>\n</table>",
        all.total(),
        all.reproduced,
        all.differs,
        all.qualitative,
        all.skipped
    );
    for (ch, outs) in by_chapter(outputs) {
        let _ = writeln!(
            s,
            "<h2 id=\"ch{ch}\">Chapter {ch}: {}</h2>",
            html_esc(chapter_title(ch))
        );
        for o in outs {
            let _ = writeln!(
                s,
                "<h3>{} <code>{}</code></h3>",
                html_esc(&o.title),
                html_esc(&o.id)
            );
            let claims: Vec<&Claim> = o.part.claims.iter().filter(|c| !c.is_erratum()).collect();
            if !claims.is_empty() {
                s.push_str("<table class=\"claims\">\n<tr><th>claim</th><th>paper</th><th>ours</th><th>unit</th><th>tolerance</th><th>verdict</th><th>note</th></tr>\n");
                for c in claims {
                    let _ = writeln!(
                        s,
                        "<tr class=\"claim {v}\" data-id=\"{id}\"><td><code>{id}</code><br>{what}</td><td>{p}</td><td>{o}</td><td>{u}</td><td>{t}</td><td>{v}</td><td>{n}</td></tr>",
                        v = c.verdict.as_str(),
                        id = html_esc(&c.id),
                        what = html_esc(&c.what),
                        p = opt_val(c.paper),
                        o = opt_val(c.ours),
                        u = html_esc(&c.unit),
                        t = html_esc(&tol_str(c)),
                        n = html_esc(&c.note)
                    );
                }
                s.push_str("</table>\n");
            }
            for f in &o.part.figures {
                let fig = f
                    .report_figure
                    .as_deref()
                    .map(|n| format!("Figure {n}"))
                    .unwrap_or_else(|| "New figure".to_string());
                let _ = writeln!(
                    s,
                    "<figure id=\"fig-{stem}\" class=\"figure\">\n{svg}\n<figcaption><b>{fig}</b> (<code>{stem}</code>): {cap}</figcaption>\n</figure>",
                    stem = html_esc(&f.stem),
                    svg = strip_xml_prolog(&f.svg),
                    cap = html_esc(&f.caption)
                );
            }
        }
    }
    let errata: Vec<&Claim> = outputs
        .iter()
        .flat_map(|o| o.part.claims.iter())
        .filter(|c| c.is_erratum())
        .collect();
    s.push_str("<h2 id=\"errata\">Errata</h2>\n");
    if errata.is_empty() {
        s.push_str("<p>None found by the experiments of this run.</p>\n");
    } else {
        s.push_str("<table class=\"errata\">\n<tr><th>erratum</th><th>printed / derived</th><th>paper</th><th>ours</th><th>note</th></tr>\n");
        for c in errata {
            let _ = writeln!(
                s,
                "<tr class=\"claim differs\" data-id=\"{id}\"><td><code>{id}</code></td><td>{w}</td><td>{p}</td><td>{o}</td><td>{n}</td></tr>",
                id = html_esc(&c.id),
                w = html_esc(&c.what),
                p = opt_val(c.paper),
                o = opt_val(c.ours),
                n = html_esc(&c.note)
            );
        }
        s.push_str("</table>\n");
    }
    s.push_str("</body>\n</html>\n");
    s
}

fn strip_xml_prolog(svg: &str) -> &str {
    let t = svg.trim_start();
    if t.starts_with("<?xml") {
        t.find("?>").map(|i| t[i + 2..].trim_start()).unwrap_or(t)
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::harness::{Figure, Tolerance};

    fn sample() -> Vec<ExperimentOutput> {
        let mut part = ChapterPart::new();
        part.claims.push(Claim::compare(
            "ch9.x",
            9,
            "a | b",
            1.0,
            1.001,
            "m",
            Tolerance::Rel(0.01),
            "fine",
        ));
        part.claims
            .push(Claim::erratum(9, "sign", "+a", "−a", "sign"));
        part.figures.push(Figure::new(
            "fig_x",
            Some("9.1"),
            "cap <x>",
            "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"></svg>".into(),
        ));
        vec![ExperimentOutput {
            wall_seconds: 0.0,
            id: "ch9.x".into(),
            chapter: 9,
            title: "t".into(),
            part,
        }]
    }

    #[test]
    fn round_off_values_are_bounded_in_the_markdown() {
        assert_eq!(md_ours(Some(1.28e-15)), "< 1e-12");
        assert_eq!(md_ours(Some(-9e-16)), "< 1e-15");
        assert_eq!(md_ours(Some(5e-10)), "< 1e-9");
        assert_eq!(md_ours(Some(0.0)), "0");
        assert_eq!(md_ours(Some(0.25)), "0.25");
        assert_eq!(md_ours(None), "—");
    }

    #[test]
    fn outputs_are_consistent_and_escaped() {
        let o = sample();
        let json: serde_json::Value = serde_json::from_str(&claims_json(true, &o)).unwrap();
        assert_eq!(json["schema"], 1);
        assert_eq!(json["quick"], true);
        assert_eq!(json["claims"].as_array().unwrap().len(), 2);
        assert_eq!(json["claims"][0]["tolerance"]["rel"], 0.01);
        let md = report_md(true, &o);
        assert!(md.contains("a \\| b"));
        assert!(md.contains("ch9.erratum.sign"));
        let html = index_html(true, &o);
        assert!(html.contains("cap &lt;x&gt;"));
        assert!(!html.contains("<?xml"));
        assert!(html.contains("id=\"count-reproduced\">1<"));
        assert!(!html.contains("<script"));
    }
}

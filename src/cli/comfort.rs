//! `vbi comfort`: read one column of a CSV history, weight it, print the ISO 2631-1 measures.

use std::path::PathBuf;
use vbi::Result;

#[derive(clap::Args)]
pub struct Args {
    /// CSV file with a header row: a time column and the acceleration column
    file: PathBuf,
    /// the acceleration column (m/s², or rad/s² with --weighting we)
    #[arg(long)]
    column: String,
    /// the time column, s
    #[arg(long, default_value = "t_s")]
    time_column: String,
    /// wk (vertical), wd (horizontal) or we (rotational)
    #[arg(long, default_value = "wk")]
    weighting: String,
    /// start of the evaluation window, s (default: the first sample)
    #[arg(long)]
    from: Option<f64>,
    /// end of the evaluation window, s (default: the last sample)
    #[arg(long)]
    to: Option<f64>,
    /// print the measures as JSON
    #[arg(long)]
    json: bool,
}

impl Args {
    pub fn run(self) -> Result<()> {
        let Args {
            file,
            column,
            time_column,
            weighting,
            from,
            to,
            json,
        } = self;
        let (file, column, time_column) = (file.as_path(), column.as_str(), time_column.as_str());
        use vbi::{comfort, ComfortParams};
        let weighting: vbi::Weighting = weighting.parse()?;
        let h = comfort::read_history(file, column, time_column)?;
        if let Some(r) = &h.resampled {
            note!(
                "warning: {}: the steps of `{time_column}` are not uniform ({} … {} s); \
                 resampled by linear interpolation at the median step {} s ({} → {} samples)",
                file.display(),
                vbi::weighting::round_sig(r.min_step_s),
                vbi::weighting::round_sig(r.max_step_s),
                vbi::weighting::round_sig(r.step_s),
                r.samples_in,
                r.samples_out
            );
        }
        let params = ComfortParams {
            weighting,
            t0_s: h.t0_s,
            from_s: from,
            to_s: to,
            ..Default::default()
        };
        let m = comfort::evaluate(&h.values, h.dt_s, &params)?;
        if json {
            let doc = serde_json::json!({
                "file": file.display().to_string(),
                "column": column,
                "samples": h.values.len(),
                "resampled": h.resampled,
                "comfort": m,
            });
            say!(
                "{}",
                serde_json::to_string_pretty(&doc).expect("JSON of plain data")
            );
            return Ok(());
        }
        let unit = if weighting == vbi::Weighting::We {
            "rad/s"
        } else {
            "m/s"
        };
        say!(
            "{}: `{column}`, weighting {weighting} (ISO 2631-1), {} samples at {} Hz",
            file.display(),
            h.values.len(),
            vbi::weighting::round_sig(m.sample_rate_hz)
        );
        say!(
            "window        {:.6} … {:.6} s ({:.6} s)",
            m.from_s,
            m.to_s,
            m.duration_s()
        );
        say!(
            "a_w           {:.6} {unit}²  (whole record {:.6} {unit}²)",
            m.a_w_m_s2,
            m.a_w_whole_m_s2
        );
        match m.mtvv_m_s2 {
            Some(v) => say!(
                "MTVV          {v:.6} {unit}²  (largest {} s running r.m.s., linear integration)",
                m.mtvv_tau_s
            ),
            None => say!(
                "MTVV          n/a (window shorter than the {} s running r.m.s.)",
                m.mtvv_tau_s
            ),
        }
        say!("VDV           {:.6} {unit}^1.75", m.vdv_m_s1_75);
        match m.crest_factor {
            Some(c) => say!("crest factor  {c:.3}  (peak {:.6} {unit}²)", m.peak_m_s2),
            None => say!("crest factor  n/a (a_w = 0)"),
        }
        match &m.reaction {
            Some(r) => say!(
                "reaction      {}  (ISO 2631-1 Annex C)",
                r.iter().map(|b| b.label()).collect::<Vec<_>>().join(", ")
            ),
            None => say!("reaction      n/a (Annex C is for translational acceleration)"),
        }
        for n in m.notes() {
            say!("note: {n}");
        }
        Ok(())
    }
}

//! The sweep's files: `trials.csv` (one row per trial, appended as trials finish, read back to
//! resume), `summary.csv` (one row per (τ, θ), numbers only) and `summary.md`.
//!
//! Every summary is computed from `trials.csv` as read back from disk — numbers at the file's
//! six decimals, rows in key order — so a sweep resumed after an interruption and one run in a
//! go give the same `summary.csv`, byte for byte. The `csv` crate reads and writes the records
//! (quoting, line ends); this module says what each field holds and how numbers are printed.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use hoi_metrics::{MeanCi, mean_ci95};

use super::trial::TrialResult;

/// The columns of `trials.csv`, in order.
pub const TRIAL_COLUMNS: [&str; 20] = [
    "tau_s",
    "threshold",
    "scenario",
    "seed",
    "served",
    "serving_time_s",
    "h_idle",
    "r_idle",
    "c_act",
    "f_del",
    "task_start_s",
    "task_end_s",
    "task_s",
    "window_closed",
    "pour_success",
    "bottle_returned",
    "grabs",
    "unneeded_grabs",
    "human_took_cup",
    "sim_s",
];

/// The columns of `summary.csv`, in order.
pub const SUMMARY_COLUMNS: [&str; 19] = [
    "tau_s",
    "threshold",
    "trials",
    "served",
    "serving_time_s_mean",
    "serving_time_s_ci95",
    "h_idle_mean",
    "h_idle_ci95",
    "r_idle_mean",
    "r_idle_ci95",
    "c_act_mean",
    "c_act_ci95",
    "f_del_mean",
    "f_del_ci95",
    "task_s_mean",
    "task_s_ci95",
    "pour_success_mean",
    "bottle_returned_mean",
    "unneeded_grabs_mean",
];

/// One row of `trials.csv`, as the file holds it.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialRow {
    /// τ (s).
    pub tau_s: f64,
    /// θ.
    pub threshold: f64,
    /// The scenario's name.
    pub scenario: String,
    /// The trial's seed.
    pub seed: u64,
    /// Poured after a human took the cup.
    pub served: bool,
    /// Serving time (s), when served.
    pub serving_time_s: Option<f64>,
    /// H-IDLE (%).
    pub h_idle: Option<f64>,
    /// R-IDLE (%).
    pub r_idle: Option<f64>,
    /// C-ACT (%).
    pub c_act: Option<f64>,
    /// F-DEL (%).
    pub f_del: Option<f64>,
    /// Task window start (s).
    pub task_start_s: Option<f64>,
    /// Task window end (s).
    pub task_end_s: Option<f64>,
    /// Task window length (s).
    pub task_s: Option<f64>,
    /// The window closed before the scenario's time ran out.
    pub window_closed: bool,
    /// Pour success (liquid on, poured).
    pub pour_success: Option<bool>,
    /// Bottle back and released (when grabbed).
    pub bottle_returned: Option<bool>,
    /// Grab starts.
    pub grabs: u32,
    /// Grabs while no human ever took the cup.
    pub unneeded_grabs: u32,
    /// A human took the cup.
    pub human_took_cup: bool,
    /// Simulated seconds.
    pub sim_s: f64,
}

/// The identity of a trial: (τ, θ, scenario, seed), with the numbers as their bits.
pub type TrialKey = (u64, u64, String, u64);

/// The key of `(τ, θ, scenario, seed)`.
pub fn key(tau_s: f64, threshold: f64, scenario: &str, seed: u64) -> TrialKey {
    (
        tau_s.to_bits(),
        threshold.to_bits(),
        scenario.to_owned(),
        seed,
    )
}

fn num(v: f64) -> String {
    let s = format!("{v:.6}");
    // No "-0.000000".
    if s.trim_start_matches('-')
        .bytes()
        .all(|b| b == b'0' || b == b'.')
    {
        s.trim_start_matches('-').to_owned()
    } else {
        s
    }
}

/// `v` as the file writes it, read back.
fn round6(v: f64) -> f64 {
    num(v).parse().unwrap_or(v)
}

fn opt(v: Option<f64>) -> String {
    v.map(num).unwrap_or_default()
}

fn flag(b: bool) -> &'static str {
    if b { "1" } else { "0" }
}

fn opt_flag(b: Option<bool>) -> &'static str {
    b.map(flag).unwrap_or("")
}

impl TrialRow {
    /// The row of a finished trial, its numbers rounded as the file holds them.
    pub fn from_result(r: &TrialResult) -> Self {
        let f = r.fluency;
        let o = |v: Option<f64>| v.map(round6);
        TrialRow {
            tau_s: r.spec.tau_s,
            threshold: r.spec.threshold,
            scenario: r.scenario.clone(),
            seed: r.spec.seed,
            served: r.served,
            serving_time_s: o(r.serving_time_s),
            h_idle: o(f.map(|f| f.h_idle)),
            r_idle: o(f.map(|f| f.r_idle)),
            c_act: o(f.map(|f| f.c_act)),
            f_del: o(f.map(|f| f.f_del)),
            task_start_s: o(r.task.map(|t| t[0])),
            task_end_s: o(r.task.map(|t| t[1])),
            task_s: o(r.task.map(|t| t[1] - t[0])),
            window_closed: r.window_closed,
            pour_success: r.pour_success,
            bottle_returned: r.bottle_returned,
            grabs: r.grabs,
            unneeded_grabs: r.unneeded_grabs,
            human_took_cup: r.human_took_cup,
            sim_s: round6(r.sim_s),
        }
    }

    /// The row's fields, as the file writes them.
    pub fn to_record(&self) -> Vec<String> {
        vec![
            self.tau_s.to_string(),
            self.threshold.to_string(),
            self.scenario.clone(),
            self.seed.to_string(),
            flag(self.served).into(),
            opt(self.serving_time_s),
            opt(self.h_idle),
            opt(self.r_idle),
            opt(self.c_act),
            opt(self.f_del),
            opt(self.task_start_s),
            opt(self.task_end_s),
            opt(self.task_s),
            flag(self.window_closed).into(),
            opt_flag(self.pour_success).into(),
            opt_flag(self.bottle_returned).into(),
            self.grabs.to_string(),
            self.unneeded_grabs.to_string(),
            flag(self.human_took_cup).into(),
            num(self.sim_s),
        ]
    }

    /// The row as a CSV line (no newline).
    pub fn to_line(&self) -> String {
        let mut line = csv_text([self.to_record()]);
        line.pop();
        line
    }

    /// This row's key.
    pub fn key(&self) -> TrialKey {
        key(self.tau_s, self.threshold, &self.scenario, self.seed)
    }

    /// Parses a line of `trials.csv`; `Err` names the bad field.
    #[cfg(test)]
    pub fn parse(line: &str) -> Result<Self, String> {
        let mut reader = reader(line);
        match reader.records().next() {
            Some(Ok(record)) => Self::from_record(&record),
            Some(Err(e)) => Err(e.to_string()),
            None => Err(format!("0 fields, expected {}", TRIAL_COLUMNS.len())),
        }
    }

    /// The row of one record of `trials.csv` (fields trimmed); `Err` names the bad field.
    pub fn from_record(fields: &csv::StringRecord) -> Result<Self, String> {
        if fields.len() != TRIAL_COLUMNS.len() {
            return Err(format!(
                "{} fields, expected {}",
                fields.len(),
                TRIAL_COLUMNS.len()
            ));
        }
        let field = |i: usize| fields.get(i).unwrap_or_default();
        let bad = |i: usize| format!("{} = `{}` is not valid", TRIAL_COLUMNS[i], field(i));
        let f64_at = |i: usize| -> Result<f64, String> {
            field(i)
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(i))
        };
        let opt_at = |i: usize| -> Result<Option<f64>, String> {
            if field(i).is_empty() {
                Ok(None)
            } else {
                f64_at(i).map(Some)
            }
        };
        let flag_at = |i: usize| -> Result<bool, String> {
            match field(i) {
                "1" => Ok(true),
                "0" => Ok(false),
                _ => Err(bad(i)),
            }
        };
        let opt_flag_at = |i: usize| -> Result<Option<bool>, String> {
            if field(i).is_empty() {
                Ok(None)
            } else {
                flag_at(i).map(Some)
            }
        };
        let u32_at = |i: usize| field(i).parse::<u32>().map_err(|_| bad(i));
        if field(2).is_empty() {
            return Err(bad(2));
        }
        Ok(TrialRow {
            tau_s: f64_at(0)?,
            threshold: f64_at(1)?,
            scenario: field(2).to_owned(),
            seed: field(3).parse::<u64>().map_err(|_| bad(3))?,
            served: flag_at(4)?,
            serving_time_s: opt_at(5)?,
            h_idle: opt_at(6)?,
            r_idle: opt_at(7)?,
            c_act: opt_at(8)?,
            f_del: opt_at(9)?,
            task_start_s: opt_at(10)?,
            task_end_s: opt_at(11)?,
            task_s: opt_at(12)?,
            window_closed: flag_at(13)?,
            pour_success: opt_flag_at(14)?,
            bottle_returned: opt_flag_at(15)?,
            grabs: u32_at(16)?,
            unneeded_grabs: u32_at(17)?,
            human_took_cup: flag_at(18)?,
            sim_s: f64_at(19)?,
        })
    }
}

/// The header line of `trials.csv`.
pub fn trial_header() -> String {
    TRIAL_COLUMNS.join(",")
}

/// The CSV text of `records`, each ended by `\n`, quoted where a field needs it.
fn csv_text(records: impl IntoIterator<Item = Vec<String>>) -> String {
    // Flexible, so no record length is an error; writing into a `Vec` has no I/O error either.
    let mut writer = csv::WriterBuilder::new()
        .flexible(true)
        .from_writer(Vec::new());
    for record in records {
        let _ = writer.write_record(&record);
    }
    let bytes = match writer.into_inner() {
        Ok(bytes) => bytes,
        Err(e) => e.into_inner().get_ref().clone(),
    };
    String::from_utf8_lossy(&bytes).into_owned()
}

/// A reader of `trials.csv`'s records: no header row of its own (the caller checks it), any
/// number of fields (a cut-off line is reported, not fatal), fields trimmed, blank lines skipped.
fn reader(text: &str) -> csv::Reader<&[u8]> {
    csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes())
}

/// What `trials.csv`'s text holds: its rows by key (the first of duplicates) and the lines
/// that did not parse (a trial cut off mid-write), with their line numbers and why.
#[derive(Debug, Default)]
pub struct TrialFile {
    /// The rows, in key order.
    pub rows: BTreeMap<TrialKey, TrialRow>,
    /// Lines skipped: (1-based line number, reason).
    pub skipped: Vec<(usize, String)>,
}

/// Parses `trials.csv`; `Err` when the header is not this version's.
pub fn parse_trials(text: &str) -> Result<TrialFile, String> {
    let mut records = reader(text).into_records();
    let header_ok = match records.next() {
        Some(Ok(header)) => header.iter().eq(TRIAL_COLUMNS),
        _ => false,
    };
    if !header_ok {
        return Err(format!(
            "its header is not `{}` (a file of another version or command)",
            trial_header()
        ));
    }
    let mut file = TrialFile::default();
    for record in records {
        match record {
            Ok(record) => {
                let line = record.position().map_or(0, |p| p.line() as usize);
                match TrialRow::from_record(&record) {
                    Ok(row) => {
                        file.rows.entry(row.key()).or_insert(row);
                    }
                    Err(e) => file.skipped.push((line, e)),
                }
            }
            Err(e) => {
                let line = e.position().map_or(0, |p| p.line() as usize);
                file.skipped.push((line, e.to_string()));
            }
        }
    }
    Ok(file)
}

/// `trials.csv`'s text for `rows` (header, then the rows in key order).
pub fn trials_text<'a>(rows: impl IntoIterator<Item = &'a TrialRow>) -> String {
    let header = TRIAL_COLUMNS.map(String::from).to_vec();
    csv_text(std::iter::once(header).chain(rows.into_iter().map(TrialRow::to_record)))
}

/// The summary of one (τ, θ) cell.
#[derive(Debug, Clone, PartialEq)]
pub struct CellSummary {
    /// τ (s).
    pub tau_s: f64,
    /// θ.
    pub threshold: f64,
    /// Trials in the cell.
    pub trials: usize,
    /// Trials served.
    pub served: usize,
    /// Serving time over the served trials.
    pub serving_time_s: Option<MeanCi>,
    /// H-IDLE over trials with a task window.
    pub h_idle: Option<MeanCi>,
    /// R-IDLE.
    pub r_idle: Option<MeanCi>,
    /// C-ACT.
    pub c_act: Option<MeanCi>,
    /// F-DEL.
    pub f_del: Option<MeanCi>,
    /// Task window length (s).
    pub task_s: Option<MeanCi>,
    /// Share of poured trials whose pour succeeded (liquid on).
    pub pour_success: Option<f64>,
    /// Share of trials with a grab whose bottle was returned.
    pub bottle_returned: Option<f64>,
    /// Unneeded grabs per trial.
    pub unneeded_grabs: Option<MeanCi>,
}

fn share(values: impl Iterator<Item = bool>) -> Option<f64> {
    let (n, yes) = values.fold((0usize, 0usize), |(n, y), v| (n + 1, y + usize::from(v)));
    (n > 0).then(|| yes as f64 / n as f64)
}

/// Summarises the rows of one cell (in the order given: key order for reproducibility).
pub fn summarise(tau_s: f64, threshold: f64, rows: &[&TrialRow]) -> CellSummary {
    let stat = |get: &dyn Fn(&TrialRow) -> Option<f64>| {
        let v: Vec<f64> = rows.iter().filter_map(|r| get(r)).collect();
        mean_ci95(&v)
    };
    CellSummary {
        tau_s,
        threshold,
        trials: rows.len(),
        served: rows.iter().filter(|r| r.served).count(),
        serving_time_s: stat(&|r| r.serving_time_s),
        h_idle: stat(&|r| r.h_idle),
        r_idle: stat(&|r| r.r_idle),
        c_act: stat(&|r| r.c_act),
        f_del: stat(&|r| r.f_del),
        task_s: stat(&|r| r.task_s),
        pour_success: share(rows.iter().filter_map(|r| r.pour_success)),
        bottle_returned: share(rows.iter().filter_map(|r| r.bottle_returned)),
        unneeded_grabs: stat(&|r| Some(f64::from(r.unneeded_grabs))),
    }
}

/// `summary.csv`'s text: the header and one row per cell; empty cells where a number is
/// undefined (no served trial, fewer than two values for an interval, liquid off).
pub fn summary_csv(cells: &[CellSummary]) -> String {
    let mean = |m: &Option<MeanCi>| opt(m.map(|m| m.mean));
    let ci = |m: &Option<MeanCi>| opt(m.and_then(|m| m.ci95));
    let header = SUMMARY_COLUMNS.map(String::from).to_vec();
    let rows = cells.iter().map(|c| {
        vec![
            c.tau_s.to_string(),
            c.threshold.to_string(),
            c.trials.to_string(),
            c.served.to_string(),
            mean(&c.serving_time_s),
            ci(&c.serving_time_s),
            mean(&c.h_idle),
            ci(&c.h_idle),
            mean(&c.r_idle),
            ci(&c.r_idle),
            mean(&c.c_act),
            ci(&c.c_act),
            mean(&c.f_del),
            ci(&c.f_del),
            mean(&c.task_s),
            ci(&c.task_s),
            opt(c.pour_success),
            opt(c.bottle_returned),
            mean(&c.unneeded_grabs),
        ]
    });
    csv_text(std::iter::once(header).chain(rows))
}

/// `mean ± ci` with `digits` decimals, `–` when undefined.
pub fn pm(m: &Option<MeanCi>, digits: usize) -> String {
    match m {
        None => "–".into(),
        Some(MeanCi {
            mean,
            ci95: Some(ci),
            ..
        }) => format!("{mean:.digits$} ± {ci:.digits$}"),
        Some(MeanCi { mean, .. }) => format!("{mean:.digits$}"),
    }
}

fn pct(v: Option<f64>) -> String {
    v.map(|v| format!("{:.0} %", 100.0 * v))
        .unwrap_or_else(|| "–".into())
}

/// The Markdown table of `cells` (mean ± 95 % CI half-width).
pub fn markdown_table(cells: &[CellSummary]) -> String {
    let mut out = String::from(
        "| τ (s) | θ | trials | served | serving time (s) | H-IDLE (%) | R-IDLE (%) | C-ACT (%) | F-DEL (%) | task (s) | pour success | bottle returned | unneeded grabs / trial |\n\
         |---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for c in cells {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            c.tau_s,
            c.threshold,
            c.trials,
            c.served,
            pm(&c.serving_time_s, 2),
            pm(&c.h_idle, 1),
            pm(&c.r_idle, 1),
            pm(&c.c_act, 1),
            pm(&c.f_del, 1),
            pm(&c.task_s, 1),
            pct(c.pour_success),
            pct(c.bottle_returned),
            pm(&c.unneeded_grabs, 2),
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(tau: f64, seed: u64, served: Option<f64>, h_idle: f64) -> TrialRow {
        TrialRow {
            tau_s: tau,
            threshold: 0.5,
            scenario: "approach-grab".into(),
            seed,
            served: served.is_some(),
            serving_time_s: served,
            h_idle: Some(h_idle),
            r_idle: Some(50.0),
            c_act: Some(10.0),
            f_del: Some(-5.0),
            task_start_s: Some(3.0),
            task_end_s: Some(20.0),
            task_s: Some(17.0),
            window_closed: true,
            pour_success: None,
            bottle_returned: Some(true),
            grabs: 1,
            unneeded_grabs: 0,
            human_took_cup: true,
            sim_s: 21.5,
        }
    }

    #[test]
    fn rows_round_trip_and_bad_fields_are_named() {
        let r = row(3.0, 7, Some(1.25), 40.5);
        let line = r.to_line();
        assert_eq!(
            line,
            "3,0.5,approach-grab,7,1,1.250000,40.500000,50.000000,10.000000,-5.000000,3.000000,20.000000,17.000000,1,,1,1,0,1,21.500000"
        );
        assert_eq!(TrialRow::parse(&line).unwrap(), r);
        let bad = line.replacen(",1,1.25", ",yes,1.25", 1);
        assert!(TrialRow::parse(&bad).unwrap_err().contains("served"));
        assert!(TrialRow::parse("3,0.5").unwrap_err().contains("2 fields"));
    }

    #[test]
    fn a_cut_off_line_is_skipped_and_duplicates_keep_the_first() {
        let a = row(0.0, 0, Some(3.0), 60.0);
        let b = row(3.0, 0, Some(1.0), 40.0);
        let mut text = trials_text([&b, &a]);
        text.push_str(&row(3.0, 0, Some(9.0), 1.0).to_line());
        text.push('\n');
        text.push_str("5,0.5,pass-by,1,0,,12.0");
        let file = parse_trials(&text).unwrap();
        assert_eq!(file.rows.len(), 2);
        assert_eq!(file.rows[&b.key()], b);
        assert_eq!(file.skipped.len(), 1);
        assert_eq!(file.skipped[0].0, 5);
        assert!(parse_trials("tau,theta\n").is_err());
    }

    #[test]
    fn summary_means_serving_over_served_trials_only() {
        let rows = [
            row(3.0, 0, Some(1.0), 40.0),
            row(3.0, 1, None, 60.0),
            row(3.0, 2, Some(2.0), 50.0),
        ];
        let refs: Vec<&TrialRow> = rows.iter().collect();
        let c = summarise(3.0, 0.5, &refs);
        assert_eq!((c.trials, c.served), (3, 2));
        assert_eq!(c.serving_time_s.unwrap().mean, 1.5);
        assert_eq!(c.h_idle.unwrap().mean, 50.0);
        assert_eq!(c.pour_success, None);
        assert_eq!(c.bottle_returned, Some(1.0));
        let csv = summary_csv(&[c]);
        let mut lines = csv.lines();
        assert_eq!(lines.next().unwrap(), SUMMARY_COLUMNS.join(","));
        let fields: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(fields.len(), SUMMARY_COLUMNS.len());
        assert_eq!(&fields[..5], &["3", "0.5", "3", "2", "1.500000"]);
        // Numbers only: every field parses or is empty.
        assert!(
            fields
                .iter()
                .all(|f| f.is_empty() || f.parse::<f64>().is_ok())
        );
        assert_eq!(fields[16], "");
    }

    /// The committed sweep (docs/experiment/): its `summary.csv` is recomputed, byte for byte,
    /// from its `trials.csv`, cells τ major in the sweep's order (`--taus 0,1,3,5
    /// --thresholds 0.3,0.5,0.7`), each cell's rows in key order as `hoi-bt experiment` does.
    #[test]
    fn the_committed_summary_is_recomputed_from_the_committed_trials() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/experiment");
        let trials = std::fs::read_to_string(dir.join("trials.csv")).unwrap();
        let committed = std::fs::read_to_string(dir.join("summary.csv")).unwrap();
        let file = parse_trials(&trials).unwrap();
        assert!(file.skipped.is_empty(), "{:?}", file.skipped);
        assert_eq!(file.rows.len(), 12 * 21);
        // The file reads back to itself.
        assert_eq!(trials_text(file.rows.values()), trials);
        let mut cells = Vec::new();
        for tau in [0.0, 1.0, 3.0, 5.0] {
            for theta in [0.3, 0.5, 0.7] {
                let rows: Vec<&TrialRow> = file
                    .rows
                    .values()
                    .filter(|r| r.tau_s == tau && r.threshold == theta)
                    .collect();
                cells.push(summarise(tau, theta, &rows));
            }
        }
        assert_eq!(summary_csv(&cells), committed);
    }

    #[test]
    fn fields_that_need_it_are_quoted_and_read_back() {
        let mut r = row(3.0, 7, Some(1.25), 40.5);
        r.scenario = "a, \"quoted\" name".into();
        let line = r.to_line();
        assert!(line.contains(r#""a, ""quoted"" name""#), "{line}");
        assert_eq!(TrialRow::parse(&line).unwrap(), r);
    }

    #[test]
    fn negative_zero_is_written_as_zero() {
        assert_eq!(num(-0.0), "0.000000");
        assert_eq!(num(-1e-9), "0.000000");
        assert_eq!(num(-0.5), "-0.500000");
    }
}

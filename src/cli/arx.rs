//! `gearscope arx`: identify the transfer paths from several inputs to one output with a MISO
//! ARX model (fixed orders or order selection), validate it, convert each path to continuous
//! time (inverse Tustin) and report the path frequency responses.

use super::common::{emit_json, ReadArgs};
use super::Format;
use anyhow::Context;
use clap::Args;
use gearscope::io::{ChannelSelector, Recording};
use gearscope::spectral::{Complex, Detrend};
use gearscope::sysid::{
    d2c, fit, freqs, freqz, select_order, validate, ArxParams, Criterion, SelectionGrid,
    SelectionTable,
};
use gearscope::{Error, Signal};
use serde::Serialize;
use std::collections::HashMap;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `gearscope arx`.
#[derive(Debug, Args)]
pub struct ArxArgs {
    /// An input channel as FILE:COLUMN (column name or 0-based index); repeat for each input.
    #[arg(long = "input", value_name = "FILE:COL", required = true)]
    pub inputs: Vec<String>,
    /// The output channel as FILE:COLUMN.
    #[arg(long, value_name = "FILE:COL")]
    pub output: String,
    /// Fixed orders NA,NB,NK (the same NB and NK for every input).
    #[arg(
        long,
        value_name = "NA,NB,NK",
        conflicts_with = "select",
        required_unless_present = "select"
    )]
    pub orders: Option<String>,
    /// Select the orders over `--grid` by `--criterion`.
    #[arg(long)]
    pub select: bool,
    /// Selection grid NA_LO:NA_HI,NB_LO:NB_HI,NK_LO:NK_HI.
    #[arg(long, default_value = "1:8,1:8,0:2", requires = "select")]
    pub grid: String,
    /// Selection criterion: bic, aic, fpe or validation (simulation fit on validation data).
    #[arg(long, default_value = "bic")]
    pub criterion: String,
    /// Prewarp frequency of the Tustin transform, Hz (exact match there).
    #[arg(long, value_name = "HZ")]
    pub prewarp: Option<f64>,
    /// Fraction of the record (at the end) kept for validation; 0 validates on the fit data.
    #[arg(long, default_value_t = 0.3)]
    pub validation_fraction: f64,
    /// Trend removed from every signal: constant, linear or none.
    #[arg(long, default_value = "constant")]
    pub detrend: String,
    /// Integer decimation before fitting (zero-phase anti-alias FIR).
    #[arg(long, default_value_t = 1)]
    pub decimate: usize,
    /// Largest lag of the residual correlation tests.
    #[arg(long, default_value_t = 25)]
    pub max_lag: usize,
    /// Number of frequencies of the responses (0 … model fs/2).
    #[arg(long, default_value_t = 512)]
    pub points: usize,
    /// Write the responses (f_hz, per path discrete and continuous magnitude dB / phase deg) as CSV.
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub read: ReadArgs,
}

#[derive(Debug, Serialize)]
struct Param {
    name: String,
    value: f64,
    std_error: f64,
}

#[derive(Debug, Serialize)]
struct Test {
    statistic: f64,
    dof: usize,
    p_value: f64,
    lags_outside_99: usize,
}

#[derive(Debug, Serialize)]
struct PathReport {
    input: String,
    continuous_num: Vec<f64>,
    continuous_den: Vec<f64>,
    poles_discrete: Vec<(f64, f64)>,
    poles_continuous: Vec<(f64, f64)>,
    zeros_continuous: Vec<(f64, f64)>,
    stable_discrete: bool,
    stable_continuous: bool,
    /// Frequency of the largest continuous-path magnitude, Hz.
    peak_hz: f64,
    peak_db: f64,
}

#[derive(Debug, Serialize)]
struct Report {
    fs: f64,
    model_fs: f64,
    samples: usize,
    estimation_samples: usize,
    validation_samples: usize,
    na: usize,
    nb: usize,
    nk: usize,
    method: gearscope::linalg::LstsqMethod,
    noise_variance: f64,
    loss: f64,
    parameters: Vec<Param>,
    fit_prediction_percent: f64,
    fit_simulation_percent: f64,
    whiteness: Test,
    independence: Vec<Test>,
    paths: Vec<PathReport>,
    selection: Option<SelectionTable>,
}

fn bad(name: &str, reason: String) -> anyhow::Error {
    Error::invalid(name, reason).into()
}

fn parse_triple(name: &str, s: &str) -> anyhow::Result<[usize; 3]> {
    let v: Vec<usize> = s
        .split(',')
        .map(|p| p.trim().parse::<usize>())
        .collect::<Result<_, _>>()
        .map_err(|_| {
            bad(
                name,
                format!("expected NA,NB,NK (non-negative integers), got `{s}`"),
            )
        })?;
    v.try_into()
        .map_err(|_| bad(name, format!("expected three values NA,NB,NK, got `{s}`")))
}

fn parse_grid(s: &str) -> anyhow::Result<[std::ops::RangeInclusive<usize>; 3]> {
    let err = || {
        bad(
            "--grid",
            format!("expected LO:HI,LO:HI,LO:HI with LO ≤ HI ≤ 200, got `{s}`"),
        )
    };
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(err());
    }
    let mut out = Vec::new();
    for p in parts {
        let (a, b) = p.split_once(':').unwrap_or((p, p));
        let lo: usize = a.trim().parse().map_err(|_| err())?;
        let hi: usize = b.trim().parse().map_err(|_| err())?;
        if lo > hi || hi > 200 {
            return Err(err());
        }
        out.push(lo..=hi);
    }
    let [a, b, c]: [_; 3] = out.try_into().map_err(|_| err())?;
    Ok([a, b, c])
}

fn channel(
    spec: &str,
    read: &ReadArgs,
    cache: &mut HashMap<PathBuf, Recording>,
) -> anyhow::Result<Signal> {
    let (file, col) = spec
        .rsplit_once(':')
        .filter(|(f, c)| !f.is_empty() && !c.is_empty())
        .ok_or_else(|| {
            bad(
                "--input/--output",
                format!("expected FILE:COLUMN, got `{spec}`"),
            )
        })?;
    let path = PathBuf::from(file);
    if !cache.contains_key(&path) {
        let rec = read.read(&path)?;
        cache.insert(path.clone(), rec);
    }
    let sel: ChannelSelector = col.parse()?;
    let sig = cache[&path]
        .signal(&sel)
        .with_context(|| spec.to_string())?;
    Ok(sig)
}

fn pairs(z: &[Complex<f64>]) -> Vec<(f64, f64)> {
    z.iter().map(|c| (c.re, c.im)).collect()
}

/// Runs `gearscope arx`.
pub fn run(a: ArxArgs, format: Format, out: &mut dyn Write) -> anyhow::Result<()> {
    let detrend = match a.detrend.as_str() {
        "constant" => Detrend::Constant,
        "linear" => Detrend::Linear,
        "none" | "false" => Detrend::None,
        s => {
            return Err(bad(
                "--detrend",
                format!("unknown `{s}` (known: constant, linear, none)"),
            ))
        }
    };
    let criterion = match a.criterion.as_str() {
        "bic" => Criterion::Bic,
        "aic" => Criterion::Aic,
        "fpe" => Criterion::Fpe,
        "validation" => Criterion::ValidationFit,
        s => {
            return Err(bad(
                "--criterion",
                format!("unknown `{s}` (known: bic, aic, fpe, validation)"),
            ))
        }
    };
    if !(0.0..=0.9).contains(&a.validation_fraction) {
        return Err(bad(
            "--validation-fraction",
            format!("must be in [0, 0.9], got {}", a.validation_fraction),
        ));
    }
    if a.points < 2 {
        return Err(bad("--points", format!("must be ≥ 2, got {}", a.points)));
    }
    gearscope::error::check_elements("--points", a.points as f64, "the frequency grid")?;
    let orders = a
        .orders
        .as_deref()
        .map(|s| parse_triple("--orders", s))
        .transpose()?;
    let grid = if a.select {
        Some(parse_grid(&a.grid)?)
    } else {
        None
    };

    let mut cache = HashMap::new();
    let y = channel(&a.output, &a.read, &mut cache)?;
    let us: Vec<Signal> = a
        .inputs
        .iter()
        .map(|s| channel(s, &a.read, &mut cache))
        .collect::<anyhow::Result<_>>()?;
    let fs = y.fs();
    for (spec, u) in a.inputs.iter().zip(&us) {
        if u.fs() != fs {
            return Err(bad(
                "--input",
                format!(
                    "{spec}: sample rate {} Hz differs from the output's {fs} Hz",
                    u.fs()
                ),
            ));
        }
        if u.samples().len() != y.samples().len() {
            return Err(Error::LengthMismatch {
                what: format!("{spec} versus the output {}", a.output),
                expected: y.samples().len(),
                got: u.samples().len(),
            }
            .into());
        }
    }
    let n = y.samples().len();
    let n_est = if a.validation_fraction == 0.0 {
        n
    } else {
        ((1.0 - a.validation_fraction) * n as f64).round() as usize
    };
    let ue: Vec<&[f64]> = us.iter().map(|u| &u.samples()[..n_est]).collect();
    let ye = &y.samples()[..n_est];
    let (uv, yv): (Vec<&[f64]>, &[f64]) = if n_est < n {
        (
            us.iter().map(|u| &u.samples()[n_est..]).collect(),
            &y.samples()[n_est..],
        )
    } else {
        (ue.clone(), ye)
    };
    let m_in = us.len();

    let (params, selection) = match (orders, grid) {
        (Some([na, nb, nk]), _) => (ArxParams::uniform(na, nb, nk, m_in), None),
        (None, Some([gna, gnb, gnk])) => {
            let g = SelectionGrid {
                detrend,
                decimation: a.decimate,
                ..SelectionGrid::ranges(gna, gnb, gnk)
            };
            let table = select_order(&g, &ue, ye, Some((&uv, yv)))
                .map_err(|e| super::common::flag_named(e, "decimation", "--decimate"))?;
            let best = table
                .best(criterion)
                .ok_or_else(|| bad("--grid", "no model of the grid could be ranked".into()))?;
            (
                ArxParams::uniform(best.na, best.nb, best.nk, m_in),
                Some(table),
            )
        }
        (None, None) => return Err(bad("--orders", "give --orders NA,NB,NK or --select".into())),
    };
    let params = ArxParams {
        detrend,
        decimation: a.decimate,
        ..params
    };
    let model = fit(&params, &ue, ye)
        .map_err(|e| super::common::flag_named(e, "decimation", "--decimate"))?;
    let val = validate(&model, &uv, yv, a.max_lag)?;
    let model_fs = model.model_fs(fs);
    let se = model.std_errors();
    let mut names: Vec<String> = (1..=params.na).map(|k| format!("a{k}")).collect();
    for i in 0..m_in {
        names.extend((0..params.nb[i]).map(|j| format!("b{i}_{j}")));
    }
    let parameters: Vec<Param> = names
        .into_iter()
        .zip(model.theta.iter().zip(&se))
        .map(|(name, (v, s))| Param {
            name,
            value: *v,
            std_error: *s,
        })
        .collect();
    let fgrid: Vec<f64> = (0..a.points)
        .map(|k| k as f64 * model_fs / 2.0 / a.points as f64)
        .collect();
    let mut paths = Vec::new();
    let mut header: Vec<String> = vec!["f_hz".into()];
    let mut columns: Vec<Vec<f64>> = vec![fgrid.clone()];
    if params.nb.iter().any(|b| *b > 0) {
        for (i, spec) in a.inputs.iter().enumerate() {
            let pd = model.path(i, fs)?;
            let pc = d2c(&pd, a.prewarp)?;
            let rd = freqz(&pd, &fgrid)?;
            // Continuous response at the same (analog) frequencies.
            let rc = freqs(&pc, &fgrid)?;
            let mag_c = rc.magnitude_db();
            let (kmax, peak_db) =
                mag_c
                    .iter()
                    .enumerate()
                    .skip(1)
                    .fold((0, f64::NEG_INFINITY), |acc, (k, v)| {
                        if *v > acc.1 {
                            (k, *v)
                        } else {
                            acc
                        }
                    });
            paths.push(PathReport {
                input: spec.clone(),
                continuous_num: pc.num.clone(),
                continuous_den: pc.den.clone(),
                poles_discrete: pairs(&pd.poles()?),
                poles_continuous: pairs(&pc.poles()?),
                zeros_continuous: pairs(&pc.zeros()?),
                stable_discrete: pd.is_stable()?,
                stable_continuous: pc.is_stable()?,
                peak_hz: fgrid[kmax],
                peak_db,
            });
            header.extend([
                format!("path{i}_mag_db"),
                format!("path{i}_phase_deg"),
                format!("path{i}_cont_mag_db"),
                format!("path{i}_cont_phase_deg"),
            ]);
            columns.extend([rd.magnitude_db(), rd.phase_deg(), mag_c, rc.phase_deg()]);
        }
    }
    if let Some(path) = &a.out {
        let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
        let c: Vec<&[f64]> = columns.iter().map(|v| v.as_slice()).collect();
        gearscope::io::write_csv(path, &h, &c)?;
    }
    let test = |c: &gearscope::sysid::Correlation| Test {
        statistic: c.statistic,
        dof: c.dof,
        p_value: c.p_value,
        lags_outside_99: c.n_outside(),
    };
    let report = Report {
        fs,
        model_fs,
        samples: n,
        estimation_samples: n_est,
        validation_samples: yv.len(),
        na: params.na,
        nb: params.nb.first().copied().unwrap_or(0),
        nk: params.nk.first().copied().unwrap_or(0),
        method: model.method,
        noise_variance: model.noise_variance,
        loss: model.loss,
        parameters,
        fit_prediction_percent: val.fit_prediction,
        fit_simulation_percent: val.fit_simulation,
        whiteness: test(&val.autocorrelation),
        independence: val.cross_correlation.iter().map(test).collect(),
        paths,
        selection,
    };
    match format {
        Format::Json => emit_json(out, &report),
        Format::Text => text(out, &report, a.out.as_ref()),
    }
}

fn text(out: &mut dyn Write, r: &Report, csv: Option<&PathBuf>) -> anyhow::Result<()> {
    writeln!(
        out,
        "ARX(na={}, nb={}, nk={}) on {} samples (fit {}, validation {}), fs {} Hz (model {} Hz), {:?}",
        r.na, r.nb, r.nk, r.samples, r.estimation_samples, r.validation_samples, r.fs, r.model_fs, r.method
    )?;
    if let Some(t) = &r.selection {
        writeln!(
            out,
            "order selection over {} models ({} equations):",
            t.rows.len(),
            t.n_samples
        )?;
        for (name, c) in [
            ("BIC", Criterion::Bic),
            ("AIC", Criterion::Aic),
            ("FPE", Criterion::Fpe),
            ("validation fit", Criterion::ValidationFit),
        ] {
            if let Some(b) = t.best(c) {
                writeln!(
                    out,
                    "  best by {name:<15} na={} nb={} nk={}",
                    b.na, b.nb, b.nk
                )?;
            }
        }
    }
    writeln!(
        out,
        "noise variance {:.6e}, loss {:.6e}",
        r.noise_variance, r.loss
    )?;
    writeln!(out, "parameters (value ± standard error):")?;
    for p in &r.parameters {
        writeln!(
            out,
            "  {:<8} {:>14.6e} ± {:.2e}",
            p.name, p.value, p.std_error
        )?;
    }
    writeln!(
        out,
        "validation: fit {:.2} % (one-step prediction), {:.2} % (simulation)",
        r.fit_prediction_percent, r.fit_simulation_percent
    )?;
    writeln!(
        out,
        "  whiteness (Ljung-Box, {} lags): p = {:.4}, {} lags outside 99 % bounds",
        r.whiteness.dof, r.whiteness.p_value, r.whiteness.lags_outside_99
    )?;
    for (p, t) in r.paths.iter().zip(&r.independence) {
        writeln!(
            out,
            "  independence from {}: p = {:.4}, {} lags outside 99 % bounds",
            p.input, t.p_value, t.lags_outside_99
        )?;
    }
    for p in &r.paths {
        writeln!(out, "path {} (continuous, Tustin):", p.input)?;
        writeln!(out, "  num {:?}", p.continuous_num)?;
        writeln!(out, "  den {:?}", p.continuous_den)?;
        let hz: Vec<String> = p
            .poles_continuous
            .iter()
            .filter(|z| z.1 > 0.0)
            .map(|z| {
                let w = (z.0 * z.0 + z.1 * z.1).sqrt();
                format!("{:.2} Hz (ζ {:.3})", w / std::f64::consts::TAU, -z.0 / w)
            })
            .collect();
        writeln!(out, "  resonances {}", hz.join(", "))?;
        writeln!(
            out,
            "  stable: discrete {}, continuous {}; peak {:.2} dB at {:.2} Hz",
            p.stable_discrete, p.stable_continuous, p.peak_db, p.peak_hz
        )?;
    }
    if let Some(path) = csv {
        writeln!(out, "responses written to {}", path.display())?;
    }
    Ok(())
}

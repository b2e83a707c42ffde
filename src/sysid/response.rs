//! Frequency responses: parametric ([`freqz`] for a [`DiscreteTf`], [`freqs`] for a
//! [`ContinuousTf`]), nonparametric H1 / H2 from Welch cross spectra with coherence
//! ([`h1_h2`], and the multiple-input H1 [`h1_multi`]), and the split of the output spectrum
//! by transfer path ([`contributions`]).
//!
//! Frequencies are in Hz throughout (unlike `scipy.signal.freqs`, which takes rad/s).

use super::poly::eval;
use super::tustin::{ContinuousTf, DiscreteTf};
use crate::linalg::solve_complex;
use crate::spectral::{csd_with, welch_with, Complex, Planner, WelchParams};
use crate::{Error, Result};
use serde::Serialize;
use std::f64::consts::TAU;

/// A complex frequency response on a grid of frequencies.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrequencyResponse {
    /// Frequencies, Hz.
    pub frequencies: Vec<f64>,
    /// H at each frequency (output unit per input unit).
    #[serde(skip)]
    pub values: Vec<Complex<f64>>,
}

impl FrequencyResponse {
    /// 20 log₁₀ |H|, dB.
    pub fn magnitude_db(&self) -> Vec<f64> {
        self.values
            .iter()
            .map(|h| 20.0 * h.norm().log10())
            .collect()
    }

    /// arg H, degrees in (−180, 180].
    pub fn phase_deg(&self) -> Vec<f64> {
        self.values.iter().map(|h| h.arg().to_degrees()).collect()
    }

    /// arg H, degrees, unwrapped along the frequency axis (jumps > 180° removed).
    pub fn unwrapped_phase_deg(&self) -> Vec<f64> {
        let mut out: Vec<f64> = Vec::with_capacity(self.values.len());
        for p in self.phase_deg() {
            match out.last() {
                None => out.push(p),
                Some(&prev) => out.push(p - 360.0 * ((p - prev) / 360.0).round()),
            }
        }
        out
    }
}

fn check_freqs(f: &[f64]) -> Result<()> {
    if let Some(v) = f.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
        return Err(Error::invalid(
            "frequencies",
            format!("must be finite and ≥ 0 Hz, got {v}"),
        ));
    }
    Ok(())
}

/// Frequency response of a discrete transfer function, as `scipy.signal.freqz(b, a,
/// worN=f, fs=1/dt)`:
///
/// ```text
/// H(e^{jωT}) = num(z)/den(z),   z = e^{j 2π f T}
/// ```
///
/// For an ARX path ([`super::ArxModel::path`]) this is Bᵢ(e^{−jωT}) e^{−jωT nkᵢ} / A(e^{−jωT}).
///
/// # Errors
/// [`Error::InvalidParameter`] (`frequencies`) for negative or non-finite frequencies.
///
/// # Example
/// ```
/// use gearscope::sysid::{freqz, DiscreteTf};
/// // One-sample delay: |H| = 1, phase −ωT.
/// let h = freqz(&DiscreteTf { num: vec![0.0, 1.0], den: vec![1.0, 0.0], dt: 1e-3 }, &[100.0]).unwrap();
/// assert!((h.values[0].norm() - 1.0).abs() < 1e-15);
/// assert!((h.values[0].arg() + std::f64::consts::TAU * 0.1).abs() < 1e-12);
/// ```
pub fn freqz(tf: &DiscreteTf, frequencies: &[f64]) -> Result<FrequencyResponse> {
    check_freqs(frequencies)?;
    let values = frequencies
        .iter()
        .map(|f| {
            let z = Complex::from_polar(1.0, TAU * f * tf.dt);
            // Evaluate in z⁻¹ (coefficients reversed), dividing by z^deg for both, which
            // keeps |terms| ≤ 1 and equals num(z)/den(z) · z^{deg den − deg num}.
            let zi = z.inv();
            let rev = |p: &[f64]| -> Complex<f64> {
                p.iter().rev().fold(Complex::new(0.0, 0.0), |acc, c| {
                    acc * zi + Complex::new(*c, 0.0)
                })
            };
            // rev(p) = p(z)/z^{deg p}; restore the degree difference.
            let dn = tf.num.len() as i32 - 1;
            let dd = tf.den.len() as i32 - 1;
            rev(&tf.num) / rev(&tf.den) * z.powi(dn - dd)
        })
        .collect();
    Ok(FrequencyResponse {
        frequencies: frequencies.to_vec(),
        values,
    })
}

/// Frequency response of a continuous transfer function, as `scipy.signal.freqs(b, a,
/// worN=2π f)` but with the frequencies in Hz:
///
/// ```text
/// H(jω) = num(jω)/den(jω),   ω = 2π f
/// ```
///
/// # Errors
/// [`Error::InvalidParameter`] (`frequencies`) for negative or non-finite frequencies.
///
/// # Example
/// ```
/// use gearscope::sysid::{freqs, ContinuousTf};
/// // 1/(s + 1) at ω = 1 rad/s: |H| = 1/√2, −45°.
/// let h = freqs(&ContinuousTf { num: vec![1.0], den: vec![1.0, 1.0] }, &[1.0 / std::f64::consts::TAU]).unwrap();
/// assert!((h.magnitude_db()[0] + 3.0103).abs() < 1e-4 && (h.phase_deg()[0] + 45.0).abs() < 1e-12);
/// ```
pub fn freqs(tf: &ContinuousTf, frequencies: &[f64]) -> Result<FrequencyResponse> {
    check_freqs(frequencies)?;
    let values = frequencies
        .iter()
        .map(|f| {
            let s = Complex::new(0.0, TAU * f);
            eval(&tf.num, s) / eval(&tf.den, s)
        })
        .collect();
    Ok(FrequencyResponse {
        frequencies: frequencies.to_vec(),
        values,
    })
}

/// Nonparametric single-input estimates from Welch spectra.
#[derive(Debug, Clone, Serialize)]
pub struct NonparametricResponse {
    /// Frequencies, Hz (Welch bins).
    pub frequencies: Vec<f64>,
    /// H1 = P_uy / P_uu (unbiased by output noise).
    #[serde(skip)]
    pub h1: Vec<Complex<f64>>,
    /// H2 = P_yy / P_yu (unbiased by input noise).
    #[serde(skip)]
    pub h2: Vec<Complex<f64>>,
    /// Magnitude-squared coherence |P_uy|² / (P_uu P_yy) = H1/H2.
    pub coherence: Vec<f64>,
}

fn check_pair(u: &[f64], y: &[f64]) -> Result<()> {
    if u.len() != y.len() {
        return Err(Error::LengthMismatch {
            what: "transfer estimate: output versus input".into(),
            expected: u.len(),
            got: y.len(),
        });
    }
    Ok(())
}

/// H1, H2 and coherence of one input–output pair (MATLAB `tfestimate` 'Estimator','H1'/'H2'
/// and `mscohere`), from [`crate::spectral::csd`] / [`crate::spectral::welch`] with `params`:
///
/// ```text
/// H1 = P_uy / P_uu,   H2 = P_yy / P_yu = P_yy / conj(P_uy),   γ² = |P_uy|² / (P_uu P_yy)
/// ```
///
/// (scipy convention P_uy = E[conj(U) Y].) With other, uncorrelated inputs also driving y
/// their contribution acts as output noise: H1 stays unbiased, γ² drops.
///
/// # Errors
/// As [`crate::spectral::csd`].
///
/// # Example
/// ```
/// use gearscope::sysid::h1_h2;
/// use gearscope::spectral::WelchParams;
/// use gearscope::random::Rng;
/// let mut rng = Rng::new(2);
/// let u: Vec<f64> = (0..8192).map(|_| rng.normal()).collect();
/// let y: Vec<f64> = (0..8192).map(|t| 3.0 * u[t] + if t > 0 { u[t - 1] } else { 0.0 }).collect();
/// let r = h1_h2(&u, &y, 1.0, &WelchParams::new(256)).unwrap();
/// // H(f) = 3 + e^{−j2πf} (fs = 1); the one-sample delay leaks a little within each segment.
/// let f = r.frequencies[10];
/// let want = gearscope::spectral::Complex::from_polar(1.0, -std::f64::consts::TAU * f) + 3.0;
/// assert!((r.h1[10] - want).norm() < 0.05 && r.coherence[10] > 0.99);
/// ```
pub fn h1_h2(u: &[f64], y: &[f64], fs: f64, params: &WelchParams) -> Result<NonparametricResponse> {
    check_pair(u, y)?;
    let mut pl = Planner::new();
    let puy = csd_with(&mut pl, u, y, fs, params)?;
    let puu = welch_with(&mut pl, u, fs, params)?;
    let pyy = welch_with(&mut pl, y, fs, params)?;
    let mut h1 = Vec::with_capacity(puy.values.len());
    let mut h2 = Vec::with_capacity(puy.values.len());
    let mut coh = Vec::with_capacity(puy.values.len());
    for ((c, a), b) in puy.values.iter().zip(&puu.values).zip(&pyy.values) {
        h1.push(c / a);
        h2.push(Complex::new(*b, 0.0) / c.conj());
        coh.push(c.norm_sqr() / (a * b));
    }
    Ok(NonparametricResponse {
        frequencies: puy.frequencies,
        h1,
        h2,
        coherence: coh,
    })
}

/// Multiple-input H1 estimate (Bendat & Piersol, *Random Data*, 4th ed., §7.3), valid for
/// correlated inputs.
#[derive(Debug, Clone, Serialize)]
pub struct MultiInputResponse {
    /// Frequencies, Hz (Welch bins).
    pub frequencies: Vec<f64>,
    /// `h1[i][k]`: path i at bin k.
    #[serde(skip)]
    pub h1: Vec<Vec<Complex<f64>>>,
    /// Ordinary coherence of each input with the output, `coherence[i][k]`.
    pub coherence: Vec<Vec<f64>>,
    /// Multiple coherence of the output with all inputs together.
    pub multiple_coherence: Vec<f64>,
}

/// Multiple-input H1: at each frequency solve the input cross-spectral matrix system
///
/// ```text
/// Σⱼ G_{uᵢuⱼ}(f) Hⱼ(f) = G_{uᵢy}(f)            (G_ab = E[conj(A) B], scipy csd convention)
/// γ²_{y:u}(f) = Re Σᵢ conj(Hᵢ) G_{uᵢy} / G_yy   (multiple coherence)
/// ```
///
/// Unlike per-input H1 (`P_uᵢy/P_uᵢuᵢ`, unbiased only for uncorrelated inputs) this
/// separates paths whose inputs are correlated, as long as G_uu is non-singular.
///
/// # Errors
/// As [`crate::spectral::csd`]; [`Error::InvalidParameter`] (`inputs`) for no input;
/// [`Error::Numerical`] if the input cross-spectral matrix is singular at some bin (e.g.
/// two identical inputs).
///
/// # Example
/// ```
/// use gearscope::sysid::h1_multi;
/// use gearscope::spectral::WelchParams;
/// use gearscope::random::Rng;
/// let mut rng = Rng::new(4);
/// let a: Vec<f64> = (0..16384).map(|_| rng.normal()).collect();
/// let b: Vec<f64> = (0..16384).map(|t| 0.8 * a[t] + rng.normal()).collect(); // correlated
/// let y: Vec<f64> = (0..16384).map(|t| 2.0 * a[t] - b[t]).collect();
/// let r = h1_multi(&[&a, &b], &y, 1.0, &WelchParams::new(128)).unwrap();
/// assert!((r.h1[0][5].re - 2.0).abs() < 1e-9 && (r.h1[1][5].re + 1.0).abs() < 1e-9);
/// ```
pub fn h1_multi(
    inputs: &[&[f64]],
    y: &[f64],
    fs: f64,
    params: &WelchParams,
) -> Result<MultiInputResponse> {
    let m = inputs.len();
    if m == 0 {
        return Err(Error::invalid("inputs", "at least one input is needed"));
    }
    for u in inputs {
        check_pair(u, y)?;
    }
    let mut pl = Planner::new();
    let pyy = welch_with(&mut pl, y, fs, params)?;
    let mut guy = Vec::with_capacity(m);
    let mut guu_diag = Vec::with_capacity(m);
    for u in inputs {
        guy.push(csd_with(&mut pl, u, y, fs, params)?.values);
        guu_diag.push(welch_with(&mut pl, u, fs, params)?.values);
    }
    // Off-diagonal G_{uᵢuⱼ}, i < j; G_{uⱼuᵢ} = conj.
    let mut guu = vec![vec![Vec::new(); m]; m];
    for i in 0..m {
        for j in i + 1..m {
            guu[i][j] = csd_with(&mut pl, inputs[i], inputs[j], fs, params)?.values;
        }
    }
    let nbin = pyy.values.len();
    let mut h1 = vec![vec![Complex::new(0.0, 0.0); nbin]; m];
    let mut mc = vec![0.0; nbin];
    let mut a = vec![Complex::new(0.0, 0.0); m * m];
    let mut b = vec![Complex::new(0.0, 0.0); m];
    for k in 0..nbin {
        for i in 0..m {
            for j in 0..m {
                a[i * m + j] = match i.cmp(&j) {
                    std::cmp::Ordering::Equal => Complex::new(guu_diag[i][k], 0.0),
                    std::cmp::Ordering::Less => guu[i][j][k],
                    std::cmp::Ordering::Greater => guu[j][i][k].conj(),
                };
            }
            b[i] = guy[i][k];
        }
        let x = solve_complex(&a, &b).map_err(|_| Error::Numerical {
            what: "multiple-input H1".into(),
            reason: format!(
                "the input cross-spectral matrix is singular at {} Hz (inputs linearly dependent there)",
                pyy.frequencies[k]
            ),
        })?;
        let mut acc = 0.0;
        for i in 0..m {
            h1[i][k] = x[i];
            acc += (x[i].conj() * b[i]).re;
        }
        mc[k] = acc / pyy.values[k];
    }
    let coherence = (0..m)
        .map(|i| {
            (0..nbin)
                .map(|k| guy[i][k].norm_sqr() / (guu_diag[i][k] * pyy.values[k]))
                .collect()
        })
        .collect();
    Ok(MultiInputResponse {
        frequencies: pyy.frequencies,
        h1,
        coherence,
        multiple_coherence: mc,
    })
}

/// The output spectrum split by transfer path.
#[derive(Debug, Clone, Serialize)]
pub struct Contributions {
    /// Frequencies, Hz (Welch bins).
    pub frequencies: Vec<f64>,
    /// `per_path[i][k] = |Hᵢ(f_k)|² S_uᵢuᵢ(f_k)`, output unit²/Hz (Welch density scaling).
    pub per_path: Vec<Vec<f64>>,
    /// `Σᵢ per_path[i]`: the output PSD the paths explain (for uncorrelated inputs).
    pub total: Vec<f64>,
    /// The measured output PSD S_yy, when the output was given.
    pub output: Option<Vec<f64>>,
}

/// Contribution analysis: each input's spectrum through its path.
///
/// ```text
/// S_yy,i(f) = |Hᵢ(e^{j2πf T})|² S_uᵢuᵢ(f),     S_yy ≈ Σᵢ S_yy,i + S_noise
/// ```
///
/// **Assumption:** the inputs are mutually uncorrelated. Correlated inputs add cross terms
/// 2 Re(conj(Hᵢ) Hⱼ S_uᵢuⱼ) that belong to no single path; the split is then only indicative.
/// `paths[i]` is evaluated at the Welch bin frequencies ([`freqz`]).
///
/// # Errors
/// [`Error::LengthMismatch`] if `paths` and `inputs` differ in number or the signals in
/// length; the errors of [`crate::spectral::welch`].
///
/// # Example
/// ```
/// use gearscope::sysid::{contributions, DiscreteTf};
/// use gearscope::spectral::WelchParams;
/// use gearscope::random::Rng;
/// let mut rng = Rng::new(8);
/// let u: Vec<f64> = (0..8192).map(|_| rng.normal()).collect();
/// let gain2 = DiscreteTf { num: vec![2.0], den: vec![1.0], dt: 1.0 };
/// let c = contributions(&[gain2], &[&u], None, 1.0, &WelchParams::new(256)).unwrap();
/// // White unit noise, one-sided PSD ≈ 2; through a gain of 2: ≈ 8.
/// let mean = c.per_path[0][1..128].iter().sum::<f64>() / 127.0;
/// assert!((mean - 8.0).abs() < 0.5);
/// ```
pub fn contributions(
    paths: &[DiscreteTf],
    inputs: &[&[f64]],
    output: Option<&[f64]>,
    fs: f64,
    params: &WelchParams,
) -> Result<Contributions> {
    if paths.len() != inputs.len() {
        return Err(Error::LengthMismatch {
            what: "contributions: paths versus inputs".into(),
            expected: inputs.len(),
            got: paths.len(),
        });
    }
    if inputs.is_empty() {
        return Err(Error::invalid("inputs", "at least one input is needed"));
    }
    let mut pl = Planner::new();
    let mut per_path = Vec::with_capacity(inputs.len());
    let mut freqs_hz = Vec::new();
    for (p, u) in paths.iter().zip(inputs) {
        if u.len() != inputs[0].len() {
            return Err(Error::LengthMismatch {
                what: "contributions: input lengths".into(),
                expected: inputs[0].len(),
                got: u.len(),
            });
        }
        let s = welch_with(&mut pl, u, fs, params)?;
        let h = freqz(p, &s.frequencies)?;
        per_path.push(
            s.values
                .iter()
                .zip(&h.values)
                .map(|(v, hk)| hk.norm_sqr() * v)
                .collect::<Vec<f64>>(),
        );
        freqs_hz = s.frequencies;
    }
    let total = (0..freqs_hz.len())
        .map(|k| per_path.iter().map(|p| p[k]).sum())
        .collect();
    let output = match output {
        Some(y) => {
            check_pair(inputs[0], y)?;
            Some(welch_with(&mut pl, y, fs, params)?.values)
        }
        None => None,
    };
    Ok(Contributions {
        frequencies: freqs_hz,
        per_path,
        total,
        output,
    })
}

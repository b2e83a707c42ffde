//! Order spectrum ([`order_spectrum`]) and RPM–order map ([`rpm_order_map`]) of an
//! [`AngleSignal`].

use serde::Serialize;

use super::angle::ShaftAngle;
use super::resample::AngleSignal;
use crate::spectral::{
    amplitude_spectrum_padded_owned, amplitude_spectrum_padded_with, is_smooth, AmplitudeScaling,
    Planner, Spectrum, Window,
};
use crate::{Error, Result};

/// Amplitude spectrum of an angle-domain signal over its whole revolutions, on an **order**
/// axis.
///
/// ```text
/// n_rev = ⌊len / samples_per_rev⌋,  x = samples[0 .. n_rev · samples_per_rev]
/// spectrum = amplitude_spectrum(x, fs = samples_per_rev, window, scaling)
/// ```
///
/// The returned [`Spectrum`] is the crate's usual one with the angle taking the place of
/// time: `frequencies` are **orders** (cycles per revolution of the reference shaft),
/// `resolution = 1 / n_rev` orders, `fs = samples_per_rev` (samples/rev), `enbw_hz` the ENBW
/// in orders. Integer orders fall exactly on bins. No detrending. When `n_rev ·
/// samples_per_rev` is not a fast FFT length (prime factors other than 2, 3, 5), the data
/// are zero-padded to the next whole number of revolutions `n_fft` that is: resolution
/// `1/n_fft`, amplitudes still window-corrected over the data (scipy `periodogram` with
/// `nfft`).
///
/// # Errors
/// [`Error::TooShort`] for less than one whole revolution; [`Error::NonFinite`] for a NaN
/// sample.
///
/// # Example
/// ```
/// use gearscope::order::{order_spectrum, AngleSignal};
/// use gearscope::spectral::{AmplitudeScaling, Window};
/// use gearscope::Unit;
/// let spr = 64;
/// let samples = (0..spr * 30)
///     .map(|j| 0.5 * (2.0 * std::f64::consts::PI * 9.0 * j as f64 / spr as f64).sin())
///     .collect();
/// let a = AngleSignal { samples, samples_per_rev: spr, start_rev: 0.0, unit: Unit::G };
/// let s = order_spectrum(&a, Window::Hann, AmplitudeScaling::Peak).unwrap();
/// assert!((s.resolution - 1.0 / 30.0).abs() < 1e-12);
/// assert!((s.value_at(9.0).unwrap() - 0.5).abs() < 1e-9);
/// ```
pub fn order_spectrum(
    signal: &AngleSignal,
    window: Window,
    scaling: AmplitudeScaling,
) -> Result<Spectrum> {
    order_spectrum_with(&mut Planner::new(), signal, window, scaling)
}

/// [`order_spectrum`] with a caller-owned [`Planner`].
///
/// # Errors
/// As [`order_spectrum`].
pub fn order_spectrum_with(
    planner: &mut Planner,
    signal: &AngleSignal,
    window: Window,
    scaling: AmplitudeScaling,
) -> Result<Spectrum> {
    let n_rev = whole_revolutions(signal)?;
    let spr = signal.samples_per_rev;
    let x = &signal.samples[..n_rev * spr];
    let n_fft = order_fft_len(n_rev, spr);
    amplitude_spectrum_padded_with(planner, x, n_fft, spr as f64, window, scaling, 0.0)
}

/// [`order_spectrum_with`] of a signal the caller gives up: its samples are windowed and
/// padded in place, then go to the planner's pool (no copy of the record). The same values,
/// bit for bit. A buffer with capacity for [`order_fft_len`] samples needs no reallocation.
///
/// # Errors
/// As [`order_spectrum`].
pub(crate) fn order_spectrum_owned(
    planner: &mut Planner,
    signal: AngleSignal,
    window: Window,
    scaling: AmplitudeScaling,
) -> Result<Spectrum> {
    let n_rev = match whole_revolutions(&signal) {
        Ok(n) => n,
        Err(e) => {
            planner.recycle_real(signal.samples);
            return Err(e);
        }
    };
    let spr = signal.samples_per_rev;
    let n_fft = order_fft_len(n_rev, spr);
    amplitude_spectrum_padded_owned(
        planner,
        signal.samples,
        n_rev * spr,
        n_fft,
        spr as f64,
        window,
        scaling,
    )
}

/// The whole revolutions of `signal` (≥ 1).
fn whole_revolutions(signal: &AngleSignal) -> Result<usize> {
    let spr = signal.samples_per_rev;
    if spr == 0 {
        return Err(Error::invalid("samples_per_rev", "must be ≥ 1"));
    }
    let n_rev = signal.samples.len() / spr;
    if n_rev == 0 {
        return Err(Error::TooShort {
            analysis: "order spectrum (one whole revolution)".into(),
            needed: spr,
            got: signal.samples.len(),
        });
    }
    Ok(n_rev)
}

/// The FFT length of the order spectrum of `n_rev` revolutions of `spr` samples: zero-padded
/// to a whole number of revolutions with a fast FFT length, so integer orders stay on bins
/// and a prime revolution count does not fall back to a slow FFT. When `spr` itself has a
/// prime factor above 5, no whole number of revolutions is a 5-smooth length: then the next
/// 5-smooth length (integer orders may fall between bins).
pub(crate) fn order_fft_len(n_rev: usize, spr: usize) -> usize {
    if is_smooth(spr, 5) {
        let mut n_fft_rev = n_rev;
        while !is_smooth(n_fft_rev * spr, 5) {
            n_fft_rev += 1;
        }
        n_fft_rev * spr
    } else {
        super::next_fast_len(n_rev * spr)
    }
}

/// Parameters of [`rpm_order_map`].
///
/// | Name | Default | Purpose | Range |
/// |---|---|---|---|
/// | `revs_per_window` | 16 | window length, revolutions (order resolution 1/revs) | ≥ 1 |
/// | `overlap` | 0.5 | fraction of a window shared with the next | [0, 1) |
/// | `window` | Hann | spectral window | [`Window`] |
/// | `scaling` | Peak | amplitude scaling | [`AmplitudeScaling`] |
/// | `max_order` | `None` = samples_per_rev / 2 | highest order kept | > 0 |
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrderMapParams {
    /// Window length in whole revolutions.
    pub revs_per_window: usize,
    /// Overlap fraction between windows.
    pub overlap: f64,
    /// Spectral window.
    pub window: Window,
    /// Amplitude scaling.
    pub scaling: AmplitudeScaling,
    /// Highest order kept (`None`: all, up to samples_per_rev / 2).
    pub max_order: Option<f64>,
}

impl Default for OrderMapParams {
    fn default() -> Self {
        OrderMapParams {
            revs_per_window: 16,
            overlap: 0.5,
            window: Window::Hann,
            scaling: AmplitudeScaling::Peak,
            max_order: None,
        }
    }
}

/// An RPM–order map: one order spectrum per angle window, with the window's mean speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RpmOrderMap {
    /// Order axis (cycles/rev), shared by every row.
    pub orders: Vec<f64>,
    /// Mean speed of each window, r/min: `60 · revs_per_window / (t_end − t_start)`.
    pub rpm: Vec<f64>,
    /// Mid time of each window, s.
    pub times_s: Vec<f64>,
    /// `values[w][k]`: amplitude at `orders[k]` in window `w` (signal unit).
    pub values: Vec<Vec<f64>>,
}

/// RPM–order map of `signal` (resampled with the reference `angle`).
///
/// ```text
/// L = revs_per_window · samples_per_rev,  hop = max(1, round(L (1 − overlap)))
/// window w covers samples [w·hop, w·hop + L):  row w = order_spectrum of that window
/// rpm[w] = 60 · revs_per_window / (θ⁻¹(θ_end) − θ⁻¹(θ_start)),  θ of the window edges
/// ```
///
/// # Errors
/// [`Error::InvalidParameter`] naming `revs_per_window`, `overlap` or `max_order`;
/// [`Error::TooShort`] when the signal is shorter than one window.
///
/// # Example
/// ```
/// use gearscope::order::{rpm_order_map, AngleSignal, OrderMapParams, ShaftAngle};
/// use gearscope::Unit;
/// let spr = 32;
/// let samples = (0..spr * 64)
///     .map(|j| (2.0 * std::f64::consts::PI * 5.0 * j as f64 / spr as f64).cos())
///     .collect();
/// let a = AngleSignal { samples, samples_per_rev: spr, start_rev: 0.0, unit: Unit::G };
/// let sa = ShaftAngle::constant(20.0, 4.0).unwrap();
/// let m = rpm_order_map(&a, &sa, &OrderMapParams::default()).unwrap();
/// assert_eq!(m.rpm.len(), 7); // 64 revs, 16-rev windows, 50 % overlap
/// assert!((m.rpm[3] - 1200.0).abs() < 1e-6);
/// let k = m.orders.iter().position(|&o| o == 5.0).unwrap();
/// assert!((m.values[0][k] - 1.0).abs() < 1e-9);
/// ```
pub fn rpm_order_map(
    signal: &AngleSignal,
    angle: &ShaftAngle,
    params: &OrderMapParams,
) -> Result<RpmOrderMap> {
    if params.revs_per_window == 0 {
        return Err(Error::invalid("revs_per_window", "must be ≥ 1"));
    }
    if !(params.overlap >= 0.0 && params.overlap < 1.0) {
        return Err(Error::invalid(
            "overlap",
            format!("must be in [0, 1), got {}", params.overlap),
        ));
    }
    if let Some(o) = params.max_order {
        if !(o.is_finite() && o > 0.0) {
            return Err(Error::invalid(
                "max_order",
                format!("must be finite and > 0, got {o}"),
            ));
        }
    }
    let spr = signal.samples_per_rev;
    let len = params.revs_per_window * spr;
    if signal.samples.len() < len {
        return Err(Error::TooShort {
            analysis: "RPM–order map (one window)".into(),
            needed: len,
            got: signal.samples.len(),
        });
    }
    let hop = ((len as f64 * (1.0 - params.overlap)).round() as usize).max(1);
    let mut planner = Planner::new();
    let mut map = RpmOrderMap {
        orders: Vec::new(),
        rpm: Vec::new(),
        times_s: Vec::new(),
        values: Vec::new(),
    };
    let mut start = 0;
    while start + len <= signal.samples.len() {
        let part = AngleSignal {
            samples: signal.samples[start..start + len].to_vec(),
            samples_per_rev: spr,
            start_rev: signal.angle_of(start),
            unit: signal.unit,
        };
        let s = order_spectrum_with(&mut planner, &part, params.window, params.scaling)?;
        let keep = match params.max_order {
            Some(o) => s.frequencies.partition_point(|&f| f <= o),
            None => s.len(),
        };
        if map.orders.is_empty() {
            map.orders = s.frequencies[..keep].to_vec();
        }
        let (ta, tb) = (
            angle.time_at(part.start_rev),
            angle.time_at(part.start_rev + params.revs_per_window as f64),
        );
        map.rpm
            .push(60.0 * params.revs_per_window as f64 / (tb - ta).max(f64::MIN_POSITIVE));
        map.times_s.push(0.5 * (ta + tb));
        map.values.push(s.values[..keep].to_vec());
        start += hop;
    }
    Ok(map)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::Unit;

    #[test]
    fn a_prime_density_terminates_and_finds_the_order() {
        // 7 samples per revolution (no 5-smooth multiple): a tone at order 2 over 40
        // revolutions must come out at order 2 within one bin (1/40 order before padding).
        let spr = 7;
        let samples: Vec<f64> = (0..40 * spr)
            .map(|j| (2.0 * std::f64::consts::TAU * j as f64 / spr as f64).cos())
            .collect();
        let x = AngleSignal {
            samples,
            samples_per_rev: spr,
            start_rev: 0.0,
            unit: Unit::Volt,
        };
        let s = order_spectrum_with(
            &mut Planner::new(),
            &x,
            Window::Hann,
            AmplitudeScaling::Peak,
        )
        .unwrap();
        let k = (0..s.len())
            .max_by(|&a, &b| s.values[a].total_cmp(&s.values[b]))
            .unwrap();
        assert!(
            (s.frequencies[k] - 2.0).abs() <= 1.0 / 40.0,
            "{}",
            s.frequencies[k]
        );
    }
}

//! A nominal constant speed (`--rpm`) checked against the record's own healthy lines.
//!
//! Everything the diagnosis computes assumes exact orders: with a constant speed off by ε
//! (an induction motor's slip, a nameplate speed, a rounded log entry) the angle of turn k
//! drifts by k·ε revolutions, so a 60 s record at 1500 r/min and ε = 0.1 % drifts 1.5 turns —
//! the TSAs average out, and every lattice test misses its lines by 1.5·order bins. But a
//! healthy gearbox's strongest lines sit on a lattice fixed by its kinematics, so the record
//! measures its own speed:
//!
//! * a planetary stage with a fixed ring: every line is a multiple of the carrier rate fc
//!   (McFadden & Smith 1985; oracles.md B3), the strongest ones about the mesh harmonics —
//!   the mesh fundamental itself is often weaker than a sideband there, so no single line is
//!   trusted, the comb is;
//! * a parallel stage: the mesh harmonics l·fm.
//!
//! 1. **Comb search.** For input rates f over ±[`SEARCH`] of the nominal, the comb's score
//!    Σ ln⁺(A(o·f) / (10·floor)) over its orders o ([`healthy_comb`]: carrier multiples about
//!    the mesh harmonics for a planetary stage, the mesh harmonics for a parallel one; A the
//!    Hann amplitude spectrum, floor its median over the searched band) is maximised on a
//!    grid fine enough that the highest order moves ¼ bin per step. Positions on the floor
//!    add nothing, however it is coloured; the log makes the score a count of lines more
//!    than a sum of power, so one strong line off the comb (a resonance-amplified sideband,
//!    20 dB over the mesh lines in a simulated xiao2020 set) cannot pull it.
//! 2. **Refinement.** At that rate, each comb order whose bin within ±1 bin is a local
//!    maximum standing [`PROMINENCE`] (20 dB) over its ±60-bin median gives f = f_line / o
//!    (refined frequency, window-kernel fit as in [`crate::spectral::find_peaks`]); these are
//!    combined with weights o²·A² (the inverse variance: a line located to δ bins gives f to
//!    δ·res/o). Lines of the comb agree to a small fraction of a bin, while lines that fell
//!    near a comb position by chance scatter over ±1 bin: only lines within ¼ bin of the
//!    combined estimate count, and at least [`MIN_LINES`] must, else the nominal is kept
//!    (e.g. when the true speed is outside the searched range).
//! 3. **Decision.** The nominal is kept when it puts the highest-order line used within half
//!    a bin of where it is, or when its own comb holds at least half as many consistent
//!    lines as the best rate's (a spectrum rich in lines — a set near parametric resonance —
//!    can line up a few at a wrong rate; a speed truly off by more than a bin at the lowest
//!    orders has none at the nominal): exact speeds, e.g. a simulator's, are not touched.
//!    Otherwise the measured rate replaces it, and the note says so.
//!
//!    A nominal that is a harmonic alias of the true rate (2 or 3 times it, or a half, third
//!    or quarter of it) holds some of the true comb's lines to their precision; it is not
//!    taken as confirmed ([`ALIAS_RATIO`]; the rules and their measurements in the code).
//!    Comb lines closer than [`SEPARATION`] bins are not used.
//! 4. **Wider search.** When no rate within ±[`SEARCH`] holds [`MIN_LINES`] consistent lines,
//!    steps 1–3 run again over ±[`WIDE_SEARCH`] with [`WIDE_MIN_LINES`] needed, and a rate
//!    found there replaces the nominal (the note says so). When neither finds one, the note
//!    says in capitals that the speed is not confirmed: a healthy record given a speed 2–7 %
//!    off (measured on the xiao2020 healthy fixture at 1400, 1470 and 1600 r/min for its
//!    1500) was labelled worn at confidence 1, at 3000 and 20 000 r/min cracked, each with
//!    only a "not checked" note; its lines were there all along.
//!
//! The speed is assumed constant over the record (a varying one needs a tach).

use super::features::{fastest_input_hz, samples_per_rev};
use crate::order::{order_spectrum_with, resample_to_angle_with, ResampleOptions, ShaftAngle};
use crate::spectral::peaks::{is_local_max, peak_at};
use crate::spectral::{amplitude_spectrum_with, AmplitudeScaling, Planner, Spectrum, Window};
use crate::{Result, Signal};

/// Largest relative speed error searched (±2 %: an induction motor's full-load slip is
/// 1–5 % of synchronous speed, a nameplate speed already includes most of it).
pub const SEARCH: f64 = 0.02;

/// Amplitude ratio over its floor a comb line must reach to count (20 dB): over the searched
/// band's median in the comb score, over its ±60-bin median in the refinement.
pub const PROMINENCE: f64 = 10.0;

/// Comb lines that must stand out, and agree, for a measurement.
pub const MIN_LINES: usize = 4;

/// Relative speed error searched when nothing is found within ±[`SEARCH`] (step 4 of the
/// module docs): a nameplate speed with the slip of a lightly loaded motor, a speed read off
/// the wrong shaft of a belt drive, a log rounded to 100 r/min.
pub const WIDE_SEARCH: f64 = 0.10;

/// Consistent comb lines a measurement over ±[`WIDE_SEARCH`] needs: twice [`MIN_LINES`], as
/// the wider search offers a line-rich record five times the rates to line up by chance.
pub const WIDE_MIN_LINES: usize = 2 * MIN_LINES;

/// Largest offset, bins, of a counted line from where the estimated rate puts it.
const CONSISTENT: f64 = 0.25;

/// Fewest bins between two comb lines for either to be used (step 2): a Hann line leaks
/// −31 dB into its neighbour 2.5 bins away and −41 dB 3.5 bins away, and a neighbour 20 dB
/// stronger then pulls the refined frequency by a tenth of a bin or more. Measured: 1 s
/// helicopter records (carrier lines 3.2 bins apart) at 30 dB SNR and the right speed were
/// not confirmed by a single line, though their comb lines stood 40–60 dB over the floor.
pub const SEPARATION: f64 = 4.0;

/// How many times the nominal's consistent comb lines half or a third of it must explain
/// for the nominal to be taken as a harmonic alias of the true rate ([`check_speed`],
/// steps 2–3; measurements in the code): an alias at k times the rate leaves the true rate
/// about k times its lines, a right speed leaves half of it at most 0.6 times (and
/// coincidences between a multistage record's combs 1.14 times) its lines.
pub const ALIAS_RATIO: f64 = 1.5;

/// A constant speed checked against the healthy lines ([`check_speed`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedCheck {
    /// Input-shaft rate to use, Hz.
    pub hz: f64,
    /// The rate the mesh lines give, Hz (`None`: no usable mesh line).
    pub measured_hz: Option<f64>,
    /// Whether `hz` is the measured rate (the nominal was off by more than half a bin).
    pub refined: bool,
    /// Whether the comb was searched for, within ±[`SEARCH`] and ±[`WIDE_SEARCH`], and not
    /// found: the record does not confirm the nominal speed (step 4).
    pub unconfirmed: bool,
    /// Consistent comb lines behind `measured_hz` (0 without a measurement).
    pub lines: usize,
    /// One line for the evidence: what was found and what was used.
    pub note: String,
}

/// A comb of healthy lines of one stage ([`check_speed`]), orders of the input shaft: for a
/// planetary stage (`carrier` = the carrier rate fc, orders) the multiples of fc within
/// ±[`SIDEBANDS`]·fc of the mesh harmonics l·fm, l = 1…[`HARMONICS`] (where the planet-pass
/// sidebands are, McFadden & Smith 1985); for a parallel one the mesh harmonics l·fm.
///
/// ```
/// use gearscope::diagnose::healthy_comb;
/// let c = healthy_comb(30.0, None);
/// assert_eq!((c.len(), c[0], c[1], c[39]), (40, 30.0, 60.0, 1200.0));
/// // fm = 10 fc: each harmonic with its 6 carrier lines either side, 40 × 13 lines.
/// let c = healthy_comb(10.0, Some(1.0));
/// assert_eq!((c.len(), c[0], c[12], c[13]), (520, 4.0, 16.0, 14.0));
/// ```
pub fn healthy_comb(mesh_order: f64, carrier: Option<f64>) -> Vec<f64> {
    if !(mesh_order > 0.0 && mesh_order.is_finite()) {
        return Vec::new();
    }
    let harmonics = (1..=HARMONICS).map(|l| l as f64 * mesh_order);
    match carrier {
        Some(fc) if fc > 0.0 && fc.is_finite() => harmonics
            .flat_map(|h| {
                let k0 = ((h / fc).round() as i64 - SIDEBANDS).max(1);
                (k0..=(h / fc).round() as i64 + SIDEBANDS).map(move |k| k as f64 * fc)
            })
            .collect(),
        _ => harmonics.collect(),
    }
}

/// Mesh harmonics in [`healthy_comb`] (the strongest gear lines are often high harmonics,
/// where the mesh excites a structural resonance: the 15th–18th of stage 2 in the simulated
/// dds rig). [`check_speed`] keeps those below 0.45·fs.
pub const HARMONICS: usize = 40;

/// Carrier lines either side of a mesh harmonic in [`healthy_comb`] (the planet-pass
/// sidebands of up to 12 planets fall within ±N/2).
pub const SIDEBANDS: i64 = 6;

/// Checks the nominal input rate `nominal_hz` (Hz) of `signal` against the comb of healthy
/// lines `comb` (orders of the input shaft, e.g. from [`healthy_comb`]).
///
/// 1. **Comb search**: the rate f within ±[`SEARCH`] of the nominal maximising
///    Σ ln⁺(A(o·f) / (10·floor)) over the comb's orders o (A the Hann amplitude spectrum,
///    floor its median over the searched band), first on a segment of 2¹⁸ samples, then on
///    the whole record, on grids where the highest order moves ¼ bin per step.
/// 2. **Refinement**: comb lines standing [`PROMINENCE`] over their ±60-bin median, refined
///    by the window-kernel fit, combined with weights o²·A²; only lines within ¼ bin of the
///    combined estimate count, and at least [`MIN_LINES`] must.
/// 3. **Decision**: the nominal is kept when it puts the highest-order line used within half
///    a bin of where it is, or when its own comb holds at least half as many consistent
///    lines as the best rate's; otherwise the measured rate is returned with `refined = true`.
///
/// Physical basis: a fixed-ring planetary stage's lines are carrier multiples (McFadden &
/// Smith 1985; oracles.md B3), a parallel stage's strongest are mesh harmonics.
///
/// # Errors
/// Errors of the amplitude spectrum (e.g. NaN samples).
///
/// # Example
/// ```
/// use gearscope::diagnose::{check_speed, healthy_comb};
/// use gearscope::spectral::Planner;
/// use gearscope::{Signal, Unit};
/// // A 30-tooth gear on a shaft at 24.9 Hz, logged as 25 Hz: mesh at 747 Hz, 4 harmonics.
/// let fs = 8192.0;
/// let x: Vec<f64> = (0..8 * 8192)
///     .map(|i| {
///         let t = i as f64 / fs;
///         (1..=4).map(|h| (std::f64::consts::TAU * h as f64 * 747.0 * t).sin() / h as f64).sum()
///     })
///     .collect();
/// let s = Signal::new(x, fs, Unit::MetrePerSecondSquared).unwrap();
/// let c = check_speed(&mut Planner::new(), &s, 25.0, &healthy_comb(30.0, None)).unwrap();
/// assert!(c.refined);
/// assert!((c.hz - 24.9).abs() < 1e-5, "{}", c.hz);
/// ```
pub fn check_speed(
    planner: &mut Planner,
    signal: &Signal,
    nominal_hz: f64,
    comb: &[f64],
) -> Result<SpeedCheck> {
    let (near, searched) = check_within(planner, signal, nominal_hz, comb, SEARCH, MIN_LINES)?;
    if near.measured_hz.is_some() || !searched {
        return Ok(near);
    }
    // Nothing within ±SEARCH: the given speed may be further off (step 4).
    let (wide, _) = check_within(
        planner,
        signal,
        nominal_hz,
        comb,
        WIDE_SEARCH,
        WIDE_MIN_LINES,
    )?;
    if wide.measured_hz.is_some() {
        return Ok(SpeedCheck {
            note: format!(
                "{} (found by the ±{:.0} % search; the ±{:.0} % one found fewer than \
                 {MIN_LINES} consistent lines)",
                wide.note,
                100.0 * WIDE_SEARCH,
                100.0 * SEARCH
            ),
            ..wide
        });
    }
    Ok(SpeedCheck {
        unconfirmed: true,
        note: format!(
            "NOT CONFIRMED: fewer than {MIN_LINES} healthy lines stand 20 dB over their floor \
             at one rate within ±{:.0} % of it, nor {WIDE_MIN_LINES} within ±{:.0} % (lines \
             that make it twice or three times a slower rate, or a fraction of a faster one, \
             do not count); every TSA and fault-lattice test assumes this speed, so with a \
             wrong one the label means nothing",
            100.0 * SEARCH,
            100.0 * WIDE_SEARCH
        ),
        ..near
    })
}

/// Steps 1–3 of [`check_speed`] over ±`search` of the nominal, with `min_lines` consistent
/// lines needed for a measurement; `true` beside the result when the search ran and found
/// too few lines (a wider one may find them), `false` when there was nothing to search
/// (too few comb orders below 0.45·fs, a record under 4096 samples) or it found a rate.
fn check_within(
    planner: &mut Planner,
    signal: &Signal,
    nominal_hz: f64,
    comb: &[f64],
    search: f64,
    min_lines: usize,
) -> Result<(SpeedCheck, bool)> {
    let keep = |note: String| SpeedCheck {
        hz: nominal_hz,
        measured_hz: None,
        refined: false,
        unconfirmed: false,
        lines: 0,
        note,
    };
    let not_enough = || {
        format!(
            "not checked: fewer than {min_lines} healthy lines stand 20 dB over their floor \
             at one rate within ±{:.0} %",
            100.0 * search
        )
    };
    let fmax = 0.45 * signal.fs();
    let orders = comb_orders(comb, |o| o * nominal_hz * (1.0 + search) < fmax);
    // Lines closer than SEPARATION bins leak into each other's refined frequency: those
    // orders cannot be located to ¼ bin at this record length (step 2).
    let res = signal.fs() / signal.len() as f64;
    let resolved = separated(&orders, |o, p| {
        (o - p).abs() * nominal_hz >= SEPARATION * res
    });
    if resolved.len() < min_lines && orders.len() >= min_lines && signal.len() >= 4096 {
        let spacing = orders
            .windows(2)
            .map(|w| (w[1] - w[0]) * nominal_hz)
            .fold(f64::INFINITY, f64::min);
        return Ok((
            keep(format!(
                "not checked: the healthy lines are {:.2} bins apart at this record's \
                 resolution ({} Hz), closer than the {SEPARATION} bins that keep each one's \
                 frequency its own; a record of ≥ {:.1} s separates them",
                spacing / res,
                crate::text::decimal(res),
                SEPARATION / spacing
            )),
            false,
        ));
    }
    let orders = resolved;
    if orders.len() < min_lines || signal.len() < 4096 {
        return Ok((keep("not checked against the healthy lines".into()), false));
    }
    let spectrum = |planner: &mut Planner, x: &[f64]| {
        amplitude_spectrum_with(
            planner,
            x,
            signal.fs(),
            Window::Hann,
            AmplitudeScaling::Peak,
        )
    };
    let omax = orders[orders.len() - 1];
    let (f_lo, f_hi) = (nominal_hz * (1.0 - search), nominal_hz * (1.0 + search));
    // 1. Comb search, first on a segment of at most SEGMENT samples (coarse grid of 1 bin at
    // the highest order, each position the best of ±1 bin, then ¼ bin), then on the whole
    // record about that rate (¼ bin of its finer resolution).
    let x = signal.samples();
    let seg = &x[..x.len().min(SEGMENT)];
    let short_spec = spectrum(planner, seg)?;
    let short = Scores::new(&short_spec, &orders, f_lo, f_hi);
    let r1 = short.res / omax;
    let Some(f1) = short
        .argmax(
            &orders,
            f_lo,
            r1,
            ((f_hi - f_lo) / r1).ceil() as usize,
            true,
        )
        .and_then(|f| short.argmax(&orders, f - 2.0 * r1, r1 / 4.0, 16, false))
    else {
        return Ok((keep(not_enough()), true));
    };
    let spec = if seg.len() < x.len() {
        spectrum(planner, x)?
    } else {
        short_spec
    };
    let res = spec.resolution;
    let on_comb = |rate: f64| -> Vec<(f64, f64, f64)> {
        comb_lines(&spec, &orders, rate)
            .into_iter()
            .filter(|(o, f, _)| (f - o * rate).abs() <= CONSISTENT * res)
            .collect()
    };
    // A comb at twice or three times the true rate lands on the true comb's every second or
    // third line, to its precision, so the true rate explains k times as many: the nominal
    // is such an alias when half or a third of it explains ALIAS_RATIO times its lines.
    // Measured (consistent lines at f, at f/2, at f/3): the healthy xiao2020 fixture, 1500
    // r/min, given 3000: 6, 21; given 4500: 7, 5, 13 (before this test 4500 was "confirmed"
    // and the record labelled cracked). Right speeds: xiao2020 700 r/min 79, 45, 22; dds
    // 1800 r/min 30, 20, 11; helicopter 1200 r/min 14, 7, 3; a 1 s dds record at 5 dB
    // 7, 8 (coincidences between its three stages' combs).
    //
    // A comb at a half, third or quarter of the true rate holds the true comb whole: a
    // nominal f/k finds its lines only at orders o whose o/k is a comb order (o·f/k =
    // (o/k)·f). So the nominal is such an alias when every one of at least WIDE_MIN_LINES
    // consistent lines has o/k on the comb; at a right speed each line does so by chance
    // about once in two or less (o/2 = (m/2)·fc needs m even), all 8 once in ≥ 256.
    // Measured: the fixture given 750, 500 and 375 r/min holds 26, 18 and 10 such lines,
    // every one an alias line. (A count-based form, "k times the rate explains more lines",
    // failed on right speeds: the comb at 2f reaches ±12 carrier orders about the even mesh
    // harmonics, the comb at f only ±6, and 1 s records of a misaligned xiao2020 set and a
    // cracked planet were left unconfirmed.)
    let mut whole: Vec<f64> = comb.to_vec(); // the comb before the band and separation cuts
    whole.sort_by(f64::total_cmp);
    let on_comb_order = |o: f64| {
        let i = whole.partition_point(|p| *p < o);
        [i.wrapping_sub(1), i]
            .iter()
            .filter_map(|&j| whole.get(j))
            .any(|p| (p - o).abs() <= 1e-9 * o.abs().max(1.0))
    };
    // The comb at nominal/k is as dense as k times the nominal's: it is read only where its
    // lines are SEPARATION bins apart (a 1 s record of a misaligned xiao2020 set at its
    // right 1000 r/min, its dense spectrum read on a comb 2.4 bins apart, put 16 lines
    // within ¼ bin of it by chance), and it must explain WIDE_MIN_LINES lines the nominal's
    // comb does not (o/k off the comb: measured 16 and 11 for the fixture given 3000 and
    // 4500 r/min; 5 for a cracked planet's 1 s record at its right 1800 r/min).
    let min_gap = orders
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    // `lines`: the nominal's own consistent lines (`on_comb(nominal_hz)`).
    let nominal_is_alias = |lines: &[(f64, f64, f64)]| {
        let n = lines.len();
        let fast = [2.0, 3.0].iter().any(|k| {
            if min_gap * nominal_hz / k < SEPARATION * res {
                return false;
            }
            let slower = on_comb(nominal_hz / k);
            let unexplained = slower
                .iter()
                .filter(|(o, _, _)| !on_comb_order(o / k))
                .count();
            slower.len() as f64 >= ALIAS_RATIO * n as f64 && unexplained >= WIDE_MIN_LINES
        });
        fast || (n >= WIDE_MIN_LINES
            && [2.0, 3.0]
                .iter()
                .any(|k| lines.iter().all(|(o, _, _)| on_comb_order(o / k))))
    };
    let coarse = if seg.len() < x.len() {
        let full = Scores::new(&spec, &orders, f_lo, f_hi);
        let r = res / omax / 4.0;
        let n = (4.0 * r1 / r).ceil() as usize;
        match full.argmax(&orders, f1 - 2.0 * r1, r, n, false) {
            Some(f) => f,
            None => return Ok((keep(not_enough()), true)),
        }
    } else {
        f1
    };
    // 2. Refinement from the comb lines that stand out at that rate.
    let cand = comb_lines(&spec, &orders, coarse);
    if cand.len() < min_lines {
        // The score's best rate can be another structure's (a rattling set's lines off the
        // comb); the nominal is the likeliest rate a priori, so its own comb is read too.
        let at_nominal = on_comb(nominal_hz);
        if at_nominal.len() < min_lines || nominal_is_alias(&at_nominal) {
            return Ok((keep(not_enough()), true));
        }
        let c = SpeedCheck {
            measured_hz: Some(weighted_rate(&at_nominal)),
            lines: at_nominal.len(),
            ..keep(format!(
                "{} healthy lines agree with it (the comb search's best rate within ±{:.0} % \
                 held fewer)",
                at_nominal.len(),
                100.0 * search
            ))
        };
        return Ok((c, false));
    }
    let hz = weighted_rate(&cand);
    let lines = cand.len();
    let top = cand.iter().map(|c| c.0).fold(0.0, f64::max);
    // 3. The nominal rate stands if its own comb holds at least half as many lines (a
    // speed truly off by more than a bin at the low orders has none there): a spectrum
    // rich in lines can line up a few of them at a wrong rate as well.
    let nominal_lines = on_comb(nominal_hz);
    let at_nominal = nominal_lines.len();
    if at_nominal >= min_lines && nominal_is_alias(&nominal_lines) {
        return Ok((keep(not_enough()), true));
    }
    if at_nominal >= min_lines && 2 * at_nominal >= lines {
        let c = SpeedCheck {
            measured_hz: Some(hz),
            lines: at_nominal,
            ..keep(format!(
                "{at_nominal} healthy lines agree with it (the best rate within ±{:.0} %, \
                 {:.6} Hz, holds {lines})",
                100.0 * search,
                hz
            ))
        };
        return Ok((c, false));
    }
    let off_bins = (hz - nominal_hz).abs() * top / res;
    if off_bins <= 0.5 {
        let c = SpeedCheck {
            measured_hz: Some(hz),
            lines,
            ..keep(format!(
                "{lines} healthy lines agree with it ({off_bins:.2} bins at order {top:.2})"
            ))
        };
        return Ok((c, false));
    }
    let c = SpeedCheck {
        hz,
        measured_hz: Some(hz),
        refined: true,
        unconfirmed: false,
        lines,
        note: format!(
            "measured from {lines} healthy lines (up to order {top:.2}): {:.3} r/min, the given \
             speed off by {:+.3} %",
            hz * 60.0,
            100.0 * (nominal_hz / hz - 1.0)
        ),
    };
    Ok((c, false))
}

/// The comb lines about `rate` (Hz) that stand out ([`check_speed`], step 2), each as
/// (order, refined frequency Hz, weight o²·A²), less those more than ¼ bin from the
/// weighted estimate they give: lines of the comb agree on one rate to a small fraction of
/// a bin, lines that merely fell within a bin of a comb position scatter over ±1 bin.
fn comb_lines(spec: &Spectrum, orders: &[f64], rate: f64) -> Vec<(f64, f64, f64)> {
    let res = spec.resolution;
    let mut cand: Vec<(f64, f64, f64)> = Vec::new();
    for &o in orders {
        let c = ((o * rate - spec.frequencies[0]) / res).round();
        if c < 61.0 || c as usize + 61 >= spec.len() {
            continue;
        }
        let c = c as usize;
        let k = (c - 1..=c + 1)
            .max_by(|&i, &j| spec.values[i].total_cmp(&spec.values[j]))
            .expect("3 bins");
        let floor = median(&mut spec.values[c - 60..=c + 60].to_vec());
        let a = spec.values[k];
        if a >= PROMINENCE * floor && is_local_max(spec, k) {
            cand.push((o, peak_at(spec, k).frequency, (o * a).powi(2)));
        }
    }
    if cand.is_empty() {
        return cand;
    }
    let first = weighted_rate(&cand);
    cand.retain(|(o, f, _)| (f - o * first).abs() <= CONSISTENT * res);
    cand
}

/// The healthy comb lines standing out in the order spectrum of the first 2¹⁸ samples of
/// `signal` resampled on `angle` (the shaft angle of a tach): step 2 of [`check_speed`] in
/// orders of the input shaft, where a run-up's lines stay lines (in a spectrum in Hz a speed
/// varying by more than a bin smears them). `comb` in input orders ([`healthy_comb`]); the
/// orders used lie below 0.45·fs at the record's fastest speed and [`SEPARATION`] bins apart.
///
/// Returns `None` when fewer than [`MIN_LINES`] comb orders can be tested (a record too short
/// for the ±60-bin floors), else the count of consistent lines standing [`PROMINENCE`]
/// (20 dB) over their floor: [`MIN_LINES`] or more confirm that the record shows the gearbox
/// turning at the tach's speed; white noise holds none (a line 20 dB over the median of a
/// Rayleigh floor comes by chance with p = 2^−100).
///
/// # Errors
/// Errors of the order tracking and the spectrum (e.g. NaN samples).
///
/// # Example
/// ```
/// use gearscope::diagnose::{healthy_comb, order_comb_lines};
/// use gearscope::order::ShaftAngle;
/// use gearscope::spectral::Planner;
/// use gearscope::{Signal, Unit};
/// // A 30-tooth gear run up from 20 to 30 r/s over 8 s: θ(t) = 20t + 0.625t² revolutions.
/// let fs = 8192.0;
/// let theta = |t: f64| 20.0 * t + 0.625 * t * t;
/// let x: Vec<f64> = (0..8 * 8192)
///     .map(|i| {
///         let th = theta(i as f64 / fs);
///         (1..=4).map(|h| (std::f64::consts::TAU * 30.0 * h as f64 * th).sin()).sum()
///     })
///     .collect();
/// let s = Signal::new(x, fs, Unit::MetrePerSecondSquared).unwrap();
/// // Its speed profile, 20 + 1.25t r/s (the trapezoid rule integrates it exactly).
/// let times: Vec<f64> = (0..=8 * 64).map(|i| i as f64 / 64.0).collect();
/// let hz: Vec<f64> = times.iter().map(|&t| 20.0 + 1.25 * t).collect();
/// let angle = ShaftAngle::from_speed_profile(&times, &hz).unwrap();
/// let n = order_comb_lines(&mut Planner::new(), &s, &angle, &healthy_comb(30.0, None));
/// assert_eq!(n.unwrap(), Some(4)); // the four mesh harmonics, 30…120 orders
/// ```
pub fn order_comb_lines(
    planner: &mut Planner,
    signal: &Signal,
    angle: &ShaftAngle,
    comb: &[f64],
) -> Result<Option<usize>> {
    let owned;
    let head = if signal.len() <= SEGMENT {
        signal
    } else {
        owned = Signal::named(
            signal.name(),
            signal.samples()[..SEGMENT].to_vec(),
            signal.fs(),
            signal.unit(),
        )?;
        &owned
    };
    let max_hz = fastest_input_hz(head, angle);
    if !(max_hz.is_finite() && max_hz > 0.0) {
        return Ok(None);
    }
    let spr = samples_per_rev(head.fs(), max_hz);
    let x = resample_to_angle_with(planner, head, angle, spr, &ResampleOptions::default())?;
    if x.samples.len() < 2 * spr {
        return Ok(None);
    }
    let spec = order_spectrum_with(planner, &x, Window::Hann, AmplitudeScaling::Peak)?;
    let res = spec.resolution;
    let top = (0.45 * head.fs() / max_hz).min(0.45 * spr as f64);
    let orders = comb_orders(comb, |o| o < top);
    let testable: Vec<f64> = separated(&orders, |o, p| (o - p).abs() >= SEPARATION * res)
        .into_iter()
        .filter(|o| {
            let c = ((o - spec.frequencies[0]) / res).round();
            c >= 61.0 && (c as usize) + 61 < spec.len()
        })
        .collect();
    if testable.len() < MIN_LINES {
        return Ok(None);
    }
    Ok(Some(comb_lines(&spec, &testable, 1.0).len()))
}

/// The finite positive orders of `comb` that `keep` accepts, sorted, duplicates (to 1e-9
/// relative) dropped.
fn comb_orders(comb: &[f64], keep: impl Fn(f64) -> bool) -> Vec<f64> {
    let mut orders: Vec<f64> = comb
        .iter()
        .copied()
        .filter(|&o| o.is_finite() && o > 0.0 && keep(o))
        .collect();
    orders.sort_by(f64::total_cmp);
    orders.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * *b);
    orders
}

/// The orders of sorted `orders` that are `apart` from both neighbours ([`SEPARATION`]).
fn separated(orders: &[f64], apart: impl Fn(f64, f64) -> bool) -> Vec<f64> {
    (0..orders.len())
        .filter(|&i| {
            (i == 0 || apart(orders[i], orders[i - 1]))
                && (i + 1 == orders.len() || apart(orders[i], orders[i + 1]))
        })
        .map(|i| orders[i])
        .collect()
}

/// Σ w·f/o / Σ w over comb lines (order o, frequency f, weight w): the rate they give, Hz.
fn weighted_rate(lines: &[(f64, f64, f64)]) -> f64 {
    let (n, d) = lines
        .iter()
        .fold((0.0, 0.0), |(n, d), (o, f, w)| (n + w * f / o, d + w));
    n / d
}

/// Samples of the segment the comb search starts on (2¹⁸: 5.1 s at 51.2 kHz).
const SEGMENT: usize = 1 << 18;

/// The comb score's per-bin terms ln⁺(A / (10·floor)) over the searched band of a spectrum
/// ([`check_speed`], step 1), for the grid search.
struct Scores {
    /// ln⁺ terms of bins `b0..b0 + table.len()`.
    table: Vec<f64>,
    /// `wide[j + 1]`: the largest term of bins `j − 1 ..= j + 1` (0 outside the band), for
    /// `j = −1 ..= table.len()`: the coarse search's term in one lookup instead of three.
    wide: Vec<f64>,
    b0: usize,
    f0: f64,
    res: f64,
}

impl Scores {
    fn new(spec: &Spectrum, orders: &[f64], f_lo: f64, f_hi: f64) -> Scores {
        let res = spec.resolution;
        let (b0, b1) = spec.band_indices(
            orders[0] * f_lo - 2.0 * res,
            orders[orders.len() - 1] * f_hi + 2.0 * res,
        );
        let band = &spec.values[b0..b1];
        let mut sample: Vec<f64> = band
            .iter()
            .step_by(band.len().div_ceil(65_536).max(1))
            .copied()
            .collect();
        let ln_min = (PROMINENCE * median(&mut sample)).ln();
        let table: Vec<f64> = band
            .iter()
            .map(|v| (v.max(f64::MIN_POSITIVE).ln() - ln_min).max(0.0))
            .collect();
        let term = |i: usize| table.get(i.wrapping_sub(2)).copied().unwrap_or(0.0);
        let wide = (0..table.len() + 2)
            .map(|j| term(j).max(term(j + 1)).max(term(j + 2)))
            .collect();
        Scores {
            table,
            wide,
            b0,
            f0: spec.frequencies[0],
            res,
        }
    }

    /// The term of the bin nearest `f` (with `wide`, the largest of it and its neighbours).
    fn at(&self, f: f64, wide: bool) -> f64 {
        let k = ((f - self.f0) / self.res).round() as i64 - self.b0 as i64;
        let (t, j) = match wide {
            true => (&self.wide, k + 1),
            false => (&self.table, k),
        };
        usize::try_from(j)
            .ok()
            .and_then(|j| t.get(j))
            .copied()
            .unwrap_or(0.0)
    }

    /// The rate of `from + i·step`, i = 0…n, with the highest comb score.
    fn argmax(&self, orders: &[f64], from: f64, step: f64, n: usize, wide: bool) -> Option<f64> {
        (0..=n)
            .map(|i| from + i as f64 * step)
            .map(|f| (f, orders.iter().map(|o| self.at(o * f, wide)).sum::<f64>()))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(f, _)| f)
    }
}

fn median(v: &mut [f64]) -> f64 {
    super::nonsync::median(v).max(f64::MIN_POSITIVE)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::Rng;
    use crate::Unit;

    /// White noise has no comb: the nominal is kept and nothing is claimed measured.
    #[test]
    fn white_noise_keeps_the_nominal() {
        let mut rng = Rng::new(3);
        let x: Vec<f64> = (0..1 << 16).map(|_| rng.normal()).collect();
        let s = Signal::new(x, 8192.0, Unit::MetrePerSecondSquared).unwrap();
        let c = check_speed(&mut Planner::new(), &s, 25.0, &healthy_comb(30.0, None)).unwrap();
        assert_eq!(
            (c.hz, c.refined, c.measured_hz),
            (25.0, false, None),
            "{c:?}"
        );
    }

    /// A strong line off the comb does not pull it: a planetary comb (fc = 0.25, fm = 20
    /// orders) at 24.8 Hz with its lines at fm and fm ± fc, 2fm ± fc, … plus one line 30 dB
    /// stronger 1 % above 3·fm + fc at the true rate (where the 3fm + fc comb position lands
    /// for a rate 1 % too high).
    #[test]
    fn one_strong_line_off_the_comb_does_not_pull_the_rate() {
        let (fs, f) = (8192.0, 24.8);
        let mut rng = Rng::new(4);
        let mut lines: Vec<(f64, f64)> = Vec::new();
        for l in 1..=5 {
            for k in -2..=2 {
                lines.push(((20.0 * l as f64 + 0.25 * k as f64) * f, 0.1));
            }
        }
        lines.push((1.01 * (60.25 * f), 3.0));
        let x: Vec<f64> = (0..1 << 16)
            .map(|i| {
                let t = i as f64 / fs;
                lines
                    .iter()
                    .map(|(fr, a)| a * (std::f64::consts::TAU * fr * t).sin())
                    .sum::<f64>()
                    + 0.01 * rng.normal()
            })
            .collect();
        let s = Signal::new(x, fs, Unit::MetrePerSecondSquared).unwrap();
        let c = check_speed(
            &mut Planner::new(),
            &s,
            25.0,
            &healthy_comb(20.0, Some(0.25)),
        )
        .unwrap();
        assert!(c.refined && (c.hz / f - 1.0).abs() < 1e-6, "{c:?}");
    }

    /// Carrier lines 3 bins apart (fc = 0.12 orders at 25 Hz = 3 Hz, a 1 s record at
    /// fs = 8192 Hz: resolution 1 Hz) cannot each be located to ¼ bin ([`SEPARATION`]):
    /// the check says so and how long a record would do (4 bins / 3 Hz = 1.33 s), rather
    /// than that the speed is not confirmed; 2 s of the same comb is checked.
    #[test]
    fn carrier_lines_closer_than_the_separation_are_not_used() {
        let (fs, f) = (8192.0, 25.0);
        let record = |n: usize| {
            let mut rng = Rng::new(6);
            let x: Vec<f64> = (0..n)
                .map(|i| {
                    let t = i as f64 / fs;
                    // Carrier multiples about each mesh harmonic (the planet-pass lines).
                    (1..=5)
                        .flat_map(|l| {
                            let m = (20.0 * l as f64 / 0.12).round();
                            (-2..=2).map(move |k| 0.12 * (m + k as f64))
                        })
                        .map(|o| 0.1 * (std::f64::consts::TAU * o * f * t).sin())
                        .sum::<f64>()
                        + 0.01 * rng.normal()
                })
                .collect();
            Signal::new(x, fs, Unit::MetrePerSecondSquared).unwrap()
        };
        let comb = healthy_comb(20.0, Some(0.12));
        let short = check_speed(&mut Planner::new(), &record(8192), f, &comb).unwrap();
        assert!(!short.unconfirmed && short.hz == f, "{short:?}");
        assert!(
            short.note.contains("3.00 bins apart") && short.note.contains("≥ 1.3 s"),
            "{}",
            short.note
        );
        let long = check_speed(&mut Planner::new(), &record(2 * 8192), f, &comb).unwrap();
        assert!(long.measured_hz.is_some() && long.hz == f, "{long:?}");
    }
}

//! [`Indicators`]: every condition indicator of one gear's TSA in one pass, and the
//! [`RunEnsemble`] that carries the NA4/NB4 baselines from record to record.

use serde::{Deserialize, Serialize};

use super::baseline::{na4, nb4, Na4Baseline};
use super::gear::{default_nb4_half_width, energy_ratio, fm0, nb4_envelope_with};
use super::moments::{crest_factor, fm4, kurtosis, m6a, m8a, peak, rms};
use crate::spectral::Planner;
use crate::tsa::{gear_signals_with, GearSignalParams, GearSignals};
use crate::Result;

/// Parameters of [`Indicators`].
///
/// | Name | Default | Purpose | Range |
/// |---|---|---|---|
/// | `gear` | — | mesh teeth, shaft orders, sidebands ([`GearSignalParams`]) | see there |
/// | `nb4_half_width` | ⌊Z/2⌋ | NB4 band half-width, orders | ≥ 1 |
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IndicatorParams {
    /// How to split the TSA into regular / residual / difference signals.
    pub gear: GearSignalParams,
    /// NB4 band half-width in orders; `None` = ⌊Z/2⌋.
    pub nb4_half_width: Option<usize>,
}

impl IndicatorParams {
    /// Defaults for a gear of `mesh_teeth` teeth.
    pub fn new(mesh_teeth: u32) -> Self {
        IndicatorParams {
            gear: GearSignalParams::new(mesh_teeth),
            nb4_half_width: None,
        }
    }
}

/// The condition indicators of one gear's TSA (dimensionless unless stated).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Indicators {
    /// RMS of the TSA, in its unit.
    pub rms: f64,
    /// Peak |TSA|, in its unit.
    pub peak: f64,
    /// Crest factor of the TSA.
    pub crest_factor: f64,
    /// Kurtosis of the TSA (non-excess).
    pub kurtosis: f64,
    /// FM0.
    pub fm0: f64,
    /// FM4 (kurtosis of the difference signal).
    pub fm4: f64,
    /// M6A.
    pub m6a: f64,
    /// M8A.
    pub m8a: f64,
    /// NA4 against the given residual baseline.
    pub na4: f64,
    /// NB4 against the given envelope baseline.
    pub nb4: f64,
    /// Energy ratio RMS(difference) / RMS(regular).
    pub energy_ratio: f64,
}

impl Indicators {
    /// All indicators of `tsa` (one revolution of the gear's shaft), with NA4 and NB4 against
    /// the given baselines (see [`RunEnsemble`] for the run-ensemble use).
    ///
    /// # Errors
    /// Those of [`gear_signals`](crate::tsa::gear_signals), [`fm0`], [`kurtosis`], [`na4`] and
    /// [`nb4`] (e.g. an empty baseline or a TSA whose difference signal is exactly zero).
    pub fn compute(
        planner: &mut Planner,
        tsa: &[f64],
        params: &IndicatorParams,
        residual_baseline: &Na4Baseline,
        envelope_baseline: &Na4Baseline,
    ) -> Result<Indicators> {
        let g = gear_signals_with(planner, tsa, &params.gear)?;
        let env = envelope(planner, tsa, params)?;
        Self::from_parts(tsa, &g, &env, residual_baseline, envelope_baseline)
    }

    fn from_parts(
        tsa: &[f64],
        g: &GearSignals,
        env: &[f64],
        rb: &Na4Baseline,
        eb: &Na4Baseline,
    ) -> Result<Indicators> {
        Ok(Indicators {
            rms: rms(tsa)?,
            peak: peak(tsa)?,
            crest_factor: crest_factor(tsa)?,
            kurtosis: kurtosis(tsa)?,
            fm0: fm0(tsa, &g.mesh_amplitudes)?,
            fm4: fm4(&g.difference)?,
            m6a: m6a(&g.difference)?,
            m8a: m8a(&g.difference)?,
            na4: na4(&g.residual, rb)?,
            nb4: nb4(env, eb)?,
            energy_ratio: energy_ratio(&g.difference, &g.regular)?,
        })
    }
}

fn envelope(planner: &mut Planner, tsa: &[f64], p: &IndicatorParams) -> Result<Vec<f64>> {
    let hw = p
        .nb4_half_width
        .unwrap_or_else(|| default_nb4_half_width(p.gear.mesh_teeth));
    nb4_envelope_with(planner, tsa, &p.gear, hw)
}

/// The run ensemble of Zakrajsek (1993): the residual and envelope variances of every record
/// so far, which normalise NA4 and NB4.
///
/// ```text
/// record j:  add v_j(residual), v_j(envelope);  NA4_j = m4(r_j) / v̄²,  v̄ over records 1 … j
/// ```
///
/// For Decker's NA4* (frozen healthy baseline) call [`RunEnsemble::add`] on the healthy records
/// only, then [`RunEnsemble::indicators`] on later ones.
///
/// ```
/// use gearscope::indicators::{IndicatorParams, RunEnsemble};
/// use gearscope::random::Rng;
/// use std::f64::consts::PI;
/// let (m, z) = (256, 20);
/// let mut rng = Rng::new(3);
/// let mut run = RunEnsemble::new();
/// let p = IndicatorParams::new(z);
/// for _ in 0..3 {
///     let tsa: Vec<f64> = (0..m)
///         .map(|j| (2.0 * PI * z as f64 * j as f64 / m as f64).cos() + 0.1 * rng.normal())
///         .collect();
///     let ind = run.record(&tsa, &p).unwrap();
///     assert!((ind.fm4 - 3.0).abs() < 5.0 * (24.0 / m as f64).sqrt());
/// }
/// assert_eq!(run.residual.records(), 3);
/// ```
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RunEnsemble {
    /// Residual-signal variances (NA4).
    pub residual: Na4Baseline,
    /// Mesh-band envelope variances (NB4).
    pub envelope: Na4Baseline,
    #[serde(skip)]
    planner: PlannerSlot,
}

#[derive(Debug, Default)]
struct PlannerSlot(Option<Planner>);

impl Clone for PlannerSlot {
    fn clone(&self) -> Self {
        PlannerSlot(None)
    }
}

impl PartialEq for PlannerSlot {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl RunEnsemble {
    /// An empty ensemble.
    pub fn new() -> Self {
        Self::default()
    }

    fn planner(&mut self) -> &mut Planner {
        self.planner
            .0
            .get_or_insert_with(|| Planner::with_threads(1))
    }

    /// Adds one record (a TSA) to both baselines without computing indicators.
    ///
    /// # Errors
    /// As [`gear_signals`](crate::tsa::gear_signals).
    pub fn add(&mut self, tsa: &[f64], params: &IndicatorParams) -> Result<()> {
        let mut planner =
            std::mem::take(&mut self.planner.0).unwrap_or_else(|| Planner::with_threads(1));
        let g = gear_signals_with(&mut planner, tsa, &params.gear)?;
        let env = envelope(&mut planner, tsa, params)?;
        self.planner.0 = Some(planner);
        self.residual.add(&g.residual)?;
        self.envelope.add(&env)
    }

    /// The indicators of `tsa` against the records added so far.
    ///
    /// # Errors
    /// As [`Indicators::compute`] (an empty ensemble is an error).
    pub fn indicators(&mut self, tsa: &[f64], params: &IndicatorParams) -> Result<Indicators> {
        let (rb, eb) = (self.residual.clone(), self.envelope.clone());
        Indicators::compute(self.planner(), tsa, params, &rb, &eb)
    }

    /// Zakrajsek's run ensemble: adds `tsa`, then computes its indicators against every
    /// record so far (this one included).
    ///
    /// # Errors
    /// As [`RunEnsemble::add`] and [`Indicators::compute`].
    pub fn record(&mut self, tsa: &[f64], params: &IndicatorParams) -> Result<Indicators> {
        let mut planner =
            std::mem::take(&mut self.planner.0).unwrap_or_else(|| Planner::with_threads(1));
        let g = gear_signals_with(&mut planner, tsa, &params.gear)?;
        let env = envelope(&mut planner, tsa, params)?;
        self.planner.0 = Some(planner);
        self.residual.add(&g.residual)?;
        self.envelope.add(&env)?;
        Indicators::from_parts(tsa, &g, &env, &self.residual, &self.envelope)
    }
}

//! Zeros/poles/gain: the analog-to-digital steps of scipy's `iirfilter` and its `zpk2sos`
//! with `pairing='nearest'`, ported step by step from scipy 1.17 (`_filter_design.py`) so
//! that sections come out in scipy's order.

use realfft::num_complex::Complex;

type C = Complex<f64>;

/// Zeros, poles and a gain.
#[derive(Debug, Clone)]
pub(crate) struct Zpk {
    pub z: Vec<C>,
    pub p: Vec<C>,
    pub k: f64,
}

fn prod(v: &[C]) -> C {
    v.iter().fold(C::new(1.0, 0.0), |a, b| a * b)
}

impl Zpk {
    fn degree(&self) -> usize {
        self.p.len() - self.z.len()
    }

    /// scipy `lp2lp_zpk`.
    pub fn lp2lp(self, wo: f64) -> Zpk {
        let d = self.degree() as i32;
        Zpk {
            z: self.z.iter().map(|z| z * wo).collect(),
            p: self.p.iter().map(|p| p * wo).collect(),
            k: self.k * wo.powi(d),
        }
    }

    /// scipy `lp2hp_zpk`.
    pub fn lp2hp(self, wo: f64) -> Zpk {
        let d = self.degree();
        let mut z: Vec<C> = self.z.iter().map(|z| wo / z).collect();
        let p: Vec<C> = self.p.iter().map(|p| wo / p).collect();
        z.extend(std::iter::repeat_n(C::new(0.0, 0.0), d));
        let nz: Vec<C> = self.z.iter().map(|z| -z).collect();
        let np: Vec<C> = self.p.iter().map(|p| -p).collect();
        let k = self.k * (prod(&nz) / prod(&np)).re;
        Zpk { z, p, k }
    }

    /// scipy `lp2bp_zpk`.
    pub fn lp2bp(self, wo: f64, bw: f64) -> Zpk {
        let d = self.degree();
        let split = |v: &[C]| -> Vec<C> {
            let lp: Vec<C> = v.iter().map(|x| x * (bw / 2.0)).collect();
            let root = |x: &C| (x * x - wo * wo).sqrt();
            let mut out: Vec<C> = lp.iter().map(|x| x + root(x)).collect();
            out.extend(lp.iter().map(|x| x - root(x)));
            out
        };
        let mut z = split(&self.z);
        let p = split(&self.p);
        z.extend(std::iter::repeat_n(C::new(0.0, 0.0), d));
        Zpk {
            z,
            p,
            k: self.k * bw.powi(d as i32),
        }
    }

    /// scipy `lp2bs_zpk`.
    pub fn lp2bs(self, wo: f64, bw: f64) -> Zpk {
        let d = self.degree();
        let split = |v: &[C]| -> Vec<C> {
            let hp: Vec<C> = v.iter().map(|x| (bw / 2.0) / x).collect();
            let root = |x: &C| (x * x - wo * wo).sqrt();
            let mut out: Vec<C> = hp.iter().map(|x| x + root(x)).collect();
            out.extend(hp.iter().map(|x| x - root(x)));
            out
        };
        let mut z = split(&self.z);
        let p = split(&self.p);
        z.extend(std::iter::repeat_n(C::new(0.0, wo), d));
        z.extend(std::iter::repeat_n(C::new(0.0, -wo), d));
        let nz: Vec<C> = self.z.iter().map(|z| -z).collect();
        let np: Vec<C> = self.p.iter().map(|p| -p).collect();
        let k = self.k * (prod(&nz) / prod(&np)).re;
        Zpk { z, p, k }
    }

    /// scipy `bilinear_zpk(z, p, k, fs)`.
    pub fn bilinear(self, fs: f64) -> Zpk {
        let d = self.degree();
        let fs2 = 2.0 * fs;
        let mut z: Vec<C> = self.z.iter().map(|z| (fs2 + z) / (fs2 - z)).collect();
        let p: Vec<C> = self.p.iter().map(|p| (fs2 + p) / (fs2 - p)).collect();
        z.extend(std::iter::repeat_n(C::new(-1.0, 0.0), d));
        let nz: Vec<C> = self.z.iter().map(|z| fs2 - z).collect();
        let np: Vec<C> = self.p.iter().map(|p| fs2 - p).collect();
        let k = self.k * (prod(&nz) / prod(&np)).re;
        Zpk { z, p, k }
    }
}

/// scipy `_cplxreal`: the complex values with positive imaginary part (one of each conjugate
/// pair, averaged with its partner), then the real values; both sorted as scipy sorts them.
fn cplxreal(v: &[C]) -> Option<(Vec<C>, Vec<f64>)> {
    if v.is_empty() {
        return Some((Vec::new(), Vec::new()));
    }
    let tol = 100.0 * f64::EPSILON;
    let mut z = v.to_vec();
    // np.lexsort((abs(z.imag), z.real)): by real part, then |imag|; stable.
    z.sort_by(|a, b| {
        a.re.total_cmp(&b.re)
            .then(a.im.abs().total_cmp(&b.im.abs()))
    });
    let is_real = |x: &C| x.im.abs() <= tol * x.norm();
    let zr: Vec<f64> = z.iter().filter(|x| is_real(x)).map(|x| x.re).collect();
    let zc: Vec<C> = z.iter().filter(|x| !is_real(x)).copied().collect();
    let mut zp: Vec<C> = zc.iter().filter(|x| x.im > 0.0).copied().collect();
    let mut zn: Vec<C> = zc.iter().filter(|x| x.im < 0.0).copied().collect();
    if zp.len() != zn.len() {
        return None;
    }
    // Runs of (approximately) equal real part are sorted by |imag|.
    let mut start = 0;
    while start < zp.len() {
        let mut stop = start + 1;
        while stop < zp.len() && zp[stop].re - zp[stop - 1].re <= tol * zp[stop - 1].norm() {
            stop += 1;
        }
        if stop - start > 1 {
            zp[start..stop].sort_by(|a, b| a.im.abs().total_cmp(&b.im.abs()));
            zn[start..stop].sort_by(|a, b| a.im.abs().total_cmp(&b.im.abs()));
        }
        start = stop;
    }
    if zp
        .iter()
        .zip(&zn)
        .any(|(p, n)| (p - n.conj()).norm() > tol * n.norm())
    {
        return None;
    }
    let zc = zp
        .iter()
        .zip(&zn)
        .map(|(p, n)| (p + n.conj()) / 2.0)
        .collect();
    Some((zc, zr))
}

/// `poly` of up to two roots, real coefficients `[1, c1, c2]` (conjugate pairs give real
/// coefficients; `None` stands for "no root").
fn poly2(r: &[C]) -> [f64; 3] {
    match r {
        [] => [1.0, 0.0, 0.0],
        [a] => [1.0, -a.re, 0.0],
        [a, b] => {
            let s = a + b;
            let p = a * b;
            [1.0, -s.re, p.re]
        }
        _ => unreachable!("at most two roots per section"),
    }
}

/// scipy `_single_zpksos`: `b` and `a` right-aligned in their three slots.
fn single_sos(z: &[C], p: &[C]) -> [f64; 6] {
    let b = poly2(z);
    let a = poly2(p);
    let mut s = [0.0; 6];
    let (nb, na) = (z.len() + 1, p.len() + 1);
    s[3 - nb..3].copy_from_slice(&b[..nb]);
    s[6 - na..6].copy_from_slice(&a[..na]);
    s
}

fn argsort_by_distance(v: &[C], to: C) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&i, &j| (v[i] - to).norm().total_cmp(&(v[j] - to).norm()));
    idx
}

#[derive(Clone, Copy, PartialEq)]
enum Which {
    Real,
    Complex,
    Any,
}

/// scipy `_nearest_real_complex_idx`.
fn nearest(v: &[C], to: C, which: Which) -> Option<usize> {
    argsort_by_distance(v, to)
        .into_iter()
        .find(|&i| match which {
            Which::Any => true,
            Which::Real => v[i].im == 0.0,
            Which::Complex => v[i].im != 0.0,
        })
}

/// Index of the "worst" pole (closest to the unit circle), first on ties as `np.argmin`.
fn idx_worst(p: &[C], among: impl Fn(&C) -> bool) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, x) in p.iter().enumerate() {
        if !among(x) {
            continue;
        }
        let d = (1.0 - x.norm()).abs();
        if best.is_none_or(|(_, b)| d < b) {
            best = Some((i, d));
        }
    }
    best.map(|(i, _)| i)
}

/// scipy `zpk2sos(z, p, k, pairing='nearest')` for a digital filter. `None` when the zeros or
/// poles do not come in conjugate pairs (never for filters designed here).
pub(crate) fn zpk2sos(zpk: &Zpk) -> Option<Vec<[f64; 6]>> {
    let (mut z, mut p) = (zpk.z.clone(), zpk.p.clone());
    if z.is_empty() && p.is_empty() {
        return Some(vec![[zpk.k, 0.0, 0.0, 1.0, 0.0, 0.0]]);
    }
    let zero = C::new(0.0, 0.0);
    while p.len() < z.len() {
        p.push(zero);
    }
    while z.len() < p.len() {
        z.push(zero);
    }
    let n_sections = p.len().div_ceil(2);
    if p.len() % 2 == 1 {
        p.push(zero);
        z.push(zero);
    }
    let join = |(c, r): (Vec<C>, Vec<f64>)| -> Vec<C> {
        c.into_iter()
            .chain(r.into_iter().map(|x| C::new(x, 0.0)))
            .collect()
    };
    let mut z = join(cplxreal(&z)?);
    let mut p = join(cplxreal(&p)?);
    let mut sos = vec![[0.0; 6]; n_sections];
    let isreal = |x: &C| x.im == 0.0;
    for si in (0..n_sections).rev() {
        let i1 = idx_worst(&p, |_| true)?;
        let p1 = p.remove(i1);
        let n_real_p = p.iter().filter(|x| isreal(x)).count();
        if isreal(&p1) && n_real_p == 0 {
            // Special case (1): the last remaining real pole.
            let iz = nearest(&z, p1, Which::Real)?;
            let z1 = z.remove(iz);
            sos[si] = single_sos(&[z1, zero], &[p1, zero]);
        } else if p.len() + 1 == z.len()
            && !isreal(&p1)
            && n_real_p == 1
            && z.iter().filter(|x| isreal(x)).count() == 1
        {
            // Special case (2): one real pole and one real zero left; pair with a complex zero.
            let iz = nearest(&z, p1, Which::Complex)?;
            let z1 = z.remove(iz);
            sos[si] = single_sos(&[z1, z1.conj()], &[p1, p1.conj()]);
        } else {
            let p2 = if isreal(&p1) {
                let i2 = idx_worst(&p, isreal)?;
                p.remove(i2)
            } else {
                p1.conj()
            };
            if z.is_empty() {
                sos[si] = single_sos(&[], &[p1, p2]);
            } else {
                let iz = nearest(&z, p1, Which::Any)?;
                let z1 = z.remove(iz);
                if !isreal(&z1) {
                    sos[si] = single_sos(&[z1, z1.conj()], &[p1, p2]);
                } else if z.is_empty() {
                    sos[si] = single_sos(&[z1], &[p1, p2]);
                } else {
                    let iz2 = nearest(&z, p1, Which::Real)?;
                    let z2 = z.remove(iz2);
                    sos[si] = single_sos(&[z1, z2], &[p1, p2]);
                }
            }
        }
    }
    if !(z.is_empty() && p.is_empty()) {
        return None;
    }
    for v in &mut sos[0][..3] {
        *v *= zpk.k;
    }
    Some(sos)
}

//! Integral defuzzification: fuzzylite-exact midpoint sampling, and exact
//! analytic integration of piecewise-linear aggregated sets.
//!
//! Exact method: every activated term that is piecewise linear (triangle,
//! trapezoid, rectangle, ramp, binary, discrete) stays piecewise linear after
//! clipping (`Minimum` implication, Mamdani) or scaling (`AlgebraicProduct`,
//! Larsen): each activated set gets its own polyline (a clipped one gains a
//! vertex at each clip crossing). A sweep walks all of them at once, one
//! cursor each, so the cuts come out in order; on each cut every set is one
//! segment, and the aggregated set (`Maximum`) is their upper envelope
//! (two segments in closed form, more by a sweep over slopes). Area, first
//! moment, half-area point and maxima follow in closed form. The centroid
//! usually needs no sweep: where the sets' supports overlap at most two at
//! a time, `max(f, g) = f + g − min(f, g)` gives it from each set's own
//! integrals less those of `min(f, g)` over each overlap. Sets with curved terms or other
//! operators fall back to adaptive Simpson quadrature (absolute tolerance about
//! 1e-10 × range): accurate, but slower than sampling.
//! All buffers are sized when the engine is built: no allocation here.

use crate::defuzz::{Defuzzifier, Resolution};
use crate::norm::{SNorm, TNorm};
use crate::op;
use crate::program::OTerm;

/// A term activated by a rule: which term, to what degree, how implied.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Activated {
    pub(crate) term: u32,
    pub(crate) degree: f64,
    pub(crate) implication: Option<TNorm>,
}

/// Preallocated buffers for integration.
#[derive(Debug, Clone, Default)]
pub(crate) struct Scratch {
    xs: Vec<f64>,
    lines: Vec<(f64, f64)>,
    /// Vertices of the activated (clipped or scaled) sets, all sets flat.
    verts: Vec<(f64, f64)>,
    /// One per activated set: its vertex range, outer values and cursor.
    polys: Vec<Poly>,
    /// The live sets' segments on one cut: value at each end, slope.
    segs: Vec<Seg>,
    /// The activated sets in order of where their supports start.
    order: Vec<usize>,
    grid: Option<Grid>,
    /// Use the first, slower sweep (the reference the tests compare with).
    pub(crate) reference: bool,
}

/// An activated piecewise-linear set during the sweep: `verts[v0..v1]`,
/// constant `left` before and `right` after them; `cur` is the first
/// vertex right of the sweep's position, and the segment it ends is
/// cached: from `(xa, ya)` to `(xb, yb)` (`xb` = +∞ past the last vertex)
/// with `slope`; `live` unless the segment is the zero line.
#[derive(Debug, Clone, Copy)]
struct Poly {
    v0: usize,
    v1: usize,
    left: f64,
    right: f64,
    cur: usize,
    xa: f64,
    ya: f64,
    xb: f64,
    yb: f64,
    slope: f64,
    live: bool,
}

impl Poly {
    /// Caches the segment that vertex `cur` ends.
    #[inline]
    fn enter(&mut self, verts: &[(f64, f64)]) {
        let c = self.cur;
        if c == self.v0 || c == self.v1 {
            let y = if c == self.v0 { self.left } else { self.right };
            self.xa = f64::NEG_INFINITY;
            self.ya = y;
            self.yb = y;
            self.slope = 0.0;
            self.xb = if c == self.v0 {
                verts[c].0
            } else {
                f64::INFINITY
            };
        } else {
            let ((xa, ya), (xb, yb)) = (verts[c - 1], verts[c]);
            (self.xa, self.ya, self.xb, self.yb) = (xa, ya, xb, yb);
            // xb > xa: the sweep never stops inside a jump.
            self.slope = (yb - ya) / (xb - xa);
        }
        self.live = self.ya != 0.0 || self.yb != 0.0;
    }

    /// The segment's value at `t` (its vertices' values exactly there).
    #[inline]
    fn at(&self, t: f64) -> f64 {
        if t == self.xb {
            self.yb
        } else if t <= self.xa || self.slope == 0.0 {
            self.ya
        } else {
            self.ya + self.slope * (t - self.xa)
        }
    }
}

/// The fixed sample grid of a sampled integral defuzzifier, with every
/// term's membership tabulated once at build time: an evaluation then
/// costs a few vectorisable min/max operations per sample, with values
/// bit-identical to evaluating the terms on the fly.
#[derive(Debug, Clone)]
struct Grid {
    xs: Vec<f64>,
    /// Per output term: memberships at `xs` (height included); `None`
    /// for terms that depend on other variables (`Function`).
    tables: Vec<Option<Vec<f64>>>,
    /// Per term: the sample index range outside which its table is 0.
    support: Vec<(usize, usize)>,
    mu: Vec<f64>,
    /// `mu` is zero outside this range (what the last fill touched).
    dirty: (usize, usize),
    tmp: Vec<f64>,
    min: f64,
    max: f64,
}

/// Largest table (samples × terms) built per output.
const MAX_TABLE: usize = 1 << 22;

impl Scratch {
    pub(crate) fn new(
        activations: usize,
        max_points: usize,
        terms: &[OTerm],
        d: Option<Defuzzifier>,
        min: f64,
        max: f64,
    ) -> Scratch {
        let grid = match d.and_then(|d| d.resolution()) {
            Some(Resolution::Samples(n))
                if (n as usize).saturating_mul(terms.len().max(1)) <= MAX_TABLE
                    && (min + max).is_finite() =>
            {
                let n = n as usize;
                let dx = (max - min) / n as f64;
                let xs: Vec<f64> = (0..n).map(|i| min + (i as f64 + 0.5) * dx).collect();
                let tables = terms
                    .iter()
                    .map(|t| {
                        let tab: Vec<f64> = xs
                            .iter()
                            .map(|&x| t.height * t.term.membership(x))
                            .collect();
                        // Non-finite values keep the on-the-fly path (NaN semantics).
                        (t.formula.is_none() && tab.iter().all(|v| v.is_finite())).then_some(tab)
                    })
                    .collect::<Vec<Option<Vec<f64>>>>();
                let support = tables
                    .iter()
                    .map(|t| match t {
                        Some(tab) => {
                            let lo = tab.iter().position(|&v| v != 0.0).unwrap_or(n);
                            let hi = tab.iter().rposition(|&v| v != 0.0).map_or(lo, |i| i + 1);
                            (lo, hi.max(lo))
                        }
                        None => (0, n),
                    })
                    .collect();
                Some(Grid {
                    min,
                    max,
                    support,
                    tmp: vec![0.0; n],
                    dirty: (0, 0),
                    mu: vec![0.0; n],
                    xs,
                    tables,
                })
            }
            _ => None,
        };
        Scratch {
            xs: Vec::with_capacity(activations * (2 * max_points + 2) + 4),
            lines: Vec::with_capacity(activations + 1),
            verts: Vec::with_capacity(activations * (2 * max_points + 1)),
            polys: Vec::with_capacity(activations),
            segs: Vec::with_capacity(activations + 1),
            order: Vec::with_capacity(activations),
            grid,
            reference: false,
        }
    }
}

/// Fills `grid.mu` with the aggregated (or, for centre of sums, summed)
/// membership at every sample, folding activated terms in order exactly
/// as fuzzylite does per sample. Returns the index range outside which
/// `mu` is zero. A term's zero samples are skipped only where that is
/// exact: `s(m, t(0, d)) = s(m, 0) = m` bit for bit for these S-norms.
fn fill_grid(
    grid: &mut Grid,
    terms: &[OTerm],
    act: &[Activated],
    agg: SNorm,
    sum: bool,
) -> (usize, usize) {
    let Grid {
        xs,
        tables,
        support,
        mu,
        tmp,
        dirty,
        ..
    } = grid;
    let n = xs.len();
    let skip_zeros = sum
        || matches!(
            agg,
            SNorm::Maximum | SNorm::AlgebraicSum | SNorm::EinsteinSum | SNorm::UnboundedSum
        );
    // Only what the previous fill touched needs clearing.
    mu[dirty.0..dirty.1].fill(0.0);
    let (mut lo_all, mut hi_all) = (n, 0);
    for a in act {
        let d = a.degree;
        let imp = a.implication;
        let Some(tab) = &tables[a.term as usize] else {
            for (m, &x) in mu.iter_mut().zip(xs.iter()) {
                let v = activated_membership(terms, a, x);
                *m = if sum { *m + v } else { agg.compute(*m, v) };
            }
            (lo_all, hi_all) = (0, n);
            continue;
        };
        let (lo, hi) = if skip_zeros {
            support[a.term as usize]
        } else {
            (0, n)
        };
        if lo >= hi {
            continue;
        }
        lo_all = lo_all.min(lo);
        hi_all = hi_all.max(hi);
        let (mu, tab) = (&mut mu[lo..hi], &tab[lo..hi]);
        match (sum, agg, imp) {
            // Tables and degrees are never NaN here, so plain comparisons
            // (which vectorise to min/max instructions) equal fuzzylite's
            // NaN-aware Op::min/Op::max.
            (false, SNorm::Maximum, Some(TNorm::Minimum)) => {
                for (m, &t) in mu.iter_mut().zip(tab) {
                    let v = if t < d { t } else { d };
                    *m = if v > *m { v } else { *m };
                }
            }
            (false, SNorm::Maximum, Some(TNorm::AlgebraicProduct)) => {
                for (m, &t) in mu.iter_mut().zip(tab) {
                    let v = t * d;
                    *m = if v > *m { v } else { *m };
                }
            }
            (true, _, Some(TNorm::Minimum)) => {
                for (m, &t) in mu.iter_mut().zip(tab) {
                    *m += t.min(d);
                }
            }
            (true, _, Some(TNorm::AlgebraicProduct)) => {
                for (m, &t) in mu.iter_mut().zip(tab) {
                    *m += t * d;
                }
            }
            _ => {
                // Two monomorphic passes instead of a match per sample.
                let tmp = &mut tmp[lo..hi];
                match imp {
                    Some(TNorm::Minimum) => {
                        tmp.iter_mut().zip(tab).for_each(|(v, &t)| *v = t.min(d))
                    }
                    Some(TNorm::AlgebraicProduct) => {
                        tmp.iter_mut().zip(tab).for_each(|(v, &t)| *v = t * d)
                    }
                    Some(TNorm::EinsteinProduct) => tmp
                        .iter_mut()
                        .zip(tab)
                        .for_each(|(v, &t)| *v = (t * d) / (2.0 - (t + d - t * d))),
                    Some(i) => tmp
                        .iter_mut()
                        .zip(tab)
                        .for_each(|(v, &t)| *v = i.compute(t, d)),
                    None => tmp.fill(f64::NAN),
                }
                if sum {
                    mu.iter_mut().zip(tmp.iter()).for_each(|(m, &v)| *m += v);
                } else {
                    match agg {
                        SNorm::Maximum => mu
                            .iter_mut()
                            .zip(tmp.iter())
                            .for_each(|(m, &v)| *m = m.max(v)),
                        SNorm::AlgebraicSum => mu
                            .iter_mut()
                            .zip(tmp.iter())
                            .for_each(|(m, &v)| *m = *m + v - *m * v),
                        SNorm::EinsteinSum => mu
                            .iter_mut()
                            .zip(tmp.iter())
                            .for_each(|(m, &v)| *m = (*m + v) / (1.0 + *m * v)),
                        s => mu
                            .iter_mut()
                            .zip(tmp.iter())
                            .for_each(|(m, &v)| *m = s.compute(*m, v)),
                    }
                }
            }
        }
    }
    let range = if skip_zeros {
        (lo_all.min(hi_all), hi_all)
    } else {
        (0, n)
    };
    *dirty = range;
    range
}

/// fuzzylite 6.0's integral defuzzifiers over a tabulated grid.
fn sampled_grid(
    d: Defuzzifier,
    grid: &mut Grid,
    terms: &[OTerm],
    act: &[Activated],
    agg: SNorm,
) -> f64 {
    let sum = matches!(d, Defuzzifier::CenterOfSums(_));
    let (lo, hi) = fill_grid(grid, terms, act, agg, sum);
    let finite = act.iter().all(|a| grid.tables[a.term as usize].is_some());
    let (xs, mu) = (&grid.xs, &grid.mu);
    let n = xs.len();
    match d {
        Defuzzifier::Centroid(_) | Defuzzifier::CenterOfSums(_) => {
            // Zero samples add exactly nothing: sum the support only.
            let (mut area, mut xc) = (0.0, 0.0);
            for (&x, &y) in xs[lo..hi].iter().zip(&mu[lo..hi]) {
                xc += y * x;
                area += y;
            }
            xc / area
        }
        Defuzzifier::Bisector(_) => {
            let mut counter = n;
            let (mut left, mut right) = (0usize, 0usize);
            let (mut la, mut ra) = (0.0, 0.0);
            let (mut xl, mut xr) = (grid.min, grid.max);
            while counter > 0 {
                counter -= 1;
                if op::is_le(la, ra) {
                    xl = xs[left];
                    la += mu[left];
                    left += 1;
                } else {
                    xr = xs[n - 1 - right];
                    ra += mu[n - 1 - right];
                    right += 1;
                }
            }
            (la * xr + ra * xl) / (la + ra)
        }
        Defuzzifier::SmallestOfMaximum(_) => {
            let (mut ymax, mut best) = (-1.0, grid.min);
            for (&x, &y) in xs.iter().zip(mu) {
                if op::is_gt(y, ymax) {
                    ymax = y;
                    best = x;
                }
            }
            best
        }
        Defuzzifier::LargestOfMaximum(_) => {
            let (mut ymax, mut best) = (-1.0, grid.max);
            for (&x, &y) in xs.iter().zip(mu) {
                if op::is_ge(y, ymax) {
                    ymax = y;
                    best = x;
                }
            }
            best
        }
        Defuzzifier::MeanOfMaximum(_) => {
            let (mut ymax, mut xs_, mut xl) = (-1.0, grid.min, grid.max);
            let mut same = false;
            if finite {
                // fuzzylite's tolerant comparisons without NaN cases:
                // is_gt(y, m) ⟺ y − m ≥ ε, is_lt(y, m) ⟺ m − y ≥ ε.
                // Whole chunks where nothing can change are skipped, which
                // is exact: off a plateau only y ≥ m + ε matters, on one
                // only a departure by ε.
                const EPS: f64 = op::MACHEPS;
                const W: usize = 8;
                let n = mu.len();
                let mut i = 0;
                while i < n {
                    while i + W <= n {
                        let chunk = &mu[i..i + W];
                        let hi = chunk.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
                        if same {
                            let lo = chunk.iter().fold(f64::INFINITY, |a, &b| a.min(b));
                            if hi - ymax < EPS && ymax - lo < EPS {
                                xl = xs[i + W - 1];
                                i += W;
                                continue;
                            }
                        } else if hi - ymax < EPS {
                            i += W;
                            continue;
                        }
                        break;
                    }
                    let end = (i + W).min(n);
                    while i < end {
                        let (x, y) = (xs[i], mu[i]);
                        if y - ymax >= EPS {
                            ymax = y;
                            xs_ = x;
                            xl = x;
                            same = true;
                        } else if ymax - y >= EPS {
                            same = false;
                        } else if same {
                            xl = x;
                        }
                        i += 1;
                    }
                }
            } else {
                for (&x, &y) in xs.iter().zip(mu) {
                    if op::is_gt(y, ymax) {
                        ymax = y;
                        xs_ = x;
                        xl = x;
                        same = true;
                    } else if same && op::is_eq(y, ymax) {
                        xl = x;
                    } else if op::is_lt(y, ymax) {
                        same = false;
                    }
                }
            }
            0.5 * (xs_ + xl)
        }
        Defuzzifier::WeightedAverage(_) | Defuzzifier::WeightedSum(_) => f64::NAN,
    }
}

#[inline]
fn activated_membership(terms: &[OTerm], a: &Activated, x: f64) -> f64 {
    let t = &terms[a.term as usize];
    let m = t.height * t.term.membership(x);
    match a.implication {
        Some(imp) => imp.compute(m, a.degree),
        None => f64::NAN,
    }
}

#[inline]
fn aggregated(terms: &[OTerm], act: &[Activated], agg: SNorm, x: f64) -> f64 {
    let mut mu = 0.0;
    for a in act {
        mu = agg.compute(mu, activated_membership(terms, a, x));
    }
    mu
}

#[inline]
fn summed(terms: &[OTerm], act: &[Activated], x: f64) -> f64 {
    act.iter().map(|a| activated_membership(terms, a, x)).sum()
}

/// Defuzzifies the activated terms of one output over `[min, max]`.
pub(crate) fn defuzzify(
    d: Defuzzifier,
    terms: &[OTerm],
    act: &[Activated],
    agg: Option<SNorm>,
    min: f64,
    max: f64,
    scratch: &mut Scratch,
) -> f64 {
    if !(min + max).is_finite() {
        return f64::NAN;
    }
    let agg = agg.unwrap_or(SNorm::Maximum);
    let res = d.resolution().unwrap_or_default();
    match res {
        Resolution::Samples(n) => match scratch.grid.as_mut() {
            Some(grid) => sampled_grid(d, grid, terms, act, agg),
            None => sampled(d, n as usize, terms, act, agg, min, max),
        },
        Resolution::Exact => {
            let pl = act.iter().all(|a| {
                terms[a.term as usize].pl.is_some()
                    && matches!(
                        a.implication,
                        Some(TNorm::Minimum) | Some(TNorm::AlgebraicProduct)
                    )
            });
            if matches!(d, Defuzzifier::CenterOfSums(_)) {
                if pl {
                    let (mut area, mut moment) = (0.0, 0.0);
                    for a in act {
                        sweep(
                            terms,
                            std::slice::from_ref(a),
                            min,
                            max,
                            scratch,
                            |xa, xb, ya, yb| {
                                let (ar, mo) = piece_integrals(xa, xb, ya, yb);
                                area += ar;
                                moment += mo;
                                true
                            },
                        );
                    }
                    moment / area
                } else {
                    let area = simpson(&|x| summed(terms, act, x), min, max);
                    let moment = simpson(&|x| x * summed(terms, act, x), min, max);
                    moment / area
                }
            } else if pl && agg == SNorm::Maximum {
                exact_envelope(d, terms, act, min, max, scratch)
            } else {
                let f = |x: f64| aggregated(terms, act, agg, x);
                match d {
                    Defuzzifier::Centroid(_) => {
                        simpson(&|x| x * f(x), min, max) / simpson(&f, min, max)
                    }
                    Defuzzifier::Bisector(_) => {
                        let total = simpson(&f, min, max);
                        let (mut lo, mut hi) = (min, max);
                        for _ in 0..60 {
                            let mid = 0.5 * (lo + hi);
                            if simpson(&f, min, mid) < 0.5 * total {
                                lo = mid;
                            } else {
                                hi = mid;
                            }
                        }
                        0.5 * (lo + hi)
                    }
                    _ => sampled(d, 100_000, terms, act, agg, min, max),
                }
            }
        }
    }
}

/// fuzzylite 6.0's integral defuzzifiers, sample for sample.
fn sampled(
    d: Defuzzifier,
    n: usize,
    terms: &[OTerm],
    act: &[Activated],
    agg: SNorm,
    min: f64,
    max: f64,
) -> f64 {
    let dx = (max - min) / n as f64;
    let f = |x: f64| aggregated(terms, act, agg, x);
    match d {
        Defuzzifier::Centroid(_) => {
            let (mut area, mut xc) = (0.0, 0.0);
            for i in 0..n {
                let x = min + (i as f64 + 0.5) * dx;
                let y = f(x);
                xc += y * x;
                area += y;
            }
            xc / area
        }
        Defuzzifier::CenterOfSums(_) => {
            let (mut area, mut xc) = (0.0, 0.0);
            for i in 0..n {
                let x = min + (i as f64 + 0.5) * dx;
                let y = summed(terms, act, x);
                xc += y * x;
                area += y;
            }
            xc / area
        }
        Defuzzifier::Bisector(_) => {
            let mut counter = n;
            let (mut left, mut right) = (0usize, 0usize);
            let (mut la, mut ra) = (0.0, 0.0);
            let (mut xl, mut xr) = (min, max);
            while counter > 0 {
                counter -= 1;
                if op::is_le(la, ra) {
                    xl = min + (left as f64 + 0.5) * dx;
                    la += f(xl);
                    left += 1;
                } else {
                    xr = max - (right as f64 + 0.5) * dx;
                    ra += f(xr);
                    right += 1;
                }
            }
            (la * xr + ra * xl) / (la + ra)
        }
        Defuzzifier::SmallestOfMaximum(_) => {
            let (mut ymax, mut xs) = (-1.0, min);
            for i in 0..n {
                let x = min + (i as f64 + 0.5) * dx;
                let y = f(x);
                if op::is_gt(y, ymax) {
                    ymax = y;
                    xs = x;
                }
            }
            xs
        }
        Defuzzifier::LargestOfMaximum(_) => {
            let (mut ymax, mut xl) = (-1.0, max);
            for i in 0..n {
                let x = min + (i as f64 + 0.5) * dx;
                let y = f(x);
                if op::is_ge(y, ymax) {
                    ymax = y;
                    xl = x;
                }
            }
            xl
        }
        Defuzzifier::MeanOfMaximum(_) => {
            let (mut ymax, mut xs, mut xl) = (-1.0, min, max);
            let mut same = false;
            for i in 0..n {
                let x = min + (i as f64 + 0.5) * dx;
                let y = f(x);
                if op::is_gt(y, ymax) {
                    ymax = y;
                    xs = x;
                    xl = x;
                    same = true;
                } else if same && op::is_eq(y, ymax) {
                    xl = x;
                } else if op::is_lt(y, ymax) {
                    same = false;
                }
            }
            0.5 * (xs + xl)
        }
        Defuzzifier::WeightedAverage(_) | Defuzzifier::WeightedSum(_) => f64::NAN,
    }
}

/// [`piece_integrals`] times 2 and 6: the constant factors applied once,
/// at the end, instead of at every piece.
#[inline]
fn piece_integrals_scaled(xa: f64, xb: f64, ya: f64, yb: f64) -> (f64, f64) {
    let h = xb - xa;
    (
        h * (ya + yb),
        h * (ya * (2.0 * xa + xb) + yb * (xa + 2.0 * xb)),
    )
}

/// Area and first moment of the linear piece through `(xa, ya)`, `(xb, yb)`.
#[inline]
fn piece_integrals(xa: f64, xb: f64, ya: f64, yb: f64) -> (f64, f64) {
    let h = xb - xa;
    (
        0.5 * h * (ya + yb),
        h * (ya * (2.0 * xa + xb) + yb * (xa + 2.0 * xb)) / 6.0,
    )
}

/// The line `(slope, intercept)` of an activated piecewise-linear term on
/// the open cut containing `m` (no vertex or clip crossing inside the cut).
#[inline]
fn line_at(t: &OTerm, a: &Activated, m: f64) -> (f64, f64) {
    let (pts, left, right) = t.pl.as_ref().expect("piecewise linear");
    let (s, b) = if pts.len() == 1 {
        (0.0, if m < pts[0].0 { *left } else { *right })
    } else if m < pts[0].0 {
        (0.0, *left)
    } else if m > pts[pts.len() - 1].0 {
        (0.0, *right)
    } else {
        let j = pts.partition_point(|p| p.0 <= m).clamp(1, pts.len() - 1);
        let (x0, y0) = pts[j - 1];
        let (x1, y1) = pts[j];
        if x1 > x0 {
            let s = (y1 - y0) / (x1 - x0);
            (s, y0 - s * x0)
        } else {
            (0.0, y1)
        }
    };
    match a.implication {
        Some(TNorm::AlgebraicProduct) => (s * a.degree, b * a.degree),
        _ => {
            if s * m + b > a.degree {
                (0.0, a.degree)
            } else {
                (s, b)
            }
        }
    }
}

/// Calls `piece(xa, xb, ya, yb)` for each linear piece of the upper
/// envelope of `act` (with the zero line) over `[min, max]`, in increasing
/// x. `piece` returns false to stop.
fn sweep(
    terms: &[OTerm],
    act: &[Activated],
    min: f64,
    max: f64,
    scratch: &mut Scratch,
    mut piece: impl FnMut(f64, f64, f64, f64) -> bool,
) {
    if scratch.reference {
        sweep_reference(terms, act, min, max, scratch, &mut piece)
    } else {
        sweep_merged(terms, act, min, max, scratch, &mut piece)
    }
}

/// Builds every activated set's own polyline (a clipped set gains a vertex
/// at each clip crossing; a scaled one has its vertices scaled), so that
/// the sweep only interpolates.
fn activated_polylines(terms: &[OTerm], act: &[Activated], scratch: &mut Scratch) {
    let (verts, polys) = (&mut scratch.verts, &mut scratch.polys);
    verts.clear();
    polys.clear();
    for a in act {
        let (pts, left, right) = terms[a.term as usize]
            .pl
            .as_ref()
            .expect("piecewise linear");
        let d = a.degree;
        let v0 = verts.len();
        let (left, right) = if a.implication == Some(TNorm::AlgebraicProduct) {
            verts.extend(pts.iter().map(|&(x, y)| (x, y * d)));
            (left * d, right * d)
        } else {
            // A vertex on the clip line between two others on it is
            // dropped (the middle of a plateau): fewer pieces, same set.
            let push = |verts: &mut Vec<(f64, f64)>, x: f64, y: f64| {
                let n = verts.len();
                if y == d && n >= v0 + 2 && verts[n - 1].1 == d && verts[n - 2].1 == d {
                    verts[n - 1].0 = x;
                } else {
                    verts.push((x, y));
                }
            };
            let mut prev: Option<(f64, f64)> = None;
            for &(x, y) in pts {
                if let Some((x0, y0)) = prev {
                    // The crossing as the reference sweep computes it.
                    if x > x0 && (y0 - d) * (y - d) < 0.0 {
                        push(verts, x0 + (d - y0) * (x - x0) / (y - y0), d);
                    }
                }
                push(verts, x, if y > d { d } else { y });
                prev = Some((x, y));
            }
            (left.min(d), right.min(d))
        };
        polys.push(Poly {
            v0,
            v1: verts.len(),
            left,
            right,
            cur: v0,
            xa: 0.0,
            ya: 0.0,
            xb: 0.0,
            yb: 0.0,
            slope: 0.0,
            live: false,
        });
    }
}

/// The first vertex in `verts[v0..v1]` right of `x` (or `v1`): a scan, as
/// activated sets have a handful of vertices.
#[inline]
fn first_right_of(verts: &[(f64, f64)], v0: usize, v1: usize, x: f64) -> usize {
    v0 + verts[v0..v1].iter().take_while(|v| v.0 <= x).count()
}

/// The sweep: one cursor per activated set walks its polyline, so the cuts
/// come out already in order (a merge, no sort); each set caches the one
/// segment it is on, and only sets off the zero line are looked at.
fn sweep_merged(
    terms: &[OTerm],
    act: &[Activated],
    min: f64,
    max: f64,
    scratch: &mut Scratch,
    piece: &mut impl FnMut(f64, f64, f64, f64) -> bool,
) {
    activated_polylines(terms, act, scratch);
    let Scratch {
        verts, polys, segs, ..
    } = scratch;
    for p in polys.iter_mut() {
        p.cur = first_right_of(verts, p.v0, p.v1, min);
        p.enter(verts);
    }
    let mut x = min;
    loop {
        let mut x1 = max;
        for p in polys.iter() {
            x1 = x1.min(p.xb);
        }
        if x1 > x {
            // Each live set's segment on (x, x1): values at both ends.
            // Usually one or two sets are live: those stay in registers.
            let (mut n, mut negative) = (0, false);
            let (mut s0, mut s1) = (Seg::ZERO, Seg::ZERO);
            for p in polys.iter() {
                if p.live {
                    let l = Seg {
                        ya: p.at(x),
                        yb: p.at(x1),
                        slope: p.slope,
                    };
                    negative |= l.ya < 0.0 || l.yb < 0.0;
                    if n == 0 {
                        s0 = l;
                    } else {
                        s1 = l;
                    }
                    n += 1;
                }
            }
            let go_on = match (n, negative) {
                (0, _) => piece(x, x1, 0.0, 0.0),
                (1, false) => piece(x, x1, s0.ya, s0.yb),
                (2, false) => envelope2(s0, s1, x, x1, piece),
                _ => {
                    segs.clear();
                    for p in polys.iter().filter(|p| p.live) {
                        segs.push(Seg {
                            ya: p.at(x),
                            yb: p.at(x1),
                            slope: p.slope,
                        });
                    }
                    if negative {
                        segs.push(Seg::ZERO);
                    }
                    envelope(segs, x, x1, piece)
                }
            };
            if !go_on {
                return;
            }
        }
        if x1 >= max {
            return;
        }
        for p in polys.iter_mut() {
            if p.xb <= x1 {
                while p.cur < p.v1 && verts[p.cur].0 <= x1 {
                    p.cur += 1;
                }
                p.enter(verts);
            }
        }
        x = x1;
    }
}

/// The centroid of the union (Maximum) of the activated sets in
/// `scratch.polys` without a sweep over all of them, where their supports
/// overlap at most two at a time: `max(f, g) = f + g − min(f, g)`, so the
/// area and moment are each set's own (its segments, in closed form) less,
/// for each overlapping pair, those of `min(f, g)` over the overlap alone.
/// Sets that do not touch cost no envelope at all. `None` (use the sweep)
/// if a set is not zero outside a support inside `[min, max]`, or three
/// supports share a point.
fn centroid_by_overlaps(scratch: &mut Scratch, min: f64, max: f64) -> Option<f64> {
    let Scratch {
        verts,
        polys,
        order,
        ..
    } = scratch;
    let (mut area, mut moment) = (0.0, 0.0);
    order.clear();
    for (i, p) in polys.iter().enumerate() {
        if p.left != 0.0 || p.right != 0.0 || p.v1 == p.v0 {
            return None;
        }
        let v = &verts[p.v0..p.v1];
        if !(v[0].0 >= min && v[v.len() - 1].0 <= max) {
            return None;
        }
        for w in v.windows(2) {
            let ((xa, ya), (xb, yb)) = (w[0], w[1]);
            if xb > xa {
                let (a, m) = piece_integrals_scaled(xa, xb, ya, yb);
                area += a;
                moment += m;
            }
        }
        // Insertion by support start (a handful of sets).
        let s = v[0].0;
        order.push(i);
        let mut k = order.len() - 1;
        while k > 0 && verts[polys[order[k - 1]].v0].0 > s {
            order.swap(k - 1, k);
            k -= 1;
        }
    }
    let start = |i: usize| verts[polys[i].v0].0;
    let end = |i: usize| verts[polys[i].v1 - 1].0;
    for (k, &j) in order.iter().enumerate() {
        // The earlier-starting sets still open where j starts.
        let mut open = None;
        for &i in &order[..k] {
            if end(i) > start(j) {
                if open.is_some() {
                    return None;
                }
                open = Some(i);
            }
        }
        if let Some(i) = open {
            let (lo, hi) = (start(j), end(i).min(end(j)));
            let (a, m) = min_integrals(polys[i], polys[j], verts, lo, hi);
            area -= a;
            moment -= m;
        }
    }
    // Twice the area and six times the moment (see piece_integrals_scaled).
    Some(moment / (3.0 * area))
}

/// Twice the area and six times the moment of `min(p, q)` over
/// `[lo, hi]`: both polylines walked together, as in the sweep.
fn min_integrals(mut p: Poly, mut q: Poly, verts: &[(f64, f64)], lo: f64, hi: f64) -> (f64, f64) {
    for s in [&mut p, &mut q] {
        s.cur = first_right_of(verts, s.v0, s.v1, lo);
        s.enter(verts);
    }
    let (mut area, mut moment) = (0.0, 0.0);
    let mut add = |xa: f64, xb: f64, ya: f64, yb: f64| {
        let (a, m) = piece_integrals_scaled(xa, xb, ya, yb);
        area += a;
        moment += m;
    };
    let mut x = lo;
    loop {
        let x1 = hi.min(p.xb).min(q.xb);
        if x1 > x {
            let a = Seg {
                ya: p.at(x),
                yb: p.at(x1),
                slope: p.slope,
            };
            let b = Seg {
                ya: q.at(x),
                yb: q.at(x1),
                slope: q.slope,
            };
            let (da, db) = (a.ya - b.ya, a.yb - b.yb);
            if da <= 0.0 && db <= 0.0 {
                add(x, x1, a.ya, a.yb);
            } else if da >= 0.0 && db >= 0.0 {
                add(x, x1, b.ya, b.yb);
            } else {
                let xc = (x + (x1 - x) * (da / (da - db))).clamp(x, x1);
                let (first, second) = if da < 0.0 { (a, b) } else { (b, a) };
                add(x, xc, first.ya, first.at(x, x1, xc));
                add(xc, x1, second.at(x, x1, xc), second.yb);
            }
        }
        if x1 >= hi {
            return (area, moment);
        }
        for s in [&mut p, &mut q] {
            if s.xb <= x1 {
                while s.cur < s.v1 && verts[s.cur].0 <= x1 {
                    s.cur += 1;
                }
                s.enter(verts);
            }
        }
        x = x1;
    }
}

/// A set's segment on one cut `[x0, x1]`.
#[derive(Debug, Clone, Copy)]
struct Seg {
    ya: f64,
    yb: f64,
    slope: f64,
}

impl Seg {
    const ZERO: Seg = Seg {
        ya: 0.0,
        yb: 0.0,
        slope: 0.0,
    };

    #[inline]
    fn at(&self, x0: f64, x1: f64, t: f64) -> f64 {
        if t == x1 {
            self.yb
        } else if t == x0 {
            self.ya
        } else {
            self.ya + self.slope * (t - x0)
        }
    }
}

/// Upper envelope of two segments on `[x0, x1]`: one of them, or both
/// split where they cross (strictly inside, since the differences at the
/// ends have opposite signs).
#[inline]
fn envelope2(
    a: Seg,
    b: Seg,
    x0: f64,
    x1: f64,
    piece: &mut impl FnMut(f64, f64, f64, f64) -> bool,
) -> bool {
    let (da, db) = (a.ya - b.ya, a.yb - b.yb);
    if da >= 0.0 && db >= 0.0 {
        piece(x0, x1, a.ya, a.yb)
    } else if da <= 0.0 && db <= 0.0 {
        piece(x0, x1, b.ya, b.yb)
    } else {
        let xc = (x0 + (x1 - x0) * (da / (da - db))).clamp(x0, x1);
        let (first, second) = if da > 0.0 { (a, b) } else { (b, a) };
        piece(x0, xc, first.ya, first.at(x0, x1, xc))
            && piece(xc, x1, second.at(x0, x1, xc), second.yb)
    }
}

/// Upper envelope of the segments on `[x0, x1]`, given to `piece` in
/// increasing x; false if `piece` stopped.
#[inline(never)]
fn envelope(
    lines: &[Seg],
    x0: f64,
    x1: f64,
    piece: &mut impl FnMut(f64, f64, f64, f64) -> bool,
) -> bool {
    let at = |l: &Seg, t: f64| l.at(x0, x1, t);
    // As in the reference: the top line is chosen a hair (δ) right of the
    // current point, so lines meeting there are ordered by what follows.
    let delta = 1e-10 * (x1 - x0);
    let pick = |t: f64| {
        let probe = t + delta;
        let mut best = 0;
        let mut vb = at(&lines[0], probe);
        for (j, l) in lines.iter().enumerate().skip(1) {
            let vj = at(l, probe);
            if vj > vb || (vj == vb && l.slope > lines[best].slope) {
                best = j;
                vb = vj;
            }
        }
        best
    };
    let mut cur = pick(x0);
    let mut t = x0;
    loop {
        let c = &lines[cur];
        let mut next: Option<f64> = None;
        for l in lines {
            if l.slope > c.slope {
                // Where l overtakes c.
                let xc = x0 + (c.ya - l.ya) / (l.slope - c.slope);
                if xc > t + delta && xc < x1 - delta && next.is_none_or(|b| xc < b) {
                    next = Some(xc);
                }
            }
        }
        match next {
            Some(xc) => {
                if !piece(t, xc, at(c, t), at(c, xc)) {
                    return false;
                }
                t = xc;
                cur = pick(xc);
            }
            None => return piece(t, x1, at(c, t), c.yb),
        }
    }
}

/// The first sweep, kept as the reference the tests compare the merged
/// sweep with: cuts `[min, max]` at every vertex and clip crossing of
/// `act` (collected, then sorted) and finds each cut's line per set by
/// search.
fn sweep_reference(
    terms: &[OTerm],
    act: &[Activated],
    min: f64,
    max: f64,
    scratch: &mut Scratch,
    piece: &mut dyn FnMut(f64, f64, f64, f64) -> bool,
) {
    let xs = &mut scratch.xs;
    xs.clear();
    xs.push(min);
    xs.push(max);
    for a in act {
        let (pts, _, _) = terms[a.term as usize]
            .pl
            .as_ref()
            .expect("piecewise linear");
        for (k, &(x, y)) in pts.iter().enumerate() {
            if x > min && x < max {
                xs.push(x);
            }
            if a.implication == Some(TNorm::Minimum) && k + 1 < pts.len() {
                let (x1, y1) = pts[k + 1];
                if x1 > x && (y - a.degree) * (y1 - a.degree) < 0.0 {
                    let xc = x + (a.degree - y) * (x1 - x) / (y1 - y);
                    if xc > min && xc < max {
                        xs.push(xc);
                    }
                }
            }
        }
    }
    xs.sort_unstable_by(|a, b| a.total_cmp(b));
    let n = xs.len();
    let lines = &mut scratch.lines;
    for k in 0..n - 1 {
        let (x0, x1) = (xs[k], xs[k + 1]);
        if x1 <= x0 {
            continue;
        }
        let m = 0.5 * (x0 + x1);
        lines.clear();
        lines.push((0.0, 0.0));
        for a in act {
            let t = &terms[a.term as usize];
            let (pts, left, right) = t.pl.as_ref().expect("piecewise linear");
            // Outside a zero-footed term's support its line is the zero line.
            if *left == 0.0 && *right == 0.0 && (m < pts[0].0 || m > pts[pts.len() - 1].0) {
                continue;
            }
            lines.push(line_at(t, a, m));
        }
        // Upper envelope of lines on [x0, x1] by slope sweep. The line on
        // top is chosen a hair (δ) right of the current point, so lines that
        // meet there (e.g. a term rising from the zero line) are ordered by
        // what follows, not by rounding noise at the meeting point.
        let at = |l: (f64, f64), x: f64| l.0 * x + l.1;
        let delta = 1e-10 * (x1 - x0);
        let pick = |x: f64| {
            let probe = x + delta;
            let mut best = 0;
            for (j, &l) in lines.iter().enumerate() {
                let (vj, vb) = (at(l, probe), at(lines[best], probe));
                if vj > vb || (vj == vb && l.0 > lines[best].0) {
                    best = j;
                }
            }
            best
        };
        let mut cur = pick(x0);
        let mut x = x0;
        loop {
            let c = lines[cur];
            let mut next: Option<f64> = None;
            for &l in lines.iter() {
                if l.0 > c.0 {
                    let xc = (c.1 - l.1) / (l.0 - c.0);
                    if xc > x + delta && xc < x1 - delta && next.is_none_or(|b| xc < b) {
                        next = Some(xc);
                    }
                }
            }
            match next {
                Some(xc) => {
                    if !piece(x, xc, at(c, x), at(c, xc)) {
                        return;
                    }
                    x = xc;
                    cur = pick(xc);
                }
                None => {
                    if !piece(x, x1, at(c, x), at(c, x1)) {
                        return;
                    }
                    break;
                }
            }
        }
    }
}

fn exact_envelope(
    d: Defuzzifier,
    terms: &[OTerm],
    act: &[Activated],
    min: f64,
    max: f64,
    scratch: &mut Scratch,
) -> f64 {
    match d {
        Defuzzifier::Centroid(_) => {
            if !scratch.reference {
                activated_polylines(terms, act, scratch);
                if let Some(c) = centroid_by_overlaps(scratch, min, max) {
                    return c;
                }
            }
            let (mut area, mut moment) = (0.0, 0.0);
            sweep(terms, act, min, max, scratch, |xa, xb, ya, yb| {
                let (a, m) = piece_integrals(xa, xb, ya, yb);
                area += a;
                moment += m;
                true
            });
            moment / area
        }
        Defuzzifier::Bisector(_) => {
            let mut total = 0.0;
            sweep(terms, act, min, max, scratch, |xa, xb, ya, yb| {
                total += piece_integrals(xa, xb, ya, yb).0;
                true
            });
            if total.is_nan() || total <= 0.0 {
                return f64::NAN;
            }
            let mut remaining = 0.5 * total;
            let mut result = f64::NAN;
            sweep(terms, act, min, max, scratch, |xa, xb, ya, yb| {
                let a = piece_integrals(xa, xb, ya, yb).0;
                if a < remaining {
                    remaining -= a;
                    return true;
                }
                // Solve ya·u + s·u²/2 = remaining for u in [0, xb − xa].
                let s = (yb - ya) / (xb - xa);
                let disc = (ya * ya + 2.0 * s * remaining).max(0.0);
                let denom = ya + disc.sqrt();
                let u = if denom > 0.0 {
                    2.0 * remaining / denom
                } else {
                    0.0
                };
                result = xa + u.min(xb - xa);
                false
            });
            result
        }
        Defuzzifier::SmallestOfMaximum(_)
        | Defuzzifier::LargestOfMaximum(_)
        | Defuzzifier::MeanOfMaximum(_) => {
            let mut ymax = f64::NEG_INFINITY;
            sweep(terms, act, min, max, scratch, |_, _, ya, yb| {
                ymax = ymax.max(ya).max(yb);
                true
            });
            let tol = 1e-12 * ymax.abs().max(1.0);
            let (mut first, mut last, mut plateau_end) = (f64::NAN, f64::NAN, f64::NAN);
            let mut on_plateau = false;
            let mut plateau_done = false;
            sweep(terms, act, min, max, scratch, |xa, xb, ya, yb| {
                let (ha, hb) = (ya >= ymax - tol, yb >= ymax - tol);
                if first.is_nan() && (ha || hb) {
                    first = if ha { xa } else { xb };
                    plateau_end = first;
                    on_plateau = true;
                }
                if on_plateau && !plateau_done {
                    if ha && hb {
                        plateau_end = xb;
                    } else if first != xb {
                        plateau_done = true;
                    }
                }
                if hb {
                    last = xb;
                } else if ha {
                    last = xa;
                }
                true
            });
            match d {
                Defuzzifier::SmallestOfMaximum(_) => first,
                Defuzzifier::LargestOfMaximum(_) => last,
                _ => 0.5 * (first + plateau_end),
            }
        }
        _ => f64::NAN,
    }
}

/// Adaptive Simpson quadrature to about 1e-10 (fallback for curved sets).
fn simpson(f: &dyn Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    #[allow(clippy::too_many_arguments)]
    fn rec(
        f: &dyn Fn(f64) -> f64,
        a: f64,
        b: f64,
        fa: f64,
        fm: f64,
        fb: f64,
        whole: f64,
        eps: f64,
        depth: u32,
    ) -> f64 {
        let m = 0.5 * (a + b);
        let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
        let (flm, frm) = (f(lm), f(rm));
        let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
        let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
        let delta = left + right - whole;
        if depth == 0 || delta.abs() <= 15.0 * eps {
            left + right + delta / 15.0
        } else {
            rec(f, a, m, fa, flm, fm, left, 0.5 * eps, depth - 1)
                + rec(f, m, b, fm, frm, fb, right, 0.5 * eps, depth - 1)
        }
    }
    // Start from 16 panels so narrow features are not missed.
    let panels = 16;
    let h = (b - a) / panels as f64;
    let mut total = 0.0;
    for i in 0..panels {
        let (pa, pb) = (a + i as f64 * h, a + (i + 1) as f64 * h);
        let (fa, fm, fb) = (f(pa), f(0.5 * (pa + pb)), f(pb));
        let whole = (pb - pa) / 6.0 * (fa + 4.0 * fm + fb);
        total += rec(f, pa, pb, fa, fm, fb, whole, 1e-10 * (b - a), 24);
    }
    total
}

#[cfg(test)]
mod tests {
    //! The merged sweep against the reference sweep and against dense
    //! midpoint sampling, on random piecewise-linear sets and degrees.
    use super::*;
    use crate::term::Term;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_term(rng: &mut ChaCha8Rng) -> OTerm {
        let mut p: Vec<f64> = (0..4).map(|_| rng.gen_range(-12.0..12.0)).collect();
        p.sort_by(f64::total_cmp);
        // Shared vertices and jumps happen in real rule bases: snap some.
        if rng.gen_bool(0.3) {
            p[1] = p[0];
        }
        let term = match rng.gen_range(0..6) {
            0 => Term::Triangle {
                a: p[0],
                b: p[1],
                c: p[3],
            },
            1 => Term::Trapezoid {
                a: p[0],
                b: p[1],
                c: p[2],
                d: p[3],
            },
            2 => Term::Rectangle {
                start: p[0],
                end: p[2],
            },
            3 => Term::Ramp {
                start: p[1],
                end: p[3],
            },
            4 => Term::Ramp {
                start: p[3],
                end: p[1],
            },
            _ => Term::Discrete {
                points: vec![
                    (p[0], rng.gen_range(0.0..1.0)),
                    (p[1], rng.gen_range(0.0..1.0)),
                    (p[2], rng.gen_range(0.0..1.0)),
                    (p[3], rng.gen_range(0.0..1.0)),
                ],
            },
        };
        let height = if rng.gen_bool(0.8) {
            1.0
        } else {
            rng.gen_range(0.2..1.0)
        };
        OTerm {
            pl: term.breakpoints(height),
            term,
            height,
            formula: None,
        }
    }

    fn case(rng: &mut ChaCha8Rng) -> (Vec<OTerm>, Vec<Activated>) {
        let terms: Vec<OTerm> = (0..rng.gen_range(1..7)).map(|_| random_term(rng)).collect();
        let imp = if rng.gen_bool(0.5) {
            TNorm::Minimum
        } else {
            TNorm::AlgebraicProduct
        };
        let act = (0..rng.gen_range(1..6))
            .map(|_| Activated {
                term: rng.gen_range(0..terms.len()) as u32,
                degree: if rng.gen_bool(0.1) {
                    1.0
                } else {
                    rng.gen_range(0.01..1.0)
                },
                implication: Some(imp),
            })
            .collect();
        (terms, act)
    }

    fn scratch(terms: &[OTerm], act: &[Activated], reference: bool) -> Scratch {
        let points = terms
            .iter()
            .map(|t| t.pl.as_ref().map_or(0, |p| p.0.len()))
            .max()
            .unwrap_or(0);
        let mut s = Scratch::new(act.len(), points, terms, None, -10.0, 10.0);
        s.reference = reference;
        s
    }

    #[test]
    fn merged_sweep_equals_reference_and_sampling() {
        use crate::DefuzzifierKind as K;
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let (min, max) = (-10.0, 10.0);
        for _ in 0..400 {
            let (terms, act) = case(&mut rng);
            let mut fast = scratch(&terms, &act, false);
            let mut reference = scratch(&terms, &act, true);
            for kind in [
                K::Centroid,
                K::Bisector,
                K::SmallestOfMaximum,
                K::LargestOfMaximum,
                K::MeanOfMaximum,
                K::CenterOfSums,
            ] {
                let d = Defuzzifier::integral(kind, Resolution::Exact).unwrap();
                let agg = Some(SNorm::Maximum);
                let a = defuzzify(d, &terms, &act, agg, min, max, &mut fast);
                let b = defuzzify(d, &terms, &act, agg, min, max, &mut reference);
                assert!(
                    a == b || (a.is_nan() && b.is_nan()) || (a - b).abs() < 1e-9,
                    "{kind:?}: merged {a}, reference {b}\n{terms:?}\n{act:?}"
                );
                if kind == K::Centroid && a.is_finite() {
                    // Independent check: 50 000 midpoint samples.
                    let n = 50_000;
                    let h = (max - min) / n as f64;
                    let (mut area, mut moment) = (0.0, 0.0);
                    for i in 0..n {
                        let x = min + (i as f64 + 0.5) * h;
                        let y = aggregated(&terms, &act, SNorm::Maximum, x);
                        area += y;
                        moment += x * y;
                    }
                    if area * h > 0.5 {
                        let c = moment / area;
                        assert!((a - c).abs() < 5e-3, "centroid {a}, sampled {c}");
                    }
                }
            }
        }
    }
}

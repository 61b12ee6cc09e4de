//! Fuzzy relational identification (thesis ch. 2 §4, the third method).
//!
//! A process `S(t) × U(t) → S(t+T)` is modelled by a fuzzy relation `R`
//! over reference fuzzy sets: one [`Partition`] per antecedent variable
//! (e.g. the state `S(t)` and the input `U(t)`) and one for the consequent
//! `S(t+T)`. Every measured data set is a possible rule; learning updates
//!
//! `μ_R'(i, j, k) = max(D · μ_R(i, j, k), min(μ_Si(s), μ_Uj(u), μ_S'k(s')))`
//!
//! but only in the cells whose antecedent confidence
//! `min(μ_Si(s), μ_Uj(u))` exceeds the threshold `θ`, so the forgetting
//! factor `D < 1` lets old rules decay where new data arrive without
//! erasing regions the data do not visit. Prediction is the max-min
//! composition `μ(k) = max_ij min(μ_Si(s), μ_Uj(u), μ_R(i, j, k))`,
//! defuzzified by the centre average `Σ μ(k)·c_k / Σ μ(k)` over the
//! consequent sets' centres `c_k`.
//!
//! ```
//! use fuzzynav_fuzzy::relational::{Partition, RelationalModel};
//!
//! // Plant: s' = 0.7 s + 0.3 u on [-1, 1].
//! let p = || Partition::uniform(-1.0, 1.0, 9).unwrap();
//! let mut model = RelationalModel::new(vec![p(), p()], p(), 0.98, 0.1)?;
//! for i in 0..=40 {
//!     for j in 0..=40 {
//!         let (s, u) = (-1.0 + i as f64 / 20.0, -1.0 + j as f64 / 20.0);
//!         model.learn(&[s, u], 0.7 * s + 0.3 * u)?;
//!     }
//! }
//! let predicted = model.predict(&[0.5, -0.5])?;
//! assert!((predicted - 0.2).abs() < 0.1);
//! # Ok::<(), fuzzynav_fuzzy::relational::RelationalError>(())
//! ```

use crate::term::Term;
use thiserror::Error;

/// Invalid settings or data for a relational model.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RelationalError {
    /// A partition needs at least two sets over an ordered, finite range.
    #[error("partition: need at least 2 sets over a finite range min < max, got {sets} sets over [{min}, {max}]")]
    BadPartition {
        /// Sets requested.
        sets: usize,
        /// Range minimum.
        min: f64,
        /// Range maximum.
        max: f64,
    },
    /// `D` must be in (0, 1] and `θ` in [0, 1).
    #[error("forgetting factor D must be in (0, 1] and threshold θ in [0, 1); got D = {forgetting}, θ = {threshold}")]
    BadParameters {
        /// D.
        forgetting: f64,
        /// θ.
        threshold: f64,
    },
    /// The model has no antecedent partitions, or too many cells.
    #[error("a relational model needs 1 to 6 antecedent partitions and at most 2^24 cells")]
    BadShape,
    /// Wrong number of antecedent values.
    #[error("expected {expected} antecedent values, got {found}")]
    Arity {
        /// Antecedent count.
        expected: usize,
        /// Values given.
        found: usize,
    },
    /// A value is NaN or infinite.
    #[error("data values must be finite, got {0}")]
    NotFinite(f64),
}

/// Reference fuzzy sets over one variable, with their centres.
#[derive(Debug, Clone, PartialEq)]
pub struct Partition {
    /// The sets.
    pub sets: Vec<Term>,
    /// Each set's centre (where its membership is 1), for defuzzification.
    pub centres: Vec<f64>,
}

impl Partition {
    /// `n` triangles with peaks evenly spaced from `min` to `max`, each
    /// reaching 0 at its neighbours' peaks (memberships sum to 1 inside
    /// the range); the end sets are shoulders that stay 1 beyond the range.
    pub fn uniform(min: f64, max: f64, n: usize) -> Result<Partition, RelationalError> {
        if n < 2 || !(min.is_finite() && max.is_finite() && min < max) {
            return Err(RelationalError::BadPartition { sets: n, min, max });
        }
        let step = (max - min) / (n - 1) as f64;
        let centres: Vec<f64> = (0..n).map(|i| min + i as f64 * step).collect();
        let sets = centres
            .iter()
            .enumerate()
            .map(|(i, &c)| {
                let a = if i == 0 { f64::NEG_INFINITY } else { c - step };
                let b = if i == n - 1 { f64::INFINITY } else { c + step };
                Term::Triangle { a, b: c, c: b }
            })
            .collect();
        Ok(Partition { sets, centres })
    }

    /// Memberships of `x` in every set.
    pub fn memberships(&self, x: f64, out: &mut [f64]) {
        for (o, s) in out.iter_mut().zip(&self.sets) {
            *o = s.membership(x);
        }
    }

    /// Number of sets.
    pub fn len(&self) -> usize {
        self.sets.len()
    }

    /// True if there are no sets.
    pub fn is_empty(&self) -> bool {
        self.sets.is_empty()
    }
}

/// A fuzzy relational model learnt from input/output data.
#[derive(Debug, Clone)]
pub struct RelationalModel {
    antecedents: Vec<Partition>,
    consequent: Partition,
    forgetting: f64,
    threshold: f64,
    /// μ_R over (antecedent cells, consequent set), consequent fastest.
    relation: Vec<f64>,
    cells: usize,
    updates: usize,
}

impl RelationalModel {
    /// A model with an empty relation. `forgetting` is the thesis's `D`
    /// (1 = never forget), `threshold` its `θ`.
    pub fn new(
        antecedents: Vec<Partition>,
        consequent: Partition,
        forgetting: f64,
        threshold: f64,
    ) -> Result<RelationalModel, RelationalError> {
        if !(forgetting > 0.0 && forgetting <= 1.0 && (0.0..1.0).contains(&threshold)) {
            return Err(RelationalError::BadParameters {
                forgetting,
                threshold,
            });
        }
        if antecedents.is_empty() || antecedents.len() > 6 {
            return Err(RelationalError::BadShape);
        }
        let mut cells = 1usize;
        for p in &antecedents {
            if p.len() < 2 {
                return Err(RelationalError::BadShape);
            }
            cells = cells
                .checked_mul(p.len())
                .ok_or(RelationalError::BadShape)?;
        }
        let size = cells
            .checked_mul(consequent.len())
            .filter(|&s| s <= 1 << 24)
            .ok_or(RelationalError::BadShape)?;
        Ok(RelationalModel {
            antecedents,
            consequent,
            forgetting,
            threshold,
            relation: vec![0.0; size],
            cells,
            updates: 0,
        })
    }

    /// The relation `μ_R`, antecedent cells in row-major order (last
    /// antecedent fastest), consequent set fastest of all.
    pub fn relation(&self) -> &[f64] {
        &self.relation
    }

    /// How many cell updates learning has made (cells above θ).
    pub fn updates(&self) -> usize {
        self.updates
    }

    fn check(&self, inputs: &[f64]) -> Result<(), RelationalError> {
        if inputs.len() != self.antecedents.len() {
            return Err(RelationalError::Arity {
                expected: self.antecedents.len(),
                found: inputs.len(),
            });
        }
        if let Some(&v) = inputs.iter().find(|v| !v.is_finite()) {
            return Err(RelationalError::NotFinite(v));
        }
        Ok(())
    }

    /// Antecedent confidence `min_v μ_v(x_v)` of every cell.
    fn confidences(&self, inputs: &[f64]) -> Vec<f64> {
        let mut conf = vec![1.0f64; self.cells];
        let mut stride = self.cells;
        let mut mu: Vec<f64> = Vec::new();
        for (p, &x) in self.antecedents.iter().zip(inputs) {
            mu.resize(p.len(), 0.0);
            p.memberships(x, &mut mu);
            stride /= p.len();
            for (cell, c) in conf.iter_mut().enumerate() {
                let idx = (cell / stride) % p.len();
                *c = c.min(mu[idx]);
            }
        }
        conf
    }

    /// Learns from one data set: antecedent values and the observed output.
    pub fn learn(&mut self, inputs: &[f64], output: f64) -> Result<(), RelationalError> {
        self.check(inputs)?;
        if !output.is_finite() {
            return Err(RelationalError::NotFinite(output));
        }
        let conf = self.confidences(inputs);
        let nk = self.consequent.len();
        let mut out_mu = vec![0.0; nk];
        self.consequent.memberships(output, &mut out_mu);
        for (cell, &c) in conf.iter().enumerate() {
            if c > self.threshold {
                self.updates += 1;
                let row = &mut self.relation[cell * nk..(cell + 1) * nk];
                for (r, &m) in row.iter_mut().zip(&out_mu) {
                    *r = (self.forgetting * *r).max(c.min(m));
                }
            }
        }
        Ok(())
    }

    /// The predicted fuzzy output: degree of each consequent set (max-min composition).
    pub fn predict_set(&self, inputs: &[f64]) -> Result<Vec<f64>, RelationalError> {
        self.check(inputs)?;
        let conf = self.confidences(inputs);
        let nk = self.consequent.len();
        let mut out = vec![0.0f64; nk];
        for (cell, &c) in conf.iter().enumerate() {
            if c > 0.0 {
                let row = &self.relation[cell * nk..(cell + 1) * nk];
                for (o, &r) in out.iter_mut().zip(row) {
                    *o = o.max(c.min(r));
                }
            }
        }
        Ok(out)
    }

    /// The predicted crisp output (centre average of [`Self::predict_set`]);
    /// NaN where the relation holds nothing for these inputs.
    pub fn predict(&self, inputs: &[f64]) -> Result<f64, RelationalError> {
        let mu = self.predict_set(inputs)?;
        let (mut num, mut den) = (0.0, 0.0);
        for (m, c) in mu.iter().zip(&self.consequent.centres) {
            num += m * c;
            den += m;
        }
        Ok(if den > 0.0 { num / den } else { f64::NAN })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_partition_sums_to_one() {
        let p = Partition::uniform(-1.0, 1.0, 5).unwrap();
        let mut mu = vec![0.0; 5];
        for i in 0..=100 {
            p.memberships(-1.0 + i as f64 / 50.0, &mut mu);
            assert!((mu.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        }
        p.memberships(5.0, &mut mu);
        assert_eq!(mu[4], 1.0, "shoulder beyond the range");
        assert!(Partition::uniform(1.0, 1.0, 3).is_err());
        assert!(Partition::uniform(0.0, 1.0, 1).is_err());
    }

    #[test]
    fn threshold_protects_unvisited_cells() {
        let p = || Partition::uniform(0.0, 1.0, 3).unwrap();
        let mut m = RelationalModel::new(vec![p()], p(), 0.5, 0.3).unwrap();
        m.learn(&[0.0], 0.0).unwrap();
        let before = m.relation().to_vec();
        assert_eq!(before[0], 1.0);
        // Data at x = 1 have confidence 0 in the cell of set 0: untouched.
        for _ in 0..10 {
            m.learn(&[1.0], 1.0).unwrap();
        }
        assert_eq!(m.relation()[0], 1.0);
        // Data at x = 0 with another output: the old rule decays by D.
        m.learn(&[0.0], 1.0).unwrap();
        assert_eq!(m.relation()[0], 0.5);
        assert_eq!(m.relation()[2], 1.0);
        assert!(RelationalModel::new(vec![p()], p(), 0.0, 0.1).is_err());
        assert!(m.learn(&[f64::NAN], 0.0).is_err());
        assert!(m.predict(&[0.0, 1.0]).is_err());
    }
}

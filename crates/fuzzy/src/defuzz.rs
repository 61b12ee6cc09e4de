//! Defuzzifiers: how an output's aggregated fuzzy set becomes one number.
//!
//! Integral defuzzifiers take a [`Resolution`]: [`Resolution::Samples`]
//! reproduces fuzzylite 6.0 bit for bit (midpoint rule,
//! `xᵢ = min + (i + ½)(max − min)/N`); [`Resolution::Exact`] integrates the
//! clipped or scaled piecewise-linear pieces analytically — no sampling error
//! at all — and falls back to adaptive quadrature for curved shapes.

use crate::registry::DefuzzifierKind;

/// fuzzylite's default number of samples for integral defuzzifiers.
pub const DEFAULT_RESOLUTION: u32 = 100;

/// How an integral defuzzifier integrates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Resolution {
    /// Analytic integration of piecewise-linear sets (exact up to rounding)
    /// with `Minimum`/`AlgebraicProduct` implication and `Maximum`
    /// aggregation (any aggregation for centre of sums). Other sets fall back
    /// to adaptive Simpson quadrature (about 1e-10 × range): accurate but
    /// slow (hundreds of µs), so prefer `Samples` for curved output terms.
    Exact,
    /// Midpoint rule with this many samples over the output range (fuzzylite).
    Samples(u32),
}

impl Default for Resolution {
    fn default() -> Self {
        Resolution::Samples(DEFAULT_RESOLUTION)
    }
}

/// Which formula a weighted defuzzifier applies to each activated term.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum WeightedKind {
    /// Decide from the first activated term: `Constant`/`Linear`/`Function`
    /// → Takagi–Sugeno, monotonic shapes → Tsukamoto (fuzzylite's rule).
    #[default]
    Automatic,
    /// `z = term value` (Constant, Linear, Function(w), or membership(w)).
    TakagiSugeno,
    /// `z = x` where the monotonic term's membership equals the activation `w`.
    Tsukamoto,
}

impl WeightedKind {
    /// Name as written in FLL.
    pub fn name(self) -> &'static str {
        match self {
            WeightedKind::Automatic => "Automatic",
            WeightedKind::TakagiSugeno => "TakagiSugeno",
            WeightedKind::Tsukamoto => "Tsukamoto",
        }
    }
    /// Looks a name up (ASCII case-insensitive).
    pub fn from_name(name: &str) -> Option<WeightedKind> {
        [
            WeightedKind::Automatic,
            WeightedKind::TakagiSugeno,
            WeightedKind::Tsukamoto,
        ]
        .into_iter()
        .find(|k| k.name().eq_ignore_ascii_case(name))
    }
}

/// A defuzzification method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Defuzzifier {
    /// Centre of gravity of the aggregated set (thesis §3.3.1).
    Centroid(Resolution),
    /// Centre of sums (thesis §3.3.2): `Σᵢ ∫x μᵢ / Σᵢ ∫μᵢ` over the activated
    /// sets individually, so overlaps count twice; ignores the aggregation.
    CenterOfSums(Resolution),
    /// The x that splits the aggregated area in halves.
    Bisector(Resolution),
    /// Smallest x of maximum membership.
    SmallestOfMaximum(Resolution),
    /// Mean of maximum; fuzzylite 6.0: midpoint of the FIRST plateau of maxima.
    MeanOfMaximum(Resolution),
    /// Largest x of maximum membership.
    LargestOfMaximum(Resolution),
    /// `Σ w·z / Σ w` over activated terms (Takagi–Sugeno, Tsukamoto).
    WeightedAverage(WeightedKind),
    /// `Σ w·z` over activated terms.
    WeightedSum(WeightedKind),
}

impl Defuzzifier {
    /// Registry kind (for the name).
    pub fn kind(&self) -> DefuzzifierKind {
        match self {
            Defuzzifier::Centroid(_) => DefuzzifierKind::Centroid,
            Defuzzifier::CenterOfSums(_) => DefuzzifierKind::CenterOfSums,
            Defuzzifier::Bisector(_) => DefuzzifierKind::Bisector,
            Defuzzifier::SmallestOfMaximum(_) => DefuzzifierKind::SmallestOfMaximum,
            Defuzzifier::MeanOfMaximum(_) => DefuzzifierKind::MeanOfMaximum,
            Defuzzifier::LargestOfMaximum(_) => DefuzzifierKind::LargestOfMaximum,
            Defuzzifier::WeightedAverage(_) => DefuzzifierKind::WeightedAverage,
            Defuzzifier::WeightedSum(_) => DefuzzifierKind::WeightedSum,
        }
    }
    /// The integral defuzzifier's resolution, `None` for weighted ones.
    pub fn resolution(&self) -> Option<Resolution> {
        match *self {
            Defuzzifier::Centroid(r)
            | Defuzzifier::CenterOfSums(r)
            | Defuzzifier::Bisector(r)
            | Defuzzifier::SmallestOfMaximum(r)
            | Defuzzifier::MeanOfMaximum(r)
            | Defuzzifier::LargestOfMaximum(r) => Some(r),
            _ => None,
        }
    }
    /// Builds an integral defuzzifier of `kind`; `None` for weighted kinds.
    pub fn integral(kind: DefuzzifierKind, r: Resolution) -> Option<Defuzzifier> {
        Some(match kind {
            DefuzzifierKind::Centroid => Defuzzifier::Centroid(r),
            DefuzzifierKind::CenterOfSums => Defuzzifier::CenterOfSums(r),
            DefuzzifierKind::Bisector => Defuzzifier::Bisector(r),
            DefuzzifierKind::SmallestOfMaximum => Defuzzifier::SmallestOfMaximum(r),
            DefuzzifierKind::MeanOfMaximum => Defuzzifier::MeanOfMaximum(r),
            DefuzzifierKind::LargestOfMaximum => Defuzzifier::LargestOfMaximum(r),
            _ => return None,
        })
    }
    /// Builds a weighted defuzzifier of `kind`; `None` for integral kinds.
    pub fn weighted(kind: DefuzzifierKind, w: WeightedKind) -> Option<Defuzzifier> {
        match kind {
            DefuzzifierKind::WeightedAverage => Some(Defuzzifier::WeightedAverage(w)),
            DefuzzifierKind::WeightedSum => Some(Defuzzifier::WeightedSum(w)),
            _ => None,
        }
    }
}

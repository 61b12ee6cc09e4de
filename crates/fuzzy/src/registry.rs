//! The one registry of names: every term kind, norm, hedge, defuzzifier and
//! activation method is known here by fuzzylite's name plus aliases (MATLAB,
//! FCL/jFuzzyLogic spellings, thesis vocabulary). FLL, FCL and FIS readers
//! and writers all look names up here, so a name means the same thing in
//! every format. Lookup is ASCII case-insensitive; writers use [`name`]s.
//!
//! [`name`]: TermKind::name

use crate::hedge::Hedge;
use crate::norm::{SNorm, TNorm};

macro_rules! registry {
    ($(#[$meta:meta])* $ty:ident { $($variant:ident => $name:literal [$($alias:literal),*]),* $(,)? }) => {
        impl $ty {
            /// Every value, in registry order.
            pub const ALL: &'static [$ty] = &[$($ty::$variant),*];
            /// Canonical (fuzzylite) name, as the writers print it.
            pub fn name(self) -> &'static str {
                match self { $($ty::$variant => $name),* }
            }
            /// Other accepted spellings (MATLAB, FCL, thesis).
            pub fn aliases(self) -> &'static [&'static str] {
                match self { $($ty::$variant => &[$($alias),*]),* }
            }
            /// Looks a name or alias up, ignoring ASCII case.
            pub fn from_name(name: &str) -> Option<$ty> {
                Self::ALL.iter().copied().find(|v| {
                    v.name().eq_ignore_ascii_case(name)
                        || v.aliases().iter().any(|a| a.eq_ignore_ascii_case(name))
                })
            }
        }
        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

/// The kind of a [`crate::Term`], without parameters (for lookup by name).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum TermKind {
    Triangle,
    Trapezoid,
    Rectangle,
    Gaussian,
    GaussianProduct,
    Bell,
    Sigmoid,
    SigmoidDifference,
    SigmoidProduct,
    SFunction,
    PiFunction,
    SShape,
    ZShape,
    PiShape,
    Ramp,
    Spike,
    Cosine,
    Concave,
    Binary,
    Constant,
    Linear,
    Discrete,
    Singleton,
    Function,
}

registry!(TermKind {
    Triangle => "Triangle" ["trimf", "trian"],
    Trapezoid => "Trapezoid" ["trapmf", "trape"],
    Rectangle => "Rectangle" ["rectmf", "rect"],
    Gaussian => "Gaussian" ["gaussmf", "gauss"],
    GaussianProduct => "GaussianProduct" ["gauss2mf", "gauss2"],
    Bell => "Bell" ["gbellmf", "gbell"],
    Sigmoid => "Sigmoid" ["sigmf", "sigm"],
    SigmoidDifference => "SigmoidDifference" ["dsigmf", "dsigm"],
    SigmoidProduct => "SigmoidProduct" ["psigmf", "psigm"],
    SFunction => "SFunction" ["s-function", "sfunc"],
    PiFunction => "PiFunction" ["pi-function", "pifunc"],
    SShape => "SShape" ["smf"],
    ZShape => "ZShape" ["zmf"],
    PiShape => "PiShape" ["pimf"],
    Ramp => "Ramp" ["rampmf"],
    Spike => "Spike" ["spikemf"],
    Cosine => "Cosine" ["cosinemf"],
    Concave => "Concave" ["concavemf"],
    Binary => "Binary" ["binarymf"],
    Constant => "Constant" [],
    Linear => "Linear" [],
    Discrete => "Discrete" ["discretemf", "points"],
    Singleton => "Singleton" [],
    Function => "Function" [],
});

registry!(TNorm {
    Minimum => "Minimum" ["min", "intersection"],
    AlgebraicProduct => "AlgebraicProduct" ["prod", "product"],
    BoundedDifference => "BoundedDifference" ["bdif", "lukasiewicz"],
    DrasticProduct => "DrasticProduct" ["dprod", "drastic"],
    EinsteinProduct => "EinsteinProduct" ["eprod", "einstein"],
    HamacherProduct => "HamacherProduct" ["hprod", "hamacher"],
    NilpotentMinimum => "NilpotentMinimum" ["nmin", "nilpotent"],
});

registry!(SNorm {
    Maximum => "Maximum" ["max", "union"],
    AlgebraicSum => "AlgebraicSum" ["probor", "asum"],
    BoundedSum => "BoundedSum" ["bsum"],
    DrasticSum => "DrasticSum" ["dsum"],
    EinsteinSum => "EinsteinSum" ["esum"],
    HamacherSum => "HamacherSum" ["hsum"],
    NilpotentMaximum => "NilpotentMaximum" ["nmax"],
    NormalizedSum => "NormalizedSum" ["nsum"],
    UnboundedSum => "UnboundedSum" ["sum", "usum"],
});

registry!(Hedge {
    Any => "any" [],
    Extremely => "extremely" ["intensification", "intensify", "int"],
    Not => "not" ["complement"],
    Seldom => "seldom" [],
    Somewhat => "somewhat" ["dilation", "dil", "more_or_less", "fairly"],
    Very => "very" ["concentration", "con"],
});

/// The kind of a [`crate::Defuzzifier`], without its settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum DefuzzifierKind {
    Centroid,
    CenterOfSums,
    Bisector,
    SmallestOfMaximum,
    MeanOfMaximum,
    LargestOfMaximum,
    WeightedAverage,
    WeightedSum,
}

registry!(DefuzzifierKind {
    Centroid => "Centroid" ["cog", "center_of_gravity"],
    CenterOfSums => "CenterOfSums" ["cos", "centre_of_sums", "centreofsums"],
    Bisector => "Bisector" ["coa"],
    SmallestOfMaximum => "SmallestOfMaximum" ["som", "lm"],
    MeanOfMaximum => "MeanOfMaximum" ["mom", "mm"],
    LargestOfMaximum => "LargestOfMaximum" ["lom", "rm"],
    WeightedAverage => "WeightedAverage" ["wtaver", "cogs"],
    WeightedSum => "WeightedSum" ["wtsum"],
});

/// The kind of an [`crate::Activation`] method, without its settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum ActivationKind {
    General,
    Threshold,
    First,
    Last,
    Highest,
    Lowest,
    Proportional,
}

registry!(ActivationKind {
    General => "General" [],
    Threshold => "Threshold" [],
    First => "First" [],
    Last => "Last" [],
    Highest => "Highest" [],
    Lowest => "Lowest" [],
    Proportional => "Proportional" [],
});

//! Membership functions at their key points, norm and hedge laws, and the
//! one name registry.

use fuzzynav_fuzzy::*;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

fn t(kind: &str, p: &[f64]) -> Term {
    Term::from_parameters(TermKind::from_name(kind).unwrap(), p)
        .unwrap()
        .0
}

#[test]
fn piecewise_linear_shapes() {
    let tri = Term::triangle(0.0, 1.0, 3.0).unwrap();
    for (x, m) in [
        (-1.0, 0.0),
        (0.0, 0.0),
        (0.5, 0.5),
        (1.0, 1.0),
        (2.0, 0.5),
        (3.0, 0.0),
        (4.0, 0.0),
    ] {
        assert!(close(tri.membership(x), m), "triangle at {x}");
    }
    let trap = Term::trapezoid(0.0, 1.0, 2.0, 4.0).unwrap();
    for (x, m) in [(0.5, 0.5), (1.5, 1.0), (3.0, 0.5), (4.5, 0.0)] {
        assert!(close(trap.membership(x), m), "trapezoid at {x}");
    }
    let rect = Term::rectangle(1.0, 2.0).unwrap();
    assert_eq!(
        (
            rect.membership(0.9),
            rect.membership(1.5),
            rect.membership(2.1)
        ),
        (0.0, 1.0, 0.0)
    );
    let up = Term::ramp(0.0, 2.0).unwrap();
    let down = Term::ramp(2.0, 0.0).unwrap();
    assert!(close(up.membership(0.5), 0.25) && close(down.membership(0.5), 0.75));
    assert_eq!((up.membership(-1.0), up.membership(3.0)), (0.0, 1.0));
    let d = Term::discrete(vec![(0.0, 0.2), (1.0, 1.0), (3.0, 0.0)]).unwrap();
    assert!(close(d.membership(0.5), 0.6) && close(d.membership(2.0), 0.5));
    assert!(
        close(d.membership(-5.0), 0.2),
        "constant before the first point"
    );
    let b = t("Binary", &[1.0, f64::INFINITY]);
    assert_eq!((b.membership(0.5), b.membership(1.5)), (0.0, 1.0));
    let s = Term::singleton(2.0).unwrap();
    assert_eq!((s.membership(2.0), s.membership(2.1)), (1.0, 0.0));
    // Shoulders with infinite feet.
    let shoulder = Term::triangle(f64::NEG_INFINITY, 0.0, 1.0).unwrap();
    assert_eq!(shoulder.membership(-100.0), 1.0);
}

#[test]
fn curved_shapes() {
    let g = Term::gaussian(1.0, 0.5).unwrap();
    assert!(close(g.membership(1.0), 1.0) && close(g.membership(1.5), (-0.5f64).exp()));
    let gp = t("GaussianProduct", &[1.0, 0.5, 2.0, 1.0]);
    assert!(close(gp.membership(1.5), 1.0), "flat between the means");
    assert!(close(gp.membership(3.0), (-0.5f64).exp()));
    let bell = t("Bell", &[0.0, 2.0, 3.0]);
    assert!(close(bell.membership(0.0), 1.0) && close(bell.membership(2.0), 0.5));
    let sig = t("Sigmoid", &[1.0, 4.0]);
    assert!(close(sig.membership(1.0), 0.5) && sig.membership(3.0) > 0.999);
    let sd = t("SigmoidDifference", &[1.0, 10.0, 10.0, 3.0]);
    assert!(sd.membership(2.0) > 0.99 && sd.membership(-1.0) < 0.01 && sd.membership(5.0) < 0.01);
    let sp = t("SigmoidProduct", &[1.0, 10.0, -10.0, 3.0]);
    assert!(sp.membership(2.0) > 0.99 && sp.membership(4.0) < 0.01);
    let ss = t("SShape", &[0.0, 2.0]);
    assert!(
        close(ss.membership(1.0), 0.5)
            && close(ss.membership(0.5), 0.125)
            && close(ss.membership(1.5), 0.875)
    );
    let zs = t("ZShape", &[0.0, 2.0]);
    assert!(close(zs.membership(0.5), 0.875) && close(zs.membership(2.5), 0.0));
    let ps = t("PiShape", &[0.0, 1.0, 2.0, 3.0]);
    assert!(
        close(ps.membership(0.5), 0.5)
            && close(ps.membership(1.5), 1.0)
            && close(ps.membership(2.5), 0.5)
    );
    let spike = t("Spike", &[1.0, 10.0]);
    assert!(close(spike.membership(1.0), 1.0) && close(spike.membership(2.0), (-1.0f64).exp()));
    let cos = t("Cosine", &[0.0, 2.0]);
    assert!(
        close(cos.membership(0.0), 1.0)
            && close(cos.membership(0.5), 0.5)
            && cos.membership(1.0).abs() < 1e-12
    );
    let conc = t("Concave", &[0.5, 1.0]);
    assert!(
        close(conc.membership(0.5), 0.5)
            && close(conc.membership(1.0), 1.0)
            && close(conc.membership(2.0), 1.0)
    );
    let f = Term::function("x^2 + 1").unwrap();
    assert!(close(f.membership(2.0), 5.0));
    assert_eq!(Term::constant(3.5).unwrap().membership(0.0), 3.5);
    assert!(close(
        t("Linear", &[2.0, -1.0, 0.5]).linear_value(&[1.0, 3.0]),
        -0.5
    ));
}

#[test]
fn thesis_s_and_pi_functions() {
    // S(x; a, b, c), b = (a + c)/2, standard form (DESIGN.md).
    let (a, c) = (2.0, 6.0);
    let s = Term::s_function(a, c).unwrap();
    let formula = |x: f64| {
        let b = 0.5 * (a + c);
        if x <= a {
            0.0
        } else if x <= b {
            2.0 * ((x - a) / (c - a)).powi(2)
        } else if x <= c {
            1.0 - 2.0 * ((x - c) / (c - a)).powi(2)
        } else {
            1.0
        }
    };
    for i in 0..=80 {
        let x = i as f64 * 0.1;
        assert!(close(s.membership(x), formula(x)), "S at {x}");
    }
    assert_eq!(
        (s.membership(2.0), s.membership(4.0), s.membership(6.0)),
        (0.0, 0.5, 1.0)
    );
    // Monotone, continuous: the printed typo would give -1 at x = c.
    let mut last = -1.0;
    for i in 0..=400 {
        let v = s.membership(1.0 + i as f64 * 0.0175);
        assert!(v >= last - 1e-15 && (0.0..=1.0).contains(&v));
        last = v;
    }
    // Π(x; b, c): 1 at c, ½ at c ± b/2, 0 beyond c ± b.
    let pi = Term::pi_function(2.0, 5.0).unwrap();
    assert_eq!(pi.membership(5.0), 1.0);
    assert!(close(pi.membership(4.0), 0.5) && close(pi.membership(6.0), 0.5));
    assert_eq!(
        (pi.membership(3.0), pi.membership(7.0), pi.membership(9.0)),
        (0.0, 0.0, 0.0)
    );
    assert!(close(pi.membership(4.5), pi.membership(5.5)), "symmetric");
}

#[test]
fn constructors_reject_bad_parameters() {
    assert!(matches!(
        Term::triangle(2.0, 1.0, 3.0),
        Err(TermError::Invalid { .. })
    ));
    assert!(Term::trapezoid(0.0, 2.0, 1.0, 3.0).is_err());
    assert!(Term::gaussian(0.0, 0.0).is_err());
    assert!(Term::gaussian(f64::NAN, 1.0).is_err());
    assert!(Term::discrete(vec![(1.0, 0.0), (0.0, 1.0)]).is_err());
    assert!(Term::s_function(3.0, 3.0).is_err());
    assert!(Term::pi_function(-1.0, 0.0).is_err());
    assert!(Term::ramp(1.0, 1.0).is_err());
    assert!(matches!(
        Term::from_parameters(TermKind::Triangle, &[0.0, 1.0]),
        Err(TermError::ParameterCount { found: 2, .. })
    ));
    let e = Term::from_parameters(TermKind::Gaussian, &[0.0, -1.0]).unwrap_err();
    assert!(e.to_string().contains("sd must be > 0"), "{e}");
    // Height is the optional last parameter.
    let (_, h) = Term::from_parameters(TermKind::Triangle, &[0.0, 1.0, 2.0, 0.5]).unwrap();
    assert_eq!(h, 0.5);
}

#[test]
fn nan_in_nan_out_for_every_shape() {
    for kind in TermKind::ALL {
        let term = match kind {
            TermKind::Function => Term::function("x").unwrap(),
            TermKind::Linear | TermKind::Constant => continue,
            _ => {
                Term::from_parameters(*kind, default_params(*kind))
                    .unwrap()
                    .0
            }
        };
        assert!(term.membership(f64::NAN).is_nan(), "{kind}");
    }
}

fn default_params(kind: TermKind) -> &'static [f64] {
    match kind {
        TermKind::Triangle => &[0.0, 1.0, 2.0],
        TermKind::Trapezoid | TermKind::PiShape => &[0.0, 1.0, 2.0, 3.0],
        TermKind::GaussianProduct => &[1.0, 0.5, 2.0, 0.5],
        TermKind::SigmoidDifference | TermKind::SigmoidProduct => &[1.0, 5.0, 5.0, 2.0],
        TermKind::Bell => &[0.0, 1.0, 2.0],
        TermKind::Discrete => &[0.0, 0.0, 1.0, 1.0],
        TermKind::Singleton | TermKind::Constant => &[1.0],
        TermKind::Binary => &[0.0, 1.0],
        _ => &[0.5, 1.0],
    }
}

#[test]
fn registry_names_round_trip_and_aliases() {
    for k in TermKind::ALL {
        assert_eq!(TermKind::from_name(k.name()), Some(*k));
        assert_eq!(TermKind::from_name(&k.name().to_uppercase()), Some(*k));
    }
    for n in TNorm::ALL {
        assert_eq!(TNorm::from_name(n.name()), Some(*n));
    }
    for n in SNorm::ALL {
        assert_eq!(SNorm::from_name(n.name()), Some(*n));
    }
    for h in Hedge::ALL {
        assert_eq!(Hedge::from_name(h.name()), Some(*h));
    }
    for d in DefuzzifierKind::ALL {
        assert_eq!(DefuzzifierKind::from_name(d.name()), Some(*d));
    }
    assert_eq!(TermKind::from_name("trimf"), Some(TermKind::Triangle));
    assert_eq!(TNorm::from_name("PROD"), Some(TNorm::AlgebraicProduct));
    assert_eq!(SNorm::from_name("probor"), Some(SNorm::AlgebraicSum));
    assert_eq!(Hedge::from_name("intensification"), Some(Hedge::Extremely));
    assert_eq!(
        DefuzzifierKind::from_name("COG"),
        Some(DefuzzifierKind::Centroid)
    );
    assert_eq!(TermKind::from_name("Triangular"), None);
    // No name or alias is claimed twice within a registry.
    let mut all: Vec<String> = TermKind::ALL
        .iter()
        .flat_map(|k| std::iter::once(k.name()).chain(k.aliases().iter().copied()))
        .map(str::to_ascii_lowercase)
        .collect();
    let n = all.len();
    all.sort();
    all.dedup();
    assert_eq!(all.len(), n);
}

#[test]
fn t_norm_and_s_norm_laws() {
    let grid: Vec<f64> = (0..=10).map(|i| i as f64 / 10.0).collect();
    for &n in TNorm::ALL {
        for &a in &grid {
            assert!(close(n.compute(a, 1.0), a), "{n}: identity at {a}");
            assert!(close(n.compute(a, 0.0), 0.0), "{n}: annihilator at {a}");
            for &b in &grid {
                let v = n.compute(a, b);
                assert!(close(v, n.compute(b, a)), "{n}: commutative");
                assert!(v <= a.min(b) + 1e-12 && v >= -1e-12, "{n}: bounded by min");
            }
        }
    }
    for &n in SNorm::ALL {
        for &a in &grid {
            assert!(close(n.compute(a, 0.0), a), "{n}: identity at {a}");
            for &b in &grid {
                let v = n.compute(a, b);
                assert!(close(v, n.compute(b, a)), "{n}: commutative");
                assert!(v >= a.max(b) - 1e-12, "{n}: at least max");
                if n != SNorm::UnboundedSum {
                    assert!(v <= 1.0 + 1e-12, "{n}: bounded");
                }
            }
        }
    }
    let (a, b) = (0.3, 0.6);
    assert!(close(TNorm::Minimum.compute(a, b), 0.3));
    assert!(close(TNorm::AlgebraicProduct.compute(a, b), 0.18));
    assert!(close(TNorm::BoundedDifference.compute(a, b), 0.0));
    assert!(close(TNorm::DrasticProduct.compute(a, b), 0.0));
    assert!(close(
        TNorm::EinsteinProduct.compute(a, b),
        0.18 / (2.0 - 0.72)
    ));
    assert!(close(TNorm::HamacherProduct.compute(a, b), 0.18 / 0.72));
    assert!(close(TNorm::NilpotentMinimum.compute(a, b), 0.0));
    assert!(close(TNorm::NilpotentMinimum.compute(0.5, 0.6), 0.5));
    assert!(close(SNorm::Maximum.compute(a, b), 0.6));
    assert!(close(SNorm::AlgebraicSum.compute(a, b), 0.72));
    assert!(close(SNorm::BoundedSum.compute(a, b), 0.9));
    assert!(close(SNorm::DrasticSum.compute(a, b), 1.0));
    assert!(close(SNorm::EinsteinSum.compute(a, b), 0.9 / 1.18));
    assert!(close(SNorm::HamacherSum.compute(a, b), (0.9 - 0.36) / 0.82));
    assert!(close(SNorm::NilpotentMaximum.compute(a, b), 0.6));
    assert!(close(SNorm::NilpotentMaximum.compute(0.5, 0.6), 1.0));
    assert!(close(SNorm::NormalizedSum.compute(a, b), 0.9));
    assert!(close(SNorm::UnboundedSum.compute(0.7, 0.6), 1.3));
}

#[test]
fn hedges_follow_the_thesis() {
    let mu = 0.64;
    assert!(close(Hedge::Very.apply(mu), mu * mu), "concentration");
    assert!(close(Hedge::Somewhat.apply(mu), 0.8), "dilation");
    assert!(close(Hedge::Not.apply(mu), 0.36), "complement");
    assert!(
        close(Hedge::Extremely.apply(0.25), 0.125),
        "intensification, lower branch"
    );
    assert!(
        close(Hedge::Extremely.apply(0.75), 1.0 - 2.0 * 0.0625),
        "upper branch"
    );
    assert!(
        close(Hedge::Seldom.apply(Hedge::Extremely.apply(0.3)), 0.3),
        "seldom inverts extremely"
    );
    assert!(close(Hedge::Seldom.apply(Hedge::Extremely.apply(0.8)), 0.8));
    assert_eq!(Hedge::Any.apply(0.0), 1.0);
}

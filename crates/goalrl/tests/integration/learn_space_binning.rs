//! Tests of `goalrl::learn::space::binning` (`crates/goalrl/src/learn/space/binning.rs`).

use goalrl::learn::space::{parse_pi, Binning, MAX_BINS};
use std::f64::consts::PI;

#[test]
fn nine_bins_have_the_papers_granularity() {
    // Section 4.4: "the range of 2π radians into 9 buckets gives the granularity of 0.7".
    let b = Binning::NINE;
    assert!((b.granularity() - 0.698).abs() < 1e-3);
    assert_eq!(b.bin(0.0), 4);
    assert_eq!(b.bin(0.34), 4);
    assert_eq!(b.bin(0.35), 5);
    assert_eq!(b.bin(-10.0), 0);
    assert_eq!(b.bin(f64::NAN), 0);
}

#[test]
fn representatives_are_bin_centres_and_edges_fall_in_the_upper_bin() {
    let b = Binning::NINE;
    let w = 2.0 * PI / 9.0;
    // Bin 4 is [-w/2, w/2): its centre is 0; the measured full speed π is in bin 8.
    assert_eq!(b.quantise(0.0), 0.0);
    assert!((b.quantise(PI) - (PI - w / 2.0)).abs() < 1e-12);
    assert!((b.quantise(-PI) - (-PI + w / 2.0)).abs() < 1e-12);
    // At an edge the value belongs to the upper bin; just below it, to the lower one.
    let edge = -PI + 5.0 * w;
    assert!((b.quantise(edge) - (edge + w / 2.0)).abs() < 1e-12);
    assert!((b.quantise(edge - 1e-9) - (edge - w / 2.0)).abs() < 1e-12);
    // Out-of-range values fall in the end bins.
    assert_eq!(b.quantise(10.0), b.quantise(PI));
    assert_eq!(Binning::Binary.quantise(0.49), 0.0);
    assert_eq!(Binning::Binary.quantise(0.5), 1.0);
}

#[test]
fn centred_values_read_a_stopped_wheel_as_0_and_full_speed_as_pi() {
    let b = Binning::Centred {
        min: -PI,
        max: PI,
        values: 9,
    };
    let step = PI / 4.0;
    assert_eq!(b.bins(), 9);
    assert_eq!(b.quantise(0.0), 0.0);
    assert_eq!(b.quantise(PI), PI);
    assert_eq!(b.quantise(-PI), -PI);
    assert!((b.granularity() - step).abs() < 1e-15);
    // The boundaries lie halfway between values; halfway belongs to the upper value.
    assert_eq!(b.bin(step / 2.0 - 1e-9), 4);
    assert_eq!(b.bin(step / 2.0 + 1e-12), 5);
    // 0.4 rad/s (Table 1's slow goals) reads 0.785 (π/4), not 0.70 as in equal bins.
    assert!((b.quantise(0.4) - step).abs() < 1e-12);
    assert_eq!(b.bin(-100.0), 0);
    assert_eq!(b.bin(100.0), 8);
    assert_eq!(b.bin(f64::NAN), 0);
    let values = b.representatives();
    assert_eq!(values.len(), 9);
    assert!(values.windows(2).all(|w| (w[1] - w[0] - step).abs() < 1e-12));
}

#[test]
fn explicit_edges_give_their_bins_and_midpoints() {
    let b = Binning::Edges {
        edges: vec![-1.0, 0.0, 0.5, 2.0],
    };
    assert_eq!(b.bins(), 3);
    assert_eq!(
        [
            b.bin(-5.0),
            b.bin(-0.1),
            b.bin(0.0),
            b.bin(0.49),
            b.bin(0.5),
            b.bin(9.0)
        ],
        [0, 0, 1, 1, 2, 2]
    );
    assert_eq!(b.bin(f64::NAN), 0);
    assert_eq!(b.representatives(), [-0.5, 0.25, 1.25]);
    assert_eq!(b.granularity(), 1.5);
    assert_eq!(b.range(), (-1.0, 2.0));
}

#[test]
fn multiples_of_pi_read_as_numbers() {
    for (text, want) in [
        ("pi", PI),
        ("-pi", -PI),
        ("pi/2", PI / 2.0),
        ("3pi/4", 0.75 * PI),
        ("-3*pi/4", -0.75 * PI),
        (" 2 pi ", 2.0 * PI),
        ("0.5pi", 0.5 * PI),
        ("π", PI),
    ] {
        assert_eq!(parse_pi(text), Some(want), "{text}");
    }
    for bad in ["", "p", "pi/0", "x*pi", "3", "pi pi", "1e999pi"] {
        assert_eq!(parse_pi(bad), None, "{bad}");
    }
    let b: Binning = toml::from_str("kind = \"uniform\"\nmin = \"-pi\"\nmax = 3.5\nbins = 4").unwrap();
    assert_eq!(
        b,
        Binning::Uniform {
            min: -PI,
            max: 3.5,
            bins: 4
        }
    );
    let b: Binning = toml::from_str("kind = \"edges\"\nedges = [\"-pi\", 0, \"pi/2\"]").unwrap();
    assert_eq!(
        b,
        Binning::Edges {
            edges: vec![-PI, 0.0, PI / 2.0]
        }
    );
    let e = toml::from_str::<Binning>("kind = \"uniform\"\nmin = \"tau\"\nmax = 1\nbins = 2")
        .unwrap_err()
        .to_string();
    assert!(e.contains("`tau` is not a number"), "{e}");
}

#[test]
fn bad_binnings_name_the_field_and_the_fix() {
    let cases = [
        (
            Binning::Uniform {
                min: 1.0,
                max: 1.0,
                bins: 3,
            },
            "f",
            "give finite min < max",
        ),
        (
            Binning::Uniform {
                min: 0.0,
                max: 1.0,
                bins: 0,
            },
            "f.bins",
            "use at least one bin",
        ),
        (
            Binning::Centred {
                min: 0.0,
                max: 1.0,
                values: 1,
            },
            "f.values",
            "at least 2 values",
        ),
        (
            Binning::Edges { edges: vec![0.0] },
            "f.edges",
            "at least two boundaries",
        ),
        (
            Binning::Edges {
                edges: vec![0.0, 2.0, 1.0],
            },
            "f.edges[2]",
            "strictly increasing",
        ),
        (
            Binning::Edges {
                edges: vec![0.0, f64::NAN],
            },
            "f.edges[1]",
            "strictly increasing",
        ),
        (
            Binning::Uniform {
                min: 0.0,
                max: 1.0,
                bins: MAX_BINS + 1,
            },
            "f",
            "use fewer bins",
        ),
    ];
    for (b, field, fix) in cases {
        let e = b.validate("s.toml", "f").unwrap_err().to_string();
        assert!(
            e.contains(&format!("s.toml: field `{field}`")) && e.contains(fix),
            "{e}"
        );
    }
    Binning::NINE.validate("s.toml", "f").unwrap();
}

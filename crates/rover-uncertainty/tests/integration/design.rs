//! The designs' contract: sizes checked where they enter, the runs and roles of Saltelli's
//! layout, and points that are a function of the design and the run index alone.

use rover_uncertainty::{Design, DesignError, MAX_BASE_SAMPLES, MAX_SOBOL_DIMS, Matrix, Role, Sampling};

const SAMPLINGS: [Sampling; 3] = [Sampling::Random, Sampling::LatinHypercube, Sampling::Sobol];

#[test]
fn sizes_outside_their_ranges_are_errors_naming_the_field() {
    let field = |result: Result<Design, DesignError>| match result {
        Err(DesignError::OutOfRange { field, .. }) => field,
        other => panic!("expected an error, got {other:?}"),
    };
    for sampling in SAMPLINGS {
        assert_eq!(field(Design::new(sampling, 0, 0, 2)), "base_samples");
        assert_eq!(field(Design::new(sampling, 0, MAX_BASE_SAMPLES + 1, 2)), "base_samples");
        assert_eq!(field(Design::new(sampling, 0, 10, 0)), "dims");
        assert!(Design::new(sampling, 0, MAX_BASE_SAMPLES, 1).is_ok());
    }
    assert_eq!(field(Design::new(Sampling::Sobol, 0, 10, MAX_SOBOL_DIMS + 1)), "dims");
    assert!(Design::new(Sampling::Sobol, 0, 10, MAX_SOBOL_DIMS).is_ok());
    assert!(Design::new(Sampling::Random, 0, 10, 10_000).is_ok());

    let message = Design::new(Sampling::Sobol, 0, 10, 501).unwrap_err().to_string();
    assert!(message.starts_with("dims: must be between 1 and 500"), "{message}");
    assert!(message.ends_with("got 501"), "{message}");
}

#[test]
fn runs_and_roles_follow_saltelli_layout() {
    let d = 3;
    let sobol = Design::new(Sampling::Sobol, 1, 8, d).unwrap();
    assert_eq!(sobol.runs(), 8 * (d + 2));
    let mut run = 0;
    for row in 0..8 {
        for matrix in [Matrix::A, Matrix::B, Matrix::Ab(0), Matrix::Ab(1), Matrix::Ab(2)] {
            assert_eq!(sobol.role(run), Role::Saltelli { row, matrix });
            assert_eq!(sobol.role(run).row(), row);
            run += 1;
        }
    }
    for sampling in [Sampling::Random, Sampling::LatinHypercube] {
        let design = Design::new(sampling, 1, 8, d).unwrap();
        assert_eq!(design.runs(), 8);
        assert_eq!(design.role(5), Role::Base { row: 5 });
    }
}

/// Saltelli's `AB_k` is `A` with column `k` from `B`, row for row: bit for bit the same
/// coordinates, since each coordinate is computed on its own from the same Sobol point.
#[test]
fn ab_rows_are_a_with_one_column_of_b() {
    let d = 4;
    let design = Design::new(Sampling::Sobol, 99, 64, d).unwrap();
    for row in [0, 1, 17, 63] {
        let base = row * (d + 2);
        let a = design.unit_point_vec(base);
        let b = design.unit_point_vec(base + 1);
        for (i, (x, y)) in a.iter().zip(&b).enumerate() {
            assert_ne!(x.to_bits(), y.to_bits(), "row {row}: A and B share column {i}");
        }
        for k in 0..d {
            let ab = design.unit_point_vec(base + 2 + k);
            for c in 0..d {
                let expected = if c == k { b[c] } else { a[c] };
                assert_eq!(ab[c].to_bits(), expected.to_bits(), "row {row}, AB_{k}, column {c}");
            }
        }
    }
}

/// A run's point depends on nothing but the design and its index: computing the runs
/// backwards, or one design's runs interleaved with another's, gives the same bits.
#[test]
fn points_do_not_depend_on_evaluation_order() {
    for sampling in SAMPLINGS {
        let design = Design::new(sampling, 5, 50, 3).unwrap();
        let other = Design::new(sampling, 6, 31, 3).unwrap();
        let forward: Vec<Vec<f64>> = (0..design.runs()).map(|r| design.unit_point_vec(r)).collect();
        let bits = |p: &[f64]| p.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        for run in (0..design.runs()).rev() {
            let _ = other.unit_point_vec(run % other.runs());
            let again = design.unit_point_vec(run);
            assert_eq!(bits(&again), bits(&forward[run]), "{sampling:?}, run {run}");
        }
        // A fresh design of the same parameters (another machine) agrees.
        let copy = Design::new(sampling, 5, 50, 3).unwrap();
        assert_eq!(bits(&copy.unit_point_vec(17)), bits(&forward[17]));
    }
}

/// A shorter output slice gets the point's first coordinates; a longer keeps the rest.
#[test]
fn output_slices_of_other_lengths_are_filled_as_far_as_they_go() {
    for sampling in SAMPLINGS {
        let design = Design::new(sampling, 3, 20, 4).unwrap();
        let full = design.unit_point_vec(9);
        let mut short = [0.0; 2];
        design.unit_point(9, &mut short);
        let bits = |p: &[f64]| p.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&short), bits(&full[..2]));
        let mut long = [-1.0; 6];
        design.unit_point(9, &mut long);
        assert_eq!(bits(&long[..4]), bits(&full));
        assert_eq!(bits(&long[4..]), bits(&[-1.0, -1.0]));
    }
}

/// Seeds, sizes and samplings each change the points.
#[test]
fn seeds_and_samplings_give_different_points() {
    let point = |sampling, seed, n| Design::new(sampling, seed, n, 2).unwrap().unit_point_vec(3);
    for sampling in SAMPLINGS {
        assert_ne!(point(sampling, 1, 16), point(sampling, 2, 16));
    }
    assert_ne!(point(Sampling::Random, 1, 16), point(Sampling::LatinHypercube, 1, 16));
    assert_ne!(point(Sampling::LatinHypercube, 1, 16), point(Sampling::LatinHypercube, 1, 17));
}

/// Runs past the design give valid points rather than panics.
#[test]
fn runs_past_the_design_are_valid_points() {
    for sampling in SAMPLINGS {
        let design = Design::new(sampling, 3, 7, 2).unwrap();
        for run in [design.runs(), design.runs() * 3 + 1, usize::MAX] {
            let p = design.unit_point_vec(run);
            assert!(p.iter().all(|&x| x > 0.0 && x < 1.0), "{sampling:?}, run {run}: {p:?}");
        }
    }
}

/// The first points of each sampling, pinned: they were printed by this implementation when
/// it was written (ChaCha8 of rand_chacha 0.9, Kensler's permutation, Joe-Kuo's direction
/// numbers and the hash-based Owen scramble, as in `src/design/`). A change here changes
/// every existing study's inputs: it needs a reason, and a note for their users.
#[test]
fn points_are_pinned() {
    let pinned: [(Sampling, [u64; 3]); 3] = [
        // 0.8342335051812243, 0.5849343027421691, 0.653823692251981
        (Sampling::Random, [0x3fea_b20a_76bf_62c1, 0x3fe2_b7c8_2492_c1fb, 0x3fe4_ec1f_a9f2_4faf]),
        // 0.3692040409753176, 0.8600612060034496, 0.991723361198158
        (Sampling::LatinHypercube, [0x3fd7_a109_fc62_8fe7, 0x3feb_859f_140a_faf6, 0x3fef_bc32_a160_cf20]),
        // 0.8779762837390098, 0.4016455399993345, 0.5873167137381415 (run 123: row 24 of AB_1)
        (Sampling::Sobol, [0x3fec_1861_b82a_5343, 0x3fd9_b48f_7eb8_68e2, 0x3fe2_cb4c_6bbc_c8cd]),
    ];
    for (sampling, bits) in pinned {
        let design = Design::new(sampling, 20_261_216, 1000, 3).unwrap();
        let p = design.unit_point_vec(123);
        let got: Vec<u64> = p.iter().map(|x| x.to_bits()).collect();
        assert_eq!(got, bits, "{sampling:?}: {p:?}");
    }
}

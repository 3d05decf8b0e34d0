//! The recursive Newton–Euler and composite-rigid-body algorithms of `support::recursive`,
//! used as the numerical baseline in the benchmarks, compute the same dynamics as the exact
//! reference for chains of both angle styles.

use exo_model_spec::chain::{AngleStyle, chain_model};
use exo_model_spec::{ParameterValues, load_str};
use exo_test_support::recursive::Chain;
use exo_test_support::reference::Reference;
use proptest::prelude::*;

fn check<const LINKS: usize>(style: AngleStyle, state: &[f64]) {
    let model = load_str(&chain_model(LINKS, style), "chain.yaml").expect("chain loads");
    let reference = Reference::new(&model, ParameterValues::new(&model, &[]).expect("parameters"));
    let chain = Chain::<LINKS>::like_model(style);
    let n = LINKS + 2;
    let (q, qd, qdd) = (&state[..n], &state[n..2 * n], &state[2 * n..3 * n]);
    let exact_m = reference.mass_matrix(q);
    let mut ours_m = vec![0.0; n * n];
    chain.mass_matrix(q, &mut ours_m);
    for i in 0..n {
        for j in 0..n {
            assert!(
                (exact_m[i][j] - ours_m[i * n + j]).abs() < 1e-10,
                "{LINKS} {style:?}: M[{i}][{j}] {} vs {}",
                ours_m[i * n + j],
                exact_m[i][j]
            );
        }
    }
    let exact = reference.equations(q, qd, qdd);
    let mut ours = vec![0.0; n];
    chain.inverse_dynamics(q, qd, qdd, &mut ours);
    for i in 0..n {
        assert!(
            (exact[i] - ours[i]).abs() < 1e-9 * exact[i].abs().max(1.0),
            "{LINKS} {style:?}: row {i}: {} vs {}",
            ours[i],
            exact[i]
        );
    }
    // M and h from one pass are the two passes' (h is the inverse dynamics at q̈ = 0).
    let (mut mass, mut bias, mut still) = (vec![0.0; n * n], vec![0.0; n], vec![0.0; n]);
    chain.mass_matrix_and_bias(q, qd, &mut mass, &mut bias);
    chain.inverse_dynamics(q, qd, &vec![0.0; n], &mut still);
    assert_eq!((mass, bias), (ours_m, still));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn recursive_algorithms_match_the_reference(links in 1usize..7, relative: bool, state in prop::collection::vec(-2.0f64..2.0, 27)) {
        let style = if relative { AngleStyle::Relative } else { AngleStyle::Absolute };
        match links {
            1 => check::<1>(style, &state),
            2 => check::<2>(style, &state),
            3 => check::<3>(style, &state),
            4 => check::<4>(style, &state),
            5 => check::<5>(style, &state),
            _ => check::<6>(style, &state),
        }
    }
}

//! A geared drive's rotor in the mass matrix, against the hand-derived value: the rotor of a
//! drive between bodies `a` and `b` turns at ω_a + G·(ω_b − ω_a), so its kinetic energy
//! ½·I_r·(c·q̇)² adds I_r·c·cᵀ to M, with c the coefficients of the rates in that sum. For
//! the knee-ankle orthosis in relative joint angles (ω_shank = φ̇_f + θ̇_a, ω_thigh = ω_shank +
//! θ̇_k, ω_trunk = ω_thigh + θ̇_h), the knee's rotor has c = (0, 0, 1, 1, G, 0) and the hip's
//! c = (0, 0, 1, 1, 1, G) over (x_a, y_a, φ_f, θ_a, θ_k, θ_h). The model with the drives, less
//! the same model with its rotors taken out, must be exactly the sum of those blocks, at any
//! pose; the bias and the input map must not change (a rotor's rate has constant
//! coefficients, so it adds nothing to h).

use exo_codegen::interpret::Interpreted;
use exo_interface::{Model, owned};

const ORTHOSIS: &str = include_str!("../../model-spec/models/knee_ankle_orthosis.yaml");
const GEAR_RATIO: f64 = 100.0;
const ROTOR: f64 = 1.8e-5;

fn interpreted(text: &str) -> Interpreted {
    let model = exo_model_spec::load_str(text, "knee_ankle_orthosis.yaml").expect("loads");
    Interpreted::new(&model).expect("interprets")
}

#[test]
fn a_rotor_adds_its_inertia_times_the_outer_product_of_its_rate_coefficients() {
    let with_rotors = interpreted(ORTHOSIS);
    let without = ORTHOSIS.replace(", rotor_inertia: I_rotor", "");
    assert_ne!(without, ORTHOSIS);
    let without = interpreted(&without);
    let knee = [0.0, 0.0, 1.0, 1.0, GEAR_RATIO, 0.0];
    let hip = [0.0, 0.0, 1.0, 1.0, 1.0, GEAR_RATIO];
    for pose in [[0.1, 0.08, 0.05, 0.3, -1.1, 0.9], [-0.2, 0.5, -0.4, -0.7, 0.2, -1.3]] {
        let rates = [0.3, -0.2, 1.1, -0.7, 2.0, 0.4];
        let ours = owned::mass_matrix(&with_rotors, &pose).unwrap();
        let base = owned::mass_matrix(&without, &pose).unwrap();
        for i in 0..6 {
            for j in 0..6 {
                let expected = ROTOR * (knee[i] * knee[j] + hip[i] * hip[j]);
                let added = ours[(i, j)] - base[(i, j)];
                assert!(
                    (added - expected).abs() <= 1e-12 * (1.0 + expected.abs()),
                    "M[{i}][{j}] gained {added}, by hand {expected}"
                );
            }
        }
        // The knee's own entry gains I_r·(G² + 1): its rotor, and the hip's carried round.
        let gained = ours[(4, 4)] - base[(4, 4)];
        assert!((gained - ROTOR * (GEAR_RATIO * GEAR_RATIO + 1.0)).abs() < 1e-12, "{gained}");
        let bias = |m: &dyn Model| owned::bias(m, &pose, &rates).unwrap();
        assert_eq!(bias(&with_rotors), bias(&without));
        assert_eq!(
            owned::input_map(&with_rotors, &pose).unwrap(),
            owned::input_map(&without, &pose).unwrap()
        );
    }
}

#[test]
fn the_drives_numbers_follow_the_parameters() {
    let mut model = interpreted(ORTHOSIS);
    let knee = model.info().actuator("knee").unwrap();
    let drive = model.drive(knee).unwrap().expect("the knee has a drive");
    assert_eq!(drive.gear_ratio, GEAR_RATIO);
    assert_eq!(drive.rotor_inertia, Some(ROTOR));
    assert_eq!((drive.max_torque, drive.max_speed), (Some(0.6), Some(628.0)));
    let ratio = model.info().parameter("gear_ratio").unwrap();
    model.set_parameters(&[(ratio, 50.0)]).unwrap();
    assert_eq!(model.drive(knee).unwrap().unwrap().gear_ratio, 50.0);
    // A ratio of zero would make the motor's torque infinite: refused.
    assert!(model.set_parameters(&[(ratio, 0.0)]).is_err());
}

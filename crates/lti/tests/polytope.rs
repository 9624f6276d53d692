//! The multilinear polytopic coordinates checked against an independent construction of the
//! box's corners from the bit convention (corner k has coordinate j at its upper end exactly
//! when bit j of k is set): the weights are nonnegative, sum to 1, reproduce the point as
//! Σ a_k v_k, and are the unit vector e_k at corner k.

use lti::polytope::{multilinear_coordinates, multilinear_coordinates_into, polytopic_coordinates};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Corner k of the box `[lower, upper]`, built from the bits of k.
fn corner(k: usize, lower: &[f64], upper: &[f64]) -> Vec<f64> {
    (0..lower.len())
        .map(|j| if k >> j & 1 == 1 { upper[j] } else { lower[j] })
        .collect()
}

fn random_box(rng: &mut ChaCha8Rng, m: usize) -> (Vec<f64>, Vec<f64>) {
    let lower: Vec<f64> = (0..m).map(|_| rng.random_range(-10.0..10.0)).collect();
    let upper = lower.iter().map(|lo| lo + rng.random_range(1e-3..20.0)).collect();
    (lower, upper)
}

#[test]
fn coordinates_are_convex_and_reproduce_the_point_from_the_bit_convention() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for m in 0..=6 {
        for _ in 0..100 {
            let (lower, upper) = random_box(&mut rng, m);
            let theta: Vec<f64> = lower
                .iter()
                .zip(&upper)
                .map(|(&lo, &hi)| rng.random_range(lo..=hi))
                .collect();
            let mut a = vec![f64::NAN; 1 << m];
            polytopic_coordinates(&theta, &lower, &upper, &mut a);
            assert!(a.iter().all(|&ak| ak >= 0.0), "m = {m}: {a:?}");
            let sum: f64 = a.iter().sum();
            assert!((sum - 1.0).abs() <= 1e-14, "m = {m}: Σ a = {sum}");
            for (j, &th) in theta.iter().enumerate() {
                let reproduced: f64 = a
                    .iter()
                    .enumerate()
                    .map(|(k, ak)| ak * corner(k, &lower, &upper)[j])
                    .sum();
                assert!(
                    (reproduced - th).abs() <= 1e-12,
                    "m = {m}, θ_{j}: {reproduced} vs {th}"
                );
            }
        }
    }
}

#[test]
fn each_corner_gets_its_unit_vector() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for m in 0..=6 {
        let (lower, upper) = random_box(&mut rng, m);
        for k in 0..1 << m {
            let mut a = vec![f64::NAN; 1 << m];
            polytopic_coordinates(&corner(k, &lower, &upper), &lower, &upper, &mut a);
            for (i, &ai) in a.iter().enumerate() {
                assert_eq!(ai, if i == k { 1.0 } else { 0.0 }, "m = {m}, corner {k}: {a:?}");
            }
        }
    }
}

/// In the unit box the two entry points agree exactly, and each weight is the product of its
/// factors written out from the bits.
#[test]
fn unit_box_coordinates_are_the_products_of_the_bit_factors() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    for m in 1..=5 {
        let t: Vec<f64> = (0..m).map(|_| rng.random::<f64>()).collect();
        let a = multilinear_coordinates(&t);
        let mut boxed = vec![0.0; 1 << m];
        polytopic_coordinates(&t, &vec![0.0; m], &vec![1.0; m], &mut boxed);
        assert_eq!(a, boxed);
        for (k, &ak) in a.iter().enumerate() {
            let product: f64 = (0..m)
                .map(|j| if k & (1 << j) != 0 { t[j] } else { 1.0 - t[j] })
                .product();
            assert!(
                (ak - product).abs() <= 1e-15,
                "m = {m}, k = {k}: {ak} vs {product}"
            );
        }
    }
}

#[test]
fn inconsistent_lengths_give_nan() {
    let mut a = [0.0; 3];
    multilinear_coordinates_into(&[0.5, 0.5], &mut a);
    assert!(a.iter().all(|v| v.is_nan()));
    let mut a = [0.0; 4];
    polytopic_coordinates(&[0.5, 0.5], &[0.0], &[1.0, 1.0], &mut a);
    assert!(a.iter().all(|v| v.is_nan()));
}

#[test]
fn theta_outside_the_box_is_clamped() {
    let (lower, upper) = ([-1.0, 0.0, 2.0], [1.0, 4.0, 3.0]);
    let mut outside = [0.0; 8];
    let mut clamped = [0.0; 8];
    polytopic_coordinates(&[5.0, 1.0, -7.0], &lower, &upper, &mut outside);
    polytopic_coordinates(&[1.0, 1.0, 2.0], &lower, &upper, &mut clamped);
    assert_eq!(outside, clamped);
    // Beyond a corner in every direction: that corner's weight is 1.
    polytopic_coordinates(&[-3.0, 9.0, 1e300], &lower, &upper, &mut outside);
    assert_eq!(outside, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
}

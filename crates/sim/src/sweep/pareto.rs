//! The Pareto front of points (x, y), both to be minimised: a point is on the front when no
//! other point is at most as large in both coordinates and smaller in one. Equal points do not
//! dominate each other; a point with a NaN or infinite coordinate is never on the front.

/// Which of `points` are on the front, by one pass in (x, y) order: a point is dominated
/// exactly when some point with a smaller (x, y) key (lexicographically, not equal to it) has
/// y at most its own.
pub fn front(points: &[(f64, f64)]) -> Vec<bool> {
    let finite = |&(x, y): &(f64, f64)| x.is_finite() && y.is_finite();
    let mut order: Vec<usize> = (0..points.len()).filter(|&i| finite(&points[i])).collect();
    order.sort_by(|&a, &b| {
        let (pa, pb) = (points[a], points[b]);
        pa.0.total_cmp(&pb.0).then(pa.1.total_cmp(&pb.1))
    });
    let mut on_front = vec![false; points.len()];
    let mut lowest_before = f64::INFINITY;
    let mut group = 0;
    while group < order.len() {
        let key = points[order[group]];
        let end = order[group..]
            .iter()
            .position(|&i| points[i] != key)
            .map_or(order.len(), |n| group + n);
        if key.1 < lowest_before {
            for &i in &order[group..end] {
                on_front[i] = true;
            }
        }
        lowest_before = lowest_before.min(key.1);
        group = end;
    }
    on_front
}

/// Whether `a` dominates `b`: no larger in either coordinate, smaller in one.
pub fn dominates(a: (f64, f64), b: (f64, f64)) -> bool {
    a.0 <= b.0 && a.1 <= b.1 && (a.0 < b.0 || a.1 < b.1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The front by its definition: not dominated by any point.
    fn brute_force(points: &[(f64, f64)]) -> Vec<bool> {
        points
            .iter()
            .map(|&p| p.0.is_finite() && p.1.is_finite() && !points.iter().any(|&q| dominates(q, p)))
            .collect()
    }

    #[test]
    fn the_quarter_circle_is_the_front_and_the_points_outside_it_are_dominated() {
        // Points on x² + y² = 1 (x, y > 0) are mutually non-dominated; each point pushed
        // outwards, (1.1 x, 1.1 y), is dominated by its own point on the circle.
        let on: Vec<(f64, f64)> = (1..10)
            .map(|i| {
                let t = i as f64 * std::f64::consts::FRAC_PI_2 / 10.0;
                (t.cos(), t.sin())
            })
            .collect();
        let mut points = on.clone();
        points.extend(on.iter().map(|&(x, y)| (1.1 * x, 1.1 * y)));
        let f = front(&points);
        assert_eq!(&f[..9], &[true; 9]);
        assert_eq!(&f[9..], &[false; 9]);
    }

    #[test]
    fn ties_duplicates_and_non_finite_points() {
        let points = [
            (1.0, 2.0),
            (1.0, 2.0),      // equal to the first: both on the front
            (1.0, 3.0),      // same x, larger y: dominated
            (2.0, 1.0),      // on the front
            (2.0, 2.0),      // dominated by (1, 2) and (2, 1)
            (0.5, f64::NAN), // never on the front, dominates nothing
            (3.0, 1.0),      // same y as (2, 1), larger x: dominated
        ];
        assert_eq!(front(&points), [true, true, false, true, false, false, false]);
        assert_eq!(front(&points), brute_force(&points));
        assert!(front(&[]).is_empty());
    }

    #[test]
    fn the_front_equals_the_brute_force_one_on_random_sets() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for n in [1, 2, 3, 5, 10, 40, 200] {
            for _ in 0..50 {
                // Coarse values make ties in x, in y and whole duplicates common.
                let points: Vec<(f64, f64)> = (0..n)
                    .map(|_| (rng.random_range(0..8) as f64, rng.random_range(0..8) as f64))
                    .collect();
                assert_eq!(front(&points), brute_force(&points), "{points:?}");
            }
        }
    }
}

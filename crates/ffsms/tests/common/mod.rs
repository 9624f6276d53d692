//! Independent reference computations for the tests: forward-mode dual numbers and the
//! system's kinematics written directly from the geometry of Table I and the panel and slosh
//! description, with exact derivatives from the dual numbers. Nothing here uses the model
//! crate's formulas; only its parameter structs are read.

#![allow(dead_code)]

use std::ops::{Add, Mul, Neg, Sub};

use ffsms::{MassAccounting, Parameters};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A number with N directional derivatives.
#[derive(Clone, Copy, Debug)]
pub struct Dual<const N: usize> {
    pub v: f64,
    pub d: [f64; N],
}

impl<const N: usize> Dual<N> {
    pub fn constant(v: f64) -> Self {
        Self { v, d: [0.0; N] }
    }
    pub fn variable(v: f64, i: usize) -> Self {
        let mut d = [0.0; N];
        d[i] = 1.0;
        Self { v, d }
    }
    pub fn with_derivatives(v: f64, d: [f64; N]) -> Self {
        Self { v, d }
    }
    pub fn sin(self) -> Self {
        let c = self.v.cos();
        Self {
            v: self.v.sin(),
            d: self.d.map(|x| c * x),
        }
    }
    pub fn cos(self) -> Self {
        let s = self.v.sin();
        Self {
            v: self.v.cos(),
            d: self.d.map(|x| -s * x),
        }
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            v: self.v + o.v,
            d: std::array::from_fn(|i| self.d[i] + o.d[i]),
        }
    }
}
impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        self + (-o)
    }
}
impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    fn neg(self) -> Self {
        Self {
            v: -self.v,
            d: self.d.map(|x| -x),
        }
    }
}
impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[expect(clippy::suspicious_arithmetic_impl, reason = "the product rule")]
    fn mul(self, o: Self) -> Self {
        Self {
            v: self.v * o.v,
            d: std::array::from_fn(|i| self.d[i] * o.v + self.v * o.d[i]),
        }
    }
}
impl<const N: usize> Mul<Dual<N>> for f64 {
    type Output = Dual<N>;
    fn mul(self, o: Dual<N>) -> Dual<N> {
        Dual {
            v: self * o.v,
            d: o.d.map(|x| self * x),
        }
    }
}

/// A planar point with dual coordinates.
pub type P<const N: usize> = [Dual<N>; 2];

pub fn padd<const N: usize>(a: P<N>, b: P<N>) -> P<N> {
    [a[0] + b[0], a[1] + b[1]]
}

/// k e(φ) = k (cos φ, sin φ).
pub fn along<const N: usize>(k: f64, phi: Dual<N>) -> P<N> {
    [k * phi.cos(), k * phi.sin()]
}

/// The base-frame vector v expressed in the inertial frame for base attitude θ.
pub fn rotate<const N: usize>(theta: Dual<N>, v: [Dual<N>; 2]) -> P<N> {
    let (c, s) = (theta.cos(), theta.sin());
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

/// Centres of mass of bodies 0, 1, 2 and the end effector, with the base centre of mass at
/// (x0, y0), straight from Table I's geometry.
pub fn rigid_points<const N: usize>(
    p: &Parameters,
    x0: Dual<N>,
    y0: Dual<N>,
    theta0: Dual<N>,
    q1: Dual<N>,
    q2: Dual<N>,
) -> [P<N>; 4] {
    let [l1, l2] = p.links;
    let phi1 = theta0 + q1;
    let phi2 = phi1 + q2;
    let base = [x0, y0];
    let joint1 = padd(base, along(p.base.r0, theta0));
    let link1 = padd(joint1, along(l1.l, phi1));
    let joint2 = padd(joint1, along(l1.l + l1.r, phi1));
    let link2 = padd(joint2, along(l2.l, phi2));
    let tip = padd(joint2, along(l2.l + l2.r, phi2));
    [base, link1, link2, tip]
}

/// First cantilever eigenvalue βL by bisection of cos z cosh z + 1 on [1.5, 2.5].
pub fn beta_l() -> f64 {
    let f = |z: f64| z.cos() * z.cosh() + 1.0;
    let (mut a, mut b) = (1.5, 2.5);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if f(a) * f(m) <= 0.0 {
            b = m;
        } else {
            a = m;
        }
    }
    0.5 * (a + b)
}

/// The clamped–free mode shape φ and its second derivative φ″ for a beam of length L.
pub fn mode(length: f64) -> (impl Fn(f64) -> f64, impl Fn(f64) -> f64) {
    let bl = beta_l();
    let beta = bl / length;
    let s = (bl.cosh() + bl.cos()) / (bl.sinh() + bl.sin());
    let phi = move |x: f64| {
        let b = beta * x;
        b.cosh() - b.cos() - s * (b.sinh() - b.sin())
    };
    let phi2 = move |x: f64| {
        let b = beta * x;
        beta * beta * (b.cosh() + b.cos() - s * (b.sinh() + b.sin()))
    };
    (phi, phi2)
}

/// Composite Simpson rule with `n` (even) intervals.
pub fn simpson(a: f64, b: f64, n: usize, f: impl Fn(f64) -> f64) -> f64 {
    let h = (b - a) / n as f64;
    let mut sum = f(a) + f(b);
    for i in 1..n {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        sum += w * f(a + i as f64 * h);
    }
    sum * h / 3.0
}

/// Energy and angular momentum about the origin of a full state, from the velocities of the
/// bodies (dual numbers along Q̇) and, for the panel, a quadrature of ½ σ |v|² and σ r × v
/// along the beam; the panel's elastic energy is the bending energy ½ EI ∫ (φ″ η)² dx.
/// Only `MassAccounting::ExtraBodies` is supported here.
pub fn energy_and_momentum(p: &Parameters, state: &[f64; 14]) -> (f64, f64) {
    assert_eq!(p.mass_accounting, MassAccounting::ExtraBodies);
    let v = |i: usize| Dual::<1>::with_derivatives(state[i], [state[7 + i]]);
    let (x0, y0, th, q1, q2, eta, s) = (v(0), v(1), v(2), v(3), v(4), v(5), v(6));
    let pts = rigid_points(p, x0, y0, th, q1, q2);
    let masses = [p.base.mass, p.links[0].mass, p.links[1].mass];
    let inertias = [p.base.inertia, p.links[0].inertia, p.links[1].inertia];
    let rates = [th.d[0], th.d[0] + q1.d[0], th.d[0] + q1.d[0] + q2.d[0]];
    let mut energy = 0.0;
    let mut momentum = 0.0;
    let point_mass = |m: f64, r: P<1>| {
        let (vx, vy) = (r[0].d[0], r[1].d[0]);
        (0.5 * m * (vx * vx + vy * vy), m * (r[0].v * vy - r[1].v * vx))
    };
    for i in 0..3 {
        let (e, h) = point_mass(masses[i], pts[i]);
        energy += e + 0.5 * inertias[i] * rates[i] * rates[i];
        momentum += h + inertias[i] * rates[i];
    }
    let c = Dual::constant;
    if p.slosh.enabled {
        let sl = &p.slosh;
        let (ca, sa) = (sl.mount.angle.cos(), sl.mount.angle.sin());
        let local = [c(sl.mount.point[0]) + ca * s, c(sl.mount.point[1]) + sa * s];
        let (e, h) = point_mass(sl.mass, padd([x0, y0], rotate(th, local)));
        energy += e + 0.5 * sl.stiffness * s.v * s.v;
        momentum += h;
    }
    if p.panel.enabled {
        let pa = &p.panel;
        let sigma = pa.density * pa.width * pa.thickness;
        let ei = pa.youngs_modulus * pa.width * pa.thickness.powi(3) / 12.0;
        let (phi, phi2) = mode(pa.length);
        let (ua, ub) = (pa.mount.angle.cos(), pa.mount.angle.sin());
        let (na, nb) = (-ub, ua);
        let field = |x: f64| {
            let w = phi(x) * eta;
            let local = [
                c(pa.mount.point[0] + x * ua) + na * w,
                c(pa.mount.point[1] + x * ub) + nb * w,
            ];
            point_mass(sigma, padd([x0, y0], rotate(th, local)))
        };
        let n = 2000;
        energy += simpson(0.0, pa.length, n, |x| field(x).0);
        momentum += simpson(0.0, pa.length, n, |x| field(x).1);
        energy += 0.5 * ei * eta.v * eta.v * simpson(0.0, pa.length, n, |x| phi2(x).powi(2));
    }
    (energy, momentum)
}

/// Seeded generator for the tests.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Uniform in [-a, a].
pub fn sym(rng: &mut ChaCha8Rng, a: f64) -> f64 {
    rng.random_range(-a..=a)
}

/// ‖a − b‖ / ‖b‖ for slices.
pub fn rel(a: &[f64], b: &[f64]) -> f64 {
    let d: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt();
    let n: f64 = b.iter().map(|y| y * y).sum::<f64>().sqrt();
    d / n
}

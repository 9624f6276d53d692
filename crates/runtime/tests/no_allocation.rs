//! `step` allocates nothing: a counting global allocator (per thread, so the test harness's
//! own threads do not interfere) sees no allocation during many steps of each law.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use ffsms::{Parameters, QuasiLpv, ReducedModel};
use lti::{Matrix, StateSpace};
use nalgebra::{Vector2, Vector4};
use runtime::{
    CartesianMbPdHinfLaw, CartesianMbPdLaw, CartesianMeasurement, CartesianReference, ControlLaw,
    CoriolisTerm, Discretisation, JointMeasurement, JointReference, LpvHinfLaw, MbPdHinfLaw, MbPdLaw,
    NominalModel, PdGains, SchedulingMap,
};

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every call is forwarded to the system allocator unchanged; counting touches only a
// const-initialised thread-local without destructor, which never allocates.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: forwarded with the caller's layout.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: forwarded with the caller's layout.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: `ptr` was allocated by `System` with `layout`, as the caller guarantees.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` was allocated by `System` with `layout`, as the caller guarantees.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

fn controller(n: usize) -> StateSpace {
    let a = Matrix::from_fn(n, n, |i, j| {
        if i == j {
            -1.0 - 15.0 * i as f64
        } else {
            0.1 * ((i + 2 * j) % 5) as f64
        }
    });
    let b = Matrix::from_fn(n, 4, |i, j| ((i + j) % 3) as f64 - 1.0);
    let c = Matrix::from_fn(2, n, |i, j| ((2 * i + j) % 4) as f64 - 1.5);
    let d = Matrix::from_fn(2, 4, |i, j| 0.1 * (i as f64 - j as f64));
    StateSpace::new(a, b, c, d).unwrap()
}

/// LPV/H∞ with m = 4 (16 vertices of order 8), θ = 0 at `m` so that every vertex is blended.
fn lpv_hinf(model: ReducedModel, m: &JointMeasurement) -> LpvHinfLaw {
    let x = Vector4::new(m.q[0], m.q[1], m.qd[0], m.qd[1]);
    let rho = QuasiLpv::new(model, 25.0).scheduling_parameters(&x).unwrap();
    let directions: Vec<Vec<f64>> = (0..4)
        .map(|j| (0..8).map(|i| if i == 2 * j { 1.0 } else { 0.0 }).collect())
        .collect();
    let map = SchedulingMap::new(rho.as_slice(), &[1.0; 8], &[], &directions, &[-1.0; 4], &[1.0; 4]).unwrap();
    let vertices: Vec<StateSpace> = (0..16)
        .map(|k| {
            let base = controller(8);
            let d = Matrix::from_fn(2, 4, |i, j| base.d()[(i, j)] + 0.01 * k as f64);
            StateSpace::new(base.a().clone(), base.b().clone(), base.c().clone(), d).unwrap()
        })
        .collect();
    LpvHinfLaw::new(model, 25.0, map, &vertices, 1e-3).unwrap()
}

#[test]
fn step_does_not_allocate() {
    let model = ReducedModel::new(&Parameters::nominal()).unwrap();
    let gains = PdGains::new(&[0.002, 0.002], &[0.0906, 0.0906]).unwrap();
    let mut laws: Vec<Box<dyn ControlLaw>> = Vec::new();
    for coriolis in [CoriolisTerm::Included, CoriolisTerm::Omitted] {
        let nominal = NominalModel::new(model, 25.0, coriolis).unwrap();
        laws.push(Box::new(MbPdLaw::new(gains, nominal)));
        for method in [Discretisation::Tustin, Discretisation::Zoh] {
            laws.push(Box::new(
                MbPdHinfLaw::new(gains, nominal, &controller(14), 1e-3, method).unwrap(),
            ));
        }
    }
    let m = JointMeasurement {
        q: Vector2::new(-0.26, 1.05),
        qd: Vector2::new(0.01, -0.02),
    };
    laws.push(Box::new(lpv_hinf(model, &m)));
    let mut r = JointReference {
        q: Vector2::new(-0.25, 1.06),
        qd: Vector2::new(0.012, -0.018),
        qdd: Vector2::new(1e-4, 2e-4),
    };
    let mut checksum = 0.0;
    let before = allocations();
    for law in &mut laws {
        for k in 0..1000 {
            r.q[0] = -0.25 + 1e-4 * k as f64;
            checksum += law.step(&m, &r).sum();
        }
        law.reset();
    }
    let during = allocations() - before;
    assert!(checksum.is_finite());
    assert_eq!(during, 0, "{during} allocations in {} steps", 1000 * laws.len());
    // The counter works: a Vec allocates.
    let v = std::hint::black_box(Vec::<u8>::with_capacity(8));
    assert!(allocations() > before && v.capacity() >= 8);
}

#[test]
fn cartesian_step_does_not_allocate() {
    let model = ReducedModel::new(&Parameters::nominal()).unwrap();
    let gains = PdGains::new(&[0.002, 0.002], &[0.0906, 0.0906]).unwrap();
    let nominal = NominalModel::new(model, 25.0, CoriolisTerm::Included).unwrap();
    let mut pd = CartesianMbPdLaw::new(gains, nominal, 1e-3).unwrap();
    let mut hinf = CartesianMbPdHinfLaw::new(
        gains,
        nominal,
        1e-3,
        &controller(14),
        1e-3,
        Discretisation::Tustin,
    )
    .unwrap();
    let mut m = CartesianMeasurement {
        theta0: 0.1,
        q: Vector2::new(-0.26, 1.05),
        qd: Vector2::new(0.01, -0.02),
    };
    let r = CartesianReference {
        r: Vector2::new(1.5, 1.0),
        rd: Vector2::new(0.001, 0.0),
        rdd: Vector2::zeros(),
    };
    let mut checksum = 0.0;
    let before = allocations();
    for k in 0..1000 {
        // Every 100th sample is at the singular q = (0, 0), so the error path runs too.
        m.q = if k % 100 == 0 {
            Vector2::zeros()
        } else {
            Vector2::new(-0.26 + 1e-4 * k as f64, 1.05)
        };
        for tau in [pd.step(&m, &r), hinf.step(&m, &r)] {
            checksum += tau.map_or(1.0, |t| t.sum());
        }
    }
    hinf.reset();
    let during = allocations() - before;
    assert!(checksum.is_finite());
    assert_eq!(during, 0, "{during} allocations in 2000 Cartesian steps");
}

#[test]
fn spatial_mbpd_step_does_not_allocate() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/spart_7dof.urdf");
    let robot = ffsms::spatial::Robot::from_urdf_file(&path).unwrap();
    let mut law = runtime::SpatialMbPdLaw::new(
        &robot,
        &[4.0; 7],
        &[4.0; 7],
        nalgebra::Vector3::new(2.0, -1.5, 3.0),
    )
    .unwrap();
    let q = [0.3, -0.5, 0.7, 1.1, -0.4, 0.9, -1.2];
    let qd = [0.05, -0.04, 0.03, 0.06, -0.02, 0.07, -0.05];
    let m = runtime::SpatialMeasurement {
        q: &q,
        qd: &qd,
        attitude: nalgebra::UnitQuaternion::from_euler_angles(0.2, -0.1, 0.4),
    };
    let r = runtime::SpatialReference {
        q: &[0.31; 7],
        qd: &[0.0; 7],
        qdd: &[0.01; 7],
    };
    let mut checksum = 0.0;
    let before = allocations();
    for _ in 0..1000 {
        checksum += law.step(&m, &r).unwrap()[0];
    }
    assert_eq!(allocations() - before, 0);
    assert!(checksum.is_finite());
}

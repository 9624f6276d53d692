//! The spatial model's evaluations allocate nothing once built: a counting global allocator
//! watches `terms`, `joint_accelerations`, `generalized_jacobian`, `state_derivative`,
//! `energy`, `momentum` and an RK4 step.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use ffsms::nalgebra::{UnitQuaternion, Vector3};
use ffsms::spatial::{
    BaseAppendages, Robot, SpatialFullModel, SpatialInitialConditions, SpatialReducedModel, SpatialRk4,
};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_in(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    f();
    ALLOCATIONS.load(Ordering::SeqCst) - before
}

#[test]
fn evaluations_do_not_allocate() {
    let designs = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs");
    let robot = Robot::from_urdf_file(&designs.join("spart_7dof.urdf")).unwrap();
    let text = std::fs::read_to_string(designs.join("spart_7dof_appendages.ron")).unwrap();
    let appendages: BaseAppendages = ron::from_str(&text).unwrap();
    let attitude = UnitQuaternion::from_euler_angles(0.2, -0.1, 0.4);
    let h_cm = Vector3::new(2.0, -1.5, 3.0);
    let q = [0.3, -0.5, 0.7, 1.1, -0.4, 0.9, -1.2];
    let qd = [0.05, -0.04, 0.03, 0.06, -0.02, 0.07, -0.05];
    let tau = [0.1, -0.05, 0.02, 0.0, 0.01, -0.01, 0.001];
    let mut reduced = SpatialReducedModel::new(&robot).unwrap();
    let mut full = SpatialFullModel::new(&robot, &appendages).unwrap();
    let ic = SpatialInitialConditions::at_rest(attitude, q.to_vec(), qd.to_vec(), h_cm);
    let mut x: Vec<f64> = full.consistent_state(&ic).unwrap().iter().copied().collect();
    let mut dx = vec![0.0; full.state_len()];
    let mut qdd = [0.0; 7];
    let mut rk = SpatialRk4::new(full.state_len());
    let mut torque = [0.0; 7];
    let count = allocations_in(|| {
        for _ in 0..10 {
            reduced.terms(&attitude, &h_cm, &q, &qd).unwrap();
            reduced
                .joint_accelerations(&attitude, &h_cm, &q, &qd, &tau, &mut qdd)
                .unwrap();
            reduced.generalized_jacobian(&attitude, &h_cm, &q).unwrap();
            full.state_derivative(&x, &tau, &mut dx).unwrap();
            full.energy(&x).unwrap();
            full.momentum(&x).unwrap();
            full.rk4_step(
                &mut rk,
                &mut |_, _, out: &mut [f64]| out.copy_from_slice(&tau),
                &mut torque,
                0.0,
                &mut x,
                1e-3,
            )
            .unwrap();
        }
    });
    let each = [
        allocations_in(|| {
            reduced.terms(&attitude, &h_cm, &q, &qd).unwrap();
        }),
        allocations_in(|| {
            reduced
                .joint_accelerations(&attitude, &h_cm, &q, &qd, &tau, &mut qdd)
                .unwrap();
        }),
        allocations_in(|| {
            reduced.generalized_jacobian(&attitude, &h_cm, &q).unwrap();
        }),
        allocations_in(|| full.state_derivative(&x, &tau, &mut dx).unwrap()),
    ];
    assert_eq!(
        count, 0,
        "{count} allocations in 10 rounds of evaluations; per call {each:?}"
    );
}

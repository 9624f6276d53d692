//! Tests of the single-precision twins of the exported routines.

use core::ffi::c_int;

use lapack_shim::*;

mod common;
use common::*;

#[test]
fn single_precision_twins() {
    let a = [4.0f32, 1.0, 1.0, 3.0];
    let mut c = [0.0f32; 4];
    // SAFETY: 2 × 2 arrays, workspaces sized by the queries.
    unsafe {
        sgemm_(
            &ch(b'N'),
            &ch(b'T'),
            &2,
            &2,
            &2,
            &1.0,
            a.as_ptr(),
            &2,
            a.as_ptr(),
            &2,
            &0.0,
            c.as_mut_ptr(),
            &2,
        );
        assert_eq!(c, [17.0, 7.0, 7.0, 10.0]);
        let mut l = a;
        let mut info = -1;
        spotrf_(&ch(b'L'), &2, l.as_mut_ptr(), &2, &mut info);
        assert_eq!(info, 0);
        assert!((l[0] - 2.0).abs() < 1e-6 && (l[1] - 0.5).abs() < 1e-6);
        let mut e = a;
        let (mut m, mut w, mut z, mut sup) = (0, [0.0f32; 2], [0.0f32; 4], [0; 4]);
        let mut work = [0.0f32; 52];
        let mut iwork = [0; 20];
        ssyevr_(
            &ch(b'V'),
            &ch(b'A'),
            &ch(b'U'),
            &2,
            e.as_mut_ptr(),
            &2,
            &0.0,
            &0.0,
            &0,
            &0,
            &0.0,
            &mut m,
            w.as_mut_ptr(),
            z.as_mut_ptr(),
            &2,
            sup.as_mut_ptr(),
            work.as_mut_ptr(),
            &52,
            iwork.as_mut_ptr(),
            &20,
            &mut info,
        );
        assert_eq!((info, m), (0, 2));
        let r = (1.25f32).sqrt();
        assert!((w[0] - (3.5 - r)).abs() < 1e-5 && (w[1] - (3.5 + r)).abs() < 1e-5);
        let mut g = a;
        let (mut s, mut u, mut vt) = ([0.0f32; 2], [0.0f32; 4], [0.0f32; 4]);
        let mut wq = 0.0f32;
        sgesdd_(
            &ch(b'A'),
            &2,
            &2,
            g.as_mut_ptr(),
            &2,
            s.as_mut_ptr(),
            u.as_mut_ptr(),
            &2,
            vt.as_mut_ptr(),
            &2,
            &mut wq,
            &-1,
            iwork.as_mut_ptr(),
            &mut info,
        );
        let mut work = vec![0.0f32; wq as usize];
        sgesdd_(
            &ch(b'A'),
            &2,
            &2,
            g.as_mut_ptr(),
            &2,
            s.as_mut_ptr(),
            u.as_mut_ptr(),
            &2,
            vt.as_mut_ptr(),
            &2,
            work.as_mut_ptr(),
            &(work.len() as c_int),
            iwork.as_mut_ptr(),
            &mut info,
        );
        assert_eq!(info, 0);
        assert!((s[0] - (3.5 + r)).abs() < 1e-5 && (s[1] - (3.5 - r)).abs() < 1e-5);
    }
}

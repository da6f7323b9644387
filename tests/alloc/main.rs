//! The generated functions do not allocate: a counting global allocator (its own test binary,
//! since a global allocator is per binary) sees no allocation during any call of `fk`,
//! `fk_with`, `fk_all`, `jacobian`, `jacobian_end`, `ik`, `ik_free` or of a frame or point
//! function, on every generated robot (and `ik` on a pose rounded to 4 decimals, which it
//! projects; and the full-pose `ik` of the arms with fewer than six joints, a pose they reach,
//! one moved sideways and one out of reach), and the batch functions (`fk_many`, `fk_with_many`,
//! `jacobian_many`, `points_many`, `points_with_many`, each body, in `f64` and `f32`), and the
//! dynamic model's, scalar and batch.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::hint::black_box;

/// `System`, counting the allocations (and reallocations) of each thread, so that tests running
/// in parallel do not see each other's.
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    // `try_with`: the counter may already be gone while a thread exits.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every method forwards to `System` with the same arguments; counting does not allocate.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: the caller's contract is `System::alloc`'s.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: as `alloc`.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: as `alloc`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as `alloc`.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The allocations of this thread while `f` runs (its result is kept, then dropped after).
fn allocations<R>(f: impl FnOnce() -> R) -> (R, usize) {
    let before = ALLOCATIONS.with(Cell::get);
    let r = black_box(f());
    let after = ALLOCATIONS.with(Cell::get);
    (r, after - before)
}

#[test]
fn the_counter_counts() {
    let (v, n) = allocations(|| vec![1.0f64; 8]);
    assert_eq!(v.len(), 8);
    assert_eq!(n, 1, "a Vec is one allocation");
    let (b, n) = allocations(|| Box::new([0.5f64; 3]));
    assert_eq!(b[2], 0.5);
    assert_eq!(n, 1, "a Box is one allocation");
    let (_, n) = allocations(|| black_box(2.0f64).sin_cos());
    assert_eq!(n, 0, "arithmetic does not allocate");
}

/// Asserts that `call` allocates nothing.
macro_rules! no_alloc {
    ($robot:expr, $what:expr, $call:expr) => {{
        let (_, n) = allocations(|| $call);
        assert_eq!(n, 0, "{}::{} allocated {} times", $robot, $what, n);
    }};
}

/// Asserts that the forward kinematics and the Jacobians of module `m` allocate nothing.
macro_rules! kinematics_no_alloc {
    ($name:expr, $m:ident, $q:expr, $p:expr) => {{
        no_alloc!($name, "fk", $m::fk(black_box($q)));
        no_alloc!($name, "fk_with", $m::fk_with(black_box($q), black_box($p)));
        no_alloc!($name, "fk_all", $m::fk_all_with(black_box($q), black_box($p)));
        no_alloc!($name, "jacobian", $m::jacobian_with(black_box($q), black_box($p)));
        no_alloc!($name, "jacobian_end", $m::jacobian_end_with(black_box($q), black_box($p)));
        // The batch functions, dispatched and each body, with a tail shorter than a group.
        let qs = [*$q; 2 * $m::LANES + 3];
        let mut out = [[[0.0; 4]; 4]; 2 * $m::LANES + 3];
        let mut jac = [[[0.0; $m::DOF]; 6]; 2 * $m::LANES + 3];
        no_alloc!($name, "fk_many", $m::fk_many(black_box(&qs), &mut out));
        no_alloc!($name, "fk_with_many", $m::fk_with_many(black_box(&qs), black_box($p), &mut out));
        no_alloc!($name, "fk_with_many_portable", $m::fk_with_many_portable(black_box(&qs), black_box($p), &mut out));
        no_alloc!($name, "jacobian_many", $m::jacobian_many(black_box(&qs), black_box($p), &mut jac));
        no_alloc!($name, "jacobian_many_portable", $m::jacobian_many_portable(black_box(&qs), black_box($p), &mut jac));
        #[cfg(target_arch = "x86_64")]
        if dhgen_tests::avx2() {
            // SAFETY: the CPU has AVX2 and FMA.
            no_alloc!($name, "fk_with_many_avx2", unsafe {
                $m::fk_with_many_avx2(black_box(&qs), black_box($p), &mut out)
            });
            // SAFETY: as above.
            no_alloc!($name, "jacobian_many_avx2", unsafe {
                $m::jacobian_many_avx2(black_box(&qs), black_box($p), &mut jac)
            });
        }
        #[cfg(target_arch = "x86_64")]
        if dhgen_tests::avx512() {
            // SAFETY: the CPU has AVX2, FMA, AVX-512F and AVX-512VL.
            no_alloc!($name, "fk_with_many_avx512", unsafe {
                $m::fk_with_many_avx512(black_box(&qs), black_box($p), &mut out)
            });
            // SAFETY: as above.
            no_alloc!($name, "jacobian_many_avx512", unsafe {
                $m::jacobian_many_avx512(black_box(&qs), black_box($p), &mut jac)
            });
        }
        black_box((&out, &jac));
    }};
}

macro_rules! robots {
    ($checked:ident: $($name:ident),*) => {$(
        {
            use generated::$name as m;
            let name = stringify!($name);
            let q: [f64; m::DOF] = std::array::from_fn(|i| 0.3 - 0.21 * i as f64);
            let p = m::Params::DEFAULT;
            kinematics_no_alloc!(name, m, &q, &p);
            // IK at a joint vector within the limits, so that there is a solution to find.
            let robot = dhgen_tests::derive(&dhgen_tests::root().join(format!("robots/{name}.toml"))).robot;
            let q: [f64; m::DOF] = std::array::from_fn(|i| match robot.joints[i].limits {
                Some([lo, hi]) => q[i].clamp(lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo)),
                None => q[i],
            });
            let pose = m::fk(&q);
            let (s, n) = allocations(|| m::ik_with(black_box(&pose), black_box(&q), black_box(&p)));
            assert_eq!(n, 0, "{}::ik_with allocated {} times", name, n);
            assert!(!s.is_empty(), "{name}: ik found the pose of q");
            let seed: [f64; m::DOF] = std::array::from_fn(|i| q[i] + 0.05);
            no_alloc!(name, "ik_numeric_with", m::ik_numeric_with(black_box(&pose), black_box(&seed), black_box(&p)));
            $checked.push(name);
        }
    )*};
}

#[test]
fn generated_functions_do_not_allocate() {
    let mut checked = Vec::new();
    robots!(checked: iiwa, irb2400, jaco, panda, planar3r, puma560, rh5ah55, stanford, ur5);
    // The redundant arms' ik_free: every branch at given free values (`ik` above searched them).
    let q = [0.3, 0.3, 0.3, -1.0, 0.3, 1.0, 0.3];
    let (s, n) = allocations(|| generated::iiwa::ik_free(black_box(&generated::iiwa::fk(&q)), &[0.3], &q));
    assert!(n == 0 && !s.is_empty(), "iiwa::ik_free: {n} allocations, {} solutions", s.len());
    let (s, n) = allocations(|| generated::panda::ik_free(black_box(&generated::panda::fk(&q)), &[0.3], &q));
    assert!(n == 0 && !s.is_empty(), "panda::ik_free: {n} allocations, {} solutions", s.len());
    // A 7R arm's elimination with a joint given (Baxter-type), and its search.
    use dhgen_tests::generated::seven::baxter;
    let (s, n) = allocations(|| baxter::ik_free(black_box(&baxter::fk(&q)), &[q[6]], &q));
    assert!(n == 0 && !s.is_empty(), "baxter::ik_free: {n} allocations, {} solutions", s.len());
    let (s, n) = allocations(|| baxter::ik(black_box(&baxter::fk(&q)), &[0.0; 7]));
    assert!(n == 0 && !s.is_empty(), "baxter::ik: {n} allocations, {} solutions", s.len());
    let mut names: Vec<&str> = generated::ROBOTS.iter().map(|r| r.name).collect();
    names.sort_unstable();
    assert_eq!(checked, names, "every generated robot is checked");
    // The frame and point functions, every one of every robot, through the index's entries:
    // they take slices, convert them to arrays and return the generated function's value.
    for r in generated::ROBOTS {
        let q: Vec<f64> = (0..r.dof).map(|i| 0.3 - 0.21 * i as f64).collect();
        let p = (r.defaults)();
        for (from, to, f) in r.transforms {
            no_alloc!(r.name, format!("T({from},{to})"), f(black_box(&q), black_box(&p)).expect("lengths match"));
        }
        for (point, frame, f) in r.points {
            no_alloc!(r.name, format!("{point} in {frame}"), f(black_box(&q), black_box(&p)).expect("lengths match"));
        }
        no_alloc!(r.name, "fk (slices)", (r.fk)(black_box(&q), black_box(&p)).expect("lengths match"));
    }
    let frames: usize = generated::ROBOTS.iter().map(|r| r.transforms.len() + r.points.len()).sum();
    // Four transforms a fixed frame (T0F, TF0, TnF, TFn). panda: 8 transforms and 2 points;
    // planar3r: 12 transforms; rh5ah55: 4 transforms, 2 points; stanford and ur5: 4 transforms.
    assert_eq!(frames, 10 + 12 + 6 + 4 + 4, "every frame and point function is checked");
    // The frames' inverse kinematics, typed (the index's entries return vectors): through `ik`
    // (a frame on the last link) and by a closed form of their own (an earlier link).
    macro_rules! frame_ik {
        ($m:ident, $ik:ident, $t0:ident, $q:expr) => {{
            use generated::$m as m;
            let q: [f64; m::DOF] = $q;
            let (s, n) = allocations(|| m::$ik(black_box(&m::$t0(&q)), &q));
            assert!(n == 0 && !s.is_empty(), "{}: {n} allocations, {} solutions", stringify!($ik), s.len());
            stringify!($ik)
        }};
    }
    // Joint values inside the limits (the SCARA's stroke is [-0.5, 0], the Stanford arm's
    // [0.3048, 1.27]).
    let checked = [
        frame_ik!(panda, ik_flange, t0_flange, [0.3, 0.3, 0.3, -1.0, 0.3, 1.0, 0.3]),
        frame_ik!(panda, ik_hand, t0_hand, [0.3, 0.3, 0.3, -1.0, 0.3, 1.0, 0.3]),
        frame_ik!(planar3r, ik_elbow, t0_elbow, [0.3, 0.2, 0.1]),
        frame_ik!(planar3r, ik_pen, t0_pen, [0.3, 0.2, 0.1]),
        frame_ik!(rh5ah55, ik_c, t0_c, [0.3, 0.2, -0.1, 0.4]),
        frame_ik!(stanford, ik_boom, t0_boom, [0.3, 0.2, 0.5, 0.1, 0.2, 0.3]),
        frame_ik!(ur5, ik_camera, t0_camera, [0.3, 0.2, 0.1, 0.4, 0.5, 0.6]),
    ];
    let every: usize = generated::ROBOTS.iter().map(|r| r.frame_iks.len()).sum();
    assert_eq!(checked.len(), every, "every ik_<frame> is checked");
    // The batch points of the two robots with points, and every robot's batches in `f32`.
    macro_rules! points {
        ($($name:ident),*) => {$(
            {
                use generated::$name as m;
                let qs = [[0.2; m::DOF]; 2 * m::LANES + 3];
                let mut out = [[[0.0; 3]; m::POINTS.len()]; 2 * m::LANES + 3];
                no_alloc!(stringify!($name), "points_many", m::points_many(black_box(&qs), &mut out));
                no_alloc!(stringify!($name), "points_with_many", m::points_with_many(black_box(&qs), black_box(&m::Params::DEFAULT), &mut out));
            }
        )*};
    }
    points!(panda, rh5ah55);
    // The dynamic model of the robots with inertial data, scalar and batch, each body.
    macro_rules! dynamics {
        ($($name:ident),*) => {$(
            {
                use generated::$name as m;
                let name = stringify!($name);
                let (q, p) = ([0.2; m::DOF], m::Params::DEFAULT);
                no_alloc!(name, "inverse_dynamics", m::inverse_dynamics(black_box(&q), black_box(&q), black_box(&q)));
                no_alloc!(name, "gravity", m::gravity(black_box(&q)));
                no_alloc!(name, "coriolis", m::coriolis(black_box(&q), black_box(&q)));
                no_alloc!(name, "mass_matrix", m::mass_matrix(black_box(&q)));
                no_alloc!(name, "forward_dynamics", m::forward_dynamics(black_box(&q), black_box(&q), black_box(&q)));
                no_alloc!(name, "forward_dynamics_with", m::forward_dynamics_with(black_box(&q), &q, &q, &p));
                no_alloc!(name, "inverse_dynamics_derivatives", m::inverse_dynamics_derivatives(black_box(&q), &q, &q));
                no_alloc!(name, "coriolis_matrix", m::coriolis_matrix(black_box(&q), &q));
                no_alloc!(name, "forward_dynamics_derivatives", m::forward_dynamics_derivatives(black_box(&q), &q, &q));
                no_alloc!(name, "forward_dynamics_derivatives_with", m::forward_dynamics_derivatives_with(black_box(&q), &q, &q, &p));
                no_alloc!(name, "regressor", m::regressor(black_box(&q), black_box(&q), black_box(&q)));
                no_alloc!(name, "slotine_li_regressor", m::slotine_li_regressor(black_box(&q), &q, &q, &q));
                let qs = [q; 2 * m::LANES + 3];
                let mut tau = [[0.0; m::DOF]; 2 * m::LANES + 3];
                let mut mass = [[[0.0; m::DOF]; m::DOF]; 2 * m::LANES + 3];
                no_alloc!(name, "inverse_dynamics_many", m::inverse_dynamics_many(black_box(&qs), &qs, &qs, &mut tau));
                no_alloc!(name, "inverse_dynamics_with_many_portable", m::inverse_dynamics_with_many_portable(black_box(&qs), &qs, &qs, &p, &mut tau));
                no_alloc!(name, "gravity_with_many", m::gravity_with_many(black_box(&qs), &p, &mut tau));
                no_alloc!(name, "mass_matrix_many", m::mass_matrix_many(black_box(&qs), &mut mass));
                no_alloc!(name, "forward_dynamics_many", m::forward_dynamics_many(black_box(&qs), &qs, &qs, &mut tau));
                no_alloc!(name, "mass_matrix_with_many_portable", m::mass_matrix_with_many_portable(black_box(&qs), &p, &mut mass));
                #[cfg(target_arch = "x86_64")]
                if dhgen_tests::avx2() {
                    // SAFETY: the CPU has AVX2 and FMA.
                    no_alloc!(name, "inverse_dynamics_with_many_avx2", unsafe {
                        m::inverse_dynamics_with_many_avx2(black_box(&qs), &qs, &qs, &p, &mut tau)
                    });
                    // SAFETY: as above.
                    no_alloc!(name, "mass_matrix_with_many_avx2", unsafe { m::mass_matrix_with_many_avx2(black_box(&qs), &p, &mut mass) });
                }
                #[cfg(target_arch = "x86_64")]
                if dhgen_tests::avx512() {
                    // SAFETY: the CPU has AVX2, FMA, AVX-512F and AVX-512VL.
                    no_alloc!(name, "inverse_dynamics_with_many_avx512", unsafe {
                        m::inverse_dynamics_with_many_avx512(black_box(&qs), &qs, &qs, &p, &mut tau)
                    });
                }
                black_box((&tau, &mass));
            }
        )*};
    }
    dynamics!(panda, puma560, rh5ah55, ur5);
    macro_rules! single {
        ($($name:ident),*) => {$(
            {
                use dhgen_tests::generated::single::$name as m;
                let qs = [[0.2f32; m::DOF]; 2 * m::LANES + 3];
                let mut out = [[[0.0f32; 4]; 4]; 2 * m::LANES + 3];
                let mut jac = [[[0.0f32; m::DOF]; 6]; 2 * m::LANES + 3];
                no_alloc!(stringify!($name), "fk_many (f32)", m::fk_many(black_box(&qs), &mut out));
                no_alloc!(stringify!($name), "jacobian_many (f32)", m::jacobian_many(black_box(&qs), black_box(&m::Params::DEFAULT), &mut jac));
                #[cfg(target_arch = "x86_64")]
                if dhgen_tests::avx512() {
                    // SAFETY: the CPU has AVX2, FMA, AVX-512F and AVX-512VL.
                    no_alloc!(stringify!($name), "fk_many_avx512 (f32)", unsafe { m::fk_many_avx512(black_box(&qs), &mut out) });
                }
            }
        )*};
    }
    single!(irb2400, panda, planar3r, puma560, rh5ah55, stanford, ur5);
}

/// The long chains' modules (named frames: each named entry a `let`) allocate nothing either:
/// `fk`, `fk_with`, `fk_all`, both Jacobians and the numeric IK, on the 16- and 32-joint chains.
#[test]
fn long_chains_do_not_allocate() {
    macro_rules! chains {
        ($($name:ident),*) => {$(
            {
                use dhgen_tests::generated::chains::$name as m;
                let name = stringify!($name);
                let q: [f64; m::DOF] = std::array::from_fn(|i| 0.3 - 0.05 * i as f64);
                let p = m::Params::DEFAULT;
                kinematics_no_alloc!(name, m, &q, &p);
                let pose = m::fk(&q);
                let seed: [f64; m::DOF] = std::array::from_fn(|i| q[i] + 0.01);
                let (s, n) = allocations(|| m::ik_numeric_with(black_box(&pose), black_box(&seed), black_box(&p)));
                assert_eq!(n, 0, "{}::ik_numeric_with allocated {} times", name, n);
                assert!(s.is_some(), "{name}: the numeric IK converges from a nearby seed");
            }
        )*};
    }
    chains!(chain16, chain16g, chain32, chain32g);
}

/// `ik` of a rounded pose (projected onto the nearest rotation), and the full-pose `ik` of the
/// arms with fewer than six joints of the `few` set: a pose reached, one moved 1 cm sideways
/// (the position reached, the nearest rotation: `ik_closest`, every branch again at the pose
/// of the first solution), one out of reach (the search from the restarts' seeds).
#[test]
fn rounded_and_closest_poses_do_not_allocate() {
    let q = [0.3, 0.2, 0.1, 0.4, 0.5, 0.6];
    let pose = generated::puma560::fk(&q).map(|row| row.map(|x| (x * 1e4).round() / 1e4));
    let (s, n) = allocations(|| generated::puma560::ik(black_box(&pose), &q));
    assert!(n == 0 && !s.is_empty(), "puma560::ik (rounded): {n} allocations, {} solutions", s.len());
    // The tasks of `[ik] tasks`: a position, a position and a direction, a position and a yaw.
    let m = generated::puma560::fk(&q);
    let (p, z) = ([m[0][3], m[1][3], m[2][3]], [m[0][2], m[1][2], m[2][2]]);
    let (s, n) = allocations(|| generated::puma560::ik_position(black_box(&p), &q));
    assert!(n == 0 && !s.is_empty(), "puma560::ik_position: {n} allocations, {} solutions", s.len());
    let (s, n) = allocations(|| generated::puma560::ik_position_direction(black_box(&p), black_box(&z), &q));
    assert!(n == 0 && !s.is_empty(), "puma560::ik_position_direction: {n} allocations, {} solutions", s.len());
    // The UR5's, solved as the pose completed about the axis.
    let m = generated::ur5::fk(&q);
    let (p, z) = ([m[0][3], m[1][3], m[2][3]], [m[0][2], m[1][2], m[2][2]]);
    let (s, n) = allocations(|| generated::ur5::ik_position_direction(black_box(&p), black_box(&z), &q));
    assert!(n == 0 && s.len() == 8, "ur5::ik_position_direction: {n} allocations, {} solutions", s.len());
    let qs = [0.4, 1.1, -0.2, -0.7];
    let m = generated::rh5ah55::fk(&qs);
    let yaw = m[1][0].atan2(m[0][0]);
    let (s, n) = allocations(|| generated::rh5ah55::ik_position_yaw(black_box(&[m[0][3], m[1][3], m[2][3]]), yaw, &qs));
    assert!(n == 0 && !s.is_empty(), "rh5ah55::ik_position_yaw: {n} allocations, {} solutions", s.len());
    macro_rules! few {
        ($($name:ident),*) => {$({
            use dhgen_tests::generated::few::$name as m;
            let q: [f64; m::DOF] = std::array::from_fn(|i| 0.3 - 0.21 * i as f64);
            let mut pose = m::fk(&q);
            let (s, n) = allocations(|| m::ik(black_box(&pose), &q));
            assert!(n == 0 && !s.is_empty(), "{}::ik: {n} allocations, {} solutions", stringify!($name), s.len());
            pose[1][3] += 0.01;
            let (s, n) = allocations(|| m::ik(black_box(&pose), &q));
            assert!(n == 0 && !s.is_empty() && s.residual().1 > 0.0, "{}::ik (sideways): {n} allocations, {s:?}", stringify!($name));
            pose[2][3] += 10.0;
            let (s, n) = allocations(|| m::ik(black_box(&pose), &q));
            assert!(n == 0 && s.is_empty(), "{}::ik (out of reach): {n} allocations, {s:?}", stringify!($name));
        })*};
    }
    few!(al5d, px100, px150, so100);
}

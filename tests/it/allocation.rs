//! The per-point work of a sweep allocates almost nothing: refilling the
//! rows and the damped kernel reuse the worker's scratch; the undamped
//! kernel allocates only inside nalgebra's symmetric eigen solver, above
//! the fixed-size orders 2..=10 (the paper blade's blocks are fixed-size);
//! and a whole point, results included, costs three allocations more (its
//! values, modes and eigenvector buffer). (The damped reduction sizes one
//! workspace per uncoupled block at a worker's first point; that is not per
//! point.) Counted by a global allocator that counts the allocations of the
//! calling thread only, so other tests running beside these do not disturb
//! the count.

use auxblade::modal::Options;
use auxblade::model::structural::StructuralModel;
use auxblade::sweep::{parse_vary, Axis, Grid, Sweep, Target};
use auxblade::{Blade, ConstraintSet};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    // try_with: the thread-local may already be gone while a thread exits.
    let _ = COUNT.try_with(|c| c.set(c.get() + 1));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(l) }
    }
    unsafe fn alloc_zeroed(&self, l: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc_zeroed(l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, new: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(p, l, new) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Allocations made by `f` on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    let before = COUNT.with(Cell::get);
    f();
    COUNT.with(Cell::get) - before
}

fn set(path: &str) -> ConstraintSet {
    ConstraintSet::from_text(path, &std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Rotor speeds (rad/s) of a Campbell sweep: each refill changes C̃ and the rows.
const OMEGAS: [f64; 4] = [0.0, 12.0, 29.95, 41.9];

/// Allocations of one warm `SymmetricEigen::solve` of order `m`: nalgebra's
/// matrices, which the undamped kernel calls (a hand-written tred2/tql2
/// was not 1.5× faster; auxblade_dense::symmetric_eigen). None for the
/// fixed-size orders 2..=10.
fn symmetric_eigen_allocations(m: usize, vectors: bool) -> usize {
    let a: Vec<f64> = (0..m * m).map(|k| if k / m == k % m { 2.0 + k as f64 } else { 0.1 }).collect();
    let mut ws = auxblade_dense::symmetric_eigen::SymmetricEigen::new();
    ws.solve(m, &a, vectors).unwrap();
    allocations(|| {
        ws.solve(m, &a, vectors).unwrap();
    })
}

#[test]
fn refill_allocates_nothing_and_the_undamped_kernel_only_its_eigen_solvers() {
    let model = StructuralModel::new(&Blade::paper_sample());
    for file in ["examples/constraints/delta3_hinge.aux", "examples/constraints/articulated.aux"] {
        let set = set(file);
        let sw = Sweep::new(&model, &set, set.bind(&[]).unwrap(), Grid { axes: vec![] }, Options::default()).unwrap();
        let mut s = sw.scratch();
        // The kernel solves each uncoupled block on its own: a straight
        // blade's lag apart from its flap and torsion, which the δ3 hinge
        // couples (the articulated root leaves all three apart). Their
        // orders (4 and 8; 4, 4 and 4) are fixed-size ones, which allocate
        // nothing; a larger (dynamic) order allocates a fixed number of
        // times per solve, whatever the order.
        let blocks = if file.contains("delta3") { 2 } else { 3 };
        let both = |m: usize| symmetric_eigen_allocations(m, false) + symmetric_eigen_allocations(m, true);
        for m in 2..=10 {
            assert_eq!(both(m), 0, "order {m} allocates");
        }
        let dynamic = both(model.n() - set.n_constraints());
        assert!(dynamic > 0 && dynamic <= 16, "nalgebra's symmetric eigen allocates {dynamic} times");
        assert_eq!(dynamic, both(20));
        // The first solve sizes the eigen solver's buffers, once per worker.
        sw.refill(&mut s, 1.0).unwrap();
        sw.kernel_with_vectors(&mut s).unwrap();
        for &omega in &OMEGAS {
            assert_eq!(
                allocations(|| {
                    sw.refill(&mut s, omega).unwrap();
                }),
                0,
                "{file} at Ω = {omega}: refill allocates"
            );
            let mut modes = (0, 0);
            let n = allocations(|| {
                modes = (sw.kernel_eigenvalues(&mut s).unwrap(), sw.kernel_with_vectors(&mut s).unwrap());
            });
            assert_eq!(modes.0, modes.1);
            assert!(modes.0 >= 10, "{file}: {} modes", modes.0);
            assert_eq!(s.undamped_blocks(), blocks, "{file} at Ω = {omega}");
            assert_eq!(n, 0, "{file} at Ω = {omega}: {n} allocations");
        }
    }
}

#[test]
fn refill_and_the_damped_kernel_allocate_nothing() {
    let model = StructuralModel::new(&Blade::paper_sample());
    let set = set("examples/constraints/articulated.aux");
    let p = set.bind(&[("c_beta".into(), 300.0), ("c_theta".into(), 10.0), ("c_zeta".into(), 100.0)]).unwrap();
    let sw = Sweep::new(&model, &set, p, Grid { axes: vec![] }, Options::default()).unwrap();
    let mut s = sw.scratch();
    // The first solve sizes one workspace per uncoupled block (here lag,
    // flap and torsion), once per worker; after that, nothing.
    sw.refill(&mut s, 1.0).unwrap();
    sw.damped_with_vectors(&mut s).unwrap();
    for &omega in &OMEGAS {
        let mut modes = (0, 0);
        let n = allocations(|| {
            sw.refill(&mut s, omega).unwrap();
            modes = (sw.damped_eigenvalues(&mut s).unwrap(), sw.damped_with_vectors(&mut s).unwrap());
        });
        assert_eq!(modes.0, modes.1);
        assert!(modes.0 >= 20, "{} eigenvalues", modes.0);
        assert_eq!(n, 0, "at Ω = {omega}: {n} allocations");
    }
}

#[test]
fn a_whole_sweep_point_costs_three_allocations_plus_the_eigen_solvers() {
    // Undamped (the null-space kernel) and damped (the reduction with its
    // Rayleigh polish), tracked: values, modes and the one q buffer, plus,
    // undamped, the allocations of nalgebra's symmetric eigen solver (none
    // at these blocks' fixed-size orders).
    let model = StructuralModel::new(&Blade::paper_sample());

    let b = &model.basis;
    let blocks = auxblade::model::DofMap::new(b);
    for (file, sets, vary) in [
        ("examples/constraints/delta3_hinge.aux", vec![], "d3=lin:0deg:80deg:5"),
        ("examples/constraints/articulated.aux", vec![("c_beta".to_string(), 300.0), ("c_theta".into(), 10.0)], "c_zeta=log:30:1e5:5"),
    ] {
        let set = set(file);
        let (name, spec) = parse_vary(vary).unwrap();
        let axis =
            Axis { target: Target::Param(set.param_index(&name).unwrap()), name, values: spec.values(), spec, unit: Default::default() };
        let sw = Sweep::new(&model, &set, set.bind(&sets).unwrap(), Grid { axes: vec![axis] }, Options::default()).unwrap();
        let mut s = sw.scratch();
        // The first solves size the block workspaces, once per worker: at
        // d3 = 0 the hinge row reads no pitch, so flap and torsion are
        // apart too (three blocks; two at every other point).
        for p in 0..5 {
            sw.solve_point(p, &mut s, &blocks).unwrap();
        }
        for p in 0..5 {
            let mut r = None;
            let n = allocations(|| r = Some(sw.solve_point(p, &mut s, &blocks).unwrap()));
            let r = r.unwrap();
            assert!(r.modes.len() >= 10 && r.q.len() == r.modes.len() * model.n(), "{file} point {p}");
            // The axis moves one block: the lag block keeps its eigenpairs
            // under d3 (and at d3 = 0 the torsion block too, as it was at
            // the warm-up loop's d3 = 0), flap and torsion theirs under the
            // lag damper.
            let eig = if sets.is_empty() {
                let (parts, kept) = if p == 0 { (3, 2) } else { (2, 1) };
                assert_eq!(s.undamped_blocks(), parts, "{file} point {p}");
                assert_eq!(s.kept_blocks().0, kept, "{file} point {p}");
                (parts - kept) * symmetric_eigen_allocations(4, true)
            } else {
                assert_eq!(s.kept_blocks().1, 2, "{file} point {p}");
                0
            };
            assert_eq!(n, 3 + eig, "{file} point {p}: {n} allocations ({eig} of them nalgebra's)");
        }
    }
}

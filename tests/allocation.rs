//! The evaluation an optimisation repeats does not allocate: a counting global allocator
//! around the model's evaluation of the constrained quarter car (the search's columns), and
//! around whole optimisations, whose allocations (the optimiser's set-up per start) must
//! not grow with the evaluations.

use ridestudy::eval::{ModelVisitor, PointModel, with_model};
use ridestudy::points::{PointSource, StudyPoints};
use ridestudy::table::MAX_OUTPUTS;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    /// Allocations made by this thread (tests run on threads of their own, in parallel).
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

const CAR: &str = "name = \"a\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 400.0\np = 200000.0\nmn_ms = 0.1\n[road]\nclass = \"B\"\nu = 30.0\nband = [0.5, 80.0]\n";

fn study(text: &str) -> ridestudy::study::Study {
    ridestudy::study::from_text(std::path::Path::new("a.toml"), text).unwrap()
}

/// Evaluates `n` points of the study's source with its adapter, after one warm-up; returns
/// the allocations counted during the `n` calls and the evaluations reported.
struct Count<'a> {
    study: &'a ridestudy::study::Study,
    n: u64,
}

impl ModelVisitor for Count<'_> {
    type Output = (u64, f64);

    fn visit<M: PointModel>(self, model: &M) -> (u64, f64) {
        let source = StudyPoints::new(self.study);
        let mut ws = model.workspace();
        let mut out = [f64::NAN; MAX_OUTPUTS];
        let mut values = [f64::NAN; ridestudy::models::MAX_INPUTS];
        // a warm-up over every point, as a worker's first chunks would be
        for i in 0..source.len().min(64) {
            source.fill(i, &mut values);
            model.evaluate_at(i, &mut values, &mut ws, &mut out).unwrap();
        }
        let evaluations_slot = self.study.model.outputs().len();
        let mut evaluations = 0.0;
        let before = allocations();
        for i in 0..self.n {
            source.fill(i % source.len(), &mut values);
            model.evaluate_at(i % source.len(), &mut values, &mut ws, &mut out).unwrap();
            evaluations += out[evaluations_slot];
        }
        (allocations() - before, evaluations)
    }
}

#[test]
fn the_repeated_evaluation_does_not_allocate() {
    // the columns an optimisation's search computes, at 64 designs
    let text = format!(
        "{CAR}[axes]\nk = {{ logspace = [10000.0, 100000.0, 8] }}\nc = {{ logspace = [300.0, 10000.0, 8] }}\n[output]\ncolumns = [\"rms_body_acc_wk\", \"rms_travel\", \"dlc\"]\n"
    );
    let s = study(&text);
    let (allocations, _) = with_model(&s, Count { study: &s, n: 1000 });
    assert_eq!(allocations, 0, "allocations in 1000 evaluations");
}

#[test]
fn optimisations_allocate_per_start_not_per_evaluation() {
    let text = format!(
        "{CAR}[optimize]\nvary = {{ k = [10000.0, 100000.0], c = [300.0, 10000.0] }}\nminimize = \"rms_body_acc_wk\"\nsubject_to = [\"rms_travel <= 0.01\", \"dlc <= 0.14\"]\n[output]\ncolumns = [\"rms_body_acc_wk\", \"rms_travel\", \"dlc\"]\n"
    );
    let s = study(&text);
    let (allocations, evaluations) = with_model(&s, Count { study: &s, n: 20 });
    assert!(evaluations > 20.0 * 50.0, "{evaluations} evaluations in 20 optimisations");
    // the optimiser's vectors, about twenty per start (4 starts) and a few per optimisation;
    // one allocation per evaluation would add as many as there are evaluations
    assert!(allocations <= 20 * (4 * 25 + 20), "{allocations} allocations for {evaluations} evaluations");
    assert!((allocations as f64) < 0.5 * evaluations, "{allocations} allocations for {evaluations} evaluations");
}

/// The full car's point (its 14×14 modes, the two-track road's twelve certified RMS on each
/// coherence) allocates nothing either.
#[test]
fn the_full_car_does_not_allocate() {
    let text = "name = \"f\"\nmodel = \"full_car\"\n[fixed]\nm_s = 1400.0\nr_x = 0.6\nrho = 1.0\nl = 2.7\nchi = 0.55\nt1 = 1.55\nt2 = 1.53\nk1 = 24000.0\nk2 = 22000.0\nbeta = 0.08\nmn_ms = 0.11\np_k = 9.0\nx_seat = 0.1\ny_seat = 0.37\n[axes]\ncoherence = [\"identical\", \"isotropic\", \"independent\"]\nk_arb1 = [0.0, 20000.0]\n[road]\nclass = \"C\"\nu = 25.0\n";
    let s = study(text);
    let (allocations, _) = with_model(&s, Count { study: &s, n: 60 });
    assert_eq!(allocations, 0, "allocations in 60 full-car evaluations");
}

//! Property tests (proptest): the kernel oracle against the f64 reference on random lattices,
//! points and stable systems; the map writer and parser round trip; planner invariants
//! (parents before children, every edge reachable, exact SPEC 3 accounting, budgets).

use proptest::prelude::*;
use qrrt_harness::agreement::{ref_grid, NEAR_TIE};
use qrrt_harness::io::maps;
use qrrt_harness::planning::{self, PlanRequest, QrrtRule};
use qrrt_kernel::grid::generate::{random_lattice, Generator};
use qrrt_kernel::grid::map::{parse_map, write_map};
use qrrt_kernel::grid::Lattice32;
use qrrt_kernel::oracle::{ClosedLoop, Method};
use qrrt_kernel::planner::{Budget, Status};
use qrrt_kernel::{Point, Rng};

/// A random `w x h` lattice (up to 32 x 32) of concentration `r`.
fn lattice(w: u32, h: u32, r: f32, seed: u64) -> Lattice32 {
    let mut l = Lattice32::new(1, 1).unwrap();
    random_lattice(&mut l, w, h, r, Generator::Bernoulli, &mut Rng::seed_from_u64(seed)).unwrap();
    l
}

fn inside(l: &Lattice32, u: f32, v: f32) -> Point {
    let clamp = |x: f32, hi: u32| qrrt_kernel::grid::sample::clamp_half_open(x * hi as f32, 0.0, hi as f32);
    Point::new(clamp(u, l.width()), clamp(v, l.height()))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// A diagonal stable closed loop: the exact walk equals the reference, near-ties aside.
    #[test]
    fn exact_oracle_equals_the_reference(
        w in 1u32..=32, h in 1u32..=32, r in 0.0f32..0.7, seed in any::<u64>(),
        pu in 0.0f32..1.0, pv in 0.0f32..1.0, tu in 0.0f32..1.0, tv in 0.0f32..1.0,
        l1 in 0.05f32..20.0, l2 in 0.05f32..20.0,
    ) {
        let l = lattice(w, h, r, seed);
        let (p, t) = (inside(&l, pu, pv), inside(&l, tu, tv));
        let kernel = ClosedLoop::from_matrix([[-l1, 0.0], [0.0, -l2]], Method::Exact).unwrap();
        let k = kernel.reachable(&l, p, t).unwrap();
        let m = [[-f64::from(l1), 0.0], [0.0, -f64::from(l2)]];
        let reference = ref_grid(&l).reach(m, (p.x.into(), p.y.into()), (t.x.into(), t.y.into()));
        prop_assert!(k == reference.reachable || reference.corner_margin < NEAR_TIE,
            "kernel {k}, reference {reference:?} for {p:?} -> {t:?}");
    }

    /// Any stable closed loop [[-a, b], [-c, -d]] (a, d > 0, b c >= 0): the conservative
    /// method never accepts what the reference rejects (near-ties aside).
    #[test]
    fn conservative_oracle_never_accepts_more_than_the_reference(
        w in 1u32..=24, h in 1u32..=24, r in 0.0f32..0.6, seed in any::<u64>(),
        pu in 0.0f32..1.0, pv in 0.0f32..1.0, du in -3.0f32..3.0, dv in -3.0f32..3.0,
        a in 0.2f32..6.0, b in 0.0f32..4.0, c in 0.0f32..4.0, d in 0.2f32..6.0,
    ) {
        let l = lattice(w, h, r, seed);
        let p = inside(&l, pu, pv);
        let t = Point::new(
            qrrt_kernel::grid::sample::clamp_half_open(p.x + du, 0.0, w as f32),
            qrrt_kernel::grid::sample::clamp_half_open(p.y + dv, 0.0, h as f32),
        );
        let kernel = ClosedLoop::from_matrix([[-a, b], [-c, -d]], Method::Conservative).unwrap();
        let k = kernel.reachable(&l, p, t).unwrap();
        let m = [[-f64::from(a), f64::from(b)], [-f64::from(c), -f64::from(d)]];
        let reference = ref_grid(&l).reach(m, (p.x.into(), p.y.into()), (t.x.into(), t.y.into()));
        prop_assert!(!k || reference.reachable || reference.corner_margin < NEAR_TIE,
            "conservative accepted {p:?} -> {t:?}, the reference rejects: {reference:?}");
    }

    /// The writer and the parser round-trip every lattice, in the kernel and on the host.
    #[test]
    fn maps_round_trip(w in 1u32..=32, h in 1u32..=32, r in 0.0f32..=1.0, seed in any::<u64>()) {
        let l = lattice(w, h, r, seed);
        let mut text = String::new();
        write_map(&l, &mut text).unwrap();
        let mut again = Lattice32::new(1, 1).unwrap();
        parse_map(text.as_bytes(), &mut again).unwrap();
        prop_assert_eq!(&again, &l);
        let host = maps::parse(text.as_bytes()).unwrap();
        prop_assert_eq!(maps::to_text(&host), text);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// Planner invariants on random lattices, for every rule and RRT.
    #[test]
    fn planner_invariants(
        size in 8u32..=40, r in 0.1f32..0.6, seed in any::<u64>(), nodes in 1usize..=12,
        qubits in 3u32..=7, rule in 0usize..7, databases in 1u64..=200, calls in 1u64..=4000,
    ) {
        let mut rng = Rng::seed_from_u64(seed);
        let lattice = planning::random_lattice(size, r, Generator::Exact, &mut rng).unwrap();
        let rules = [
            QrrtRule::Paper, QrrtRule::Reference, QrrtRule::P2, QrrtRule::Exact,
            QrrtRule::Counting { bits: 4 }, QrrtRule::Bbht,
        ];
        let base = if rule == 6 { PlanRequest::rrt(nodes) } else { PlanRequest::qrrt(nodes, qubits, rules[rule]) };
        let budget = Budget { databases, samples: 20_000, oracle_calls: calls };
        let req = PlanRequest { budget, seed, ..base };
        let rep = planning::run(&lattice, &req, &mut Rng::seed_from_u64(seed)).unwrap();
        let grid = ref_grid(&lattice);
        let m = qrrt_harness::reference::paper_closed_loop();
        prop_assert_eq!(rep.parents[0], 0);
        for (i, (&n, &p)) in rep.nodes.iter().zip(&rep.parents).enumerate().skip(1) {
            prop_assert!((p as usize) < i);
            let from = rep.nodes[p as usize];
            let ok = grid.reach(m, (from[0].into(), from[1].into()), (n[0].into(), n[1].into()));
            prop_assert!(ok.reachable || ok.corner_margin < NEAR_TIE, "edge {p} -> {i} fails the reference");
        }
        prop_assert_eq!(rep.infeasible_edges, 0);
        let n = 1u64 << qubits;
        if rule == 6 {
            // RRT: one call per sample, never past the call budget.
            prop_assert_eq!((rep.oracle_calls, rep.oracle_evaluations), (rep.samples, 0));
            prop_assert!(rep.oracle_calls <= calls);
        } else {
            prop_assert!(rep.databases <= databases);
            prop_assert_eq!(rep.oracle_evaluations, n * rep.databases);
            if rule != 5 {
                // Fixed k: iterates + one check per database (+ counting's 2^t - 1). The last
                // database of a run that ran out of calls may stop before its iterates, which
                // would have crossed the budget: then it has no check.
                let counting = if rule == 4 { 15 * rep.databases } else { 0 };
                let full = rep.grover_iterations + rep.databases + counting;
                let stopped = rep.status == Status::BudgetExhausted && rep.oracle_calls + 1 == full;
                prop_assert!(rep.oracle_calls == full || stopped, "{} calls, {} expected", rep.oracle_calls, full);
            }
            // No round starts whose iterates and check would cross the budget, and BBHT searches
            // within what is left; only the counting rule's count (2^4 - 1 calls) is priced
            // inside the rule, and can cross it.
            let overrun = if rule == 4 { 15 } else { 0 };
            prop_assert!(rep.oracle_calls <= calls + overrun, "{} calls on a budget of {calls}", rep.oracle_calls);
            prop_assert_eq!(rep.budget_overrun, rep.oracle_calls.saturating_sub(calls));
        }
    }
}

/// A point for the index test: on the map, on a cell edge (a whole number), or off the map.
fn index_point(w: u32, h: u32) -> impl Strategy<Value = Point> {
    let coord = |n: u32| {
        prop_oneof![
            4 => (0.0f32..1.0).prop_map(move |u| u * n as f32),
            2 => (0..n).prop_map(|c| c as f32),
            1 => -3.0f32..(n as f32 + 3.0),
        ]
    };
    (coord(w), coord(h)).prop_map(|(x, y)| Point::new(x, y))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// The bucket index returns exactly the linear scan's nearest node (least key, then the
    /// smallest index), for both metrics, any bucket side, ties, cell edges and points off the
    /// map; and so does a `LentTree` with the index through every size of the tree.
    #[test]
    fn bucket_index_equals_the_linear_scan(
        (w, h, nodes, queries) in (1u32..200, 1u32..200).prop_flat_map(|(w, h)| (
            Just(w), Just(h),
            proptest::collection::vec(index_point(w, h), 1..300),
            proptest::collection::vec(index_point(w, h), 1..40),
        )),
        side in 1u32..24,
        dup in 0usize..4,
    ) {
        use qrrt_kernel::planner::tree::linear_nearest;
        use qrrt_kernel::planner::{BucketIndex, LentTree, Metric, TreeStore};
        // Duplicates force exact ties between indices.
        let mut nodes = nodes;
        for i in 0..dup.min(nodes.len()) {
            let p = nodes[i];
            nodes.push(p);
        }
        let mut heads = vec![0u32; BucketIndex::buckets_for(w, h, side)];
        let mut next = vec![0u32; nodes.len()];
        let mut index = BucketIndex::new(w, h, side, &mut heads, &mut next).unwrap();
        for (i, &n) in nodes.iter().enumerate() {
            index.insert(i as u16, n).unwrap();
        }
        for &q in &queries {
            for metric in [Metric::L2, Metric::L1] {
                prop_assert_eq!(index.nearest(&nodes, q, metric), linear_nearest(&nodes, q, metric));
            }
        }
        let (mut tn, mut tp) = (vec![Point::default(); nodes.len()], vec![0u16; nodes.len()]);
        let (mut th, mut tx) = (vec![0u32; BucketIndex::buckets_for(w, h, side)], vec![0u32; nodes.len()]);
        let index = BucketIndex::new(w, h, side, &mut th, &mut tx).unwrap();
        let mut tree = LentTree::new(nodes[0], &mut tn, &mut tp, Some(index)).unwrap();
        for (i, &n) in nodes.iter().enumerate().skip(1) {
            let q = queries[i % queries.len()];
            prop_assert_eq!(tree.nearest(q, Metric::L2), linear_nearest(&nodes[..i], q, Metric::L2));
            tree.push(n, (i / 2) as u16).unwrap();
        }
        prop_assert!(tree.is_full());
        // Trees past the threshold answered through the index, not the scan.
        prop_assert_eq!(tree.indexed(), nodes.len() >= qrrt_kernel::planner::tree::INDEX_FROM);
    }
}

//! criterion benches of the kernel's hot paths (`cargo bench -p qrrt-harness --bench kernel`).
//! End-to-end runs stay in `qrrt bench`; these time one operation each.

use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion};
use qrrt_harness::io::maps;
use qrrt_harness::jobs::experiment::make_case;
use qrrt_harness::trees::TreeBuffers;
use qrrt_kernel::grid::sample::uniform_point;
use qrrt_kernel::grid::Grid;
use qrrt_kernel::oracle::{LtiOracle, LtiSystem, Reachability};
use qrrt_kernel::planner::qrrt::{self, QrrtBuffers, QrrtConfig};
use qrrt_kernel::planner::rrt::{self, RrtConfig};
use qrrt_kernel::planner::rules::Environment;
use qrrt_kernel::planner::{candidate, Metric, Sampling, Tree, TreeStore};
use qrrt_kernel::quantum::{words_for, Amp, BornSampler, MarkedSet, StateVector};
use qrrt_kernel::{Point, Rng};

fn oracle(c: &mut Criterion) {
    let (lattice, _) = make_case(72, 0.55, 7).unwrap();
    let mut o = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
    let mut rng = Rng::seed_from_u64(1);
    // A free cell and a target 0.4 cells away (a short curve).
    let p = (0..lattice.cells())
        .find(|&i| lattice.is_free_index(i))
        .map(|i| Point::new((i % 72) as f32 + 0.5, (i / 72) as f32 + 0.5))
        .unwrap();
    let short = Point::new((p.x + 0.4).min(71.9), p.y);
    c.bench_function("oracle query, short (0.4 cells, r = 0.55 lattice)", |b| {
        b.iter(|| o.reachable(black_box(p), short, &mut rng))
    });
    // A long reachable curve: corner to corner of an empty 72 x 72 map.
    let empty = maps::lattice(72, 72).unwrap();
    let mut o2 = LtiOracle::new(&empty, &LtiSystem::PAPER).unwrap();
    let (a, z) = (Point::new(0.5, 0.5), Point::new(71.5, 71.5));
    assert!(o2.reachable(a, z, &mut rng).unwrap());
    c.bench_function("oracle query, long (corner to corner, empty 72 x 72)", |b| {
        b.iter(|| o2.reachable(black_box(a), z, &mut rng))
    });
}

fn nearest(c: &mut Criterion) {
    for m in [11usize, 1024, 65_536] {
        let mut rng = Rng::seed_from_u64(2);
        let mut buffers = TreeBuffers::new(m, 1024, 1024);
        let mut tree = buffers.tree(uniform_point(1024, 1024, &mut rng)).unwrap();
        for i in 1..m {
            tree.push(uniform_point(1024, 1024, &mut rng), (i / 2) as u16).unwrap();
        }
        let qs: Vec<Point> = (0..1024).map(|_| uniform_point(1024, 1024, &mut rng)).collect();
        let mut i = 0;
        c.bench_function(&format!("nearest parent, M = {m} (1024 x 1024 map)"), |b| {
            b.iter(|| {
                i = (i + 1) & 1023;
                tree.nearest(black_box(qs[i]), Metric::L2)
            })
        });
    }
}

fn database_fill(c: &mut Criterion) {
    // The paper's configuration: a 2^9 database of (candidate, nearest node) on L = 72,
    // r = 0.55, from an 11-node tree, each entry evaluated once (Algorithm 2 lines 3-8).
    let (lattice, start) = make_case(72, 0.55, 7).unwrap();
    let mut tree = Tree::<11>::new(start);
    let mut rng = Rng::seed_from_u64(3);
    while tree.len() < 11 {
        let p = uniform_point(72, 72, &mut rng);
        if lattice.is_free(p.x as i64, p.y as i64) {
            tree.push(p, 0).unwrap();
        }
    }
    let mut o = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
    c.bench_function("database fill, n = 9 (512 candidates + evaluations)", |b| {
        b.iter(|| {
            let mut marked = 0;
            for _ in 0..512 {
                let (t, parent) = candidate(&tree, Metric::L2, Sampling::Uniform, 72, 72, &mut rng).unwrap();
                let from = tree.nodes()[usize::from(parent)];
                marked += usize::from(o.reachable(from, t, &mut rng).unwrap());
            }
            marked
        })
    });
}

fn grover(c: &mut Criterion) {
    for n in [10u32, 16, 20] {
        let big = 1usize << n;
        let mut words = vec![0u32; words_for(big)];
        let mut set = MarkedSet::new(&mut words, big).unwrap();
        for i in 0..5 {
            set.insert((i * 7919) % big).unwrap();
        }
        let mut buf = vec![Amp::new(0.0, 0.0); big];
        let mut sv = StateVector::new(&mut buf, n).unwrap();
        sv.grover(&set, 1).unwrap();
        // An iterate on an arbitrary (non-uniform) state: the signed sum is one extra pass.
        c.bench_function(&format!("grover iterate, n = {n}"), |b| b.iter(|| sv.grover(&set, 1).unwrap()));
    }
}

fn born(c: &mut Criterion) {
    let n = 16u32;
    let big = 1usize << n;
    let mut words = vec![0u32; words_for(big)];
    let mut set = MarkedSet::new(&mut words, big).unwrap();
    set.insert(123).unwrap();
    let mut buf = vec![Amp::new(0.0, 0.0); big];
    let mut sv = StateVector::new(&mut buf, n).unwrap();
    sv.grover(&set, 50).unwrap();
    let mut cum = vec![0.0f64; big];
    let sampler = BornSampler::new(&sv, &mut cum).unwrap();
    let mut rng = Rng::seed_from_u64(4);
    c.bench_function("born sampling, one shot (n = 16, prepared)", |b| b.iter(|| sampler.sample(&mut rng)));
    c.bench_function("born sampling, one measure() (n = 16, O(N))", |b| {
        b.iter(|| sv.measure(&mut rng).unwrap())
    });
}

fn parse(c: &mut Criterion) {
    // den520d (256 x 257) from ../shared/maps, or the largest fixture when it is absent.
    let path =
        maps::shared_maps_dir().map(|d| d.join("den520d.map")).filter(|p| p.is_file()).unwrap_or_else(|| {
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures/lattices/gen-72-r55-s7.map")
        });
    let bytes = std::fs::read(&path).unwrap();
    let name = path.file_name().unwrap().to_string_lossy().into_owned();
    c.bench_function(&format!("parse {name}"), |b| b.iter(|| maps::parse(black_box(&bytes)).unwrap()));
}

fn planners(c: &mut Criterion) {
    let (lattice, start) = make_case(72, 0.55, 7).unwrap();
    let env = Environment { concentration: 0.55, length: 72.0 };
    let mut seed = 0u64;
    c.bench_function("q-RRT paper case (L = 72, r = 0.55, M = 11, n = 9, reference)", |b| {
        b.iter_batched(
            || {
                seed += 1;
                seed
            },
            |s| {
                let mut buffers = Box::new(QrrtBuffers::<512, { words_for(512) }>::new());
                let mut o = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
                let mut tree = Tree::<11>::new(start);
                qrrt::plan(
                    &mut o,
                    &QrrtConfig::paper(env),
                    buffers.workspace(),
                    &mut tree,
                    &mut Rng::seed_from_u64(s),
                )
                .unwrap()
            },
            BatchSize::SmallInput,
        )
    });
    c.bench_function("RRT case (L = 72, r = 0.55, M = 11)", |b| {
        b.iter_batched(
            || {
                seed += 1;
                seed
            },
            |s| {
                let mut o = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
                let mut tree = Tree::<11>::new(start);
                rrt::plan(&mut o, &RrtConfig::paper(), &mut tree, &mut Rng::seed_from_u64(s)).unwrap()
            },
            BatchSize::SmallInput,
        )
    });
}

/// A perfect oracle that records the queries a planner asks (to replay them).
struct Recording<'a> {
    inner: LtiOracle<'a, maps::HostLattice>,
    queries: Vec<(Point, Point)>,
}

impl Reachability for Recording<'_> {
    type Grid = maps::HostLattice;
    fn grid(&self) -> &maps::HostLattice {
        self.inner.grid()
    }
    fn reachable(
        &mut self,
        p: Point,
        t: Point,
        rng: &mut Rng,
    ) -> Result<bool, qrrt_kernel::oracle::OracleError> {
        self.queries.push((p, t));
        self.inner.reachable(p, t, rng)
    }
    fn evaluations(&self) -> u64 {
        self.inner.evaluations()
    }
}

/// A q-RRT run (a 2^9 database, BBHT, 600 nodes, seed 25) from `start`: the queries it asked
/// and its tree's nodes.
fn recorded_qrrt_run(lattice: &maps::HostLattice, start: Point) -> (Vec<(Point, Point)>, Vec<Point>) {
    let (w, h) = (lattice.width(), lattice.height());
    let mut rec =
        Recording { inner: LtiOracle::new(lattice, &LtiSystem::PAPER).unwrap(), queries: Vec::new() };
    let mut buffers = Box::new(QrrtBuffers::<512, { words_for(512) }>::new());
    let mut tree_buffers = TreeBuffers::new(600, w, h);
    let mut tree = tree_buffers.tree(start).unwrap();
    let cfg = QrrtConfig { nodes: 600, ..QrrtConfig::default() };
    qrrt::plan(&mut rec, &cfg, buffers.workspace(), &mut tree, &mut Rng::seed_from_u64(25)).unwrap();
    let nodes = tree.nodes().to_vec();
    (rec.queries, nodes)
}

/// The maps of the issue 25 benches: ost003d, den520d and Berlin_1_256 (a generated 256 x
/// 256, r = 0.3 lattice without ../shared), each with a start near its middle.
fn speed_maps() -> Vec<(String, maps::HostLattice, Point)> {
    let mut cases: Vec<(String, maps::HostLattice)> = Vec::new();
    if let Some(dir) = maps::shared_maps_dir() {
        for name in ["ost003d", "den520d", "Berlin_1_256"] {
            if let Ok(l) = maps::load(&dir.join(format!("{name}.map"))) {
                cases.push((name.to_string(), l));
            }
        }
    }
    if cases.is_empty() {
        let (lattice, _) = make_case(256, 0.3, 5).unwrap();
        cases.push(("generated 256 x 256, r = 0.3".to_string(), lattice));
    }
    cases
        .into_iter()
        .map(|(name, lattice)| {
            let (w, h) = (lattice.width(), lattice.height());
            // The free cell nearest the middle in index order.
            let mid = (h / 2) as usize * w as usize + (w / 2) as usize;
            let i = (mid..lattice.cells()).chain(0..mid).find(|&i| lattice.is_free_index(i)).unwrap();
            let start = Point::new((i % w as usize) as f32 + 0.5, (i / w as usize) as f32 + 0.5);
            (name, lattice, start)
        })
        .collect()
}

/// Issue 25 item 2: the bucket index against a k-d tree (kiddo 5, on the host) for the
/// nearest-parent queries of a q-RRT run: the final 600-node tree of [`recorded_qrrt_run`]
/// and the run's last 100,000 targets (uniform over the whole map, so most fall far from a
/// tree that covers a part of it). Prints how often kiddo's nearest differs from the exact
/// answer (the smallest index among the least keys).
fn nearest_kd(c: &mut Criterion) {
    use kiddo::{KdTree, SquaredEuclidean};
    use qrrt_kernel::planner::tree::linear_nearest;
    let mut group = c.benchmark_group("nearest parent on q-RRT's queries");
    for (name, lattice, start) in speed_maps() {
        let (w, h) = (lattice.width(), lattice.height());
        let (queries, nodes) = recorded_qrrt_run(&lattice, start);
        let targets: Vec<Point> = queries.iter().rev().take(100_000).map(|&(_, t)| t).collect();
        let mut buffers = TreeBuffers::new(nodes.len(), w, h);
        let mut tree = buffers.tree(nodes[0]).unwrap();
        let mut kd: KdTree<f32, 2> = KdTree::new();
        kd.add(&[nodes[0].x, nodes[0].y], 0);
        for (i, &n) in nodes.iter().enumerate().skip(1) {
            tree.push(n, 0).unwrap();
            kd.add(&[n.x, n.y], i as u64);
        }
        let (mut other_index, mut farther) = (0usize, 0usize);
        for &t in &targets {
            let exact = linear_nearest(&nodes, t, Metric::L2);
            assert_eq!(tree.nearest(t, Metric::L2), exact);
            let k = kd.nearest_one::<SquaredEuclidean>(&[t.x, t.y]).item as u16;
            if k != exact {
                other_index += 1;
                farther += usize::from(nodes[usize::from(k)].dist2(t) > nodes[usize::from(exact)].dist2(t));
            }
        }
        eprintln!(
            "{name}: {} nodes, {} queries; kiddo picks another node {other_index} times ({farther} of them farther by the kernel's key)",
            nodes.len(),
            targets.len()
        );
        group.throughput(criterion::Throughput::Elements(targets.len() as u64));
        group.bench_function(format!("{name}: bucket index (exact)"), |b| {
            b.iter(|| targets.iter().map(|&t| u64::from(tree.nearest(t, Metric::L2))).sum::<u64>())
        });
        group.bench_function(format!("{name}: kiddo k-d tree"), |b| {
            b.iter(|| {
                targets.iter().map(|&t| kd.nearest_one::<SquaredEuclidean>(&[t.x, t.y]).item).sum::<u64>()
            })
        });
        // Exact with kiddo: its nearest distance, then every node at that distance, least index.
        let exact_kd = |t: Point| -> u64 {
            let d = kd.nearest_one::<SquaredEuclidean>(&[t.x, t.y]).distance;
            kd.within_unsorted::<SquaredEuclidean>(&[t.x, t.y], d).iter().map(|n| n.item).min().unwrap_or(0)
        };
        assert!(targets.iter().all(|&t| exact_kd(t) == u64::from(linear_nearest(&nodes, t, Metric::L2))));
        group.bench_function(format!("{name}: kiddo k-d tree, ties resolved (exact)"), |b| {
            b.iter(|| targets.iter().map(|&t| exact_kd(t)).sum::<u64>())
        });
    }
    group.finish();
}

/// Issue 25: oracle evaluations per second on one core, the exact walk against the fast
/// paths, on the queries a q-RRT run (a 2^9 database, BBHT, 600 nodes) really asks, on
/// ost003d, den520d and Berlin_1_256 (a generated 256 x 256, r = 0.3 lattice without
/// ../shared). Prints each map's fast-path shares.
fn oracle_fast_paths(c: &mut Criterion) {
    use criterion::Throughput;
    use qrrt_kernel::grid::sums::BlockedSums;
    use qrrt_kernel::oracle::{ClosedLoop, FastLtiOracle};
    let mut group = c.benchmark_group("oracle on q-RRT's queries");
    for (name, lattice, start) in &speed_maps() {
        let (w, h) = (lattice.width(), lattice.height());
        let (queries, _) = recorded_qrrt_run(lattice, *start);
        let closed = ClosedLoop::new(&LtiSystem::PAPER).unwrap();
        let mut sums = vec![0u32; BlockedSums::len_for(w, h)];
        let mut fast = FastLtiOracle::new(lattice, closed, &mut sums).unwrap();
        let mut exact = LtiOracle::new(lattice, &LtiSystem::PAPER).unwrap();
        let agree = queries.iter().all(|&(p, t)| fast.query(p, t) == exact.query(p, t));
        let f = fast.fast_paths();
        let n = queries.len() as f64;
        eprintln!(
            "{name}: {} queries; target blocked {:.1} %, free box {:.1} %, walks {:.1} %; fast == exact on all: {agree}",
            queries.len(),
            100.0 * f.target_blocked as f64 / n,
            100.0 * f.free_box as f64 / n,
            100.0 * f.walks as f64 / n
        );
        assert!(agree);
        group.throughput(Throughput::Elements(queries.len() as u64));
        group.bench_function(format!("{name}: exact walk (LtiOracle)"), |b| {
            b.iter(|| queries.iter().filter(|&&(p, t)| exact.query(p, t) == Ok(true)).count())
        });
        group.bench_function(format!("{name}: fast paths (FastLtiOracle)"), |b| {
            b.iter(|| queries.iter().filter(|&&(p, t)| fast.query(p, t) == Ok(true)).count())
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    oracle,
    oracle_fast_paths,
    nearest_kd,
    nearest,
    database_fill,
    grover,
    born,
    parse,
    planners
);
criterion_main!(benches);

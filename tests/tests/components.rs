//! Component labels identical to the reference BFS on every lattice; the map parser
//! round-trips every map and agrees with the reference's own parser.

use qrrt_harness::agreement::ref_grid;
use qrrt_harness::io::maps;
use qrrt_harness::reference::RefGrid;
use qrrt_kernel::grid::components::NO_COMPONENT;
use qrrt_kernel::grid::generate::{random_lattice, Generator};
use qrrt_kernel::grid::Grid;
use qrrt_kernel::Rng;
use qrrt_tests::{manifest, skip_without_shared_maps};

fn assert_same_components<G: Grid + ?Sized>(what: &str, lattice: &G) {
    let (labels, sizes) = maps::components(lattice);
    let (rlabels, rsizes) = ref_grid(lattice).components();
    assert_eq!(sizes, rsizes, "{what}: component sizes differ");
    for (i, (&k, r)) in labels.iter().zip(&rlabels).enumerate() {
        let k = (k != NO_COMPONENT).then_some(k);
        assert_eq!(k, *r, "{what}: label of cell {i} differs");
    }
}

#[test]
fn labels_match_reference_on_random_lattices() {
    let mut rng = Rng::seed_from_u64(77);
    let mut lattice = maps::lattice(256, 257).unwrap();
    let mut n = 0;
    for &l in &[1u32, 2, 7, 8, 16, 33, 64, 128, 200] {
        for &r in &[0.0f32, 0.1, 0.3, 0.45, 0.55, 0.6, 0.8, 1.0] {
            for g in [Generator::Exact, Generator::Bernoulli] {
                random_lattice(&mut lattice, l, l, r, g, &mut rng).unwrap();
                assert_same_components(&format!("L={l} r={r} {g:?}"), &lattice);
                n += 1;
            }
        }
    }
    // Non-square sizes too.
    for &(w, h) in &[(1u32, 50u32), (50, 1), (31, 7), (256, 257)] {
        random_lattice(&mut lattice, w, h, 0.4, Generator::Exact, &mut rng).unwrap();
        assert_same_components(&format!("{w}x{h}"), &lattice);
        n += 1;
    }
    eprintln!("components identical to the reference on {n} random lattices");
}

#[test]
fn labels_match_reference_on_fixtures_and_maps() {
    for f in manifest() {
        assert_same_components(&f.name, &maps::load(&f.map_path()).unwrap());
    }
    let maps_found = maps::shared_maps();
    if maps_found.is_empty() {
        skip_without_shared_maps("labels_match_reference_on_fixtures_and_maps");
    }
    for p in maps_found {
        assert_same_components(&p.display().to_string(), &maps::load(&p).unwrap());
    }
}

#[test]
fn parser_round_trips_every_map() {
    let mut paths: Vec<_> = manifest().iter().map(|f| f.map_path()).collect();
    let shared = maps::shared_maps();
    if shared.is_empty() {
        skip_without_shared_maps("parser_round_trips_every_map");
    }
    paths.extend(shared);
    for p in paths {
        let text = std::fs::read_to_string(&p).unwrap();
        let lattice = maps::load(&p).unwrap();
        let reference = RefGrid::parse(&text).unwrap();
        assert_eq!(ref_grid(&lattice), reference, "{}: kernel parser disagrees with reference", p.display());
        let written = maps::to_text(&lattice);
        let again = maps::parse(written.as_bytes()).unwrap();
        assert_eq!(again, lattice, "{}: write/parse round trip changed the lattice", p.display());
        assert_eq!(maps::to_text(&again), written);
    }
}

#[test]
fn parser_errors_name_the_line() {
    let cases: &[(&str, u32, &str)] = &[
        ("type octile\nheight 2\nwidth 2\nmap\n..\n.\n", 6, "short row"),
        ("type octile\nheight 2\nwidth 2\nmap\n..\n...\n", 6, "long row"),
        ("type octile\nheight 2\nwidth 2\nmap\n..\n.?\n", 6, "column 1"),
        ("type octile\nheight two\nwidth 2\nmap\n", 2, "positive integer"),
        ("height 2\nwidth 2\nmap\n", 1, "type"),
        ("type octile\nheight 2\nwidth 2\nmap\n..\n", 6, "fewer than"),
        ("type octile\nheight 1\nwidth 2\nmap\n..\n@@\n", 6, "extra row"),
        ("type octile\nheight 5000\nwidth 300\nmap\n", 4, "capacity"),
        ("type octile\nheight 2\nwidth 2\nheight 2\nmap\n..\n..\n", 4, "twice"),
    ];
    for (text, line, needle) in cases {
        let err = maps::parse(text.as_bytes()).unwrap_err().to_string();
        assert!(err.starts_with(&format!("line {line}:")), "{text:?}: {err}");
        assert!(err.contains(needle), "{text:?}: {err}");
    }
}

#[test]
fn every_scenario_of_the_shared_scen_file_parses_and_fits_its_map() {
    use qrrt_kernel::grid::scen::scenarios;
    let Some(dir) = maps::shared_maps_dir() else {
        skip_without_shared_maps("every_scenario_of_the_shared_scen_file_parses_and_fits_its_map");
        return;
    };
    let bytes = std::fs::read(dir.join("ost003d-random-1.scen")).unwrap();
    let lattice = maps::load(&dir.join("ost003d.map")).unwrap();
    let (labels, _) = maps::components(&lattice);
    let mut n = 0;
    for s in scenarios(&bytes) {
        let s = s.unwrap();
        s.check_map(b"ost003d.map", lattice.width(), lattice.height()).unwrap();
        // Start and goal are free cells of the same component (Moving AI scenarios are solvable).
        let at = |(x, y): (u32, u32)| labels[(y * lattice.width() + x) as usize];
        assert_ne!(at(s.start), NO_COMPONENT, "line {}: start blocked", s.line);
        assert_eq!(at(s.start), at(s.goal), "line {}: goal in another component", s.line);
        // The generator's octile Dijkstra agrees with Moving AI's optimal length (the file
        // prints 8 decimals).
        if n % 10 == 0 {
            let d = qrrt_harness::jobs::scengen::octile_distances(&lattice, s.start);
            let ours = d[(s.goal.1 * lattice.width() + s.goal.0) as usize];
            assert!((ours - s.optimal).abs() < 1e-6, "line {}: ours {ours}, file {}", s.line, s.optimal);
        }
        n += 1;
    }
    assert_eq!(n, 1000);
}

/// `qrrt map scen`'s generator: the file parses, fits its map, quotas hold, buckets follow
/// the octile lengths, and the same seed gives the same file.
#[test]
fn generated_scenarios_are_valid_and_deterministic() {
    use qrrt_kernel::grid::scen::scenarios;
    let lattice = maps::load(&qrrt_tests::fixtures_dir().join("lattices/gen-72-r55-s7.map")).unwrap();
    let gen = |seed| {
        qrrt_harness::jobs::scengen::generate(
            &lattice,
            "gen-72-r55-s7.map",
            400,
            3,
            &mut Rng::seed_from_u64(seed),
        )
        .unwrap()
    };
    let map = qrrt_tests::fixtures_dir().join("lattices/gen-72-r55-s7.map");
    let reference = RefGrid::parse(&std::fs::read_to_string(map).unwrap()).unwrap();
    let text = gen(5);
    assert_eq!(text, gen(5));
    assert_ne!(text, gen(6));
    let mut per = std::collections::BTreeMap::new();
    let mut last = 0;
    for s in scenarios(text.as_bytes()) {
        let s = s.unwrap();
        s.check_map(b"gen-72-r55-s7.map", 72, 72).unwrap();
        assert_eq!(s.bucket, (s.optimal / 4.0).floor() as u32);
        assert!(s.bucket >= last, "sorted by bucket");
        last = s.bucket;
        *per.entry(s.bucket).or_insert(0) += 1;
        // The optimal length against the reference's octile distances (written apart from
        // the generator's Dijkstra).
        let d = reference.octile_distances((s.start.0 as usize, s.start.1 as usize));
        let want = d[(s.goal.1 * 72 + s.goal.0) as usize];
        assert!((want - s.optimal).abs() < 1e-7, "line {}: reference {want}, file {}", s.line, s.optimal);
    }
    assert!(per.values().all(|&n| n <= 3) && per.len() > 5, "{per:?}");
    // The committed fixture is what `qrrt map scen fixtures/lattices/gen-72-r55-s7.map
    // --pairs 400 --per-bucket 2 --seed 1` writes.
    let fixture =
        std::fs::read_to_string(qrrt_tests::fixtures_dir().join("scen/gen-72-r55-s7.scen")).unwrap();
    let again = qrrt_harness::jobs::scengen::generate(
        &lattice,
        "gen-72-r55-s7.map",
        400,
        2,
        &mut Rng::seed_from_u64(1),
    )
    .unwrap();
    assert_eq!(fixture, again, "fixtures/scen/gen-72-r55-s7.scen drifted from its generator");
}

//! The kernel's f32 quantum simulation against the f64 reference: closed forms, a naive
//! state vector, Born sampling, quantum counting and BBHT.

use qrrt_harness::reference::quantum as refq;
use qrrt_kernel::quantum::bbht::{self, SearchStatus};
use qrrt_kernel::quantum::counting;
use qrrt_kernel::quantum::{words_for, MarkedSet};
use qrrt_kernel::quantum::{Amp, StateVector, TwoAmplitude};
use qrrt_kernel::theory;
use qrrt_kernel::Rng;

/// Marked entries `i * 37 mod N` for `i < m` (37 is odd, so they are distinct), spread over
/// the mask words.
fn mark(words: &mut [u32], n: usize, m: usize) -> MarkedSet<'_> {
    let mut set = MarkedSet::new(words, n).unwrap();
    for i in 0..m {
        set.insert((i * 37) % n).unwrap();
    }
    assert_eq!(set.count(), m);
    set
}

#[test]
fn state_vector_matches_closed_form_and_two_amplitude_model() {
    let mut worst = (0.0f64, 0u32, 0usize, 0u32);
    let mut worst_two = 0.0f64;
    let mut cases = 0;
    for n in 1..=14u32 {
        let big = 1usize << n;
        let mut ms = vec![1, 2, 5, big / 8, big / 4, 3 * big / 4];
        ms.retain(|&m| m >= 1 && m <= big);
        ms.sort_unstable();
        ms.dedup();
        for m in ms {
            let mut words = vec![0u32; words_for(big)];
            let set = mark(&mut words, big, m);
            let mut buf = vec![Amp::new(0.0, 0.0); big];
            let mut sv = StateVector::new(&mut buf, n).unwrap();
            let mut two = TwoAmplitude::new(big as u64, m as u64).unwrap();
            let imax = theory::i_max(big as f32, m as f32).unwrap().max(1);
            for k in 0..=2 * imax {
                if k > 0 {
                    sv.grover(&set, 1).unwrap();
                    two.iterate();
                }
                let p = f64::from(sv.probability(&set).unwrap());
                let exact = refq::grover_probability(big as f64, m as f64, k);
                let err = (p - exact).abs();
                if err > worst.0 {
                    worst = (err, n, m, k);
                }
                worst_two = worst_two.max((two.probability() - exact).abs());
                cases += 1;
            }
            // The multi-iterate fused path from a fresh start lands on the same value.
            let mut buf2 = vec![Amp::new(0.0, 0.0); big];
            let mut sv2 = StateVector::new(&mut buf2, n).unwrap();
            sv2.grover(&set, imax).unwrap();
            let exact = refq::grover_probability(big as f64, m as f64, imax);
            let err = (f64::from(sv2.probability(&set).unwrap()) - exact).abs();
            assert!(err <= 1e-5, "n={n} m={m} k={imax}: fused error {err}");
        }
    }
    eprintln!(
        "f32 state vector vs sin^2((2k+1)theta): worst |dP| = {:.3e} at n={} m={} k={} over {cases} cases; \
         two-amplitude model worst {:.3e}",
        worst.0, worst.1, worst.2, worst.3, worst_two
    );
    assert!(worst.0 <= 1e-5, "worst error {worst:?}");
    assert!(worst_two <= 1e-9);
}

/// The long run: n = 20, m = 1, the optimal k = 804 iterates. The f32 norm drifts over so many
/// iterates; `probability` divides it out, so P stays within 1e-5 of sin^2((2k+1)theta) and
/// never exceeds 1 (docs/reproducing.md: n = 24 measured with `qrrt grover`).
#[test]
fn long_runs_keep_p_within_1e_5_and_at_most_1() {
    let n = 20u32;
    let big = 1usize << n;
    for m in [1usize, 3] {
        let mut words = vec![0u32; words_for(big)];
        let set = mark(&mut words, big, m);
        let mut buf = vec![Amp::new(0.0, 0.0); big];
        let mut sv = StateVector::new(&mut buf, n).unwrap();
        let k = theory::i_max(big as f32, m as f32).unwrap();
        sv.grover(&set, k).unwrap();
        let p = sv.probability(&set).unwrap();
        let exact = refq::grover_probability(big as f64, m as f64, k);
        eprintln!(
            "n={n} m={m} k={k}: P = {p}, exact {exact}, |dP| = {:.2e}, norm {}",
            (f64::from(p) - exact).abs(),
            sv.norm_sqr()
        );
        assert!(p <= 1.0, "P = {p} > 1");
        assert!((f64::from(p) - exact).abs() <= 1e-5, "n={n} m={m} k={k}: {p} vs {exact}");
    }
}

#[test]
fn state_vector_matches_naive_f64_state_vector() {
    let n = 9u32;
    let big = 1usize << n;
    let mut words = vec![0u32; words_for(big)];
    let set = mark(&mut words, big, 7);
    let flags: Vec<bool> = (0..big).map(|i| set.contains(i)).collect();
    let mut buf = vec![Amp::new(0.0, 0.0); big];
    let mut sv = StateVector::new(&mut buf, n).unwrap();
    let mut naive = refq::NaiveState::uniform(big);
    for _ in 0..12 {
        sv.grover(&set, 1).unwrap();
        naive.iterate(&flags);
        for (a, b) in sv.amplitudes().iter().zip(&naive.amps) {
            assert!((f64::from(a.re) - b).abs() < 1e-6 && a.im == 0.0);
        }
    }
    assert!((f64::from(sv.probability(&set).unwrap()) - naive.probability(&flags)).abs() < 1e-6);
}

#[test]
fn paper_example_n10_m5_k11() {
    assert_eq!(theory::i_max(1024.0, 5.0).unwrap(), 11);
    let mut words = vec![0u32; words_for(1024)];
    let set = mark(&mut words, 1024, 5);
    let mut buf = vec![Amp::new(0.0, 0.0); 1024];
    let mut sv = StateVector::new(&mut buf, 10).unwrap();
    sv.grover(&set, 11).unwrap();
    let p = sv.probability(&set).unwrap();
    assert_eq!(format!("{p:.4}"), "0.9986");
    assert_eq!(format!("{:.4}", refq::grover_probability(1024.0, 5.0, 11)), "0.9986");
}

#[test]
fn born_sampling_passes_chi_square() {
    // A non-uniform complex state on 16 entries: |a_i|^2 proportional to i + 1, with phases.
    let mut buf = vec![Amp::new(0.0, 0.0); 16];
    let mut sv = StateVector::new(&mut buf, 4).unwrap();
    let total: f64 = (1..=16).map(f64::from).sum();
    for (i, a) in sv.amplitudes_mut().iter_mut().enumerate() {
        let mag = ((i as f64 + 1.0) / total).sqrt();
        let phase = i as f64 * 0.7;
        *a = Amp::new((mag * phase.cos()) as f32, (mag * phase.sin()) as f32);
    }
    let norm: f64 = sv.amplitudes().iter().map(|a| f64::from(a.norm_sqr())).sum();
    let shots = 1_000_000u32;
    let chi2 = |counts: &[u32; 16]| -> f64 {
        counts
            .iter()
            .zip(sv.amplitudes())
            .map(|(&c, a)| {
                let e = f64::from(shots) * f64::from(a.norm_sqr()) / norm;
                (f64::from(c) - e).powi(2) / e
            })
            .sum()
    };
    // The linear scan (`measure`) and the O(log N) sampler, each on its own seed.
    let mut rng = Rng::seed_from_u64(20_231_212);
    let mut linear = [0u32; 16];
    for _ in 0..shots {
        linear[sv.measure(&mut rng).unwrap()] += 1;
    }
    let mut cum = vec![0.0f64; 16];
    let sampler = qrrt_kernel::quantum::BornSampler::new(&sv, &mut cum).unwrap();
    let mut rng = Rng::seed_from_u64(77);
    let mut searched = [0u32; 16];
    for _ in 0..shots {
        searched[sampler.sample(&mut rng)] += 1;
    }
    let (a, b) = (chi2(&linear), chi2(&searched));
    // 15 degrees of freedom: P(chi^2 > 37.697) = 0.001.
    eprintln!(
        "Born sampling over 16 outcomes, 10^6 shots each: chi^2 = {a:.2} (linear scan), {b:.2} (prefix sums + binary search); critical 37.70 at p = 0.001"
    );
    assert!(a < 37.697, "linear chi^2 = {a}");
    assert!(b < 37.697, "binary-search chi^2 = {b}");
}

#[test]
fn bbht_mean_cost_within_theorem_3() {
    let n = 10u32;
    let big = 1usize << n;
    let runs = 1500;
    for &m in &[1usize, 3, 10, 50, 200, 700] {
        let mut words = vec![0u32; words_for(big)];
        let set = mark(&mut words, big, m);
        let mut buf = vec![Amp::new(0.0, 0.0); big];
        let mut sv = StateVector::new(&mut buf, n).unwrap();
        let mut rng = Rng::seed_from_u64(m as u64);
        let (mut calls, mut iters) = (0u64, 0u64);
        for _ in 0..runs {
            let out = bbht::search(&mut sv, &set, 100_000, &mut rng).unwrap();
            match out.status {
                SearchStatus::Found(i) => assert!(set.contains(i)),
                SearchStatus::BudgetExhausted => panic!("budget exhausted with m = {m}"),
            }
            calls += out.oracle_calls;
            iters += out.grover_iterations;
        }
        let theta = (m as f64 / big as f64).sqrt().asin();
        let m0 = 1.0 / (2.0 * theta).sin();
        let (mean_calls, mean_iters) = (calls as f64 / runs as f64, iters as f64 / runs as f64);
        eprintln!(
            "BBHT N={big} m={m}: mean oracle calls {mean_calls:.2} (Grover iterates {mean_iters:.2}), bound 9/2 m0 = {:.2}",
            4.5 * m0
        );
        // Statistical slack: 1500 runs keep the standard error of the mean well under 5%.
        assert!(mean_calls <= 4.5 * m0 * 1.05, "m={m}: {mean_calls} > 9/2 m0 = {}", 4.5 * m0);
    }
    // No marked entry: the budget ends the search.
    let mut words = vec![0u32; words_for(big)];
    let set = mark(&mut words, big, 0);
    let mut buf = vec![Amp::new(0.0, 0.0); big];
    let mut sv = StateVector::new(&mut buf, n).unwrap();
    let out = bbht::search(&mut sv, &set, 500, &mut Rng::seed_from_u64(1)).unwrap();
    assert_eq!(out.status, SearchStatus::BudgetExhausted);
    assert!(out.oracle_calls <= 500);
}

#[test]
fn counting_distribution_and_error_bound() {
    for &(big, m, t) in &[(64u64, 5u64, 6u32), (1024, 100, 7), (256, 200, 5)] {
        let reference = refq::counting_distribution(big as f64, m as f64, t);
        for (y, r) in reference.iter().enumerate() {
            let k = counting::outcome_probability(big, m, t, y as u32).unwrap();
            assert!((k - r).abs() < 1e-9, "N={big} m={m} t={t} y={y}: {k} vs {r}");
        }
    }
    let runs = 4000;
    for &(big, m, t) in &[(1024u64, 5u64, 8u32), (1024, 100, 8), (4096, 1000, 10), (512, 400, 6)] {
        let mut rng = Rng::seed_from_u64(big + m);
        let bound = counting::error_bound(big, m, t);
        let mut within = 0;
        for _ in 0..runs {
            let est = counting::count(big, m, t, &mut rng).unwrap();
            assert_eq!(est.oracle_calls, (1 << t) - 1);
            within += usize::from((est.estimate - m as f64).abs() <= bound);
        }
        let share = within as f64 / runs as f64;
        let floor = 8.0 / std::f64::consts::PI.powi(2);
        eprintln!("counting N={big} m={m} t={t}: {share:.3} of runs within the BHT bound {bound:.2} (theorem: >= {floor:.3})");
        // Three standard errors below 8/pi^2.
        assert!(share >= floor - 3.0 * (floor * (1.0 - floor) / runs as f64).sqrt(), "{share}");
    }
}

#[test]
fn formulas_match_f64_reference() {
    use qrrt_kernel::theory::PStarCoefficients;
    let close = |a: f32, b: f64, what: &str| {
        assert!((f64::from(a) - b).abs() <= 2e-5 * b.abs().max(1.0), "{what}: {a} vs {b}");
    };
    for &(n, m) in &[(1024.0f32, 5.0f32), (512.0, 40.0), (2048.0, 1500.0), (16.0, 1.0)] {
        close(theory::p_e(n, m).unwrap(), refq::p_e(f64::from(n), f64::from(m)), "p_e");
    }
    for r in [0.05f32, 0.3, 0.45, 0.55, 0.7, 0.9] {
        close(theory::p_e_lim(r).unwrap(), refq::p_e_lim(f64::from(r)), "p_e_lim");
        for l in [8.0f32, 32.0, 72.0, 128.0] {
            close(
                theory::p_star(r, l, PStarCoefficients::PAPER).unwrap(),
                refq::p_star(r.into(), l.into(), refq::PAPER),
                "p*",
            );
            close(
                theory::p_star(r, l, PStarCoefficients::REFERENCE).unwrap(),
                refq::p_star(r.into(), l.into(), refq::REFERENCE),
                "p* reference",
            );
            let l2 = 3.0 * f64::from(l) / 11f64.sqrt();
            close(
                theory::p2_star(r, l, 11, PStarCoefficients::PAPER).unwrap(),
                refq::p_star(r.into(), l2, refq::PAPER),
                "p2*",
            );
        }
    }
    close(theory::l1_distance(0.5, 4.0).unwrap(), refq::l1_distance(0.5, 4.0), "D_L1");
    // Theorem 1: P(E) is strictly increasing in m/N over the paper's domain (0.04, 0.75) (the
    // reference's f64 formula, at steps of 0.01), so P(E) at a share s lies below its limit
    // P(E_lim) at every r >= s there; the kernel's f32 values agree with the reference's.
    let n_total = 10_000.0f32;
    let shares: Vec<u32> = (5..75).collect(); // m/N = 0.05 .. 0.74, m = 100 s exactly
    for w in shares.windows(2) {
        let (a, b) = (f64::from(w[0]) / 100.0, f64::from(w[1]) / 100.0);
        assert!(refq::p_e(1.0, b) > refq::p_e(1.0, a), "P(E) not increasing between m/N = {a} and {b}");
    }
    for &s in &shares {
        let m = (s * 100) as f32;
        let pe = theory::p_e(n_total, m).unwrap();
        close(pe, refq::p_e(f64::from(n_total), f64::from(m)), "P(E)");
        for &r in shares.iter().filter(|&&r| r >= s) {
            let lim = theory::p_e_lim(r as f32 / 100.0).unwrap();
            close(lim, refq::p_e_lim(f64::from(r) / 100.0), "P(E_lim)");
            assert!(
                pe <= lim + 1e-6,
                "P(E) = {pe} at m/N = {} above P(E_lim) = {lim} at r = {}",
                s as f32 / 100.0,
                r as f32 / 100.0
            );
        }
    }
    // Eqs. (ThmAtLeastOnce) and (Fstar1) against the reference's, and Proposition 1 at
    // q = v = 0 reduces to Theorem 1.
    for &r in &[0.05f32, 0.2, 0.45, 0.7] {
        for &m in &[1u32, 2, 11, 64] {
            close(theory::p_f_bound(r, m).unwrap(), refq::p_f_bound(r.into(), m), "P(F) bound");
            for &(q, v) in &[(0.0f32, 0.0f32), (0.1, 0.2), (0.3, 0.05)] {
                close(
                    theory::p_fstar_bound(r, q, v, m).unwrap(),
                    refq::p_fstar_bound(r.into(), q.into(), v.into(), m),
                    "P(F*) bound",
                );
            }
            close(
                theory::p_fstar_bound(r, 0.0, 0.0, m).unwrap(),
                refq::p_f_bound(r.into(), m),
                "P(F*) at q = v = 0",
            );
        }
    }
    let pe_lim = theory::p_e_lim(0.5).unwrap();
    assert!(theory::p_f_bound(0.5, 11).unwrap() > theory::p_f_bound(0.5, 2).unwrap());
    assert_eq!(theory::p_g(pe_lim, 0.0, 0.0).unwrap(), 1.0 - pe_lim);
    assert!(
        theory::p_e_lim(1.5).is_err() && theory::p_star(f32::NAN, 72.0, PStarCoefficients::PAPER).is_err()
    );
}

//! What `P` workers find when each measures the same amplified database once: the quantities
//! of Pq-RRT (Lathrop, Boardman and Martinez, "Parallel Quantum Rapidly-Exploring Random
//! Trees", IEEE Access 12, 2024). A manager builds one database, every worker
//! applies the same `k` iterates to its own copy of `W|0>` and measures it; the picks are
//! independent draws from one distribution.
//!
//! The follow-up paper gives the probabilities that the workers find any and all of the
//! database's solutions, with and without reachability errors. Its body was not readable
//! here, so these are the standard derivations (written out in the book, chapter
//! "Parallel workers"), in the paper's terms:
//!
//! * the oracle tags `t + f` of the `N` entries: `t` true solutions and `f` false positives;
//!   `g` further solutions are false negatives, untagged;
//! * Eq. (Ec) over the tagged set gives one measurement's chance `s = sin^2((2k + 1) theta)`,
//!   `sin^2 theta = (t + f) / N`, shared evenly by the tagged entries (`a = s / (t + f)`
//!   each); the untagged entries share `1 - s` (`b = (1 - s) / (N - t - f)` each);
//! * a pick is a solution with probability `h = t a + g b` (the final check then passes), so
//!   `P(any) = 1 - (1 - h)^P`, and the expected number of distinct solutions is
//!   `t (1 - (1 - a)^P) + g (1 - (1 - b)^P)`;
//! * `P(all)`, every one of the `t + g` solutions picked at least once, is 0 when `P < t + g`;
//!   else an exact recursion over the picks (how many of each kind have been found), with
//!   no cancellation.
//!
//! With a perfect oracle (`f = g = 0`) these are the error-free forms: `a = s / m`,
//! `P(any) = 1 - (1 - s)^P`, `E = m (1 - (1 - s / m)^P)`.

use super::{success_probability, TheoryError};

/// Most workers the formulas (and Pq-RRT) take: the exact `P(all)` recursion keeps
/// `(t + 1)(g + 1) <= (MAX_WORKERS / 2 + 1)^2` probabilities on the stack.
pub const MAX_WORKERS: usize = 64;

/// Cells of the `P(all)` recursion: the largest `(t + 1)(g + 1)` with `t + g <= MAX_WORKERS`.
const CELLS: usize = (MAX_WORKERS / 2 + 1) * (MAX_WORKERS / 2 + 1);

/// One shared database as the oracle tagged it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SharedDatabase {
    /// Entries `N = 2^n`.
    pub entries: u32,
    /// Solutions the oracle tagged (true positives) `t`.
    pub tagged_solutions: u32,
    /// Non-solutions the oracle tagged (false positives) `f`.
    pub false_positives: u32,
    /// Solutions the oracle left untagged (false negatives) `g`.
    pub false_negatives: u32,
}

impl SharedDatabase {
    /// A database of `entries` with `m` solutions and a perfect oracle.
    pub const fn perfect(entries: u32, m: u32) -> Self {
        SharedDatabase { entries, tagged_solutions: m, false_positives: 0, false_negatives: 0 }
    }

    /// All solutions `t + g`.
    pub const fn solutions(&self) -> u64 {
        self.tagged_solutions as u64 + self.false_negatives as u64
    }
}

/// What `P` workers' picks give, one measurement each after `k` iterates.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct WorkerOdds {
    /// One pick's chance of being a solution, `h`.
    pub per_pick: f32,
    /// At least one worker picks a solution.
    pub any: f32,
    /// Every solution is picked by some worker (1 when there is none).
    pub all: f32,
    /// Expected number of distinct solutions picked.
    pub expected_distinct: f32,
}

/// `x^p` by repeated multiplication (`p <= MAX_WORKERS`).
fn pow(x: f32, p: u32) -> f32 {
    (0..p).fold(1.0, |acc, _| acc * x)
}

/// The expected number of distinct solutions `P` workers pick when `m` solutions share a
/// success probability `s` per pick: `m (1 - (1 - s / m)^P)` (0 without solutions). Pq-RRT's
/// manager chooses `k` with it ([`crate::planner::pqrrt`]).
pub fn expected_distinct(m: f32, s: f32, workers: u32) -> f32 {
    if m <= 0.0 || s <= 0.0 {
        return 0.0;
    }
    let per = (s / m).clamp(0.0, 1.0);
    m * (1.0 - pow(1.0 - per, workers))
}

/// The `k` in `0..=k_max` that minimises the depth per node of `P` workers on a database of
/// `N` entries with `m` solutions, `(k + 1) / E(distinct)`: the smallest on ties; 0 when there
/// is nothing to find. With `P = 1` it minimises q-RRT's calls per node, `(k + 1) / s(k)`.
pub fn best_iterates(n_total: f32, m: f32, k_max: u32, workers: u32) -> u32 {
    let mut best = (0u32, f32::INFINITY);
    for k in 0..=k_max {
        let s = success_probability(n_total, m, k).unwrap_or(0.0);
        let found = expected_distinct(m, s, workers);
        if found > 0.0 {
            let cost = (k as f32 + 1.0) / found;
            if cost < best.1 {
                best = (k, cost);
            }
        }
    }
    best.0
}

/// The any, all and expected-distinct odds of `workers` workers that each measure `db` once
/// after `k` iterates (the derivations in the module doc). Errors: a database of no entries
/// or with more tagged and missed entries than entries ([`TheoryError::CountOutOfRange`]),
/// `workers` 0 or over [`MAX_WORKERS`] ([`TheoryError::WorkersOutOfRange`]).
pub fn worker_odds(db: &SharedDatabase, k: u32, workers: u32) -> Result<WorkerOdds, TheoryError> {
    if workers == 0 || workers as usize > MAX_WORKERS {
        return Err(TheoryError::WorkersOutOfRange);
    }
    let n = u64::from(db.entries);
    let tagged = u64::from(db.tagged_solutions) + u64::from(db.false_positives);
    if n == 0 || tagged + u64::from(db.false_negatives) > n {
        return Err(TheoryError::CountOutOfRange);
    }
    let s = if tagged == 0 { 0.0 } else { success_probability(n as f32, tagged as f32, k)? };
    let a = if tagged == 0 { 0.0 } else { s / tagged as f32 };
    let untagged = n - tagged;
    let b = if untagged == 0 { 0.0 } else { (1.0 - s) / untagged as f32 };
    let (t, g) = (db.tagged_solutions as f32, db.false_negatives as f32);
    let h = (t * a + g * b).clamp(0.0, 1.0);
    let any = 1.0 - pow(1.0 - h, workers);
    let expected_distinct = expected_distinct(t, a * t, workers) + expected_distinct(g, b * g, workers);
    let all = all_found(db.tagged_solutions, db.false_negatives, a, b, workers);
    Ok(WorkerOdds { per_pick: h, any, all, expected_distinct })
}

/// `P(all)`: every one of `t` solutions of chance `a` and `g` of chance `b` per pick is
/// picked within `workers` picks. State `(i, j)`: `i` of the first kind and `j` of the
/// second found; each pick moves to `(i + 1, j)` with `(t - i) a`, to `(i, j + 1)` with
/// `(g - j) b`, and stays otherwise. Updated in place from the far corner, so each cell
/// reads its neighbours' previous values.
fn all_found(t: u32, g: u32, a: f32, b: f32, workers: u32) -> f32 {
    let (t, g) = (t as usize, g as usize);
    if t + g == 0 {
        return 1.0;
    }
    if t + g > workers as usize {
        return 0.0;
    }
    let cols = g + 1;
    let mut p = [0.0f32; CELLS];
    if let Some(origin) = p.first_mut() {
        *origin = 1.0;
    }
    for _ in 0..workers {
        for i in (0..=t).rev() {
            for j in (0..=g).rev() {
                let stay = 1.0 - (t - i) as f32 * a - (g - j) as f32 * b;
                let here = p.get(i * cols + j).copied().unwrap_or(0.0) * stay;
                let from_a = match i.checked_sub(1) {
                    Some(i0) => p.get(i0 * cols + j).copied().unwrap_or(0.0) * (t - i0) as f32 * a,
                    None => 0.0,
                };
                let from_b = match j.checked_sub(1) {
                    Some(j0) => p.get(i * cols + j0).copied().unwrap_or(0.0) * (g - j0) as f32 * b,
                    None => 0.0,
                };
                if let Some(cell) = p.get_mut(i * cols + j) {
                    *cell = here + from_a + from_b;
                }
            }
        }
    }
    p.get(t * cols + g).copied().unwrap_or(0.0).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_worker_is_eq_ec() {
        let db = SharedDatabase::perfect(512, 7);
        let o = worker_odds(&db, 3, 1).unwrap();
        let s = success_probability(512.0, 7.0, 3).unwrap();
        assert!((o.any - s).abs() < 1e-6);
        assert!((o.expected_distinct - s).abs() < 1e-6);
        assert_eq!(o.all, 0.0, "one pick cannot find 7 solutions");
    }

    #[test]
    fn one_solution_all_is_any() {
        let db = SharedDatabase::perfect(256, 1);
        for p in [1, 2, 8, 16] {
            let o = worker_odds(&db, 12, p).unwrap();
            assert!((o.all - o.any).abs() < 1e-5, "P = {p}: {o:?}");
            assert!((o.expected_distinct - o.any).abs() < 1e-5);
        }
    }

    #[test]
    fn two_solutions_all_by_inclusion_exclusion() {
        // All of 2 equally likely solutions (chance s/2 each): 1 - 2 (1 - s/2)^P + (1 - s)^P.
        let db = SharedDatabase::perfect(128, 2);
        let s = success_probability(128.0, 2.0, 5).unwrap();
        for p in [2u32, 3, 8, 16] {
            let want = 1.0 - 2.0 * pow(1.0 - s / 2.0, p) + pow(1.0 - s, p);
            let o = worker_odds(&db, 5, p).unwrap();
            assert!((o.all - want).abs() < 1e-5, "P = {p}: {} vs {want}", o.all);
        }
    }

    #[test]
    fn errors_shift_the_odds() {
        // A false negative is found only by an unamplified pick; a false positive takes a
        // tagged share and never passes the check.
        let perfect = worker_odds(&SharedDatabase::perfect(512, 4), 5, 8).unwrap();
        let fp = SharedDatabase { false_positives: 4, ..SharedDatabase::perfect(512, 4) };
        let fp = worker_odds(&fp, 5, 8).unwrap();
        assert!(fp.per_pick < perfect.per_pick);
        let fnr = SharedDatabase { false_negatives: 2, ..SharedDatabase::perfect(512, 2) };
        let fnr = worker_odds(&fnr, 5, 8).unwrap();
        assert!(fnr.all < perfect.all + 1e-6 && fnr.all >= 0.0);
        assert!(fnr.expected_distinct < perfect.expected_distinct);
    }

    #[test]
    fn fewer_iterates_pay_for_more_workers() {
        // One worker: near Eq. (imax). Sixteen workers on 4 solutions: fewer iterates, since
        // the picks saturate at m.
        let one = best_iterates(512.0, 4.0, 8, 1);
        let many = best_iterates(512.0, 4.0, 8, 16);
        assert!(many < one, "{many} vs {one}");
        assert_eq!(best_iterates(512.0, 0.0, 8, 4), 0);
        assert!((expected_distinct(1.0, 0.5, 2) - 0.75).abs() < 1e-6);
    }

    #[test]
    fn bad_counts_are_refused() {
        let db = SharedDatabase::perfect(64, 3);
        assert_eq!(worker_odds(&db, 1, 0), Err(TheoryError::WorkersOutOfRange));
        assert_eq!(worker_odds(&db, 1, 65), Err(TheoryError::WorkersOutOfRange));
        let over = SharedDatabase { false_negatives: 62, ..db };
        assert_eq!(worker_odds(&over, 1, 8), Err(TheoryError::CountOutOfRange));
        assert_eq!(worker_odds(&SharedDatabase::perfect(0, 0), 1, 8), Err(TheoryError::CountOutOfRange));
        // No solution at all: nothing to find, "all" vacuous.
        let none = worker_odds(&SharedDatabase::perfect(64, 0), 1, 8).unwrap();
        assert_eq!((none.any, none.all, none.expected_distinct), (0.0, 1.0, 0.0));
    }

    #[test]
    fn the_largest_recursion_fits() {
        // t + g = 64 = P: the recursion's largest table, (33)(33) cells.
        let db = SharedDatabase { false_negatives: 32, ..SharedDatabase::perfect(1024, 32) };
        let o = worker_odds(&db, 2, 64).unwrap();
        assert!(o.all >= 0.0 && o.all < 1e-6, "{o:?}");
    }
}

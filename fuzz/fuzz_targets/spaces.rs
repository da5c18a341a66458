//! The space planners (issue 36) over the kinematic chain, in both of its spaces, with
//! arbitrary links, ranges, goal biases, database sizes, budgets and seeds. Never panics;
//! parents precede children; the call budget holds (a connection step may overrun it by one
//! state check); every edge passes the kernel's own checks in its tree's direction.
#![no_main]

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use qrrt_kernel::planner::qround::{Posteriors, Search};
use qrrt_kernel::planner::{Budget, FILL_TREE};
use qrrt_kernel::quantum::{words_for, Amp};
use qrrt_kernel::space::chain::KinematicChain;
use qrrt_kernel::space::planners::qconnect::QconnectRounds;
use qrrt_kernel::space::planners::qrrt::{SpaceEntry, SpaceWorkspace};
use qrrt_kernel::space::planners::{self as sp, SpaceConfig};
use qrrt_kernel::space::{ChainPose, ChainSpace, Space, SpaceTree};
use qrrt_kernel::Rng;

#[derive(Debug, Arbitrary)]
struct Input {
    links: u8,
    linear: bool,
    planner: u8,
    range: u8,
    bias: u8,
    qubits: u8,
    calls: u16,
    exact: bool,
    seed: u64,
}

fn check_tree(space: &ChainSpace, tree: &SpaceTree<'_, ChainPose>, forward: bool) {
    let mut copy = space.clone();
    let mut rng = Rng::seed_from_u64(0);
    for (i, (s, &p)) in tree.states().iter().zip(tree.parents()).enumerate().skip(1) {
        assert!((p as usize) < i);
        let parent = tree.node(p);
        let ok = if forward {
            copy.check_motion(&parent, s, &mut rng).unwrap()
        } else {
            copy.check_state(s, &mut rng).unwrap() && copy.check_motion(s, &parent, &mut rng).unwrap()
        };
        assert!(ok, "edge {p} -> {i} fails its check");
    }
}

fuzz_target!(|input: Input| {
    let links = 2 + usize::from(input.links % 7);
    let Ok(chain) = KinematicChain::horn(links) else { return };
    let mut space = if input.linear { ChainSpace::linear(chain) } else { ChainSpace::new(chain) };
    let calls = u64::from(input.calls % 3000) + 1;
    let defaults = SpaceConfig::ompl(&space, Some(space.goal()));
    let cfg = SpaceConfig {
        nodes: FILL_TREE,
        goal_bias: f32::from(input.bias) / 255.0,
        range: defaults.range * (0.05 + f32::from(input.range) / 64.0),
        search: if input.exact { Search::Exact } else { Search::default() },
        budget: Budget { oracle_calls: calls, ..Budget::default() },
        ..defaults
    };
    let n = 1usize << (1 + input.qubits % 6);
    let (mut amps, mut mask, mut entries) =
        (vec![Amp::new(0.0, 0.0); n], vec![0u32; words_for(n)], vec![SpaceEntry::<ChainPose>::default(); n]);
    let mut post = Box::new(Posteriors::EMPTY);
    let (mut s1, mut p1, mut s2, mut p2) =
        (vec![space.start(); 512], vec![0u16; 512], vec![space.goal(); 512], vec![0u16; 512]);
    let mut rng = Rng::seed_from_u64(input.seed);
    let mut a = SpaceTree::new(&mut s1, &mut p1, space.start()).unwrap();
    let mut b = SpaceTree::new(&mut s2, &mut p2, space.goal()).unwrap();
    let start_ok = chain_ok(&space);
    let spent = match input.planner % 4 {
        0 => sp::rrt::plan(&mut space, &cfg, &mut a, &mut rng, |_| true).map(|s| s.oracle_calls),
        1 => {
            sp::connect::plan(&mut space, &cfg, &mut a, &mut b, &mut rng, |_| true).map(|s| s.0.oracle_calls)
        }
        2 => {
            let ws = SpaceWorkspace::new(&mut amps, &mut mask, &mut entries, &mut post).unwrap();
            sp::qrrt::plan(&mut space, &cfg, &mut a, ws, &mut rng, |_| true).map(|s| s.0.oracle_calls)
        }
        _ => {
            let ws = SpaceWorkspace::new(&mut amps, &mut mask, &mut entries, &mut post).unwrap();
            // The lattice's rounds, without direct connections, or with greedy ones.
            let rounds = match (input.planner / 4) % 3 {
                0 => QconnectRounds::default(),
                1 => QconnectRounds { direct: false, ..QconnectRounds::default() },
                _ => QconnectRounds { greedy: true, ..QconnectRounds::default() },
            };
            sp::qconnect::plan(&mut space, &cfg, rounds, &mut a, &mut b, ws, &mut rng, |_| true)
                .map(|s| s.0.oracle_calls)
        }
    };
    match spent {
        Ok(c) => assert!(c <= calls + 2, "{c} calls on a budget of {calls}"),
        // Only an invalid start or goal (d = 2's start crosses the horn) is refused.
        Err(e) => assert!(!start_ok, "{e:?}"),
    }
    check_tree(&space, &a, true);
    check_tree(&space, &b, false);
});

/// Whether the benchmark's start and goal are valid (the planners refuse them otherwise).
fn chain_ok(space: &ChainSpace) -> bool {
    space.chain().is_valid(&space.start().angles) && space.chain().is_valid(&space.goal().angles)
}

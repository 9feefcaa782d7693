//! RRT-Connect (Kuffner and LaValle, ICRA 2000): two trees, one rooted at each end, alternate
//! between extending toward a uniform sample and connecting greedily to the other tree's newest
//! node. Every edge added to a tree passed `ConfigSpace::motion_valid`.

use lfoc_core::rng::SplitMix64;

use super::{distance, lerp, ConfigSpace, PlanError, Search};

/// A path through the two trees, start to goal, before shortcutting.
pub(super) struct Found {
    pub(super) waypoints: Vec<Vec<f64>>,
    pub(super) samples: usize,
    pub(super) nodes: usize,
}

struct Tree {
    q: Vec<Vec<f64>>,
    parent: Vec<Option<usize>>,
}

enum Extend {
    Trapped,
    Advanced(usize),
    Reached(usize),
}

impl Tree {
    /// A tree of `root` and `branches`, each joined to the root by a valid edge.
    fn new(root: &[f64], branches: Vec<Vec<f64>>) -> Tree {
        let mut parent = vec![None];
        parent.extend(branches.iter().map(|_| Some(0)));
        let mut q = vec![root.to_vec()];
        q.extend(branches);
        Tree { q, parent }
    }

    /// The node nearest `q` (Euclidean); the oldest of equally near ones.
    fn nearest(&self, q: &[f64]) -> usize {
        let mut best = (0, f64::INFINITY);
        for (i, p) in self.q.iter().enumerate() {
            let d = squared(p, q);
            if d < best.1 {
                best = (i, d);
            }
        }
        best.0
    }

    /// One step of at most `step` from the nearest node toward `target`.
    fn extend<S: ConfigSpace + ?Sized>(&mut self, space: &S, target: &[f64], step: f64) -> Extend {
        let near = self.nearest(target);
        let d = distance(&self.q[near], target);
        let (q_new, reached) = if d <= step {
            (target.to_vec(), true)
        } else {
            (lerp(&self.q[near], target, step / d), false)
        };
        // The end first: one placement rejects most steps into an obstacle, where the motion
        // check would advance toward it in ever shorter steps before it gave up.
        if !space.valid(&q_new) || !space.motion_valid(&self.q[near], &q_new) {
            return Extend::Trapped;
        }
        self.q.push(q_new);
        self.parent.push(Some(near));
        let id = self.q.len() - 1;
        if reached {
            Extend::Reached(id)
        } else {
            Extend::Advanced(id)
        }
    }

    /// Extend toward `target` until it is reached or the tree is trapped.
    fn connect<S: ConfigSpace + ?Sized>(&mut self, space: &S, target: &[f64], step: f64) -> Extend {
        loop {
            match self.extend(space, target, step) {
                Extend::Advanced(_) => continue,
                other => return other,
            }
        }
    }

    /// The configurations from node `id` back to the root, `id` first.
    fn to_root(&self, id: usize) -> Vec<Vec<f64>> {
        let mut out = vec![self.q[id].clone()];
        let mut at = id;
        while let Some(p) = self.parent[at] {
            out.push(self.q[p].clone());
            at = p;
        }
        out
    }
}

fn squared(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// Grow the two trees until they meet, at most `search.samples` iterations. `branches` are
/// configurations joined to the start and to the goal by valid edges, the trees' first nodes
/// after their roots.
pub(super) fn connect<S: ConfigSpace + ?Sized>(
    space: &S,
    (start, goal): (&[f64], &[f64]),
    branches: [Vec<Vec<f64>>; 2],
    search: &Search,
    rng: &mut SplitMix64,
) -> Result<Found, PlanError> {
    let bounds = space.bounds();
    let step = search.step;
    // trees[0] grows from the start, trees[1] from the goal; `a` is the one that extends.
    let [from_start, from_goal] = branches;
    let mut trees = [Tree::new(start, from_start), Tree::new(goal, from_goal)];
    let mut sample = vec![0.0; bounds.len()];
    for i in 0..search.samples {
        for (x, &(lo, hi)) in sample.iter_mut().zip(bounds) {
            *x = rng.uniform(lo, hi);
        }
        let a = i % 2;
        let [t0, t1] = &mut trees;
        let (ta, tb) = if a == 0 { (t0, t1) } else { (t1, t0) };
        let new = match ta.extend(space, &sample, step) {
            Extend::Trapped => continue,
            Extend::Advanced(id) | Extend::Reached(id) => id,
        };
        let q_new = ta.q[new].clone();
        if let Extend::Reached(met) = tb.connect(space, &q_new, step) {
            let mut from_a = ta.to_root(new);
            from_a.reverse();
            // `from_a` ends at q_new, which `tb`'s path starts with: drop the duplicate.
            let from_b = tb.to_root(met);
            from_a.extend(from_b.into_iter().skip(1));
            if a == 1 {
                from_a.reverse();
            }
            return Ok(Found {
                waypoints: from_a,
                samples: i + 1,
                nodes: trees[0].q.len() + trees[1].q.len(),
            });
        }
    }
    let gap = trees[0]
        .q
        .iter()
        .map(|p| distance(p, &trees[1].q[trees[1].nearest(p)]))
        .fold(f64::INFINITY, f64::min);
    Err(PlanError::NoPath {
        samples: search.samples,
        start_nodes: trees[0].q.len(),
        goal_nodes: trees[1].q.len(),
        gap,
    })
}

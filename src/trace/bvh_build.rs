//! The BVH build: binned surface-area heuristic (Wald, "On fast Construction of SAH-based
//! Bounding Volume Hierarchies", 2007), the two halves of a large node built in parallel.
//!
//! SAH cost of splitting a node of area `A` into `(A_L, N_L)`, `(A_R, N_R)`:
//! `C = C_trav + (A_L c(N_L) + A_R c(N_R))/A` with `C_trav = 1` and `c(N)` the cost of
//! testing `N` primitives in one leaf ([`Leaves`]): `N` single tests, or `⌈N/g⌉` tests of
//! `g` at once (the ray tracer's triangles, one a SIMD lane) at `c_g` each. A node becomes
//! a leaf when no split beats `c(N)`, unless it holds more than [`MAX_LEAF`] primitives
//! (or `g`, if more).
//!
//! Speed and memory: the build partitions the primitives' own 32-byte records (box and
//! index) rather than an index array into boxes kept elsewhere, so every pass over a node
//! reads memory in order, and one pass bins all three axes. A node of at least
//! `PARALLEL_MIN` primitives builds its two children by `rayon::join`, each into its own
//! node array; the arrays are laid out into one at the end, each node written once. A node of more than `SAH_SAMPLE`
//! primitives chooses its plane from an even sample of them.
//!
//! Measured (`illum bench --scene`, 2 cores, 1,046,528-triangle UV sphere, median of 5;
//! the build before this one alternated with it): 850–970 ms → 405–600 ms, the world
//! 91 bytes a triangle (nodes 31, triangles 48, order 4, references 8); peak resident
//! memory of `illum render` on it 264 → 188 MB. Tracing `scenes/glass-sphere.toml` and
//! `scenes/cornell.toml` took the same time with either tree (1.61–1.81 s, 0.31–0.36 s).
//! Later, with the binary's large blocks on huge pages (`cli::huge_pages`) and the node
//! arrays laid out once instead of copied together at every parallel level: 383–391 →
//! 320–326 → 312–318 ms, the same nodes bit for bit. With leaves priced by lane groups
//! ([`Leaves`]: about 14 triangles a leaf instead of 2, a seventh of the nodes) and the
//! triangles as coordinate arrays gathered in parallel, 2026-12-25: 261–335 → 172–230 ms,
//! 91.3 → 52.5 bytes a triangle (nodes 4.5, triangles 36, order 4, references 8).

use super::bvh::{pad, Aabb, Node};
use glam::{Vec3A, Vec4};

/// SAH bins per axis.
const BINS: usize = 12;
/// Nodes of this many primitives or fewer are leaves. Splitting two triangles into two
/// leaves of one often lowers the SAH cost a little, but costs two nodes (64 bytes) each
/// time: with this floor the tree has fewer nodes than primitives, so the hierarchy keeps
/// under 100 bytes a triangle, and tracing was no slower (see the module doc).
const MIN_SPLIT: usize = 2;
/// Largest leaf the build keeps when SAH would rather not split.
pub const MAX_LEAF: usize = 8;
/// Below this depth SAH splits; deeper, median splits bound the depth of the tree.
const SAH_DEPTH: u32 = 48;
/// The most primitives binned to choose a node's split plane.
const SAH_SAMPLE: usize = 4096;
/// Nodes of at most this many primitives are binned with one set of bins ([`bin_one_set`]).
const SMALL_NODE: usize = 64;
/// Nodes with at least this many primitives build their two children in parallel.
const PARALLEL_MIN: usize = 16_384;

/// A primitive as the build moves it: its box, with its index in the caller's slice in
/// the `w` lane of `min` (bits), so that a box is two aligned loads.
#[derive(Clone, Copy, Debug)]
struct Prim {
    min: Vec4,
    max: Vec4,
}

impl Prim {
    fn new(b: Aabb, index: u32) -> Prim {
        Prim { min: b.min.extend(f32::from_bits(index)), max: b.max.extend(0.0) }
    }

    #[inline]
    fn aabb(&self) -> Aabb {
        Aabb { min: Vec3A::from_vec4(self.min), max: Vec3A::from_vec4(self.max) }
    }

    /// Twice the centroid (the factor ½ cancels in every comparison).
    #[inline]
    fn centre2(&self) -> Vec3A {
        Vec3A::from_vec4(self.min + self.max)
    }

    #[inline]
    fn index(&self) -> u32 {
        self.min.w.to_bits()
    }
}

/// A node's primitives' boxes: their union and the box of their (doubled) centroids.
#[derive(Clone, Copy, Debug)]
struct Extent {
    bounds: Aabb,
    centres: Aabb,
}

impl Extent {
    const EMPTY: Extent = Extent { bounds: Aabb::EMPTY, centres: Aabb::EMPTY };

    fn of(prims: &[Prim]) -> Extent {
        prims.iter().fold(Extent::EMPTY, |e, p| e.grow(p))
    }

    #[inline]
    fn grow(self, p: &Prim) -> Extent {
        let c = p.centre2();
        Extent {
            bounds: self.bounds.union(p.aabb()),
            centres: self.centres.union(Aabb { min: c, max: c }),
        }
    }
}

/// The nodes of a finished build and the permutation of the primitives into leaf order.
pub struct Built {
    /// Node 0 is the root.
    pub nodes: Vec<Node>,
    /// `order[slot]` is the caller's index of the primitive in leaf slot `slot`.
    pub order: Vec<u32>,
}

/// How a leaf's primitives are tested, for the SAH's cost of a leaf: `group` at a time
/// (one a SIMD lane), each group costing `group_cost` single tests.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leaves {
    /// Primitives tested together.
    pub group: usize,
    /// The cost of testing a group, in single tests.
    pub group_cost: f32,
}

impl Leaves {
    /// Primitives tested one by one.
    pub const SINGLE: Leaves = Leaves { group: 1, group_cost: 1.0 };

    /// The SAH cost of testing `n` primitives.
    #[inline]
    fn cost(self, n: u32) -> f32 {
        n.div_ceil(self.group as u32) as f32 * self.group_cost
    }

    /// The most primitives a leaf may keep.
    fn max(self) -> usize {
        MAX_LEAF.max(self.group)
    }
}

/// Builds the hierarchy over `bounds` (their indices are the primitive numbers).
pub fn build(bounds: impl ExactSizeIterator<Item = Aabb>, leaves: Leaves) -> Built {
    let mut prims: Vec<Prim> = bounds.enumerate().map(|(i, b)| Prim::new(b, i as u32)).collect();
    if prims.is_empty() {
        return Built { nodes: Vec::new(), order: Vec::new() };
    }
    let extent = Extent::of(&prims);
    let tree = subtree(&mut prims, extent, 0, leaves);
    let mut nodes = vec![Node::default(); tree.len()];
    tree.lay_out(&mut nodes, (0, 1), 0);
    Built { nodes, order: prims.iter().map(Prim::index).collect() }
}

/// A subtree as built: a small one's nodes (node 0 its root, leaves' `first` relative to
/// its primitives), or a large node whose halves were built in parallel, laid out once at
/// the end rather than copied together at every level.
enum Part {
    /// The nodes of a subtree built serially.
    Serial(Vec<Node>),
    /// A large node: its box, its left half's primitive count, and the halves.
    Split { bounds: Aabb, mid: u32, len: usize, halves: Box<(Part, Part)> },
}

impl Part {
    /// Its number of nodes.
    fn len(&self) -> usize {
        match self {
            Part::Serial(nodes) => nodes.len(),
            Part::Split { len, .. } => *len,
        }
    }

    /// Writes the subtree into `out`: its root at `root`, the rest from `rest` on, as
    /// `[root, left root, right root, left's rest, right's rest]`, each local index `i ≥ 1`
    /// at `rest + i − 1`; its leaves' slots moved by `slots`.
    fn lay_out(self, out: &mut [Node], (root, rest): (usize, usize), slots: u32) {
        match self {
            Part::Serial(nodes) => {
                let relink = |n: Node| match n.count {
                    0 => Node { first: n.first + rest as u32 - 1, ..n },
                    _ => Node { first: n.first + slots, ..n },
                };
                out[root] = relink(nodes[0]);
                for (o, &n) in out[rest..rest + nodes.len() - 1].iter_mut().zip(&nodes[1..]) {
                    *o = relink(n);
                }
            }
            Part::Split { bounds, mid, halves, .. } => {
                out[root] = interior(&bounds, rest as u32);
                let (left, right) = *halves;
                let right_rest = rest + 2 + left.len() - 1;
                left.lay_out(out, (rest, rest + 2), slots);
                right.lay_out(out, (rest + 1, right_rest), slots + mid);
            }
        }
    }
}

/// The subtree over `prims`, built in parallel while nodes are large.
fn subtree(prims: &mut [Prim], extent: Extent, depth: u32, leaves: Leaves) -> Part {
    if prims.len() < PARALLEL_MIN {
        let mut nodes = Vec::with_capacity(prims.len());
        nodes.push(Node::default());
        serial(prims, extent, (0, 0), &mut nodes, depth, leaves);
        return Part::Serial(nodes);
    }
    let (mid, l_ext, r_ext) =
        split(prims, &extent, depth, leaves).expect("a large node always splits");
    let (left, right) = prims.split_at_mut(mid);
    let (d, l) = (depth + 1, leaves);
    let halves = rayon::join(|| subtree(left, l_ext, d, l), || subtree(right, r_ext, d, l));
    let len = 1 + halves.0.len() + halves.1.len();
    Part::Split { bounds: extent.bounds, mid: mid as u32, len, halves: Box::new(halves) }
}

/// Builds node `node` over `prims` (which start at leaf slot `base`) into `nodes`.
fn serial(
    prims: &mut [Prim],
    extent: Extent,
    (base, node): (usize, usize),
    nodes: &mut Vec<Node>,
    depth: u32,
    leaves: Leaves,
) {
    let Some((mid, l_ext, r_ext)) = split(prims, &extent, depth, leaves) else {
        nodes[node] = leaf(&extent.bounds, base, prims.len());
        return;
    };
    let first = nodes.len();
    nodes[node] = interior(&extent.bounds, first as u32);
    nodes.extend([Node::default(); 2]);
    let (left, right) = prims.split_at_mut(mid);
    serial(left, l_ext, (base, first), nodes, depth + 1, leaves);
    serial(right, r_ext, (base + mid, first + 1), nodes, depth + 1, leaves);
}

fn leaf(bounds: &Aabb, first: usize, count: usize) -> Node {
    let b = pad(*bounds);
    Node { min: b.min.into(), first: first as u32, max: b.max.into(), count: count as u32 }
}

fn interior(bounds: &Aabb, first: u32) -> Node {
    let b = pad(*bounds);
    Node { min: b.min.into(), first, max: b.max.into(), count: 0 }
}

/// Where `prims` split (after partitioning them) and the two sides' extents, or `None`
/// for a leaf.
fn split(
    prims: &mut [Prim],
    extent: &Extent,
    depth: u32,
    leaves: Leaves,
) -> Option<(usize, Extent, Extent)> {
    let (count, max_leaf) = (prims.len(), leaves.max());
    if count <= MIN_SPLIT {
        return None;
    }
    if depth >= SAH_DEPTH {
        return Some(median(prims, &extent.bounds));
    }
    sah_split(prims, extent, leaves)
        .filter(|s| s.cost < leaves.cost(count as u32) || count > max_leaf)
        .map(|s| partition(prims, s))
        .filter(|&(m, _, _)| m > 0 && m < count)
        .or_else(|| (count > max_leaf).then(|| median(prims, &extent.bounds)))
}

/// A chosen split: axis, the first bin on the right, its cost and the binning.
#[derive(Clone, Copy)]
struct Split {
    axis: usize,
    bin: usize,
    cost: f32,
    lo: f32,
    scale: f32,
}

/// Boxes and counts of the bins of one axis.
#[derive(Clone, Copy)]
struct Bins {
    boxes: [Aabb; BINS],
    counts: [u32; BINS],
}

/// The cheapest binned SAH split of `prims`: all three axes binned in one pass.
fn sah_split(prims: &[Prim], extent: &Extent, leaves: Leaves) -> Option<Split> {
    let (c_lo, bounds) = (extent.centres.min, &extent.bounds);
    let extent = extent.centres.max - c_lo;
    // Axes without extent get scale 0: every primitive lands in bin 0 and no plane is tried.
    let scale = Vec3A::select(extent.cmpgt(Vec3A::ZERO), BINS as f32 / extent, Vec3A::ZERO);
    // A large node's plane is chosen from an even sample of its primitives: the SAH
    // costs of 12 planes are estimated as well from a few thousand boxes as from a
    // million, and the partition still reads every primitive (and their exact extents).
    let stride = prims.len().div_ceil(SAH_SAMPLE);
    let bins = match prims.len() <= SMALL_NODE {
        true => bin_one_set(prims, c_lo, scale),
        false => bin(prims.iter().step_by(stride), c_lo, scale),
    };
    let mut best: Option<Split> = None;
    for axis in 0..3 {
        if scale[axis] == 0.0 {
            continue;
        }
        let (bin, cost) = cheapest_plane(&bins[axis], bounds, leaves);
        if best.is_none_or(|s| cost < s.cost) {
            best = Some(Split { axis, bin, cost, lo: c_lo[axis], scale: scale[axis] });
        }
    }
    best
}

/// [`bin`] for a small node: one set of bins (the same bins: a box union and a count do
/// not depend on the order they are taken in), so that a node of a few primitives does
/// not pay for initialising and merging a second set.
fn bin_one_set(prims: &[Prim], c_lo: Vec3A, scale: Vec3A) -> [Bins; 3] {
    let mut set = [Bins { boxes: [Aabb::EMPTY; BINS], counts: [0; BINS] }; 3];
    let top = Vec3A::splat(BINS as f32 - 1.0);
    for p in prims {
        let b = ((p.centre2() - c_lo) * scale).min(top).to_array();
        for (axis, bins) in set.iter_mut().enumerate() {
            let i = b[axis] as usize;
            bins.boxes[i] = bins.boxes[i].union(p.aabb());
            bins.counts[i] += 1;
        }
    }
    set
}

/// Bins the primitives along all three axes in one pass. Two sets of bins take alternate
/// primitives: neighbours in a mesh mostly fall in the same bin, and one set would chain
/// each bin's update on the previous one's store.
fn bin<'p>(mut prims: impl Iterator<Item = &'p Prim>, c_lo: Vec3A, scale: Vec3A) -> [Bins; 3] {
    let mut sets = [[Bins { boxes: [Aabb::EMPTY; BINS], counts: [0; BINS] }; 3]; 2];
    let top = Vec3A::splat(BINS as f32 - 1.0);
    let add = |set: &mut [Bins; 3], p: &Prim| {
        let b = ((p.centre2() - c_lo) * scale).min(top).to_array();
        for (axis, bins) in set.iter_mut().enumerate() {
            let i = b[axis] as usize;
            bins.boxes[i] = bins.boxes[i].union(p.aabb());
            bins.counts[i] += 1;
        }
    };
    let [even, odd] = &mut sets;
    while let Some(p) = prims.next() {
        add(even, p);
        let Some(p) = prims.next() else { break };
        add(odd, p);
    }
    for (e, o) in even.iter_mut().zip(odd.iter()) {
        for i in 0..BINS {
            e.boxes[i] = e.boxes[i].union(o.boxes[i]);
            e.counts[i] += o.counts[i];
        }
    }
    *even
}

/// The plane between bins (first bin on the right) of least SAH cost, and that cost.
fn cheapest_plane(bins: &Bins, bounds: &Aabb, leaves: Leaves) -> (usize, f32) {
    // Suffix sweep: area·count of bins b.. ; then a prefix sweep evaluates each plane.
    let mut right = [0f32; BINS];
    let (mut acc, mut n) = (Aabb::EMPTY, 0);
    for b in (1..BINS).rev() {
        acc = acc.union(bins.boxes[b]);
        n += bins.counts[b];
        right[b] = acc.half_area() * leaves.cost(n);
    }
    let (mut acc, mut n) = (Aabb::EMPTY, 0);
    let mut best = (1, f32::INFINITY);
    for (b, right_b) in right.iter().enumerate().skip(1) {
        acc = acc.union(bins.boxes[b - 1]);
        n += bins.counts[b - 1];
        let cost = 1.0 + (acc.half_area() * leaves.cost(n) + right_b) / bounds.half_area();
        if cost < best.1 {
            best = (b, cost);
        }
    }
    best
}

#[inline]
fn bin_of(c: f32, lo: f32, scale: f32) -> usize {
    (((c - lo) * scale) as usize).min(BINS - 1)
}

/// Moves the primitives left of the split before the others; returns the boundary and
/// the two sides' extents.
fn partition(prims: &mut [Prim], s: Split) -> (usize, Extent, Extent) {
    let (mut i, mut j) = (0, prims.len());
    let (mut left, mut right) = (Extent::EMPTY, Extent::EMPTY);
    while i < j {
        let p = prims[i];
        if bin_of(p.centre2()[s.axis], s.lo, s.scale) < s.bin {
            left = left.grow(&p);
            i += 1;
        } else {
            right = right.grow(&p);
            j -= 1;
            prims.swap(i, j);
        }
    }
    (i, left, right)
}

/// Splits at the median centroid along the box's longest axis.
fn median(prims: &mut [Prim], bounds: &Aabb) -> (usize, Extent, Extent) {
    let e = bounds.max - bounds.min;
    let axis = if e.x >= e.y && e.x >= e.z {
        0
    } else if e.y >= e.z {
        1
    } else {
        2
    };
    let mid = prims.len() / 2;
    prims.select_nth_unstable_by(mid, |a, b| a.centre2()[axis].total_cmp(&b.centre2()[axis]));
    (mid, Extent::of(&prims[..mid]), Extent::of(&prims[mid..]))
}

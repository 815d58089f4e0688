//! A simple layered layout of a template, for editors that draw it.
//!
//! Locations are put in layers by their breadth-first distance from the
//! initial location along the edges (in edge order), top to bottom, each layer
//! centred; locations the search does not reach form a last layer. An edge
//! that goes down to a later layer is a straight line; a self-loop gets two
//! nails above its location; an edge that goes back up or sideways, and every
//! further edge between the same two locations, gets a nail pushed aside from
//! the straight line, alternately left and right, so that no two edges are
//! drawn on top of each other. Each edge has a point where its labels start.

use tbt_core::automata::{Edge, Template};

/// Horizontal distance between neighbours in a layer.
const DX: i64 = 220;
/// Vertical distance between layers.
const DY: i64 = 170;
/// Distance of a nail from the straight line, per parallel edge.
const BEND: f64 = 45.0;
/// Line height of stacked labels.
pub(crate) const LINE: i64 = 17;

/// A point in editor coordinates (y grows downwards).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Point {
    /// Horizontal.
    pub x: i64,
    /// Vertical.
    pub y: i64,
}

/// Where an edge is drawn.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct EdgeLayout {
    /// Where its first label goes (further labels follow one line lower each).
    pub label: Point,
    /// Its nails, from source to target.
    pub nails: Nails,
}

/// The nails of an edge: none, one (a bent edge) or two (a loop), kept
/// inline (a layout allocates nothing per edge).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Nails {
    points: [Point; 2],
    len: usize,
}

impl Nails {
    const NONE: Nails = Nails { points: [Point { x: 0, y: 0 }; 2], len: 0 };

    fn one(p: Point) -> Nails {
        Nails { points: [p, p], len: 1 }
    }

    fn two(p: Point, q: Point) -> Nails {
        Nails { points: [p, q], len: 2 }
    }
}

impl std::ops::Deref for Nails {
    type Target = [Point];

    fn deref(&self) -> &[Point] {
        &self.points[..self.len]
    }
}

/// Where a template's locations and edges are drawn. An edge's drawing is
/// made when it is asked for ([`Layout::edge`]), from what is kept per
/// edge: its rank among parallel edges and, if it is bent, its nail (a
/// whole drawing would be some 60 bytes per edge of the largest template).
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Layout {
    /// Per location.
    pub locations: Vec<Point>,
    /// Per location, its layer.
    depth: Vec<u32>,
    /// Per edge, the number of edges before it between the same two
    /// locations.
    parallel: Vec<u32>,
    /// Per edge, its nail if it is bent ([`bent_nail`]).
    bent: Vec<Point>,
}

impl Layout {
    /// Where edge `e` of the template, whose index is `i`, is drawn.
    pub(crate) fn edge(&self, i: usize, e: &Edge) -> EdgeLayout {
        let (s, g) = (e.source.index(), e.target.index());
        let (a, b) = (self.locations[s], self.locations[g]);
        edge_layout(a, b, s == g, self.depth[g] > self.depth[s], self.parallel[i] as usize, self.bent[i])
    }
}

/// The two ends of every edge, `(source, target)`, in edge order: read off
/// the template once, so that the passes of the layout walk eight bytes per
/// edge rather than whole edges (a large template's edges are megabytes).
fn ends(t: &Template) -> Vec<(u32, u32)> {
    t.edges.iter().map(|e| (e.source.0, e.target.0)).collect()
}

/// The breadth-first layer of every location of a template with `n`
/// locations, `initial` and edges with these `ends` (unreached ones in a
/// last layer).
fn layers(n: usize, initial: usize, ends: &[(u32, u32)]) -> Vec<u32> {
    // The targets of every location's edges, in edge order, as one array
    // (`targets[start[l]..start[l + 1]]`).
    let mut start = vec![0u32; n + 1];
    for &(s, _) in ends {
        start[s as usize + 1] += 1;
    }
    for l in 0..n {
        start[l + 1] += start[l];
    }
    let mut targets = vec![0u32; ends.len()];
    let mut next = start.clone();
    for &(s, g) in ends {
        let slot = &mut next[s as usize];
        targets[*slot as usize] = g;
        *slot += 1;
    }
    const UNREACHED: u32 = u32::MAX;
    let mut depth = vec![UNREACHED; n];
    // The queue of the search: the locations in the order it reaches them.
    let mut queue = Vec::with_capacity(n);
    if initial < n {
        depth[initial] = 0;
        queue.push(initial as u32);
    }
    let mut head = 0;
    while let Some(&l) = queue.get(head) {
        head += 1;
        let l = l as usize;
        for &m in &targets[start[l] as usize..start[l + 1] as usize] {
            if depth[m as usize] == UNREACHED {
                depth[m as usize] = depth[l] + 1;
                queue.push(m);
            }
        }
    }
    let last = depth.iter().copied().filter(|&d| d != UNREACHED).max().map_or(0, |d| d + 1);
    for d in &mut depth {
        if *d == UNREACHED {
            *d = last;
        }
    }
    depth
}

/// The layout of `t`. Deterministic: it depends only on the template.
pub(crate) fn layout(t: &Template) -> Layout {
    let ends = ends(t);
    let n = t.locations.len();
    let initial = t.initial.index();
    let depth = layers(n, initial, &ends);
    let mut width = vec![0i64; depth.iter().max().map_or(0, |&d| d as usize + 1)];
    for &d in &depth {
        width[d as usize] += 1;
    }
    // Within a layer, locations are placed left to right by
    // `(first_seen, index)`: `first_seen` is 0 for the initial location and
    // `i + 1` for the one that edge `i` is the first (in edge order) to
    // reach from the layer above; the locations the search does not reach
    // have none and come last, by index. So placing the initial location,
    // then the targets of the edges in edge order as each is first reached
    // from the layer above, then the rest by index, places every layer in
    // that order, in one pass over the edges. (Every reached location but
    // the initial one has such an edge: the one the search reached it by.)
    let mut locations = vec![Point { x: 0, y: 0 }; n];
    let mut placed = vec![false; n];
    let mut next_in_layer = vec![0i64; width.len()];
    // Places `l` unless it is placed already.
    let mut place = |l: usize| {
        if placed[l] {
            return;
        }
        let d = depth[l] as usize;
        let pos = &mut next_in_layer[d];
        locations[l] = Point { x: (2 * *pos - width[d] + 1) * DX / 2, y: d as i64 * DY };
        *pos += 1;
        placed[l] = true;
    };
    if initial < n {
        place(initial);
    }
    for &(s, g) in &ends {
        let (s, g) = (s as usize, g as usize);
        if depth[g] == depth[s] + 1 {
            place(g);
        }
    }
    for l in 0..n {
        place(l);
    }
    // The nails of bent edges are made here, in a pass of their own: each
    // is a chain of floating-point steps (a square root, two divisions)
    // that takes some hundred cycles from start to end, but the nails of
    // different edges do not wait for each other, so a loop of nothing
    // else makes them one after the other in a few cycles each. Made while
    // printing, each would be waited for.
    let parallel = parallel_ranks(n, &ends);
    let bent = ends
        .iter()
        .zip(&parallel)
        .map(|(&(s, g), &k)| {
            let (s, g, k) = (s as usize, g as usize, k as usize);
            let downwards = depth[g] > depth[s];
            if is_bent(s == g, downwards, k) {
                bent_nail(locations[s], locations[g], downwards, k)
            } else {
                Point { x: 0, y: 0 }
            }
        })
        .collect();
    Layout { locations, depth, parallel, bent }
}

/// For every edge (given by its `ends`, between `n` locations), the number
/// of edges before it (in edge order) between the same two locations,
/// either way round. Linear in the size of the template: the edges grouped
/// by their smaller end (a counting sort, which keeps edge order), and
/// within a group a count per other end.
fn parallel_ranks(n: usize, ends: &[(u32, u32)]) -> Vec<u32> {
    let sorted = |&(s, g): &(u32, u32)| (s.min(g) as usize, s.max(g) as usize);
    let mut start = vec![0u32; n + 1];
    for e in ends {
        start[sorted(e).0 + 1] += 1;
    }
    for l in 0..n {
        start[l + 1] += start[l];
    }
    // Per group, in edge order: the edge and its larger end.
    let mut grouped = vec![(0u32, 0u32); ends.len()];
    let mut next = start.clone();
    for (i, e) in ends.iter().enumerate() {
        let (low, high) = sorted(e);
        let slot = &mut next[low];
        grouped[*slot as usize] = (i as u32, high as u32);
        *slot += 1;
    }
    let mut rank = vec![0u32; ends.len()];
    let mut count = vec![0u32; n];
    for l in 0..n {
        let group = &grouped[start[l] as usize..start[l + 1] as usize];
        for &(i, high) in group {
            rank[i as usize] = count[high as usize];
            count[high as usize] += 1;
        }
        for &(_, high) in group {
            count[high as usize] = 0;
        }
    }
    rank
}

/// `s / 2` rounded half away from zero, as `f64::round` rounds it, in
/// integers.
fn half_rounded(s: i64) -> i64 {
    if s >= 0 { (s + 1) / 2 } else { (s - 1) / 2 }
}

/// `x.round() as i64` (half away from zero), without the call to the
/// library's `round` that `f64::round` is on processors without SSE 4.1: the
/// truncated value, moved one away from zero if the part cut off is at
/// least a half. The cut-off part is exact below 2^52 (the truncation has
/// at most the binary exponent of `x`), and from 2^52 on every `f64` is an
/// integer.
fn rounded(x: f64) -> i64 {
    let truncated = x as i64;
    if x.is_nan() || x.abs() >= 4_503_599_627_370_496.0 {
        // NaN, or 2^52 or more: an integer, or saturated.
        return truncated;
    }
    let rest = x - truncated as f64;
    if rest >= 0.5 {
        truncated + 1
    } else if rest <= -0.5 {
        truncated - 1
    } else {
        truncated
    }
}

/// The layout of the `k`-th edge between two locations at `a` and `b`;
/// `nail` is [`bent_nail`]`(a, b, downwards, k)` where [`is_bent`] says
/// the edge is bent (and is not read otherwise).
fn edge_layout(a: Point, b: Point, self_loop: bool, downwards: bool, k: usize, nail: Point) -> EdgeLayout {
    if self_loop {
        let lift = 55 + 30 * k as i64;
        let spread = 30 + 10 * k as i64;
        return EdgeLayout {
            label: Point { x: a.x + spread, y: a.y - lift - 3 * LINE },
            nails: Nails::two(Point { x: a.x - spread, y: a.y - lift }, Point { x: a.x + spread, y: a.y - lift }),
        };
    }
    if downwards && k == 0 {
        return EdgeLayout {
            label: Point { x: half_rounded(a.x + b.x) + 8, y: half_rounded(a.y + b.y) - LINE },
            nails: Nails::NONE,
        };
    }
    EdgeLayout { label: Point { x: nail.x + 8, y: nail.y - LINE }, nails: Nails::one(nail) }
}

/// Whether the `k`-th edge between two locations is drawn with one nail
/// pushed aside ([`bent_nail`]): unless it is a self-loop, or the first
/// edge going down.
fn is_bent(self_loop: bool, downwards: bool, k: usize) -> bool {
    !(self_loop || downwards && k == 0)
}

/// The nail of the `k`-th bent edge between two locations at `a` and `b`:
/// pushed aside from the middle of the straight line, perpendicular to it,
/// by 1, -1, 2, -2, … times [`BEND`].
fn bent_nail(a: Point, b: Point, downwards: bool, k: usize) -> Point {
    let mid = ((a.x + b.x) as f64 / 2.0, (a.y + b.y) as f64 / 2.0);
    let step = if downwards { k } else { k + 1 };
    let magnitude = step.div_ceil(2).max(1) as f64 * BEND;
    let sign = if step % 2 == 1 { 1.0 } else { -1.0 };
    let (dx, dy) = ((b.x - a.x) as f64, (b.y - a.y) as f64);
    let len = (dx * dx + dy * dy).sqrt().max(1.0);
    let (px, py) = (-dy / len * magnitude * sign, dx / len * magnitude * sign);
    Point { x: rounded(mid.0 + px), y: rounded(mid.1 + py) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tbt_core::automata::{Guard, Location, LocationId, LocationKind, LocationRole};

    fn depths(t: &Template) -> Vec<usize> {
        layers(t.locations.len(), t.initial.index(), &ends(t)).into_iter().map(|d| d as usize).collect()
    }

    fn template(n: usize, edges: &[(u32, u32)]) -> Template {
        Template {
            name: "T".into(),
            locations: (0..n)
                .map(|i| Location {
                    name: format!("l{i}"),
                    kind: LocationKind::Normal,
                    invariant: vec![],
                    node: None,
                    role: LocationRole::Other,
                })
                .collect(),
            initial: LocationId(0),
            edges: edges
                .iter()
                .map(|&(s, t)| Edge {
                    source: LocationId(s),
                    target: LocationId(t),
                    guard: Guard::always(),
                    sync: None,
                    updates: vec![],
                })
                .collect(),
            node: None,
        }
    }

    #[test]
    fn layers_follow_the_edges_and_points_are_distinct() {
        // 0 -> 1, 0 -> 2, 1 -> 3, 3 -> 0 (back), 1 -> 1 (loop), 4 unreached.
        let t = template(5, &[(0, 1), (0, 2), (1, 3), (3, 0), (1, 1)]);
        let l = layout(&t);
        assert_eq!(depths(&t), [0, 1, 1, 2, 3]);
        assert_eq!(l.locations[0], Point { x: 0, y: 0 });
        assert_eq!(l.locations[1], Point { x: -DX / 2, y: DY });
        assert_eq!(l.locations[2], Point { x: DX / 2, y: DY });
        assert_eq!(l.locations[4].y, 3 * DY);
        let mut pts: Vec<(i64, i64)> = l.locations.iter().map(|p| (p.x, p.y)).collect();
        pts.sort_unstable();
        pts.dedup();
        assert_eq!(pts.len(), t.locations.len());
        // Straight down, no nails; the back edge and the loop are bent.
        let edge = |i: usize| l.edge(i, &t.edges[i]);
        assert!(edge(0).nails.is_empty());
        assert_eq!(edge(3).nails.len(), 1);
        assert_eq!(edge(4).nails.len(), 2);
    }

    #[test]
    fn parallel_edges_are_bent_apart() {
        let t = template(2, &[(0, 1), (0, 1), (0, 1), (1, 0)]);
        let l = layout(&t);
        assert!(l.edge(0, &t.edges[0]).nails.is_empty());
        let nails: Vec<Point> = (1..4).map(|i| l.edge(i, &t.edges[i]).nails[0]).collect();
        assert_ne!(nails[0], nails[1]);
        assert_ne!(nails[1], nails[2]);
        assert_ne!(nails[0], nails[2]);
    }

    /// The layout's definition, written out: locations sorted by
    /// `(depth, first_seen, index)`, parallel edges counted in a map.
    fn by_definition(t: &Template) -> (Vec<usize>, Vec<usize>) {
        let depth = depths(t);
        let n = t.locations.len();
        let mut first_seen = vec![u32::MAX; n];
        first_seen[t.initial.index()] = 0;
        for (i, e) in t.edges.iter().enumerate() {
            let m = e.target.index();
            if first_seen[m] == u32::MAX && depth[m] == depth[e.source.index()] + 1 {
                first_seen[m] = i as u32 + 1;
            }
        }
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by_key(|&l| (depth[l], first_seen[l], l));
        let mut seen = std::collections::HashMap::new();
        let ranks = t
            .edges
            .iter()
            .map(|e| {
                let (s, g) = (e.source.index(), e.target.index());
                let c = seen.entry((s.min(g), s.max(g))).or_insert(0);
                *c += 1;
                *c - 1
            })
            .collect();
        (order, ranks)
    }

    #[test]
    fn halves_round_as_floats_do() {
        for s in -1001..=1001i64 {
            assert_eq!(half_rounded(s), (s as f64 / 2.0).round() as i64, "{s}");
        }
    }

    #[test]
    fn rounding_agrees_with_f64_round_at_the_halves() {
        for x in
            [0.5, -0.5, 1.5, -1.5, 2.5, 0.49999999999999994, -0.49999999999999994, 4503599627370495.5, 1e300, -1e300]
        {
            assert_eq!(rounded(x), x.round() as i64, "{x}");
        }
        assert_eq!(rounded(f64::NAN), 0);
    }

    proptest::proptest! {
        #[test]
        fn rounding_agrees_with_f64_round(x: f64, k in -100_000i64..100_000) {
            proptest::prop_assert_eq!(rounded(x), x.round() as i64);
            let half = k as f64 + 0.5;
            proptest::prop_assert_eq!(rounded(half), half.round() as i64);
        }

        #[test]
        fn layout_agrees_with_its_definition(
            n in 1usize..12,
            raw in proptest::collection::vec((0u32..12, 0u32..12), 0..40),
        ) {
            let edges: Vec<(u32, u32)> = raw.iter().map(|&(s, g)| (s % n as u32, g % n as u32)).collect();
            let t = template(n, &edges);
            let (order, ranks) = by_definition(&t);
            let l = layout(&t);
            // Within a layer, locations are placed left to right in order.
            let depth = depths(&t);
            for pair in order.windows(2) {
                if depth[pair[0]] == depth[pair[1]] {
                    proptest::prop_assert!(l.locations[pair[0]].x < l.locations[pair[1]].x);
                }
            }
            proptest::prop_assert_eq!(parallel_ranks(n, &ends(&t)), ranks.iter().map(|&k| k as u32).collect::<Vec<_>>());
        }
    }
}

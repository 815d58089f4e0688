//! The symbolic semantics of a network: discrete states, zones and the
//! transitions between them, as UPPAAL defines them.
//!
//! * A **state** is a location per process, a value per variable, and a zone
//!   over the clocks that are *active* in its locations.
//! * **Delay** is allowed unless some process is in an urgent or committed
//!   location; the zone is then delayed (`up`) and cut by every invariant.
//! * A **transition** is an internal edge of one process, a binary handshake
//!   (one `c!` edge and one `c?` edge of two processes), or a broadcast: one
//!   `c!` edge and, from *every* other process that has an enabled `c?` edge,
//!   one of them (a process with several enabled receivers gives several
//!   transitions). If some process is committed, only transitions in which a
//!   committed process takes part are allowed. All guards are read in the
//!   source state; then the updates of the sender and of the receivers, in
//!   process order, are applied in order; the target's invariant must hold.
//!   An integer update out of its declared range is an error
//!   ([`crate::Error::Range`]), never a silent wrap or an abort.
//! * Receivers of a broadcast may not carry clock guards (UPPAAL forbids it,
//!   and it would make "every enabled receiver takes part" non-convex); such a
//!   network is refused ([`crate::Error::Model`]).
//!
//! # Active clocks
//!
//! A clock that only one template reads and resets is *active* at a location
//! of that template if some path from the location reads it (in an invariant
//! or a guard) before resetting it. Inactive clocks are dropped from the zone
//! (their value cannot matter), so a sequence of a thousand leaves, each with
//! its own clock, has zones over a handful of clocks. This is the classic
//! reduction of Daws and Yovine ("Reducing the number of clock variables of
//! timed automata", 1996); it is exact. A clock used by several templates is
//! always active.
//!
//! # Extrapolation
//!
//! Zones are extrapolated with `Extra_LU` ([`Dbm::extrapolate_lu`]) with, per
//! clock, the largest constant of its lower-bound guards (`L`) and of its
//! upper-bound guards and invariants (`U`). Our networks are diagonal-free
//! (no constraint `x - y ≺ c`), for which this abstraction is sound and
//! complete for the reachability of locations and edges.

use std::collections::HashMap;

use tbt_core::automata::{
    AssignOp, ChannelKind, ClockConstraint, CmpOp, Constraint, IntTerm, LocationKind, Nta, SyncDir, Update, VarKind,
};

use crate::Error;
use crate::dbm::{self, Dbm, Raw};

/// An edge as the explorer reads it.
#[derive(Clone, Debug)]
pub(crate) struct Edge {
    /// The index of the edge in its template (for events and printing).
    pub index: usize,
    pub target: u32,
    /// Integer and Boolean conjuncts of the guard.
    pub discrete: Vec<Constraint>,
    /// Clock conjuncts of the guard.
    pub clocks: Vec<ClockConstraint>,
    pub sync: Option<(usize, SyncDir)>,
    pub updates: Vec<Update>,
}

#[derive(Clone, Debug)]
pub(crate) struct Location {
    pub kind: LocationKind,
    pub invariant: Vec<ClockConstraint>,
    /// Outgoing edges.
    pub edges: Vec<Edge>,
    /// Active clocks (global ids), sorted.
    pub active: Vec<u32>,
}

#[derive(Clone, Debug)]
pub(crate) struct Process {
    pub locations: Vec<Location>,
}

/// One part of a transition: `(process, edge index in the template)`.
pub(crate) type Part = (u32, u32);

/// A discrete state: locations then variable values.
pub(crate) type Discrete = Box<[i64]>;

/// The network compiled for exploration.
#[derive(Clone, Debug)]
pub(crate) struct Network {
    pub nta: Nta,
    pub processes: Vec<Process>,
    pub broadcast: Vec<bool>,
    pub lower: Vec<i64>,
    pub upper: Vec<i64>,
    pub var_ranges: Vec<(i64, i64)>,
}

/// A symbolic state.
#[derive(Clone, Debug)]
pub(crate) struct State {
    pub discrete: Discrete,
    /// Clock `i` of the zone is global clock `active[i - 1]`.
    pub active: Vec<u32>,
    pub zone: Dbm,
}

/// A successor with the transition that leads to it.
pub(crate) struct Successor {
    pub parts: Vec<Part>,
    pub state: State,
    /// The zone before extrapolation (for exact tests on it).
    pub exact: Dbm,
}

fn clock_bound(c: &ClockConstraint) -> Result<(), Error> {
    if c.bound < 0 || c.bound > dbm::MAX_CONSTANT {
        return Err(Error::Model(format!("clock constant {} out of range", c.bound)));
    }
    Ok(())
}

/// The DBM constraints of `x op n` on the zone index `x`.
pub(crate) fn raw_constraints(x: usize, op: CmpOp, n: i64) -> Vec<(usize, usize, Raw)> {
    match op {
        CmpOp::Lt => vec![(x, 0, dbm::lt(n))],
        CmpOp::Le => vec![(x, 0, dbm::le(n))],
        CmpOp::Gt => vec![(0, x, dbm::lt(-n))],
        CmpOp::Ge => vec![(0, x, dbm::le(-n))],
        CmpOp::Eq => vec![(x, 0, dbm::le(n)), (0, x, dbm::le(-n))],
        CmpOp::Ne => vec![],
    }
}

impl Network {
    /// Compiles `nta` (every process, the environment included, is run).
    pub fn new(nta: Nta) -> Result<Network, Error> {
        nta.validate()?;
        let nclocks = nta.clocks.len();
        let mut lower = vec![0i64; nclocks];
        let mut upper = vec![0i64; nclocks];
        // Which templates use each clock.
        let mut users: Vec<Vec<usize>> = vec![Vec::new(); nclocks];
        let use_clock = |c: u32, t: usize, users: &mut Vec<Vec<usize>>| {
            if !users[c as usize].contains(&t) {
                users[c as usize].push(t);
            }
        };
        for (t, tpl) in nta.templates.iter().enumerate() {
            for l in &tpl.locations {
                for c in &l.invariant {
                    clock_bound(c)?;
                    use_clock(c.clock.0, t, &mut users);
                    upper[c.clock.index()] = upper[c.clock.index()].max(c.bound);
                }
            }
            for e in &tpl.edges {
                for c in e.guard.constraints() {
                    if let Constraint::Clock(c) = c {
                        clock_bound(c)?;
                        use_clock(c.clock.0, t, &mut users);
                        let i = c.clock.index();
                        match c.op {
                            CmpOp::Lt | CmpOp::Le => upper[i] = upper[i].max(c.bound),
                            CmpOp::Gt | CmpOp::Ge => lower[i] = lower[i].max(c.bound),
                            CmpOp::Eq => {
                                upper[i] = upper[i].max(c.bound);
                                lower[i] = lower[i].max(c.bound);
                            }
                            CmpOp::Ne => return Err(Error::Model("`!=` on a clock".into())),
                        }
                    }
                }
                for u in &e.updates {
                    if let Update::ResetClock(c) = u {
                        use_clock(c.0, t, &mut users);
                    }
                }
            }
        }
        let broadcast: Vec<bool> = nta.channels.iter().map(|c| c.kind == ChannelKind::Broadcast).collect();
        let var_ranges = nta
            .vars
            .iter()
            .map(|v| match v.kind {
                VarKind::Int { min, max, .. } => (min, max),
                VarKind::Bool { .. } => (0, 1),
            })
            .collect();
        let mut processes = Vec::with_capacity(nta.templates.len());
        for (t, tpl) in nta.templates.iter().enumerate() {
            let mut locations: Vec<Location> = tpl
                .locations
                .iter()
                .map(|l| Location { kind: l.kind, invariant: l.invariant.clone(), edges: vec![], active: vec![] })
                .collect();
            for (index, e) in tpl.edges.iter().enumerate() {
                let (clocks, discrete): (Vec<Constraint>, Vec<Constraint>) =
                    e.guard.iter().partition(|c| matches!(c, Constraint::Clock(_)));
                let clocks: Vec<ClockConstraint> = clocks
                    .into_iter()
                    .map(|c| match c {
                        Constraint::Clock(c) => c,
                        _ => unreachable!("partitioned"),
                    })
                    .collect();
                let sync = e.sync.map(|s| (s.channel.index(), s.dir));
                if let Some((c, SyncDir::Receive)) = sync
                    && broadcast[c]
                    && !clocks.is_empty()
                {
                    return Err(Error::Model(format!(
                        "template `{}`: a receiver of the broadcast channel `{}` has a clock guard",
                        tpl.name, nta.channels[c].name
                    )));
                }
                locations[e.source.index()].edges.push(Edge {
                    index,
                    target: e.target.0,
                    discrete,
                    clocks,
                    sync,
                    updates: e.updates.clone(),
                });
            }
            // Active clocks: least fixpoint of "read here, or not reset on an
            // edge to a location where it is active", by a backward worklist
            // per clock over the edges that do not reset it.
            let local: Vec<usize> = (0..nclocks).filter(|&c| users[c] == [t]).collect();
            let mut active = vec![vec![false; local.len()]; locations.len()];
            // Incoming edges of every location: (source, edge index in source).
            let mut incoming: Vec<Vec<(usize, usize)>> = vec![Vec::new(); locations.len()];
            for (li, l) in locations.iter().enumerate() {
                for (ei, e) in l.edges.iter().enumerate() {
                    incoming[e.target as usize].push((li, ei));
                }
            }
            for (k, &c) in local.iter().enumerate() {
                let clock = tbt_core::automata::ClockId(c as u32);
                let mut work: Vec<usize> = Vec::new();
                for (li, l) in locations.iter().enumerate() {
                    let reads = l.invariant.iter().any(|x| x.clock == clock)
                        || l.edges.iter().any(|e| e.clocks.iter().any(|x| x.clock == clock));
                    if reads {
                        active[li][k] = true;
                        work.push(li);
                    }
                }
                while let Some(li) = work.pop() {
                    for &(src, ei) in &incoming[li] {
                        if !active[src][k] && !locations[src].edges[ei].updates.contains(&Update::ResetClock(clock)) {
                            active[src][k] = true;
                            work.push(src);
                        }
                    }
                }
            }
            for (li, l) in locations.iter_mut().enumerate() {
                l.active = local.iter().enumerate().filter(|&(k, _)| active[li][k]).map(|(_, &c)| c as u32).collect();
            }
            processes.push(Process { locations });
        }
        // Clocks shared by several templates are active everywhere: they are
        // listed in the first location of the first process.
        let shared: Vec<u32> = (0..nclocks).filter(|&c| users[c].len() > 1).map(|c| c as u32).collect();
        if !shared.is_empty()
            && let Some(p) = processes.first_mut()
        {
            for l in &mut p.locations {
                l.active.extend(&shared);
                l.active.sort_unstable();
            }
        }
        Ok(Network { nta, processes, broadcast, lower, upper, var_ranges })
    }

    /// Uses the largest constant of each clock as both its lower and upper
    /// bound (`Extra_M` instead of `Extra_LU`).
    pub fn use_max_bounds(&mut self) {
        for (l, u) in self.lower.iter_mut().zip(&mut self.upper) {
            let m = (*l).max(*u);
            (*l, *u) = (m, m);
        }
    }

    /// The number of processes.
    pub fn len(&self) -> usize {
        self.processes.len()
    }

    fn location(&self, d: &[i64], p: usize) -> &Location {
        &self.processes[p].locations[d[p] as usize]
    }

    /// The active clocks of a discrete state, sorted.
    pub fn active(&self, d: &[i64]) -> Vec<u32> {
        let mut v: Vec<u32> = (0..self.len()).flat_map(|p| self.location(d, p).active.iter().copied()).collect();
        v.sort_unstable();
        v.dedup();
        v
    }

    /// `true` if time may pass in the discrete state.
    pub fn can_delay(&self, d: &[i64]) -> bool {
        (0..self.len()).all(|p| self.location(d, p).kind == LocationKind::Normal)
    }

    pub(crate) fn index_of(active: &[u32], clock: u32) -> Result<usize, Error> {
        active
            .binary_search(&clock)
            .map(|i| i + 1)
            .map_err(|_| Error::Model(format!("clock {clock} is read where the analysis says it is inactive")))
    }

    /// Cuts the zone by clock constraints; `false` if empty.
    pub(crate) fn constrain(zone: &mut Dbm, active: &[u32], cs: &[ClockConstraint]) -> Result<bool, Error> {
        for c in cs {
            let x = Self::index_of(active, c.clock.0)?;
            for (i, j, b) in raw_constraints(x, c.op, c.bound) {
                if !zone.constrain(i, j, b) {
                    return Ok(false);
                }
            }
        }
        Ok(true)
    }

    /// Cuts by the invariants of every location of `d`; `false` if empty.
    pub fn invariants(&self, d: &[i64], active: &[u32], zone: &mut Dbm) -> Result<bool, Error> {
        for p in 0..self.len() {
            if !Self::constrain(zone, active, &self.location(d, p).invariant)? {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// The initial state: every process in its initial location, every
    /// variable at its initial value, every clock 0, then delayed and
    /// extrapolated.
    pub fn initial(&self) -> Result<State, Error> {
        let mut state = self.initial_exact()?;
        self.extrapolate(&mut state);
        Ok(state)
    }

    /// [`Network::initial`] without the extrapolation.
    pub fn initial_exact(&self) -> Result<State, Error> {
        let d = self.initial_discrete();
        let active = self.active(&d);
        let mut zone = Dbm::zero(active.len() + 1);
        if !self.invariants(&d, &active, &mut zone)? {
            return Err(Error::Model("the initial state violates an invariant".into()));
        }
        if self.can_delay(&d) {
            zone.up();
            self.invariants(&d, &active, &mut zone)?;
        }
        Ok(State { discrete: d, active, zone })
    }

    /// Extrapolates the zone of `state` with its clocks' LU bounds.
    pub fn extrapolate(&self, state: &mut State) {
        let mut lo = Vec::with_capacity(state.active.len() + 1);
        let mut up = Vec::with_capacity(state.active.len() + 1);
        lo.push(0);
        up.push(0);
        for &c in &state.active {
            lo.push(self.lower[c as usize]);
            up.push(self.upper[c as usize]);
        }
        state.zone.extrapolate_lu(&lo, &up);
    }

    /// `true` if some process is in a committed location of `d`.
    pub fn any_committed(&self, d: &[i64]) -> bool {
        (0..self.len()).any(|p| self.location(d, p).kind == LocationKind::Committed)
    }

    /// The discrete state in which every process is in its initial location
    /// and every variable has its initial value.
    pub fn initial_discrete(&self) -> Discrete {
        let mut d: Vec<i64> = self.nta.templates.iter().map(|t| i64::from(t.initial.0)).collect();
        d.extend(self.nta.vars.iter().map(|v| match v.kind {
            VarKind::Int { init, .. } => init,
            VarKind::Bool { init } => i64::from(init),
        }));
        d.into()
    }

    /// The edges of process `p` in `d` that receive on `channel` and whose
    /// discrete guard holds (receivers of a broadcast have no clock guard).
    pub fn receivers(&self, d: &[i64], p: usize, channel: usize) -> impl Iterator<Item = Part> + '_ {
        let discrete = d.to_vec();
        self.location(d, p)
            .edges
            .iter()
            .filter(move |e| e.sync == Some((channel, SyncDir::Receive)) && self.discrete_holds(&discrete, &e.discrete))
            .map(move |e| (p as u32, e.index as u32))
    }

    fn discrete_holds(&self, d: &[i64], cs: &[Constraint]) -> bool {
        let base = self.len();
        cs.iter().all(|c| match *c {
            Constraint::Int { var, op, rhs } => {
                let r = match rhs {
                    IntTerm::Const(z) => z,
                    IntTerm::Var(v) => d[base + v.index()],
                };
                op.holds(d[base + var.index()].cmp(&r))
            }
            Constraint::Bool { var, value } => (d[base + var.index()] != 0) == value,
            Constraint::Clock(_) => true,
        })
    }

    /// Every transition enabled in the discrete state `d` (clock guards not yet
    /// checked), as lists of parts in the order their updates apply.
    pub fn transitions(&self, d: &[i64]) -> Vec<Vec<Part>> {
        let n = self.len();
        let committed: Vec<bool> = (0..n).map(|p| self.location(d, p).kind == LocationKind::Committed).collect();
        let any_committed = committed.iter().any(|&c| c);
        let mut out = Vec::new();
        let receivers = |q: usize, c: usize| {
            self.location(d, q)
                .edges
                .iter()
                .filter(move |e| e.sync == Some((c, SyncDir::Receive)) && self.discrete_holds(d, &e.discrete))
        };
        for p in 0..n {
            for e in &self.location(d, p).edges {
                if !self.discrete_holds(d, &e.discrete) {
                    continue;
                }
                let me = (p as u32, e.index as u32);
                match e.sync {
                    None => {
                        if !any_committed || committed[p] {
                            out.push(vec![me]);
                        }
                    }
                    Some((_, SyncDir::Receive)) => {}
                    Some((c, SyncDir::Send)) if !self.broadcast[c] => {
                        for q in (0..n).filter(|&q| q != p) {
                            for r in receivers(q, c) {
                                if !any_committed || committed[p] || committed[q] {
                                    out.push(vec![me, (q as u32, r.index as u32)]);
                                }
                            }
                        }
                    }
                    Some((c, SyncDir::Send)) => {
                        let mut combos: Vec<(Vec<Part>, bool)> = vec![(vec![me], committed[p])];
                        for q in (0..n).filter(|&q| q != p) {
                            let rs: Vec<u32> = receivers(q, c).map(|r| r.index as u32).collect();
                            if rs.is_empty() {
                                continue;
                            }
                            combos = combos
                                .into_iter()
                                .flat_map(|(parts, com)| {
                                    let cq = committed[q];
                                    rs.iter().map(move |&r| {
                                        let mut parts = parts.clone();
                                        parts.push((q as u32, r));
                                        (parts, com || cq)
                                    })
                                })
                                .collect();
                        }
                        out.extend(combos.into_iter().filter(|(_, com)| !any_committed || *com).map(|(p, _)| p));
                    }
                }
            }
        }
        out
    }

    /// The edge of a part.
    pub fn edge(&self, d: &[i64], (p, e): Part) -> &Edge {
        let loc = &self.processes[p as usize].locations[d[p as usize] as usize];
        loc.edges.iter().find(|x| x.index == e as usize).expect("a part names an edge of its source location")
    }

    /// The discrete effect of a transition: the target discrete state and the
    /// clocks it resets. An integer update out of range is an error.
    pub fn apply(&self, source: &[i64], parts: &[Part]) -> Result<(Discrete, Vec<u32>), Error> {
        let mut d = source.to_vec();
        let base = self.len();
        let mut reset: Vec<u32> = Vec::new();
        for &part in parts {
            let e = self.edge(source, part);
            for u in &e.updates {
                match *u {
                    Update::ResetClock(c) => reset.push(c.0),
                    Update::Bool { var, value } => d[base + var.index()] = i64::from(value),
                    Update::Int { var, op, value } => {
                        let cur = d[base + var.index()];
                        let new = match op {
                            AssignOp::Set => Some(value),
                            AssignOp::Add => cur.checked_add(value),
                            AssignOp::Sub => cur.checked_sub(value),
                        };
                        let (min, max) = self.var_ranges[var.index()];
                        match new {
                            Some(v) if (min..=max).contains(&v) => d[base + var.index()] = v,
                            _ => {
                                let tpl = &self.nta.templates[part.0 as usize];
                                return Err(Error::Range {
                                    var: self.nta.vars[var.index()].name.clone(),
                                    min,
                                    max,
                                    template: tpl.name.clone(),
                                });
                            }
                        }
                    }
                }
            }
            d[part.0 as usize] = i64::from(e.target);
        }
        Ok((d.into(), reset))
    }

    /// The zone index of every clock active after a transition from `active`
    /// that resets `reset`: the index in the source zone, or 0 (the reference
    /// clock) for a clock that is reset.
    pub fn carry(active: &[u32], reset: &[u32], target: &[u32]) -> Result<Vec<usize>, Error> {
        target
            .iter()
            .map(|c| {
                if reset.contains(c) {
                    Ok(0)
                } else {
                    active
                        .binary_search(c)
                        .map(|i| i + 1)
                        .map_err(|_| Error::Model(format!("clock {c} becomes active without a reset")))
                }
            })
            .collect()
    }

    /// The successor of `state` by the transition `parts`, delayed and
    /// extrapolated; `None` if a clock guard or the target's invariant cannot
    /// hold. The zone before extrapolation is returned too.
    pub fn successor(&self, state: &State, parts: &[Part]) -> Result<Option<Successor>, Error> {
        let mut zone = state.zone.clone();
        for &part in parts {
            if !Self::constrain(&mut zone, &state.active, &self.edge(&state.discrete, part).clocks)? {
                return Ok(None);
            }
        }
        let (d, reset) = self.apply(&state.discrete, parts)?;
        let active = self.active(&d);
        let map = Self::carry(&state.active, &reset, &active)?;
        let mut zone = zone.project(&map);
        if !self.invariants(&d, &active, &mut zone)? {
            return Ok(None);
        }
        if self.can_delay(&d) {
            zone.up();
            self.invariants(&d, &active, &mut zone)?;
        }
        let exact = zone.clone();
        let mut next = State { discrete: d, active, zone };
        self.extrapolate(&mut next);
        Ok(Some(Successor { parts: parts.to_vec(), state: next, exact }))
    }

    /// `true` if some valuation of `zone` (an exact, delayed zone of the
    /// discrete state `d`) can take no transition, now or after any delay.
    pub fn has_deadlock(&self, d: &[i64], active: &[u32], zone: &Dbm) -> Result<bool, Error> {
        let delay = self.can_delay(d);
        let state = State { discrete: d.into(), active: active.to_vec(), zone: zone.clone() };
        let mut rest = vec![zone.clone()];
        for parts in self.transitions(d) {
            // Where the transition is enabled: the guards, and the target's
            // invariant on the clocks it does not reset.
            let mut g = zone.clone();
            let mut ok = true;
            for &part in &parts {
                ok = ok && Self::constrain(&mut g, active, &self.edge(d, part).clocks)?;
            }
            if !ok {
                continue;
            }
            if self.successor(&state, &parts)?.is_none() {
                // The target's invariant fails right after the reset for every
                // valuation of the guard: only a finer test could tell which;
                // count the transition as disabled (conservative: may report a
                // deadlock that is a time-lock of the invariant).
                continue;
            }
            if delay {
                g.down();
            }
            rest = rest.iter().flat_map(|r| r.subtract(&g)).collect();
            if rest.is_empty() {
                return Ok(false);
            }
        }
        Ok(!rest.is_empty())
    }
}

/// A multiplicative hash (as rustc's `FxHasher`) for discrete states, which
/// are short vectors of small integers: much cheaper than SipHash, and the
/// keys are not chosen by an adversary.
#[derive(Default, Clone, Copy)]
pub(crate) struct FastHasher(u64);

impl std::hash::Hasher for FastHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(word));
        }
    }

    fn write_u64(&mut self, n: u64) {
        self.0 = (self.0.rotate_left(5) ^ n).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }

    fn write_i64(&mut self, n: i64) {
        self.write_u64(n as u64);
    }

    fn write_usize(&mut self, n: usize) {
        self.write_u64(n as u64);
    }
}

/// The stored states of every discrete state (the passed list).
#[derive(Default)]
pub(crate) struct Passed {
    map: HashMap<Discrete, Vec<usize>, std::hash::BuildHasherDefault<FastHasher>>,
}

impl Passed {
    /// The stored states of a discrete state (created empty).
    pub fn entry(&mut self, discrete: &Discrete) -> &mut Vec<usize> {
        if !self.map.contains_key(discrete) {
            self.map.insert(discrete.clone(), Vec::new());
        }
        self.map.get_mut(discrete).expect("just inserted")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Options;
    use crate::explore::{Control, explore};
    use tbt_core::automata::{
        self, ClockId, Edge as ModelEdge, Guard, Location as ModelLocation, LocationId, LocationRole, TemplateId,
    };
    use tbt_core::{Formula, Node, Tree};

    fn retry_network() -> Nta {
        let leaf = Node::action(Formula::eventually(0.0, 1.0, Formula::prop("p")).unwrap());
        let tree = Tree::new(Node::retry(3, leaf)).unwrap();
        let mut nta = automata::build(&tree, 1.0).unwrap();
        automata::add_free_environment(&mut nta);
        nta
    }

    #[test]
    fn an_update_out_of_range_is_an_error() {
        let mut nta = retry_network();
        let mut shrunk = false;
        for v in &mut nta.vars {
            if let VarKind::Int { min, max, init } = &mut v.kind {
                *max = *min.max(init);
                shrunk = true;
            }
        }
        assert!(shrunk, "the retry counter is an integer");
        let net = Network::new(nta).unwrap();
        let err = explore(&net, &Options::default(), |_| Ok(Control::Continue), |_, _, _| Ok(Control::Continue));
        assert!(matches!(err, Err(Error::Range { .. })), "{:?}", err.err());
        let ok = Network::new(retry_network()).unwrap();
        assert!(explore(&ok, &Options::default(), |_| Ok(Control::Continue), |_, _, _| Ok(Control::Continue)).is_ok());
    }

    /// A template `l0 --(x >= 1)--> l1`, `l0` with invariant `x <= inv`, `l1`
    /// a dead end.
    fn two_locations(inv: i64, dead_end: bool) -> Nta {
        let mut nta = retry_network();
        let loc = |name: &str, invariant| ModelLocation {
            name: name.into(),
            kind: LocationKind::Normal,
            invariant,
            node: None,
            role: LocationRole::Other,
        };
        let x = ClockId(0);
        let bound = ClockConstraint { clock: x, op: CmpOp::Le, bound: inv };
        let mut edges = vec![ModelEdge {
            source: LocationId(0),
            target: LocationId(1),
            guard: Guard::new([Constraint::Clock(ClockConstraint { clock: x, op: CmpOp::Ge, bound: 1 })]),
            sync: None,
            updates: vec![],
        }];
        if !dead_end {
            edges.push(ModelEdge {
                source: LocationId(1),
                target: LocationId(1),
                guard: Guard::always(),
                sync: None,
                updates: vec![],
            });
        }
        let t = tbt_core::automata::Template {
            name: "T".into(),
            locations: vec![loc("l0", vec![bound]), loc("l1", vec![])],
            initial: LocationId(0),
            edges,
            node: None,
        };
        nta.templates = vec![t];
        nta.system.truncate(1);
        nta.system[0].template = TemplateId(0);
        nta.interface.environment = None;
        nta.interface.root = TemplateId(0);
        nta.interface.success = LocationId(1);
        nta.interface.failure = LocationId(1);
        nta
    }

    fn deadlocks(nta: Nta) -> bool {
        let net = Network::new(nta).unwrap();
        let mut found = false;
        let init = net.initial().unwrap();
        found |= net.has_deadlock(&init.discrete, &init.active, &init.zone).unwrap();
        explore(
            &net,
            &Options::default(),
            |_| Ok(Control::Continue),
            |_, _, s| {
                found |= net.has_deadlock(&s.state.discrete, &s.state.active, &s.exact).unwrap();
                Ok(Control::Continue)
            },
        )
        .unwrap();
        found
    }

    #[test]
    fn deadlocks_are_found_exactly() {
        // x <= 2 in l0 and x >= 1 to leave: never stuck if l1 can move on.
        assert!(!deadlocks(two_locations(2, false)));
        // l1 is a dead end: stuck there.
        assert!(deadlocks(two_locations(2, true)));
        // x <= 0 in l0: the guard x >= 1 never holds, a time-lock.
        assert!(deadlocks(two_locations(0, false)));
    }
}

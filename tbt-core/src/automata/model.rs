//! The data model: networks of timed automata with bounded integer and Boolean
//! variables and binary and broadcast channels (Def. 3.6, 3.8 of the paper, in
//! the form UPPAAL and TChecker read).
//!
//! Everything is plain, ordered data: declarations, templates, locations and
//! edges live in `Vec`s and are referred to by index newtypes ([`ClockId`],
//! [`VarId`], [`ChannelId`], [`TemplateId`], [`LocationId`]). Guards,
//! invariants and updates are small typed expressions, not strings, so that a
//! printer can render them in the syntax of any model checker.
//!
//! Time constants are integers: ticks of the network's time unit
//! ([`Nta::time_unit`]); a clock constraint `x <= n` means "the clock is at most
//! `n · time_unit` in the spec's time unit".
//!
//! The enums of the expressions (guards, updates, variable, channel and
//! location kinds) are closed on purpose: a printer must say something for
//! every one, so a new kind is a compile error in every printer rather than a
//! silent wildcard. What only describes the network ([`LocationRole`]) and
//! the errors ([`ValidationError`]) may grow.
//!
//! All declarations (clocks, variables, channels) are global and their names
//! are unique identifiers (letters, digits and `_`) in the network; every template is instantiated exactly once, by
//! the process of the same index in [`Nta::system`].

use std::fmt;

use rustc_hash::FxHashSet;
use smallvec::SmallVec;

use crate::tree::NodeId;

macro_rules! index_type {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub struct $name(pub u32);

        impl $name {
            /// The index as a `usize`.
            #[inline]
            pub fn index(self) -> usize {
                self.0 as usize
            }
        }
    };
}

index_type!(
    /// A clock: an index into [`Nta::clocks`].
    ClockId
);
index_type!(
    /// A bounded integer or Boolean variable: an index into [`Nta::vars`].
    VarId
);
index_type!(
    /// A channel: an index into [`Nta::channels`].
    ChannelId
);
index_type!(
    /// A template: an index into [`Nta::templates`] (and into [`Nta::system`]).
    TemplateId
);
index_type!(
    /// A location of one template: an index into [`Template::locations`].
    LocationId
);

/// A clock declaration.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Clock {
    /// The clock's name (an identifier, unique in the network).
    pub name: String,
}

/// The type and initial value of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarKind {
    /// A bounded integer `int[min, max]`.
    Int {
        /// The smallest value.
        min: i64,
        /// The largest value.
        max: i64,
        /// The initial value (`min <= init <= max`).
        init: i64,
    },
    /// A Boolean.
    Bool {
        /// The initial value.
        init: bool,
    },
}

/// A variable declaration.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Var {
    /// The variable's name (an identifier, unique in the network).
    pub name: String,
    /// Its type and initial value.
    pub kind: VarKind,
}

/// How a channel synchronises.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ChannelKind {
    /// One sender `c!` with exactly one receiver `c?` (a handshake).
    Binary,
    /// One sender `c!` with every process that can receive `c?` (possibly none).
    Broadcast,
}

/// A channel declaration.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Channel {
    /// The channel's name (an identifier, unique in the network).
    pub name: String,
    /// Binary or broadcast.
    pub kind: ChannelKind,
}

/// A comparison operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CmpOp {
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `==`
    Eq,
    /// `!=` (integers only; never used in a clock constraint)
    Ne,
    /// `>=`
    Ge,
    /// `>`
    Gt,
}

impl CmpOp {
    /// The operator as written in UPPAAL and TChecker (`<`, `<=`, `==`, `!=`, `>=`, `>`).
    pub fn symbol(self) -> &'static str {
        match self {
            CmpOp::Lt => "<",
            CmpOp::Le => "<=",
            CmpOp::Eq => "==",
            CmpOp::Ne => "!=",
            CmpOp::Ge => ">=",
            CmpOp::Gt => ">",
        }
    }

    /// Applies the operator to an ordering of `lhs` against `rhs`.
    pub fn holds(self, ord: std::cmp::Ordering) -> bool {
        use std::cmp::Ordering::*;
        match self {
            CmpOp::Lt => ord == Less,
            CmpOp::Le => ord != Greater,
            CmpOp::Eq => ord == Equal,
            CmpOp::Ne => ord != Equal,
            CmpOp::Ge => ord != Less,
            CmpOp::Gt => ord == Greater,
        }
    }
}

/// A clock constraint `clock op bound`, the bound in ticks of [`Nta::time_unit`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ClockConstraint {
    /// The clock.
    pub clock: ClockId,
    /// The comparison (never [`CmpOp::Ne`]).
    pub op: CmpOp,
    /// The bound, a non-negative number of ticks.
    pub bound: i64,
}

/// The right-hand side of an integer comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum IntTerm {
    /// A constant.
    Const(i64),
    /// Another integer variable.
    Var(VarId),
}

/// One conjunct of a guard.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Constraint {
    /// A clock constraint `x op n`.
    Clock(ClockConstraint),
    /// An integer comparison `v op t` (Def. 3.8's `n1 ~ n2` and `n1 ~ z`).
    Int {
        /// The integer variable on the left.
        var: VarId,
        /// The comparison.
        op: CmpOp,
        /// The right-hand side.
        rhs: IntTerm,
    },
    /// A Boolean literal: `var` if `value`, else `!var`.
    Bool {
        /// The Boolean variable.
        var: VarId,
        /// The value the variable must have.
        value: bool,
    },
}

/// A conjunction of [`Constraint`]s; the empty guard is `true`.
///
/// A guard dereferences to the slice of its constraints. Up to three of
/// them (every guard of a leaf's waiting step: the closing flag, a clock
/// region, a proposition) are kept inline, without an allocation of their
/// own: a network has a guard on nearly every edge, and a large network
/// has some 10^5 edges.
///
/// ```
/// use tbt_core::automata::{Constraint, Guard, VarId};
/// let p = Constraint::Bool { var: VarId(0), value: true };
/// let guard = Guard::new([p]).with(Constraint::Bool { var: VarId(1), value: false });
/// assert_eq!(guard.len(), 2);
/// assert_eq!(guard[0], p);
/// assert!(Guard::always().is_true());
/// ```
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Guard(SmallVec<[Constraint; 3]>);

impl Guard {
    /// The guard `true`.
    pub fn always() -> Guard {
        Guard(SmallVec::new())
    }

    /// The conjunction of `constraints`, in order.
    pub fn new(constraints: impl IntoIterator<Item = Constraint>) -> Guard {
        Guard(constraints.into_iter().collect())
    }

    /// The constraints, in order.
    pub fn constraints(&self) -> &[Constraint] {
        &self.0
    }

    /// `true` for the guard `true`.
    pub fn is_true(&self) -> bool {
        self.0.is_empty()
    }

    /// Adds `c` to the conjunction.
    pub fn push(&mut self, c: Constraint) {
        self.0.push(c);
    }

    /// `self && c`.
    #[must_use]
    pub fn with(mut self, c: Constraint) -> Guard {
        self.0.push(c);
        self
    }

    /// `self && other`.
    #[must_use]
    pub fn and(mut self, other: &Guard) -> Guard {
        self.0.extend_from_slice(&other.0);
        self
    }
}

impl std::ops::Deref for Guard {
    type Target = [Constraint];

    fn deref(&self) -> &[Constraint] {
        &self.0
    }
}

impl From<Vec<Constraint>> for Guard {
    fn from(constraints: Vec<Constraint>) -> Guard {
        Guard(SmallVec::from_vec(constraints))
    }
}

impl From<&[Constraint]> for Guard {
    fn from(constraints: &[Constraint]) -> Guard {
        Guard(SmallVec::from_slice(constraints))
    }
}

impl FromIterator<Constraint> for Guard {
    fn from_iter<I: IntoIterator<Item = Constraint>>(constraints: I) -> Guard {
        Guard::new(constraints)
    }
}

/// An assignment operator on integers (Def. 3.8: `=`, `+=`, `-=`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AssignOp {
    /// `v = z`
    Set,
    /// `v += z`
    Add,
    /// `v -= z`
    Sub,
}

/// One update of an edge; an edge's updates are applied in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Update {
    /// `x = 0`.
    ResetClock(ClockId),
    /// `v = z`, `v += z` or `v -= z` on an integer variable.
    Int {
        /// The integer variable.
        var: VarId,
        /// The operator.
        op: AssignOp,
        /// The constant `z`.
        value: i64,
    },
    /// `b = value` on a Boolean variable.
    Bool {
        /// The Boolean variable.
        var: VarId,
        /// The value assigned.
        value: bool,
    },
}

/// The direction of a synchronisation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SyncDir {
    /// `c!`
    Send,
    /// `c?`
    Receive,
}

/// A synchronisation label `c!` or `c?`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Sync {
    /// The channel.
    pub channel: ChannelId,
    /// Send or receive.
    pub dir: SyncDir,
}

impl Sync {
    /// `c!`.
    pub fn send(channel: ChannelId) -> Sync {
        Sync { channel, dir: SyncDir::Send }
    }

    /// `c?`.
    pub fn receive(channel: ChannelId) -> Sync {
        Sync { channel, dir: SyncDir::Receive }
    }
}

/// Whether time may pass in a location.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LocationKind {
    /// Time may pass (subject to the invariant).
    Normal,
    /// Time may not pass; other processes may move first.
    Urgent,
    /// Time may not pass, and the next transition of the network must leave a
    /// committed location.
    Committed,
}

/// What a location stands for in the tree it was built from (for layout,
/// pictures and summaries; the semantics never reads it). More roles may
/// come with new node kinds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum LocationRole {
    /// A location with no particular role.
    Other,
    /// The initial location of a process, before its subtree starts.
    Idle,
    /// The entry of a node: the node processes the observation at which it starts.
    Entry,
    /// A location where the process waits for the next observation.
    Wait,
    /// A committed step inside the processing of one observation.
    Step,
    /// The root's success location.
    Success,
    /// The root's failure location.
    Failure,
    /// A child of a parallel node that has decided.
    Done,
}

/// A location of a template.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// The location's name (an identifier, unique in its template).
    pub name: String,
    /// Normal, urgent or committed.
    pub kind: LocationKind,
    /// The invariant: a conjunction of clock upper bounds (`x <= n`, `x < n`);
    /// empty for none.
    pub invariant: Vec<ClockConstraint>,
    /// The tree node the location belongs to, if any.
    pub node: Option<NodeId>,
    /// What the location stands for.
    pub role: LocationRole,
}

/// An edge of a template.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Edge {
    /// The source location.
    pub source: LocationId,
    /// The target location.
    pub target: LocationId,
    /// The guard (a conjunction; empty for `true`).
    pub guard: Guard,
    /// The synchronisation, if any.
    pub sync: Option<Sync>,
    /// The updates, applied in order.
    pub updates: Vec<Update>,
}

/// A timed automaton: locations, an initial location and edges. Its clocks,
/// variables and channels are the network's global declarations.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Template {
    /// The template's name (an identifier, unique in the network).
    pub name: String,
    /// The locations, in a deterministic order.
    pub locations: Vec<Location>,
    /// The initial location.
    pub initial: LocationId,
    /// The edges, in a deterministic order.
    pub edges: Vec<Edge>,
    /// The tree node whose subtree the template runs (`None` for environments).
    pub node: Option<NodeId>,
}

impl Template {
    /// The location with this id.
    ///
    /// # Panics
    /// If `id` is not a location of this template.
    pub fn location(&self, id: LocationId) -> &Location {
        &self.locations[id.index()]
    }

    /// The location with this name.
    pub fn find(&self, name: &str) -> Option<LocationId> {
        self.locations.iter().position(|l| l.name == name).map(|i| LocationId(i as u32))
    }

    /// The edges leaving `id`, in order.
    pub fn edges_from(&self, id: LocationId) -> impl Iterator<Item = &Edge> + '_ {
        self.edges.iter().filter(move |e| e.source == id)
    }
}

/// A process of the system line: an instance of a template.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Process {
    /// The process name (an identifier, unique in the network, distinct from
    /// every template name).
    pub name: String,
    /// The template it instantiates.
    pub template: TemplateId,
}

/// How a network built from a tree talks to the world: which channel carries
/// observations, which variables hold the propositions, and where the root's
/// verdict can be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Interface {
    /// The broadcast channel on which the environment announces every
    /// observation (after setting the proposition variables).
    pub observe: ChannelId,
    /// The Boolean variable of each proposition, in the order of
    /// [`crate::Tree::props`].
    pub props: Vec<VarId>,
    /// The template (and process) that runs the root of the tree.
    pub root: TemplateId,
    /// The root's success location in [`Interface::root`].
    pub success: LocationId,
    /// The root's failure location in [`Interface::root`].
    pub failure: LocationId,
    /// The environment template, if the network has one.
    pub environment: Option<TemplateId>,
    /// The broadcast channel on which the environment declares that no
    /// observation follows (`finish()`, SEMANTICS.md 4.2), right after the last
    /// observation and without letting time pass; before it, the environment
    /// sets [`Interface::finished`].
    pub close: ChannelId,
    /// The Boolean variable that is `true` once the trace has ended: a node
    /// that starts or is asked to process an observation then decides with
    /// `open` false.
    pub finished: VarId,
}

/// A network of timed automata with global declarations and a system line.
#[derive(Clone, Debug, PartialEq)]
pub struct Nta {
    /// The spec's time units per tick: every clock constant `n` means `n · time_unit`.
    pub time_unit: f64,
    /// Global clocks.
    pub clocks: Vec<Clock>,
    /// Global bounded integer and Boolean variables.
    pub vars: Vec<Var>,
    /// Global channels.
    pub channels: Vec<Channel>,
    /// The templates.
    pub templates: Vec<Template>,
    /// The system line: one process per template, in this order.
    pub system: Vec<Process>,
    /// Where observations enter and the verdict is read.
    pub interface: Interface,
}

impl Nta {
    /// The template with this id.
    ///
    /// # Panics
    /// If `id` is not a template of this network.
    pub fn template(&self, id: TemplateId) -> &Template {
        &self.templates[id.index()]
    }

    /// The clock with this id.
    ///
    /// # Panics
    /// If `id` is not a clock of this network.
    pub fn clock(&self, id: ClockId) -> &Clock {
        &self.clocks[id.index()]
    }

    /// The variable with this id.
    ///
    /// # Panics
    /// If `id` is not a variable of this network.
    pub fn var(&self, id: VarId) -> &Var {
        &self.vars[id.index()]
    }

    /// The channel with this id.
    ///
    /// # Panics
    /// If `id` is not a channel of this network.
    pub fn channel(&self, id: ChannelId) -> &Channel {
        &self.channels[id.index()]
    }

    /// The template with this name.
    pub fn find_template(&self, name: &str) -> Option<TemplateId> {
        self.templates.iter().position(|t| t.name == name).map(|i| TemplateId(i as u32))
    }

    /// The total number of locations and edges over all templates.
    pub fn size(&self) -> (usize, usize) {
        self.templates.iter().fold((0, 0), |(l, e), t| (l + t.locations.len(), e + t.edges.len()))
    }

    /// Checks that every id refers to a declaration or location that exists,
    /// that names are unique, and that clock constraints use no `!=`.
    pub fn validate(&self) -> Result<(), ValidationError> {
        use ValidationError as E;
        let globals = self.clocks.len() + self.vars.len() + self.channels.len() + 2 * self.templates.len();
        let mut names: FxHashSet<&str> = FxHashSet::with_capacity_and_hasher(globals, Default::default());
        let declared = (self.clocks.iter().map(|c| c.name.as_str()))
            .chain(self.vars.iter().map(|v| v.name.as_str()))
            .chain(self.channels.iter().map(|c| c.name.as_str()))
            .chain(self.templates.iter().map(|t| t.name.as_str()))
            .chain(self.system.iter().map(|p| p.name.as_str()));
        for name in declared {
            if !names.insert(name) {
                return Err(E::DuplicateName { name: name.to_string() });
            }
        }
        let clock = |c: ClockConstraint, scope: &dyn Fn() -> String| -> Result<(), ValidationError> {
            match self.clocks.get(c.clock.index()) {
                None => Err(E::UnknownClock { scope: scope(), clock: c.clock }),
                Some(declared) if c.op == CmpOp::Ne => {
                    Err(E::ClockInequality { scope: scope(), clock: declared.name.clone() })
                }
                Some(_) => Ok(()),
            }
        };
        let int = |v: VarId, scope: &dyn Fn() -> String| -> Result<(), ValidationError> {
            match self.vars.get(v.index()) {
                Some(Var { kind: VarKind::Int { .. }, .. }) => Ok(()),
                _ => Err(E::NotAnInteger { scope: scope(), var: v }),
            }
        };
        let boolean = |v: VarId, scope: &dyn Fn() -> String| -> Result<(), ValidationError> {
            match self.vars.get(v.index()) {
                Some(Var { kind: VarKind::Bool { .. }, .. }) => Ok(()),
                _ => Err(E::NotABoolean { scope: scope(), var: v }),
            }
        };
        if self.system.len() != self.templates.len() {
            return Err(E::SystemLine);
        }
        for (i, p) in self.system.iter().enumerate() {
            if p.template.index() != i {
                return Err(E::ProcessTemplate { process: p.name.clone(), template: TemplateId(i as u32) });
            }
        }
        for t in &self.templates {
            let n = t.locations.len();
            let scope = || format!("template `{}`", t.name);
            if t.initial.index() >= n {
                return Err(E::MissingInitial { scope: scope() });
            }
            let mut location_names: FxHashSet<&str> = FxHashSet::with_capacity_and_hasher(n, Default::default());
            if let Some(l) = t.locations.iter().find(|l| !location_names.insert(&l.name)) {
                return Err(E::DuplicateLocation { scope: scope(), name: l.name.clone() });
            }
            for l in &t.locations {
                for &c in &l.invariant {
                    clock(c, &scope)?;
                    if !matches!(c.op, CmpOp::Lt | CmpOp::Le) {
                        return Err(E::InvariantNotUpper { scope: scope(), location: l.name.clone() });
                    }
                }
            }
            for e in &t.edges {
                if e.source.index() >= n || e.target.index() >= n {
                    return Err(E::MissingLocation { scope: scope() });
                }
                for c in e.guard.constraints() {
                    match *c {
                        Constraint::Clock(c) => clock(c, &scope)?,
                        Constraint::Int { var, rhs, .. } => {
                            int(var, &scope)?;
                            if let IntTerm::Var(v) = rhs {
                                int(v, &scope)?;
                            }
                        }
                        Constraint::Bool { var, .. } => boolean(var, &scope)?,
                    }
                }
                if let Some(s) = e.sync
                    && s.channel.index() >= self.channels.len()
                {
                    return Err(E::UnknownChannel { scope: scope(), channel: s.channel });
                }
                for u in &e.updates {
                    match *u {
                        Update::ResetClock(c) if c.index() >= self.clocks.len() => {
                            return Err(E::UnknownClock { scope: scope(), clock: c });
                        }
                        Update::ResetClock(_) => {}
                        Update::Int { var, .. } => int(var, &scope)?,
                        Update::Bool { var, .. } => boolean(var, &scope)?,
                    }
                }
            }
        }
        let i = &self.interface;
        if i.observe.index() >= self.channels.len()
            || i.close.index() >= self.channels.len()
            || i.root.index() >= self.templates.len()
        {
            return Err(E::InterfaceDeclaration);
        }
        let root = &self.templates[i.root.index()];
        if i.success.index() >= root.locations.len() || i.failure.index() >= root.locations.len() {
            return Err(E::InterfaceLocation);
        }
        let interface = || "interface".to_string();
        for &p in &i.props {
            boolean(p, &interface)?;
        }
        boolean(i.finished, &interface)?;
        Ok(())
    }
}

/// Why a network is inconsistent ([`Nta::validate`]). `scope` says where
/// ("template `T_mission`", "interface").
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ValidationError {
    /// Two global declarations, templates or processes share a name.
    #[error("the name `{name}` is declared twice")]
    DuplicateName {
        /// The name.
        name: String,
    },
    /// A clock id that is not declared.
    #[error("{scope}: unknown clock {}", clock.0)]
    UnknownClock {
        /// Where.
        scope: String,
        /// The id.
        clock: ClockId,
    },
    /// A clock compared with `!=`.
    #[error("{scope}: `!=` on the clock `{clock}`")]
    ClockInequality {
        /// Where.
        scope: String,
        /// The clock's name.
        clock: String,
    },
    /// An integer operation on something else.
    #[error("{scope}: {} is not an integer variable", var.0)]
    NotAnInteger {
        /// Where.
        scope: String,
        /// The id.
        var: VarId,
    },
    /// A Boolean operation on something else.
    #[error("{scope}: {} is not a Boolean variable", var.0)]
    NotABoolean {
        /// Where.
        scope: String,
        /// The id.
        var: VarId,
    },
    /// Not one process per template.
    #[error("the system line must instantiate every template once")]
    SystemLine,
    /// A process that does not instantiate the template of its index.
    #[error("process `{process}` does not instantiate template {}", template.0)]
    ProcessTemplate {
        /// The process.
        process: String,
        /// The template it should instantiate.
        template: TemplateId,
    },
    /// A template whose initial location does not exist.
    #[error("{scope}: the initial location does not exist")]
    MissingInitial {
        /// Where.
        scope: String,
    },
    /// Two locations of one template share a name.
    #[error("{scope}: two locations are named `{name}`")]
    DuplicateLocation {
        /// Where.
        scope: String,
        /// The name.
        name: String,
    },
    /// An invariant that is not an upper bound.
    #[error("{scope}: invariant of `{location}` is not an upper bound")]
    InvariantNotUpper {
        /// Where.
        scope: String,
        /// The location.
        location: String,
    },
    /// An edge to or from a location that does not exist.
    #[error("{scope}: an edge refers to a missing location")]
    MissingLocation {
        /// Where.
        scope: String,
    },
    /// A synchronisation on a channel that is not declared.
    #[error("{scope}: unknown channel {}", channel.0)]
    UnknownChannel {
        /// Where.
        scope: String,
        /// The id.
        channel: ChannelId,
    },
    /// The interface names a channel or template that does not exist.
    #[error("the interface refers to a missing channel or template")]
    InterfaceDeclaration,
    /// The interface names a location that does not exist.
    #[error("the interface refers to a missing location")]
    InterfaceLocation,
}

impl fmt::Display for ClockId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "clock {}", self.0)
    }
}

impl fmt::Display for LocationId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "location {}", self.0)
    }
}

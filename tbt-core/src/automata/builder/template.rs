//! One template under construction: its locations, its edges and their
//! events, and how a continuation becomes edges.

use rustc_hash::FxHashMap;

use super::continuation::{Arrival, Continuation};
use crate::automata::events::EdgeEvent;
use crate::automata::guards::{negate, satisfiable};
use crate::automata::model::*;
use crate::automata::names::Names;
use crate::tree::NodeId;

/// A template being built.
pub(super) struct TemplateBuilder {
    /// The template's name.
    pub name: String,
    /// The node the template runs.
    pub node: NodeId,
    /// The locations so far.
    pub locations: Vec<Location>,
    location_names: Names,
    /// The edges so far.
    pub edges: Vec<Edge>,
    /// The events of every edge (none if the builder does not record them).
    pub events: Vec<Vec<EdgeEvent>>,
    records_events: bool,
    /// The channel that wakes a waiting location: `obs` in the root template,
    /// the `tick` of the child in a child template of a Parallel.
    pub trigger: ChannelId,
    /// The broadcast `close` channel, in the root template (children of a
    /// Parallel are closed by their parent's `tick`).
    pub closer: Option<ChannelId>,
    /// The Boolean that is `true` while the template is being closed:
    /// `finished` in the root template, the `closing` flag of the Parallel in
    /// a child template.
    pub closing: VarId,
    /// The committed location that sends a reply and moves on, per target
    /// and reply.
    acknowledgements: FxHashMap<(LocationId, ChannelId), LocationId>,
    /// The guard stack of [`TemplateBuilder::split`], kept to reuse its memory.
    conditions: Vec<Constraint>,
}

impl TemplateBuilder {
    /// An empty template named `name` that runs `node`.
    pub fn new(
        name: String,
        node: NodeId,
        trigger: ChannelId,
        closing: VarId,
        records_events: bool,
    ) -> TemplateBuilder {
        TemplateBuilder {
            name,
            node,
            locations: vec![],
            location_names: Names::default(),
            edges: vec![],
            events: vec![],
            records_events,
            trigger,
            closer: None,
            closing,
            acknowledgements: FxHashMap::default(),
            conditions: Vec::new(),
        }
    }

    /// Makes room for `locations` more locations and `edges` more edges.
    pub fn reserve(&mut self, locations: usize, edges: usize) {
        self.locations.reserve(locations);
        self.location_names.reserve(locations);
        self.edges.reserve(edges);
        if self.records_events {
            self.events.reserve(edges);
        }
    }

    /// A new location; its name is made unique in the template.
    pub fn location(&mut self, name: &str, kind: LocationKind, node: Option<NodeId>, role: LocationRole) -> LocationId {
        self.location_joined(name, "", kind, node, role)
    }

    /// A location named `base` followed by `suffix`.
    pub fn location_joined(
        &mut self,
        base: &str,
        suffix: &str,
        kind: LocationKind,
        node: Option<NodeId>,
        role: LocationRole,
    ) -> LocationId {
        let name = self.location_names.fresh_joined(base, suffix);
        self.locations.push(Location { name, kind, invariant: vec![], node, role });
        LocationId(self.locations.len() as u32 - 1)
    }

    /// A new edge that means nothing for the tree.
    pub fn edge(
        &mut self,
        source: LocationId,
        target: LocationId,
        guard: Guard,
        sync: Option<Sync>,
        updates: Vec<Update>,
    ) {
        self.edge_with(source, target, guard, sync, updates, vec![]);
    }

    /// A new edge with its events.
    pub fn edge_with(
        &mut self,
        source: LocationId,
        target: LocationId,
        guard: Guard,
        sync: Option<Sync>,
        updates: Vec<Update>,
        events: Vec<EdgeEvent>,
    ) {
        self.edges.push(Edge { source, target, guard, sync, updates });
        if self.records_events {
            self.events.push(events);
        }
    }

    /// The edges that wake `location` up: the template's trigger and, in the
    /// root template, the end of the trace.
    pub fn wake(&mut self, location: LocationId, target: LocationId) {
        self.edge(location, target, Guard::always(), Some(Sync::receive(self.trigger)), vec![]);
        if let Some(close) = self.closer {
            self.edge(location, target, Guard::always(), Some(Sync::receive(close)), vec![]);
        }
    }

    /// Emits the edges from `source` for every branch of `next` (a branch
    /// whose guard cannot hold is left out).
    pub fn emit(
        &mut self,
        source: LocationId,
        guard: Guard,
        sync: Option<Sync>,
        updates: Vec<Update>,
        next: &Continuation,
    ) {
        match next {
            // The usual case: one edge, whose guard and updates are the ones given.
            Continuation::Go(arrival) => self.go(source, guard, sync, updates, arrival),
            Continuation::Split { .. } => {
                let mut conditions = std::mem::take(&mut self.conditions);
                conditions.clear();
                conditions.extend_from_slice(&guard);
                self.split(source, &mut conditions, sync, &updates, next);
                self.conditions = conditions;
            }
        }
    }

    /// The edges of `next` from `source`: `conditions` is the guard so far,
    /// a stack to which each split pushes its condition (then its negation)
    /// while its branch is emitted, so that only the edges made hold guards.
    fn split(
        &mut self,
        source: LocationId,
        conditions: &mut Vec<Constraint>,
        sync: Option<Sync>,
        updates: &[Update],
        next: &Continuation,
    ) {
        match next {
            Continuation::Split { condition, yes, no } => {
                conditions.push(*condition);
                self.split(source, conditions, sync, updates, yes);
                conditions.pop();
                conditions.push(negate(*condition));
                self.split(source, conditions, sync, updates, no);
                conditions.pop();
            }
            Continuation::Go(arrival) => self.go(source, Guard::from(&conditions[..]), sync, updates.to_vec(), arrival),
        }
    }

    /// The edge to the location of `arrival`, unless its guard can never
    /// hold.
    fn go(
        &mut self,
        source: LocationId,
        guard: Guard,
        sync: Option<Sync>,
        mut updates: Vec<Update>,
        arrival: &Arrival,
    ) {
        let Arrival { location, updates: more, reply, events } = arrival;
        if !satisfiable(&guard) {
            return;
        }
        updates.extend_from_slice(more);
        let events = if self.records_events { events.clone() } else { Vec::new() };
        match (reply, sync) {
            (None, _) => self.edge_with(source, *location, guard, sync, updates, events),
            (Some(reply), None) => self.edge_with(source, *location, guard, Some(Sync::send(*reply)), updates, events),
            (Some(reply), Some(_)) => {
                let acknowledge = self.acknowledgement(*location, *reply);
                self.edge_with(source, acknowledge, guard, sync, updates, events);
            }
        }
    }

    fn acknowledgement(&mut self, location: LocationId, reply: ChannelId) -> LocationId {
        if let Some(&found) = self.acknowledgements.get(&(location, reply)) {
            return found;
        }
        let target = &self.locations[location.index()];
        let (name, node) = (format!("{}_ack", target.name), target.node);
        let acknowledge = self.location(&name, LocationKind::Committed, node, LocationRole::Step);
        self.edge(acknowledge, location, Guard::always(), Some(Sync::send(reply)), vec![]);
        self.acknowledgements.insert((location, reply), acknowledge);
        acknowledge
    }

    /// The finished template, with `initial` as its initial location, and
    /// the events of its edges.
    pub fn finish(self, initial: LocationId) -> (Template, Vec<Vec<EdgeEvent>>) {
        let template =
            Template { name: self.name, locations: self.locations, initial, edges: self.edges, node: Some(self.node) };
        (template, self.events)
    }
}

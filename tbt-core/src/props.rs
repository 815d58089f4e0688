//! Propositions: how a monitor turns a user's state into truth values.

use std::fmt;
use std::sync::Arc;

type PropFn<S> = Arc<dyn Fn(&S) -> bool + Send + Sync>;

/// Named propositions over a state type `S`: each is a Boolean function of
/// the state. A monitor looks up, by name, every proposition its tree or
/// formula uses, and evaluates them once per observation.
///
/// ```
/// use tbt_core::Props;
/// struct Robot { battery: f64 }
/// let props = Props::new().with("charged", |r: &Robot| r.battery > 80.0);
/// assert_eq!(props.names().collect::<Vec<_>>(), ["charged"]);
/// ```
pub struct Props<S: ?Sized> {
    entries: Vec<(String, PropFn<S>)>,
}

impl<S: ?Sized> Clone for Props<S> {
    fn clone(&self) -> Self {
        Props { entries: self.entries.clone() }
    }
}

impl<S: ?Sized> Default for Props<S> {
    fn default() -> Self {
        Props { entries: Vec::new() }
    }
}

impl<S: ?Sized> fmt::Debug for Props<S> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list().entries(self.names()).finish()
    }
}

/// A proposition a monitor needs but was not given.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown proposition `{0}`: no function was given for it")]
pub struct MissingProp(pub String);

impl<S: ?Sized> Props<S> {
    /// No propositions.
    pub fn new() -> Props<S> {
        Props::default()
    }

    /// Adds (or replaces) the proposition `name`.
    #[must_use]
    pub fn with(mut self, name: impl Into<String>, f: impl Fn(&S) -> bool + Send + Sync + 'static) -> Props<S> {
        self.insert(name, f);
        self
    }

    /// Adds (or replaces) the proposition `name`.
    pub fn insert(&mut self, name: impl Into<String>, f: impl Fn(&S) -> bool + Send + Sync + 'static) {
        let name = name.into();
        let f: PropFn<S> = Arc::new(f);
        match self.entries.iter_mut().find(|(n, _)| *n == name) {
            Some(e) => e.1 = f,
            None => self.entries.push((name, f)),
        }
    }

    /// The names, in insertion order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.entries.iter().map(|(n, _)| n.as_str())
    }

    /// Resolves `names` (in that order) to their functions.
    pub(crate) fn bind(&self, names: &[String]) -> Result<BoundProps<S>, MissingProp> {
        let fns = names
            .iter()
            .map(|n| {
                self.entries.iter().find(|(m, _)| m == n).map(|(_, f)| f.clone()).ok_or_else(|| MissingProp(n.clone()))
            })
            .collect::<Result<_, _>>()?;
        Ok(BoundProps { fns })
    }
}

impl Props<[bool]> {
    /// Proposition `i` of `names` reads `state[i]`: for states that already are
    /// valuations, in the order of `names` (for example [`crate::Tree::props`]).
    /// An entry missing from a too-short state reads `false`.
    pub fn indexed(names: &[String]) -> Props<[bool]> {
        let mut p = Props::new();
        for (i, n) in names.iter().enumerate() {
            p.insert(n.clone(), move |s: &[bool]| s.get(i).copied().unwrap_or(false));
        }
        p
    }
}

/// Propositions resolved to a fixed order.
pub(crate) struct BoundProps<S: ?Sized> {
    fns: Vec<PropFn<S>>,
}

impl<S: ?Sized> Clone for BoundProps<S> {
    fn clone(&self) -> Self {
        BoundProps { fns: self.fns.clone() }
    }
}

impl<S: ?Sized> BoundProps<S> {
    #[inline]
    pub(crate) fn eval(&self, state: &S, out: &mut [bool]) {
        for (o, f) in out.iter_mut().zip(&self.fns) {
            *o = f(state);
        }
    }

    pub(crate) fn len(&self) -> usize {
        self.fns.len()
    }
}

/// An error building a monitor or an offline evaluation from a tree and its
/// propositions.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum BuildError {
    /// A proposition has no function.
    #[error(transparent)]
    MissingProp(#[from] MissingProp),
}

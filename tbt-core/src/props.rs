//! Propositions: how a monitor turns a user's state into truth values.

use std::fmt;
use std::sync::Arc;

type PropFn<S> = Arc<dyn Fn(&S) -> bool + Send + Sync>;

/// The robustness of one proposition on a state (SEMANTICS.md 6): a real
/// number, or `±∞`, whose sign agrees with the proposition's truth value
/// (`> 0` only if it holds, `< 0` only if it does not).
pub type RobustnessFn<S> = Arc<dyn Fn(&S) -> f64 + Send + Sync>;

/// A comparison `lhs OP rhs` between two real functions of the state, the
/// propositions whose robustness comes from their two sides (SEMANTICS.md 6).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Comparison {
    /// `lhs < rhs`: robustness `rhs - lhs`.
    Lt,
    /// `lhs <= rhs`: robustness `rhs - lhs`.
    Le,
    /// `lhs >= rhs`: robustness `lhs - rhs`.
    Ge,
    /// `lhs > rhs`: robustness `lhs - rhs`.
    Gt,
}

impl Comparison {
    /// Whether `lhs OP rhs` holds.
    #[inline]
    pub fn holds(self, lhs: f64, rhs: f64) -> bool {
        match self {
            Comparison::Lt => lhs < rhs,
            Comparison::Le => lhs <= rhs,
            Comparison::Ge => lhs >= rhs,
            Comparison::Gt => lhs > rhs,
        }
    }

    /// The robustness of `lhs OP rhs`: `rhs - lhs` for `<`, `<=` and
    /// `lhs - rhs` for `>=`, `>` (strict and non-strict alike, so `0` decides
    /// nothing). Where the difference is not a number (a side is NaN, or both
    /// are the same infinity), the truth value decides: `±∞`
    /// ([`boolean_robustness`]), so the sign still agrees with [`Comparison::holds`].
    ///
    /// ```
    /// use tbt_core::Comparison;
    /// assert_eq!(Comparison::Le.robustness(0.03, 0.05), 0.05 - 0.03);
    /// assert_eq!(Comparison::Gt.robustness(3.0, 3.0), 0.0);
    /// assert_eq!(Comparison::Ge.robustness(f64::INFINITY, f64::INFINITY), f64::INFINITY);
    /// assert_eq!(Comparison::Lt.robustness(f64::NAN, 1.0), f64::NEG_INFINITY);
    /// ```
    #[inline]
    pub fn robustness(self, lhs: f64, rhs: f64) -> f64 {
        let d = match self {
            Comparison::Lt | Comparison::Le => rhs - lhs,
            Comparison::Ge | Comparison::Gt => lhs - rhs,
        };
        if d.is_nan() { boolean_robustness(self.holds(lhs, rhs)) } else { d }
    }
}

/// The robustness of a Boolean proposition: `+∞` if it holds, else `-∞`.
#[inline]
pub fn boolean_robustness(holds: bool) -> f64 {
    if holds { f64::INFINITY } else { f64::NEG_INFINITY }
}

/// One named proposition: its truth function and, optionally, its robustness.
struct Entry<S: ?Sized> {
    name: String,
    holds: PropFn<S>,
    robustness: Option<RobustnessFn<S>>,
}

impl<S: ?Sized> Clone for Entry<S> {
    fn clone(&self) -> Self {
        Entry { name: self.name.clone(), holds: self.holds.clone(), robustness: self.robustness.clone() }
    }
}

/// Named propositions over a state type `S`: each is a Boolean function of
/// the state, with an optional robustness function (SEMANTICS.md 6). A
/// monitor looks up, by name, every proposition its tree or formula uses, and
/// evaluates them once per observation. A proposition without a robustness
/// function is Boolean: its robustness is `+∞` when it holds, `-∞` otherwise.
///
/// ```
/// use tbt_core::Props;
/// use tbt_core::props::Comparison;
/// struct Robot { battery: f64 }
/// let props = Props::new()
///     .with("charged", |r: &Robot| r.battery > 80.0)
///     .with_comparison("full", |r: &Robot| r.battery, Comparison::Ge, |_: &Robot| 99.0);
/// assert_eq!(props.names().collect::<Vec<_>>(), ["charged", "full"]);
/// assert_eq!(props.robustness("charged", &Robot { battery: 90.0 }), Some(f64::INFINITY));
/// assert_eq!(props.robustness("full", &Robot { battery: 90.0 }), Some(-9.0));
/// ```
pub struct Props<S: ?Sized> {
    entries: Vec<Entry<S>>,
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

    /// Adds (or replaces) the proposition `name`, a Boolean one (no
    /// robustness function).
    pub fn insert(&mut self, name: impl Into<String>, f: impl Fn(&S) -> bool + Send + Sync + 'static) {
        self.put(name.into(), Arc::new(f), None);
    }

    /// Adds (or replaces) the proposition `name` with its truth function and
    /// its robustness function. The two must agree in sign: `robustness > 0`
    /// only where `holds`, `robustness < 0` only where not.
    #[must_use]
    pub fn with_robustness(
        mut self,
        name: impl Into<String>,
        holds: impl Fn(&S) -> bool + Send + Sync + 'static,
        robustness: impl Fn(&S) -> f64 + Send + Sync + 'static,
    ) -> Props<S> {
        self.insert_robustness(name, holds, robustness);
        self
    }

    /// Adds (or replaces) the proposition `name` with its truth function and
    /// its robustness function (see [`Props::with_robustness`]).
    pub fn insert_robustness(
        &mut self,
        name: impl Into<String>,
        holds: impl Fn(&S) -> bool + Send + Sync + 'static,
        robustness: impl Fn(&S) -> f64 + Send + Sync + 'static,
    ) {
        self.put(name.into(), Arc::new(holds), Some(Arc::new(robustness)));
    }

    /// Adds (or replaces) the proposition `name` defined by the comparison
    /// `lhs(s) OP rhs(s)`; its robustness is the signed difference of the two
    /// sides ([`Comparison::robustness`]).
    #[must_use]
    pub fn with_comparison(
        mut self,
        name: impl Into<String>,
        lhs: impl Fn(&S) -> f64 + Send + Sync + 'static,
        op: Comparison,
        rhs: impl Fn(&S) -> f64 + Send + Sync + 'static,
    ) -> Props<S> {
        let (lhs, rhs) = (Arc::new(lhs), Arc::new(rhs));
        let (l2, r2) = (lhs.clone(), rhs.clone());
        self.insert_robustness(name, move |s: &S| op.holds(lhs(s), rhs(s)), move |s: &S| op.robustness(l2(s), r2(s)));
        self
    }

    fn put(&mut self, name: String, holds: PropFn<S>, robustness: Option<RobustnessFn<S>>) {
        match self.entries.iter_mut().find(|e| e.name == name) {
            Some(e) => {
                e.holds = holds;
                e.robustness = robustness;
            }
            None => self.entries.push(Entry { name, holds, robustness }),
        }
    }

    /// The names, in insertion order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.entries.iter().map(|e| e.name.as_str())
    }

    /// `Some(true)` if `name` has a robustness function, `Some(false)` if it
    /// is Boolean, `None` if there is no proposition `name`.
    pub fn has_robustness(&self, name: &str) -> Option<bool> {
        self.entries.iter().find(|e| e.name == name).map(|e| e.robustness.is_some())
    }

    /// Whether `name` holds on `state`; `None` if there is no proposition
    /// `name`. (A monitor binds its propositions once; this looks `name` up
    /// on every call, for code that evaluates propositions outside a monitor,
    /// such as a world whose states are rows of signals.)
    ///
    /// ```
    /// use tbt_core::Props;
    /// let props = Props::new().with("low", |b: &f64| *b <= 20.0);
    /// assert_eq!(props.holds("low", &10.0), Some(true));
    /// assert_eq!(props.holds("high", &10.0), None);
    /// ```
    pub fn holds(&self, name: &str, state: &S) -> Option<bool> {
        self.entries.iter().find(|e| e.name == name).map(|e| (e.holds)(state))
    }

    /// The robustness of `name` on `state` (`±∞` for a Boolean proposition);
    /// `None` if there is no proposition `name`.
    pub fn robustness(&self, name: &str, state: &S) -> Option<f64> {
        self.entries.iter().find(|e| e.name == name).map(|e| match &e.robustness {
            Some(r) => r(state),
            None => boolean_robustness((e.holds)(state)),
        })
    }

    /// Resolves `names` (in that order) to their functions.
    pub(crate) fn bind(&self, names: &[String]) -> Result<BoundProps<S>, MissingProp> {
        let found = names
            .iter()
            .map(|n| self.entries.iter().find(|e| e.name == *n).ok_or_else(|| MissingProp(n.clone())))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(BoundProps {
            fns: found.iter().map(|e| e.holds.clone()).collect(),
            robustness: found.iter().map(|e| e.robustness.clone()).collect(),
        })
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
    robustness: Vec<Option<RobustnessFn<S>>>,
}

impl<S: ?Sized> Clone for BoundProps<S> {
    fn clone(&self) -> Self {
        BoundProps { fns: self.fns.clone(), robustness: self.robustness.clone() }
    }
}

impl<S: ?Sized> BoundProps<S> {
    #[inline]
    pub(crate) fn eval(&self, state: &S, out: &mut [bool]) {
        for (o, f) in out.iter_mut().zip(&self.fns) {
            *o = f(state);
        }
    }

    /// The robustness of every proposition on `state` (`±∞` for Boolean ones).
    #[inline]
    pub(crate) fn eval_robustness(&self, state: &S, out: &mut [f64]) {
        for ((o, f), r) in out.iter_mut().zip(&self.fns).zip(&self.robustness) {
            *o = match r {
                Some(r) => r(state),
                None => boolean_robustness(f(state)),
            };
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

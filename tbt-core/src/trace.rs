//! Observations, time stamps and the errors of bad input.

/// Why an observation was refused. The monitor is left exactly as it was.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ObservationError {
    /// The time stamp is NaN or infinite.
    #[error("observation {position}: time stamp {time} is not finite (previous time stamp: {})", Previous(*.previous))]
    NotFinite {
        /// The position the observation would have taken.
        position: usize,
        /// The refused time stamp.
        time: f64,
        /// The time stamp of the previous observation, if any.
        previous: Option<f64>,
    },
    /// The time stamp is not strictly greater than the previous one.
    #[error("observation {position}: time stamp {time} is not greater than the previous time stamp {previous}")]
    NotIncreasing {
        /// The position the observation would have taken.
        position: usize,
        /// The refused time stamp.
        time: f64,
        /// The previous time stamp.
        previous: f64,
    },
    /// `finish()` was called: no more observations are accepted.
    #[error("observation {position}: the monitor is finished and accepts no more observations")]
    Finished {
        /// The position the observation would have taken.
        position: usize,
    },
}

/// A previous time stamp in a message: the number, or `none`.
struct Previous(Option<f64>);

impl core::fmt::Display for Previous {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self.0 {
            Some(t) => write!(f, "{t}"),
            None => f.write_str("none"),
        }
    }
}

impl ObservationError {
    /// The position the refused observation would have taken.
    pub fn position(&self) -> usize {
        match *self {
            ObservationError::NotFinite { position, .. }
            | ObservationError::NotIncreasing { position, .. }
            | ObservationError::Finished { position } => position,
        }
    }
}

/// Checks that `t` may follow `previous` as observation number `position`.
#[inline]
pub fn check_time(position: usize, t: f64, previous: Option<f64>) -> Result<(), ObservationError> {
    if !t.is_finite() {
        return Err(ObservationError::NotFinite { position, time: t, previous });
    }
    match previous {
        Some(p) if t <= p => Err(ObservationError::NotIncreasing { position, time: t, previous: p }),
        _ => Ok(()),
    }
}

#[cfg(feature = "std")]
/// One observation of a trace whose state is the valuation of named
/// propositions (the JSON trace format of INTERCHANGE.md).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Observation {
    /// The time stamp.
    pub t: f64,
    /// The value of every proposition.
    pub props: std::collections::BTreeMap<String, bool>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_position_and_both_times() {
        let e = check_time(3, 1.0, Some(2.0)).unwrap_err();
        assert_eq!(e.to_string(), "observation 3: time stamp 1 is not greater than the previous time stamp 2");
        let e = check_time(0, f64::NAN, None).unwrap_err();
        assert_eq!(e.to_string(), "observation 0: time stamp NaN is not finite (previous time stamp: none)");
        assert_eq!(e.position(), 0);
        assert!(check_time(1, 2.0, Some(2.0)).is_err());
        assert!(check_time(1, 2.5, Some(2.0)).is_ok());
    }
}

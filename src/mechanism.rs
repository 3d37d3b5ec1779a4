//! The four mechanisms a simulation report sets side by side (docs/theory.md §6.3), and a value per
//! mechanism.
//!
//! - (a) [`Mechanism::Freq`]: the linear frequency-domain model, bay-averaged complex receptance
//!   (reading A, docs/theory.md §6.2);
//! - (b) [`Mechanism::Local`]: the linear model with the receptance of each load position, force PSD
//!   averaged over the bay (reading B, "quasi-static parametric");
//! - (c) [`Mechanism::Time`]: the full time-domain model (Hertz non-linearity, feedback, speed,
//!   rotation; docs/theory.md §4);
//! - (d) [`Mechanism::Smooth`]: the time-domain model on a perfectly smooth rail (parametric
//!   excitation alone).
//!
//! ```
//! use rollnoise::mechanism::{Mechanism, PerMechanism};
//!
//! assert_eq!(Mechanism::Local.key(), "local");
//! assert_eq!(Mechanism::Freq.label(), "(a) frequency domain, mean receptance");
//! let keys = PerMechanism::from_fn(|m| m.key().len());
//! assert_eq!(keys[Mechanism::Smooth], 6);
//! ```

/// One of the mechanisms (a)–(d) of docs/theory.md §6.3.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Mechanism {
    /// (c) the full time-domain model.
    Time,
    /// (a) the frequency-domain model, reading A.
    Freq,
    /// (b) the frequency-domain model, reading B.
    Local,
    /// (d) the time-domain model on a smooth rail.
    Smooth,
}

impl Mechanism {
    /// Every mechanism, in the order of the report's keys and of the charts' legends: (c), (a), (b),
    /// (d), the full model first.
    pub const ALL: [Mechanism; 4] = [Mechanism::Time, Mechanism::Freq, Mechanism::Local, Mechanism::Smooth];

    /// The name in the report's JSON keys (`lwa_time_db`, `sound_power_freq_w_per_hz`, …).
    pub fn key(self) -> &'static str {
        match self {
            Mechanism::Time => "time",
            Mechanism::Freq => "freq",
            Mechanism::Local => "local",
            Mechanism::Smooth => "smooth",
        }
    }

    /// The legend of the mechanism's curve in the charts, with its letter of docs/theory.md §6.3.
    pub fn label(self) -> &'static str {
        match self {
            Mechanism::Time => "(c) time domain",
            Mechanism::Freq => "(a) frequency domain, mean receptance",
            Mechanism::Local => "(b) frequency domain, local receptance",
            Mechanism::Smooth => "(d) smooth rail, time domain",
        }
    }

    /// The colour of the mechanism's curve in the charts: an index into [`crate::charts::line::PALETTE`].
    pub fn colour(self) -> usize {
        match self {
            Mechanism::Time => 0,
            Mechanism::Freq => 1,
            Mechanism::Local => 2,
            Mechanism::Smooth => 3,
        }
    }

    /// Position in [`Mechanism::ALL`].
    fn index(self) -> usize {
        match self {
            Mechanism::Time => 0,
            Mechanism::Freq => 1,
            Mechanism::Local => 2,
            Mechanism::Smooth => 3,
        }
    }
}

/// One `T` for each mechanism, indexed by [`Mechanism`].
#[derive(Clone, Debug, PartialEq)]
pub struct PerMechanism<T>([T; 4]);

impl<T> PerMechanism<T> {
    /// `f(m)` for each mechanism m.
    pub fn from_fn(f: impl FnMut(Mechanism) -> T) -> PerMechanism<T> {
        PerMechanism(Mechanism::ALL.map(f))
    }

    /// `f(m)` for each mechanism m, or the first error, in the order of [`Mechanism::ALL`].
    ///
    /// # Errors
    /// The first error `f` returns.
    pub fn try_from_fn<E>(mut f: impl FnMut(Mechanism) -> Result<T, E>) -> Result<PerMechanism<T>, E> {
        let [a, b, c, d] = Mechanism::ALL;
        Ok(PerMechanism([f(a)?, f(b)?, f(c)?, f(d)?]))
    }

    /// Each mechanism with its value, in the order of [`Mechanism::ALL`].
    pub fn iter(&self) -> impl Iterator<Item = (Mechanism, &T)> {
        Mechanism::ALL.into_iter().zip(&self.0)
    }
}

impl<T> std::ops::Index<Mechanism> for PerMechanism<T> {
    type Output = T;

    fn index(&self, m: Mechanism) -> &T {
        &self.0[m.index()]
    }
}

impl<T> std::ops::IndexMut<Mechanism> for PerMechanism<T> {
    fn index_mut(&mut self, m: Mechanism) -> &mut T {
        &mut self.0[m.index()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_lists_each_mechanism_at_its_index() {
        for (i, m) in Mechanism::ALL.into_iter().enumerate() {
            assert_eq!(m.index(), i);
        }
        let p = PerMechanism::from_fn(|m| m.key());
        assert_eq!(p.iter().map(|(m, k)| (m.key(), *k)).filter(|(a, b)| a == b).count(), 4);
        let e: Result<PerMechanism<()>, &str> =
            PerMechanism::try_from_fn(|m| if m == Mechanism::Local { Err(m.key()) } else { Ok(()) });
        assert_eq!(e.unwrap_err(), "local");
    }
}

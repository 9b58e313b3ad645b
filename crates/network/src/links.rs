//! Delayed communication links: a delay is a property of the edge, either constant (the
//! dissertation's common T is the special case of every edge carrying the same value) or a
//! bounded time-varying T_ij(t) = T + a sin(ω t) with 0 ≤ |a| ≤ T.
//!
//! Delayed values are read from the integrator's dense history at t − T_ij(t) (the continuous
//! extension of the accepted steps), never from stored output samples. The largest value a delay
//! can take is declared to the integrator so that the history keeps enough steps.

use crate::error::NetworkError;
use crate::graph::Digraph;

/// What a delayed link delivers before t = 0, while t − T < 0 (the pre-history of the
/// transmitted signal).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PreHistory {
    /// The sender's initial value: q_j(0) (consensus, leader) or r_j(0) (synchronisation,
    /// (6.13)), as if the network had rested there before t = 0.
    #[default]
    Initial,
    /// Zero: nothing arrives before the first transmission.
    Zero,
}

impl PreHistory {
    /// Parses `initial` or `zero`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "initial" => Some(Self::Initial),
            "zero" => Some(Self::Zero),
            _ => None,
        }
    }
}

/// The delay carried by one link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LinkDelay {
    /// A constant delay T (s), T ≥ 0.
    Constant(f64),
    /// T(t) = mean + amplitude · sin(freq · t), with |amplitude| ≤ mean so that T(t) ≥ 0.
    Sinusoidal {
        /// Mean delay T (s).
        mean_s: f64,
        /// Amplitude a (s), |a| ≤ T.
        amplitude_s: f64,
        /// Angular frequency ω (rad/s).
        freq_rad_s: f64,
    },
}

impl LinkDelay {
    /// The delay at time t (s).
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        match *self {
            LinkDelay::Constant(d) => d,
            LinkDelay::Sinusoidal {
                mean_s,
                amplitude_s,
                freq_rad_s,
            } => mean_s + amplitude_s * (freq_rad_s * t).sin(),
        }
    }

    /// The largest value the delay takes (s): the bound declared to the integrator.
    pub fn upper_bound(&self) -> f64 {
        match *self {
            LinkDelay::Constant(d) => d,
            LinkDelay::Sinusoidal {
                mean_s,
                amplitude_s,
                ..
            } => mean_s + amplitude_s.abs(),
        }
    }

    /// The mean delay (s) (the constant value for a constant delay).
    pub fn mean(&self) -> f64 {
        match *self {
            LinkDelay::Constant(d) => d,
            LinkDelay::Sinusoidal { mean_s, .. } => mean_s,
        }
    }

    /// Checks that the delay is finite and never negative.
    ///
    /// # Errors
    /// [`NetworkError::Delay`] naming what is wrong.
    pub fn validate(&self) -> Result<(), NetworkError> {
        match *self {
            LinkDelay::Constant(d) => {
                if !(d.is_finite() && d >= 0.0) {
                    return Err(NetworkError::Delay(format!(
                        "delay {d} s must be finite and non-negative"
                    )));
                }
            }
            LinkDelay::Sinusoidal {
                mean_s,
                amplitude_s,
                freq_rad_s,
            } => {
                if !(mean_s.is_finite() && amplitude_s.is_finite() && freq_rad_s.is_finite()) {
                    return Err(NetworkError::Delay(
                        "time-varying delay parameters must be finite".into(),
                    ));
                }
                if mean_s < 0.0 || amplitude_s.abs() > mean_s {
                    return Err(NetworkError::Delay(format!(
                        "T(t) = {mean_s} + {amplitude_s} sin({freq_rad_s} t) becomes negative: \
                         need 0 ≤ |a| ≤ T"
                    )));
                }
            }
        }
        Ok(())
    }
}

/// One delayed link: `from` sends to `to` (0-based) with delay `delay`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// Sending node (0-based).
    pub from: usize,
    /// Receiving node (0-based).
    pub to: usize,
    /// The link's delay.
    pub delay: LinkDelay,
}

/// The links of a network, grouped by receiving node (S_i with each edge's delay).
#[derive(Debug, Clone, PartialEq)]
pub struct Links {
    incoming: Vec<Vec<Link>>,
}

impl Links {
    /// The links of `graph`: each edge keeps its own constant delay when it has one, the others
    /// get `default`.
    ///
    /// # Errors
    /// [`NetworkError::Delay`] when `default` is invalid.
    pub fn from_graph(graph: &Digraph, default: LinkDelay) -> Result<Self, NetworkError> {
        default.validate()?;
        let links = graph
            .edges()
            .iter()
            .map(|e| Link {
                from: e.from,
                to: e.to,
                delay: e.delay_s.map_or(default, LinkDelay::Constant),
            })
            .collect();
        Self::new(graph.nodes(), links)
    }

    /// Links from an explicit list.
    ///
    /// # Errors
    /// [`NetworkError::Graph`] for a node out of range, [`NetworkError::Delay`] for an invalid
    /// delay.
    pub fn new(nodes: usize, links: Vec<Link>) -> Result<Self, NetworkError> {
        let mut incoming = vec![Vec::new(); nodes];
        for l in links {
            if l.from >= nodes || l.to >= nodes {
                return Err(NetworkError::Graph(format!(
                    "link [{}, {}] names a node outside 1..={nodes}",
                    l.from + 1,
                    l.to + 1
                )));
            }
            l.delay.validate()?;
            incoming[l.to].push(l);
        }
        incoming.iter_mut().for_each(|v| v.sort_by_key(|l| l.from));
        Ok(Self { incoming })
    }

    /// Number of nodes.
    pub fn nodes(&self) -> usize {
        self.incoming.len()
    }

    /// The links node `i` receives on.
    #[inline]
    pub fn incoming(&self, i: usize) -> &[Link] {
        &self.incoming[i]
    }

    /// Every link.
    pub fn iter(&self) -> impl Iterator<Item = &Link> {
        self.incoming.iter().flatten()
    }

    /// The delays to declare to the integrator: each distinct constant delay (their sums are
    /// where derivative discontinuities propagate) and the upper bound of every time-varying
    /// one (which bounds the history memory). Zero delays are left out.
    pub fn declared_delays(&self) -> Vec<f64> {
        let mut d: Vec<f64> = self
            .iter()
            .map(|l| l.delay.upper_bound())
            .filter(|&d| d > 0.0)
            .collect();
        d.sort_by(f64::total_cmp);
        d.dedup();
        d
    }

    /// The largest delay any link can take (s), 0 without links.
    pub fn max_delay(&self) -> f64 {
        self.iter()
            .map(|l| l.delay.upper_bound())
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sinusoidal delay stays in [T − |a|, T + |a|] and is refused when it would turn
    /// negative.
    #[test]
    fn sinusoidal_delay_bounds() {
        let d = LinkDelay::Sinusoidal {
            mean_s: 0.5,
            amplitude_s: 0.2,
            freq_rad_s: 3.0,
        };
        assert!(d.validate().is_ok());
        assert_eq!(d.upper_bound(), 0.7);
        for k in 0..1000 {
            let v = d.at(k as f64 * 0.01);
            assert!((0.3 - 1e-15..=0.7 + 1e-15).contains(&v));
        }
        let bad = LinkDelay::Sinusoidal {
            mean_s: 0.5,
            amplitude_s: 0.6,
            freq_rad_s: 1.0,
        };
        assert!(bad.validate().unwrap_err().to_string().contains("negative"));
        assert!(LinkDelay::Constant(-1.0).validate().is_err());
        assert!(LinkDelay::Constant(f64::NAN).validate().is_err());
    }

    /// Per-edge delays override the common one; declared delays are distinct and positive.
    #[test]
    fn per_edge_delays_and_declaration() {
        let g = Digraph::new(
            "g",
            3,
            vec![
                crate::Edge {
                    from: 0,
                    to: 1,
                    delay_s: Some(0.25),
                },
                crate::Edge {
                    from: 1,
                    to: 2,
                    delay_s: None,
                },
                crate::Edge {
                    from: 2,
                    to: 0,
                    delay_s: Some(0.0),
                },
            ],
            None,
        )
        .unwrap();
        let links = Links::from_graph(&g, LinkDelay::Constant(1.0)).unwrap();
        assert_eq!(links.incoming(1)[0].delay, LinkDelay::Constant(0.25));
        assert_eq!(links.incoming(2)[0].delay, LinkDelay::Constant(1.0));
        assert_eq!(links.declared_delays(), vec![0.25, 1.0]);
        assert_eq!(links.max_delay(), 1.0);
    }
}

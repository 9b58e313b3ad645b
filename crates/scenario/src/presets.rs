//! Built-in scenarios, compiled into the binary as TOML text (so `lacs scenario show` prints
//! exactly what `lacs run` accepts): single-robot presets and network presets, both read by the
//! one reader of this crate.

/// A built-in scenario.
#[derive(Debug, Clone, Copy)]
pub struct Preset {
    /// Name used on the command line.
    pub name: &'static str,
    /// The TOML text.
    pub toml: &'static str,
}

/// Every built-in single-robot scenario.
pub const PRESETS: &[Preset] = &[
    Preset {
        name: "ch4-3d",
        toml: include_str!("../presets/ch4-3d.toml"),
    },
    Preset {
        name: "ch4-unbounded",
        toml: include_str!("../presets/ch4-unbounded.toml"),
    },
    Preset {
        name: "ch4-finite",
        toml: include_str!("../presets/ch4-finite.toml"),
    },
    Preset {
        name: "ship-step",
        toml: include_str!("../presets/ship-step.toml"),
    },
    Preset {
        name: "ship-sine",
        toml: include_str!("../presets/ship-sine.toml"),
    },
    Preset {
        name: "ship-sine-delay-noise",
        toml: include_str!("../presets/ship-sine-delay-noise.toml"),
    },
    Preset {
        name: "rover",
        toml: include_str!("../presets/rover.toml"),
    },
    Preset {
        name: "fixed-arm",
        toml: include_str!("../presets/fixed-arm.toml"),
    },
];

/// Every built-in network scenario (Fig 6.4, Fig 7.2, Fig 7.3, Fig 7.4).
pub const NETWORK_PRESETS: &[Preset] = &[
    Preset {
        name: "net-sync",
        toml: include_str!("../presets/net-sync.toml"),
    },
    Preset {
        name: "net-consensus",
        toml: include_str!("../presets/net-consensus.toml"),
    },
    Preset {
        name: "net-leader-const",
        toml: include_str!("../presets/net-leader-const.toml"),
    },
    Preset {
        name: "net-leader-sine",
        toml: include_str!("../presets/net-leader-sine.toml"),
    },
];

/// The preset of that name, single-robot or network.
pub fn find(name: &str) -> Option<&'static Preset> {
    all().find(|p| p.name == name)
}

/// Every preset: the single-robot ones, then the network ones.
pub fn all() -> impl Iterator<Item = &'static Preset> {
    PRESETS.iter().chain(NETWORK_PRESETS)
}

/// The preset name closest to `name` (edit distance at most a third of its length, at least
/// 2), for a "did you mean" hint; `None` when no name is that close.
pub fn closest(name: &str) -> Option<&'static str> {
    let limit = (name.chars().count() / 3).max(2);
    all()
        .map(|p| (edit_distance(name, p.name), p.name))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, n)| n)
}

/// Levenshtein distance between two strings, in characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = (above + 1)
                .min(row[j] + 1)
                .min(diagonal + usize::from(ca != *cb));
            diagonal = above;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_misspelt_preset_name_finds_the_intended_one() {
        assert_eq!(closest("ship-sin"), Some("ship-sine"));
        assert_eq!(closest("net-concensus"), Some("net-consensus"));
        assert_eq!(closest("fixedarm"), Some("fixed-arm"));
        assert_eq!(closest("my-own-scenario.toml"), None);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
    }
}

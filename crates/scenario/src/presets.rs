//! Built-in scenarios, compiled into the binary as TOML text (so `lacs scenario show` prints
//! exactly what `lacs run` accepts).

/// A built-in scenario.
#[derive(Debug, Clone, Copy)]
pub struct Preset {
    /// Name used on the command line.
    pub name: &'static str,
    /// The TOML text.
    pub toml: &'static str,
}

/// Every built-in scenario.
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

/// The preset of that name.
pub fn find(name: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name)
}

//! The `Effects` key: which terms of the lighting a scene calls for.
//!
//! One bit per effect. The renderer derives from a key, and from nothing
//! else, the shader defines, the bind group layout and the passes, and
//! caches one pipeline per key (like Bevy's `MeshPipelineKey`).

use std::fmt;

#[derive(Clone, Copy, PartialEq, Eq, Hash, Default, PartialOrd, Ord)]
pub struct Effects(u32);

macro_rules! effects {
    ($($(#[$doc:meta])* $name:ident = $bit:expr, $word:literal;)*) => {
        impl Effects {
            $($(#[$doc])* pub const $name: Effects = Effects(1 << $bit);)*
            /// Every effect with its CLI/shader name, in bit order.
            pub const ALL: &'static [(Effects, &'static str)] = &[$((Effects::$name, $word)),*];
        }
    };
}

effects! {
    /// I_a k_a.
    AMBIENT = 0, "ambient";
    /// Σ f_att I_i k_d (N·L).
    DIFFUSE = 1, "diffuse";
    /// Σ f_att I_i k_s (R·V)^m.
    SPECULAR = 2, "specular";
    /// Use Blinn–Phong (N·H)^m instead of (R·V)^m for the specular term.
    BLINN = 3, "blinn";
    /// k_d E_L(N)/π from the SH irradiance of the probe.
    SH_IRRADIANCE = 4, "sh";
    /// k_d E(N)/π from the brute-force irradiance map.
    EXACT_IRRADIANCE = 5, "exact";
    /// |E_L − E| / E as a heat map (needs both irradiances).
    ERROR_VIEW = 6, "error";
    /// Mirror reflection of the probe (Blinn–Newell / Miller–Hoffman).
    REFLECTION = 7, "reflection";
    /// Blinn 1978: normals perturbed by the gradient of a height map.
    BUMP = 8, "bump";
    /// The probe drawn behind the object.
    BACKGROUND = 9, "background";
    /// The radiance view: the background and the reflections show the
    /// order-L reconstruction L_L(ω) = Σ_{l≤L} L_lm Y_lm(ω) of the probe (not
    /// convolved, clamped at 0 for display) instead of the probe itself.
    RADIANCE = 10, "radiance";
    /// The split view: exact on the left of a divider, SH on the right
    /// (irradiance on the object; with `radiance`, the probe against its
    /// reconstruction behind it; with `error`, the error on the right).
    SPLIT = 11, "split";
}

impl Effects {
    pub const NONE: Effects = Effects(0);

    pub const fn bits(self) -> u32 {
        self.0
    }

    pub const fn from_bits(bits: u32) -> Effects {
        Effects(bits & ((1 << Effects::ALL.len()) - 1))
    }

    pub const fn contains(self, other: Effects) -> bool {
        self.0 & other.0 == other.0
    }

    pub const fn intersects(self, other: Effects) -> bool {
        self.0 & other.0 != 0
    }

    pub fn set(&mut self, other: Effects, on: bool) {
        if on {
            self.0 |= other.0;
        } else {
            self.0 &= !other.0;
        }
    }

    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// Names of the effects that are on, in bit order.
    pub fn names(self) -> Vec<&'static str> {
        Effects::ALL.iter().filter(|(e, _)| self.contains(*e)).map(|(_, n)| *n).collect()
    }

    /// Parses a comma-separated list such as `ambient,diffuse,sh`.
    pub fn parse(list: &str) -> Result<Effects, String> {
        let mut out = Effects::NONE;
        for word in list.split(',').map(str::trim).filter(|w| !w.is_empty()) {
            let (e, _) = Effects::ALL.iter().find(|(_, n)| *n == word).ok_or_else(|| {
                let known: Vec<&str> = Effects::ALL.iter().map(|(_, n)| *n).collect();
                format!("unknown effect '{word}' (known: {})", known.join(", "))
            })?;
            out |= *e;
        }
        Ok(out)
    }

    /// Shader `#ifdef` names of this key: `EFFECT_AMBIENT`, `EFFECT_SH`, … (`EFFECT_` + the upper-cased name).
    pub fn defines(self) -> Vec<String> {
        self.names().iter().map(|n| format!("EFFECT_{}", n.to_ascii_uppercase())).collect()
    }
}

impl std::ops::BitOr for Effects {
    type Output = Effects;
    fn bitor(self, rhs: Effects) -> Effects {
        Effects(self.0 | rhs.0)
    }
}

impl std::ops::BitOrAssign for Effects {
    fn bitor_assign(&mut self, rhs: Effects) {
        self.0 |= rhs.0;
    }
}

impl fmt::Debug for Effects {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Effects({})", self.names().join("|"))
    }
}

impl fmt::Display for Effects {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_empty() { f.write_str("none") } else { f.write_str(&self.names().join(",")) }
    }
}

//! Lighting changed as coefficients: the coefficient sliders of a
//! coefficient-only probe (the paper's lighting-design use: move L_lm,
//! watch the lighting follow) and the blend between two probes (the games
//! slide's object moving from one probe to the next). The arithmetic is
//! `sh::blend`; this file only keeps which probe and which values.

use super::{Model, ProbeState};
use crate::sh::{self, Coefficients};

/// Highest band the coefficient sliders edit (the paper's nine numbers).
pub const EDITABLE_ORDER: usize = 2;

/// Which colour channels a coefficient slider moves: all three together
/// (the slider is the luminance, the channel mean, and the colour is kept)
/// or one of R, G, B alone (the slider is that channel's L_lm).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Deserialize)]
pub enum Channel {
    #[default]
    #[serde(rename = "all", alias = "All", alias = "ALL")]
    All,
    #[serde(alias = "r")]
    R,
    #[serde(alias = "g")]
    G,
    #[serde(alias = "b")]
    B,
}

impl Channel {
    /// Every choice, in the order the panel shows them.
    pub const ALL: [Channel; 4] = [Channel::All, Channel::R, Channel::G, Channel::B];

    /// The name the panel and lesson files use: "all", "R", "G", "B".
    pub fn name(self) -> &'static str {
        match self {
            Channel::All => "all",
            Channel::R => "R",
            Channel::G => "G",
            Channel::B => "B",
        }
    }

    /// Reads a name as a lesson file does (serde's names: all, R, G, B,
    /// either case).
    pub fn from_name(name: &str) -> Option<Channel> {
        use serde::Deserialize;
        use serde::de::IntoDeserializer;
        let name: serde::de::value::StrDeserializer<'_, serde::de::value::Error> = name.trim().into_deserializer();
        Channel::deserialize(name).ok()
    }

    /// The names, for messages.
    pub fn names() -> String {
        Channel::ALL.map(Channel::name).join(", ")
    }

    /// The RGB index this channel edits alone (None for all three).
    pub fn index(self) -> Option<usize> {
        match self {
            Channel::All => None,
            Channel::R => Some(0),
            Channel::G => Some(1),
            Channel::B => Some(2),
        }
    }

    /// What a slider on this channel shows for the coefficient `c`: the
    /// channel's value, or the mean of the three.
    pub fn value_of(self, c: [f64; 3]) -> f64 {
        match self.index() {
            Some(i) => c[i],
            None => (c[0] + c[1] + c[2]) / 3.0,
        }
    }
}

/// The second probe of a blend: its name and radiance coefficients.
#[derive(Clone, Debug, PartialEq)]
pub struct BlendProbe {
    pub name: String,
    pub radiance: Coefficients,
    /// A new number for every probe chosen (memos key on it).
    pub id: u64,
}

impl Model {
    /// Sets L_lm of the shown coefficient table: with [`Channel::All`] to
    /// luminance `value` (the channel mean), keeping its colour (a grey one
    /// when the mean is 0); with one channel, that channel's L_lm to `value`
    /// and the other two untouched. Only a coefficient-only probe has
    /// sliders: anything else is refused with a message.
    pub(super) fn edit_coefficient(&mut self, l: usize, m: i32, channel: Channel, value: f64) {
        if !self.state.coefficients_only {
            self.note(format!("{}: coefficient sliders need a coefficient preset", self.state.probe.name));
            return;
        }
        if l > EDITABLE_ORDER || m.unsigned_abs() as usize > l || !value.is_finite() {
            self.note(format!("coefficient L_{l},{m} = {value}: only l ≤ {EDITABLE_ORDER}, |m| ≤ l, finite"));
            return;
        }
        let original = self.state.probe.name.clone();
        let edited_from = self.edited.get_or_insert_with(|| (original, self.state.radiance.clone()));
        let name = format!("{} (edited)", edited_from.0);
        let mut radiance = self.state.radiance.clone();
        // k = l(l+1) + m, the one index convention.
        let k = (l * (l + 1)) as i64 + i64::from(m);
        // The colour a luminance edit keeps: the coefficient's own, or where
        // a drag passed through 0 (which leaves no colour), the table's
        // before the first edit; grey when both are 0.
        let unedited = edited_from.1.get(k as usize).copied();
        let Some(c) = radiance.get_mut(k as usize) else { return };
        match channel.index() {
            Some(i) => c[i] = value,
            None => {
                let colour = |c: [f64; 3]| {
                    let mean = (c[0] + c[1] + c[2]) / 3.0;
                    (mean.abs() > 1e-12).then(|| c.map(|v| v / mean))
                };
                let colour = colour(*c).or_else(|| unedited.and_then(colour)).unwrap_or([1.0; 3]);
                *c = colour.map(|v| v * value);
            }
        }
        self.replace_coefficients(&name, &radiance);
    }

    /// What the slider of L_lm on `channel` shows now (0 outside the table).
    pub fn coefficient(&self, l: usize, m: i32, channel: Channel) -> f64 {
        let k = (l * (l + 1)) as i64 + i64::from(m);
        let c = usize::try_from(k).ok().and_then(|k| self.state.radiance.get(k)).copied().unwrap_or([0.0; 3]);
        channel.value_of(c)
    }

    /// The table as it was before the first slider moved.
    pub(super) fn reset_coefficients(&mut self) {
        if let Some((name, radiance)) = self.edited.take() {
            self.replace_coefficients(&name, &radiance);
        }
    }

    /// Shows a coefficient table in place of the shown one, keeping the
    /// exposure and the effects (a slider drag must not re-meter the picture).
    fn replace_coefficients(&mut self, name: &str, radiance: &[[f64; 3]]) {
        self.state = ProbeState::from_coefficients(name, radiance);
        self.probe_id += 1;
        self.refresh();
    }

    /// The table before any slider moved, if one did.
    pub fn edited_from(&self) -> Option<&str> {
        self.edited.as_ref().map(|(n, _)| n.as_str())
    }

    /// Chooses the blend's second probe by name (None: no blend). Paper
    /// presets, the generated sun, the default probe and probes opened
    /// before are at hand; natively a bundled probe is decoded and projected
    /// here (about a tenth of a second); in the browser, other bundled probes
    /// must be opened once first.
    pub(super) fn set_blend_probe(&mut self, name: Option<&str>) {
        let Some(name) = name else {
            self.blend = None;
            return;
        };
        if self.blend.as_ref().is_some_and(|b| b.name == name) {
            return;
        }
        let radiance = if self.state.probe.name == name {
            Some(self.state.radiance.clone())
        } else if let Some(s) = self.remembered.iter().find(|s| s.probe.name == name) {
            Some(s.radiance.clone())
        } else if let Some((n, c)) = crate::assets::PAPER_PRESETS.iter().find(|(n, _)| *n == name) {
            Some(ProbeState::from_coefficients(n, c).radiance)
        } else if name == super::SUN_PROBE_NAME {
            Some(ProbeState::new(super::sun_probe()).radiance)
        } else if name == crate::assets::DEFAULT_PROBE_NAME {
            Some(ProbeState::new(crate::assets::default_probe()).radiance)
        } else {
            self.load_blend_probe(name)
        };
        match radiance {
            Some(radiance) => {
                self.blend_ids += 1;
                self.blend = Some(BlendProbe { name: name.to_string(), radiance, id: self.blend_ids });
            }
            None => self.note(format!("{name}: cannot blend with it here (open it once first)")),
        }
    }

    /// A bundled probe's coefficients for the blend (none in the browser,
    /// whose page fetches probes: there the blend menu offers none).
    fn load_blend_probe(&mut self, name: &str) -> Option<Coefficients> {
        let bytes = crate::assets::bundled_probe(name)?;
        match super::jobs::load(name, bytes, &|_| {}) {
            Ok(state) => {
                let radiance = state.radiance.clone();
                self.remember_probe(&state);
                Some(radiance)
            }
            Err(e) => {
                self.errors.push(e.to_string());
                None
            }
        }
    }

    /// The blend's second probe, if one is chosen.
    pub fn blend_probe(&self) -> Option<&BlendProbe> {
        self.blend.as_ref()
    }

    /// The radiance the scene is lit by before the probe rotation: the
    /// shown probe's, or (1 − t)·L_A + t·L_B while a blend is chosen.
    pub fn blended_radiance(&self) -> Coefficients {
        match &self.blend {
            Some(b) => sh::blend(&self.state.radiance, &b.radiance, f64::from(self.blend_t)),
            None => self.state.radiance.clone(),
        }
    }

    /// What the blend changes, for memo keys: (blend probe id, t's bits).
    pub(super) fn blend_key(&self) -> Option<(u64, u32)> {
        self.blend.as_ref().map(|b| (b.id, self.blend_t.to_bits()))
    }
}

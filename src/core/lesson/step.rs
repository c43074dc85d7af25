//! A lesson's steps and questions: what a step sets (the same
//! [`Setting`]s the controls apply) and what it checks on the live
//! measurements, parsed from the `[[step]]` and `[[question]]` tables.

use super::{Control, SetFile, Vocabulary};
use crate::model::edit::Channel;
use crate::model::{LightChange, Setting, measurements};
use crate::scene::{Effects, LightKind, MAX_ORDER, MeshKind};
use crate::sh::WindowKind;

/// How a check compares a measurement with a number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Op {
    Less,
    LessOrEqual,
    Greater,
    GreaterOrEqual,
    /// Within the tolerance given.
    About(f64),
}

/// How a check compares a measurement with the step before.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Trend {
    Changes,
    Unchanged,
    Increases,
    Decreases,
}

/// What a check asks of its measurement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Claim {
    Compare(Op, f64),
    Relative(Trend),
}

/// One `expect` entry, parsed: a measurement name and a claim about it.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// As written (for the report).
    pub text: String,
    pub name: String,
    pub claim: Claim,
}

impl Check {
    /// Parses `NAME OP NUMBER [+- TOL]` or `NAME changes|unchanged|increases|decreases`.
    pub fn parse(text: &str) -> Result<Check, String> {
        let words: Vec<&str> = text.split_whitespace().collect();
        let name = words.first().copied().unwrap_or_default();
        let list = measurements::kind(name)
            .ok_or_else(|| format!("'{text}': unknown measurement '{name}' ({})", measurements::names()))?;
        let claim = match words.as_slice() {
            [_, "changes"] => Claim::Relative(Trend::Changes),
            [_, "unchanged"] => Claim::Relative(Trend::Unchanged),
            [_, "increases"] => Claim::Relative(Trend::Increases),
            [_, "decreases"] => Claim::Relative(Trend::Decreases),
            [_, op, number, rest @ ..] => {
                let value = parse_number(number).ok_or_else(|| format!("'{text}': '{number}' is not a number"))?;
                let op = match (*op, rest) {
                    ("<", []) => Op::Less,
                    ("<=", []) => Op::LessOrEqual,
                    (">", []) => Op::Greater,
                    (">=", []) => Op::GreaterOrEqual,
                    ("~=", [pm, tol]) if *pm == "+-" || *pm == "±" => {
                        let tol = parse_number(tol)
                            .filter(|t| *t >= 0.0)
                            .ok_or_else(|| format!("'{text}': tolerance '{tol}' is not a number ≥ 0"))?;
                        Op::About(tol)
                    }
                    ("~=", _) => return Err(format!("'{text}': ~= needs a tolerance: '{name} ~= {number} +- TOL'")),
                    _ => {
                        return Err(format!(
                            "'{text}': expected NAME <|<=|>|>= NUMBER, NAME ~= NUMBER +- TOL or NAME changes|unchanged|increases|decreases"
                        ));
                    }
                };
                Claim::Compare(op, value)
            }
            _ => {
                return Err(format!("'{text}': expected NAME OP NUMBER or NAME changes|unchanged|increases|decreases"));
            }
        };
        let ordered = matches!(claim, Claim::Compare(..) | Claim::Relative(Trend::Increases | Trend::Decreases));
        if list && ordered {
            return Err(format!("'{text}': {name} is a list: only 'changes' or 'unchanged' apply to it"));
        }
        Ok(Check { text: text.to_string(), name: name.to_string(), claim })
    }
}

fn parse_number(s: &str) -> Option<f64> {
    s.parse::<f64>().ok().filter(|v| !v.is_nan())
}

/// One thing the student does, and what must then be true.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// What the panel shows.
    pub say: String,
    /// The control moves, in order.
    pub set: Vec<Setting>,
    /// The control sections those moves need.
    pub needs: Vec<Control>,
    pub expect: Vec<Check>,
    /// Line of its `[[step]]` in the file.
    pub line: usize,
}

impl Step {
    /// Performs this step as its step button does: each control move through
    /// [`crate::model::Model::apply`], each followed by every computation
    /// it starts (natively: loads on worker threads) and those `needs`
    /// asks for. Fails when a probe the step names did not load.
    pub fn perform(&self, model: &mut crate::model::Model, needs: crate::model::Needs) -> Result<(), String> {
        let seen = model.messages.len();
        for setting in &self.set {
            model.apply(setting);
            model.settle(needs, super::SETTLE_SECONDS)?;
            if let crate::model::Setting::Probe(name) = setting
                && model.probe().probe.name != *name
            {
                let why = model.messages.get(seen..).map(|m| m.join("; ")).unwrap_or_default();
                return Err(format!("probe '{name}' did not load: {why}"));
            }
        }
        Ok(())
    }
}

/// A prediction the student types in, checked against a live measurement.
#[derive(Clone, Debug, PartialEq)]
pub struct Question {
    pub ask: String,
    /// A number measurement's name.
    pub answer: String,
    /// Largest accepted |typed − measured|.
    pub tolerance: f64,
    pub line: usize,
}

impl Question {
    /// Whether `typed` answers it, given the measured value.
    pub fn accepts(&self, typed: f64, measured: f64) -> bool {
        (typed - measured).abs() <= self.tolerance
    }
}

/// A step's `set` table as control moves (in a fixed order: probe first,
/// then what it shows), with the control sections they need.
pub(super) fn settings(s: &SetFile, known: &Vocabulary) -> Result<(Vec<Setting>, Vec<Control>), String> {
    let mut set = Vec::new();
    let mut needs = Vec::new();
    let need = |c: Control, needs: &mut Vec<Control>| {
        if !needs.contains(&c) {
            needs.push(c);
        }
    };
    if let Some(p) = &s.probe {
        if !known.probes.contains(&p.as_str()) {
            return Err(format!("set.probe: unknown probe '{p}' ({})", known.probes.join(", ")));
        }
        set.push(Setting::Probe(p.clone()));
        need(Control::Probe, &mut needs);
    }
    if let Some(m) = &s.mesh {
        let mesh =
            MeshKind::from_name(m).ok_or_else(|| format!("set.mesh: unknown mesh '{m}' ({})", MeshKind::names()))?;
        set.push(Setting::Mesh(mesh));
        need(Control::Mesh, &mut needs);
    }
    if let Some(e) = &s.effects {
        set.push(Setting::Effects(Effects::parse(&e.join(",")).map_err(|m| format!("set.effects: {m}"))?));
        need(Control::Effects, &mut needs);
    }
    for (list, on, key) in [(&s.on, true, "on"), (&s.off, false, "off")] {
        for name in list {
            let e = Effects::parse(name).map_err(|m| format!("set.{key}: {m}"))?;
            set.push(Setting::Effect(e, on));
            need(Control::Effects, &mut needs);
        }
    }
    if let Some(o) = s.order {
        if o > MAX_ORDER {
            return Err(format!("set.order: {o} is above {MAX_ORDER}"));
        }
        set.push(Setting::Order(o));
        need(Control::Sh, &mut needs);
    }
    if let Some(w) = &s.window {
        let kind = WindowKind::from_name(w)
            .ok_or_else(|| format!("set.window: unknown window '{w}' ({})", WindowKind::names()))?;
        set.push(Setting::Window(kind));
        need(Control::Sh, &mut needs);
    }
    for (value, make) in
        [(s.rotation, Setting::Rotation as fn(f32) -> Setting), (s.exposure, Setting::Exposure as fn(f32) -> Setting)]
    {
        if let Some(v) = value {
            if !v.is_finite() {
                return Err(format!("set: {v} is not a finite number"));
            }
            set.push(make(v));
            need(Control::Sh, &mut needs);
        }
    }
    if let Some(on) = s.spin {
        set.push(Setting::Spin(on));
        need(Control::Sh, &mut needs);
    }
    if let Some(m) = &s.material {
        set.push(Setting::Material { ka: m.ka, kd: m.kd, ks: m.ks, m: m.m });
        need(Control::Material, &mut needs);
    }
    if let Some(b) = s.bump {
        set.push(Setting::Bump(b));
        need(Control::Material, &mut needs);
    }
    if s.add_light {
        set.push(Setting::AddLight);
        need(Control::Lights, &mut needs);
    }
    if let Some(l) = &s.light {
        if l.index == 0 || l.index > crate::scene::MAX_LIGHTS {
            return Err(format!("set.light.index: {} is outside 1..{}", l.index, crate::scene::MAX_LIGHTS));
        }
        let kind = match l.kind.as_deref() {
            None => None,
            Some("point") => Some(LightKind::Point),
            Some("directional") => Some(LightKind::Directional),
            Some(k) => return Err(format!("set.light.kind: unknown kind '{k}' (point, directional)")),
        };
        set.push(Setting::Light(LightChange {
            index: l.index - 1,
            kind,
            enabled: l.on,
            color: l.color,
            intensity: l.intensity,
            attenuation: l.attenuation,
            position: l.position,
        }));
        need(Control::Lights, &mut needs);
    }
    if let Some(c) = s.camera {
        // Dragging in the viewport: no control section needed.
        set.push(Setting::Camera(c));
    }
    if let Some(x) = s.split {
        if !(0.0..=1.0).contains(&x) {
            return Err(format!("set.split: {x} is outside 0..1"));
        }
        set.push(Setting::Split(x));
        need(Control::Effects, &mut needs);
    }
    if s.reset_coefficients {
        set.push(Setting::ResetCoefficients);
        need(Control::Probe, &mut needs);
    }
    if let Some(c) = &s.coefficient {
        let editable = crate::model::EDITABLE_ORDER;
        if c.l > editable || c.m.unsigned_abs() as usize > c.l || !c.value.is_finite() {
            return Err(format!(
                "set.coefficient: L_{},{} = {} (l ≤ {editable}, |m| ≤ l, a finite value)",
                c.l, c.m, c.value
            ));
        }
        let channel = match &c.channel {
            None => Channel::All,
            Some(name) => Channel::from_name(name)
                .ok_or_else(|| format!("set.coefficient.channel: unknown channel '{name}' ({})", Channel::names()))?,
        };
        set.push(Setting::Coefficient { l: c.l, m: c.m, channel, value: c.value });
        need(Control::Probe, &mut needs);
    }
    if let Some(p) = &s.blend_probe {
        if !p.is_empty() && !known.probes.contains(&p.as_str()) {
            return Err(format!("set.blend_probe: unknown probe '{p}' ({})", known.probes.join(", ")));
        }
        set.push(Setting::BlendProbe((!p.is_empty()).then(|| p.clone())));
        need(Control::Probe, &mut needs);
    }
    if let Some(t) = s.blend {
        if !(0.0..=1.0).contains(&t) {
            return Err(format!("set.blend: {t} is outside 0..1"));
        }
        set.push(Setting::Blend(t));
        need(Control::Probe, &mut needs);
    }
    Ok((set, needs))
}

//! Values derived from the probe, the order and the window, computed once
//! per change and not once per frame.
//!
//! A [`Memo`] holds one value with the key it was made for (what it
//! depends on: probe id, order, window, …) and counts how often it had to
//! compute. A frame that changes nothing asks every memo again and gets a
//! hit: the idle-frame test holds each counter at one over many frames.

use super::ProbeId;
use crate::reference::ErrorMetrics;
use crate::sh::{Window, WindowKind};

/// One memoised value and the key it was computed for.
#[derive(Debug)]
pub struct Memo<K, V> {
    slot: Option<(K, V)>,
    computed: usize,
}

impl<K, V> Default for Memo<K, V> {
    fn default() -> Self {
        Memo { slot: None, computed: 0 }
    }
}

impl<K: PartialEq, V> Memo<K, V> {
    /// The value for `key`, computing it with `make` only when the key
    /// changed since the last call.
    pub fn get(&mut self, key: K, make: impl FnOnce() -> V) -> &V {
        if self.slot.as_ref().is_none_or(|(k, _)| *k != key) {
            self.computed += 1;
            self.slot = Some((key, make()));
        }
        &self.slot.as_ref().expect("just filled").1
    }

    /// Like [`Memo::get`], for values that need `&mut` (textures, running sums).
    pub fn get_mut(&mut self, key: K, make: impl FnOnce() -> V) -> &mut V {
        if self.slot.as_ref().is_none_or(|(k, _)| *k != key) {
            self.computed += 1;
            self.slot = Some((key, make()));
        }
        &mut self.slot.as_mut().expect("just filled").1
    }

    /// The value last computed, whatever its key.
    pub fn last(&self) -> Option<&V> {
        self.slot.as_ref().map(|(_, v)| v)
    }

    /// Whether the value held was made for `key`.
    pub fn holds(&self, key: &K) -> bool {
        self.slot.as_ref().is_some_and(|(k, _)| k == key)
    }

    /// Forgets the value: the next [`Memo::get`] computes again.
    pub fn clear(&mut self) {
        self.slot = None;
    }

    /// How many times a value was computed (the hit counter's misses).
    pub fn computed(&self) -> usize {
        self.computed
    }
}

/// What the status line and the viewport read every frame.
#[derive(Debug, Default)]
pub struct Derived {
    /// (order, window choice, probe) → the window as used: the auto window
    /// bisects, so it is resolved once per change.
    pub window: Memo<(usize, WindowKind, ProbeId), Window>,
    /// (probe, order, window, exact known) → error against the exact map.
    pub error: Memo<(ProbeId, usize, Window, bool), Option<ErrorMetrics>>,
    /// (probe, order, window) → the lowest E_L per channel (ringing).
    pub min_irradiance: Memo<(ProbeId, usize, Window), [f64; 3]>,
}

impl Derived {
    /// (name, times computed) of every memo, for tests and the curious.
    pub fn counters(&self) -> Vec<(&'static str, usize)> {
        vec![
            ("window", self.window.computed()),
            ("error", self.error.computed()),
            ("min irradiance", self.min_irradiance.computed()),
        ]
    }
}

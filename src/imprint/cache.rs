//! Process-wide memo of box sizings and template meshes. A body-in-white repeats a handful
//! of bolt sizes thousands of times; sizing a box and building its template are pure
//! functions of (radius, washer control, Eg, forced template), so each is computed once and
//! reused by every face on every thread. The answer never depends on what is cached, so
//! meshes stay bit for bit the same whatever ran before.
//!
//! Radii are quantized to 1e-9 Eg first: circle fits of one bolt size differ in the last
//! bits, which would defeat the memo; the hole nodes then lie on the quantized circle, within
//! the 1e-9 Eg the invariant checker allows.

use super::sizing::{size_box, Sizing};
use crate::error::Result;
use crate::template::{build, BoxSpec, HoleSpec, TemplateChoice, TemplateMesh, WasherSpec};
use glam::DVec2;
use std::collections::BTreeMap;
use std::sync::Mutex;

/// Beyond this many entries a memo starts afresh (a bound on memory, not a policy).
const MAX_ENTRIES: usize = 4096;

type WasherKey = (u32, u32, u64);

fn washer_key(w: &WasherSpec) -> WasherKey {
    (w.elements, w.layers, w.thickness.to_bits())
}

/// The radius a template is built for: `radius` rounded to a multiple of 1e-9 Eg.
pub fn quantize_radius(radius: f64, element_size: f64) -> f64 {
    let q = 1e-9 * element_size;
    let r = (radius / q).round() * q;
    if r.is_finite() && r > 0.0 {
        r
    } else {
        radius
    }
}

type SizingKey = (u64, WasherKey, u64, Option<String>);
type TemplateKey = (u64, u64, WasherKey, String);

static SIZINGS: Mutex<BTreeMap<SizingKey, std::result::Result<Sizing, String>>> =
    Mutex::new(BTreeMap::new());
static TEMPLATES: Mutex<BTreeMap<TemplateKey, TemplateMesh>> = Mutex::new(BTreeMap::new());

fn remember<K: Ord, V: Clone>(map: &Mutex<BTreeMap<K, V>>, key: K, make: impl FnOnce() -> V) -> V {
    if let Some(v) = map.lock().unwrap_or_else(|p| p.into_inner()).get(&key) {
        return v.clone();
    }
    // Computed outside the lock: two threads may both compute it, with equal results.
    let v = make();
    let mut m = map.lock().unwrap_or_else(|p| p.into_inner());
    if m.len() >= MAX_ENTRIES {
        m.clear();
    }
    m.entry(key).or_insert(v).clone()
}

/// `size_box`, remembered.
pub fn sizing(
    radius: f64,
    washer: &WasherSpec,
    element_size: f64,
    forced: Option<&TemplateChoice>,
) -> std::result::Result<Sizing, String> {
    let key = (
        radius.to_bits(),
        washer_key(washer),
        element_size.to_bits(),
        forced.map(|c| c.name()),
    );
    remember(&SIZINGS, key, || {
        size_box(radius, washer, element_size, forced)
    })
}

/// The template of `choice` for a box of `side` around a centred hole of `radius`, built at
/// the origin with side 0 along u, remembered.
pub fn template_at_origin(
    radius: f64,
    side: f64,
    washer: &WasherSpec,
    choice: &TemplateChoice,
) -> Result<TemplateMesh> {
    let key = (
        radius.to_bits(),
        side.to_bits(),
        washer_key(washer),
        choice.name(),
    );
    if let Some(t) = TEMPLATES
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .get(&key)
    {
        return Ok(t.clone());
    }
    let bx = BoxSpec {
        center: DVec2::ZERO,
        side,
        angle: 0.0,
    };
    let hole = HoleSpec {
        center: DVec2::ZERO,
        radius,
    };
    let t = build(&bx, &hole, washer, choice)?;
    Ok(remember(&TEMPLATES, key, || t))
}

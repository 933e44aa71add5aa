//! The typed, scoped key–value store nodes share.
//!
//! Scoping follows BehaviorTree.CPP 4: every SubTree instance gets its own scope whose parent
//! is the caller's. A key is looked up in the scope, then through the scope's explicit
//! remapping (`param="{outer}"`), then — with `_autoremap` and for keys not starting with
//! `_` — under the same name in the parent. `@key` always means the root scope. Entries
//! created through a remapped or auto-remapped key are created in the parent.

use std::collections::{BTreeMap, HashMap};
use std::time::Duration;

use crate::port::PortType;
use crate::value::Value;

/// Identifies one scope of a [`Blackboard`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ScopeId(pub(crate) u32);

impl ScopeId {
    /// The root scope (the main tree's).
    pub const ROOT: ScopeId = ScopeId(0);

    fn index(self) -> usize {
        self.0 as usize
    }
}

/// Who wrote an entry, and when.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct WriteStamp {
    /// The tick number of the write (0 before the first tick).
    pub tick: u64,
    /// The uid of the node that wrote it; `None` for writes from outside the tree.
    pub writer: Option<u32>,
    /// Simulated time of the write.
    pub time: Duration,
}

/// One blackboard entry: its value (absent until first written), its declared type, and the
/// bookkeeping the inspector and `SkipUnlessUpdated` need.
#[derive(Debug, Clone)]
pub struct Entry {
    value: Option<Value>,
    ty: Option<PortType>,
    sequence: u64,
    stamp: WriteStamp,
}

impl Entry {
    /// The value, if the entry was ever written.
    pub fn value(&self) -> Option<&Value> {
        self.value.as_ref()
    }
    /// The declared type, if a typed port declared the entry.
    pub fn declared_type(&self) -> Option<&PortType> {
        self.ty.as_ref()
    }
    /// The type name shown in traces: the value's, else the declared one, else `any`.
    pub fn type_name(&self) -> &str {
        match (&self.value, &self.ty) {
            (Some(v), None) => v.type_name(),
            (_, Some(t)) if !t.is_any() => t.name(),
            (Some(v), _) => v.type_name(),
            _ => "any",
        }
    }
    /// Increments at every write (BehaviorTree.CPP's `sequence_id`).
    pub fn sequence(&self) -> u64 {
        self.sequence
    }
    /// The last write's tick, writer and time.
    pub fn stamp(&self) -> WriteStamp {
        self.stamp
    }
}

/// A blackboard operation that cannot be carried out.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BlackboardError {
    /// A write whose value does not fit the entry's type.
    #[error(
        "blackboard entry `{key}` has type `{expected}`; cannot store {found} `{value}`: {reason}"
    )]
    TypeMismatch {
        /// The key as written.
        key: String,
        /// The entry's type.
        expected: String,
        /// The written value's type.
        found: String,
        /// The written value.
        value: String,
        /// Why it does not convert.
        reason: String,
    },
    /// Two ports of different types declared the same entry.
    #[error(
        "blackboard entry `{key}` was declared with type `{first}` and later with type `{second}`"
    )]
    TypeConflict {
        /// The key.
        key: String,
        /// The type it had.
        first: String,
        /// The type a later port declared.
        second: String,
    },
}

/// How a SubTree scope is wired to its parent.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct ScopeSpec {
    /// The SubTree node's path; identifies the scope across hot reloads.
    pub path: String,
    /// The caller's scope.
    pub parent: Option<ScopeId>,
    /// Inner key → outer key (`param="{outer}"`).
    pub remap: HashMap<String, String>,
    /// `_autoremap="true"`.
    pub autoremap: bool,
}

#[derive(Debug, Clone)]
struct Scope {
    spec: ScopeSpec,
    entries: BTreeMap<String, Entry>,
}

/// The blackboard: a tree of scopes holding typed entries.
#[derive(Debug, Clone)]
pub struct Blackboard {
    scopes: Vec<Scope>,
}

impl Default for Blackboard {
    fn default() -> Self {
        Self::new()
    }
}

fn is_private(key: &str) -> bool {
    key.starts_with('_')
}

impl Blackboard {
    /// A blackboard with only the root scope.
    pub fn new() -> Self {
        Blackboard {
            scopes: vec![Scope {
                spec: ScopeSpec::default(),
                entries: BTreeMap::new(),
            }],
        }
    }

    /// Replaces every non-root scope by `specs` (index `i` becomes `ScopeId(i + 1)`), keeping
    /// the entries of scopes whose path is unchanged: what a hot reload needs.
    pub fn install_scopes(&mut self, specs: &[ScopeSpec]) {
        let mut old: HashMap<String, BTreeMap<String, Entry>> = self
            .scopes
            .drain(1..)
            .map(|s| (s.spec.path, s.entries))
            .collect();
        for spec in specs {
            let entries = old.remove(&spec.path).unwrap_or_default();
            self.scopes.push(Scope {
                spec: spec.clone(),
                entries,
            });
        }
    }

    /// Adds one scope below `parent`.
    pub fn add_scope(&mut self, spec: ScopeSpec) -> ScopeId {
        self.scopes.push(Scope {
            spec,
            entries: BTreeMap::new(),
        });
        ScopeId((self.scopes.len() - 1) as u32)
    }

    /// The number of scopes, root included.
    pub fn scope_count(&self) -> usize {
        self.scopes.len()
    }

    /// The path of a scope's SubTree node (empty for the root).
    pub fn scope_path(&self, scope: ScopeId) -> &str {
        self.scopes
            .get(scope.index())
            .map(|s| s.spec.path.as_str())
            .unwrap_or("")
    }

    fn scope(&self, id: ScopeId) -> Option<&Scope> {
        self.scopes.get(id.index())
    }

    /// Where the existing entry for `key` seen from `scope` lives, if anywhere.
    pub fn locate(&self, scope: ScopeId, key: &str) -> Option<(ScopeId, String)> {
        if let Some(rest) = key.strip_prefix('@') {
            return self
                .scope(ScopeId::ROOT)?
                .entries
                .contains_key(rest)
                .then(|| (ScopeId::ROOT, rest.to_string()));
        }
        let mut id = scope;
        let mut k = key.to_string();
        // Bounded by the number of scopes: each step moves to a strict ancestor.
        for _ in 0..self.scopes.len() {
            let s = self.scope(id)?;
            if s.entries.contains_key(&k) {
                return Some((id, k));
            }
            let parent = s.spec.parent?;
            if let Some(outer) = s.spec.remap.get(&k) {
                if outer.starts_with('@') {
                    // A remap to `{@key}` names the root entry (BT.CPP's getEntry).
                    return self.locate(ScopeId::ROOT, outer);
                }
                k = outer.clone();
            } else if !s.spec.autoremap || is_private(&k) {
                return None;
            }
            id = parent;
        }
        None
    }

    /// Where a new entry for `key` written from `scope` is created.
    pub fn creation_target(&self, scope: ScopeId, key: &str) -> (ScopeId, String) {
        if let Some(rest) = key.strip_prefix('@') {
            return (ScopeId::ROOT, rest.to_string());
        }
        if let Some(found) = self.locate(scope, key) {
            return found;
        }
        let mut id = scope;
        let mut k = key.to_string();
        for _ in 0..self.scopes.len() {
            let Some(s) = self.scope(id) else { break };
            let Some(parent) = s.spec.parent else { break };
            if let Some(outer) = s.spec.remap.get(&k) {
                if let Some(root_key) = outer.strip_prefix('@') {
                    return (ScopeId::ROOT, root_key.to_string());
                }
                k = outer.clone();
            } else if s.spec.autoremap && !is_private(&k) {
                // same key in the parent
            } else {
                break;
            }
            id = parent;
        }
        (id, k)
    }

    /// The entry for `key` as seen from `scope`.
    pub fn entry(&self, scope: ScopeId, key: &str) -> Option<&Entry> {
        // Fast path without allocating: the key lives in the scope itself.
        if let Some(e) = self.scope(scope)?.entries.get(key) {
            return Some(e);
        }
        let (id, k) = self.locate(scope, key)?;
        self.scope(id)?.entries.get(&k)
    }

    /// The value of `key` as seen from `scope`.
    pub fn get(&self, scope: ScopeId, key: &str) -> Option<&Value> {
        self.entry(scope, key)?.value()
    }

    /// Declares `key` with a port's type (BehaviorTree.CPP creates entries for every `{key}`
    /// port when a tree is instantiated). An existing entry keeps its value; declaring it
    /// with a different, non-universal type is a conflict.
    pub fn declare(
        &mut self,
        scope: ScopeId,
        key: &str,
        ty: &PortType,
    ) -> Result<(), BlackboardError> {
        let (id, k) = self.creation_target(scope, key);
        let Some(s) = self.scopes.get_mut(id.index()) else {
            return Ok(());
        };
        match s.entries.get_mut(&k) {
            None => {
                s.entries.insert(
                    k,
                    Entry {
                        value: None,
                        ty: Some(ty.clone()),
                        sequence: 0,
                        stamp: WriteStamp::default(),
                    },
                );
                Ok(())
            }
            Some(entry) => {
                match &entry.ty {
                    Some(existing) if existing.is_universal() || ty.is_universal() => {
                        if existing.is_any() && !ty.is_universal() {
                            entry.ty = Some(ty.clone());
                        }
                    }
                    Some(existing) if existing != ty => {
                        return Err(BlackboardError::TypeConflict {
                            key: key.to_string(),
                            first: existing.name().to_string(),
                            second: ty.name().to_string(),
                        });
                    }
                    Some(_) => {}
                    // A string value is a universal donor: the port parses it when it
                    // reads it (BT.CPP only fails at tick time if it does not parse).
                    None if matches!(entry.value, Some(Value::Str(_))) => {}
                    None => {
                        if !ty.is_universal() {
                            if let Some(v) = &entry.value {
                                let converted = convert(v, ty)
                                    .map_err(|reason| mismatch(key, ty.name(), v, reason))?;
                                entry.value = Some(converted);
                            }
                            entry.ty = Some(ty.clone());
                        }
                    }
                }
                Ok(())
            }
        }
    }

    /// Writes `value` to `key` as seen from `scope`, creating the entry where BehaviorTree.CPP
    /// would. Typed entries convert the value (strings are parsed, integers widen) or refuse it.
    /// Returns where the value was stored.
    pub fn set(
        &mut self,
        scope: ScopeId,
        key: &str,
        value: Value,
        stamp: WriteStamp,
    ) -> Result<(ScopeId, String), BlackboardError> {
        self.write(scope, key, value, stamp, true)
    }

    /// [`Blackboard::set`] for script assignments: the script language applied its own type
    /// lock already, so an untyped entry stores the value exactly as given (BT.CPP's scripts
    /// write into the entry directly).
    pub fn set_from_script(
        &mut self,
        scope: ScopeId,
        key: &str,
        value: Value,
        stamp: WriteStamp,
    ) -> Result<(ScopeId, String), BlackboardError> {
        self.write(scope, key, value, stamp, false)
    }

    fn write(
        &mut self,
        scope: ScopeId,
        key: &str,
        value: Value,
        stamp: WriteStamp,
        lock_untyped: bool,
    ) -> Result<(ScopeId, String), BlackboardError> {
        let (id, k) = if self
            .scope(scope)
            .is_some_and(|s| s.entries.contains_key(key))
        {
            (scope, key.to_string())
        } else {
            self.creation_target(scope, key)
        };
        let Some(s) = self.scopes.get_mut(id.index()) else {
            return Ok((id, k));
        };
        let entry = s.entries.entry(k.clone()).or_insert_with(|| Entry {
            value: None,
            ty: None,
            sequence: 0,
            stamp,
        });
        let stored = match (&entry.ty, &entry.value) {
            (Some(ty), _) if !ty.is_universal() => convert(&value, ty),
            (_, Some(previous)) if lock_untyped => lock_to_previous(previous, value.clone()),
            _ => Ok(value.clone()),
        }
        .map_err(|reason| mismatch(key, entry.type_name(), &value, reason))?;
        entry.value = Some(stored);
        entry.sequence += 1;
        entry.stamp = stamp;
        Ok((id, k))
    }

    /// Writes `value` into `scope` itself, bypassing its remapping (BT.CPP stores SubTree
    /// literals this way: "this must not be autoremapped").
    pub fn set_local(&mut self, scope: ScopeId, key: &str, value: Value, stamp: WriteStamp) {
        if let Some(s) = self.scopes.get_mut(scope.index()) {
            let entry = s.entries.entry(key.to_string()).or_insert_with(|| Entry {
                value: None,
                ty: None,
                sequence: 0,
                stamp,
            });
            entry.value = Some(value);
            entry.sequence += 1;
            entry.stamp = stamp;
        }
    }

    /// Removes `key` as seen from `scope`; `true` if it existed.
    pub fn remove(&mut self, scope: ScopeId, key: &str) -> bool {
        let Some((id, k)) = self.locate(scope, key) else {
            return false;
        };
        self.scopes
            .get_mut(id.index())
            .is_some_and(|s| s.entries.remove(&k).is_some())
    }

    /// The entries stored directly in `scope`, sorted by key.
    pub fn entries(&self, scope: ScopeId) -> impl Iterator<Item = (&str, &Entry)> {
        self.scope(scope)
            .into_iter()
            .flat_map(|s| s.entries.iter().map(|(k, e)| (k.as_str(), e)))
    }

    /// Every scope with its path and entries (root first), for snapshots.
    pub fn all_entries(&self) -> impl Iterator<Item = (ScopeId, &str, &str, &Entry)> {
        self.scopes.iter().enumerate().flat_map(|(i, s)| {
            s.entries
                .iter()
                .map(move |(k, e)| (ScopeId(i as u32), s.spec.path.as_str(), k.as_str(), e))
        })
    }
}

fn mismatch(key: &str, expected: &str, value: &Value, reason: String) -> BlackboardError {
    BlackboardError::TypeMismatch {
        key: key.to_string(),
        expected: expected.to_string(),
        found: value.type_name().to_string(),
        value: value.to_literal(),
        reason,
    }
}

/// Converts `value` into `ty`: same type passes, strings are parsed, numbers convert without
/// loss.
pub fn convert(value: &Value, ty: &PortType) -> Result<Value, String> {
    if ty.is_universal() || value.type_name() == ty.name() {
        return Ok(value.clone());
    }
    match value {
        Value::Str(s) => ty.parse(s),
        Value::Int(_) | Value::Double(_) | Value::Bool(_) => {
            // Numbers go through their literal, so int→double widens and 3.0→int works
            // while 3.5→int is refused.
            let literal = match value {
                Value::Double(d) if d.fract() == 0.0 && d.abs() < 9.0e15 => {
                    format!("{}", *d as i64)
                }
                other => other.to_literal(),
            };
            match ty.parse(&literal) {
                Ok(v) if v.type_name() == ty.name() || matches!(v, Value::Custom(_)) => Ok(v),
                Ok(v) => Ok(v),
                Err(e) => Err(e),
            }
        }
        Value::Custom(c) => Err(format!("a `{}` is not a `{}`", c.type_name(), ty.name())),
    }
}

/// The type lock of untyped entries: once an entry holds a number, a string must parse as a
/// number; numbers keep the entry's numeric kind where that loses nothing.
fn lock_to_previous(previous: &Value, value: Value) -> Result<Value, String> {
    match (previous, &value) {
        (Value::Int(_) | Value::Double(_), Value::Str(s)) => crate::port::parse_double(s)
            .map(|d| {
                if matches!(previous, Value::Int(_)) && d.fract() == 0.0 {
                    Value::Int(d as i64)
                } else {
                    Value::Double(d)
                }
            })
            .map_err(|_| "the entry holds a number".to_string()),
        (Value::Int(_), Value::Double(d)) if d.fract() == 0.0 && d.abs() < 9.0e15 => {
            Ok(Value::Int(*d as i64))
        }
        _ => Ok(value),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stamp() -> WriteStamp {
        WriteStamp::default()
    }

    fn sub(bb: &mut Blackboard, remap: &[(&str, &str)], autoremap: bool) -> ScopeId {
        bb.add_scope(ScopeSpec {
            path: "Main/SubTree[0]".into(),
            parent: Some(ScopeId::ROOT),
            remap: remap
                .iter()
                .map(|(a, b)| (a.to_string(), b.to_string()))
                .collect(),
            autoremap,
        })
    }

    #[test]
    fn subtree_scope_is_isolated_without_remapping() {
        let mut bb = Blackboard::new();
        bb.set(ScopeId::ROOT, "x", Value::Int(1), stamp()).unwrap();
        let s = sub(&mut bb, &[], false);
        assert!(bb.get(s, "x").is_none());
        bb.set(s, "y", Value::Int(2), stamp()).unwrap();
        assert!(bb.get(ScopeId::ROOT, "y").is_none());
        assert_eq!(bb.get(s, "@x"), Some(&Value::Int(1)));
    }

    #[test]
    fn remapped_writes_create_in_the_parent() {
        let mut bb = Blackboard::new();
        let s = sub(&mut bb, &[("out", "result")], false);
        bb.set(s, "out", Value::Int(1), stamp()).unwrap();
        assert_eq!(bb.get(ScopeId::ROOT, "result"), Some(&Value::Int(1)));
        assert_eq!(bb.get(s, "out"), Some(&Value::Int(1)));
    }

    #[test]
    fn autoremap_skips_private_keys() {
        let mut bb = Blackboard::new();
        let s = sub(&mut bb, &[], true);
        bb.set(s, "shared", Value::Int(1), stamp()).unwrap();
        bb.set(s, "_mine", Value::Int(2), stamp()).unwrap();
        assert_eq!(bb.get(ScopeId::ROOT, "shared"), Some(&Value::Int(1)));
        assert!(bb.get(ScopeId::ROOT, "_mine").is_none());
    }

    #[test]
    fn typed_entries_parse_strings_and_refuse_garbage() {
        let mut bb = Blackboard::new();
        bb.declare(ScopeId::ROOT, "n", &PortType::of::<i64>())
            .unwrap();
        bb.set(ScopeId::ROOT, "n", Value::str("42"), stamp())
            .unwrap();
        assert_eq!(bb.get(ScopeId::ROOT, "n"), Some(&Value::Int(42)));
        assert!(
            bb.set(ScopeId::ROOT, "n", Value::str("many"), stamp())
                .is_err()
        );
        assert!(
            bb.declare(ScopeId::ROOT, "n", &PortType::of::<bool>())
                .is_err()
        );
        assert!(
            bb.declare(ScopeId::ROOT, "n", &PortType::of::<String>())
                .is_ok()
        );
    }

    #[test]
    fn untyped_numbers_lock_against_words() {
        let mut bb = Blackboard::new();
        bb.set(ScopeId::ROOT, "b", Value::Int(5), stamp()).unwrap();
        bb.set(ScopeId::ROOT, "b", Value::Double(10.0), stamp())
            .unwrap();
        assert_eq!(bb.get(ScopeId::ROOT, "b"), Some(&Value::Int(10)));
        assert!(
            bb.set(ScopeId::ROOT, "b", Value::str("ten"), stamp())
                .is_err()
        );
        assert_eq!(bb.entry(ScopeId::ROOT, "b").unwrap().sequence(), 2);
    }

    #[test]
    fn install_scopes_keeps_entries_by_path() {
        let mut bb = Blackboard::new();
        let s = sub(&mut bb, &[], false);
        bb.set(s, "local", Value::Int(7), stamp()).unwrap();
        let spec = ScopeSpec {
            path: "Main/SubTree[0]".into(),
            parent: Some(ScopeId::ROOT),
            ..Default::default()
        };
        bb.install_scopes(&[spec]);
        assert_eq!(bb.get(ScopeId(1), "local"), Some(&Value::Int(7)));
    }
}

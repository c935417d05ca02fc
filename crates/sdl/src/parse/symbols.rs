//! Symbol tables: one per scene, include file and macro call.
//!
//! The values live in one dense vector in declaration order, found through
//! a hash index (small tables, most macro calls, are searched linearly and
//! build no index). A hash map holding the values itself put each entry in
//! a random slot of a table sized for the standard includes' 1500 names, so
//! declaring colors.inc and textures.inc touched some 250 fresh memory
//! pages (about 900 KB); the dense vector touches a dozen.

use crate::fxhash::FxHashMap;
use crate::lexer::Sym;
use crate::value::Value;

/// Tables up to this size are searched without an index.
const LINEAR: usize = 8;

#[derive(Default)]
pub struct SymbolTable {
    entries: Vec<(Sym, Value)>,
    /// Position of each entry; empty while the table is small.
    index: FxHashMap<Sym, u32>,
}

impl SymbolTable {
    pub fn with_capacity(n: usize) -> SymbolTable {
        SymbolTable {
            entries: Vec::with_capacity(n),
            index: FxHashMap::with_capacity_and_hasher(n, Default::default()),
        }
    }

    #[inline]
    fn position(&self, s: Sym) -> Option<usize> {
        if self.index.is_empty() {
            self.entries.iter().position(|e| e.0 == s)
        } else {
            self.index.get(&s).map(|&i| i as usize)
        }
    }

    #[inline]
    pub fn get(&self, s: &Sym) -> Option<&Value> {
        self.position(*s).map(|i| &self.entries[i].1)
    }

    pub fn get_mut(&mut self, s: &Sym) -> Option<&mut Value> {
        self.position(*s).map(|i| &mut self.entries[i].1)
    }

    /// Sets `s` to `v`, returning the value it replaces.
    pub fn insert(&mut self, s: Sym, v: Value) -> Option<Value> {
        if let Some(i) = self.position(s) {
            return Some(std::mem::replace(&mut self.entries[i].1, v));
        }
        self.entries.push((s, v));
        let n = self.entries.len();
        if !self.index.is_empty() {
            self.index.insert(s, (n - 1) as u32);
        } else if n > LINEAR {
            self.index.extend(
                self.entries
                    .iter()
                    .enumerate()
                    .map(|(i, e)| (e.0, i as u32)),
            );
        }
        None
    }

    pub fn remove(&mut self, s: &Sym) -> Option<Value> {
        let i = self.position(*s)?;
        let (_, v) = self.entries.swap_remove(i);
        if !self.index.is_empty() {
            self.index.remove(s);
            if let Some(moved) = self.entries.get(i) {
                self.index.insert(moved.0, i as u32);
            }
        }
        Some(v)
    }

    pub fn keys(&self) -> impl Iterator<Item = &Sym> {
        self.entries.iter().map(|e| &e.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn insert_get_remove_across_the_index_threshold() {
        let mut t = SymbolTable::default();
        for s in 0..40u32 {
            assert!(t.insert(s, Value::Str(s.to_string().into())).is_none());
        }
        let text = |t: &SymbolTable, s: Sym| match t.get(&s) {
            Some(Value::Str(v)) => Some(v.to_string()),
            _ => None,
        };
        assert_eq!(text(&t, 17).as_deref(), Some("17"));
        assert!(t.insert(17, Value::Str("x".into())).is_some());
        assert_eq!(text(&t, 17).as_deref(), Some("x"));
        for s in (0..40u32).step_by(3) {
            assert!(t.remove(&s).is_some());
            assert!(t.remove(&s).is_none());
        }
        for s in 0..40u32 {
            let want = if s % 3 == 0 {
                None
            } else if s == 17 {
                Some("x".to_string())
            } else {
                Some(s.to_string())
            };
            assert_eq!(text(&t, s), want, "symbol {s}");
        }
        assert_eq!(t.keys().count(), 26);
        let mut small = SymbolTable::default();
        small.insert(5, Value::Str("a".into()));
        small.insert(6, Value::Str("b".into()));
        small.remove(&5);
        assert_eq!(text(&small, 6).as_deref(), Some("b"));
        assert!(small.get(&5).is_none());
    }
}

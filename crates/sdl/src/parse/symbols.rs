//! Symbol tables: one per scene, include file and macro call, kept as one
//! structure with shallow binding.
//!
//! Every symbol has a chain of its bindings, innermost table first, and
//! `heads` holds, by symbol, the start of its chain. So the most local
//! definition of a name is one array read, however many macro calls and
//! include files are open (a search table by table cost a hash look-up or
//! a scan per open table, and lookups were a tenth of the parse time of
//! loop-heavy macros). Each table lists the bindings made in it, which a
//! table's end unlinks: they are the innermost of their symbols.
//!
//! The bindings live in one dense vector of slots reused through a free
//! list, so declaring the standard includes' 1500 names touches a few
//! dozen fresh pages, not a hash table's worth of random ones.

use crate::lexer::Sym;
use crate::value::Value;

/// No binding (end of a chain).
const NONE: u32 = u32::MAX;

/// Slots the table has room for once it outgrows its first ones, and
/// once it outgrows those.
const FIRST_GROWN_SLOTS: usize = 256;
const GROWN_SLOTS: usize = 4096;

struct Slot {
    sym: Sym,
    /// The table the binding is in (0: the scene's global table).
    depth: u32,
    /// The next outer binding of `sym`.
    outer: u32,
    /// Position of the binding in its table's list.
    at: u32,
    value: Value,
}

/// The stack of symbol tables.
pub struct Scopes {
    /// By symbol: its innermost binding, or `NONE`.
    heads: Vec<u32>,
    slots: Vec<Slot>,
    free: Vec<u32>,
    /// By table: the slots of its bindings.
    tables: Vec<Vec<u32>>,
    /// Lists of ended tables, kept for their capacity.
    spare: Vec<Vec<u32>>,
}

impl Scopes {
    /// The global table alone, with room for `n` bindings.
    pub fn with_capacity(n: usize) -> Scopes {
        Scopes {
            heads: Vec::with_capacity(n),
            slots: Vec::with_capacity(n),
            free: Vec::new(),
            tables: vec![Vec::with_capacity(n)],
            spare: Vec::new(),
        }
    }

    /// Room for [`FIRST_GROWN_SLOTS`] bindings when the slots outgrow
    /// their first room, then for [`GROWN_SLOTS`] at once (later growth
    /// doubles): the standard includes declare about 1500 names, and a
    /// table that starts that large is a fresh mapping (a system call)
    /// that scenes with few names never need; one that starts at 256 put
    /// a small scene's next allocations 16 KB further on.
    #[inline]
    fn reserve_slots(slots: &mut Vec<Slot>) {
        let n = slots.len();
        if n == slots.capacity() && n < GROWN_SLOTS {
            let room = if n < FIRST_GROWN_SLOTS {
                FIRST_GROWN_SLOTS
            } else {
                GROWN_SLOTS
            };
            slots.reserve_exact(room - n);
        }
    }

    /// The number of tables.
    #[inline]
    pub fn len(&self) -> usize {
        self.tables.len()
    }

    /// Opens a new innermost table.
    pub fn push(&mut self) {
        let list = self.spare.pop().unwrap_or_default();
        self.tables.push(list);
    }

    /// Ends the innermost table and drops its bindings. The global table
    /// is never ended.
    pub fn pop(&mut self) {
        if self.tables.len() <= 1 {
            return;
        }
        let Some(mut list) = self.tables.pop() else {
            return;
        };
        for &id in &list {
            let s = &mut self.slots[id as usize];
            // The innermost table's bindings head their chains.
            self.heads[s.sym as usize] = s.outer;
            s.value = Value::Unsupported("");
            self.free.push(id);
        }
        list.clear();
        self.spare.push(list);
    }

    /// The value of the innermost binding of `sym`.
    #[inline]
    pub fn innermost(&self, sym: Sym) -> Option<&Value> {
        match *self.heads.get(sym as usize)? {
            NONE => None,
            i => Some(&self.slots[i as usize].value),
        }
    }

    /// The innermost binding of `sym` in a table below `below`: the
    /// table's depth and the value.
    #[inline]
    pub fn find(&self, sym: Sym, below: usize) -> Option<(usize, &Value)> {
        let mut i = *self.heads.get(sym as usize)?;
        while i != NONE {
            let s = &self.slots[i as usize];
            if (s.depth as usize) < below {
                return Some((s.depth as usize, &s.value));
            }
            i = s.outer;
        }
        None
    }

    /// The slot binding `sym` in table `depth`.
    #[inline]
    fn slot_in(&self, depth: usize, sym: Sym) -> Option<usize> {
        let mut i = *self.heads.get(sym as usize)?;
        while i != NONE {
            let s = &self.slots[i as usize];
            if s.depth as usize <= depth {
                return (s.depth as usize == depth).then_some(i as usize);
            }
            i = s.outer;
        }
        None
    }

    /// The value of `sym` in table `depth` itself.
    #[inline]
    pub fn get(&self, depth: usize, sym: Sym) -> Option<&Value> {
        self.slot_in(depth, sym).map(|i| &self.slots[i].value)
    }

    pub fn get_mut(&mut self, depth: usize, sym: Sym) -> Option<&mut Value> {
        self.slot_in(depth, sym).map(|i| &mut self.slots[i].value)
    }

    /// Sets `sym` to `v` in table `depth` (which must exist), returning the
    /// value it replaces.
    pub fn insert(&mut self, depth: usize, sym: Sym, v: Value) -> Option<Value> {
        // The binding goes into the chain between the inner and the outer
        // ones: `inner` is the slot before it, `NONE` for the head.
        let mut inner = NONE;
        let mut i = self.heads.get(sym as usize).copied().unwrap_or(NONE);
        while i != NONE && self.slots[i as usize].depth as usize > depth {
            inner = i;
            i = self.slots[i as usize].outer;
        }
        if i != NONE && self.slots[i as usize].depth as usize == depth {
            return Some(std::mem::replace(&mut self.slots[i as usize].value, v));
        }
        let list = &mut self.tables[depth];
        let slot = Slot {
            sym,
            depth: depth as u32,
            outer: i,
            at: list.len() as u32,
            value: v,
        };
        let id = match self.free.pop() {
            Some(id) => {
                self.slots[id as usize] = slot;
                id
            }
            None => {
                Self::reserve_slots(&mut self.slots);
                self.slots.push(slot);
                (self.slots.len() - 1) as u32
            }
        };
        list.push(id);
        if inner == NONE {
            let k = sym as usize;
            if k >= self.heads.len() {
                self.heads.resize(k + 1, NONE);
            }
            self.heads[k] = id;
        } else {
            self.slots[inner as usize].outer = id;
        }
        None
    }

    /// Removes the innermost binding of `sym`.
    pub fn remove_innermost(&mut self, sym: Sym) -> Option<Value> {
        let id = *self.heads.get(sym as usize)?;
        if id == NONE {
            return None;
        }
        let s = &mut self.slots[id as usize];
        self.heads[sym as usize] = s.outer;
        let value = std::mem::replace(&mut s.value, Value::Unsupported(""));
        let (depth, at) = (s.depth as usize, s.at as usize);
        let list = &mut self.tables[depth];
        list.swap_remove(at);
        if let Some(&moved) = list.get(at) {
            self.slots[moved as usize].at = at as u32;
        }
        self.free.push(id);
        Some(value)
    }

    /// Every bound symbol, table by table.
    pub fn keys(&self) -> impl Iterator<Item = Sym> + '_ {
        self.tables
            .iter()
            .flatten()
            .map(|&i| self.slots[i as usize].sym)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(t: &Scopes, depth: usize, s: Sym) -> Option<String> {
        match t.get(depth, s) {
            Some(Value::Str(v)) => Some(v.to_string()),
            _ => None,
        }
    }

    fn found(t: &Scopes, s: Sym, below: usize) -> Option<(usize, String)> {
        match t.find(s, below) {
            Some((d, Value::Str(v))) => Some((d, v.to_string())),
            _ => None,
        }
    }

    /// A value is a number's size (its big variants are boxed), so a slot
    /// is one 64-byte line and the standard includes' names touch half the
    /// pages they did with 120-byte slots.
    #[test]
    fn slots_stay_small() {
        assert_eq!(std::mem::size_of::<Value>(), 48);
        assert_eq!(std::mem::size_of::<Slot>(), 64);
    }

    /// The slots grow in steps: from the first room to 256, to 4096, then
    /// by doubling; every binding survives each move.
    #[test]
    fn slots_grow_in_steps() {
        let mut t = Scopes::with_capacity(32);
        let mut rooms = Vec::new();
        for s in 0..5000u32 {
            t.insert(0, s, Value::Str(s.to_string().into()));
            if rooms.last() != Some(&t.slots.capacity()) {
                rooms.push(t.slots.capacity());
            }
        }
        assert_eq!(&rooms[..3], &[32, FIRST_GROWN_SLOTS, GROWN_SLOTS]);
        assert!(rooms[3] >= 5000, "{rooms:?}");
        for s in (0..5000u32).step_by(7) {
            assert_eq!(text(&t, 0, s), Some(s.to_string()), "symbol {s}");
        }
    }

    #[test]
    fn insert_get_remove_in_one_table() {
        let mut t = Scopes::with_capacity(4);
        for s in 0..40u32 {
            assert!(t.insert(0, s, Value::Str(s.to_string().into())).is_none());
        }
        assert_eq!(text(&t, 0, 17).as_deref(), Some("17"));
        assert!(t.insert(0, 17, Value::Str("x".into())).is_some());
        assert_eq!(text(&t, 0, 17).as_deref(), Some("x"));
        for s in (0..40u32).step_by(3) {
            assert!(t.remove_innermost(s).is_some());
            assert!(t.remove_innermost(s).is_none());
        }
        for s in 0..40u32 {
            let want = if s % 3 == 0 {
                None
            } else if s == 17 {
                Some("x".to_string())
            } else {
                Some(s.to_string())
            };
            assert_eq!(text(&t, 0, s), want, "symbol {s}");
        }
        assert_eq!(t.keys().count(), 26);
        // Removed slots are reused.
        assert!(t.insert(0, 3, Value::Str("again".into())).is_none());
        assert_eq!(text(&t, 0, 3).as_deref(), Some("again"));
        assert_eq!(t.keys().count(), 27);
        assert!(t.remove_innermost(1000).is_none());
    }

    #[test]
    fn inner_tables_shadow_and_end() {
        let mut t = Scopes::with_capacity(4);
        t.insert(0, 1, Value::Str("g1".into()));
        t.push();
        t.push();
        t.insert(2, 1, Value::Str("m1".into()));
        // A binding made in an outer table goes under the inner one.
        t.insert(1, 1, Value::Str("i1".into()));
        t.insert(1, 2, Value::Str("i2".into()));
        assert_eq!(found(&t, 1, 3), Some((2, "m1".into())));
        assert_eq!(found(&t, 1, 2), Some((1, "i1".into())));
        assert_eq!(found(&t, 1, 1), Some((0, "g1".into())));
        assert_eq!(found(&t, 2, 3), Some((1, "i2".into())));
        assert_eq!(found(&t, 2, 1), None);
        assert_eq!(text(&t, 1, 1).as_deref(), Some("i1"));
        assert_eq!(text(&t, 2, 2), None);
        assert_eq!(t.keys().count(), 4);
        t.pop();
        assert_eq!(found(&t, 1, 9), Some((1, "i1".into())));
        assert!(t.remove_innermost(1).is_some());
        assert_eq!(found(&t, 1, 9), Some((0, "g1".into())));
        t.pop();
        assert_eq!(found(&t, 2, 9), None);
        assert_eq!(t.len(), 1);
        t.pop();
        assert_eq!(t.len(), 1, "the global table stays");
        assert_eq!(found(&t, 1, 9), Some((0, "g1".into())));
    }
}

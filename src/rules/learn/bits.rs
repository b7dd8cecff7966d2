//! Fixed-size bit sets over the examples of one learning problem.

/// A set of example numbers below a fixed size, as 64-bit words.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct Bits {
    words: Vec<u64>,
}

impl Bits {
    /// The empty set over `n` examples.
    pub fn zeros(n: usize) -> Self {
        Bits {
            words: vec![0; n.div_ceil(64)],
        }
    }

    /// Every example of `n`.
    pub fn ones(n: usize) -> Self {
        let mut b = Bits {
            words: vec![!0; n.div_ceil(64)],
        };
        if !n.is_multiple_of(64)
            && let Some(last) = b.words.last_mut()
        {
            *last = (1u64 << (n % 64)) - 1;
        }
        b
    }

    /// Adds `i`.
    #[inline]
    pub fn set(&mut self, i: usize) {
        self.words[i / 64] |= 1 << (i % 64);
    }

    /// Removes `i`.
    #[inline]
    pub fn clear(&mut self, i: usize) {
        self.words[i / 64] &= !(1 << (i % 64));
    }

    /// Whether `i` is a member.
    #[inline]
    pub fn get(&self, i: usize) -> bool {
        self.words[i / 64] >> (i % 64) & 1 == 1
    }

    /// Intersects with `other` (of the same size).
    pub fn and_with(&mut self, other: &Bits) {
        for (a, b) in self.words.iter_mut().zip(&other.words) {
            *a &= *b;
        }
    }

    /// Sets `self` to `a & b` (all three of one size) without allocating.
    pub fn assign_and(&mut self, a: &Bits, b: &Bits) {
        for ((s, x), y) in self.words.iter_mut().zip(&a.words).zip(&b.words) {
            *s = x & y;
        }
    }

    /// Sets `self` to `other` (of the same size) without allocating.
    pub fn assign(&mut self, other: &Bits) {
        self.words.copy_from_slice(&other.words);
    }

    /// Unites with `other` (of the same size).
    pub fn or_with(&mut self, other: &Bits) {
        for (a, b) in self.words.iter_mut().zip(&other.words) {
            *a |= *b;
        }
    }

    /// Removes the members of `other` (of the same size).
    pub fn and_not_with(&mut self, other: &Bits) {
        for (a, b) in self.words.iter_mut().zip(&other.words) {
            *a &= !*b;
        }
    }

    /// Whether the two share a member.
    pub fn intersects(&self, other: &Bits) -> bool {
        self.words.iter().zip(&other.words).any(|(a, b)| a & b != 0)
    }

    /// Whether there is no member.
    pub fn is_empty(&self) -> bool {
        self.words.iter().all(|&w| w == 0)
    }

    /// The number of members.
    pub fn count(&self) -> usize {
        self.words.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// Whether every member of `self` is one of `other`.
    pub fn is_subset(&self, other: &Bits) -> bool {
        self.words
            .iter()
            .zip(&other.words)
            .all(|(a, b)| a & !b == 0)
    }

    /// The ranks in `superset` of `self`'s members (which must be members of
    /// `superset`): for each, how many members of `superset` come before it.
    pub fn ranks_in(&self, superset: &Bits) -> Vec<u32> {
        let mut out = Vec::new();
        let mut before = 0u32;
        for (&w, &s) in self.words.iter().zip(&superset.words) {
            let mut m = w;
            while m != 0 {
                let b = m.trailing_zeros();
                out.push(before + (s & ((1u64 << b) - 1)).count_ones());
                m &= m - 1;
            }
            before += s.count_ones();
        }
        out
    }

    /// The members, ascending.
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.words.iter().enumerate().flat_map(|(wi, &w)| {
            let mut m = w;
            std::iter::from_fn(move || {
                if m == 0 {
                    return None;
                }
                let b = m.trailing_zeros() as usize;
                m &= m - 1;
                Some(wi * 64 + b)
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_operations() {
        let mut a = Bits::ones(70);
        assert_eq!(a.count(), 70);
        let mut b = Bits::zeros(70);
        b.set(3);
        b.set(69);
        assert_eq!(b.iter().collect::<Vec<_>>(), vec![3, 69]);
        a.and_not_with(&b);
        assert_eq!(a.count(), 68);
        assert!(!a.intersects(&b));
        a.or_with(&b);
        assert_eq!(a, Bits::ones(70));
        assert!(b.is_subset(&a) && !a.is_subset(&b));
    }

    #[test]
    fn ranks_count_the_members_of_the_superset_before() {
        let mut sup = Bits::zeros(200);
        for i in [1, 5, 64, 70, 130, 199] {
            sup.set(i);
        }
        let mut sub = Bits::zeros(200);
        for i in [5, 70, 199] {
            sub.set(i);
        }
        assert_eq!(sub.ranks_in(&sup), vec![1, 3, 5]);
    }
}
